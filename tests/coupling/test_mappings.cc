// Tests of the force mapping (point forces -> boundary tractions, conservative) and the
// displacement mapping (boundary motion -> contact surface, consistent): coupling/.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "common/error.h"
#include "common/interface_data.h"
#include "common/parameters.h"
#include "coupling/displacement_mapping.h"
#include "coupling/force_mapping.h"

using namespace caisson;
using namespace caisson::coupling;
using Catch::Matchers::Contains;

namespace {

using Vec = std::array<double, 2>;

/// A closed polygon, counter-clockwise (structure on the left), with a boundary id per edge.
struct Polygon {
  std::vector<Vec> corners;
  std::vector<int> ids;

  double edge_length(std::size_t e) const {
    const Vec& a = corners[e];
    const Vec& b = corners[(e + 1) % corners.size()];
    return std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  double perimeter() const {
    double p = 0;
    for (std::size_t e = 0; e < corners.size(); ++e)
      p += edge_length(e);
    return p;
  }
  /// The point at arclength s from corner 0.
  Vec at(double s) const {
    for (std::size_t e = 0; e < corners.size(); ++e) {
      const double l = edge_length(e);
      if (s <= l || e + 1 == corners.size()) {
        const Vec& a = corners[e];
        const Vec& b = corners[(e + 1) % corners.size()];
        const double t = std::min(1.0, s / l);
        return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
      }
      s -= l;
    }
    return corners.front();
  }
};

/// The lower 3 m of a caisson wall section, 0.8 m thick: inner face x = 0, outer face x = 0.8,
/// a 45-degree bevel from the inner face down to the tip, and (optionally) a 0.2 m tip flat.
/// Boundary ids: 0 outer, 1 inner, 2 bevel, 3 tip flat, 4 top.
Polygon blade_section(bool tip_flat = true) {
  if (tip_flat)
    return {{{0.6, 0.0}, {0.8, 0.0}, {0.8, 3.0}, {0.0, 3.0}, {0.0, 0.6}}, {3, 0, 4, 1, 2}};
  return {{{0.8, 0.0}, {0.8, 3.0}, {0.0, 3.0}, {0.0, 0.8}}, {0, 4, 1, 2}};
}

/// Q2-like quadrature: each edge cut into faces of unequal length (mean `face_length`, lengths
/// varying by +-`variation`), `n_gauss` (2 or 3) Gauss points per face.
InterfaceQuadrature make_quadrature(const Polygon& g, double face_length, double variation,
                                    std::mt19937& rng, int n_gauss = 3) {
  std::uniform_real_distribution<double> u(1.0 - variation, 1.0 + variation);
  const std::vector<double> gp = n_gauss == 3
                                     ? std::vector<double>{-std::sqrt(0.6), 0.0, std::sqrt(0.6)}
                                     : std::vector<double>{-std::sqrt(1.0 / 3), std::sqrt(1.0 / 3)};
  const std::vector<double> gw =
      n_gauss == 3 ? std::vector<double>{5.0 / 9, 8.0 / 9, 5.0 / 9} : std::vector<double>{1.0, 1.0};
  InterfaceQuadrature q;
  int face = 0;
  for (std::size_t e = 0; e < g.corners.size(); ++e) {
    const Vec& a = g.corners[e];
    const Vec& b = g.corners[(e + 1) % g.corners.size()];
    const double len = g.edge_length(e);
    const Vec t{(b[0] - a[0]) / len, (b[1] - a[1]) / len};
    const int m = std::max(1, static_cast<int>(std::lround(len / face_length)));
    std::vector<double> cuts(m);
    double total = 0;
    for (double& c : cuts)
      total += (c = u(rng));
    double s0 = 0;
    for (int f = 0; f < m; ++f, ++face) {
      const double lf = cuts[f] / total * len;
      for (std::size_t i = 0; i < gp.size(); ++i) {
        const double s = s0 + 0.5 * lf * (1.0 + gp[i]);
        q.points.push_back(a[0] + s * t[0]);
        q.points.push_back(a[1] + s * t[1]);
        q.normals.push_back(t[1]);
        q.normals.push_back(-t[0]);
        q.weights.push_back(0.5 * lf * gw[i]);
        q.face.push_back(face);
        q.boundary_id.push_back(g.ids[e]);
      }
      s0 += lf;
    }
  }
  return q;
}

/// The longest face of a quadrature (sum of its JxW).
double max_face_length(const InterfaceQuadrature& q) {
  std::vector<double> len;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (static_cast<std::size_t>(q.face[i]) >= len.size())
      len.resize(q.face[i] + 1, 0.0);
    len[q.face[i]] += q.weights[i];
  }
  return *std::max_element(len.begin(), len.end());
}

/// The polygon as an InterfacePolyline through the Q2 support points of faces of length
/// `face_length` (two vertices per face: end and mid point).
InterfacePolyline make_polyline(const Polygon& g, double face_length) {
  InterfacePolyline p;
  for (std::size_t e = 0; e < g.corners.size(); ++e) {
    const Vec& a = g.corners[e];
    const Vec& b = g.corners[(e + 1) % g.corners.size()];
    const int m = 2 * std::max(1, static_cast<int>(std::lround(g.edge_length(e) / face_length)));
    for (int i = 0; i < m; ++i) {
      const double t = static_cast<double>(i) / m;
      p.points.push_back(a[0] + t * (b[0] - a[0]));
      p.points.push_back(a[1] + t * (b[1] - a[1]));
      p.segment_boundary_id.push_back(g.ids[e]);
    }
  }
  p.closed = true;
  return p;
}

/// Random contact points on the boundary (optionally pushed off it by up to `offset` along the
/// normal of the nearest edge) and random forces of magnitude up to `f_max`.
void random_forces(const Polygon& g, std::size_t n, double offset, double f_max, std::mt19937& rng,
                   std::vector<double>& points, std::vector<double>& forces) {
  std::uniform_real_distribution<double> s(0.0, g.perimeter());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  points.clear();
  forces.clear();
  for (std::size_t k = 0; k < n; ++k) {
    Vec p = g.at(s(rng));
    p[0] += offset * u(rng);
    p[1] += offset * u(rng);
    points.push_back(p[0]);
    points.push_back(p[1]);
    forces.push_back(f_max * u(rng));
    forces.push_back(f_max * u(rng));
  }
}

/// Checks force and moment conservation about `o` to `tol`, relative to sum |F| and
/// sum |p - o| |F| (the scales of the round-off in either sum).
void check_conservation(const ForceMapping& map, const std::vector<double>& points,
                        const std::vector<double>& forces, const std::vector<double>& tractions,
                        const Vec& o, double tol) {
  const Resultant in = resultant(points, forces, o);
  const Resultant out = traction_resultant(map.quadrature(), tractions, o);
  double f_scale = 0, m_scale = 0;
  for (std::size_t k = 0; 2 * k < points.size(); ++k) {
    const double f = std::hypot(forces[2 * k], forces[2 * k + 1]);
    f_scale += f;
    m_scale += f * std::hypot(points[2 * k] - o[0], points[2 * k + 1] - o[1]);
  }
  INFO("force in (" << in.force[0] << ", " << in.force[1] << "), out (" << out.force[0] << ", "
                    << out.force[1] << "); moment in " << in.moment << ", out " << out.moment);
  CHECK(std::abs(out.force[0] - in.force[0]) <= tol * f_scale);
  CHECK(std::abs(out.force[1] - in.force[1]) <= tol * f_scale);
  CHECK(std::abs(out.moment - in.moment) <= tol * m_scale);
}

ForceMappingParameters parameters(double h) {
  ForceMappingParameters p;
  p.spreading_length = h;
  return p;
}

} // namespace

