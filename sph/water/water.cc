#include "sph/water/water.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sph/boundary/walls.h"
#include "sph/core/kernel_correction.h"
#include "sph/core/occluder.h"

namespace caisson::sph {

void WaterParameters::declare(ParameterVisitor& v) {
  v.real("reference_density", reference_density, "kg/m^3", Range::positive(),
         "Reference (intrinsic) density of water rho_f0");
  v.real("sound_speed", sound_speed, "m/s", Range::positive(),
         "Numerical speed of sound c_f at the reference density");
  v.real("gamma", gamma, "-", Range::open_closed(1.0, 10.0),
         "Exponent of the Tait equation of state");
  v.real("dynamic_viscosity", dynamic_viscosity, "Pa s", Range::non_negative(),
         "Dynamic viscosity mu of water (laminar term)");
  v.real("artificial_viscosity", artificial_viscosity, "-", Range::closed(0.0, 1.0),
         "Monaghan artificial-viscosity coefficient alpha");
  v.choice("density_diffusion", density_diffusion,
           {{"fourtakas", DensityDiffusion::fourtakas},
            {"molteni_colagrossi", DensityDiffusion::molteni_colagrossi},
            {"antuono", DensityDiffusion::antuono},
            {"none", DensityDiffusion::none}},
           "delta-SPH density diffusion: fourtakas (hydrostatic part removed, default), "
           "molteni_colagrossi (the paper's eq 25), antuono (Antuono et al. 2010: exact for "
           "linear density fields) or none");
  v.real("delta", delta, "-", Range::closed(0.0, 1.0), "delta-SPH coefficient delta_f");
  v.integer("shepard_interval", shepard_interval, Range::closed(0, 1e6),
            "Shepard density re-initialisation (eq 23) every N steps; 0 = never");
  v.flag("gradient_correction", gradient_correction,
         "Kernel gradient correction of the pressure term (Bonet & Lok 1999); removes the "
         "2.6% lattice normalisation error of the Wendland kernel at h/dx = 1.3");
  v.real("bulk_viscosity", bulk_viscosity, "-", Range::closed(0.0, 2.0),
         "Linear artificial bulk viscosity alpha_b: the viscous pressure -alpha_b rho c h div v "
         "in the pressure term (not in the pore pressure); damps compression (sound) waves, moves "
         "no mass, so does not drain a quasi-static excess pore pressure (stiff pore water, "
         "docs/caisson.md); 0 = off");
  v.flag("hydrostatic_split", hydrostatic_split,
         "Split the pressure term: the hydrostatic part (below the reference level) as an exact "
         "body force, only the excess p - p_h through the SPH pair sum; removes the background "
         "pressure's lattice instability and the ~1% hydrostatic error of the uncorrected "
         "gradient (for water with its free surface near the reference level, not a dam break)");
}

void WaterParameters::check() const {
  check_ranges(*this, "Water");
}

TaitEquationOfState::TaitEquationOfState(double rho0, double c0, double gamma)
    : rho0_(rho0)
    , inv_rho0_(1.0 / rho0)
    , c0_(c0)
    , gamma_(gamma)
    , b_(rho0 * c0 * c0 / gamma)
    , gamma7_(gamma == 7.0) {}

double TaitEquationOfState::density(double p) const {
  const double s = 1.0 + p / b_;
  return rho0_ * std::pow(s > 1e-6 ? s : 1e-6, 1.0 / gamma_);
}

double TaitEquationOfState::sound_speed(double rho) const {
  const double r = rho * inv_rho0_;
  if (gamma7_)
    return c0_ * r * r * r;
  return c0_ * std::pow(r, 0.5 * (gamma_ - 1.0));
}

void RateStatistics::merge(const RateStatistics& o) {
  if (o.max_signal_speed > max_signal_speed) {
    max_signal_speed = o.max_signal_speed;
    max_signal_particle = o.max_signal_particle;
  }
  if (o.max_acceleration > max_acceleration) {
    max_acceleration = o.max_acceleration;
    max_acceleration_particle = o.max_acceleration_particle;
  }
}

template <int dim>
WaterModel<dim>::WaterModel(const WaterParameters& params, const Vec<dim>& gravity,
                            double reference_level)
    : params_(params)
    , eos_(params.reference_density, params.sound_speed, params.gamma)
    , gravity_(gravity)
    , g_norm_(gravity.norm())
    , reference_level_(reference_level) {
  params_.check();
}

template <int dim>
void WaterModel<dim>::set_reference_level(double level) {
  if (!std::isfinite(level))
    throw std::invalid_argument("WaterModel: the reference level must be finite");
  reference_level_ = level;
}

template <int dim>
double WaterModel<dim>::depth(const Vec<dim>& x) const {
  if (g_norm_ == 0.0)
    return 0.0;
  const double height = -gravity_.dot(x) / g_norm_; // height along -g
  return std::max(0.0, reference_level_ - height);
}

template <int dim>
double WaterModel<dim>::hydrostatic_pressure(const Vec<dim>& x) const {
  const double gm = eos_.gamma();
  const double s = 1.0 + (gm - 1.0) / gm * eos_.rho0() * g_norm_ * depth(x) / eos_.b();
  return eos_.b() * (std::pow(s, gm / (gm - 1.0)) - 1.0);
}

template <int dim>
double WaterModel<dim>::hydrostatic_density(const Vec<dim>& x) const {
  const double gm = eos_.gamma();
  const double s = 1.0 + (gm - 1.0) / gm * eos_.rho0() * g_norm_ * depth(x) / eos_.b();
  return eos_.rho0() * std::pow(s, 1.0 / (gm - 1.0));
}

template <int dim>
void WaterModel<dim>::update_pressure(WaterPhase<dim>& w) const {
  const long np = static_cast<long>(w.size());
  const bool fourtakas = params_.density_diffusion == DensityDiffusion::fourtakas;
  const bool porous = !w.n.empty();
#pragma omp parallel for schedule(static)
  for (long i = 0; i < np; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double n = porous ? w.n[k] : 1.0;
    // intrinsic density: rho / n, or its own state (Mixture/pore_density = rate)
    const bool rate = porous && w.rate_pore_density();
    const double rho_i = rate ? w.rho_t[k] : w.rho[k] / n;
    const double p = eos_.pressure(rho_i);
    w.p[k] = p;
    w.c[k] = eos_.sound_speed(rho_i);
    // the pair sum's pressure: the excess over the hydrostatic state with the split
    const double p_pair = params_.hydrostatic_split ? p - hydrostatic_pressure(w.x[k]) : p;
    w.p_rho2[k] = p_pair / (rho_i * rho_i);
    if (porous) {
      w.rho_i[k] = rho_i;
      // the intrinsic mass of the particle's volume m / rho (m / n for rho~ = rho / n)
      w.m_i[k] = rate ? w.m[k] / w.rho[k] * rho_i : w.m[k] / n;
    }
    // The delta-SPH term diffuses the intrinsic density (less its hydrostatic part): diffusing
    // the apparent density n rho~ would smear the porosity jump at a soil surface.
    w.rho_diff[k] = fourtakas ? rho_i - hydrostatic_density(w.x[k]) : rho_i;
    if (porous)
      w.epwp[k] = p - hydrostatic_pressure(w.x[k]);
  }
}

namespace {

/// Mixture/pore_density = rate: adds -(rho~ / n) div(n v_f + (1 - n) v_s) to drho_t (after the
/// water's pair loop, which leaves the diffusion of rho~ there; nothing otherwise); `near`: some
/// particle uses the corrected continuity (L is then known).
template <int dim>
void add_pore_density_flux(const WaterParameters& params, WaterPhase<dim>& w,
                           const CellGrid<dim>& grid, const CellList<dim>& water_cells,
                           const WallPhase<dim>* walls, const CellList<dim>* wall_cells,
                           const WendlandC2<dim>& kernel, bool near) {
  // d rho~_a/dt += -(rho~_a / n_a) div u, u = n v_f + (1 - n) v_s, in the continuity sum's own
  // discretisation: the plain sum (1/rho_a) sum_b m_b (u_a - u_b) . grad W, or the renormalised
  // one sum_b V_b (u_a - u_b) . L_a grad W where the support is at least kMinCorrectedSupport
  // complete; renormalised next to a structure (as the continuity equation) and in the pores
  // wherever L is known (Antuono's term, the gradient correction: the plain sum's error on a
  // one-sided support, a soil surface, would be carried times 1 / n); in free water (n = 1) the
  // continuity equation's own choice, so that the rate is the continuity equation's there.
  // Nothing unless rho~ is a state and the soil's velocity is known (update_porosity).
  if (w.n.empty() || !w.rate_pore_density() || w.v_s.size() != w.size())
    return;
  const long np = static_cast<long>(w.size());
  const bool have_l = w.L.size() == w.size() && w.volume.size() == w.size() &&
                      (params.gradient_correction || near ||
                       (params.density_diffusion == DensityDiffusion::antuono && params.delta > 0));
  const auto flux = [&](std::size_t b) -> Vec<dim> {
    return w.n[b] * w.v[b] + (1.0 - w.n[b]) * w.v_s[b];
  };
  const Visibility<dim> vis = visibility<dim>(w, w);
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < np; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    const double na = w.n[a];
    const bool renorm = have_l && ((near && w.near[a]) || na < 0.999);
    const Mat<dim> Lc = renorm ? w.L[a] : Mat<dim>::Identity();
    const Vec<dim> ua = flux(a);
    double plain = 0.0, corrected = 0.0;
    double support = renorm ? w.volume[a] * kernel.w(0.0) : 0.0;
    const auto add = [&](double mass, double volume, const Vec<dim>& uab, const Vec<dim>& xab,
                         double r2) {
      const double f = kernel.f(std::sqrt(r2));
      plain += mass * uab.dot(xab) * f;
      if (renorm) {
        corrected += volume * uab.dot(Lc * (f * xab));
        support += volume * kernel.w(std::sqrt(r2));
      }
    };
    for_each_visible_neighbour(grid, water_cells, w.x[a], a, kernel.support2(), vis,
                               [&](int jb, const Vec<dim>& xab, double r2) {
                                 const auto b = static_cast<std::size_t>(jb);
                                 if (b != a)
                                   add(w.m[b], renorm ? w.volume[b] : 0.0, ua - flux(b), xab, r2);
                               });
    if (walls != nullptr) {
      const WallPhase<dim>& wl = *walls;
      for_each_neighbour(
          grid, *wall_cells, w.x[a], kernel.support2(),
          [&](int jw, const Vec<dim>& xab, double r2) {
            const auto b = static_cast<std::size_t>(jw);
            // the dummies' flux: the water's continuity velocity v_cont and the soil's velocity
            // at a with the wall's normal motion (slip) or the wall's velocity (no-slip), as
            // v_cont is made; the wall stands for the mixture of the particle's own porosity
            const Vec<dim>& n_w = wl.normal[b];
            const Vec<dim> vs = w.v_s[a];
            const Vec<dim> vs_w = wl.slip[b] == static_cast<char>(WallSlip::no_slip)
                                      ? wl.v_wall[b]
                                      : Vec<dim>(vs - (vs - wl.v_wall[b]).dot(n_w) * n_w);
            add(na * wl.m[b], wl.volume[b], ua - (na * wl.v_cont[b] + (1.0 - na) * vs_w), xab, r2);
          });
    }
    const double div_u =
        renorm && support >= kMinCorrectedSupport ? corrected : plain / w.rho[a]; // -div u
    w.drho_t[a] += (w.rho_t[a] / na) * div_u;
  }
}

} // namespace

