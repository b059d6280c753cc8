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
///      grad p~_i = L_i sum_a V_a (p~_i + p~_a) grad_i W_ia,  p~_i = sum V_a p~_a W / sum V_a W
///  (over the water and the wall dummies; L_i the kernel gradient correction of that set): the
///  discrete gradient of the water's own symmetric pressure term, so that the pressure forces
///  split n : (1 - n) between the phases also at a free surface, where the missing neighbours
///  stand for p = 0 (with the difference form sum V (p_a - p_i) grad W the skeleton missed its
///  share of the pressure drop at a drained face and carried (1 - n) p too much: the undrained
///  Terzaghi column then held 1.7 q)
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
/// Next to a wall the soil's kernel support is truncated and the pore water there would feel
/// less drag than inside (a fast drainage path along every wall).  So every wall dummy with soil
/// and water around it adds a row of the same form at its position, r_w = sum_a w_wa v_a -
/// sum_j s_wj v_j, with D_w = V_w n_w^2 rho~_f g / k and the porosity of the soil around it: a
/// drag point of the skeleton that continues behind the wall.  Its rows sum to zero as well,
/// so the momentum stays exact.
///
/// The drag is integrated implicitly (Drag::implicit, default): after the kick of the other
/// forces, the half-level velocities of both phases solve
///      (M + dt B^T D B) v = M v*
/// (backward Euler on the drag, preconditioned conjugate gradients), so the step is stable for
/// any k and the steady Darcy balance C r = (other forces) holds exactly whatever dt is.  The
/// total momentum of the solution is restored to round-off after the solve.
/// The preconditioner (default "block"): the operator's stiff part dt B^T D B ~ 2000 M at the
/// caisson's k = 1e-5 m/s acts on the relative velocity of the phases; its near-null space is the
/// co-moving motion, which the diagonal (Jacobi) cannot see, so Jacobi-CG needs ~430
/// iterations.  Block Jacobi over spatial aggregates (both phases' unknowns in cells of 2 x 2
/// particle spacings, each pore-water particle in the block of the soil particle closest to it,
/// each block of M + dt B^T D B factorised by Cholesky) holds the co-moving and the relative
/// motion of every co-located pair exactly: 41 iterations on the same system (1655 -> 109 at
/// k = 1e-9 m/s; docs/performance.md).  Each block is applied as its explicit inverse.
/// With Mixture/drag_block_overlap > 0 the cells overlap (every unknown joins each cell whose
/// box grown by the overlap holds it) and the blocks' inverses are added (additive Schwarz,
/// still symmetric positive definite): at k = 1e-9 m/s after an excavation the disjoint blocks
/// need ~1000 iterations (the slow modes sit at the soil's free surfaces, where free water
/// lies across the block borders), cells of 3 spacings with an overlap of 1 ~180 -- at about
/// three times the cost per iteration and per factorisation, so not the default for k = 1e-5.
/// Drag::explicit_ adds the drag to the accelerations instead and limits the step by the
/// relaxation time min_k m_k / (B^T D B)_kk (criterion "drag"), as the paper's scheme did.

#include <string>
#include <vector>

#include "common/parameters.h"
#include "sph/core/kernel.h"
#include "sph/core/neighbour_search.h"
#include "sph/soil/soil.h"
#include "sph/water/water.h"