// ---- force mapping ----------------------------------------------------------------------------

TEST_CASE("Force mapping conserves force and moment of random force sets", "[coupling]") {
  // Round-off of a sum of ~1e3 terms of relative error ~1e-16 stays far below 1e-10.
  const double tol = 1e-10;
  std::mt19937 rng(20240611);
  for (const bool tip_flat : {true, false}) {
    for (const int n_gauss : {3, 2}) {
      const Polygon g = blade_section(tip_flat);
      const InterfaceQuadrature q = make_quadrature(g, 0.08, 0.5, rng, n_gauss);
      ForceMapping map(q, parameters(0.05));
      for (const double offset : {0.0, 0.01}) {
        for (int trial = 0; trial < 5; ++trial) {
          std::vector<double> points, forces;
          random_forces(g, 100, offset, 1e4, rng, points, forces);
          const std::vector<double> t = map.map(points, forces);
          INFO("tip flat " << tip_flat << ", " << n_gauss << " Gauss points per face, offset "
                           << offset << ", trial " << trial);
          for (const Vec& o : {Vec{0.0, 0.0}, Vec{0.4, 1.5}, Vec{-7.0, 25.0}})
            check_conservation(map, points, forces, t, o, tol);
        }
      }
    }
  }
}

TEST_CASE("Force mapping conserves force and moment of a force exactly at a corner", "[coupling]") {
  std::mt19937 rng(7);
  const Polygon g = blade_section(true);
  const InterfaceQuadrature q = make_quadrature(g, 0.08, 0.5, rng);
  ForceMapping map(q, parameters(0.05));
  for (const Vec& c : g.corners) {
    const std::vector<double> points{c[0], c[1]};
    for (const Vec& f : {Vec{1000.0, 0.0}, Vec{0.0, -2500.0}, Vec{-700.0, 300.0}}) {
      const std::vector<double> forces{f[0], f[1]};
      const std::vector<double> t = map.map(points, forces);
      INFO("corner (" << c[0] << ", " << c[1] << ")");
      check_conservation(map, points, forces, t, {0.0, 0.0}, 1e-12);
      check_conservation(map, points, forces, t, {3.0, -2.0}, 1e-12);
      // The support spans both faces at the corner and stays local.
      const std::vector<int> support = map.support(0);
      CHECK(support.size() >= 3);
      // Local: only points of faces that reach within the support radius 2h of the corner.
      for (const int i : support)
        CHECK(std::hypot(q.points[2 * i] - c[0], q.points[2 * i + 1] - c[1]) <
              map.report().max_support_radius + max_face_length(q));
    }
    CHECK(map.report().n_widened == 0);
  }
}

