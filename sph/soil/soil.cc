#include "sph/soil/soil.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "sph/boundary/walls.h"
#include "sph/core/kernel_correction.h"
#include "sph/core/occluder.h"

namespace caisson::sph {

namespace {
constexpr double pi = 3.14159265358979323846;

/// In-plane (dim x dim) block of a 3x3 tensor.
template <int dim>
Mat<dim> in_plane(const Tensor3& t) {
  return t.template topLeftCorner<dim, dim>();
}

/// The artificial stress of Gray et al. (2001): in the principal frame of the in-plane stress,
/// R^a = -eps sigma^a / rho^2 for tensile sigma^a, 0 otherwise.
template <int dim>
Mat<dim> artificial_stress(const Mat<dim>& sigma, double rho, double eps) {
  Mat<dim> r = Mat<dim>::Zero();
  if (eps <= 0)
    return r;
  if constexpr (dim == 2) {
    const double sxx = sigma(0, 0), syy = sigma(1, 1), sxy = sigma(0, 1);
    const double mean = 0.5 * (sxx + syy);
    const double rad = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
    const double s1 = mean + rad, s2 = mean - rad;
    if (s1 <= 0)
      return r; // both compressive (s2 <= s1)
    const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);
    const double c = std::cos(theta), s = std::sin(theta);
    const double r1 = -eps * s1 / (rho * rho);
    const double r2 = s2 > 0 ? -eps * s2 / (rho * rho) : 0.0;
    r(0, 0) = r1 * c * c + r2 * s * s;
    r(1, 1) = r1 * s * s + r2 * c * c;
    r(0, 1) = r(1, 0) = (r1 - r2) * s * c;
    return r;
  } else {
    Eigen::SelfAdjointEigenSolver<Mat<dim>> es(sigma);
    Vec<dim> rv;
    for (int a = 0; a < dim; ++a)
      rv[a] = es.eigenvalues()[a] > 0 ? -eps * es.eigenvalues()[a] / (rho * rho) : 0.0;
    return es.eigenvectors() * rv.asDiagonal() * es.eigenvectors().transpose();
  }
}

/// The Coulomb dummies' share of a soil particle's wall sum (WallSlip::coulomb,
/// sph/soil/soil.h): their acceleration, kernel-weighted normal and the gap to their surface.
template <int dim>
struct CoulombWallSum {
  Vec<dim> acc = Vec<dim>::Zero();
  Vec<dim> normal = Vec<dim>::Zero();
  double gap = std::numeric_limits<double>::infinity();

  void add(const Vec<dim>& acc_b, const Vec<dim>& n_b, double w, double distance) {
    acc += acc_b;
    normal += w * n_b;
    gap = std::min(gap, distance);
  }
  /// Adds the push along the mean normal to acc_i and writes the particle's Coulomb fields.  A
  /// Coulomb wall pushes along its normal only; its friction comes in apply_wall_friction.
  /// (Its tangential part, the particle's own shear stress sigma_i against the free-slip
  /// dummies, would be a second, uncapped friction: a block four rows thick slid with
  /// 1.2 tan(delta) g with it.)
  void finish(Vec<dim>& acc_i, double& push, Vec<dim>& n, double& gap_out) const {
    push = 0.0;
    n = Vec<dim>::Zero();
    gap_out = gap;
    const double nn = normal.norm();
    if (!(nn > 0))
      return;
    n = normal / nn;
    const double a_n = acc.dot(n);
    acc_i += a_n * n;
    push = std::max(0.0, a_n);
  }
};

} // namespace

