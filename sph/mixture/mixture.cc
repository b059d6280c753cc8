#include "sph/mixture/mixture.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "sph/boundary/walls.h"
#include "sph/core/occluder.h"

namespace caisson::sph {

namespace {

/// Divides the weights of row[first ..] by `sum`: the normalisation of a Shepard interpolant
/// (a negative sum gives the soil half of a drag row its negative weights).
void normalise(std::vector<DragEntry>& row, std::size_t first, double sum) {
  for (std::size_t e = first; e < row.size(); ++e)
    row[e].weight /= sum;
}

} // namespace

void MixtureParameters::declare(ParameterVisitor& v) {
  v.real("hydraulic_conductivity", hydraulic_conductivity, "m/s", Range::positive(),
         "Hydraulic conductivity k of the soil (Darcy drag, eq 7)");
  v.choice("drag", drag,
           {{"implicit", DragIntegration::implicit}, {"explicit", DragIntegration::explicit_}},
           "Drag integration: implicit (stable for any step) or explicit (the paper's; limits "
           "the step by the drag relaxation time)");
  v.real("solver_tolerance", solver_tolerance, "-", Range::open(0.0, 1e-2),
         "Relative residual of the implicit drag solve");
  v.choice("drag_solver", drag_solver,
           {{"cg", DragSolver::cg}, {"dual", DragSolver::dual}, {"direct", DragSolver::direct}},
           "Linear solver of the implicit drag: dual (default) or cg, both conjugate gradients; cg "
           "(preconditioned by "
           "drag_preconditioner on the velocities of both phases; set drag_block_overlap = 0 "
           "with it), dual (on the drag impulses of the soil rows, the Schur complement (kick "
           "D)^-1 + B M^-1 B^T, whose condition does not grow as k falls; half cg's time at the "
           "caisson scene's size), or direct (sparse LDL^T of the assembled "
           "matrix, exact; 6-7 times slower than cg with jacobi at the caisson scene's size, "
           "docs/performance.md)");
  v.choice("drag_preconditioner", drag_preconditioner,
           {{"block", DragPreconditioner::block}, {"jacobi", DragPreconditioner::jacobi}},
           "Preconditioner of the cg drag solve: block (block Jacobi over cells of "
           "drag_block_size particle spacings, both phases together, each block factorised "
           "exactly; far fewer iterations, docs/performance.md) or jacobi (the diagonal)");
  v.real("drag_block_size", drag_block_size, "particle spacings", Range::closed(0.5, 4.0),
         "Edge of the block preconditioner's cells (2: 2 x 2 cells of both phases in 2D)");
  v.real("drag_block_overlap", drag_block_overlap, "particle spacings", Range::closed(0.0, 2.0),
         "Overlap of the block preconditioner's cells: every unknown joins each cell whose box "
         "grown by this much on every side holds it (additive Schwarz); 0 = disjoint blocks "
         "(block Jacobi).  With cg an overlap pays only for very small k (1e-9 m/s, after "
         "excavation); with dual (kept blocks) it pays at every k: docs/performance.md");
  v.choice("drag_initial_guess", drag_initial_guess,
           {{"previous", DragInitialGuess::previous}, {"galerkin", DragInitialGuess::galerkin}},
           "Initial guess of the cg drag solve: previous (the kicked velocities plus the previous "
           "step's drag acceleration) or galerkin (the energy-norm best combination of that and "
           "the preconditioned right-hand side, two operator products more per step; fewer "
           "iterations for very small k, not at the default k: docs/performance.md)");
  v.integer("drag_preconditioner_reuse", drag_preconditioner_reuse, Range::closed(1, 1000),
            "Steps for which the dual drag solve keeps its block preconditioner before it "
            "rebuilds it (sooner when the soil particles are reordered, removed or added, and "
            "after a checkpoint); 1 = every step.  A kept preconditioner changes the iterations, "
            "not the tolerance of the answer (docs/performance.md)");
  v.integer("max_iterations", max_iterations, Range::closed(1, 1e6),
            "Largest number of iterations of the implicit drag solve");
  v.real("min_water_completeness", min_water_completeness, "-", Range::closed(0.0, 1.0),
         "Lower bound of the water's kernel sum Omega = sum V W in the porosity n = 1 - S / "
         "Omega (0 = none); keeps sparse water next to lone soil particles from a false porosity");
  v.choice("porosity_interpolation", porosity_interpolation,
           {{"shepard", PorosityInterpolation::shepard},
            {"kernel_ratio", PorosityInterpolation::kernel_ratio}},
           "The porosity at the water particles: shepard (the soil's Shepard-averaged solid "
           "fraction times its share of the support; independent of the offset of the two "
           "lattices) or kernel_ratio (n = 1 - S / Omega, the ratio of the two kernel sums, "
           "which ripples as the water moves through the soil lattice)");
  v.real("soil_occupancy", soil_occupancy, "-", Range::open_closed(0.0, 1.0),
         "shepard porosity: the soil's kernel sum over the water's at which the soil fills the "
         "support (below it the solid fraction fades to the free water's 0); under the "
         "lattice-offset ripple of the kernel sums (1.2% at h/dx = 1.3)");
  v.real("min_porosity", min_porosity, "-", Range::open(0.0, 1.0),
         "Lower bound of the porosity interpolated at the water particles");
  v.real("drag_factor", drag_factor, "-", Range::open_closed(0.0, 2.0),
         "Explicit drag: dt <= factor * the drag relaxation time");
  v.real("pore_water_diffusion", pore_water_diffusion, "-", Range::closed(0.0, 1.0),
         "Fraction of the delta-SPH density diffusion kept between pore-water particles (it "
         "drains the pore pressure without drag; 0 = off in the soil)");
  v.flag("porosity_truncation", porosity_truncation,
         "The water's porosity sums skip the particle pairs a structure hides (true, as the other "
         "pair sums) or take every neighbour (false: no jump of the porosity, and so of the pore "
         "pressure, when a structure corner passes between a soil particle and its water partner; "
         "needed for stiff pore water, docs/caisson.md)");
  v.choice("pore_density", pore_density,
           {{"ratio", PoreDensity::ratio}, {"rate", PoreDensity::rate}},
           "The pore water's intrinsic density: ratio (rho / n, the water's apparent density over "
           "the porosity interpolated from the soil, the paper's) or rate (integrated from the "
           "mixture's storage equation d rho~/dt = -(rho~/n) div(n v_f + (1 - n) v_s), so the pore "
           "pressure does not follow the interpolation error of n).  rate is experimental: on the "
           "caisson it reads -1.4 MPa under the blade and its soil surface rings "
           "(docs/caisson.md, stiff pore water); use ratio");
}

void MixtureParameters::check() const {
  check_ranges(*this, "Mixture");
  if (drag_solver == DragSolver::dual && drag_initial_guess == DragInitialGuess::galerkin)
    throw InputError("Parameter 'Mixture/drag_initial_guess' = galerkin applies to "
                     "Mixture/drag_solver = cg only (dual starts from the previous step's drag "
                     "forces); allowed with dual: previous.");
  if (drag_solver == DragSolver::dual && drag_preconditioner == DragPreconditioner::jacobi)
    throw InputError("Parameter 'Mixture/drag_preconditioner' = jacobi applies to "
                     "Mixture/drag_solver = cg only (dual uses blocks of drag_block_size); "
                     "allowed with dual: block.");
}

template <int dim>
void MixtureModel<dim>::set_particle_spacing(double dx) {
  if (!(dx > 0))
    throw std::invalid_argument("MixtureModel: the particle spacing must be positive");
  particle_spacing_ = dx;
}

template <int dim>
MixtureModel<dim>::MixtureModel(const MixtureParameters& params, double grain_density,
                                double water_density, double gravity)
    : params_(params)
    , grain_density_(grain_density)
    , water_density_(water_density)
    , gravity_(gravity) {
  params_.check();
}

template <int dim>
void MixtureModel<dim>::update_porosity(WaterPhase<dim>& water, const SoilPhase<dim>& soil,
                                        const CellGrid<dim>& grid, const CellList<dim>& water_cells,
                                        const CellList<dim>& soil_cells,
                                        const WendlandC2<dim>& kernel) const {
  const double inv_rho_s = 1.0 / grain_density_;
  const double n_min = params_.min_porosity;
  const long n = static_cast<long>(water.size());
  // Without the truncation (porosity_truncation = false) the visibility has no occluder.
  Visibility<dim> soil_vis = visibility<dim>(water, soil),
                  water_vis = visibility<dim>(water, water);
  if (!params_.porosity_truncation)
    soil_vis.occluder = water_vis.occluder = nullptr;
  // PoreDensity::rate: the soil's velocity at the water particles (the mixture's volume flux)
  const bool rate = params_.pore_density == PoreDensity::rate;
  water.v_s.resize(rate ? water.size() : 0);
  compute_volumes(soil, water);
  const double* soil_volume = soil_volume_.data();
  const double* water_volume = water_volume_.data();
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    double solid = 0.0, space = 0.0, soil_space = 0.0;
    Vec<dim> soil_velocity = Vec<dim>::Zero();
    for_each_visible_neighbour(grid, soil_cells, water.x[a], a, kernel.support2(), soil_vis,
                               [&](int ji, const Vec<dim>&, double r2) {
                                 const auto i = static_cast<std::size_t>(ji);
                                 const double wk = kernel.w(std::sqrt(r2));
                                 solid += soil.m[i] * inv_rho_s * wk;
                                 soil_space += soil_volume[i] * wk;
                                 if (rate)
                                   soil_velocity += (soil_volume[i] * wk) * soil.v[i];
                               });
    // rate: the soil's Shepard-interpolated velocity (0 without soil, where n = 1 gives it no
    // weight).  (The nearest soil particle's velocity instead was noisier: docs/caisson.md.)
    if (rate)
      water.v_s[a] = soil_space > 0 ? Vec<dim>(soil_velocity / soil_space) : Vec<dim>::Zero();
    for_each_visible_neighbour(grid, water_cells, water.x[a], a, kernel.support2(), water_vis,
                               [&](int jb, const Vec<dim>&, double r2) {
                                 const auto b = static_cast<std::size_t>(jb);
                                 space += water_volume[b] * kernel.w(std::sqrt(r2));
                               });
    // n = 1 - S / Omega: the solid volume over the volume the water particles fill, so that a
    // wall or a free surface, which truncates both sums alike, leaves n at the soil's value.
    // Omega is bounded below by min_water_completeness: where the water is sparse (a cavity, a
    // splash next to a lone soil particle) the ratio S / Omega has no meaning and would give a
    // false, arbitrarily small porosity (and so an arbitrarily large intrinsic density); a
    // flat wall or free surface leaves Omega near 0.5 or above, so the bound does not act there.
    const double omega = std::max(space, params_.min_water_completeness);
    if (space <= 0 || solid <= 0) {
      water.n[a] = 1.0;
    } else if (params_.porosity_interpolation == PorosityInterpolation::kernel_ratio) {
      water.n[a] = std::clamp(1.0 - solid / omega, n_min, 1.0);
    } else {
      // shepard: the soil's solid fraction Shepard-averaged over its particles, times the
      // soil's share of the support, full (1) once its kernel sum reaches soil_occupancy of the
      // water's.  S / Omega itself follows the offset of the water lattice from the soil
      // lattice (the Wendland sum at h/dx = 1.3 is 1.2% lower half a spacing off a lattice
      // node), so water flowing through the skeleton saw a porosity ripple of 0.0035 per
      // half spacing, a pressure K_f dn / n (docs/validation.md).
      const double occupancy = std::min(1.0, soil_space / (params_.soil_occupancy * omega));
      water.n[a] = std::clamp(1.0 - occupancy * solid / soil_space, n_min, 1.0);
    }
  }
}