TEST_CASE("Force mapping spreads a single force smoothly and locally", "[coupling]") {
  // Faces of 0.04-0.12 m on the outer face (x = 0.8, y in [0, 3]).  The largest share one point
  // takes of a force depends on where the force sits relative to the Gauss points and on
  // 2h / (face length) L: measured worst cases over positions, 3-point Gauss faces: 0.84 at
  // 2h = L/2, 0.53 at 2h = L, 0.28 at 2h = 2L.  Here 2h = the longest face (about 0.12 m), so
  // every position along the middle of the face must stay below 0.6.
  std::mt19937 rng(11);
  const Polygon g = blade_section(true);
  const InterfaceQuadrature q = make_quadrature(g, 0.08, 0.5, rng);
  const double h = 0.5 * max_face_length(q);
  ForceMapping map(q, parameters(h));
  double worst_share = 0;
  int fewest_loaded = 1 << 30;
  for (double y = 1.0; y < 2.0; y += 0.0037) {
    const std::vector<double> points{0.8, y};
    for (const Vec& f : {Vec{-1000.0, 0.0}, Vec{-600.0, 800.0}}) {
      const std::vector<double> forces{f[0], f[1]};
      const std::vector<double> t = map.map(points, forces);
      int n_loaded = 0;
      double max_share = 0;
      for (std::size_t i = 0; i < q.size(); ++i) {
        const double share = std::hypot(t[2 * i], t[2 * i + 1]) * q.weights[i] / 1000.0;
        const double d = std::hypot(q.points[2 * i] - 0.8, q.points[2 * i + 1] - y);
        if (share > 0) {
          ++n_loaded;
          if (d >= 2 * h + max_face_length(q)) // local: only the faces within 2h
            FAIL("force at y = " << y << " loads a point " << d << " m away");
        }
        max_share = std::max(max_share, share);
      }
      worst_share = std::max(worst_share, max_share);
      fewest_loaded = std::min(fewest_loaded, n_loaded);
    }
  }
  INFO("worst share " << worst_share << ", fewest points loaded " << fewest_loaded);
  CHECK(fewest_loaded >= 3);
  CHECK(worst_share < 0.6);
  CHECK(map.report().n_widened == 0);
}

TEST_CASE("Force mapping turns a uniform line load into a nearly uniform traction", "[coupling]") {
  // Point forces f at spacing dx along the outer face, y in [0.5, 2.5]: the traction is f/dx.
  // The boundary integrals make the result independent of the faces (constants are mapped
  // exactly by the lumping); what remains is the ripple of sampling the kernel at the forces'
  // spacing: measured 1.6 % for h = dx, 0.3 % for h = 1.5 dx, 0.1 % for h = 2 dx, on fine
  // (0.06 m) and coarse (0.5 m) faces alike.  Bounds asserted: 2 %, 0.5 %, 0.2 %.
  const double dx = 0.02, f = 50.0;
  std::mt19937 rng(3);
  const Polygon g = blade_section(true);
  for (const double face_length : {0.06, 0.5}) {
    const InterfaceQuadrature q = make_quadrature(g, face_length, 0.5, rng);
    for (const auto& [h, bound] :
         {std::pair<double, double>{dx, 0.02}, {1.5 * dx, 0.005}, {2 * dx, 0.002}}) {
      ForceMapping map(q, parameters(h));
      std::vector<double> points, forces;
      for (double y = 0.5 + 0.5 * dx; y < 2.5; y += dx) {
        points.insert(points.end(), {0.8, y});
        forces.insert(forces.end(), {-f, 0.2 * f}); // pressure plus friction
      }
      const std::vector<double> t = map.map(points, forces);
      // Away from the ends: beyond the support and beyond the faces that hold the ends.
      const double margin = 2 * h + max_face_length(q);
      double max_dev = 0;
      int n_checked = 0;
      for (std::size_t i = 0; i < q.size(); ++i) {
        const double y = q.points[2 * i + 1];
        if (q.boundary_id[i] != 0 || y < 0.5 + margin || y > 2.5 - margin)
          continue;
        max_dev = std::max(max_dev, std::abs(t[2 * i] + f / dx) / (f / dx));
        max_dev = std::max(max_dev, std::abs(t[2 * i + 1] - 0.2 * f / dx) / (f / dx));
        ++n_checked;
      }
      INFO("faces " << face_length << " m, h = " << h << ": max relative deviation " << max_dev
                    << " over " << n_checked << " points");
      CHECK(n_checked >= 3);
      CHECK(max_dev < bound);
      check_conservation(map, points, forces, t, {0.0, 0.0}, 1e-10);
    }
  }
}