void SoilParameters::declare(ParameterVisitor& v) {
  v.real("grain_density", grain_density, "kg/m^3", Range::positive(),
         "Density of the soil grains rho~_s");
  v.real("porosity", porosity, "-", Range::closed_open(0.0, 1.0),
         "Initial porosity n0; the dry (apparent) density is (1 - n0) rho~_s");
  constitutive.declare(v);
  v.real("artificial_viscosity", artificial_viscosity, "-", Range::closed(0.0, 5.0),
         "Monaghan artificial-viscosity alpha of the soil");
  v.real("artificial_viscosity_beta", artificial_viscosity_beta, "-", Range::closed(0.0, 5.0),
         "Monaghan artificial-viscosity beta of the soil");
  v.real("artificial_stress", artificial_stress, "-", Range::closed(0.0, 1.0),
         "Artificial stress eps against the tensile instability (Gray et al. 2001); 0 = off");
  v.real("artificial_stress_exponent", artificial_stress_exponent, "-", Range::closed(1.0, 10.0),
         "Exponent n of f = W(r)/W(dx) in the artificial stress");
  v.flag("gradient_correction", gradient_correction,
         "Kernel gradient correction of the stress divergence and the velocity gradient");
  v.flag("structure_gradient_correction", structure_gradient_correction,
         "With gradient_correction: correct also the particles within a kernel support of a "
         "structure (whose support the structure truncates; false: plain gradients there, "
         "the contact then carries the soil's stress on the wall)");
  v.real("damping", damping, "-", Range::closed(0.0, 1.0),
         "Velocity damping xi of the soil, a -= xi (c/h) v (for quasi-static settling); 0 = off");
  v.real("wall_friction_angle", wall_friction_angle, "deg", Range::closed_open(0.0, 90.0),
         "Coulomb friction angle between soil and walls of type 'friction'");
  v.real("wall_slip_velocity", wall_slip_velocity, "m/s", Range::positive(),
         "Slip speed over which the sliding friction of 'friction' walls ramps up from 0 to "
         "tan(delta) |sigma_nn| (a regularisation of Coulomb's sign function)");
  v.choice("earth_pressure", earth_pressure,
           {{"jaky", EarthPressure::jaky},
            {"elastic", EarthPressure::elastic},
            {"value", EarthPressure::value}},
           "Initial K0: jaky (1 - sin phi), elastic (nu / (1 - nu)) or value (Soil/k0)");
  v.real("k0", k0, "-", Range::closed(0.0, 10.0),
         "Initial earth-pressure coefficient when earth_pressure = value");
}

void SoilParameters::check() const {
  check_ranges(*this, "Soil"); // with the constitutive model's entries
  constitutive.check();
}

double SoilParameters::initial_k0() const {
  switch (earth_pressure) {
  case EarthPressure::jaky:
    return 1.0 - std::sin(constitutive.friction_angle * pi / 180.0);
  case EarthPressure::elastic:
    return constitutive.poisson_ratio / (1.0 - constitutive.poisson_ratio);
  case EarthPressure::value:
    break;
  }
  return k0;
}

template <int dim>
SoilModel<dim>::SoilModel(const SoilParameters& params, const Vec<dim>& gravity, double dx)
    : params_(params)
    , dp_((params.check(), params.constitutive))
    , gravity_(gravity)
    , dx_(dx) {}

template <int dim>
void SoilModel<dim>::set_geostatic_stress(SoilPhase<dim>& s, double surface_level,
                                          double unit_weight, double k0) const {
  set_geostatic_stress(
      s, surface_level, [unit_weight](double depth) { return unit_weight * depth; }, k0);
}

template <int dim>
void SoilModel<dim>::set_geostatic_stress(SoilPhase<dim>& s, double surface_level,
                                          const std::function<double(double)>& vertical_stress,
                                          double k0) const {
  const double g = gravity_.norm();
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double height = g > 0 ? -gravity_.dot(s.x[k]) / g : s.x[k][dim - 1];
    const double depth = std::max(0.0, surface_level - height);
    const double sv = -vertical_stress(depth);
    Tensor3 sigma = Tensor3::Zero();
    for (int d = 0; d < 3; ++d)
      sigma(d, d) = k0 * sv;
    sigma(dim - 1, dim - 1) = sv; // the vertical axis is the last one
    s.set_stress(k, sigma);
  }
}

