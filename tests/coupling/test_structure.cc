// Tests of the structure side of the coupled loop (coupling/structure.h): the wall outline, the
// velocity schedule and the frame motion, the rigid structure, the FE structure (deal.II) and
// the parameters.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include "common/error.h"
#include "common/interface_data.h"
#include "common/parameters.h"
#include "coupling/displacement_mapping.h"
#include "coupling/force_mapping.h"
#include "coupling/structure.h"
#include "fem/elastic_structure.h"
#include "fem/geometry.h"

using namespace caisson;
using namespace caisson::coupling;

namespace {

/// The FE structure settings of the quasi-static (massless) wall, whose contracts the tests
/// below check (the default is the dynamic, Newmark wall).
FemStructureParameters quasi_static() {
  FemStructureParameters p;
  p.dynamics = FemStructureParameters::Dynamics::quasi_static;
  return p;
}

/// The outline as a ContactSurface in the structure frame (for closest_point()).
ContactSurface as_surface(const InterfacePolyline& p) {
  return DisplacementMapping(p, PolylineOrientation::structure_on_left).surface({}, {}, {});
}

double segment_length(const InterfacePolyline& p, std::size_t s) {
  return std::hypot(p.points[2 * s + 2] - p.points[2 * s],
                    p.points[2 * s + 3] - p.points[2 * s + 1]);
}

/// `n` point forces that load the outer face x = x_outer (world: the current tip's x) of the
/// wall over 0 < y < height with the uniform pressure `p` (force on the structure -p dy in x).
void outer_face_pressure(const Structure& s, const fem::CaissonWallGeometry& g, double p, int n,
                         std::vector<double>& points, std::vector<double>& forces) {
  const auto tip = s.reference_point();
  points.clear();
  forces.clear();
  const double dy = g.height / n;
  for (int k = 0; k < n; ++k) {
    points.push_back(tip[0]);
    points.push_back(tip[1] + (k + 0.5) * dy);
    forces.push_back(-p * dy);
    forces.push_back(0.0);
  }
}

/// The uniform pressure `p` on the outer face (id 0) as one point force per segment of the
/// current surface, at its midpoint, of -p times the segment's reference length in x: a load
/// that follows the deformed surface (as the particles' contacts do) and whose reference points
/// and frame forces do not depend on the deformation.
void surface_pressure(const FemStructure& s, double p, std::vector<double>& points,
                      std::vector<double>& forces) {
  const ContactSurface& c = s.surface();
  const InterfacePolyline& X = s.displacement_mapping().reference();
  points.clear();
  forces.clear();
  for (std::size_t k = 0; k < c.n_segments(); ++k) {
    if (c.segment_boundary_id[k] != 0)
      continue;
    const auto x = c.point(k, 0.5);
    points.insert(points.end(), {x[0], x[1]});
    forces.insert(forces.end(), {-p * segment_length(X, k), 0.0});
  }
}

/// The vertical displacement of the schedule "0:-1, 36:-1, 40:0, 50:0.5" from 0 to t.
double exact_constant(double t) {
  if (t < 40)
    return -t;
  if (t < 50)
    return -40;
  return -40 + 0.5 * (t - 50);
}
double exact_linear(double t) {
  if (t < 36)
    return -t;
  if (t < 40) // v = -1 + (t - 36)/4
    return -t + (t - 36) * (t - 36) / 8;
  if (t < 50) // v = 0.05 (t - 40)
    return -38 + (t - 40) * (t - 40) / 40;
  return -35.5 + 0.5 * (t - 50);
}

FrameMotionParameters motion_parameters(const std::map<std::string, std::string>& values) {
  FrameMotionParameters p;
  MapParameterReader reader(values);
  {
    Section s(reader, "Structure");
    Section m(reader, "Motion");
    p.declare(reader);
  }
  REQUIRE(reader.unused().empty());
  return p;
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

} // namespace

// ---------------------------------------------------------------------------------------------
TEST_CASE("outline: the FE polyline lies on it, ids and orientation agree",
          "[coupling][structure]") {
  // Both are the same straight faces; the FE vertices are computed by linear interpolation of
  // the face ends, so they lie on the outline to round-off (~1e-14 m at 40 m); 1e-9 m fails for
  // any misplaced face or vertex.
  std::vector<fem::CaissonWallGeometry> geometries(4);
  geometries[1].tip_width = 0.5;  // flat tip: ids 0, 1, 2, 3
  geometries[2].tip_width = 3.6;  // no bevel: ids 0, 1, 3
  geometries[3].blade_angle = 60; // a steeper blade,
  geometries[3].cell_size = 0.45; // other cells
  for (const auto& g : geometries) {
    dealii::Triangulation<2> tria;
    fem::make_caisson_wall(tria, g);
    fem::ElasticStructure<2> fe(tria, fem::ElasticParameters{},
                                std::vector<dealii::types::boundary_id>{0, 1, 2, 3});
    fe.add_dirichlet_boundary(4);
    fe.setup_system();
    const InterfacePolyline& poly = fe.interface_polyline();
    const double h = 0.1;
    const InterfacePolyline outline = caisson_wall_outline(g, h);
    INFO("tip_width " << g.tip_width << ", blade_angle " << g.blade_angle);
    REQUIRE_FALSE(outline.closed);
    REQUIRE(outline.segment_boundary_id.size() == outline.n_segments());
    const ContactSurface surface = as_surface(outline);
    for (std::size_t i = 0; i < poly.n_vertices(); ++i) {
      const SurfacePoint sp = closest_point(surface, {poly.points[2 * i], poly.points[2 * i + 1]});
      CHECK(sp.distance < 1e-9);
    }
    for (std::size_t s = 0; s < poly.n_segments(); ++s) {
      const std::array<double, 2> mid{0.5 * (poly.points[2 * s] + poly.points[2 * s + 2]),
                                      0.5 * (poly.points[2 * s + 1] + poly.points[2 * s + 3])};
      const SurfacePoint sp = closest_point(surface, mid);
      CHECK(sp.distance < 1e-9);
      CHECK(outline.segment_boundary_id[sp.segment] == poly.segment_boundary_id[s]);
      // Same direction of travel (structure on the left of both).
      const double tx = poly.points[2 * s + 2] - poly.points[2 * s];
      const double ty = poly.points[2 * s + 3] - poly.points[2 * s + 1];
      const std::size_t o = sp.segment;
      const double ux = outline.points[2 * o + 2] - outline.points[2 * o];
      const double uy = outline.points[2 * o + 3] - outline.points[2 * o + 1];
      CHECK((tx * ux + ty * uy) / std::hypot(tx, ty) / std::hypot(ux, uy) ==
            Approx(1.0).epsilon(1e-12));
    }
    // Same ends.
    const std::size_t n = poly.n_vertices(), m = outline.n_vertices();
    CHECK(std::abs(outline.points[0] - poly.points[0]) < 1e-12);
    CHECK(std::abs(outline.points[1] - poly.points[1]) < 1e-12);
    CHECK(std::abs(outline.points[2 * m - 2] - poly.points[2 * n - 2]) < 1e-12);
    CHECK(std::abs(outline.points[2 * m - 1] - poly.points[2 * n - 1]) < 1e-12);

    // Length: the perimeter of the coupling faces, analytic; every segment <= h.
    const double T = g.thickness, w = g.tip_width, H = g.height;
    const double hb = w < T ? g.bevel_height() : 0.0;
    const double bevel = std::hypot(T - w, hb);
    double length = 0, by_id[4] = {0, 0, 0, 0}, longest = 0;
    for (std::size_t s = 0; s < outline.n_segments(); ++s) {
      const double l = segment_length(outline, s);
      length += l;
      by_id[outline.segment_boundary_id[s]] += l;
      longest = std::max(longest, l);
    }
    CHECK(longest <= h * (1 + 1e-12));
    CHECK(length == Approx((H - hb) + bevel + w + H).epsilon(1e-13));
    CHECK(by_id[0] == Approx(H).epsilon(1e-13));
    CHECK(by_id[1] == Approx(H - hb).epsilon(1e-13));
    CHECK(by_id[2] == Approx(bevel).margin(1e-12));
    CHECK(by_id[3] == Approx(w).margin(1e-12));

    // The section area agrees with the FE mesh.
    CHECK(caisson_wall_area_below(g, H) == Approx(dealii::GridTools::volume(tria)).epsilon(1e-12));
  }
  CHECK_THROWS_AS(caisson_wall_outline(fem::CaissonWallGeometry{}, 0.0), std::invalid_argument);
}

TEST_CASE("outline: the area below a height", "[coupling][structure]") {
  fem::CaissonWallGeometry g; // sharp 45-degree tip: bevel height = thickness = 3.6
  CHECK(caisson_wall_area_below(g, -1) == 0.0);
  CHECK(caisson_wall_area_below(g, 1.8) == Approx(0.5 * 1.8 * 1.8).epsilon(1e-14));
  CHECK(caisson_wall_area_below(g, 15) == Approx(0.5 * 3.6 * 3.6 + 3.6 * 11.4).epsilon(1e-14));
  CHECK(caisson_wall_area_below(g, 100) == Approx(137.52).epsilon(1e-14));
  g.tip_width = 1.6; // bevel height 2
  CHECK(caisson_wall_area_below(g, 1) == Approx(1.6 + 0.5 * 2.0 * 1 / 2).epsilon(1e-14));
}

// ---------------------------------------------------------------------------------------------
TEST_CASE("prescribed motion: exact positions for any dt, constant and linear schedules",
          "[coupling][structure]") {
  // The position is the closed-form integral of the schedule at t + dt; the only error is
  // round-off of a few operations on numbers ~40 m (1e-14), so 1e-12 m is a safe bound that a
  // step-wise integration (error ~ dt at every schedule time) misses by orders.
  const fem::CaissonWallGeometry g;
  for (const std::string interpolation : {"constant", "linear"}) {
    const FrameMotionParameters p =
        motion_parameters({{"Structure/Motion/velocity_schedule", "0:-1, 36:-1, 40:0, 50:0.5"},
                           {"Structure/Motion/interpolation", interpolation},
                           {"Structure/Motion/tip_position", "43.2, 12"}});
    RigidStructure s(p, g, 0.1);
    std::mt19937 rng(interpolation == "linear" ? 3 : 4);
    std::uniform_real_distribution<double> step(1e-4, 0.7);
    double t = 0, worst = 0;
    int n = 0;
    std::vector<double> paused;
    while (t < 60) {
      const double dt = step(rng);
      s.advance(t, dt);
      t += dt;
      ++n;
      const double exact = interpolation == "constant" ? exact_constant(t) : exact_linear(t);
      worst = std::max(worst, std::abs(s.reference_point()[1] - (12 + exact)));
      CHECK(s.reference_point()[0] == 43.2);
      CHECK(s.frame().time() == Approx(t).epsilon(1e-15));
      // Velocity: the schedule's at t (right-continuous).
      double v;
      if (interpolation == "constant")
        v = t < 40 ? -1 : (t < 50 ? 0 : 0.5);
      else
        v = t < 36 ? -1 : (t < 40 ? -1 + (t - 36) / 4 : (t < 50 ? 0.05 * (t - 40) : 0.5));
      CHECK(s.motion().velocity[1] == Approx(v).margin(1e-13));
      CHECK(s.motion().velocity[0] == 0.0);
      if (interpolation == "constant" && t >= 40 && t < 50)
        paused.push_back(s.reference_point()[1]);
      // The surface is the outline moved by the frame; vertex velocities = frame velocity.
      const ContactSurface& c = s.surface();
      const InterfacePolyline& o = s.outline();
      for (std::size_t i = 0; i < c.n_vertices(); i += 37) {
        CHECK(c.vertices[2 * i] == o.points[2 * i]); // tip_position x = x_outer: T_x = 0
        CHECK(c.vertices[2 * i + 1] == Approx(o.points[2 * i + 1] + 12 + exact).margin(1e-12));
        CHECK(c.velocities[2 * i + 1] == s.motion().velocity[1]);
      }
    }
    INFO(interpolation << ": " << n << " steps, worst position error " << worst << " m");
    CHECK(n > 100);
    CHECK(worst < 1e-12);
    if (interpolation == "constant") {
      // The pause holds the position (exactly: the same closed-form value).
      REQUIRE(paused.size() > 5);
      for (const double y : paused)
        CHECK(std::abs(y - (12 - 40)) < 1e-12);
    }
  }
}

TEST_CASE("prescribed motion: the schedule by itself", "[coupling][structure]") {
  const auto s = VelocitySchedule::parse("x", " 0 : -2 , 10:0,20:1 ", false);
  CHECK(s.times() == std::vector<double>{0, 10, 20});
  CHECK(s.velocities() == std::vector<double>{-2, 0, 1});
  CHECK(s.velocity(9.999) == -2);
  CHECK(s.velocity(10) == 0); // right-continuous
  CHECK(s.displacement(15) == -20);
  CHECK(s.displacement(25) == -15);
  CHECK(s.displacement(-1) == 2); // before 0: the first velocity
  const auto l = VelocitySchedule::parse("x", "0:0, 2:2", true);
  CHECK(l.velocity(1) == 1);
  CHECK(l.displacement(1) == 0.5);
  CHECK(l.displacement(3) == 2 + 2);
}

TEST_CASE("free motion: uniformly accelerated under constant forces", "[coupling][structure]") {
  // With the step's force held constant the update v += a dt, y += dt (v_old + v_new)/2 is the
  // exact motion; the positions agree with y0 + v0 t + a t^2/2 to round-off (measured ~1e-14
  // relative after 2000 random steps).  The semi-implicit Euler y += dt v_new would be off by
  // a dt t / 2 (~1e-3 m here) and fail.
  const fem::CaissonWallGeometry g;
  FrameMotionParameters p;
  p.mode = FrameMotionParameters::Mode::free;
  p.initial_velocity = -0.5;
  p.mass_per_length = 3.438e5;
  p.gravity = 9.81;
  p.jacking_force = 1.2e6;
  p.tip_position = {43.2, 7};
  RigidStructure s(p, g, 0.2);
  // Constant contact forces: horizontal ones (ignored: the frame is guided) and an upward
  // resistance.
  const std::vector<double> points{43.2, 7.5, 39.6, 20, 41, 2};
  const std::vector<double> forces{-3e5, 1.0e6, 2e5, 1.5e6, 1e4, 0.8e6};
  s.set_contact_forces(contact_records(s.surface(), points, forces));
  const double F = 1.0e6 + 1.5e6 + 0.8e6;
  const double a = (F - p.mass_per_length * p.gravity - p.jacking_force) / p.mass_per_length;
  CHECK(s.frame().applied_force_y() == Approx(-p.mass_per_length * 9.81 - 1.2e6));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> step(1e-5, 1e-3);
  double t = 0, worst = 0, worst_v = 0;
  for (int n = 0; n < 2000; ++n) {
    const double dt = step(rng);
    s.advance(t, dt);
    t += dt;
    const double y = 7 - 0.5 * t + 0.5 * a * t * t;
    worst = std::max(worst, std::abs(s.reference_point()[1] - y) / std::max(1.0, std::abs(y)));
    worst_v = std::max(worst_v, std::abs(s.motion().velocity[1] - (-0.5 + a * t)));
    CHECK(s.reference_point()[0] == 43.2);
  }
  INFO("a = " << a << " m/s^2, t = " << t << " s, worst relative position error " << worst
              << ", velocity error " << worst_v);
  CHECK(worst < 1e-10);
  CHECK(worst_v < 1e-10);
}

TEST_CASE("free motion: hydrostatic buoyancy", "[coupling][structure]") {
  const fem::CaissonWallGeometry g;
  FrameMotionParameters p;
  p.mode = FrameMotionParameters::Mode::free;
  p.buoyancy = FrameMotionParameters::Buoyancy::hydrostatic;
  p.water_level = 5;
  p.water_density = 1000;
  for (const double tip_y : {-10.0, 8.0, -50.0}) {
    p.tip_position = {43.2, tip_y};
    RigidStructure s(p, g, 0.2);
    const double A = caisson_wall_area_below(g, 5 - tip_y);
    const double B = 1000 * 9.81 * A;
    CHECK(s.frame().buoyancy_force() == Approx(B).margin(1e-9));
    const double dt = 1e-3;
    s.advance(0, dt);
    const double a = (-p.mass_per_length * 9.81 + B) / p.mass_per_length;
    CHECK(s.motion().velocity[1] == Approx(a * dt).epsilon(1e-13));
  }
  CHECK(caisson_wall_area_below(g, 5 + 10) == Approx(0.5 * 3.6 * 3.6 + 3.6 * 11.4));
  // "contact": nothing added.
  p.buoyancy = FrameMotionParameters::Buoyancy::contact;
  p.tip_position = {43.2, -10};
  CHECK(RigidStructure(p, g, 0.2).frame().buoyancy_force() == 0.0);
}

TEST_CASE("rigid structure: contact resultant and surface", "[coupling][structure]") {
  const fem::CaissonWallGeometry g;
  FrameMotionParameters p;
  p.tip_position = {50, -3};
  RigidStructure s(p, g, 0.05);
  s.advance(0, 0.25);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> points(400), forces(400);
  for (std::size_t i = 0; i < 200; ++i) {
    points[2 * i] = 50 - 3.6 * (0.5 + 0.5 * u(rng));
    points[2 * i + 1] = -3.25 + 20 * (1 + u(rng));
    forces[2 * i] = 1e5 * u(rng);
    forces[2 * i + 1] = 1e5 * u(rng);
  }
  s.set_contact_forces(contact_records(s.surface(), points, forces));
  const Resultant r = s.contact_resultant();
  const std::array<double, 2> tip = s.reference_point();
  CHECK(tip[0] == 50);
  CHECK(tip[1] == -3.25);
  const Resultant e = resultant(points, forces, tip);
  CHECK(r.force[0] == e.force[0]);
  CHECK(r.force[1] == e.force[1]);
  CHECK(r.moment == e.moment);

  // The surface: the outline moved by T = tip - (x_outer, 0); outward normals.
  const ContactSurface& c = s.surface();
  REQUIRE_FALSE(c.closed);
  for (std::size_t k = 0; k < c.n_segments(); ++k) {
    const auto m = c.point(k, 0.5);
    const double nx = c.normals[2 * k], ny = c.normals[2 * k + 1];
    // A point just outside along the normal is farther from the section's interior: for the
    // wall, outside means x > x_outer on id 0, x < x_inner on id 1, below the bevel on id 2.
    switch (c.segment_boundary_id[k]) {
    case 0:
      CHECK(nx == Approx(1.0));
      break;
    case 1:
      CHECK(nx == Approx(-1.0));
      break;
    case 2:
      CHECK(nx == Approx(-std::sqrt(0.5)));
      CHECK(ny == Approx(-std::sqrt(0.5)));
      break;
    default:
      FAIL("unexpected id");
    }
    (void)m;
  }
  const auto figures = s.figures();
  REQUIRE(figures.size() == 7);
  CHECK(figures[0].first == "tip_position_x");
  CHECK(figures[4].first == "contact_force_y");
  CHECK(figures[4].second == e.force[1]);

  CHECK_THROWS_AS(contact_records(s.surface(), {1, 2, 3}, {1, 2, 3}), std::invalid_argument);
  ContactRecords bad = contact_records(s.surface(), {1, 2}, {1, 2});
  bad.forces.push_back(0);
  CHECK_THROWS_AS(s.set_contact_forces(bad), std::invalid_argument); // 3 force entries
  bad = contact_records(s.surface(), {1, 2}, {1, 2});
  bad.segments[0] = static_cast<int>(s.surface().n_segments());
  CHECK_THROWS_AS(s.set_contact_forces(bad), std::invalid_argument); // no such segment
  CHECK_THROWS_AS(s.set_contact_forces(contact_records(s.surface(), {1, 2}, {1, std::nan("")})),
                  InstabilityError);
  CHECK_THROWS_AS(s.advance(1, 0), std::invalid_argument);

  // write_output: one CSV row per call.
  const auto dir = std::filesystem::temp_directory_path() / "caisson_test_structure_rigid";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  s.write_output(dir.string(), 0, 0.25);
  s.write_output(dir.string(), 10, 0.5);
  std::ifstream in(dir / "structure.csv");
  std::string header, row;
  std::getline(in, header);
  CHECK(header == "time,step,tip_position_x,tip_position_y,frame_velocity_y,contact_force_x,"
                  "contact_force_y,contact_moment,applied_force_y");
  int rows = 0;
  while (std::getline(in, row))
    ++rows;
  CHECK(rows == 2);
}

// ---------------------------------------------------------------------------------------------
TEST_CASE("FE structure: equilibrium, surface and motion", "[coupling][structure][fem]") {
  const fem::CaissonWallGeometry g;
  const fem::ElasticParameters e;
  FemStructureParameters full = quasi_static();
  full.contact_velocity =
      FemStructureParameters::ContactVelocity::full; // the surface velocity with the FE rate
                                                     // (checked below)
  FemStructure s(full, e, g, FrameMotionParameters{}, 0.2);
  // the default (contact_velocity = frame): the same surface, moving with the frame only
  FemStructure s_frame(quasi_static(), e, g, FrameMotionParameters{}, 0.2);
  const fem::ElasticStructure<2>& fe = s.elastic_structure();
  CHECK(s.kind() == Structure::Kind::fem);
  CHECK(s.kind_name() == "fem");
  CHECK(s.n_solves() == 1);
  const std::vector<double> u0 = s.interface_displacements();

  std::vector<double> points, forces;
  const double p = 1e5;
  outer_face_pressure(s, g, p, 200, points, forces);
  s.set_contact_forces(contact_records(s.surface(), points, forces));
  s_frame.set_contact_forces(contact_records(s_frame.surface(), points, forces));
  const std::array<double, 2> tip0 = s.reference_point(); // the moment's point: the tip now
  const double dt = 1e-3;
  s.advance(0, dt);
  s_frame.advance(0, dt);
  CHECK(s.n_solves() == 2);
  // contact_velocity = frame: the same deformed vertices, the frame's velocity (0, -1 m/s)
  CHECK(s_frame.surface().vertices == s.surface().vertices);
  for (std::size_t k = 0; k < s_frame.surface().velocities.size(); k += 2) {
    CHECK(s_frame.surface().velocities[k] == 0.0);
    CHECK(s_frame.surface().velocities[k + 1] == Approx(-1.0).epsilon(1e-14));
  }

  // Equilibrium: reaction at the held top + contact load + self-weight = 0.  The mapping keeps
  // the load's force to round-off and the direct solve leaves ~1e-14 relative (tests/fem);
  // 1e-8 of the load fails for a lost force (a dropped point, a wrong frame) by orders.
  const double F[2] = {-p * g.height, 0.0};
  const double W[2] = {0.0, -e.density * 9.81 * caisson_wall_area_below(g, g.height)};
  const dealii::Tensor<1, 2> R = fe.reaction_force(4);
  const double scale = std::hypot(F[0], F[1]) + std::hypot(W[0], W[1]);
  INFO("R = " << R << ", F = " << F[0] << ", W = " << W[1]);
  CHECK(std::abs(R[0] + F[0] + W[0]) < 1e-8 * scale);
  CHECK(std::abs(R[1] + F[1] + W[1]) < 1e-8 * scale);
  // The mapped load: the force exactly; the moment about the tip up to the shift u x F of the
  // points taken back to the reference configuration (small deformations).
  const Resultant t =
      traction_resultant(fe.interface_quadrature(), s.last_tractions(), {g.x_outer, 0.0});
  const Resultant w = resultant(points, forces, tip0);
  CHECK(std::abs(t.force[0] - w.force[0]) < 1e-10 * p * g.height);
  CHECK(std::abs(t.force[1] - w.force[1]) < 1e-10 * p * g.height);
  double u_max = 0;
  for (std::size_t i = 0; 2 * i < u0.size(); ++i)
    u_max = std::max(u_max, std::hypot(u0[2 * i], u0[2 * i + 1]));
  CHECK(std::abs(t.moment - w.moment) < u_max * p * g.height + 1e-10 * std::abs(w.moment));
  CHECK(s.contact_resultant().moment == w.moment);

  // The surface moves with the FE displacement: vertex i is at X_i + T + u(X_i); the frame has
  // moved by -1 m/s * dt.  Nodal values: the FE field at a node to round-off.
  const ContactSurface& c = s.surface();
  const InterfacePolyline& X = s.displacement_mapping().reference();
  const std::vector<double>& u = s.interface_displacements();
  CHECK(s.motion().translation[1] == Approx(-dt).epsilon(1e-14));
  double checked = 0, u_outer = 0;
  for (std::size_t i = 0; i < X.n_vertices(); i += 7) {
    const dealii::Point<2> x(X.points[2 * i], X.points[2 * i + 1]);
    const dealii::Tensor<1, 2> ui = fe.point_displacement(x);
    const double tol = 1e-9 * u_max + 1e-15;
    CHECK(std::abs(c.vertices[2 * i] - (x[0] + ui[0])) < tol);
    CHECK(std::abs(c.vertices[2 * i + 1] - (x[1] - dt + ui[1])) < tol);
    // Velocity: the frame's plus the rate of the FE displacement over the step.
    CHECK(c.velocities[2 * i] == Approx((u[2 * i] - u0[2 * i]) / dt).margin(1e-12));
    CHECK(c.velocities[2 * i + 1] ==
          Approx(-1.0 + (u[2 * i + 1] - u0[2 * i + 1]) / dt).margin(1e-12));
    if (std::abs(x[0] - g.x_outer) < 1e-12) {
      ++checked;
      u_outer = std::max(u_outer, std::abs(ui[0]));
    }
  }
  CHECK(checked > 5);
  CHECK(u_outer > 1e-4); // the pressure bends the wall by millimetres: a real displacement

  const auto f = s.figures();
  REQUIRE(f.size() == 13);
  CHECK(f[7].first == "tip_displacement_x");
  CHECK(f[10].first == "max_von_mises");
  CHECK(f[10].second > 0);
  CHECK(f[7].second < 0); // the outer pressure pushes the free tip inwards (-x)
}

TEST_CASE("FE structure: a very stiff wall moves as the rigid one", "[coupling][structure][fem]") {
  // Self-weight of the 40 m wall hanging from its top plus 10 Pa on the outer face: |u| ~ 7e-7
  // m with E = 3e13 (rho g H^2 / 2E ~ 6.5e-7 m) and 1000 times that with concrete (3e10), so
  // 1e-6 m separates "rigid" from "elastic".  (Not a large margin: the wall is a 40 m
  // cantilever, and 100 Pa on its face adds 3e-7 m even at E = 3e13.)  The same load at the
  // same reference points gives u proportional to 1/E, to round-off.
  const fem::CaissonWallGeometry g;
  FrameMotionParameters m;
  m.velocity_schedule = "0:-1, 0.002:-0.5";
  m.tip_position = {43.2, 20};
  std::vector<std::vector<double>> u_of_E;
  for (const double E : {3e13, 3e10}) {
    fem::ElasticParameters e;
    e.youngs_modulus = E;
    FemStructure s(quasi_static(), e, g, m, 0.2);
    RigidStructure r(m, g, 0.1);
    double t = 0;
    for (int step = 0; step < 3; ++step) {
      std::vector<double> points, forces;
      surface_pressure(s, 10, points, forces);
      s.set_contact_forces(contact_records(s.surface(), points, forces));
      r.set_contact_forces(contact_records(r.surface(), points, forces));
      s.advance(t, 1e-3);
      r.advance(t, 1e-3);
      t += 1e-3;
    }
    u_of_E.push_back(s.interface_displacements());
    const ContactSurface& cs = s.surface();
    const InterfacePolyline& X = s.displacement_mapping().reference();
    double distance = 0, offset = 0;
    for (std::size_t i = 0; i < cs.n_vertices(); ++i) {
      distance = std::max(
          distance,
          closest_point(r.surface(), {cs.vertices[2 * i], cs.vertices[2 * i + 1]}).distance);
      offset = std::max(
          offset,
          std::hypot(cs.vertices[2 * i] - X.points[2 * i] - r.motion().translation[0],
                     cs.vertices[2 * i + 1] - X.points[2 * i + 1] - r.motion().translation[1]));
    }
    for (std::size_t i = 0; i < r.surface().n_vertices(); ++i)
      distance =
          std::max(distance,
                   closest_point(cs, {r.surface().vertices[2 * i], r.surface().vertices[2 * i + 1]})
                       .distance);
    INFO("E = " << E << ": max distance between the surfaces " << distance
                << " m, max vertex offset from the rigid motion " << offset << " m");
    CHECK(s.reference_point()[1] == Approx(r.reference_point()[1]).epsilon(1e-15));
    CHECK(s.motion().velocity[1] == r.motion().velocity[1]);
    CHECK(s.contact_resultant().force[0] == r.contact_resultant().force[0]);
    if (E > 1e13) {
      CHECK(offset < 1e-6);
      CHECK(distance < 1e-6);
      // The load did not change in the last two steps: the surface velocity is the frame's.
      for (std::size_t i = 0; i < cs.n_vertices(); ++i) {
        CHECK(std::abs(cs.velocities[2 * i]) < 1e-9);
        CHECK(std::abs(cs.velocities[2 * i + 1] + 0.5) < 1e-9);
      }
    } else {
      CHECK(offset > 1e-4);
    }
  }
  double u_max = 0, diff = 0;
  for (std::size_t i = 0; i < u_of_E[0].size(); ++i) {
    u_max = std::max(u_max, std::abs(u_of_E[1][i]));
    diff = std::max(diff, std::abs(u_of_E[1][i] - 1000 * u_of_E[0][i]));
  }
  CHECK(diff < 1e-9 * u_max);
}

TEST_CASE("FE structure: sub-cycling holds the displacement between solves",
          "[coupling][structure][fem]") {
  // Loads that follow the surface at fixed reference points: the FE response is linear in the
  // load, so the sub-cycled solve equals a direct solve under the expected (mean) load to
  // round-off (1e-10 relative is far above the ~1e-14 of the direct solver).
  const fem::CaissonWallGeometry g;
  const fem::ElasticParameters e;
  const FrameMotionParameters m;
  const double pressure[3] = {1e4, 3e4, 2e4};
  for (const bool average : {true, false}) {
    FemStructureParameters sub = quasi_static();
    sub.solve_every = 2;
    sub.average_loads = average;
    sub.contact_velocity =
        FemStructureParameters::ContactVelocity::full; // the surface velocity carries the rate
                                                       // checked below
    FemStructure s(sub, e, g, m, 0.2);
    std::vector<std::vector<double>> x_after, v_after;
    double t = 0;
    for (int call = 0; call < 3; ++call) {
      std::vector<double> points, forces;
      surface_pressure(s, pressure[call], points, forces);
      s.set_contact_forces(contact_records(s.surface(), points, forces));
      s.advance(t, 1e-3);
      t += 1e-3;
      // The surface minus the frame's translation: X + u.
      std::vector<double> x = s.surface().vertices;
      for (std::size_t i = 0; i < x.size(); i += 2)
        x[i + 1] -= s.motion().translation[1];
      x_after.push_back(x);
      v_after.push_back(s.surface().velocities);
    }
    CHECK(s.n_solves() == 3); // constructor, call 0, call 2
    // Call 1 holds the displacement of call 0 (to the round-off of subtracting T) and the rate
    // of call 0's solve.
    for (std::size_t i = 0; i < x_after[0].size(); ++i) {
      CHECK(std::abs(x_after[1][i] - x_after[0][i]) < 1e-12);
      CHECK(v_after[1][i] == v_after[0][i]);
    }
    // Call 2 solved with the mean of the loads of calls 1 and 2 (average) or call 2's alone.
    const double p_expected = average ? 0.5 * (pressure[1] + pressure[2]) : pressure[2];
    FemStructure ref(quasi_static(), e, g, m, 0.2);
    std::vector<double> points, forces;
    surface_pressure(ref, p_expected, points, forces);
    ref.set_contact_forces(contact_records(ref.surface(), points, forces));
    ref.advance(0, 1e-3);
    const std::vector<double>& u = s.interface_displacements();
    const std::vector<double>& ur = ref.interface_displacements();
    double u_max = 0, diff = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
      u_max = std::max(u_max, std::abs(ur[i]));
      diff = std::max(diff, std::abs(u[i] - ur[i]));
    }
    INFO("average " << average << ": |u - u_ref| = " << diff << " of " << u_max);
    CHECK(u_max > 1e-3);
    CHECK(diff < 1e-10 * u_max);
    // The velocity of call 2 is the rate over the 2 steps since the last solve (x: no frame
    // velocity).
    const std::vector<double>& v = s.surface().velocities;
    for (std::size_t i = 0; i < v.size(); i += 2 * 11)
      CHECK(v[i] == Approx((x_after[2][i] - x_after[0][i]) / 2e-3).margin(1e-9));
  }
}

