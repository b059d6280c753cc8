#include "coupling/displacement_mapping.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "common/parameters.h"

namespace caisson::coupling {

// ---- RigidMotion ------------------------------------------------------------------------------

std::array<double, 2> RigidMotion::to_frame(const std::array<double, 2>& w) const {
  const double c = std::cos(rotation), s = std::sin(rotation);
  return {c * w[0] + s * w[1], -s * w[0] + c * w[1]};
}

std::array<double, 2> RigidMotion::to_world(const std::array<double, 2>& w) const {
  const double c = std::cos(rotation), s = std::sin(rotation);
  return {c * w[0] - s * w[1], s * w[0] + c * w[1]};
}

std::vector<double> vectors_to_frame(const RigidMotion& motion, const std::vector<double>& world) {
  if (world.size() % 2 != 0)
    throw std::invalid_argument("vectors_to_frame: " + std::to_string(world.size()) +
                                " entries, not a multiple of dim = 2");
  std::vector<double> out(world.size());
  for (std::size_t i = 0; i < world.size(); i += 2) {
    const auto v = motion.to_frame({world[i], world[i + 1]});
    out[i] = v[0];
    out[i + 1] = v[1];
  }
  return out;
}

// ---- ContactSurface ---------------------------------------------------------------------------

namespace {

std::array<double, 2> lerp(const std::vector<double>& a, std::size_t i, std::size_t j, double xi) {
  return {(1.0 - xi) * a[2 * i] + xi * a[2 * j], (1.0 - xi) * a[2 * i + 1] + xi * a[2 * j + 1]};
}

void check_segment(std::size_t s, std::size_t n_segments, const char* where) {
  if (s >= n_segments)
    throw std::invalid_argument(std::string(where) + ": segment " + std::to_string(s) +
                                " does not exist (" + std::to_string(n_segments) + " segments)");
}

} // namespace

// ---- DisplacementMapping ----------------------------------------------------------------------

DisplacementMapping::DisplacementMapping(const InterfacePolyline& reference,
                                         PolylineOrientation orientation)
    : reference_(reference) {
  const InterfacePolyline& p = reference_;
  if (p.dim != 2)
    throw std::invalid_argument("DisplacementMapping: InterfacePolyline::dim = " +
                                std::to_string(p.dim) + ", only dim = 2 is implemented");
  if (p.points.size() % 2 != 0)
    throw std::invalid_argument("DisplacementMapping: InterfacePolyline::points has " +
                                std::to_string(p.points.size()) +
                                " entries, not a multiple of dim = 2");
  const std::size_t n_v = p.n_vertices(), n_s = p.n_segments();
  if (n_v < 2)
    throw std::invalid_argument("DisplacementMapping: the polyline has " + std::to_string(n_v) +
                                " vertices; at least 2 are needed");
  if (p.segment_boundary_id.size() != n_s)
    throw std::invalid_argument("DisplacementMapping: InterfacePolyline::segment_boundary_id has " +
                                std::to_string(p.segment_boundary_id.size()) +
                                " entries, expected " + std::to_string(n_s) + " (one per segment)");
  double twice_area = 0.0;
  for (std::size_t s = 0; s < n_s; ++s) {
    const std::size_t a = s, b = (s + 1) % n_v;
    const double dx = p.points[2 * b] - p.points[2 * a];
    const double dy = p.points[2 * b + 1] - p.points[2 * a + 1];
    if (!(dx * dx + dy * dy > 0.0))
      throw std::invalid_argument("DisplacementMapping: segment " + std::to_string(s) +
                                  " of the reference polyline has zero length (vertices " +
                                  std::to_string(a) + " and " + std::to_string(b) + ")" +
                                  (p.closed && b == 0 ? "; a closed polyline must not repeat its "
                                                        "first vertex at the end"
                                                      : ""));
    twice_area += p.points[2 * a] * p.points[2 * b + 1] - p.points[2 * b] * p.points[2 * a + 1];
  }
  switch (orientation) {
  case PolylineOrientation::structure_on_left:
    sign_ = 1;
    break;
  case PolylineOrientation::structure_on_right:
    sign_ = -1;
    break;
  case PolylineOrientation::automatic:
    if (!p.closed)
      throw std::invalid_argument(
          "DisplacementMapping: the orientation of an open polyline cannot be inferred; pass "
          "PolylineOrientation::structure_on_left or structure_on_right");
    if (twice_area == 0.0)
      throw std::invalid_argument(
          "DisplacementMapping: the closed polyline encloses no area; its orientation is "
          "undefined");
    sign_ = twice_area > 0.0 ? 1 : -1;
    break;
  }
}

void DisplacementMapping::update(const std::vector<double>& displacements,
                                 const std::vector<double>& velocities, const RigidMotion& motion,
                                 ContactSurface& surface) const {
  const std::size_t n_v = reference_.n_vertices();
  if (!displacements.empty() && displacements.size() != 2 * n_v)
    throw std::invalid_argument("DisplacementMapping::update: displacements have " +
                                std::to_string(displacements.size()) + " entries, expected " +
                                std::to_string(2 * n_v) + " (dim = 2 per vertex) or none");
  if (!velocities.empty() && velocities.size() != 2 * n_v)
    throw std::invalid_argument("DisplacementMapping::update: velocities have " +
                                std::to_string(velocities.size()) + " entries, expected " +
                                std::to_string(2 * n_v) + " (dim = 2 per vertex) or none");
  surface.dim = 2;
  surface.closed = reference_.closed;
  surface.vertices.resize(2 * n_v);
  surface.velocities.resize(2 * n_v);
  surface.segment_boundary_id = reference_.segment_boundary_id;

  const double c = std::cos(motion.rotation), s = std::sin(motion.rotation);
  const double w = motion.angular_velocity;
  const auto& X = reference_.points;
  for (std::size_t i = 0; i < n_v; ++i) {
    const double ux = displacements.empty() ? 0.0 : displacements[2 * i];
    const double uy = displacements.empty() ? 0.0 : displacements[2 * i + 1];
    const double vx = velocities.empty() ? 0.0 : velocities[2 * i];
    const double vy = velocities.empty() ? 0.0 : velocities[2 * i + 1];
    const double ax = X[2 * i] + ux - motion.centre[0];
    const double ay = X[2 * i + 1] + uy - motion.centre[1];
    const double rx = c * ax - s * ay, ry = s * ax + c * ay; // R (X + u - c)
    surface.vertices[2 * i] = motion.centre[0] + motion.translation[0] + rx;
    surface.vertices[2 * i + 1] = motion.centre[1] + motion.translation[1] + ry;
    surface.velocities[2 * i] = motion.velocity[0] - w * ry + (c * vx - s * vy);
    surface.velocities[2 * i + 1] = motion.velocity[1] + w * rx + (s * vx + c * vy);
  }

  const std::size_t n_s = surface.n_segments();
  surface.normals.resize(2 * n_s);
  for (std::size_t k = 0; k < n_s; ++k) {
    const std::size_t b = surface.segment_end(k);
    const double dx = surface.vertices[2 * b] - surface.vertices[2 * k];
    const double dy = surface.vertices[2 * b + 1] - surface.vertices[2 * k + 1];
    const double len = std::sqrt(dx * dx + dy * dy);
    if (!(len > 0.0) || !std::isfinite(len))
      throw InstabilityError("Contact surface: segment " + std::to_string(k) + " (vertices " +
                             std::to_string(k) + " and " + std::to_string(b) + ", at (" +
                             format_real(surface.vertices[2 * k]) + ", " +
                             format_real(surface.vertices[2 * k + 1]) +
                             ")) has collapsed under the structure's displacement");
    surface.normals[2 * k] = sign_ * dy / len;
    surface.normals[2 * k + 1] = -sign_ * dx / len;
  }
}

ContactSurface DisplacementMapping::surface(const std::vector<double>& displacements,
                                            const std::vector<double>& velocities,
                                            const RigidMotion& motion) const {
  ContactSurface out;
  update(displacements, velocities, motion, out);
  return out;
}

std::array<double, 2> DisplacementMapping::reference_point(std::size_t segment, double xi) const {
  const std::size_t n_s = reference_.n_segments();
  check_segment(segment, n_s, "DisplacementMapping::reference_point");
  const std::size_t b = (segment + 1) % reference_.n_vertices();
  return lerp(reference_.points, segment, b, xi);
}

std::vector<double> DisplacementMapping::reference_points(const std::vector<std::size_t>& segments,
                                                          const std::vector<double>& xi) const {
  if (segments.size() != xi.size())
    throw std::invalid_argument(
        "DisplacementMapping::reference_points: " + std::to_string(segments.size()) +
        " segments but " + std::to_string(xi.size()) +
        " local coordinates; expected one of each per point");
  std::vector<double> out(2 * segments.size());
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const auto p = reference_point(segments[k], xi[k]);
    out[2 * k] = p[0];
    out[2 * k + 1] = p[1];
  }
  return out;
}

SurfacePoint closest_point(const ContactSurface& surface, const std::array<double, 2>& x) {
  const std::size_t n_s = surface.n_segments();
  if (n_s == 0)
    throw std::invalid_argument("closest_point: the contact surface has no segments");
  SurfacePoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const auto& v = surface.vertices;
  for (std::size_t s = 0; s < n_s; ++s) {
    const std::size_t b = surface.segment_end(s);
    const double ex = v[2 * b] - v[2 * s], ey = v[2 * b + 1] - v[2 * s + 1];
    const double len2 = ex * ex + ey * ey;
    double xi = len2 > 0.0 ? ((x[0] - v[2 * s]) * ex + (x[1] - v[2 * s + 1]) * ey) / len2 : 0.0;
    xi = xi < 0.0 ? 0.0 : (xi > 1.0 ? 1.0 : xi);
    const double dx = v[2 * s] + xi * ex - x[0], dy = v[2 * s + 1] + xi * ey - x[1];
    const double d2 = dx * dx + dy * dy;
    if (d2 < best_d2) {
      best_d2 = d2;
      best.segment = s;
      best.xi = xi;
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

} // namespace caisson::coupling