TEST_CASE("Force mapping is linear in the forces", "[coupling]") {
  std::mt19937 rng(5);
  const Polygon g = blade_section(false);
  const InterfaceQuadrature q = make_quadrature(g, 0.08, 0.5, rng);
  ForceMapping map(q, parameters(0.04));
  std::vector<double> points, f1, f2;
  random_forces(g, 100, 0.005, 1e3, rng, points, f1);
  std::vector<double> dummy;
  random_forces(g, 100, 0.0, 1e3, rng, dummy, f2);
  std::vector<double> sum(f1.size());
  for (std::size_t i = 0; i < f1.size(); ++i)
    sum[i] = 2.0 * f1[i] - 3.0 * f2[i];
  map.build(points);
  std::vector<double> t1, t2, ts;
  map.apply(f1, t1);
  map.apply(f2, t2);
  map.apply(sum, ts);
  double scale = 0, err = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    scale = std::max(scale, std::abs(ts[i]));
    err = std::max(err, std::abs(ts[i] - (2.0 * t1[i] - 3.0 * t2[i])));
  }
  CHECK(scale > 0);
  CHECK(err <= 1e-13 * scale);
  // Rebuilding for the same points gives the same operator.
  ForceMapping other(q, parameters(0.04));
  std::vector<double> t_other;
  other.build(points);
  other.apply(sum, t_other);
  CHECK(t_other == ts);
}

TEST_CASE("Force mapping keeps an offset contact point's moment exact", "[coupling]") {
  // A shear force acting 0.02 m outside the outer face: the offset's moment must appear as a
  // normal-traction couple, with no net normal force.
  std::mt19937 rng(9);
  const Polygon g = blade_section(true);
  const InterfaceQuadrature q = make_quadrature(g, 0.08, 0.3, rng);
  ForceMapping map(q, parameters(0.05));
  const std::vector<double> points{0.82, 1.5}, forces{0.0, 1000.0};
  const std::vector<double> t = map.map(points, forces);
  check_conservation(map, points, forces, t, {0.0, 0.0}, 1e-12);
  check_conservation(map, points, forces, t, {0.8, 1.5}, 1e-12);
  double normal_abs = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    normal_abs += std::abs(t[2 * i]) * q.weights[i];
  CHECK(normal_abs > 1.0); // the couple is there (its moment is 20 N m/m)
  CHECK(map.report().max_distance > 0.015);
}

TEST_CASE("Force mapping widens the support of a point far off the boundary and reports it",
          "[coupling]") {
  // h = 0.05 (support radius 0.1): a contact point 0.3 m outside the outer face has no boundary
  // within its support, one 0.099 m outside has only a 0.03 m chord of it; both are widened
  // (to 0.4 and 0.2 m) and still conserve force and moment exactly.
  std::mt19937 rng(13);
  const Polygon g = blade_section(true);
  const InterfaceQuadrature q = make_quadrature(g, 0.08, 0.3, rng);
  ForceMapping map(q, parameters(0.05));
  const std::vector<double> points{1.1, 1.5, 0.899, 2.0, 0.8, 1.0};
  const std::vector<double> forces{-100.0, 20.0, -50.0, -30.0, 10.0, 10.0};
  const std::vector<double> t = map.map(points, forces);
  check_conservation(map, points, forces, t, {0.0, 0.0}, 1e-12);
  check_conservation(map, points, forces, t, {1.1, 1.5}, 1e-12);
  const ForceMappingReport& r = map.report();
  CHECK(r.n_forces == 3);
  CHECK(r.n_widened == 2);
  CHECK(r.max_support_radius == Approx(0.4));
  CHECK(r.max_distance == Approx(0.3));
}

