#pragma once
/// @file
/// The saturated soil–water mixture (the seed paper's sections 2.1 and 2.3, eqs 1–7 and 14–19):
/// soil and water particles overlap and move by their own equations, coupled by the pore water
/// pressure and the Darcy drag.
///
///  porosity of the water (eq 15), through the solid fraction (a departure: the paper
///  interpolates n itself, which gives a water particle far from the soil a false porosity):
///      n_a = 1 - S_a / Omega_a,   S_a = sum_i V_i (1 - n_i) W_ai = sum_i (m_i / rho~_s) W_ai,
///      Omega_a = sum_b V_b W_ab (the water's own volume sum),   n_a in [n_min, 1],
///  Omega normalises the solid fraction where a wall or the free surface truncates both sums
///  (without it the porosity rises towards a wall and the pore pressure there drops); n is 1
///  in pure water.
///  soil porosity (eq 14) and apparent density (eq 16): the soil's continuity equation is
///      integrated for rho_i, and n_i = 1 - rho_i / rho~_s (eqs 14 and 16 together are that)
///  water: apparent density rho_a = n_a rho~_a by eq 17, pore pressure p~_a = EOS(rho~_a), and
///  momentum eq 19 with its pressure terms -grad(n p~) + p~ grad(n) = -n grad(p~) discretised as
///  one (sph/water/water.h in its porous form)
///  soil: the pore-pressure term of eq 18, -(1 - n_i) grad p~ / rho_i = -grad p~ / rho~_s, with
///  the pore pressure and its gradient the Shepard averages over the water,
///      p~_i = sum_a V_a p~_a W_ia / sum_a V_a W_ia,
///      grad p~_i = sum_a V_a W_ia rho~_a (-a_p,a) / sum_a V_a W_ia,   V_a = m_a / rho_a,
///  a_p,a the water's own pressure acceleration (rho~ a_p = -grad p~ in its symmetric form,
///  sph/water/water.h), so that the skeleton takes exactly its share (1 - n) : n of the pressure
///  forces the water's symmetric form applies, free surfaces and walls included (a difference
///  form sum V (p~_a - p~_i) grad W misses the skeleton's share of the pressure drop at a
///  drained face)
///  drag (eq 7): f = C (v_f - v_s), C = n^2 rho~_f g / k, evaluated at every soil particle i
///  from the two phases' Shepard interpolants there,
///      r_i = sum_a w_ia v_a - sum_j s_ij v_j,   w_ia = V_a W_ia / sum_a V_a W_ia,
///      s_ij = V_j W_ij / sum_j V_j W_ij (self included),
///  with the dissipation sum_i V_i C_i |r_i|^2; the forces are its gradient, F = -B^T D r
///  (D = diag(V_i C_i), B the map v -> r).  A departure from the pair form of eqs 18-19,
///  K_ia (v_a - v_i) with K_ia = V_i V_a W_ai C: that form compares a kernel-smoothed velocity
///  with a point value, so a co-moving mixture whose velocity is not linear feels
///  C h^2/7.2 lap(v) (the Wendland C2 second moment is 0.278 h^2): an artificial viscosity of
///  about 2e8 Pa s at the caisson's k = 1e-5 m/s and h = 3.1 m, which would lock the soil
///  around the blade.  Here B maps any co-moving field on co-located lattices to zero, B maps a
///  uniform velocity to zero for any lattice (the rows of w and s each sum to one), so the total
///  momentum is conserved exactly, and D >= 0 makes the operator symmetric positive
///  semi-definite.
///
/// No drag rows at the wall dummies: the soil particles tile the mixture, so the total drag of a
/// uniform relative flow is C r times the mixture's volume, walls or not.  (Earlier versions
/// added a row at every wall dummy with soil and water around it, a skeleton continuing
/// behind the wall: that was drag beyond the domain, and the Darcy flux of a consolidating
/// column four particles wide between walls was 0.77 of k grad u / gamma_w; docs/validation.md.)
///
/// The porosity at a water particle (update_porosity, PorosityInterpolation::shepard): the
/// soil's solid fraction, Shepard-averaged over its particles, times the soil's share of the
/// support, min(1, Gamma_s / (soil_occupancy Omega)) with Gamma_s = sum_i V_i W_ai and Omega =
/// sum_b V_b W_ab.  The paper's eq 15 is an unnormalised sum; the ratio n = 1 - S / Omega of
/// the earlier versions (kernel_ratio) follows the offset of the water lattice from the soil
/// lattice (the Wendland sum is 1.2% lower half a spacing off a node at h/dx = 1.3), so water
/// flowing through the skeleton saw a porosity ripple of about 0.0035 per half spacing and a
/// pressure K_f dn / n from it: the consolidating column drained 1.3-1.6 times too fast.
///
/// The drag is integrated implicitly (DragIntegration::implicit, default): after the kick of the
/// other forces, the half-level velocities of both phases solve
///      (M + dt B^T D B) v = M v*
/// (backward Euler on the drag, preconditioned conjugate gradients), so the step is stable for
/// any k and the steady Darcy balance C r = (other forces) holds exactly whatever dt is.  The
/// total momentum of the solution is restored to round-off after the solve.
/// The preconditioner (default "block", sph/mixture/block_preconditioner.h): the operator's
/// stiff part dt B^T D B acts on the relative velocity of the phases; its near-null space is the
/// co-moving motion, which the diagonal (Jacobi) cannot see.  Block Jacobi over spatial
/// aggregates (both phases' unknowns in cells of 2 x 2 particle spacings, each pore-water
/// particle in the block of the soil particle closest to it, each block of M + dt B^T D B
/// inverted through its Cholesky factor) holds the co-moving and the relative motion of every
/// co-located pair exactly, and needs about a tenth of Jacobi's iterations.  With
/// Mixture/drag_block_overlap > 0 the cells overlap and the blocks' inverses are added
/// (additive Schwarz, still symmetric positive definite): for very small k, where the slow modes
/// sit at the soil's free surfaces across the block borders, at about three times the cost per
/// iteration.  Iteration counts and timings: docs/performance.md.
/// The default solver (DragSolver::dual) runs the CG on the soil rows' drag impulses instead:
/// with K = dt D, (K^-1 + B M^-1 B^T) lambda = B M^-1 b and v = M^-1 (b - B^T lambda)
/// (DualDragOperator), the same system's Schur complement, whose condition is bounded by that
/// of B M^-1 B^T however small k is.  Its blocks group the rows by cells (2 spacings grown by
/// one: additive Schwarz) and are kept for drag_preconditioner_reuse steps: ~22 CG iterations
/// per step at the caisson's k against ~59 of the velocities' CG, and no growth at k = 1e-9.
/// DragIntegration::explicit_ adds the drag to the accelerations instead and limits the step by the
/// relaxation time min_k m_k / (B^T D B)_kk (criterion "drag"), as the paper's scheme did.