template <int dim>
void SoilModel<dim>::extrapolate_to_walls(WallPhase<dim>& walls, const SoilPhase<dim>& soil,
                                          const CellGrid<dim>& grid,
                                          const CellList<dim>& soil_cells,
                                          const WendlandC2<dim>& kernel) const {
  const long n = static_cast<long>(walls.size());
  const double tan_delta = std::tan(params_.wall_friction_angle * pi / 180.0);
  const double slip_velocity = params_.wall_slip_velocity;
  const double rho0 = params_.dry_density();
  const bool mixture = !soil.grad_p.empty();
  const double inv_grain = 1.0 / params_.grain_density;
#pragma omp parallel for schedule(static)
  for (long iw = 0; iw < n; ++iw) {
    const auto w = static_cast<std::size_t>(iw);
    double sum_w = 0.0, sum_rho = 0.0;
    Tensor3 sum_sigma = Tensor3::Zero();
    double sum_body_r = 0.0;
    Vec<dim> sum_v = Vec<dim>::Zero();
    for_each_neighbour(grid, soil_cells, walls.x[w], kernel.support2(),
                       [&](int js, const Vec<dim>& xws, double r2) {
                         const auto s = static_cast<std::size_t>(js);
                         const double wk = kernel.w(std::sqrt(r2));
                         sum_w += wk;
                         sum_rho += soil.rho[s] * wk;
                         sum_sigma += wk * soil.stress[s];
                         // The body force on the skeleton per volume: rho_s g, less the
                         // pore-pressure share (1 - n) grad p~ = rho_s grad p~ / rho~_s in a
                         // mixture (the wall then carries the buoyant weight).
                         const Vec<dim> body =
                             mixture ? Vec<dim>(gravity_ - soil.grad_p[s] * inv_grain) : gravity_;
                         sum_body_r += (soil.rho[s] * wk * body.dot(xws));
                         sum_v += wk * soil.v[s];
                       });
    const Vec<dim> n_w = walls.normal[w];
    const auto slip = static_cast<WallSlip>(walls.slip[w]);
    if (sum_w <= 0.0) {
      walls.soil_stress[w].setZero();
      walls.soil_rho[w] = rho0;
      walls.soil_v[w] = walls.v_wall[w];
      continue;
    }
    Tensor3 sigma = sum_sigma / sum_w;
    const double weight = sum_body_r / sum_w; // rho g . (x_w - x_s) >= 0 below
    for (int d = 0; d < 3; ++d)
      sigma(d, d) -= weight;
    const Vec<dim> v_tilde = sum_v / sum_w;
    // Boundary condition on the wall's shear stress (in the wall frame n, t).
    if (slip != WallSlip::no_slip && n_w.squaredNorm() > 0) {
      const Mat<dim> s2 = in_plane<dim>(sigma);
      const Vec<dim> traction = s2 * n_w;
      const double s_nn = n_w.dot(traction);
      const Vec<dim> tau = traction - s_nn * n_w; // shear traction on the wall plane
      Vec<dim> tau_new = Vec<dim>::Zero();        // free slip
      if (slip == WallSlip::friction) {
        // Coulomb: the extrapolated shear capped at tan(delta) |sigma_nn| ...
        const double cap = tan_delta * std::max(0.0, -s_nn);
        const double tau_norm = tau.norm();
        tau_new = tau_norm > cap ? Vec<dim>(tau * (cap / tau_norm)) : tau;
        // ... and at least the sliding friction against the soil's slip: the wall's normal
        // stress (with the weight term) times tan(delta), ramped in over wall_slip_velocity.
        // The soil's own shear at the wall is ~0 where it cannot carry one (a sheet one or
        // two particles thick that spreads, its stress at the apex), so the cap alone gave
        // no friction there.
        const Vec<dim> v_rel = v_tilde - walls.v_wall[w];
        const Vec<dim> slip_t = v_rel - v_rel.dot(n_w) * n_w;
        const double speed = slip_t.norm();
        if (speed > 0 && cap > 0) {
          const Vec<dim> dir = slip_t / speed;
          const double needed = cap * std::min(1.0, speed / slip_velocity);
          const double along = tau_new.dot(dir);
          if (along < needed)
            tau_new += (needed - along) * dir;
          const double norm = tau_new.norm();
          if (norm > cap)
            tau_new *= cap / norm;
        }
      }
      // replace the shear traction: sigma += n (x) dtau + dtau (x) n, dtau = tau_new - tau
      const Vec<dim> dtau = tau_new - tau;
      sigma.template topLeftCorner<dim, dim>() += n_w * dtau.transpose() + dtau * n_w.transpose();
    }
    walls.soil_stress[w] = sigma;
    walls.soil_rho[w] = sum_rho / sum_w;
    if (slip == WallSlip::no_slip)
      walls.soil_v[w] = 2.0 * walls.v_wall[w] - v_tilde;
    else
      walls.soil_v[w] = v_tilde - 2.0 * (v_tilde - walls.v_wall[w]).dot(n_w) * n_w;
  }
}

