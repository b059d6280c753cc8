#include "sph/mixture/mixture.h"

#include <omp.h>

// Eigen's sparse kernels, inlined here, trip GCC 12's -Wmaybe-uninitialized inside its AVX-512
// intrinsics (a false positive in /usr/include); silenced for this file only.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "sph/boundary/walls.h"
#include "sph/core/occluder.h"

namespace caisson::sph {

namespace {

/// Stable counting sort of the indices 0 .. key.size() - 1 by their keys in [0, n_keys): the
/// indices with key c are order[start[c] .. start[c + 1]), in increasing order.
template <class Key>
void counting_sort(const std::vector<Key>& key, std::size_t n_keys, std::vector<int>& start,
                   std::vector<int>& order) {
  start.assign(n_keys + 1, 0);
  for (const Key k : key)
    ++start[static_cast<std::size_t>(k) + 1];
  for (std::size_t c = 0; c < n_keys; ++c)
    start[c + 1] += start[c];
  order.resize(key.size());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t q = 0; q < key.size(); ++q)
    order[static_cast<std::size_t>(fill[static_cast<std::size_t>(key[q])]++)] = static_cast<int>(q);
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
  v.choice("drag_solver", drag_solver, {"cg", "direct"},
           "Linear solver of the implicit drag: cg (Jacobi-preconditioned conjugate gradients) "
           "on the matrix-free operator, or direct (sparse LDL^T of the assembled matrix, exact; "
           "about 7 times slower than cg at the caisson scene's size)");
  v.choice("drag_preconditioner", drag_preconditioner, {"block", "jacobi"},
           "Preconditioner of the cg drag solve: block (block Jacobi over cells of "
           "drag_block_size particle spacings, both phases together, each block factorised "
           "exactly; ~10 times fewer iterations) or jacobi (the diagonal)");
  v.real("drag_block_size", drag_block_size, "particle spacings", Range::closed(0.5, 4.0),
         "Edge of the block preconditioner's cells (2: 2 x 2 cells of both phases in 2D)");
  v.real("drag_block_overlap", drag_block_overlap, "particle spacings", Range::closed(0.0, 2.0),
         "Overlap of the block preconditioner's cells: every unknown joins each cell whose box "
         "grown by this much on every side holds it (additive Schwarz); 0 = disjoint blocks "
         "(block Jacobi).  1 cuts the iterations ~10x at k = 1e-9 m/s after excavation, at ~3x "
         "the cost per iteration");
  v.integer("max_iterations", max_iterations, Range::closed(1, 1e6),
            "Largest number of iterations of the implicit drag solve");
  v.real("min_water_completeness", min_water_completeness, "-", Range::closed(0.0, 1.0),
         "Lower bound of the water's kernel sum Omega = sum V W in the porosity n = 1 - S / "
         "Omega (0 = none); keeps sparse water next to lone soil particles from a false porosity");
  v.real("min_porosity", min_porosity, "-", Range::open(0.0, 1.0),
         "Lower bound of the porosity interpolated at the water particles");
  v.real("drag_factor", drag_factor, "-", Range::open_closed(0.0, 2.0),
         "Explicit drag: dt <= factor * the drag relaxation time");
  v.real("pore_water_diffusion", pore_water_diffusion, "-", Range::closed(0.0, 1.0),
         "Fraction of the delta-SPH density diffusion kept between pore-water particles (it "
         "drains the pore pressure without drag; 0 = off in the soil)");
}

void MixtureParameters::check() const {
  if (!Range::positive().contains(hydraulic_conductivity))
    throw_out_of_range("Mixture/hydraulic_conductivity", hydraulic_conductivity, Range::positive(),
                       "m/s");
  if (!Range::open(0.0, 1.0).contains(min_porosity))
    throw_out_of_range("Mixture/min_porosity", min_porosity, Range::open(0.0, 1.0), "-");
  if (!Range::open(0.0, 1e-2).contains(solver_tolerance))
    throw_out_of_range("Mixture/solver_tolerance", solver_tolerance, Range::open(0.0, 1e-2), "-");
  if (!Range::closed(0.5, 4.0).contains(drag_block_size))
    throw_out_of_range("Mixture/drag_block_size", drag_block_size, Range::closed(0.5, 4.0),
                       "particle spacings");
  if (!Range::closed(0.0, 2.0).contains(drag_block_overlap))
    throw_out_of_range("Mixture/drag_block_overlap", drag_block_overlap, Range::closed(0.0, 2.0),
                       "particle spacings");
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
void MixtureModel<dim>::update_porosity(WaterPhase<dim>& water, WallPhase<dim>* walls,
                                        const SoilPhase<dim>& soil, const CellGrid<dim>& grid,
                                        const CellList<dim>& water_cells,
                                        const CellList<dim>& soil_cells,
                                        const WendlandC2<dim>& kernel) const {
  const double inv_rho_s = 1.0 / grain_density_;
  const double n_min = params_.min_porosity;
  const long n = static_cast<long>(water.size());
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    double solid = 0.0, space = 0.0;
    for_each_visible_neighbour(grid, soil_cells, water.x[a], a, kernel.support2(),
                               visibility<dim>(water, soil),
                               [&](int ji, const Vec<dim>&, double r2) {
                                 const auto i = static_cast<std::size_t>(ji);
                                 solid += soil.m[i] * inv_rho_s * kernel.w(std::sqrt(r2));
                               });
    for_each_visible_neighbour(grid, water_cells, water.x[a], a, kernel.support2(),
                               visibility<dim>(water, water),
                               [&](int jb, const Vec<dim>&, double r2) {
                                 const auto b = static_cast<std::size_t>(jb);
                                 space += water.m[b] / water.rho[b] * kernel.w(std::sqrt(r2));
                               });
    // n = 1 - S / Omega: the solid volume over the volume the water particles fill, so that a
    // wall or a free surface, which truncates both sums alike, leaves n at the soil's value.
    // Omega is bounded below by min_water_completeness: where the water is sparse (a cavity, a
    // splash next to a lone soil particle) the ratio S / Omega has no meaning and would give a
    // false, arbitrarily small porosity (and so an arbitrarily large intrinsic density); a
    // flat wall or free surface leaves Omega near 0.5 or above, so the bound does not act there.
    const double omega = std::max(space, params_.min_water_completeness);
    water.n[a] = (space > 0 && solid > 0) ? std::clamp(1.0 - solid / omega, n_min, 1.0) : 1.0;
  }
  (void)walls;
}

template <int dim>
void MixtureModel<dim>::compute_pore_pressure(
    SoilPhase<dim>& soil, const WaterPhase<dim>& water, const WallPhase<dim>* walls,
    const CellGrid<dim>& grid, const CellList<dim>& water_cells, const CellList<dim>& soil_cells,
    const CellList<dim>* /*wall_cells*/, const WendlandC2<dim>& kernel,
    const WaterModel<dim>& water_model) {
  const std::size_t ns = soil.size(), nw = water.size();
  const long nsl = static_cast<long>(ns);
  soil.resize_fields(true);
  n_soil_ = ns;
  n_water_ = nw;
  const double inv_rho_s = 1.0 / grain_density_;
  const double drag_coefficient = water_density_ * gravity_ / params_.hydraulic_conductivity;
  const int n_threads = omp_get_max_threads();
  using Entry = DragEntry;
  // the threads' row buffers are kept between steps (their growth by reallocation cost ~3% of
  // the caisson step)
  auto& buffers = row_buffers_;
  buffers.resize(static_cast<std::size_t>(n_threads));
  for (auto& buffer : buffers)
    buffer.clear();
  std::vector<int> counts(ns, 0);
  d_.assign(ns, 0.0);

#pragma omp parallel num_threads(n_threads)
  {
    auto& buffer = buffers[static_cast<std::size_t>(omp_get_thread_num())];
    std::vector<Entry> row;
    row.reserve(128);
#pragma omp for schedule(static)
    for (long ii = 0; ii < nsl; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Vec<dim> xi = soil.x[i];
      const double vi = soil.m[i] / soil.rho[i];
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
                                   const double va = water.m[a] / water.rho[a];
                                   s0 += va * w;
                                   sp += va * water.p[a] * w;
                                   // rho~ a_p = -grad p~: the water's own estimate of the gradient
                                   force += (va * w * water.rho_i[a]) * water.a_p[a];
                                   row.push_back({static_cast<int>(ns) + ja, va * w});
                                 });
      const double water_sum = s0;
      const double p_i = s0 > 0 ? sp / s0 : 0.0;
      soil.pore_pressure[i] = p_i;
      soil.epwp[i] = p_i - water_model.hydrostatic_pressure(xi);
      soil.porosity[i] = ni;
      // grad p~ at the soil particle: the Shepard average of the water's own pressure-gradient
      // estimate (-rho~ times its pressure acceleration), so that the skeleton takes exactly its
      // share (1 - n) : n of the pressure forces the water's symmetric form applies, free
      // surfaces and walls included.
      soil.grad_p[i] = s0 > 0 ? Vec<dim>(-force / s0) : Vec<dim>(Vec<dim>::Zero());
      if (water_sum <= 0.0) // a dry soil particle has no drag
        continue;
      for (auto& e : row)
        e.weight /= water_sum;
      // soil neighbours (self included): the soil half of the row, with negative weights
      const std::size_t first_soil = row.size();
      double soil_sum = 0.0;
      for_each_visible_neighbour(
          grid, soil_cells, xi, i, kernel.support2(), visibility<dim>(soil, soil),
          [&](int jj, const Vec<dim>&, double r2) {
            const auto j = static_cast<std::size_t>(jj);
            const double w = soil.m[j] / soil.rho[j] * kernel.w(std::sqrt(r2));
            soil_sum += w;
            row.push_back({jj, w});
          });
      for (std::size_t e = first_soil; e < row.size(); ++e)
        row[e].weight /= -soil_sum;
      d_[i] = vi * ni * ni * drag_coefficient;
      counts[i] = static_cast<int>(row.size());
      buffer.insert(buffer.end(), row.begin(), row.end());
    }
  }

  // Wall rows: every dummy with soil and water around it (serial: few and cheap).
  wall_row_.clear();
  std::vector<Entry> wall_entries;
  std::vector<int> wall_counts;
  if (walls != nullptr) {
    for (std::size_t w = 0; w < walls->size(); ++w) {
      double soil_volume = 0.0, solid = 0.0;
      for_each_neighbour(grid, soil_cells, walls->x[w], kernel.support2(),
                         [&](int jj, const Vec<dim>&, double r2) {
                           const auto j = static_cast<std::size_t>(jj);
                           const double wk = kernel.w(std::sqrt(r2));
                           soil_volume += soil.m[j] / soil.rho[j] * wk;
                           solid += soil.m[j] * inv_rho_s * wk;
                         });
      if (soil_volume <= 0.0)
        continue;
      const std::size_t first = wall_entries.size();
      double water_sum = 0.0;
      for_each_neighbour(grid, water_cells, walls->x[w], kernel.support2(),
                         [&](int ja, const Vec<dim>&, double r2) {
                           const auto a = static_cast<std::size_t>(ja);
                           const double wk = water.m[a] / water.rho[a] * kernel.w(std::sqrt(r2));
                           water_sum += wk;
                           wall_entries.push_back({static_cast<int>(ns) + ja, wk});
                         });
      if (water_sum <= 0.0) {
        wall_entries.resize(first);
        continue;
      }
      for (std::size_t e = first; e < wall_entries.size(); ++e)
        wall_entries[e].weight /= water_sum;
      // the soil half: the soil's Shepard velocity at the dummy (the skeleton next to the wall)
      const std::size_t first_soil = wall_entries.size();
      for_each_neighbour(grid, soil_cells, walls->x[w], kernel.support2(),
                         [&](int jj, const Vec<dim>&, double r2) {
                           const auto j = static_cast<std::size_t>(jj);
                           wall_entries.push_back({jj, -soil.m[j] / soil.rho[j] *
                                                           kernel.w(std::sqrt(r2)) / soil_volume});
                         });
      (void)first_soil;
      const double nw_soil = std::clamp(1.0 - solid / soil_volume, 0.0, 1.0);
      d_.push_back(walls->volume[w] * nw_soil * nw_soil * drag_coefficient);
      wall_row_.push_back(static_cast<int>(w));
      wall_counts.push_back(static_cast<int>(wall_entries.size() - first));
    }
  }
  const std::size_t n_rows = ns + wall_row_.size();

  // Rows in order: the static schedule gives each thread a contiguous, increasing range of soil
  // particles, so the thread buffers in thread order are the soil rows in order; the wall rows
  // follow.
  row_start_.assign(n_rows + 1, 0);
  for (std::size_t i = 0; i < ns; ++i)
    row_start_[i + 1] = row_start_[i] + counts[i];
  for (std::size_t r = 0; r < wall_row_.size(); ++r)
    row_start_[ns + r + 1] = row_start_[ns + r] + wall_counts[r];
  const std::size_t n_entries = static_cast<std::size_t>(row_start_[n_rows]);
  col_.resize(n_entries);
  weight_.resize(n_entries);
  entry_row_.resize(n_entries);
  std::size_t k = 0;
  for (const auto& buffer : buffers)
    for (const auto& e : buffer) {
      col_[k] = e.col;
      weight_[k] = e.weight;
      ++k;
    }
  for (const auto& e : wall_entries) {
    col_[k] = e.col;
    weight_[k] = e.weight;
    ++k;
  }
  for (std::size_t i = 0; i < n_rows; ++i)
    for (int q = row_start_[i]; q < row_start_[i + 1]; ++q)
      entry_row_[static_cast<std::size_t>(q)] = static_cast<int>(i);
  // The transpose (counting sort by column, deterministic) and the diagonal of B^T D B.
  const std::size_t n = ns + nw;
  counting_sort(col_, n, col_start_, col_entry_);
  transposed_weight_.resize(n_entries);
  transposed_row_.resize(n_entries);
  for (std::size_t e = 0; e < n_entries; ++e) {
    const auto q = static_cast<std::size_t>(col_entry_[e]);
    transposed_weight_[e] = weight_[q];
    transposed_row_[e] = entry_row_[q];
  }
  diag_.assign(n, 0.0);
  for (std::size_t q = 0; q < n_entries; ++q)
    diag_[static_cast<std::size_t>(col_[q])] +=
        d_[static_cast<std::size_t>(entry_row_[q])] * weight_[q] * weight_[q];
  double tau = std::numeric_limits<double>::infinity();
  for (std::size_t kk = 0; kk < n; ++kk)
    if (diag_[kk] > 0) {
      const double mk = kk < ns ? soil.m[kk] : water.m[kk - ns];
      tau = std::min(tau, mk / diag_[kk]);
    }
  report_.relaxation_time = tau;
  report_.pairs = n_entries;
}