TEST_CASE("FE structure: the dynamic wall settles on the static solution",
          "[coupling][structure][fem]") {
  // The Newmark wall (the default) under a constant outer pressure: the damped scheme
  // (gamma = 0.9) at dt = 0.2 s (omega_1 dt ~ 1 for the concrete wall's first bending mode)
  // rings down onto the quasi-static solution under the same load; after 150 steps the
  // displacement agrees to 1e-4 and the surface moves with the frame (1e-6 m/s).
  const fem::CaissonWallGeometry g;
  const fem::ElasticParameters e;
  FrameMotionParameters m;
  m.velocity_schedule = "0:0";
  FemStructure dyn(FemStructureParameters{}, e, g, m, 0.2);
  FemStructure stat(quasi_static(), e, g, m, 0.2);
  REQUIRE(dyn.elastic_structure().dynamic());
  double t = 0;
  for (int step = 0; step < 150; ++step) {
    for (FemStructure* s : {&dyn, &stat}) {
      std::vector<double> points, forces;
      surface_pressure(*s, 2e5, points, forces);
      s->set_contact_forces(contact_records(s->surface(), points, forces));
      s->advance(t, 0.2);
    }
    t += 0.2;
  }
  const auto& ud = dyn.interface_displacements();
  const auto& us = stat.interface_displacements();
  double u_max = 0, diff = 0, v_max = 0;
  for (std::size_t i = 0; i < ud.size(); ++i) {
    u_max = std::max(u_max, std::abs(us[i]));
    diff = std::max(diff, std::abs(ud[i] - us[i]));
    v_max = std::max(v_max, std::abs(dyn.surface().velocities[i]));
  }
  INFO("|u_dyn - u_static| = " << diff << " of " << u_max << ", max surface velocity " << v_max);
  CHECK(u_max > 1e-3);
  CHECK(diff < 1e-4 * u_max);
  CHECK(v_max < 1e-6);
}

