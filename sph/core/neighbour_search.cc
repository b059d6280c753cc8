#include "sph/core/neighbour_search.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace caisson::sph {

template <int dim>
BoundingBox<dim> bounding_box(const std::vector<Vec<dim>>& x) {
  BoundingBox<dim> box;
  const long n = static_cast<long>(x.size());
#pragma omp parallel
  {
    BoundingBox<dim> local;
#pragma omp for schedule(static) nowait
    for (long i = 0; i < n; ++i)
      local.extend(x[static_cast<std::size_t>(i)]);
#pragma omp critical
    box.extend(local);
  }
  return box;
}

template <int dim>
void CellGrid<dim>::setup(const BoundingBox<dim>& box, double cell_size) {
  if (!(cell_size > 0))
    throw std::invalid_argument("CellGrid: cell size must be positive");
  cell_size_ = cell_size;
  inv_cell_size_ = 1.0 / cell_size;
  long total = 1;
  for (int d = 0; d < dim; ++d) {
    const double lo = box.empty() ? 0.0 : box.lower[d];
    const double hi = box.empty() ? 0.0 : box.upper[d];
    if (!std::isfinite(lo) || !std::isfinite(hi))
      throw std::runtime_error("CellGrid: particle positions are not finite");
    origin_[d] = lo - cell_size;
    const double cells = std::floor((hi - origin_[d]) * inv_cell_size_) + 2.0;
    if (cells > 1e8)
      throw std::runtime_error("CellGrid: particles spread over more than 1e8 cells in direction " +
                               std::to_string(d) + " (a particle has left the domain)");
    n_[d] = static_cast<int>(cells);
    total *= n_[d];
  }
  if (total > std::numeric_limits<int>::max() / 2)
    throw std::runtime_error("CellGrid: too many cells (a particle has left the domain)");
  n_cells_ = static_cast<int>(total);
}

template <int dim>
void CellList<dim>::build(const CellGrid<dim>& grid, const std::vector<Vec<dim>>& x) {
  const std::size_t n = x.size();
  const std::size_t n_cells = static_cast<std::size_t>(grid.n_cells());
  cell_of_.resize(n);
  index_.resize(n);
  packed_x_.resize(n);
  cell_start_.assign(n_cells + 1, 0);

  const long nl = static_cast<long>(n);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < nl; ++i)
    cell_of_[static_cast<std::size_t>(i)] = grid.index(x[static_cast<std::size_t>(i)]);

  // Counting sort (stable: particles of a cell keep their relative order).
  for (std::size_t i = 0; i < n; ++i)
    ++cell_start_[static_cast<std::size_t>(cell_of_[i]) + 1];
  for (std::size_t c = 0; c < n_cells; ++c)
    cell_start_[c + 1] += cell_start_[c];
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    index_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[i])]++)] =
        static_cast<int>(i);

#pragma omp parallel for schedule(static)
  for (long k = 0; k < nl; ++k)
    packed_x_[static_cast<std::size_t>(k)] =
        x[static_cast<std::size_t>(index_[static_cast<std::size_t>(k)])];
}

template BoundingBox<2> bounding_box(const std::vector<Vec<2>>&);
template BoundingBox<3> bounding_box(const std::vector<Vec<3>>&);
template class CellGrid<2>;
template class CellGrid<3>;
template class CellList<2>;
template class CellList<3>;

} // namespace caisson::sph