template <int dim>
void MixtureModel<dim>::apply_drag(const std::vector<Vec<dim>>& x, std::vector<Vec<dim>>& y) const {
  const std::size_t n_rows = d_.size();
  const long nr = static_cast<long>(n_rows);
  r_.resize(n_rows);
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (long ii = 0; ii < nr; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      r_[i] = drag_row(i, x);
    }
    const long n = static_cast<long>(n_soil_ + n_water_);
#pragma omp for schedule(static)
    for (long kk = 0; kk < n; ++kk) {
      const auto k = static_cast<std::size_t>(kk);
      y[k] = transposed_column(k);
    }
  }
}

template <int dim>
void MixtureModel<dim>::add_interaction(SoilPhase<dim>& soil, WaterPhase<dim>& water,
                                        const WallPhase<dim>* /*walls*/) const {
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
    apply_drag(x, y);
    for (std::size_t i = 0; i < ns; ++i)
      soil.a[i] -= y[i] / soil.m[i];
    for (std::size_t a = 0; a < nw; ++a)
      water.a[a] -= y[ns + a] / water.m[a];
  }
}

template <int dim>
void MixtureModel<dim>::build_block_preconditioner(const SoilPhase<dim>& soil,
                                                   const WaterPhase<dim>& water,
                                                   const std::vector<double>& mass, double kick) {
  const std::size_t ns = soil.size(), nw = water.size(), n = ns + nw;
  if (!(particle_spacing_ > 0))
    throw std::logic_error("MixtureModel: the block preconditioner needs set_particle_spacing");
  // The cell of every soil particle; a water particle joins the block of the soil particle of
  // the soil row in which it has the largest weight (the closest one: its co-located soil
  // particle in the pores, the nearest one at a free surface of the soil); water without soil
  // around keeps its own cell.  (Measured on the mixture block with free water of test_mixture:
  // 96 CG iterations, against 159 with the water in the cells of its own positions.)
  const double inv_edge = 1.0 / (params_.drag_block_size * particle_spacing_);
  const double overlap = params_.drag_block_overlap * particle_spacing_;
  // The grouping position of every unknown: its own for the soil, that soil particle's for the
  // pore water, its own for water without soil around.
  std::vector<Vec<dim>> at(n);
  for (std::size_t i = 0; i < ns; ++i)
    at[i] = soil.x[i];
  for (std::size_t a = 0; a < nw; ++a) {
    const std::size_t k = ns + a;
    int closest = -1;
    double best = 0.0;
    for (int e = col_start_[k]; e < col_start_[k + 1]; ++e) {
      const auto ee = static_cast<std::size_t>(e);
      const int row = transposed_row_[ee];
      if (static_cast<std::size_t>(row) < ns && transposed_weight_[ee] > best) {
        best = transposed_weight_[ee];
        closest = row;
      }
    }
    at[k] = closest >= 0 ? soil.x[static_cast<std::size_t>(closest)] : water.x[a];
  }
  // Every unknown joins the cells from floor((x - o) / e) to floor((x + o) / e) in each
  // direction (one cell for o = 0).  The cells in lexicographic order, the members of a cell by
  // index: a counting sort over the bounding box of the cells (std::sort of (cell, index) gives
  // the same order and is the fallback for a sparse box; a serial std::sort took ~2% of the
  // caisson step).
  std::vector<std::int64_t> first_cell(n * dim), last_cell(n * dim);
  std::array<std::int64_t, dim> lo, extent;
  lo.fill(std::numeric_limits<std::int64_t>::max());
  extent.fill(std::numeric_limits<std::int64_t>::min());
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t d = 0; d < dim; ++d) {
      const auto c0 = static_cast<std::int64_t>(std::floor((at[k][d] - overlap) * inv_edge));
      const auto c1 = static_cast<std::int64_t>(std::floor((at[k][d] + overlap) * inv_edge));
      first_cell[k * dim + d] = c0;
      last_cell[k * dim + d] = c1;
      lo[d] = std::min(lo[d], c0);
      extent[d] = std::max(extent[d], c1);
    }
  double boxes = 1.0;
  for (std::size_t d = 0; d < dim; ++d) {
    extent[d] = n > 0 ? extent[d] - lo[d] + 1 : 1;
    boxes *= static_cast<double>(extent[d]);
  }
  // (cell, unknown) memberships, unknowns in increasing order
  std::vector<std::uint64_t> key;
  std::vector<int> who;
  key.reserve(n);
  who.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::array<std::int64_t, dim> c;
    for (std::size_t d = 0; d < dim; ++d)
      c[d] = first_cell[k * dim + d];
    while (true) {
      std::uint64_t v = 0;
      for (std::size_t d = 0; d < dim; ++d)
        v = v * static_cast<std::uint64_t>(extent[d]) + static_cast<std::uint64_t>(c[d] - lo[d]);
      key.push_back(v);
      who.push_back(static_cast<int>(k));
      std::size_t d = dim;
      while (d-- > 0) {
        if (c[d] < last_cell[k * dim + d]) {
          ++c[d];
          break;
        }
        c[d] = first_cell[k * dim + d];
      }
      if (d == static_cast<std::size_t>(-1))
        break;
    }
  }
  const std::size_t n_members = key.size();
  std::vector<int> order(n_members);
  if (boxes <= 8.0 * static_cast<double>(n_members) + 1024.0) {
    std::vector<int> start;
    counting_sort(key, static_cast<std::size_t>(boxes), start, order);
  } else {
    std::vector<std::pair<std::uint64_t, int>> keyed(n_members);
    for (std::size_t q = 0; q < n_members; ++q)
      keyed[q] = {key[q], static_cast<int>(q)};
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t q = 0; q < n_members; ++q)
      order[q] = keyed[q].second;
  }
  block_member_.resize(n_members);
  block_start_.clear();
  for (std::size_t q = 0; q < n_members; ++q) {
    const auto o = static_cast<std::size_t>(order[q]);
    block_member_[q] = who[o];
    if (q == 0 || key[o] != key[static_cast<std::size_t>(order[q - 1])])
      block_start_.push_back(static_cast<int>(q));
  }
  block_start_.push_back(static_cast<int>(n_members));
  // With overlap: where every unknown sits in the blocks (the CG adds its blocks' results)
  overlapping_ = n_members > n;
  if (overlapping_)
    counting_sort(block_member_, n, place_start_, place_);
  const std::size_t n_blocks = block_start_.size() - 1;
  factor_start_.resize(n_blocks + 1);
  factor_start_[0] = 0;
  std::size_t largest = 0;
  for (std::size_t g = 0; g < n_blocks; ++g) {
    const auto s = static_cast<std::size_t>(block_start_[g + 1] - block_start_[g]);
    factor_start_[g + 1] = factor_start_[g] + s * s;
    largest = std::max(largest, s);
  }
  factor_.assign(factor_start_[n_blocks], 0.0);
  report_.blocks = n_blocks;
  report_.largest_block = largest;
  const long nb = static_cast<long>(n_blocks);