TEST_CASE("Force mapping on faces much longer than the support", "[coupling]") {
  // Faces of about 0.5 m under h = 0.02: a force reaches the 3 points of the face (or 2 faces)
  // under it, with the moments of the kernel; conservation is exact all the same.
  std::mt19937 rng(31);
  const Polygon g = blade_section(true);
  const InterfaceQuadrature q = make_quadrature(g, 0.5, 0.3, rng);
  ForceMapping map(q, parameters(0.02));
  std::vector<double> points, forces;
  random_forces(g, 40, 0.0, 1e3, rng, points, forces);
  const std::vector<double> t = map.map(points, forces);
  check_conservation(map, points, forces, t, {0.0, 0.0}, 1e-10);
  check_conservation(map, points, forces, t, {5.0, 5.0}, 1e-10);
  CHECK(map.report().n_widened == 0);
  for (std::size_t k = 0; k < map.n_forces(); ++k)
    CHECK(map.support(k).size() >= 3);
}

TEST_CASE("Force mapping does not load the far side of a thin wall", "[coupling]") {
  // A plate 0.04 m thick, thinner than the support radius 0.1 m.  A force on the top face
  // loads only the top face (the bottom normals turn by 180 degrees).
  std::mt19937 rng(17);
  const Polygon plate{{{0.0, 0.0}, {2.0, 0.0}, {2.0, 0.04}, {0.0, 0.04}}, {0, 1, 2, 3}};
  const InterfaceQuadrature q = make_quadrature(plate, 0.05, 0.2, rng);
  ForceMapping map(q, parameters(0.05));
  const std::vector<double> points{1.0, 0.04}, forces{100.0, -1000.0};
  const std::vector<double> t = map.map(points, forces);
  check_conservation(map, points, forces, t, {0.0, 0.0}, 1e-12);
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q.boundary_id[i] == 0) {
      CHECK(t[2 * i] == 0.0);
      CHECK(t[2 * i + 1] == 0.0);
    }
}

TEST_CASE("Rigid-body reduction of point forces", "[coupling]") {
  const std::vector<double> points{1.0, 0.0, 0.0, 2.0}, forces{0.0, 10.0, 3.0, 0.0};
  const Resultant r = resultant(points, forces, {0.0, 0.0});
  CHECK(r.force[0] == 3.0);
  CHECK(r.force[1] == 10.0);
  CHECK(r.moment == Approx(1.0 * 10.0 - 2.0 * 3.0)); // x Fy - y Fx
  const Resultant r2 = resultant(points, forces, {1.0, 1.0});
  CHECK(r2.moment == Approx(0.0 * 10.0 - (-1.0) * 0.0 - (1.0 * 3.0)));
  CHECK_THROWS_AS(resultant(points, {1.0, 2.0}, {0.0, 0.0}), std::invalid_argument);
}

TEST_CASE("Force mapping rejects invalid input with a clear message", "[coupling]") {
  std::mt19937 rng(19);
  const InterfaceQuadrature q = make_quadrature(blade_section(true), 0.1, 0.2, rng);

  SECTION("negative spreading length (user parameter)") {
    ForceMappingParameters p;
    p.spreading_length = -0.1;
    CHECK_THROWS_WITH(ForceMapping(q, p),
                      "Parameter 'Coupling/Force mapping/spreading_length' = -0.1 is out of the "
                      "allowed range (0, inf) [m].");
    CHECK_THROWS_AS(ForceMapping(q, p), InputError);
  }
  SECTION("parameters read from a parameter file") {
    ForceMappingParameters p;
    MapParameterReader reader(
        std::map<std::string, std::string>{{"Coupling/Force mapping/spreading_length", "-2"}});
    {
      Section coupling(reader, "Coupling");
      Section force_mapping(reader, "Force mapping");
      CHECK_THROWS_WITH(p.declare(reader), Contains("Coupling/Force mapping/spreading_length") &&
                                               Contains("(0, inf) [m]"));
    }
    MapParameterReader good(
        std::map<std::string, std::string>{{"Coupling/Force mapping/spreading_length", "0.03"},
                                           {"Coupling/Force mapping/max_normal_angle", "170"}});
    {
      Section coupling(good, "Coupling");
      Section force_mapping(good, "Force mapping");
      p.declare(good);
    }
    CHECK(p.spreading_length == 0.03);
    CHECK(p.max_normal_angle == 170);
    CHECK(good.unused().empty());
    p.max_normal_angle = 80;
    CHECK_THROWS_WITH(p.check("Scene/Coupling"),
                      "Parameter 'Scene/Coupling/max_normal_angle' = 80 is out of the allowed "
                      "range (90, 180] [deg].");
  }
  SECTION("quadrature arrays of inconsistent size (programming error)") {
    InterfaceQuadrature bad = q;
    bad.normals.pop_back();
    CHECK_THROWS_AS(ForceMapping(bad, ForceMappingParameters{}), std::invalid_argument);
    CHECK_THROWS_WITH(ForceMapping(bad, ForceMappingParameters{}),
                      Contains("normals has " + std::to_string(2 * q.size() - 1) +
                               " entries, expected " + std::to_string(2 * q.size())));
    InterfaceQuadrature neg = q;
    neg.weights[3] = -1.0;
    CHECK_THROWS_WITH(ForceMapping(neg, ForceMappingParameters{}),
                      Contains("weight (JxW) 3 = -1 is not positive"));
    InterfaceQuadrature d3 = q;
    d3.dim = 3;
    CHECK_THROWS_WITH(ForceMapping(d3, ForceMappingParameters{}), Contains("only dim = 2"));
  }
  SECTION("forces of the wrong size") {
    ForceMapping map(q, ForceMappingParameters{});
    map.build({0.8, 1.0, 0.8, 1.2});
    std::vector<double> t;
    CHECK_THROWS_WITH(map.apply({1.0, 2.0}, t),
                      Contains("forces has 2 entries, expected 4 (dim = 2 per contact point"));
    CHECK_THROWS_WITH(map.build({0.8, 1.0, 0.8}), Contains("not a multiple of dim = 2"));
  }
}