template <int dim>
RateStatistics WaterModel<dim>::compute_rates(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                                              const CellList<dim>& water_cells,
                                              const WallPhase<dim>* walls,
                                              const CellList<dim>* wall_cells,
                                              const WendlandC2<dim>& kernel) const {
  const long n = static_cast<long>(w.size());
  const double h = kernel.h();
  const double eta2 = 0.01 * h * h;
  const double support2 = kernel.support2();
  const double alpha = params_.artificial_viscosity;
  const double nu4 = 4.0 * params_.dynamic_viscosity / params_.reference_density;
  const bool diffusion = params_.density_diffusion != DensityDiffusion::none && params_.delta > 0;
  const double ddt = 2.0 * params_.delta * h * params_.sound_speed;

  const Vec<dim>* x = w.x.data();
  const Vec<dim>* v = w.v.data();
  const double* m = w.m.data();
  const double* rho = w.rho.data();
  const double* prho2 = w.p_rho2.data();
  const double* c = w.c.data();
  const double* rho_diff = w.rho_diff.data();
  const bool porous = !w.n.empty();
  // The momentum terms use the intrinsic mass and density (m/n, rho/n): in the pores the water
  // obeys the pure-water equation in intrinsic variables (see water.h); the continuity
  // equation uses the apparent ones.  In pure water both are the same arrays.
  const double* mi = porous ? w.m_i.data() : m;
  const double* rhoi = porous ? w.rho_i.data() : rho;

  const bool kgc = params_.gradient_correction;
  const bool antuono = diffusion && params_.density_diffusion == DensityDiffusion::antuono;
  const bool near = prepare_corrections(w, grid, water_cells, walls, wall_cells, kernel);
  if (params_.bulk_viscosity > 0)
    add_bulk_viscosity(w, grid, water_cells, walls, wall_cells, kernel);
  const Mat<dim>* L = w.L.data();
  const Vec<dim>* grad_rho = w.grad_rho.data();

  const Visibility<dim> vis = visibility<dim>(w, w);
  RateStatistics stats;
#pragma omp parallel
  {
    RateStatistics local;
#pragma omp for schedule(static) nowait
    for (long ia = 0; ia < n; ++ia) {
      const auto a = static_cast<std::size_t>(ia);
      const Vec<dim> xa = x[a];
      const Vec<dim> va = v[a];
      const double rhoa = rhoi[a];
      const double na = porous ? w.n[a] : 1.0;
      const double pa = prho2[a], ca = c[a], rha = rho_diff[a];
      // d(n rho~) = n d(rho~) at fixed n; between pore-water particles only the fraction
      // pore_diffusion_ of the term (see set_pore_diffusion_factor)
      const bool pore_a = porous && w.n[a] < 0.999;
      const double ddt_a = porous ? ddt * w.n[a] : ddt;
      const Mat<dim> La = kgc ? L[a] : Mat<dim>::Identity();
      Vec<dim> acc = Vec<dim>::Zero();
      Vec<dim> acc_p = Vec<dim>::Zero(); // the pressure terms alone (a mixture's soil uses them)
      double drho = 0.0, ddiff = 0.0;    // the continuity sum and the density diffusion
      // next to a structure: -div v = L_a sum_b V_b (v_a - v_b) . grad W (exact for linear v)
      const bool near_a = near && w.near[a];
      const Mat<dim> Lc = near_a ? L[a] : Mat<dim>::Identity();
      double div = 0.0;
      double support = near_a ? w.volume[a] * kernel.w(0.0) : 0.0; // sum V W, self included

      for_each_visible_neighbour(
          grid, water_cells, xa, a, support2, vis, [&](int jb, const Vec<dim>& xab, double r2) {
            const auto b = static_cast<std::size_t>(jb);
            if (b == a)
              return;
            const double f = kernel.f(std::sqrt(r2));
            const Vec<dim> vab = va - v[b];
            const double vx = vab.dot(xab);
            const double inv_r2e = 1.0 / (r2 + eta2);
            const double mb = mi[b];
            const double rhob = rhoi[b];
            drho += m[b] * vx * f;
            if (near_a) {
              div += w.volume[b] * vab.dot(Lc * (f * xab));
              support += w.volume[b] * kernel.w(std::sqrt(r2));
            }
            if (diffusion) {
              const double scale = (pore_a || (porous && w.n[b] < 0.999)) ? pore_diffusion_ : 1.0;
              double d = (rha - rho_diff[b]) * r2 * inv_r2e;
              if (antuono) // remove the linear part: Psi . x_ab / 2
                d -= 0.5 * (grad_rho[a] + grad_rho[b]).dot(xab);
              ddiff += scale * ddt_a * (mb / rhob) * d * f;
            }
            double pi = 0.0;
            if (vx < 0.0) {
              const double mu = h * vx * inv_r2e;
              pi = -alpha * (ca + c[b]) * mu / (rhoa + rhob);
            }
            const double lam = nu4 * r2 * f * inv_r2e / (rhoa + rhob);
            acc += mb * (lam * vab - (pi * f) * xab);
            if (kgc)
              acc_p -= mb * ((pa * La + prho2[b] * L[b]) * (f * xab));
            else
              acc_p -= (mb * (pa + prho2[b]) * f) * xab;
          });

      if (walls != nullptr) {
        const WallPhase<dim>& wl = *walls;
        for_each_neighbour(grid, *wall_cells, xa, support2,
                           [&](int jw, const Vec<dim>& xab, double r2) {
                             const auto b = static_cast<std::size_t>(jw);
                             const double f = kernel.f(std::sqrt(r2));
                             const double mb = wl.m[b];
                             const double rhob = wl.rho[b];
                             // continuity with the dummies' velocity (v_cont); the wall stands for
                             // the mixture next to it, of the particle's own porosity
                             drho += na * mb * (va - wl.v_cont[b]).dot(xab) * f;
                             if (near_a) {
                               div += wl.volume[b] * (va - wl.v_cont[b]).dot(Lc * (f * xab));
                               support += wl.volume[b] * kernel.w(std::sqrt(r2));
                             }
                             const Vec<dim> vab = va - wl.v_visc[b];
                             const double vx = vab.dot(xab);
                             const double inv_r2e = 1.0 / (r2 + eta2);
                             double pi = 0.0;
                             if (vx < 0.0) {
                               const double mu = h * vx * inv_r2e;
                               pi = -alpha * (ca + wl.c[b]) * mu / (rhoa + rhob);
                             }
                             const double lam = nu4 * r2 * f * inv_r2e / (rhoa + rhob);
                             acc += mb * (lam * vab - (pi * f) * xab);
                             if (kgc)
                               acc_p -= ((mb * (pa + wl.p_rho2[b])) * f) * (La * xab);
                             else
                               acc_p -= (mb * (pa + wl.p_rho2[b]) * f) * xab;
                           });
      }

      // The split's hydrostatic part: -grad p_h / rho~ = -(rho_h / rho~) g below the reference
      // level (p_h = 0 above it).
      if (params_.hydrostatic_split && depth(xa) > 0)
        acc_p -= (hydrostatic_density(xa) / rhoa) * gravity_;
      acc += acc_p + gravity_;
      if (porous)
        w.a_p[a] = acc_p;
      w.a[a] = acc;
      // The renormalised divergence only where the support is at least kMinCorrectedSupport
      // complete: where the structure and a free surface both cut it, L is ill-conditioned and
      // the plain sum (which sees no neighbours, so no motion, beyond the free surface) is kept.
      w.drho[a] = (near_a && support >= kMinCorrectedSupport ? rho[a] * div : drho) + ddiff;
      if (porous && w.rate_pore_density()) // rate: the diffusion of rho~ (ddiff is it times n)
        w.drho_t[a] = ddiff / na;

      local.observe(static_cast<int>(a), ca + va.norm(), acc.norm());
    }
#pragma omp critical
    stats.merge(local);
  }
  add_pore_density_flux(params_, w, grid, water_cells, walls, wall_cells, kernel, near);
  return stats;
}