#pragma omp parallel
  {
    // the rows of B that touch the block: slot[row] indexes the row's bucket of (member,
    // weight), members in increasing order (the columns are visited in block order)
    std::vector<int> slot(d_.size(), -1), slot_row, fill;
    std::vector<std::pair<std::size_t, double>> bucket;
    std::vector<double> diag_only, inv, col;
#pragma omp for schedule(static)
    for (long gg = 0; gg < nb; ++gg) {
      const auto g = static_cast<std::size_t>(gg);
      const int first = block_start_[g];
      const auto s = static_cast<std::size_t>(block_start_[g + 1] - first);
      double* a = factor_.data() + factor_start_[g];
      slot_row.clear();
      fill.clear();
      for (std::size_t p = 0; p < s; ++p) {
        const auto k = static_cast<std::size_t>(block_member_[static_cast<std::size_t>(first) + p]);
        a[p * s + p] = mass[k];
        for (int e = col_start_[k]; e < col_start_[k + 1]; ++e) {
          const auto row = static_cast<std::size_t>(transposed_row_[static_cast<std::size_t>(e)]);
          if (slot[row] < 0) {
            slot[row] = static_cast<int>(slot_row.size());
            slot_row.push_back(static_cast<int>(row));
            fill.push_back(0);
            bucket.resize(slot_row.size() * s);
          }
          const auto t = static_cast<std::size_t>(slot[row]);
          bucket[t * s + static_cast<std::size_t>(fill[t]++)] = {
              p, transposed_weight_[static_cast<std::size_t>(e)]};
        }
      }
      // every row adds kick D_r B_rp B_rq to the block's (p, q), lower triangle (p >= q)
      for (std::size_t t = 0; t < slot_row.size(); ++t) {
        const auto row = static_cast<std::size_t>(slot_row[t]);
        const double dr = kick * d_[row];
        const auto* e = bucket.data() + t * s;
        for (int u = 0; u < fill[t]; ++u)
          for (int w = 0; w <= u; ++w)
            a[e[u].first * s + e[w].first] += dr * e[u].second * e[w].second;
        slot[row] = -1;
      }
      // Cholesky, in place on the lower triangle (a principal block of the SPD operator is
      // SPD; should round-off make a pivot non-positive, the block falls back to its diagonal)
      // (Every inner loop below runs along a contiguous row as an axpy, so that it vectorises
      // and has no chain of dependent additions: the factorisation and inverse of the
      // overlapping blocks, up to ~60 unknowns, would otherwise dominate the step.)
      bool ok = true;
      diag_only.resize(s);
      col.resize(s);
      for (std::size_t p = 0; p < s; ++p)
        diag_only[p] = a[p * s + p];
      // right-looking: column j of L, then the rank-one update of the trailing lower triangle
      for (std::size_t j = 0; j < s; ++j) {
        const double djj = a[j * s + j];
        if (!(djj > 0)) {
          ok = false;
          break;
        }
        const double ljj = std::sqrt(djj);
        a[j * s + j] = ljj;
        for (std::size_t i = j + 1; i < s; ++i)
          col[i] = a[i * s + j] = a[i * s + j] / ljj;
        for (std::size_t i = j + 1; i < s; ++i) {
          const double lij = col[i];
          double* ai = a + i * s;
          for (std::size_t q = j + 1; q <= i; ++q)
            ai[q] -= lij * col[q];
        }
      }
      if (!ok) {
        std::fill(a, a + s * s, 0.0);
        for (std::size_t p = 0; p < s; ++p)
          a[p * s + p] = 1.0 / diag_only[p];
        continue;
      }
      // The explicit inverse A^-1 = L^-T L^-1: the CG then applies the block as one dense
      // product (no divisions, no dependent chains; the triangular solves took ~40% of the CG
      // time).  X = L^-1 (lower) row by row in `inv`: X_i = (e_i - sum_{q<i} L_iq X_q) / L_ii.
      inv.assign(s * s, 0.0);
      for (std::size_t i = 0; i < s; ++i) {
        double* xi = inv.data() + i * s;
        xi[i] = 1.0;
        for (std::size_t q = 0; q < i; ++q) {
          const double liq = a[i * s + q];
          const double* xq = inv.data() + q * s;
          for (std::size_t j = 0; j <= q; ++j)
            xi[j] -= liq * xq[j];
        }
        const double rl = 1.0 / a[i * s + i];
        for (std::size_t j = 0; j <= i; ++j)
          xi[j] *= rl;
      }
      // A^-1 = X^T X: the rank-one terms of the rows of X, lower triangle, then mirrored
      std::fill(a, a + s * s, 0.0);
      for (std::size_t i = 0; i < s; ++i) {
        const double* xi = inv.data() + i * s;
        for (std::size_t p = 0; p <= i; ++p) {
          const double xip = xi[p];
          double* ap = a + p * s;
          for (std::size_t q = 0; q <= p; ++q)
            ap[q] += xip * xi[q];
        }
      }
      for (std::size_t p = 0; p < s; ++p)
        for (std::size_t q = 0; q < p; ++q)
          a[q * s + p] = a[p * s + q];
    }
  }
}