namespace caisson::sph {

template <int dim>
struct WallPhase;

/// How the Darcy drag is integrated.
enum class DragIntegration { implicit, explicit_ };

/// Parameters of the soil–water coupling (section "Mixture").
struct MixtureParameters {
  double hydraulic_conductivity = 1e-5; ///< k [m/s]
  DragIntegration drag = DragIntegration::implicit;
  double solver_tolerance = 1e-10; ///< relative residual of the implicit drag solve
  int max_iterations = 5000;       ///< of the implicit drag solve
  /// Linear solver of the implicit drag: "cg" (preconditioned conjugate gradients, warm
  /// started) or "direct" (sparse LDL^T of M + dt B^T D B, Eigen's SimplicialLDLT, AMD ordering).
  std::string drag_solver = "cg";
  /// Preconditioner of the CG drag solve: "block" (block Jacobi over spatial aggregates: both
  /// phases' unknowns in cells of drag_block_size particle spacings, each pore-water particle
  /// with the soil particle it is closest to, each block's part of M + dt B^T D B factorised
  /// exactly; overlapping cells with drag_block_overlap > 0) or "jacobi" (the diagonal).
  std::string drag_preconditioner = "block";
  double drag_block_size = 2.0;        ///< edge of the preconditioner's cells [particle spacings]
  double drag_block_overlap = 0.0;     ///< overlap of the cells [particle spacings]; 0: disjoint
  double min_porosity = 0.05;          ///< lower bound of the interpolated water porosity
  double min_water_completeness = 0.5; ///< lower bound of Omega in n = 1 - S / Omega
  double drag_factor = 0.5;            ///< explicit drag: dt <= factor * relaxation time
  double pore_water_diffusion = 0.0;   ///< fraction of delta-SPH kept in the pore water

  void declare(ParameterVisitor& v);
  void check() const;
};

/// Statistics of the last implicit drag solve.
struct DragSolveReport {
  int iterations = 0;            ///< largest over the components
  double residual = 0.0;         ///< largest final relative residual
  double relaxation_time = 0.0;  ///< min_k m_k / (B^T D B)_kk over both phases [s]
  std::size_t pairs = 0;         ///< entries of B
  std::size_t blocks = 0;        ///< blocks of the block preconditioner (0: not used)
  std::size_t largest_block = 0; ///< unknowns in its largest block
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

  /// Porosity of every water particle, interpolated from the soil (walls: unused, kept for
  /// the signature of a later wall treatment).
  void update_porosity(WaterPhase<dim>& water, WallPhase<dim>* walls, const SoilPhase<dim>& soil,
                       const CellGrid<dim>& grid, const CellList<dim>& water_cells,
                       const CellList<dim>& soil_cells, const WendlandC2<dim>& kernel) const;

  /// After the water's pressure (and before the soil's rates, whose wall dummies need the
  /// pore-pressure gradient): the soil's pore pressure, its gradient, excess and porosity
  /// (SoilPhase mixture fields) and the drag operator B, D.  `water_model` gives the
  /// hydrostatic reference of the excess pore pressure.
  void compute_pore_pressure(SoilPhase<dim>& soil, const WaterPhase<dim>& water,
                             const WallPhase<dim>* walls, const CellGrid<dim>& grid,
                             const CellList<dim>& water_cells, const CellList<dim>& soil_cells,
                             const CellList<dim>* wall_cells, const WendlandC2<dim>& kernel,
                             const WaterModel<dim>& water_model);

  /// After both phases' own rates: the pore-pressure term of eq 18 in the soil's acceleration,
  /// and (explicit drag) the drag in both phases' accelerations.
  void add_interaction(SoilPhase<dim>& soil, WaterPhase<dim>& water,
                       const WallPhase<dim>* walls) const;

  /// Implicit drag over the kick interval: call after both phases' kick; updates v_half of both
  /// and adds the drag's contribution to their accelerations (used by the prediction).
  void solve_drag(SoilPhase<dim>& soil, WaterPhase<dim>& water, const WallPhase<dim>* walls,
                  double kick);