template <int dim>
void MixtureModel<dim>::compute_pore_pressure(SoilPhase<dim>& soil, const WaterPhase<dim>& water,
                                              const CellGrid<dim>& grid,
                                              const CellList<dim>& water_cells,
                                              const CellList<dim>& soil_cells,
                                              const WendlandC2<dim>& kernel,
                                              const WaterModel<dim>& water_model) {
  const std::size_t ns = soil.size();
  const long nsl = static_cast<long>(ns);
  soil.resize_fields(true);
  const double inv_rho_s = 1.0 / grain_density_;
  const double drag_coefficient = water_density_ * gravity_ / params_.hydraulic_conductivity;
  const int n_threads = omp_get_max_threads();
  drag_.begin(ns, water.size(), n_threads);
  compute_volumes(soil, water);
  const double* soil_volume = soil_volume_.data();
  const double* water_volume = water_volume_.data();
#pragma omp parallel num_threads(n_threads)
  {
    const int thread = omp_get_thread_num();
    std::vector<DragEntry> row;
    row.reserve(128);
#pragma omp for schedule(static)
    for (long ii = 0; ii < nsl; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Vec<dim> xi = soil.x[i];
      const double vi = soil.m[i] / soil.rho[i];
      // eqs 14 and 16: the soil's porosity from its density
      const double ni = std::clamp(1.0 - soil.rho[i] * inv_rho_s, 0.0, 1.0);
      double s0 = 0.0, sp = 0.0;
      Vec<dim> force = Vec<dim>::Zero();
      row.clear();
      // water neighbours: pore pressure, the water's pressure force, and the water half of the
      // drag row
      for_each_visible_neighbour(grid, water_cells, xi, i, kernel.support2(),
                                 visibility<dim>(soil, water),
                                 [&](int ja, const Vec<dim>&, double r2) {
                                   const auto a = static_cast<std::size_t>(ja);
                                   const double w = kernel.w(std::sqrt(r2));
                                   const double va = water_volume[a];
                                   s0 += va * w;
                                   sp += va * water.p[a] * w;
                                   // rho~ a_p = -grad p~: the water's own estimate of the gradient
                                   force += (va * w * water.rho_i[a]) * water.a_p[a];
                                   row.push_back({static_cast<int>(ns) + ja, va * w});
                                 });
      const double p_i = s0 > 0 ? sp / s0 : 0.0;
      soil.pore_pressure[i] = p_i;
      soil.epwp[i] = p_i - water_model.hydrostatic_pressure(xi);
      soil.porosity[i] = ni;
      // grad p~ at the soil particle: the Shepard average of the water's own pressure-gradient
      // estimate (-rho~ times its pressure acceleration), so that the skeleton takes exactly its
      // share (1 - n) : n of the pressure forces the water's symmetric form applies, free
      // surfaces and walls included.
      soil.grad_p[i] = s0 > 0 ? Vec<dim>(-force / s0) : Vec<dim>(Vec<dim>::Zero());
      if (s0 <= 0.0) // a dry soil particle has no drag
        continue;
      normalise(row, 0, s0);
      // soil neighbours (self included): the soil half of the row, with negative weights
      const std::size_t first_soil = row.size();
      double soil_sum = 0.0;
      for_each_visible_neighbour(grid, soil_cells, xi, i, kernel.support2(),
                                 visibility<dim>(soil, soil),
                                 [&](int jj, const Vec<dim>&, double r2) {
                                   const auto j = static_cast<std::size_t>(jj);
                                   const double w = soil_volume[j] * kernel.w(std::sqrt(r2));
                                   soil_sum += w;
                                   row.push_back({jj, w});
                                 });
      normalise(row, first_soil, -soil_sum);
      // eq 7: D_i = V_i C_i, C = n^2 rho~_f g / k
      drag_.set_soil_row(thread, i, row, vi * ni * ni * drag_coefficient);
    }
  }
  drag_.finish();
  report_.relaxation_time = drag_.relaxation_time(soil.m, water.m);
  report_.pairs = drag_.n_entries();
}