template <int dim>
void SoilModel<dim>::compute_artificial_stress(SoilPhase<dim>& s) const {
  const long n = static_cast<long>(s.size());
  const double eps = params_.artificial_stress;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    s.art_stress[k] = artificial_stress<dim>(in_plane<dim>(s.stress[k]), s.rho[k], eps);
    s.tensile[k] = s.art_stress[k].squaredNorm() > 0 ? 1 : 0;
  }
}

namespace {

/// A wall dummy's term of the soil's continuity sum, m_b (v_i - v_b) . grad W.  At a no-slip wall
/// (and at a Coulomb floor, whose dummies act along its normal only) only motion towards or away
/// from the wall changes the soil's density (sliding along the
/// dummy lattice would pump density noise into the particles next to it).  The dummies of a
/// slip or friction wall slide with the soil beside them (its extrapolated tangential velocity,
/// the wall's normal one), as the water's do (walls.cc): with the normal motion alone their
/// share of the divergence of a flow along the wall was lost, and a consolidating column four
/// particles wide between free-slip walls got 14% less porosity change than its strain
/// (docs/validation.md).
template <int dim>
double wall_density_rate(const WallPhase<dim>& wl, std::size_t b, const Vec<dim>& vi,
                         const Vec<dim>& gw, double mb) {
  const Vec<dim>& nb = wl.normal[b];
  const auto slip = static_cast<WallSlip>(wl.slip[b]);
  if (slip == WallSlip::no_slip || slip == WallSlip::coulomb) // coulomb: acts along n only
    return mb * (vi - wl.v_wall[b]).dot(nb) * nb.dot(gw);
  const Vec<dim> v_cont = wl.soil_v[b] + (wl.v_wall[b] - wl.soil_v[b]).dot(nb) * nb;
  return mb * (vi - v_cont).dot(gw);
}

} // namespace