template <int dim>
bool WaterModel<dim>::prepare_corrections(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                                          const CellList<dim>& water_cells,
                                          const WallPhase<dim>* walls,
                                          const CellList<dim>* wall_cells,
                                          const WendlandC2<dim>& kernel) const {
  const bool diffusion = params_.density_diffusion != DensityDiffusion::none && params_.delta > 0;
  const bool antuono = diffusion && params_.density_diffusion == DensityDiffusion::antuono;
  // Next to a structure: the continuity equation with the renormalised divergence
  // (set_corrected_continuity_near_structure), which needs L.
  const bool near = corrected_near_ && w.near.size() == w.size() &&
                    std::find(w.near.begin(), w.near.end(), 1) != w.near.end();
  if (antuono) // L and the density gradient in one pass
    compute_density_gradient(w, grid, water_cells, walls, wall_cells, kernel);
  else if (params_.gradient_correction || near)
    compute_gradient_correction(w, grid, water_cells, walls, wall_cells, kernel);
  return near;
}

template <int dim>
void WaterModel<dim>::compute_gradient_correction(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                                                  const CellList<dim>& water_cells,
                                                  const WallPhase<dim>* walls,
                                                  const CellList<dim>* wall_cells,
                                                  const WendlandC2<dim>& kernel) const {
  std::fill(w.L.begin(), w.L.end(), Mat<dim>::Zero());
  w.volume.resize(w.size());
  for (std::size_t b = 0; b < w.size(); ++b)
    w.volume[b] = w.m[b] / w.rho[b];
  add_correction_moments(w.L, w.x, grid, water_cells, w.volume.data(), kernel,
                         visibility<dim>(w, w));
  if (walls != nullptr)
    add_correction_moments(w.L, w.x, grid, *wall_cells, walls->volume.data(), kernel);
  invert_correction(w.L);
}