TEST_CASE("FE structure: free mode moves the frame as the rigid structure does",
          "[coupling][structure][fem]") {
  // The same frame code for both kinds: same forces, same motion (bit for bit: the FE solve
  // does not enter the frame's update).
  const fem::CaissonWallGeometry g;
  FrameMotionParameters m;
  m.mode = FrameMotionParameters::Mode::free;
  m.jacking_force = 5e5;
  m.buoyancy = FrameMotionParameters::Buoyancy::hydrostatic;
  m.water_level = 10;
  StructureParameters p;
  p.motion = m;
  const auto fe = make_structure(StructureParameters::Kind::fem, p, 0.2);
  const auto rigid = make_structure(StructureParameters::Kind::rigid, p, 0.2);
  CHECK(fe->kind_name() == "fem");
  CHECK(rigid->kind_name() == "rigid");
  double t = 0;
  for (int step = 0; step < 5; ++step) {
    const auto tip = fe->reference_point();
    const std::vector<double> points{tip[0], tip[1] + 1, tip[0] - 1, tip[1] + 1};
    const std::vector<double> forces{-1e4, 2e6, 0, 1e6};
    fe->set_contact_forces(contact_records(fe->surface(), points, forces));
    rigid->set_contact_forces(contact_records(rigid->surface(), points, forces));
    fe->advance(t, 1e-2);
    rigid->advance(t, 1e-2);
    t += 1e-2;
    CHECK(fe->reference_point()[1] == rigid->reference_point()[1]);
    CHECK(fe->motion().velocity[1] == rigid->motion().velocity[1]);
  }
  CHECK(fe->motion().velocity[1] != 0.0);
}

