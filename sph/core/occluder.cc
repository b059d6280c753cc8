#include "sph/core/occluder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace caisson::sph {

namespace {
double cross(const Vec<2>& a, const Vec<2>& b) {
  return a[0] * b[1] - a[1] * b[0];
}

/// Whether segments p1-p2 and q1-q2 intersect (touching counts).
bool segments_intersect(const Vec<2>& p1, const Vec<2>& p2, const Vec<2>& q1, const Vec<2>& q2) {
  const Vec<2> r = p2 - p1, s = q2 - q1;
  const double d = cross(r, s);
  const Vec<2> qp = q1 - p1;
  if (std::abs(d) < 1e-300) {
    // parallel: intersect only if collinear and overlapping
    if (std::abs(cross(qp, r)) > 1e-12 * (r.squaredNorm() + 1e-300))
      return false;
    const double rr = r.squaredNorm();
    if (rr == 0)
      return (q1 - p1).norm() < 1e-12;
    const double t0 = qp.dot(r) / rr, t1 = (q2 - p1).dot(r) / rr;
    return std::max(t0, t1) >= 0 && std::min(t0, t1) <= 1;
  }
  const double t = cross(qp, s) / d, u = cross(qp, r) / d;
  return t >= 0 && t <= 1 && u >= 0 && u <= 1;
}

double point_segment_distance(const Vec<2>& x, const Vec<2>& a, const Vec<2>& b) {
  const Vec<2> ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((x - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (x - (a + t * ab)).norm();
}
} // namespace

template <int dim>
void Occluder<dim>::set_polygon(const std::vector<Vec<dim>>& vertices, double tolerance) {
  polygon_.clear();
  box_ = BoundingBox<dim>();
  const std::size_t n = vertices.size();
  if (n < 3)
    return;
  if constexpr (dim != 2) {
    throw std::invalid_argument("Occluder: support-domain truncation is implemented in 2D only");
  } else {
    // Keep a vertex unless it lies within `tolerance` of the chord between the last kept vertex
    // and the next one.
    polygon_.push_back(vertices[0]);
    for (std::size_t k = 1; k < n; ++k) {
      const Vec<dim>& next = vertices[(k + 1) % n];
      if (point_segment_distance(vertices[k], polygon_.back(), next) > tolerance)
        polygon_.push_back(vertices[k]);
    }
    for (const auto& p : polygon_)
      box_.extend(p);
  }
}

template <int dim>
bool Occluder<dim>::inside(const Vec<dim>& x) const {
  if constexpr (dim != 2)
    return false;
  bool in = false;
  const std::size_t n = polygon_.size();
  for (std::size_t k = 0, j = n - 1; k < n; j = k++) {
    const Vec<dim>& a = polygon_[k];
    const Vec<dim>& b = polygon_[j];
    if ((a[1] > x[1]) != (b[1] > x[1]) &&
        x[0] < (b[0] - a[0]) * (x[1] - a[1]) / (b[1] - a[1]) + a[0])
      in = !in;
  }
  return in;
}

template <int dim>
bool Occluder<dim>::blocked(const Vec<dim>& a, const Vec<dim>& b) const {
  if constexpr (dim != 2)
    return false;
  if (empty())
    return false;
  // quick reject: both points on one side of the polygon's box
  for (int d = 0; d < dim; ++d)
    if ((a[d] < box_.lower[d] && b[d] < box_.lower[d]) ||
        (a[d] > box_.upper[d] && b[d] > box_.upper[d]))
      return false;
  const std::size_t n = polygon_.size();
  if constexpr (dim == 2) {
    for (std::size_t k = 0; k < n; ++k)
      if (segments_intersect(a, b, polygon_[k], polygon_[(k + 1) % n]))
        return true;
  }
  return inside(a); // wholly inside
}

template <int dim>
double Occluder<dim>::distance(const Vec<dim>& x) const {
  double d = std::numeric_limits<double>::infinity();
  if constexpr (dim == 2) {
    const std::size_t n = polygon_.size();
    for (std::size_t k = 0; k < n; ++k)
      d = std::min(d, point_segment_distance(x, polygon_[k], polygon_[(k + 1) % n]));
  }
  return d;
}

template <int dim>
void Occluder<dim>::mark_near(const std::vector<Vec<dim>>& x, double radius,
                              std::vector<char>& near) const {
  near.assign(x.size(), 0);
  if (empty())
    return;
  const long n = static_cast<long>(x.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    bool candidate = true;
    for (int d = 0; d < dim; ++d)
      candidate = candidate && x[k][d] > box_.lower[d] - radius && x[k][d] < box_.upper[d] + radius;
    if (candidate)
      near[k] = (distance(x[k]) < radius || inside(x[k])) ? 1 : 0;
  }
}

template class Occluder<2>;
template class Occluder<3>;

} // namespace caisson::sph