template <int dim>
void MixtureModel<dim>::compute_volumes(const SoilPhase<dim>& soil,
                                        const WaterPhase<dim>& water) const {
  soil_volume_.resize(soil.size());
  water_volume_.resize(water.size());
  const long ns = static_cast<long>(soil.size()), nw = static_cast<long>(water.size());
#pragma omp parallel
  {
#pragma omp for schedule(static) nowait
    for (long i = 0; i < ns; ++i)
      soil_volume_[static_cast<std::size_t>(i)] =
          soil.m[static_cast<std::size_t>(i)] / soil.rho[static_cast<std::size_t>(i)];
#pragma omp for schedule(static)
    for (long a = 0; a < nw; ++a)
      water_volume_[static_cast<std::size_t>(a)] =
          water.m[static_cast<std::size_t>(a)] / water.rho[static_cast<std::size_t>(a)];
  }
}

template <int dim>
void MixtureModel<dim>::add_interaction(SoilPhase<dim>& soil, WaterPhase<dim>& water) const {
  const std::size_t ns = soil.size(), nw = water.size();
  const long nsl = static_cast<long>(ns);
  const double inv_rho_s = 1.0 / grain_density_;
  // eq 18: -(1 - n_i) grad p~ / rho_i = -grad p~ / rho~_s
#pragma omp parallel for schedule(static)
  for (long ii = 0; ii < nsl; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    soil.a[i] -= inv_rho_s * soil.grad_p[i];
  }
  if (params_.drag == DragIntegration::explicit_) {
    // Explicit drag at the predicted velocities: F = -B^T D B v.
    std::vector<Vec<dim>> x(ns + nw), y(ns + nw);
    for (std::size_t i = 0; i < ns; ++i)
      x[i] = soil.v[i];
    for (std::size_t a = 0; a < nw; ++a)
      x[ns + a] = water.v[a];
    drag_.apply(x, y);
    for (std::size_t i = 0; i < ns; ++i)
      soil.a[i] -= y[i] / soil.m[i];
    for (std::size_t a = 0; a < nw; ++a)
      water.a[a] -= y[ns + a] / water.m[a];
  }
}