TEST_CASE("FE structure: a free frame's acceleration enters the wall's body force",
          "[coupling][structure][fem]") {
  // In free fall (no contact, no jack, no buoyancy) the frame accelerates at -g and in the frame
  // the wall is weightless: body force rho (g + a) = 0, the static solve's displacement 0, while
  // the wall at construction (and a prescribed frame) carries its self-weight.  Half the weight
  // held by the jack's opposite (a lift of M g / 2): a = -g / 2, half the self-weight deflection.
  const fem::CaissonWallGeometry g;
  FrameMotionParameters m;
  m.mode = FrameMotionParameters::Mode::free;
  const auto max_u = [](const Structure& s) {
    for (const auto& [name, value] : s.figures())
      if (name == "max_displacement")
        return value;
    return -1.0;
  };
  FemStructure fall(quasi_static(), fem::ElasticParameters(), g, m, 0.2);
  const double u_weight = max_u(fall);
  REQUIRE(u_weight > 0);
  fall.set_contact_forces({});
  fall.advance(0.0, 1e-2);
  CHECK(fall.frame().acceleration() == Approx(-9.81).epsilon(1e-12));
  CHECK(fall.elastic_structure().body_force_scale() == Approx(0.0).margin(1e-12));
  CHECK(max_u(fall) == Approx(0.0).margin(1e-9 * u_weight));
  m.jacking_force = -0.5 * m.mass_per_length * m.gravity; // an upward pull of half the weight
  FemStructure half(quasi_static(), fem::ElasticParameters(), g, m, 0.2);
  half.set_contact_forces({});
  half.advance(0.0, 1e-2);
  CHECK(half.elastic_structure().body_force_scale() == Approx(0.5).epsilon(1e-12));
  CHECK(max_u(half) == Approx(0.5 * u_weight).epsilon(1e-9));
  m.mode = FrameMotionParameters::Mode::prescribed;
  FemStructure held(quasi_static(), fem::ElasticParameters(), g, m, 0.2);
  held.set_contact_forces({});
  held.advance(0.0, 1e-2);
  CHECK(held.elastic_structure().body_force_scale() == 1.0);
  CHECK(max_u(held) == Approx(u_weight).epsilon(1e-9));
}