template <int dim>
RateStatistics SoilModel<dim>::compute_rates(SoilPhase<dim>& s, const CellGrid<dim>& grid,
                                             const CellList<dim>& soil_cells,
                                             const WallPhase<dim>* walls,
                                             const CellList<dim>* wall_cells,
                                             const WendlandC2<dim>& kernel) const {
  const long n = static_cast<long>(s.size());
  const double h = kernel.h();
  const double eta2 = 0.01 * h * h;
  const double support2 = kernel.support2();
  const double alpha = params_.artificial_viscosity;
  const double beta = params_.artificial_viscosity_beta;
  const double n_exp = params_.artificial_stress_exponent;
  const bool art = params_.artificial_stress > 0;
  const double inv_w_dx = 1.0 / kernel.w(dx_);
  const double damping = params_.damping;
  const double modulus = dp_.constrained_modulus();

  s.stress_rho2.resize(s.size());
#pragma omp parallel for schedule(static)
  for (long kk = 0; kk < n; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    s.volume[k] = s.m[k] / s.rho[k];
    s.c[k] = std::sqrt(modulus / s.rho[k]);
    s.stress_rho2[k] = in_plane<dim>(s.stress[k]) / (s.rho[k] * s.rho[k]);
  }
  const bool kgc = params_.gradient_correction;
  if (kgc) {
    std::fill(s.L.begin(), s.L.end(), Mat<dim>::Zero());
    add_correction_moments(s.L, s.x, grid, soil_cells, s.volume.data(), kernel,
                           visibility<dim>(s, s));
    if (walls != nullptr)
      add_correction_moments(s.L, s.x, grid, *wall_cells, walls->volume.data(), kernel);
    invert_correction(s.L);
    // Where the structure truncates the support (no dummies behind its surface), the
    // correction of the symmetric stress divergence distorts the boundary force that the
    // contact balances (issue 14: +11% on the at-rest wall thrust, the two soil columns next to
    // the wall unloaded by 30% and 12%): plain gradients there unless asked otherwise.
    if (!params_.structure_gradient_correction && s.near.size() == s.size())
      for (std::size_t k = 0; k < s.size(); ++k)
        if (s.near[k])
          s.L[k] = Mat<dim>::Identity();
  }
  if (art)
    compute_artificial_stress(s);
  else
    std::fill(s.tensile.begin(), s.tensile.end(), 0);

  s.wall_push.resize(s.size(), 0.0);
  s.wall_push_normal.resize(s.size(), Vec<dim>::Zero());
  s.wall_gap.resize(s.size(), 0.0);
  const Visibility<dim> vis = visibility<dim>(s, s);
  const bool near = corrected_near_ && s.near.size() == s.size();
  RateStatistics stats;
#pragma omp parallel
  {
    RateStatistics local;
#pragma omp for schedule(static) nowait
    for (long ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Vec<dim> xi = s.x[i];
      const Vec<dim> vi = s.v[i];
      const double rhoi = s.rho[i];
      const double ci = s.c[i];
      const Mat<dim> si = s.stress_rho2[i];
      const Mat<dim> li = kgc ? s.L[i] : Mat<dim>::Identity();
      const Mat<dim> ri = s.art_stress[i];
      Vec<dim> acc = Vec<dim>::Zero();
      Mat<dim> grad_v = Mat<dim>::Zero();
      double drho = 0.0;
      double support = s.volume[i] * kernel.w(0.0); // sum V W, self included

      for_each_visible_neighbour(
          grid, soil_cells, xi, i, support2, vis, [&](int jj, const Vec<dim>& xij, double r2) {
            const auto j = static_cast<std::size_t>(jj);
            if (j == i)
              return;
            double w, f;
            kernel.w_and_f(r2, w, f);
            const Vec<dim> gw = f * xij; // grad_i W_ij
            const Vec<dim> gi = li * gw;
            const double rhoj = s.rho[j];
            const Vec<dim> vij = vi - s.v[j];
            grad_v -= s.volume[j] * (vij * gi.transpose());
            drho += s.m[j] * vij.dot(gw);
            support += s.volume[j] * w;
            const double vx = vij.dot(xij);
            double pi_ij = 0.0;
            if (vx < 0.0) {
              const double mu = h * vx / (r2 + eta2);
              pi_ij = (-alpha * 0.5 * (ci + s.c[j]) * mu + beta * mu * mu) / (0.5 * (rhoi + rhoj));
            }
            const Mat<dim>& sj = s.stress_rho2[j];
            Vec<dim> term =
                si * gi + (kgc ? Vec<dim>(sj * (s.L[j] * gw)) : Vec<dim>(sj * gw)) - pi_ij * gw;
            // The artificial stress acts only where a principal stress is tensile.
            if (art && (s.tensile[i] || s.tensile[j])) {
              const double fn = std::pow(w * inv_w_dx, n_exp);
              term += fn * ((ri + s.art_stress[j]) * gw);
            }
            acc += s.m[j] * term;
          });

      CoulombWallSum<dim> coulomb;
      if (walls != nullptr) {
        const WallPhase<dim>& wl = *walls;
        for_each_neighbour(
            grid, *wall_cells, xi, support2, [&](int jw, const Vec<dim>& xij, double r2) {
              const auto b = static_cast<std::size_t>(jw);
              const double r = std::sqrt(r2);
              const double f = kernel.f(r), w = kernel.w(r);
              const Vec<dim> gw = f * xij;
              const Vec<dim> gi = li * gw;
              const double rhob = wl.soil_rho[b];
              const double mb = rhob * wl.volume[b];
              const Vec<dim> vib = vi - wl.soil_v[b];
              grad_v -= wl.volume[b] * (vib * gi.transpose());
              support += wl.volume[b] * w;
              drho += wall_density_rate(wl, b, vi, gw, mb);
              const double vx = vib.dot(xij);
              double pi_ib = 0.0;
              if (vx < 0.0) {
                const double mu = h * vx / (r2 + eta2);
                pi_ib = (-alpha * ci * mu + beta * mu * mu) / (0.5 * (rhoi + rhob));
              }
              const Mat<dim> sb = in_plane<dim>(wl.soil_stress[b]) / (rhob * rhob);
              const Vec<dim> acc_b = mb * ((si + sb) * gi - pi_ib * gw);
              if (wl.slip[b] == static_cast<char>(WallSlip::coulomb))
                coulomb.add(acc_b, wl.normal[b], w, xij.dot(wl.normal[b]) - 0.5 * dx_);
              else
                acc += acc_b;
            });
      }
      coulomb.finish(acc, s.wall_push[i], s.wall_push_normal[i], s.wall_gap[i]);

      acc += gravity_;
      if (!s.a_ext.empty())
        acc += s.a_ext[i];
      if (damping > 0)
        acc -= (damping * ci / h) * vi;
      s.a[i] = acc;
      // Next to a structure (a one-sided support): the density rate of the corrected velocity
      // gradient, drho/dt = -rho tr(grad v) (set_corrected_continuity_near_structure), where at
      // least kMinCorrectedSupport of the support is there.
      s.drho[i] =
          near && s.near[i] && support >= kMinCorrectedSupport ? -rhoi * grad_v.trace() : drho;
      s.grad_v[i] = grad_v;

      local.observe(static_cast<int>(i), ci + vi.norm(), acc.norm());
    }
#pragma omp critical
    stats.merge(local);
  }
  return stats;
}

