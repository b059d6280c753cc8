#include "sph/core/kernel_correction.h"

#include <cmath>

namespace caisson::sph {

template <int dim>
void add_correction_moments(std::vector<Mat<dim>>& m, const std::vector<Vec<dim>>& x,
                            const CellGrid<dim>& grid, const CellList<dim>& source,
                            const double* volume, const WendlandC2<dim>& kernel,
                            const Visibility<dim>& visibility) {
  const long n = static_cast<long>(x.size());
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    Mat<dim> sum = Mat<dim>::Zero();
    for_each_visible_neighbour(grid, source, x[a], a, kernel.support2(), visibility,
                               [&](int jb, const Vec<dim>& xab, double r2) {
                                 sum += correction_moment<dim>(volume[jb] * kernel.f(std::sqrt(r2)),
                                                               xab);
                               });
    m[a] += sum;
  }
}

template <int dim>
void invert_correction(std::vector<Mat<dim>>& m, double min_det) {
  const long n = static_cast<long>(m.size());
#pragma omp parallel for schedule(static)
  for (long ia = 0; ia < n; ++ia) {
    auto& ma = m[static_cast<std::size_t>(ia)];
    ma = inverted_correction<dim>(ma, min_det);
  }
}

template void add_correction_moments(std::vector<Mat<2>>&, const std::vector<Vec<2>>&,
                                     const CellGrid<2>&, const CellList<2>&, const double*,
                                     const WendlandC2<2>&, const Visibility<2>&);
template void add_correction_moments(std::vector<Mat<3>>&, const std::vector<Vec<3>>&,
                                     const CellGrid<3>&, const CellList<3>&, const double*,
                                     const WendlandC2<3>&, const Visibility<3>&);
template void invert_correction(std::vector<Mat<2>>&, double);
template void invert_correction(std::vector<Mat<3>>&, double);

} // namespace caisson::sph