TEST_CASE("FE structure: outputs", "[coupling][structure][fem]") {
  const fem::CaissonWallGeometry g;
  FemStructureParameters fp;
  fp.output_every = 2;
  fp.section_spacing = 5;
  FemStructure s(fp, fem::ElasticParameters{}, g, FrameMotionParameters{}, 0.2);
  const auto dir = std::filesystem::temp_directory_path() / "caisson_test_structure_fem";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const long steps[3] = {0, 1, 123456};
  for (int k = 0; k < 3; ++k) {
    s.advance(k * 0.1, 0.1);
    s.write_output(dir.string(), steps[k], (k + 1) * 0.1);
    s.write_fields(dir.string(), steps[k], (k + 1) * 0.1);
  }
  CHECK(std::filesystem::exists(dir / "structure-00000.vtu"));
  CHECK_FALSE(std::filesystem::exists(dir / "structure-00001.vtu"));
  CHECK(std::filesystem::exists(dir / "structure-123456.vtu"));
  CHECK(std::filesystem::exists(dir / "structure.pvd"));
  std::ifstream in(dir / "structure_sections.csv");
  std::string line;
  int rows = -1;
  while (std::getline(in, line))
    ++rows;
  CHECK(rows == 3 * 7); // cuts at 5, 10, ..., 35 m

  // The meshes of an output time: the closed outline and the FE mesh, in the world frame.
  const std::vector<OutputMesh> meshes = s.output_meshes();
  REQUIRE(meshes.size() == 2);
  CHECK(meshes[0].name == "caisson");
  CHECK(meshes[0].n_cells() == s.surface().n_segments() + 1); // closed by the top
  CHECK(meshes[0].points == s.surface().vertices);
  CHECK(meshes[1].name == "caisson_fe");
  CHECK(meshes[1].cell_type == OutputMesh::CellType::quadrilateral);
  CHECK(meshes[1].n_cells() > 0);
  double y_min = 1e300;
  for (std::size_t i = 0; i < meshes[1].n_points(); ++i)
    y_min = std::min(y_min, meshes[1].points[2 * i + 1]);
  CHECK(y_min == Approx(s.reference_point()[1]).margin(1e-9)); // the blade tip, moved
  CHECK(s.reference_point()[1] != 0.0);

  // A restart keeps the VTUs written before the checkpoint in structure.pvd.
  StateArchive archive;
  s.save_state(archive, "structure.");
  FemStructure t(fp, fem::ElasticParameters{}, g, FrameMotionParameters{}, 0.2);
  t.load_state(archive, "structure.");
  t.write_fields(dir.string(), 200000, 0.4); // the 4th call: none (output_every = 2)
  t.write_fields(dir.string(), 200001, 0.5);
  std::ifstream pvd_in(dir / "structure.pvd");
  const std::string pvd((std::istreambuf_iterator<char>(pvd_in)), std::istreambuf_iterator<char>());
  CHECK(pvd.find("structure-00000.vtu") != std::string::npos);
  CHECK(pvd.find("structure-123456.vtu") != std::string::npos);
  CHECK(pvd.find("structure-200000.vtu") == std::string::npos);
  CHECK(pvd.find("structure-200001.vtu") != std::string::npos);
}

