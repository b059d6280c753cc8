#pragma once
/// @file
/// Consistent mapping of the structure's boundary motion onto the particle side's contact
/// surface (preCICE's "consistent" direction), and the way back from a point of that surface to
/// the reference configuration, where the force mapping (coupling/force_mapping.h) works.
///
/// ## Contract (dim = 2; flat arrays in the x0, y0, x1, y1, ... layout)
///
/// In:  an InterfacePolyline (reference vertices X_i in the structure's frame, ordered along the
///      boundary), the FE displacement u_i and velocity udot_i at each vertex *relative to the
///      structure frame* (empty arrays mean zero: the rigid mode), and the rigid motion of the
///      frame (RigidMotion).
/// Out: a ContactSurface in the world frame: vertices x_i, vertex velocities v_i, one outward
///      unit normal per segment, one boundary id per segment.
///
///      x_i = c + T + R(theta) (X_i + u_i - c)
///      v_i = V + omega e_z x R(theta) (X_i + u_i - c) + R(theta) udot_i
///
/// (T, V: translation and velocity of the frame; theta, omega: its rotation and angular velocity
/// about the frame point c, the rotation centre, given in reference coordinates.)  Along segment
/// s = (vertex s, vertex s+1), with local coordinate xi in [0, 1], position and velocity are
/// linear: x(s, xi) = (1 - xi) x_s + xi x_{s+1}, likewise v; this is the surface the particles
/// see, and the velocity a particle in contact takes from the wall.  The same (s, xi) names a
/// point in the reference configuration, X(s, xi) = (1 - xi) X_s + xi X_{s+1}: that is where a
/// contact force found on the deformed surface is handed to the force mapping (small
/// deformations: the traction is applied on the reference boundary, as the FE model assumes).
/// Forces found in the world frame are turned into the structure frame by
/// RigidMotion::to_frame() (identity while theta = 0).
///
/// Outward normals: the orientation of the polyline is fixed once, from the reference
/// configuration: for a closed polyline by the sign of its area (either direction of travel is
/// accepted); an open polyline must be told on which side the structure lies.  The normal of a
/// segment with tangent t = (x_{s+1} - x_s)/|...| is (t_y, -t_x) when the structure lies on the
/// left of the direction of travel (counter-clockwise), (-t_y, t_x) otherwise.

#include <array>
#include <cstddef>
#include <vector>

#include "common/interface_data.h"

namespace caisson::coupling {

using caisson::ContactSurface;

/// The rigid motion of the structure frame (world frame values).
struct RigidMotion {
  std::array<double, 2> translation{0.0, 0.0}; ///< T, displacement of the frame [m]
  std::array<double, 2> velocity{0.0, 0.0};    ///< V, velocity of the frame [m/s]
  double rotation = 0.0;                       ///< theta, counter-clockwise [rad]
  double angular_velocity = 0.0;               ///< omega [rad/s]
  std::array<double, 2> centre{0.0, 0.0};      ///< c, rotation centre, reference coordinates [m]

  /// A world-frame vector (a force) in the structure frame: R(-theta) w.
  std::array<double, 2> to_frame(const std::array<double, 2>& w) const;
  /// A structure-frame vector in the world frame: R(theta) w.
  std::array<double, 2> to_world(const std::array<double, 2>& w) const;
};

/// World-frame vectors (forces, flat x0, y0, x1, y1, ...) in the structure frame, R(-theta) w
/// each: what the force mapping needs of forces found on the deformed surface.
std::vector<double> vectors_to_frame(const RigidMotion& motion, const std::vector<double>& world);

/// A point on a polyline: segment, local coordinate and distance from the query point.
struct SurfacePoint {
  std::size_t segment = 0;
  double xi = 0.0;       ///< in [0, 1] along the segment
  double distance = 0.0; ///< from the query point to the surface point [m]
};

/// Which side of an open polyline the structure lies on, seen along the direction of travel.
enum class PolylineOrientation { automatic, structure_on_left, structure_on_right };

/// Maps vertex displacements and velocities of the structure onto the contact surface.
class DisplacementMapping {
public:
  /// Keeps a copy of `reference` (dim must be 2).  `orientation` automatic works for closed
  /// polylines only.  Throws std::invalid_argument for an inconsistent polyline (array sizes,
  /// fewer than 2 vertices, a segment of zero length, an open polyline of unknown orientation).
  explicit DisplacementMapping(const InterfacePolyline& reference,
                               PolylineOrientation orientation = PolylineOrientation::automatic);

  /// Fills `surface` (its storage is reused).  `displacements` and `velocities` have dim entries
  /// per vertex, relative to the structure frame, or are empty (zero).  Throws
  /// std::invalid_argument on a size mismatch and InstabilityError if a segment collapses.
  void update(const std::vector<double>& displacements, const std::vector<double>& velocities,
              const RigidMotion& motion, ContactSurface& surface) const;
  /// update() into a new surface.
  ContactSurface surface(const std::vector<double>& displacements,
                         const std::vector<double>& velocities, const RigidMotion& motion) const;

  /// X(s, xi): the reference-configuration point of local coordinate xi on segment s.
  std::array<double, 2> reference_point(std::size_t segment, double xi) const;
  /// reference_point() for many points, flat (x0, y0, x1, y1, ...), ready for
  /// ForceMapping::build().  `segments` and `xi` have one entry per point.
  std::vector<double> reference_points(const std::vector<std::size_t>& segments,
                                       const std::vector<double>& xi) const;

  const InterfacePolyline& reference() const { return reference_; }
  /// +1 if the structure lies on the left of the direction of travel, -1 if on the right.
  int orientation_sign() const { return sign_; }

private:
  InterfacePolyline reference_;
  int sign_ = 1;
};

/// The point of `surface` nearest to (x, y) (ties: the lowest segment index).
SurfacePoint closest_point(const ContactSurface& surface, const std::array<double, 2>& x);

} // namespace caisson::coupling
