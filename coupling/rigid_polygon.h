#pragma once
/// @file
/// A rigid structure of any polygonal section moving with a prescribed velocity (a footing, a
/// ramp): the simplest structure the coupled step (coupled_step.h) accepts.  deal.II-free.

#include <array>
#include <functional>
#include <vector>

#include "common/interface_data.h"

namespace caisson::coupling {

class RigidPolygon {
public:
  /// `vertices` counter-clockwise (the structure on the left), world frame at t = 0, flat
  /// x0, y0, ...; every edge is subdivided into segments no longer than `max_segment_length`;
  /// `velocity(t)` the translation velocity [m/s].
  RigidPolygon(const std::vector<double>& vertices, double max_segment_length,
               std::function<std::array<double, 2>(double)> velocity);

  const ContactSurface& surface() const { return surface_; }
  /// Stores the resultant of the contact forces on the polygon [N/m].
  void set_contact_forces(const std::vector<double>& points, const std::vector<double>& forces);
  /// Translates the polygon by the velocity at t + dt/2 over dt.
  void advance(double t, double dt);

  /// The resultant of the last contact forces on the polygon [N/m].
  const std::array<double, 2>& force() const { return force_; }
  /// The translation since t = 0 [m].
  const std::array<double, 2>& displacement() const { return displacement_; }

private:
  void update_velocities(double t);
  ContactSurface surface_;
  std::function<std::array<double, 2>(double)> velocity_;
  std::array<double, 2> force_{0.0, 0.0};
  std::array<double, 2> displacement_{0.0, 0.0};
};

} // namespace caisson::coupling