#include <cstdint>
#include <vector>

#include "common/parameters.h"
#include "sph/core/kernel.h"
#include "sph/core/neighbour_search.h"
#include "sph/mixture/block_preconditioner.h"
#include "sph/mixture/conjugate_gradients.h"
#include "sph/mixture/drag_operator.h"
#include "sph/soil/soil.h"
#include "sph/water/water.h"

namespace caisson::sph {

template <int dim>
struct WallPhase;

/// How the Darcy drag is integrated.
enum class DragIntegration { implicit, explicit_ };
/// The linear solver of the implicit drag.
enum class DragSolver {
  cg,    ///< preconditioned conjugate gradients, warm started
  dual,  ///< the same on the rows' drag impulses (DualDragOperator: S lambda = B M^-1 b)
  direct ///< sparse LDL^T of M + dt B^T D B (Eigen's SimplicialLDLT, AMD ordering)
};
/// The preconditioner of the CG drag solve.
enum class DragPreconditioner {
  block, ///< block Jacobi over spatial aggregates (sph/mixture/block_preconditioner.h)
  jacobi ///< the diagonal
};

/// The initial guess of the CG drag solve.
enum class DragInitialGuess {
  previous, ///< v* + kick times the previous step's drag acceleration
  galerkin  ///< the best combination (in the operator's energy norm) of that and P^-1 b
};

/// How the porosity at a water particle is interpolated from the soil
/// (MixtureModel::update_porosity).
enum class PorosityInterpolation {
  shepard,     ///< the soil's Shepard solid fraction times its share of the support
  kernel_ratio ///< n = 1 - S / Omega (the ratio of the soil's solid and the water's kernel sums)
};

/// How the pore water's intrinsic density rho~ (and so its pressure) is obtained.
enum class PoreDensity {
  ratio, ///< rho~ = rho / n: the water's apparent density over the interpolated porosity
  rate   ///< rho~ integrated from the mixture's storage equation (WaterPhase::rho_t)
};

/// Parameters of the soil–water coupling (section "Mixture").
struct MixtureParameters {
  double hydraulic_conductivity = 1e-5; ///< k [m/s]
  DragIntegration drag = DragIntegration::implicit;
  double solver_tolerance = 1e-10;    ///< relative residual of the implicit drag solve
  int max_iterations = 5000;          ///< of the implicit drag solve
  int drag_preconditioner_reuse = 10; ///< steps the dual solve keeps its preconditioner
  DragSolver drag_solver = DragSolver::dual;
  /// "block": both phases' unknowns in cells of drag_block_size particle spacings, each
  /// pore-water particle with the soil particle it is closest to, each block's part of
  /// M + dt B^T D B inverted exactly; overlapping cells with drag_block_overlap > 0.
  DragPreconditioner drag_preconditioner = DragPreconditioner::block;
  double drag_block_size = 2.0; ///< edge of the preconditioner's cells [particle spacings]
  double drag_block_overlap =
      1.0; ///< overlap of the cells [particle spacings]; 0: disjoint (cg: use 0)
  DragInitialGuess drag_initial_guess = DragInitialGuess::previous;
  PorosityInterpolation porosity_interpolation = PorosityInterpolation::shepard; ///< water's n
  double soil_occupancy = 0.95; ///< shepard porosity: soil/water kernel sum ratio of full soil
  double min_porosity = 0.05;   ///< lower bound of the interpolated water porosity
  double min_water_completeness = 0.5; ///< lower bound of Omega in n = 1 - S / Omega
  double drag_factor = 0.5;            ///< explicit drag: dt <= factor * relaxation time
  double pore_water_diffusion = 0.0;   ///< fraction of delta-SPH kept in the pore water
  /// Whether the water's porosity sums (S and Omega of n = 1 - S / Omega) skip the pairs the
  /// structure hides (true: the support-domain truncation, as every other pair sum) or take
  /// every neighbour (false).  The truncation is a sharp cut: where a structure corner sweeps
  /// between a soil particle and its (nearly, not exactly) co-located water partner, one of the
  /// two drops out of its sum a step before the other and n jumps (+13% at the blade tip, a water
  /// particle under the bevel), and with it the intrinsic density rho / n and the pore pressure
  /// by K_f dn / n.  Without the truncation n is as smooth as the kernel; it then averages the
  /// porosity across the wall (3.6 m, inside 2h of both faces), which is the same soil before the
  /// excavation and a few per cent off beside the excavated well (docs/caisson.md).
  bool porosity_truncation = true;
  /// ratio (the paper's eq 17 with eq 15): the pore pressure is the Tait pressure of rho / n,
  /// rho from the water's continuity equation and n interpolated from the soil, so every
  /// disagreement of the two interpolations (a porosity gradient the water moves through, the
  /// soil surface an excavation leaves) is a pressure K_f dn / n.  rate (a departure): the
  /// intrinsic density is a state of its own, integrated from the mixture's storage equation
  ///     d rho~_a / dt = -(rho~_a / n_a) div(n v_f + (1 - n) v_s)_a
  /// (the water's and the soil's mass balance together: the divergence of the mixture's volume
  /// flux), with the SPH divergence over the water neighbours of the flux u_b = n_b v_b +
  /// (1 - n_b) v_s(x_b), v_s the soil's Shepard-interpolated velocity; n enters only as a weight
  /// of the rate, so the pressure no longer follows the instantaneous interpolation of n (as
  /// the soil's stress does not).  In free water (n = 1, no soil) the rate is the continuity
  /// equation's, term for term.  docs/architecture.md, docs/caisson.md ("Stiff pore water").
  PoreDensity pore_density = PoreDensity::ratio;