template <int dim>
void WaterModel<dim>::add_bulk_viscosity(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                                         const CellList<dim>& water_cells,
                                         const WallPhase<dim>* walls,
                                         const CellList<dim>* wall_cells,
                                         const WendlandC2<dim>& kernel) const {
  // (div v)_a = -(1/rho_a) [sum_b m_b v_ab . grad W + walls], the plain continuity sum (with the
  // apparent mass and density, as the continuity equation): in a mixture the water's own
  // divergence, which in an undrained sound wave is the skeleton's as well.
  const long n = static_cast<long>(w.size());
  const double h = kernel.h();
  const double alpha_b = params_.bulk_viscosity;
  const bool porous = !w.n.empty();
  const Visibility<dim> vis = visibility<dim>(w, w);
  // The pass reads positions, velocities, masses and densities only, so each particle's
  // p_rho2 can take its q at once.
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    const Vec<dim> xa = w.x[a], va = w.v[a];
    const double na = porous ? w.n[a] : 1.0;
    double sum = 0.0;
    for_each_visible_neighbour(grid, water_cells, xa, a, kernel.support2(), vis,
                               [&](int jb, const Vec<dim>& xab, double r2) {
                                 const auto b = static_cast<std::size_t>(jb);
                                 if (b != a)
                                   sum += w.m[b] * (va - w.v[b]).dot(xab) * kernel.f(std::sqrt(r2));
                               });
    if (walls != nullptr)
      for_each_neighbour(
          grid, *wall_cells, xa, kernel.support2(), [&](int jw, const Vec<dim>& xab, double r2) {
            const auto b = static_cast<std::size_t>(jw);
            sum += na * walls->m[b] * (va - walls->v_cont[b]).dot(xab) * kernel.f(std::sqrt(r2));
          });
    const double div = -sum / w.rho[a];
    const double rho_i = w.intrinsic_density(a);
    const double q = -alpha_b * rho_i * w.c[a] * h * div;
    w.p_rho2[a] += q / (rho_i * rho_i);
  }
}

