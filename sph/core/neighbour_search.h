#pragma once
/// @file
/// Cell-linked-list neighbour search shared by all phases.
///
/// One `CellGrid` (cell size = kernel support 2h) covers the bounding box of all particles of
/// all phases; every phase gets its own `CellList` on that grid.  A pair loop for particle i of
/// phase A over the neighbours in phase B is `for_each_neighbour(grid, list_B, x_i, f)`.
///
/// The cell list sorts particle indices by cell (counting sort, every step) and keeps a packed
/// copy of the positions in that order, so that the distance checks of the inner loop read
/// contiguous memory.  `reorder_by_cell` additionally permutes the phase's arrays into cell
/// order (periodically), so that the neighbour data read through the index is near-contiguous.
///
/// Cells are numbered with x fastest, so the three cells (cx-1..cx+1) of one row are one
/// contiguous index range: a 2D query visits 3 ranges, a 3D query 9.

#include <array>
#include <vector>

#include "sph/core/types.h"

namespace caisson::sph {

/// An axis-aligned box.
template <int dim>
struct BoundingBox {
  Vec<dim> lower = Vec<dim>::Constant(1e300);
  Vec<dim> upper = Vec<dim>::Constant(-1e300);
  void extend(const Vec<dim>& p) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  void extend(const BoundingBox& b) {
    lower = lower.cwiseMin(b.lower);
    upper = upper.cwiseMax(b.upper);
  }
  bool empty() const { return (upper.array() < lower.array()).any(); }
};

/// Bounding box of a set of points (OpenMP reduction).
template <int dim>
BoundingBox<dim> bounding_box(const std::vector<Vec<dim>>& x);

/// The uniform grid of cells.
template <int dim>
class CellGrid {
public:
  /// Covers `box` (grown by one cell on every side) with cells of edge `cell_size`.
  void setup(const BoundingBox<dim>& box, double cell_size);

  /// Integer cell coordinates of a point (clamped into the grid).
  std::array<int, dim> coords(const Vec<dim>& p) const {
    std::array<int, dim> c;
    for (int d = 0; d < dim; ++d) {
      int k = static_cast<int>((p[d] - origin_[d]) * inv_cell_size_);
      c[d] = k < 0 ? 0 : (k >= n_[d] ? n_[d] - 1 : k);
    }
    return c;
  }
  /// Linear cell index (x fastest).
  int index(const std::array<int, dim>& c) const {
    int i = c[dim - 1];
    for (int d = dim - 2; d >= 0; --d)
      i = i * n_[d] + c[d];
    return i;
  }
  int index(const Vec<dim>& p) const { return index(coords(p)); }

  int n_cells() const { return n_cells_; }
  int n(int d) const { return n_[d]; }
  double cell_size() const { return cell_size_; }
  const Vec<dim>& origin() const { return origin_; }

private:
  Vec<dim> origin_ = Vec<dim>::Zero();
  double cell_size_ = 1.0, inv_cell_size_ = 1.0;
  std::array<int, dim> n_{};
  int n_cells_ = 0;
};

/// The particles of one phase sorted by cell.
template <int dim>
class CellList {
public:
  /// Sorts the particles with positions `x` into the cells of `grid`.
  void build(const CellGrid<dim>& grid, const std::vector<Vec<dim>>& x);

  /// First entry of cell c in `index()`/`packed_x()`; cell c holds [start(c), start(c+1)).
  int start(int c) const { return cell_start_[static_cast<std::size_t>(c)]; }
  /// Particle index of sorted entry k.
  const std::vector<int>& index() const { return index_; }
  /// Position of sorted entry k.
  const std::vector<Vec<dim>>& packed_x() const { return packed_x_; }
  std::size_t size() const { return index_.size(); }

private:
  std::vector<int> cell_start_;
  std::vector<int> index_;
  std::vector<int> cell_of_;
  std::vector<Vec<dim>> packed_x_;
};

/// Calls f(j, x_ij, r2) for every particle j of `list` with r2 = |x_i - x_j|^2 < r2_max,
/// x_ij = x_i - x_j.  Includes j = i when `list` is the particle's own phase (r2 = 0).
template <int dim, class F>
inline void for_each_neighbour(const CellGrid<dim>& grid, const CellList<dim>& list,
                               const Vec<dim>& xi, double r2_max, F&& f) {
  const auto c = grid.coords(xi);
  const int x0 = c[0] > 0 ? c[0] - 1 : 0;
  const int x1 = c[0] + 1 < grid.n(0) ? c[0] + 1 : grid.n(0) - 1;
  const auto& px = list.packed_x();
  const auto& idx = list.index();
  const auto visit_row = [&](std::array<int, dim> row) {
    row[0] = x0;
    const int begin = list.start(grid.index(row));
    row[0] = x1;
    const int end = list.start(grid.index(row) + 1);
    for (int k = begin; k < end; ++k) {
      const Vec<dim> d = xi - px[static_cast<std::size_t>(k)];
      const double r2 = d.squaredNorm();
      if (r2 < r2_max)
        f(idx[static_cast<std::size_t>(k)], d, r2);
    }
  };
  if constexpr (dim == 2) {
    for (int y = (c[1] > 0 ? c[1] - 1 : 0); y <= (c[1] + 1 < grid.n(1) ? c[1] + 1 : c[1]); ++y)
      visit_row({0, y});
  } else {
    for (int z = (c[2] > 0 ? c[2] - 1 : 0); z <= (c[2] + 1 < grid.n(2) ? c[2] + 1 : c[2]); ++z)
      for (int y = (c[1] > 0 ? c[1] - 1 : 0); y <= (c[1] + 1 < grid.n(1) ? c[1] + 1 : c[1]); ++y)
        visit_row({0, y, z});
  }
}

/// Permutation that sorts a phase into cell order (the list's sorted index).
template <int dim>
std::vector<int> cell_order(const CellList<dim>& list) {
  return list.index();
}

} // namespace caisson::sph