// ---- displacement mapping ---------------------------------------------------------------------

namespace {

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

} // namespace

TEST_CASE("Displacement mapping: a rigid translation moves every segment and keeps normals",
          "[coupling]") {
  const InterfacePolyline poly = make_polyline(blade_section(true), 0.2);
  const DisplacementMapping map(poly);
  CHECK(map.orientation_sign() == 1);
  const ContactSurface ref = map.surface({}, {}, RigidMotion{});
  // Reference normals are the outward normals of the section (spot checks on each face).
  const SurfacePoint outer = closest_point(ref, {0.8, 1.5});
  CHECK(ref.normals[2 * outer.segment] == Approx(1.0));
  const SurfacePoint bevel = closest_point(ref, {0.3, 0.3});
  CHECK(ref.normals[2 * bevel.segment] == Approx(-std::sqrt(0.5)));
  CHECK(ref.normals[2 * bevel.segment + 1] == Approx(-std::sqrt(0.5)));
  CHECK(ref.segment_boundary_id[bevel.segment] == 2);

  const Vec d{0.013, -0.27};
  std::vector<double> u(poly.points.size());
  for (std::size_t i = 0; i < u.size(); ++i)
    u[i] = d[i % 2];
  // The same translation given as FE displacements or as the rigid motion of the frame.
  RigidMotion moved;
  moved.translation = d;
  const ContactSurface a = map.surface(u, {}, RigidMotion{});
  const ContactSurface b = map.surface({}, {}, moved);
  for (const ContactSurface* s : {&a, &b}) {
    REQUIRE(s->n_segments() == ref.n_segments());
    for (std::size_t k = 0; k < s->n_segments(); ++k)
      for (const double xi : {0.0, 0.3, 1.0}) {
        const Vec p = s->point(k, xi), p0 = ref.point(k, xi);
        CHECK(p[0] - p0[0] == Approx(d[0]).margin(1e-14));
        CHECK(p[1] - p0[1] == Approx(d[1]).margin(1e-14));
      }
    CHECK(max_abs_diff(s->normals, ref.normals) < 1e-14);
    CHECK(s->segment_boundary_id == poly.segment_boundary_id);
  }
}

TEST_CASE("Displacement mapping: a pure rotation of the vertices rotates the normals",
          "[coupling]") {
  const InterfacePolyline poly = make_polyline(blade_section(false), 0.25);
  const DisplacementMapping map(poly);
  const ContactSurface ref = map.surface({}, {}, RigidMotion{});
  const double a = 0.3;
  const Vec c{0.4, 1.0};
  const double ca = std::cos(a), sa = std::sin(a);
  std::vector<double> u(poly.points.size());
  for (std::size_t i = 0; 2 * i < u.size(); ++i) {
    const double x = poly.points[2 * i] - c[0], y = poly.points[2 * i + 1] - c[1];
    u[2 * i] = c[0] + ca * x - sa * y - poly.points[2 * i];
    u[2 * i + 1] = c[1] + sa * x + ca * y - poly.points[2 * i + 1];
  }
  RigidMotion rotated;
  rotated.rotation = a;
  rotated.centre = c;
  for (const ContactSurface& s : {map.surface(u, {}, RigidMotion{}), map.surface({}, {}, rotated)})
    for (std::size_t k = 0; k < s.n_segments(); ++k) {
      const double nx = ref.normals[2 * k], ny = ref.normals[2 * k + 1];
      CHECK(s.normals[2 * k] == Approx(ca * nx - sa * ny).margin(1e-12));
      CHECK(s.normals[2 * k + 1] == Approx(sa * nx + ca * ny).margin(1e-12));
    }
  // The rigid motion's frame rotation turns forces back into the frame.
  const Vec fw = rotated.to_world({1.0, 2.0});
  const Vec ff = rotated.to_frame(fw);
  CHECK(ff[0] == Approx(1.0));
  CHECK(ff[1] == Approx(2.0));
  CHECK(std::hypot(fw[0], fw[1]) == Approx(std::sqrt(5.0)));
  CHECK(fw[0] == Approx(ca * 1.0 - sa * 2.0));
  const std::vector<double> in_frame = vectors_to_frame(rotated, {fw[0], fw[1], 0.0, 1.0});
  CHECK(in_frame[0] == Approx(1.0));
  CHECK(in_frame[1] == Approx(2.0));
  CHECK(in_frame[2] == Approx(sa));
  CHECK(in_frame[3] == Approx(ca));
}