template <int dim>
void WaterModel<dim>::compute_density_gradient(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                                               const CellList<dim>& water_cells,
                                               const WallPhase<dim>* walls,
                                               const CellList<dim>* wall_cells,
                                               const WendlandC2<dim>& kernel) const {
  // <grad rho>_a = L_a sum_b V_b (rho_b - rho_a) grad_a W_ab over the water and the walls, of the
  // density the diffusion acts on (rho_diff: the intrinsic density in a mixture), in one pass
  // with the correction L_a itself (the moments of add_correction_moments and invert_correction,
  // the same sums in the same order, so the same L as compute_gradient_correction gives).
  const long n = static_cast<long>(w.size());
  w.grad_rho.resize(w.size());
  w.L.resize(w.size());
  w.volume.resize(w.size());
#pragma omp parallel for schedule(static)
  for (long bb = 0; bb < n; ++bb)
    w.volume[static_cast<std::size_t>(bb)] =
        w.m[static_cast<std::size_t>(bb)] / w.rho[static_cast<std::size_t>(bb)];
  const double* rho_diff = w.rho_diff.data();
  const Visibility<dim> vis = visibility<dim>(w, w);
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    const double rha = rho_diff[a];
    Vec<dim> g = Vec<dim>::Zero();
    Mat<dim> moments = Mat<dim>::Zero();
    for_each_visible_neighbour(grid, water_cells, w.x[a], a, kernel.support2(), vis,
                               [&](int jb, const Vec<dim>& xab, double r2) {
                                 const auto b = static_cast<std::size_t>(jb);
                                 const double f = kernel.f(std::sqrt(r2));
                                 moments += correction_moment<dim>(w.volume[b] * f, xab);
                                 g += (w.volume[b] * (rho_diff[b] - rha) * f) * xab;
                               });
    // M_a summed into a zeroed matrix phase by phase, as compute_gradient_correction does
    Mat<dim> m = Mat<dim>::Zero();
    m += moments;
    // The wall dummies carry the (intrinsic) density extrapolated from the water, which continues
    // the hydrostatic gradient into the wall (rho_diff is that density for Antuono's term).
    if (walls != nullptr) {
      Mat<dim> wall_moments = Mat<dim>::Zero();
      for_each_neighbour(grid, *wall_cells, w.x[a], kernel.support2(),
                         [&](int jw, const Vec<dim>& xab, double r2) {
                           const auto b = static_cast<std::size_t>(jw);
                           const double f = kernel.f(std::sqrt(r2));
                           wall_moments += correction_moment<dim>(walls->volume[b] * f, xab);
                           g += (walls->volume[b] * (walls->rho[b] - rha) * f) * xab;
                         });
      m += wall_moments;
    }
    w.L[a] = inverted_correction<dim>(m);
    w.grad_rho[a] = w.L[a] * g;
  }
}

