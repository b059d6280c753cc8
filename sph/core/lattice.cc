#include "sph/core/lattice.h"

#include <cmath>

namespace caisson::sph {

template <int dim>
std::vector<Vec<dim>> lattice_in_box(const Vec<dim>& lower, const Vec<dim>& upper, double dx,
                                     const std::function<bool(const Vec<dim>&)>& keep) {
  std::array<long, dim> n;
  for (int d = 0; d < dim; ++d)
    n[d] = std::max(0L, static_cast<long>(std::floor((upper[d] - lower[d]) / dx + 1e-9)));
  std::vector<Vec<dim>> out;
  std::array<long, dim> i{};
  long total = 1;
  for (int d = 0; d < dim; ++d)
    total *= n[d];
  out.reserve(static_cast<std::size_t>(total));
  for (long k = 0; k < total; ++k) {
    long r = k;
    Vec<dim> p;
    for (int d = 0; d < dim; ++d) {
      i[d] = r % n[d];
      r /= n[d];
      p[d] = lower[d] + (static_cast<double>(i[d]) + 0.5) * dx;
    }
    if (!keep || keep(p))
      out.push_back(p);
  }
  return out;
}

template <int dim>
std::vector<Vec<dim>> tank_walls(const Vec<dim>& lower, const Vec<dim>& upper, double dx,
                                 int layers, bool open_top) {
  const double t = layers * dx;
  Vec<dim> lo = lower - Vec<dim>::Constant(t);
  Vec<dim> hi = upper + Vec<dim>::Constant(t);
  if (open_top)
    hi[dim - 1] = upper[dim - 1];
  const double eps = 1e-9 * dx;
  return lattice_in_box<dim>(lo, hi, dx, [&](const Vec<dim>& p) {
    for (int d = 0; d < dim; ++d)
      if (p[d] < lower[d] - eps || p[d] > upper[d] + eps)
        return true;
    return false;
  });
}

template <int dim>
std::vector<Vec<dim>> normals_towards_box(const std::vector<Vec<dim>>& points,
                                          const Vec<dim>& lower, const Vec<dim>& upper) {
  std::vector<Vec<dim>> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    const Vec<dim> q = p.cwiseMax(lower).cwiseMin(upper);
    const Vec<dim> d = q - p;
    const double n = d.norm();
    out.push_back(n > 0 ? Vec<dim>(d / n) : Vec<dim>::Zero());
  }
  return out;
}

template std::vector<Vec<2>> lattice_in_box(const Vec<2>&, const Vec<2>&, double,
                                            const std::function<bool(const Vec<2>&)>&);
template std::vector<Vec<3>> lattice_in_box(const Vec<3>&, const Vec<3>&, double,
                                            const std::function<bool(const Vec<3>&)>&);
template std::vector<Vec<2>> tank_walls(const Vec<2>&, const Vec<2>&, double, int, bool);
template std::vector<Vec<3>> tank_walls(const Vec<3>&, const Vec<3>&, double, int, bool);
template std::vector<Vec<2>> normals_towards_box(const std::vector<Vec<2>>&, const Vec<2>&,
                                                 const Vec<2>&);
template std::vector<Vec<3>> normals_towards_box(const std::vector<Vec<3>>&, const Vec<3>&,
                                                 const Vec<3>&);

} // namespace caisson::sph