// ---------------------------------------------------------------------------------------------
TEST_CASE("structure parameters: read, factory, and the messages of bad values",
          "[coupling][structure]") {
  StructureParameters p;
  {
    MapParameterReader reader({{"Structure/kind", "rigid"},
                               {"Structure/Motion/mode", "free"},
                               {"Structure/Motion/jacking_force", "2e5"},
                               {"Structure/FE/solve_every", "3"},
                               {"Structure/Geometry/height", "30"}});
    Section s(reader, "Structure");
    p.declare(reader);
    CHECK(reader.unused().empty());
  }
  CHECK(p.motion.mode == FrameMotionParameters::Mode::free);
  CHECK(p.motion.jacking_force == 2e5);
  CHECK(p.fe.solve_every == 3);
  CHECK(p.geometry.height == 30);
  const auto rigid = make_structure(p, 0.2);
  CHECK(rigid->kind() == Structure::Kind::rigid);
  CHECK(dynamic_cast<RigidStructure*>(rigid.get()) != nullptr);
  CHECK(rigid->surface().vertices[1] == Approx(30)); // top of the inner face
  CHECK_THROWS_AS(make_structure(p, 0.0), std::invalid_argument);
  // Structure/rigid_segment_length: the outline's segments are no longer than it (0: half the
  // particle spacing, here 0.1 m); the perimeter does not depend on it.
  const auto perimeter_and_longest = [](const ContactSurface& c) {
    double length = 0, longest = 0;
    for (std::size_t s = 0; s < c.n_segments(); ++s) {
      const auto a = c.point(s, 0.0), b = c.point(s, 1.0);
      const double l = std::hypot(b[0] - a[0], b[1] - a[1]);
      length += l;
      longest = std::max(longest, l);
    }
    return std::pair<double, double>(length, longest);
  };
  const auto [length_default, longest_default] = perimeter_and_longest(rigid->surface());
  CHECK(longest_default <= 0.1 * (1 + 1e-12));
  CHECK(longest_default > 0.05);
  p.rigid_segment_length = 0.7;
  const auto coarse = make_structure(p, 0.2);
  const auto [length_coarse, longest_coarse] = perimeter_and_longest(coarse->surface());
  CHECK(longest_coarse <= 0.7 * (1 + 1e-12));
  CHECK(longest_coarse > 0.35);
  CHECK(coarse->surface().n_segments() < rigid->surface().n_segments() / 5);
  CHECK(length_coarse == Approx(length_default).epsilon(1e-12));
  p.rigid_segment_length = 0.0;

  const auto read = [](const std::string& key, const std::string& value) {
    return input_error([&] {
      StructureParameters q;
      MapParameterReader reader(std::map<std::string, std::string>{{key, value}});
      {
        Section s(reader, "Structure");
        q.declare(reader);
      }
      (void)make_structure(q, 0.2);
    });
  };
  const std::string expected =
      "; expected comma-separated time:velocity pairs [s:m/s], the first at time 0, times "
      "increasing (e.g. '0:-1, 36:-1, 40:0').";
  const std::string key = "Structure/Motion/velocity_schedule";
  CHECK(read(key, "0:-1, 36") ==
        "Parameter 'Structure/Motion/velocity_schedule' = '0:-1, 36' has entry 2 '36' without "
        "':'" +
            expected);
  CHECK(read(key, "0:-1, 36:-1, 30:0") ==
        "Parameter 'Structure/Motion/velocity_schedule' = '0:-1, 36:-1, 30:0' has time 30 "
        "(entry 3) not after the time 36 before it" +
            expected);
  CHECK(read(key, "0:-1, 0:0") ==
        "Parameter 'Structure/Motion/velocity_schedule' = '0:-1, 0:0' has time 0 (entry 2) not "
        "after the time 0 before it" +
            expected);
  CHECK(read(key, "5:-1") ==
        "Parameter 'Structure/Motion/velocity_schedule' = '5:-1' starts at time 5, not 0" +
            expected);
  CHECK(read(key, "0:fast") ==
        "Parameter 'Structure/Motion/velocity_schedule' = '0:fast' has entry 1 with velocity "
        "'fast' that is not a finite real number" +
            expected);
  CHECK(read(key, "0:-1, inf:0") ==
        "Parameter 'Structure/Motion/velocity_schedule' = '0:-1, inf:0' has entry 2 with time "
        "'inf' that is not a finite real number" +
            expected);
  CHECK(read(key, " ") ==
        "Parameter 'Structure/Motion/velocity_schedule' = '' has no time:velocity pair" + expected);
  CHECK(read("Structure/Motion/mode", "floating") ==
        "Parameter 'Structure/Motion/mode' = 'floating' is not one of: prescribed, free.");
  CHECK(read("Structure/Motion/interpolation", "cubic") ==
        "Parameter 'Structure/Motion/interpolation' = 'cubic' is not one of: constant, linear.");
  CHECK(read("Structure/Motion/buoyancy", "archimedes") ==
        "Parameter 'Structure/Motion/buoyancy' = 'archimedes' is not one of: contact, "
        "hydrostatic, given.");
  CHECK(read("Structure/Motion/mass_per_length", "0") ==
        "Parameter 'Structure/Motion/mass_per_length' = 0 is out of the allowed range (0, inf) "
        "[kg/m].");
  CHECK(read("Structure/Motion/gravity", "-9.81") ==
        "Parameter 'Structure/Motion/gravity' = -9.81 is out of the allowed range [0, inf) "
        "[m/s^2].");
  CHECK(read("Structure/Motion/water_density", "0") ==
        "Parameter 'Structure/Motion/water_density' = 0 is out of the allowed range (0, inf) "
        "[kg/m^3].");
  CHECK(read("Structure/Motion/tip_position", "43.2") ==
        "Parameter 'Structure/Motion/tip_position' = '43.2' must be a list of 2 comma-separated "
        "values [m].");
  CHECK(read("Structure/FE/solve_every", "0") ==
        "Parameter 'Structure/FE/solve_every' = 0 is out of the allowed range [1, inf).");
  CHECK(read("Structure/FE/output_every", "-1") ==
        "Parameter 'Structure/FE/output_every' = -1 is out of the allowed range [0, inf).");
  CHECK(read("Structure/FE/spreading_factor", "0") ==
        "Parameter 'Structure/FE/spreading_factor' = 0 is out of the allowed range (0, inf).");
  CHECK(read("Structure/FE/section_spacing", "-1") ==
        "Parameter 'Structure/FE/section_spacing' = -1 is out of the allowed range (0, inf) [m].");
  CHECK(read("Structure/kind", "elastic") ==
        "Parameter 'Structure/kind' = 'elastic' is not one of: rigid, fem.");
  CHECK(read("Structure/Geometry/cell_size", "4") ==
        "Parameter 'Structure/Geometry/cell_size' = 4 is out of the allowed range (0, 3.6] [m] "
        "(must not exceed Structure/Geometry/thickness).");

  // Structs filled in code go through the same checks.
  FrameMotionParameters m;
  m.velocity_schedule = "0:-1;36:0";
  CHECK(input_error([&] { RigidStructure(m, fem::CaissonWallGeometry{}, 0.1); }) ==
        "Parameter 'Structure/Motion/velocity_schedule' = '0:-1;36:0' has entry 1 with velocity "
        "'-1;36:0' that is not a finite real number" +
            expected);
  FemStructureParameters f;
  f.solve_every = 0;
  CHECK(input_error([&] {
          FemStructure(f, fem::ElasticParameters{}, fem::CaissonWallGeometry{},
                       FrameMotionParameters{}, 0.2);
        }) == "Parameter 'Structure/FE/solve_every' = 0 is out of the allowed range [1, inf).");
  fem::ElasticParameters e;
  e.youngs_modulus = -1;
  CHECK(input_error([&] {
          FemStructure(FemStructureParameters{}, e, fem::CaissonWallGeometry{},
                       FrameMotionParameters{}, 0.2);
        }) ==
        "Parameter 'Structure/youngs_modulus' = -1 is out of the allowed range (0, inf) [Pa].");
}