  /// The relaxation time min_k m_k / (B^T D B)_kk of the last operator [s] (the explicit drag
  /// limit).
  double relaxation_time() const { return report_.relaxation_time; }
  const DragSolveReport& report() const { return report_; }

private:
  MixtureParameters params_;
  double grain_density_, water_density_, gravity_;
  /// y = B^T D B x over the unknowns (soil velocities, then water velocities).
  void apply_drag(const std::vector<Vec<dim>>& x, std::vector<Vec<dim>>& y) const;
  /// Row i of D B x.
  Vec<dim> drag_row(std::size_t i, const std::vector<Vec<dim>>& x) const {
    return d_[i] * gather_sum(weight_.data(), col_.data(), row_start_[i], row_start_[i + 1], x);
  }
  /// Entry k of B^T r_ (r_ = D B x of the same apply).
  Vec<dim> transposed_column(std::size_t k) const {
    return gather_sum(transposed_weight_.data(), transposed_row_.data(), col_start_[k],
                      col_start_[k + 1], r_);
  }
  /// sum_{e in [begin, end)} w[e] x[index[e]], in four independent partial sums: one
  /// accumulator would make every entry wait for the previous addition (that latency chain,
  /// not the memory, bounded the drag's B and B^T passes).
  static Vec<dim> gather_sum(const double* w, const int* index, int begin, int end,
                             const std::vector<Vec<dim>>& x) {
    Vec<dim> s0 = Vec<dim>::Zero(), s1 = s0, s2 = s0, s3 = s0;
    int e = begin;
    for (; e + 3 < end; e += 4) {
      s0 += w[e] * x[static_cast<std::size_t>(index[e])];
      s1 += w[e + 1] * x[static_cast<std::size_t>(index[e + 1])];
      s2 += w[e + 2] * x[static_cast<std::size_t>(index[e + 2])];
      s3 += w[e + 3] * x[static_cast<std::size_t>(index[e + 3])];
    }
    for (; e < end; ++e)
      s0 += w[e] * x[static_cast<std::size_t>(index[e])];
    return (s0 + s1) + (s2 + s3);
  }
  /// sum_q row[q] y[q] over q < s (one row of a block's dense inverse times the block's
  /// vector), in two partial sums for the same reason as gather_sum.
  static Vec<dim> dense_row_product(const double* row, const std::vector<Vec<dim>>& y,
                                    std::size_t s) {
    Vec<dim> v = Vec<dim>::Zero(), v1 = v;
    std::size_t q = 0;
    for (; q + 1 < s; q += 2) {
      v += row[q] * y[q];
      v1 += row[q + 1] * y[q + 1];
    }
    if (q < s)
      v += row[q] * y[q];
    return v + v1;
  }
  /// Groups the unknowns into blocks and factorises each block of M + kick B^T D B.
  void build_block_preconditioner(const SoilPhase<dim>& soil, const WaterPhase<dim>& water,
                                  const std::vector<double>& mass, double kick);
  /// Preconditioned CG on (M + kick B^T D B) u = b from the given u, with the blocks of
  /// block_start_ / factor_; returns the iterations, r_norm the final residual norm.
  int conjugate_gradients(const std::vector<double>& mass, double kick,
                          const std::vector<Vec<dim>>& b, std::vector<Vec<dim>>& u, double target,
                          double& r_norm) const;

  // B row by row: one row per soil particle, then one per wall dummy with soil and water around
  // it (wall_row_[r - n_soil] is its wall index); columns k < n_soil are soil, k >= n_soil water
  std::vector<int> row_start_, col_;
  std::vector<int> wall_row_;
  std::vector<double> weight_;
  std::vector<double> d_; ///< V_i C_i per row
  // the transpose: for every column, the indices into col_/weight_ of its entries, and rows
  std::vector<int> col_start_, col_entry_, entry_row_;
  std::vector<double> diag_;              ///< (B^T D B)_kk
  std::vector<double> transposed_weight_; ///< weight_ in column order
  std::vector<int> transposed_row_;       ///< the row of each entry, in column order
  mutable std::vector<Vec<dim>> r_;       ///< scratch: D B x
  struct DragEntry {
    int col;
    double weight;
  };
  std::vector<std::vector<DragEntry>> row_buffers_; ///< scratch: each thread's rows of B
  std::size_t n_soil_ = 0, n_water_ = 0;
  // the block preconditioner: the unknowns of block g are block_member_[block_start_[g] ..
  // block_start_[g + 1]), the inverse of its part of M + kick B^T D B (row-major, s x s, from
  // its Cholesky factor, symmetric) starts at factor_[factor_start_[g]]
  std::vector<int> block_start_, block_member_;
  // with overlapping blocks (drag_block_overlap > 0): the places of unknown k in block_member_
  // are place_[place_start_[k] .. place_start_[k + 1])
  bool overlapping_ = false;
  std::vector<int> place_start_, place_;
  std::vector<std::size_t> factor_start_;
  std::vector<double> factor_;
  double particle_spacing_ = 0.0;
  DragSolveReport report_;
};

} // namespace caisson::sph