template <int dim>
int MixtureModel<dim>::conjugate_gradients(const std::vector<double>& mass, double kick,
                                           const std::vector<Vec<dim>>& b, std::vector<Vec<dim>>& u,
                                           double target, double& r_norm) const {
  // One parallel region for the whole solve; every sum is taken over fixed chunks (of unknowns
  // or of blocks) and the chunks' partial sums are added in order by one thread, so the result
  // does not depend on the number of threads.
  const std::size_t n = u.size(), n_rows = d_.size(), n_blocks = block_start_.size() - 1;
  constexpr std::size_t unknowns_per_chunk = 128, blocks_per_chunk = 16;
  const std::size_t col_chunks = (n + unknowns_per_chunk - 1) / unknowns_per_chunk;
  const std::size_t block_chunks = (n_blocks + blocks_per_chunk - 1) / blocks_per_chunk;
  std::vector<Vec<dim>> r(n), z(n), p(n), ap(n);
  r_.resize(n_rows);
  // the sums of r . z and r . r: over the blocks' chunks with disjoint blocks (fused with the
  // block solves), over the unknowns' chunks with overlapping ones
  const std::size_t rz_chunks = overlapping_ ? col_chunks : block_chunks;
  std::vector<double> part_xap(col_chunks), part_rz(rz_chunks), part_rr(rz_chunks);
  std::vector<Vec<dim>> w(overlapping_ ? block_member_.size() : 0); // blocks' results
  const auto sum = [](const std::vector<double>& parts) {
    double s = 0.0;
    for (const double v : parts)
      s += v;
    return s;
  };
  int it = 0;
  double rz = 0.0, alpha = 0.0, beta = 0.0;
  bool done = false;
  const long nr = static_cast<long>(n_rows), ncc = static_cast<long>(col_chunks),
             nbc = static_cast<long>(block_chunks), nl = static_cast<long>(n),
             nbl = static_cast<long>(n_blocks);
#pragma omp parallel
  {
    std::vector<Vec<dim>> y; // the block solve's scratch
    // ap = (M + kick B^T D B) x, with the chunks' partial sums of x . ap
    const auto apply = [&](const std::vector<Vec<dim>>& x) {
#pragma omp for schedule(static)
      for (long ii = 0; ii < nr; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        r_[i] = drag_row(i, x);
      }
#pragma omp for schedule(static)
      for (long cc = 0; cc < ncc; ++cc) {
        const auto c = static_cast<std::size_t>(cc);
        double part = 0.0;
        const std::size_t end = std::min(n, (c + 1) * unknowns_per_chunk);
        for (std::size_t k = c * unknowns_per_chunk; k < end; ++k) {
          ap[k] = mass[k] * x[k] + kick * transposed_column(k);
          part += x[k].dot(ap[k]);
        }
        part_xap[c] = part;
      }
    };
    // the CG update of unknown k: r = b - ap (first), or u += alpha p and r -= alpha ap
    const auto step = [&](std::size_t k, bool first) {
      if (first) {
        r[k] = b[k] - ap[k];
      } else {
        u[k] += alpha * p[k];
        r[k] -= alpha * ap[k];
      }
    };
    // With overlapping blocks (additive Schwarz, z = sum_g R_g^T A_g^-1 R_g r): the update with
    // r . r over the unknowns, every block's product into w, then each unknown adds its places.
    const auto update_and_precondition_overlapping = [&](bool first) {
#pragma omp for schedule(static)
      for (long cc = 0; cc < ncc; ++cc) {
        const auto c = static_cast<std::size_t>(cc);
        double prr = 0.0;
        const std::size_t end = std::min(n, (c + 1) * unknowns_per_chunk);
        for (std::size_t k = c * unknowns_per_chunk; k < end; ++k) {
          step(k, first);
          prr += r[k].squaredNorm();
        }
        part_rr[c] = prr;
      }
#pragma omp for schedule(static)
      for (long gg = 0; gg < nbl; ++gg) {
        const auto g = static_cast<std::size_t>(gg);
        const auto begin = static_cast<std::size_t>(block_start_[g]);
        const auto s = static_cast<std::size_t>(block_start_[g + 1]) - begin;
        const double* inv = factor_.data() + factor_start_[g];
        y.resize(s);
        for (std::size_t i = 0; i < s; ++i)
          y[i] = r[static_cast<std::size_t>(block_member_[begin + i])];
        for (std::size_t i = 0; i < s; ++i)
          w[begin + i] = dense_row_product(inv + i * s, y, s);
      }
#pragma omp for schedule(static)
      for (long cc = 0; cc < ncc; ++cc) {
        const auto c = static_cast<std::size_t>(cc);
        double prz = 0.0;
        const std::size_t end = std::min(n, (c + 1) * unknowns_per_chunk);
        for (std::size_t k = c * unknowns_per_chunk; k < end; ++k) {
          Vec<dim> v = Vec<dim>::Zero();
          for (int e = place_start_[k]; e < place_start_[k + 1]; ++e)
            v += w[static_cast<std::size_t>(place_[static_cast<std::size_t>(e)])];
          z[k] = v;
          prz += r[k].dot(v);
        }
        part_rz[c] = prz;
      }
    };
    // For every block: the update of its unknowns, z = P^-1 r on the block, and the chunks'
    // partial sums of r . z and r . r.
    const auto update_and_precondition = [&](bool first) {
      if (overlapping_) {
        update_and_precondition_overlapping(first);
        return;
      }
#pragma omp for schedule(static)
      for (long cc = 0; cc < nbc; ++cc) {
        const auto c = static_cast<std::size_t>(cc);
        double prz = 0.0, prr = 0.0;
        const std::size_t end = std::min(n_blocks, (c + 1) * blocks_per_chunk);
        for (std::size_t g = c * blocks_per_chunk; g < end; ++g) {
          const auto begin = static_cast<std::size_t>(block_start_[g]);
          const auto s = static_cast<std::size_t>(block_start_[g + 1]) - begin;
          const double* inv = factor_.data() + factor_start_[g];
          y.resize(s);
          for (std::size_t i = 0; i < s; ++i) {
            const auto k = static_cast<std::size_t>(block_member_[begin + i]);
            step(k, first);
            y[i] = r[k];
          }
          // z = A_g^-1 r on the block (the stored inverse, symmetric)
          for (std::size_t i = 0; i < s; ++i) {
            const Vec<dim> v = dense_row_product(inv + i * s, y, s);
            const auto k = static_cast<std::size_t>(block_member_[begin + i]);
            z[k] = v;
            prz += y[i].dot(v);
            prr += y[i].squaredNorm();
          }
        }
        part_rz[c] = prz;
        part_rr[c] = prr;
      }
    };
    apply(u);
    update_and_precondition(true);
#pragma omp for schedule(static)
    for (long kk = 0; kk < nl; ++kk)
      p[static_cast<std::size_t>(kk)] = z[static_cast<std::size_t>(kk)];
#pragma omp single
    {
      rz = sum(part_rz);
      r_norm = std::sqrt(sum(part_rr));
      done = !(r_norm > target) || it >= params_.max_iterations;
    }
    while (!done) {
      apply(p);
#pragma omp single
      alpha = rz / sum(part_xap);
      update_and_precondition(false);
#pragma omp single
      {
        const double rz_new = sum(part_rz);
        beta = rz_new / rz;
        rz = rz_new;
        r_norm = std::sqrt(sum(part_rr));
        ++it;
        done = !(r_norm > target) || it >= params_.max_iterations;
      }
#pragma omp for schedule(static)
      for (long kk = 0; kk < nl; ++kk) {
        const auto k = static_cast<std::size_t>(kk);
        p[k] = z[k] + beta * p[k];
      }
    }
  }
  return it;
}