template <int dim>
void MixtureModel<dim>::solve_drag(SoilPhase<dim>& soil, WaterPhase<dim>& water, double kick) {
  if (params_.drag != DragIntegration::implicit || kick <= 0)
    return;
  const std::size_t ns = soil.size(), nw = water.size(), n = ns + nw;
  std::vector<double> mass(n);
  std::vector<Vec<dim>> b(n), u(n), start(n);
  for (std::size_t i = 0; i < ns; ++i) {
    mass[i] = soil.m[i];
    start[i] = soil.v_half[i];
  }
  for (std::size_t a = 0; a < nw; ++a) {
    mass[ns + a] = water.m[a];
    start[ns + a] = water.v_half[a];
  }
  // The previous step's drag acceleration is the initial guess: in a quasi-steady Darcy flow it
  // is nearly this step's.  (The dual solve starts from the previous drag forces instead and
  // sets u itself.)
  const bool warm = params_.drag_solver != DragSolver::dual && soil.a_drag.size() == ns &&
                    water.a_drag.size() == nw;
  Vec<dim> momentum = Vec<dim>::Zero();
  double total_mass = 0.0, b_squared = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    b[k] = mass[k] * start[k];
    momentum += b[k];
    total_mass += mass[k];
    const Vec<dim> guess =
        warm ? (k < ns ? soil.a_drag[k] : water.a_drag[k - ns]) : Vec<dim>(Vec<dim>::Zero());
    u[k] = start[k] + kick * guess;
  }
  for (std::size_t k = 0; k < n; ++k)
    b_squared += b[k].dot(b[k]);
  const double b_norm = std::max(std::sqrt(b_squared), 1e-300);
  const CgResult result = params_.drag_solver == DragSolver::dual
                              ? solve_drag_dual(soil, mass, kick, b, u, b_norm)
                              : solve_drag_system(soil, water, mass, kick, b, u, b_norm);
  // Restore the total momentum exactly (the drag exchanges momentum, it creates none).
  Vec<dim> after = Vec<dim>::Zero();
  for (std::size_t k = 0; k < n; ++k)
    after += mass[k] * u[k];
  const Vec<dim> shift = (momentum - after) / total_mass;
  soil.a_drag.resize(ns);
  water.a_drag.resize(nw);
  // New half-level velocities; the drag's share of the acceleration feeds the prediction.
  for (std::size_t i = 0; i < ns; ++i) {
    soil.v_half[i] = u[i] + shift;
    soil.a_drag[i] = (soil.v_half[i] - start[i]) / kick;
    soil.a[i] += soil.a_drag[i];
  }
  for (std::size_t a = 0; a < nw; ++a) {
    water.v_half[a] = u[ns + a] + shift;
    water.a_drag[a] = (water.v_half[a] - start[ns + a]) / kick;
    water.a[a] += water.a_drag[a];
  }
  report_.iterations = result.iterations;
  report_.residual = result.residual_norm / b_norm;
}