template <int dim>
void SoilModel<dim>::apply_wall_friction(SoilPhase<dim>& s, double dt_prev, double dt) const {
  const double kick = 0.5 * (dt_prev + dt);
  if (!(kick > 0) || s.wall_push.size() != s.size())
    return;
  const double tan_delta = std::tan(params_.wall_friction_angle * pi / 180.0);
  const double d0 = kWallContactDistance * dx_;
  const long n = static_cast<long>(s.size());
#pragma omp parallel for schedule(static)
  for (long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const Vec<dim>& nrm = s.wall_push_normal[i];
    if (nrm.squaredNorm() == 0)
      continue; // no Coulomb wall in the support
    // The Coulomb walls are fixed: the slip is the particle's tangential velocity.
    Vec<dim> v_trial = s.v_half[i] + kick * s.a[i];
    double push = s.wall_push[i];
    // No penetration (eq 20): the predicted gap kept at d0 or more.
    const double d_pred = s.wall_gap[i] + dt * v_trial.dot(nrm);
    if (d_pred < d0) {
      const double a_n = (1.0 - kWallResidualPenetration) * (d0 - d_pred) / (dt * kick);
      s.a[i] += a_n * nrm;
      v_trial += kick * a_n * nrm;
      push += a_n;
    }
    if (!(push > 0))
      continue;
    const Vec<dim> v_t = v_trial - v_trial.dot(nrm) * nrm;
    Vec<dim> a_t = -v_t / kick; // stick: the friction that stops the slip in this kick (eq 21)
    const double cap = tan_delta * push;
    const double at = a_t.norm();
    if (at > cap) // slip: Coulomb (eq 22)
      a_t *= cap / at;
    s.a[i] += a_t;
  }
}

template <int dim>
void SoilModel<dim>::update_stress(SoilPhase<dim>& s, double dt_prev, double dt) const {
  const double kick = 0.5 * (dt_prev + dt);
  const double half = 0.5 * dt;
  const long n = static_cast<long>(s.size());
#pragma omp parallel for schedule(static)
  for (long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const Tensor3 l = embed<dim>(s.grad_v[i]) * kick;
    const Tensor3 strain = 0.5 * (l + l.transpose());
    const Tensor3 spin = 0.5 * (l - l.transpose());
    const Tensor3 before = s.stress_half[i];
    dp_.update(s.stress_half[i], strain, spin, s.plastic_strain[i]);
    s.stress_rate[i] = kick > 0 ? Tensor3((s.stress_half[i] - before) / kick) : Tensor3::Zero();
    s.stress[i] = s.stress_half[i] + half * s.stress_rate[i];
  }
}

template class SoilModel<2>;
template class SoilModel<3>;

} // namespace caisson::sph