// ---------------------------------------------------------------------------------------------
TEST_CASE("report: time of advance() for the FE and the rigid caisson", "[.report][coupling]") {
  // Default geometry (cell 0.6 m, Q2, direct solver), 200 contact forces spread over the inner
  // face, the bevel and the outer face at random (on the surface), random forces.
  const fem::CaissonWallGeometry g;
  const int n_steps = 50;
  for (const auto kind : {StructureParameters::Kind::fem, StructureParameters::Kind::rigid}) {
    StructureParameters p;
    p.kind = kind;
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = make_structure(p, 0.2);
    const double setup =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    double t_set = 0, t_advance = 0, t = 0;
    for (int step = 0; step < n_steps; ++step) {
      const ContactSurface& c = s->surface();
      std::vector<double> points, forces;
      for (int k = 0; k < 200; ++k) {
        const auto seg = static_cast<std::size_t>(u(rng) * c.n_segments()) % c.n_segments();
        const auto x = c.point(seg, u(rng));
        points.insert(points.end(), {x[0], x[1]});
        forces.insert(forces.end(), {2e4 * (u(rng) - 0.5), 2e4 * (u(rng) - 0.5)});
      }
      const ContactRecords contacts = contact_records(s->surface(), points, forces);
      const auto a = std::chrono::steady_clock::now();
      s->set_contact_forces(contacts);
      const auto b = std::chrono::steady_clock::now();
      s->advance(t, 1e-4);
      const auto e = std::chrono::steady_clock::now();
      t += 1e-4;
      t_set += std::chrono::duration<double>(b - a).count();
      t_advance += std::chrono::duration<double>(e - b).count();
    }
    std::cout << s->kind_name() << ": set-up " << setup << " s, " << s->surface().n_segments()
              << " surface segments; mean set_contact_forces " << 1e3 * t_set / n_steps
              << " ms, mean advance " << 1e3 * t_advance / n_steps << " ms";
    if (const auto* fe = dynamic_cast<const FemStructure*>(s.get())) {
      // The force mapping alone, on the same kind of points (reference ~ world - T).
      ForceMapping mapping(fe->elastic_structure().interface_quadrature(),
                           fe->force_mapping().parameters());
      const ContactSurface& c = s->surface();
      std::vector<double> points, forces;
      for (int k = 0; k < 200; ++k) {
        const auto seg = static_cast<std::size_t>(u(rng) * c.n_segments()) % c.n_segments();
        const auto x = c.point(seg, u(rng));
        points.insert(points.end(),
                      {x[0] - s->motion().translation[0], x[1] - s->motion().translation[1]});
        forces.insert(forces.end(), {2e4 * (u(rng) - 0.5), 2e4 * (u(rng) - 0.5)});
      }
      const auto a = std::chrono::steady_clock::now();
      for (int k = 0; k < 20; ++k)
        (void)mapping.map(points, forces);
      const double t_map =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count() / 20;
      std::cout << " (of which FE solve " << 1e3 * fe->elastic_structure().last_solve_seconds()
                << " ms, force mapping build + apply " << 1e3 * t_map << " ms; "
                << fe->elastic_structure().n_dofs() << " DoFs, "
                << fe->force_mapping().report().n_entries << " mapping entries)";
    }
    std::cout << '\n';
  }
}