template <int dim>
CgResult MixtureModel<dim>::solve_drag_system(const SoilPhase<dim>& soil,
                                              const WaterPhase<dim>& water,
                                              const std::vector<double>& mass, double kick,
                                              const std::vector<Vec<dim>>& b,
                                              std::vector<Vec<dim>>& u, double b_norm) {
  if (params_.drag_solver == DragSolver::direct) {
    drag_.solve_direct(mass, kick, b, u);
    return {1, drag_.residual_norm(mass, kick, b, u)};
  }
  if (params_.drag_preconditioner == DragPreconditioner::block) {
    if (!(particle_spacing_ > 0))
      throw std::logic_error("MixtureModel: the block preconditioner needs set_particle_spacing");
    preconditioner_.build(drag_, soil.x, water.x, mass, kick,
                          params_.drag_block_size * particle_spacing_,
                          params_.drag_block_overlap * particle_spacing_);
    report_.blocks = preconditioner_.n_blocks();
    report_.largest_block = preconditioner_.largest_block();
  } else {
    preconditioner_.build_diagonal(mass, kick, drag_.diagonal());
    report_.blocks = report_.largest_block = 0;
  }
  if (params_.drag_initial_guess == DragInitialGuess::galerkin)
    galerkin_initial_guess(mass, kick, b, u);
  const double target = params_.solver_tolerance * b_norm;
  const CgResult result =
      conjugate_gradients(ShiftedDragOperator<dim>{drag_, mass, kick}, preconditioner_, b, u,
                          target, params_.max_iterations);
  if (result.residual_norm > target)
    throw InstabilityError("Unstable: the implicit drag solve did not converge in " +
                           std::to_string(result.iterations) + " iterations (relative residual " +
                           format_real(result.residual_norm / b_norm) +
                           ", Mixture/solver_tolerance = " + format_real(params_.solver_tolerance) +
                           ").");
  return result;
}