  void declare(ParameterVisitor& v);
  void check() const;
};

/// Statistics of the last implicit drag solve.
struct DragSolveReport {
  int iterations = 0;                    ///< largest over the components
  double residual = 0.0;                 ///< largest final relative residual
  double relaxation_time = 0.0;          ///< min_k m_k / (B^T D B)_kk over both phases [s]
  std::size_t pairs = 0;                 ///< entries of B
  std::size_t blocks = 0;                ///< blocks of the block preconditioner (0: not used)
  std::size_t largest_block = 0;         ///< unknowns in its largest block
  std::size_t preconditioner_builds = 0; ///< dual solve: block preconditioners built so far
};

template <int dim>
class MixtureModel {
public:
  /// grain_density rho~_s, water reference density rho~_f, |g|.
  MixtureModel(const MixtureParameters& params, double grain_density, double water_density,
               double gravity);

  const MixtureParameters& parameters() const { return params_; }
  /// The particle spacing dx (sets the block preconditioner's cells); ParticleSystem::initialise
  /// calls it.  Throws std::invalid_argument unless dx > 0.
  void set_particle_spacing(double dx);

  /// Eq 15: the porosity of every water particle, interpolated from the soil.
  void update_porosity(WaterPhase<dim>& water, const SoilPhase<dim>& soil,
                       const CellGrid<dim>& grid, const CellList<dim>& water_cells,
                       const CellList<dim>& soil_cells, const WendlandC2<dim>& kernel) const;