template <int dim>
void MixtureModel<dim>::solve_drag(SoilPhase<dim>& soil, WaterPhase<dim>& water,
                                   const WallPhase<dim>* /*walls*/, double kick) {
  if (params_.drag != DragIntegration::implicit || kick <= 0)
    return;
  const std::size_t ns = soil.size(), nw = water.size(), n = ns + nw;
  const long nl = static_cast<long>(n);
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
  // is nearly this step's.
  const bool warm = soil.a_drag.size() == ns && water.a_drag.size() == nw;
  Vec<dim> momentum = Vec<dim>::Zero();
  double total_mass = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    b[k] = mass[k] * start[k];
    momentum += b[k];
    total_mass += mass[k];
    const Vec<dim> guess =
        warm ? (k < ns ? soil.a_drag[k] : water.a_drag[k - ns]) : Vec<dim>(Vec<dim>::Zero());
    u[k] = start[k] + kick * guess;
  }
  // y = (M + dt B^T D B) x
  const auto apply = [&](const std::vector<Vec<dim>>& x, std::vector<Vec<dim>>& y) {
    apply_drag(x, y);
#pragma omp parallel for schedule(static)
    for (long kk = 0; kk < nl; ++kk) {
      const auto k = static_cast<std::size_t>(kk);
      y[k] = mass[k] * x[k] + kick * y[k];
    }
  };
  const auto dot = [&](const std::vector<Vec<dim>>& x, const std::vector<Vec<dim>>& y) {
    double s = 0.0;
    for (std::size_t k = 0; k < n; ++k)
      s += x[k].dot(y[k]);
    return s;
  };
  int it = 0;
  double r_norm = 0.0;
  const double b_norm = std::max(std::sqrt(dot(b, b)), 1e-300);
  if (params_.drag_solver == "direct") {
    // K = M + kick B^T D B assembled (the same operator apply() applies), factorised, solved for
    // each component.
    using SpMat = Eigen::SparseMatrix<double>;
    const std::size_t n_rows = d_.size();
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(weight_.size());
    for (std::size_t i = 0; i < n_rows; ++i)
      for (int q = row_start_[i]; q < row_start_[i + 1]; ++q)
        t.emplace_back(static_cast<int>(i), col_[static_cast<std::size_t>(q)],
                       weight_[static_cast<std::size_t>(q)]);
    SpMat bm(static_cast<Eigen::Index>(n_rows), static_cast<Eigen::Index>(n));
    bm.setFromTriplets(t.begin(), t.end());
    Eigen::VectorXd dk(static_cast<Eigen::Index>(n_rows));
    for (std::size_t i = 0; i < n_rows; ++i)
      dk[static_cast<Eigen::Index>(i)] = kick * d_[i];
    SpMat k_mat = SpMat(bm.transpose() * dk.asDiagonal() * bm);
    for (std::size_t k = 0; k < n; ++k)
      k_mat.coeffRef(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)) += mass[k];
    Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
    {
      Eigen::SimplicialLDLT<SpMat> ldlt(k_mat);
      if (ldlt.info() != Eigen::Success)
        throw InstabilityError("Unstable: the direct drag factorisation failed (the drag "
                               "matrix is not positive definite).");
      for (int d = 0; d < dim; ++d) {
        for (std::size_t k = 0; k < n; ++k)
          rhs[static_cast<Eigen::Index>(k)] = b[k][d];
        const Eigen::VectorXd sol = ldlt.solve(rhs);
        for (std::size_t k = 0; k < n; ++k)
          u[k][d] = sol[static_cast<Eigen::Index>(k)];
      }
      it = 1;
    }
    std::vector<Vec<dim>> r(n), ap(n);
    apply(u, ap);
    for (std::size_t k = 0; k < n; ++k)
      r[k] = b[k] - ap[k];
    r_norm = std::sqrt(dot(r, r));
  } else {
    if (params_.drag_preconditioner == "block") {
      build_block_preconditioner(soil, water, mass, kick);
    } else {
      // the diagonal as blocks of one unknown
      block_start_.resize(n + 1);
      block_member_.resize(n);
      factor_start_.resize(n + 1);
      factor_.resize(n);
      for (std::size_t k = 0; k <= n; ++k)
        block_start_[k] = static_cast<int>(factor_start_[k] = k);
      for (std::size_t k = 0; k < n; ++k) {
        block_member_[k] = static_cast<int>(k);
        factor_[k] = 1.0 / (mass[k] + kick * diag_[k]);
      }
      overlapping_ = false;
      report_.blocks = report_.largest_block = 0;
    }
    const double target = params_.solver_tolerance * b_norm;
    it = conjugate_gradients(mass, kick, b, u, target, r_norm);
    if (r_norm > target)
      throw InstabilityError(
          "Unstable: the implicit drag solve did not converge in " + std::to_string(it) +
          " iterations (relative residual " + format_real(r_norm / b_norm) +
          ", Mixture/solver_tolerance = " + format_real(params_.solver_tolerance) + ").");
  }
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
  report_.iterations = it;
  report_.residual = r_norm / b_norm;
}

template class MixtureModel<2>;
template class MixtureModel<3>;

} // namespace caisson::sph