template <int dim>
CgResult MixtureModel<dim>::solve_drag_dual(SoilPhase<dim>& soil, const std::vector<double>& mass,
                                            double kick, const std::vector<Vec<dim>>& b,
                                            std::vector<Vec<dim>>& u, double b_norm) {
  const std::size_t ns = drag_.n_rows(), n = drag_.n_unknowns();
  const long nsl = static_cast<long>(ns), nl = static_cast<long>(n);
  if (!(particle_spacing_ > 0))
    throw std::logic_error("MixtureModel: the dual drag solve needs set_particle_spacing");
  inverse_mass_.resize(n);
  inverse_stiffness_.resize(ns);
  dual_rhs_.resize(ns);
  dual_scratch_.resize(n);
  std::vector<double> stiffness(ns);
  const bool warm = soil.drag_force.size() == ns;
  // the start: the previous step's forces extrapolated linearly in steps, 2 f_n - f_n-1 (8%
  // fewer CG iterations than f_n alone on the default caisson to 9 m), or f_n alone after the
  // first step
  const bool extrapolate = warm && soil.drag_force_old.size() == ns;
  impulse_.resize(ns);
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (long kk = 0; kk < nl; ++kk) {
      const auto k = static_cast<std::size_t>(kk);
      inverse_mass_[k] = 1.0 / mass[k];
      dual_scratch_[k] = inverse_mass_[k] * b[k];
    }
    // the right-hand side B M^-1 b (the relative velocity of the kicked state), the impulses'
    // start, K = kick D (a row without entries, D = 0, is decoupled with K^-1 = 1)
#pragma omp for schedule(static)
    for (long ii = 0; ii < nsl; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const double ki = kick * drag_.row_factor(i);
      const bool coupled = drag_.row_end(i) > drag_.row_begin(i) && ki > 0;
      stiffness[i] = coupled ? ki : 0.0;
      inverse_stiffness_[i] = coupled ? 1.0 / ki : 1.0;
      dual_rhs_[i] = coupled ? drag_.row_sum(i, dual_scratch_) : Vec<dim>(Vec<dim>::Zero());
      impulse_[i] =
          !coupled || !warm
              ? Vec<dim>(Vec<dim>::Zero())
              : Vec<dim>(kick * (extrapolate
                                     ? Vec<dim>(2.0 * soil.drag_force[i] - soil.drag_force_old[i])
                                     : soil.drag_force[i]));
    }
  }
  // The blocks are kept for drag_preconditioner_reuse steps (CG takes any fixed SPD
  // preconditioner; the soil moves a few per cent of a spacing in that time), and rebuilt
  // sooner when the soil particles are no longer the same in the same order (reordering,
  // excavation) or after a checkpoint (invalidate_preconditioner), so that a restarted run
  // builds them at the same step as the uninterrupted one.
  const bool same_rows =
      dual_ids_.size() == ns && std::equal(dual_ids_.begin(), dual_ids_.end(), soil.id.begin());
  if (!same_rows || dual_steps_since_build_ >= params_.drag_preconditioner_reuse) {
    preconditioner_.build_dual(drag_, soil.x, inverse_mass_, inverse_stiffness_,
                               params_.drag_block_size * particle_spacing_,
                               params_.drag_block_overlap * particle_spacing_);
    dual_ids_.assign(soil.id.begin(), soil.id.end());
    dual_steps_since_build_ = 0;
    ++report_.preconditioner_builds;
  }
  ++dual_steps_since_build_;
  preconditioner_.set_residual_weights(std::move(stiffness));
  report_.blocks = preconditioner_.n_blocks();
  report_.largest_block = preconditioner_.largest_block();
  // |b - (M + B^T K B) u| = |B^T K r| <= norm_bound |K r|, r = B M^-1 b - S lambda
  const double bound = std::max(drag_.norm_bound(), 1e-300);
  const double target = params_.solver_tolerance * b_norm / bound;
  CgResult result = conjugate_gradients(
      DualDragOperator<dim>{drag_, inverse_mass_, inverse_stiffness_, dual_scratch_},
      preconditioner_, dual_rhs_, impulse_, target, params_.max_iterations);
  if (result.residual_norm > target)
    throw InstabilityError(
        "Unstable: the implicit drag solve (dual) did not converge in " +
        std::to_string(result.iterations) + " iterations (bound of the relative residual " +
        format_real(result.residual_norm * bound / b_norm) +
        ", Mixture/solver_tolerance = " + format_real(params_.solver_tolerance) + ").");
  result.residual_norm *= bound;
  // u = M^-1 (b - B^T lambda); the rows' forces for the next step's start
  if (soil.drag_force.size() == ns)
    soil.drag_force_old = soil.drag_force;
  else
    soil.drag_force_old.clear();
  soil.drag_force.resize(ns);
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (long kk = 0; kk < nl; ++kk) {
      const auto k = static_cast<std::size_t>(kk);
      u[k] = inverse_mass_[k] * (b[k] - drag_.column_sum(k, impulse_));
    }