TEST_CASE("Displacement mapping: velocities interpolate linearly along segments", "[coupling]") {
  const InterfacePolyline poly = make_polyline(blade_section(true), 0.2);
  const DisplacementMapping map(poly);
  // An affine vertex velocity field v = A X + b is reproduced exactly inside every segment.
  const double A[4] = {0.1, -0.4, 0.25, 0.05};
  const Vec b{0.01, -0.02};
  std::vector<double> v(poly.points.size());
  for (std::size_t i = 0; 2 * i < v.size(); ++i) {
    const double x = poly.points[2 * i], y = poly.points[2 * i + 1];
    v[2 * i] = A[0] * x + A[1] * y + b[0];
    v[2 * i + 1] = A[2] * x + A[3] * y + b[1];
  }
  RigidMotion motion;
  motion.velocity = {0.0, -0.05}; // the caisson sinks at 5 cm/s
  const ContactSurface s = map.surface({}, v, motion);
  for (std::size_t k = 0; k < s.n_segments(); ++k)
    for (const double xi : {0.0, 0.25, 0.5, 1.0}) {
      const Vec X = map.reference_point(k, xi);
      const Vec vk = s.velocity(k, xi);
      CHECK(vk[0] == Approx(A[0] * X[0] + A[1] * X[1] + b[0]).margin(1e-14));
      CHECK(vk[1] == Approx(A[2] * X[0] + A[3] * X[1] + b[1] - 0.05).margin(1e-14));
    }
  // A rigid rotation rate gives v = omega e_z x (x - c) at the vertices.
  RigidMotion spin;
  spin.angular_velocity = 0.2;
  spin.centre = {0.4, 1.5};
  const ContactSurface r = map.surface({}, {}, spin);
  for (std::size_t i = 0; i < r.n_vertices(); ++i) {
    CHECK(r.velocities[2 * i] == Approx(-0.2 * (r.vertices[2 * i + 1] - 1.5)).margin(1e-14));
    CHECK(r.velocities[2 * i + 1] == Approx(0.2 * (r.vertices[2 * i] - 0.4)).margin(1e-14));
  }
}

TEST_CASE("Displacement mapping: a point on the deformed surface maps back to the reference",
          "[coupling]") {
  const Polygon g = blade_section(true);
  const InterfacePolyline poly = make_polyline(g, 0.2);
  const DisplacementMapping map(poly);
  // A smooth deformation plus a rigid settlement.
  std::vector<double> u(poly.points.size());
  for (std::size_t i = 0; 2 * i < u.size(); ++i) {
    const double y = poly.points[2 * i + 1];
    u[2 * i] = 2e-3 * std::sin(y);
    u[2 * i + 1] = -1e-3 * y;
  }
  RigidMotion motion;
  motion.translation = {0.0, -0.5};
  const ContactSurface s = map.surface(u, {}, motion);
  const std::vector<std::size_t> segs{0, 7, 20};
  const std::vector<double> xis{0.5, 0.1, 0.9};
  const std::vector<double> X = map.reference_points(segs, xis);
  for (std::size_t j = 0; j < segs.size(); ++j) {
    const Vec x = s.point(segs[j], xis[j]);
    const SurfacePoint sp = closest_point(s, x);
    CHECK(sp.segment == segs[j]);
    CHECK(sp.xi == Approx(xis[j]).margin(1e-12));
    CHECK(sp.distance < 1e-12);
    const Vec Xr = map.reference_point(sp.segment, sp.xi);
    CHECK(Xr[0] == Approx(X[2 * j]).margin(1e-12));
    CHECK(Xr[1] == Approx(X[2 * j + 1]).margin(1e-12));
  }
  // The reference points feed the force mapping, which conserves their force and moment.
  std::mt19937 rng(23);
  const InterfaceQuadrature q = make_quadrature(g, 0.1, 0.3, rng);
  ForceMapping fm(q, parameters(0.05));
  const std::vector<double> forces{-100.0, 10.0, 50.0, -200.0, 30.0, 40.0};
  const std::vector<double> t = fm.map(X, forces);
  check_conservation(fm, X, forces, t, {0.0, 0.0}, 1e-12);
}