  /// After the water's pressure (and before the soil's rates, whose wall dummies need the
  /// pore-pressure gradient): the soil's pore pressure, its gradient, excess and porosity
  /// (SoilPhase mixture fields) and the drag operator B, D.  `water_model` gives the
  /// hydrostatic reference of the excess pore pressure.
  void compute_pore_pressure(SoilPhase<dim>& soil, const WaterPhase<dim>& water,
                             const CellGrid<dim>& grid, const CellList<dim>& water_cells,
                             const CellList<dim>& soil_cells, const WendlandC2<dim>& kernel,
                             const WaterModel<dim>& water_model);

  /// After both phases' own rates: the pore-pressure term of eq 18 in the soil's acceleration,
  /// and (explicit drag) the drag in both phases' accelerations.
  void add_interaction(SoilPhase<dim>& soil, WaterPhase<dim>& water) const;

  /// Implicit drag over the kick interval: call after both phases' kick; updates v_half of both
  /// and adds the drag's contribution to their accelerations (used by the prediction).
  void solve_drag(SoilPhase<dim>& soil, WaterPhase<dim>& water, double kick);

  /// The relaxation time min_k m_k / (B^T D B)_kk of the last operator [s] (the explicit drag
  /// limit).
  double relaxation_time() const { return report_.relaxation_time; }
  const DragSolveReport& report() const { return report_; }
  /// Makes the next dual drag solve rebuild its block preconditioner (called after a checkpoint
  /// is written: a run restarted from it starts without one).
  void invalidate_preconditioner() { dual_ids_.clear(); }

private:
  /// DragInitialGuess::galerkin: replaces u by x1 u + x2 P^-1 b, the combination that minimises
  /// the error in the energy norm of A = M + kick B^T D B (P the preconditioner, built);
  /// leaves u as it is if the 2 x 2 Galerkin system is singular.
  void galerkin_initial_guess(const std::vector<double>& mass, double kick,
                              const std::vector<Vec<dim>>& b, std::vector<Vec<dim>>& u) const;
  /// Solves (M + kick B^T D B) u = b from the given u with the chosen solver; throws
  /// InstabilityError if the CG does not reach the tolerance.
  CgResult solve_drag_system(const SoilPhase<dim>& soil, const WaterPhase<dim>& water,
                             const std::vector<double>& mass, double kick,
                             const std::vector<Vec<dim>>& b, std::vector<Vec<dim>>& u,
                             double b_norm);
  /// DragSolver::dual: u = M^-1 (b - B^T lambda) with S lambda = B M^-1 b solved by CG from
  /// the previous steps' drag forces extrapolated, 2 SoilPhase::drag_force - drag_force_old
  /// (kick times them as the impulses; drag_force alone when there is no older one), until the
  /// bound norm_bound |K r| of the unknowns' residual is within the tolerance; sets
  /// soil.drag_force and drag_force_old.  Throws InstabilityError if it is not reached.
  CgResult solve_drag_dual(SoilPhase<dim>& soil, const std::vector<double>& mass, double kick,
                           const std::vector<Vec<dim>>& b, std::vector<Vec<dim>>& u, double b_norm);

  MixtureParameters params_;
  double grain_density_, water_density_, gravity_;
  double particle_spacing_ = 0.0;
  DragOperator<dim> drag_;
  BlockPreconditioner<dim> preconditioner_;
  DragSolveReport report_;
  // the dual solve's vectors (kept to reuse their memory)
  std::vector<double> inverse_mass_, inverse_stiffness_;
  std::vector<Vec<dim>> dual_rhs_, impulse_, dual_scratch_;
  // the soil particles (ids, in order) of the kept dual preconditioner, and its age in steps
  std::vector<std::int64_t> dual_ids_;
  int dual_steps_since_build_ = 0;
  // m / rho of every soil and water particle (scratch of the pair loops: one division per
  // particle instead of one per pair; the same quotient, so the same sums)
  mutable std::vector<double> soil_volume_, water_volume_;
  /// Fills soil_volume_ and water_volume_ from the phases' current masses and densities.
  void compute_volumes(const SoilPhase<dim>& soil, const WaterPhase<dim>& water) const;
};

} // namespace caisson::sph