template <int dim>
void WaterModel<dim>::shepard_filter(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                                     const CellList<dim>& water_cells,
                                     const WendlandC2<dim>& kernel) const {
  const long n = static_cast<long>(w.size());
  std::vector<double> filtered(w.size());
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    double num = 0.0, den = 0.0;
    for_each_visible_neighbour(grid, water_cells, w.x[a], a, kernel.support2(),
                               visibility<dim>(w, w), [&](int jb, const Vec<dim>&, double r2) {
                                 const auto b = static_cast<std::size_t>(jb);
                                 const double wab = kernel.w(std::sqrt(r2));
                                 num += w.m[b] * wab;
                                 den += w.m[b] / w.rho[b] * wab;
                               });
    filtered[a] = den > 0 ? num / den : w.rho[a];
  }
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    w.rho_half[a] += filtered[a] - w.rho[a];
    w.rho[a] = filtered[a];
  }
}

template <int dim>
void pore_density_kick(WaterPhase<dim>& w, double dt_prev, double dt) {
  if (!w.rate_pore_density())
    return;
  const double kick = 0.5 * (dt_prev + dt);
  for (std::size_t k = 0; k < w.size(); ++k)
    w.rho_t_half[k] += kick * w.drho_t[k];
}

template <int dim>
void pore_density_drift(WaterPhase<dim>& w, double dt) {
  if (!w.rate_pore_density())
    return;
  const double half = 0.5 * dt;
  for (std::size_t k = 0; k < w.size(); ++k)
    w.rho_t[k] = w.rho_t_half[k] + half * w.drho_t[k];
}

template <int dim>
double free_water_level(const WaterPhase<dim>& w, double lower, double upper, double taper,
                        double bottom) {
  if (!(lower < upper) || !(taper >= 0))
    throw std::invalid_argument("free_water_level: needs lower < upper and taper >= 0");
  double area = 0.0;
  for (std::size_t a = 0; a < w.size(); ++a) {
    const double x = w.x[a][0];
    const double outside = std::max(lower - x, x - upper);
    const double weight =
        outside <= 0 ? 1.0 : (taper > 0 ? std::max(0.0, 1.0 - outside / taper) : 0.0);
    if (weight > 0)
      area += weight * w.m[a] / w.rho[a];
  }
  return bottom + area / (upper - lower + taper);
}

template class WaterModel<2>;
template class WaterModel<3>;
template void pore_density_kick(WaterPhase<2>&, double, double);
template void pore_density_kick(WaterPhase<3>&, double, double);
template void pore_density_drift(WaterPhase<2>&, double);
template void pore_density_drift(WaterPhase<3>&, double);
template double free_water_level(const WaterPhase<2>&, double, double, double, double);
template double free_water_level(const WaterPhase<3>&, double, double, double, double);

} // namespace caisson::sph