TEST_CASE("Displacement mapping: orientation and invalid input", "[coupling]") {
  const InterfacePolyline ccw = make_polyline(blade_section(true), 0.2);
  // The same boundary travelled clockwise has the same outward normals.
  InterfacePolyline cw = ccw;
  const std::size_t n = ccw.n_vertices();
  for (std::size_t i = 0; i < n; ++i) {
    cw.points[2 * i] = ccw.points[2 * (n - 1 - i)];
    cw.points[2 * i + 1] = ccw.points[2 * (n - 1 - i) + 1];
  }
  const DisplacementMapping m_cw(cw);
  CHECK(m_cw.orientation_sign() == -1);
  const ContactSurface s_cw = m_cw.surface({}, {}, RigidMotion{});
  const SurfacePoint p = closest_point(s_cw, {0.8, 1.5});
  CHECK(s_cw.normals[2 * p.segment] == Approx(1.0));

  InterfacePolyline open = ccw;
  open.closed = false;
  open.segment_boundary_id.pop_back();
  CHECK_THROWS_WITH(DisplacementMapping(open), Contains("orientation of an open polyline"));
  const DisplacementMapping m_open(open, PolylineOrientation::structure_on_left);
  CHECK(m_open.surface({}, {}, RigidMotion{}).n_segments() == n - 1);

  InterfacePolyline bad = ccw;
  bad.segment_boundary_id.pop_back();
  CHECK_THROWS_WITH(DisplacementMapping(bad),
                    Contains("segment_boundary_id has " + std::to_string(n - 1) +
                             " entries, expected " + std::to_string(n)));
  const DisplacementMapping map(ccw);
  CHECK_THROWS_WITH(map.surface(std::vector<double>(3, 0.0), {}, RigidMotion{}),
                    Contains("displacements have 3 entries, expected " + std::to_string(2 * n)));
  CHECK_THROWS_WITH(map.surface({}, std::vector<double>(2 * n + 2, 0.0), RigidMotion{}),
                    Contains("velocities have"));
  CHECK_THROWS_WITH(map.reference_point(n, 0.5), Contains("segment " + std::to_string(n)));
  InterfacePolyline repeated = ccw;
  repeated.points.insert(repeated.points.end(), {ccw.points[0], ccw.points[1]});
  repeated.segment_boundary_id.push_back(0);
  CHECK_THROWS_WITH(DisplacementMapping(repeated), Contains("must not repeat its first vertex"));
  // A displacement that collapses a segment is an instability, named by segment.
  std::vector<double> u(2 * n, 0.0);
  u[0] = ccw.points[2] - ccw.points[0];
  u[1] = ccw.points[3] - ccw.points[1];
  CHECK_THROWS_AS(map.surface(u, {}, RigidMotion{}), InstabilityError);
  CHECK_THROWS_WITH(map.surface(u, {}, RigidMotion{}), Contains("segment 0"));
}

// ---- cost (hidden: run with  test_coupling "[.timing]") --------------------------------------

TEST_CASE("Force mapping cost for 100 forces on 300 quadrature points", "[coupling][.timing]") {
  std::mt19937 rng(29);
  const Polygon g = blade_section(true);
  const InterfaceQuadrature q = make_quadrature(g, 0.075, 0.3, rng); // 7.6 m perimeter
  REQUIRE(q.size() > 200);
  ForceMapping map(q, parameters(0.05));
  std::vector<double> points, forces, t;
  random_forces(g, 100, 0.005, 1e3, rng, points, forces);
  // The fastest of 20 batches of 100 calls each (the machine may be shared).
  using clock = std::chrono::steady_clock;
  const int batches = 20, reps = 100;
  double us_build = 1e300, us_apply = 1e300;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = clock::now();
    for (int r = 0; r < reps; ++r)
      map.build(points);
    const auto t1 = clock::now();
    for (int r = 0; r < reps; ++r)
      map.apply(forces, t);
    const auto t2 = clock::now();
    us_build =
        std::min(us_build, std::chrono::duration<double, std::micro>(t1 - t0).count() / reps);
    us_apply =
        std::min(us_apply, std::chrono::duration<double, std::micro>(t2 - t1).count() / reps);
  }
  std::printf("force mapping: %zu quadrature points, %zu forces, %zu entries: build %.2f us, "
              "apply %.2f us\n",
              q.size(), map.n_forces(), map.report().n_entries, us_build, us_apply);
  CHECK(t.size() == 2 * q.size());
}
