#include "sph/mixture/block_preconditioner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/parameters.h"
#include "sph/core/counting_sort.h"

namespace caisson::sph {

void invert_spd_block(double* a, std::size_t s, SpdInverseScratch& scratch) {
  // Cholesky, in place on the lower triangle, right-looking: column j of L, then the rank-one
  // update of the trailing lower triangle.  (The factorisation and inverse of the overlapping
  // blocks, up to ~60 unknowns, would dominate the step without the contiguous axpys.)
  auto& col = scratch.column;
  col.resize(s);
  for (std::size_t j = 0; j < s; ++j) {
    const double djj = a[j * s + j];
    if (!(djj > 0))
      throw std::domain_error("invert_spd_block: the " + std::to_string(s) + " x " +
                              std::to_string(s) + " matrix is not positive definite (pivot " +
                              std::to_string(j) + " is " + format_real(djj) + ")");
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
  // The explicit inverse A^-1 = L^-T L^-1: the CG then applies the block as one dense product
  // (no divisions, no dependent chains; the triangular solves took ~40% of the CG time).
  // X = L^-1 (lower) row by row: X_i = (e_i - sum_{q<i} L_iq X_q) / L_ii.
  auto& inv = scratch.lower_inverse;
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

namespace {

/// The grouping position of every unknown: its own for the soil; for a water particle that of
/// the soil particle of the soil row in which it has the largest weight (the closest one: its
/// co-located soil particle in the pores, the nearest one at a free surface of the soil), its
/// own for water without soil around.  (Measured on the mixture block with free water of
/// test_mixture: 96 CG iterations, against 159 with the water in the cells of its own
/// positions.)
template <int dim>
std::vector<Vec<dim>> grouping_positions(const DragOperator<dim>& drag,
                                         const std::vector<Vec<dim>>& soil_x,
                                         const std::vector<Vec<dim>>& water_x) {
  const std::size_t ns = soil_x.size(), nw = water_x.size();
  std::vector<Vec<dim>> at(ns + nw);
  for (std::size_t i = 0; i < ns; ++i)
    at[i] = soil_x[i];
  for (std::size_t a = 0; a < nw; ++a) {
    const std::size_t k = ns + a;
    int closest = -1;
    double best = 0.0;
    for (int e = drag.column_begin(k); e < drag.column_end(k); ++e) {
      const int row = drag.entry_row(e);
      if (static_cast<std::size_t>(row) < ns && drag.entry_weight(e) > best) {
        best = drag.entry_weight(e);
        closest = row;
      }
    }
    at[k] = closest >= 0 ? soil_x[static_cast<std::size_t>(closest)] : water_x[a];
  }
  return at;
}

/// The (cell, unknown) memberships: every unknown joins the cells from floor((x - o) / e) to
/// floor((x + o) / e) in each direction (one cell for o = 0), the cell as its index `key` in
/// the lexicographic order of the cells' bounding box, the unknowns in increasing order (`who`).
/// Returns the number of cells of the box.
template <int dim>
double cell_memberships(const std::vector<Vec<dim>>& at, double edge, double overlap,
                        std::vector<std::uint64_t>& key, std::vector<int>& who) {
  const std::size_t n = at.size();
  const double inv_edge = 1.0 / edge;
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
  key.clear();
  who.clear();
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
  return boxes;
}

/// The memberships in the order of their keys, stable: a counting sort over the bounding box of
/// the cells (std::sort of (key, index) gives the same order and is the fallback for a sparse
/// box; a serial std::sort took ~2% of the caisson step).
std::vector<int> order_by_key(const std::vector<std::uint64_t>& key, double boxes) {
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
  return order;
}

/// Each thread's scratch of the blocks' assembly and inversion.
struct BlockScratch {
  // the rows of B that touch the block: slot[row] indexes the row's bucket of (member, weight)
  std::vector<int> slot, slot_row, fill;
  std::vector<std::pair<std::size_t, double>> bucket;
  std::vector<double> diagonal;
  std::vector<double> dense; ///< the dual blocks' scattered row (assemble_dual_block)
  SpdInverseScratch inverse;
};

/// The block of M + kick B^T D B over the unknowns members[0 .. s) into the zeroed s x s `a`,
/// lower triangle.
template <int dim>
void assemble_block(const DragOperator<dim>& drag, const std::vector<double>& mass, double kick,
                    const int* members, std::size_t s, double* a, BlockScratch& scratch) {
  auto& slot = scratch.slot;
  auto& slot_row = scratch.slot_row;
  auto& fill = scratch.fill;
  auto& bucket = scratch.bucket;
  slot_row.clear();
  fill.clear();
  // the rows' buckets, members in increasing order (the columns are visited in block order)
  for (std::size_t p = 0; p < s; ++p) {
    const auto k = static_cast<std::size_t>(members[p]);
    a[p * s + p] = mass[k];
    for (int e = drag.column_begin(k); e < drag.column_end(k); ++e) {
      const auto row = static_cast<std::size_t>(drag.entry_row(e));
      if (slot[row] < 0) {
        slot[row] = static_cast<int>(slot_row.size());
        slot_row.push_back(static_cast<int>(row));
        fill.push_back(0);
        bucket.resize(slot_row.size() * s);
      }
      const auto t = static_cast<std::size_t>(slot[row]);
      bucket[t * s + static_cast<std::size_t>(fill[t]++)] = {p, drag.entry_weight(e)};
    }
  }
  // every row adds kick D_r B_rp B_rq to the block's (p, q), lower triangle (p >= q)
  for (std::size_t t = 0; t < slot_row.size(); ++t) {
    const auto row = static_cast<std::size_t>(slot_row[t]);
    const double dr = kick * drag.row_factor(row);
    const auto* e = bucket.data() + t * s;
    for (int u = 0; u < fill[t]; ++u)
      for (int w = 0; w <= u; ++w)
        a[e[u].first * s + e[w].first] += dr * e[u].second * e[w].second;
    slot[row] = -1;
  }
}

/// The block of the dual operator K^-1 + B M^-1 B^T over the rows members[0 .. s) into the
/// zeroed s x s `a`, lower triangle: (p, q) is the sparse product of rows p and q weighted by
/// M^-1, the row q scattered into `dense` (indexed by the unknowns, all zero on entry and on
/// return).
template <int dim>
void assemble_dual_block(const DragOperator<dim>& drag, const std::vector<double>& inverse_mass,
                         const std::vector<double>& inverse_stiffness, const int* members,
                         std::size_t s, double* a, std::vector<double>& dense) {
  for (std::size_t q = 0; q < s; ++q) {
    const auto j = static_cast<std::size_t>(members[q]);
    for (int e = drag.row_begin(j); e < drag.row_end(j); ++e) {
      const auto k = static_cast<std::size_t>(drag.row_entry_column(e));
      dense[k] = drag.row_entry_weight(e) * inverse_mass[k];
    }
    for (std::size_t p = q; p < s; ++p) {
      const auto i = static_cast<std::size_t>(members[p]);
      double sum = p == q ? inverse_stiffness[i] : 0.0;
      for (int e = drag.row_begin(i); e < drag.row_end(i); ++e)
        sum += drag.row_entry_weight(e) * dense[static_cast<std::size_t>(drag.row_entry_column(e))];
      a[p * s + q] = sum;
    }
    for (int e = drag.row_begin(j); e < drag.row_end(j); ++e)
      dense[static_cast<std::size_t>(drag.row_entry_column(e))] = 0.0;
  }
}

/// Inverts the block `a` in place; should round-off make a pivot non-positive (a principal
/// block of the SPD operator is SPD), the block falls back to its diagonal.
void invert_or_diagonal(double* a, std::size_t s, BlockScratch& scratch) {
  auto& diagonal = scratch.diagonal;
  diagonal.resize(s);
  for (std::size_t p = 0; p < s; ++p)
    diagonal[p] = a[p * s + p];
  try {
    invert_spd_block(a, s, scratch.inverse);
  } catch (const std::domain_error&) {
    std::fill(a, a + s * s, 0.0);
    for (std::size_t p = 0; p < s; ++p)
      a[p * s + p] = 1.0 / diagonal[p];
  }
}

} // namespace

template <int dim>
void BlockPreconditioner<dim>::build(const DragOperator<dim>& drag, const Vector& soil_x,
                                     const Vector& water_x, const std::vector<double>& mass,
                                     double kick, double edge, double overlap) {
  residual_weight_.clear();
  group(grouping_positions(drag, soil_x, water_x), edge, overlap);
  factorise(drag, mass, kick);
}

template <int dim>
void BlockPreconditioner<dim>::build_dual(const DragOperator<dim>& drag, const Vector& soil_x,
                                          const std::vector<double>& inverse_mass,
                                          const std::vector<double>& inverse_stiffness, double edge,
                                          double overlap) {
  group(soil_x, edge, overlap);
  invert_blocks([&](BlockScratch& scratch) { scratch.dense.assign(drag.n_unknowns(), 0.0); },
                [&](const int* members, std::size_t s, double* a, BlockScratch& scratch) {
                  assemble_dual_block(drag, inverse_mass, inverse_stiffness, members, s, a,
                                      scratch.dense);
                });
}

template <int dim>
void BlockPreconditioner<dim>::group(const Vector& at, double edge, double overlap) {
  n_unknowns_ = at.size();
  std::vector<std::uint64_t> key;
  std::vector<int> who;
  const double boxes = cell_memberships(at, edge, overlap, key, who);
  const std::vector<int> order = order_by_key(key, boxes);
  // the cells in lexicographic order, the members of a cell by index
  const std::size_t n_members = key.size();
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
  overlapping_ = n_members > n_unknowns_;
  if (overlapping_) {
    counting_sort(block_member_, n_unknowns_, place_start_, place_);
    w_.resize(n_members);
  }
}

template <int dim>
std::size_t BlockPreconditioner<dim>::size_inverses() {
  const std::size_t nb = n_blocks();
  inverse_start_.resize(nb + 1);
  inverse_start_[0] = 0;
  largest_ = 0;
  for (std::size_t g = 0; g < nb; ++g) {
    const auto s = static_cast<std::size_t>(block_start_[g + 1] - block_start_[g]);
    inverse_start_[g + 1] = inverse_start_[g] + s * s;
    largest_ = std::max(largest_, s);
  }
  inverse_.assign(inverse_start_[nb], 0.0);
  return nb;
}

template <int dim>
void BlockPreconditioner<dim>::factorise(const DragOperator<dim>& drag,
                                         const std::vector<double>& mass, double kick) {
  invert_blocks([&](BlockScratch& scratch) { scratch.slot.assign(drag.n_rows(), -1); },
                [&](const int* members, std::size_t s, double* a, BlockScratch& scratch) {
                  assemble_block(drag, mass, kick, members, s, a, scratch);
                });
}

template <int dim>
template <class Prepare, class Assemble>
void BlockPreconditioner<dim>::invert_blocks(const Prepare& prepare, const Assemble& assemble) {
  const long nbl = static_cast<long>(size_inverses());
#pragma omp parallel
  {
    BlockScratch scratch;
    prepare(scratch);
#pragma omp for schedule(static)
    for (long gg = 0; gg < nbl; ++gg) {
      const auto g = static_cast<std::size_t>(gg);
      const int first = block_start_[g];
      const auto s = static_cast<std::size_t>(block_start_[g + 1] - first);
      double* a = inverse_.data() + inverse_start_[g];
      assemble(block_member_.data() + first, s, a, scratch);
      invert_or_diagonal(a, s, scratch);
    }
  }
  store_single();
}

template <int dim>
void BlockPreconditioner<dim>::store_single() {
  const std::size_t nb = n_blocks();
  padded_start_.resize(nb + 1);
  padded_start_[0] = 0;
  for (std::size_t g = 0; g < nb; ++g) {
    const auto s = static_cast<std::size_t>(block_start_[g + 1] - block_start_[g]);
    padded_start_[g + 1] = padded_start_[g] + s * padded(s);
  }
  inverse_f_.assign(padded_start_[nb], 0.0f);
  const long nbl = static_cast<long>(nb);
#pragma omp parallel for schedule(static)
  for (long gg = 0; gg < nbl; ++gg) {
    const auto g = static_cast<std::size_t>(gg);
    const auto s = static_cast<std::size_t>(block_start_[g + 1] - block_start_[g]);
    const std::size_t ld = padded(s);
    const double* a = inverse_.data() + inverse_start_[g];
    float* f = inverse_f_.data() + padded_start_[g];
    for (std::size_t q = 0; q < s; ++q)
      for (std::size_t i = 0; i < s; ++i)
        f[q * ld + i] = static_cast<float>(a[q * s + i]);
  }
}

template <int dim>
void BlockPreconditioner<dim>::build_diagonal(const std::vector<double>& mass, double kick,
                                              const std::vector<double>& diagonal) {
  const std::size_t n = mass.size();
  residual_weight_.clear();
  n_unknowns_ = n;
  block_start_.resize(n + 1);
  block_member_.resize(n);
  inverse_start_.resize(n + 1);
  inverse_.resize(n);
  for (std::size_t k = 0; k <= n; ++k)
    block_start_[k] = static_cast<int>(inverse_start_[k] = k);
  for (std::size_t k = 0; k < n; ++k) {
    block_member_[k] = static_cast<int>(k);
    inverse_[k] = 1.0 / (mass[k] + kick * diagonal[k]);
  }
  overlapping_ = false;
  largest_ = n > 0 ? 1 : 0;
  store_single();
}

template class BlockPreconditioner<2>;
template class BlockPreconditioner<3>;

} // namespace caisson::sph