#pragma omp for schedule(static)
    for (long ii = 0; ii < nsl; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      soil.drag_force[i] = impulse_[i] / kick;
    }
  }
  return result;
}

template <int dim>
void MixtureModel<dim>::galerkin_initial_guess(const std::vector<double>& mass, double kick,
                                               const std::vector<Vec<dim>>& b,
                                               std::vector<Vec<dim>>& u) const {
  // The warm start carries the previous step's drag, but its error in the stiff relative motion
  // is amplified by kick B^T D B (initial residuals up to 1e5 |b| at k = 1e-9 m/s), whereas
  // P^-1 b is good there and poor in the slow co-moving motion: x1 u + x2 P^-1 b with
  // [u.Au u.Az; z.Au z.Az] [x1; x2] = [u.b; z.b], z = P^-1 b.  Every sum runs over the unknowns
  // in order (serially), so the result does not depend on the number of threads.
  const std::size_t n = u.size();
  const long nl = static_cast<long>(n);
  const ShiftedDragOperator<dim> a{drag_, mass, kick};
  std::vector<Vec<dim>> z(n), au(n), az(n);
  std::vector<double> part_rz(preconditioner_.n_chunks()), part_rr(preconditioner_.n_chunks());
#pragma omp parallel
  {
    typename BlockPreconditioner<dim>::Workspace workspace;
    preconditioner_.update_and_apply([](std::size_t) {}, b, z, part_rz, part_rr, workspace);
    a.prepare(u);
#pragma omp for schedule(static)
    for (long kk = 0; kk < nl; ++kk)
      au[static_cast<std::size_t>(kk)] = a.row(static_cast<std::size_t>(kk), u);
    a.prepare(z);
#pragma omp for schedule(static)
    for (long kk = 0; kk < nl; ++kk)
      az[static_cast<std::size_t>(kk)] = a.row(static_cast<std::size_t>(kk), z);
  }
  double uau = 0.0, uaz = 0.0, zaz = 0.0, ub = 0.0, zb = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    uau += u[k].dot(au[k]);
    uaz += u[k].dot(az[k]);
    zaz += z[k].dot(az[k]);
    ub += u[k].dot(b[k]);
    zb += z[k].dot(b[k]);
  }
  const double det = uau * zaz - uaz * uaz;
  if (!(det > 1e-12 * uau * zaz) || !std::isfinite(det))
    return;
  const double x1 = (ub * zaz - uaz * zb) / det, x2 = (uau * zb - uaz * ub) / det;
  for (std::size_t k = 0; k < n; ++k)
    u[k] = x1 * u[k] + x2 * z[k];
}

template class MixtureModel<2>;
template class MixtureModel<3>;

} // namespace caisson::sph
