// The soil stress sampled on a structure face (sph/soil/wall_stress.h): uniform and linear
// fields, the structure hiding the soil behind it, the bins.
#include <catch2/catch.hpp>

#include <cmath>

#include "sph/core/lattice.h"
#include "sph/soil/wall_stress.h"
#include "sph/solver/system.h"

using namespace caisson;
using namespace caisson::sph;

namespace {

/// A dry soil block [x0, x0 + width] x [0, depth] on a lattice of spacing dx, no walls, with
/// the stress `stress(x)` at every particle; the neighbour lists built.
std::unique_ptr<ParticleSystem<2>>
stressed_block(double x0, double width, double depth, double dx,
               const std::function<Tensor3(const Vec<2>&)>& stress) {
  KernelParameters kp;
  kp.smoothing_ratio = 1.41;
  TimeSteppingParameters tp;
  auto sys = std::make_unique<ParticleSystem<2>>(dx, kp, tp, Vec<2>(0, -9.81));
  SoilParameters sp;
  sys->soil_model = std::make_unique<SoilModel<2>>(sp, sys->gravity(), dx);
  sys->soil = std::make_unique<SoilPhase<2>>();
  std::int64_t id = 0;
  const double rho = sp.dry_density();
  for (const auto& p : lattice_in_box<2>(Vec<2>(x0, 0), Vec<2>(x0 + width, depth), dx))
    sys->soil->push_back(p, rho * dx * dx, rho, id++);
  sys->soil->resize_fields();
  for (std::size_t k = 0; k < sys->soil->size(); ++k)
    sys->soil->set_stress(k, stress(sys->soil->x[k]));
  sys->update_neighbours();
  return sys;
}

Tensor3 tensor(double sxx, double syy, double sxy, double szz) {
  Tensor3 t = Tensor3::Zero();
  t(0, 0) = sxx;
  t(1, 1) = syy;
  t(2, 2) = szz;
  t(0, 1) = t(1, 0) = sxy;
  return t;
}

} // namespace

TEST_CASE("Wall stress: a uniform stress gives its traction on the face", "[sph][soil][wall]") {
  const double dx = 0.1;
  auto sys = stressed_block(0.0, 2.0, 2.0, dx,
                            [](const Vec<2>&) { return tensor(-4e4, -1e5, 3e3, -5e4); });
  for (auto interp : {WallStressInterpolation::shepard, WallStressInterpolation::linear}) {
    WallStressOptions opt;
    opt.interpolation = interp;
    // The face x = 0 from y = 1.5 down to y = 0.5, normal +x (into the soil); tangent -y.
    const auto samples = sample_wall_stress(*sys->soil, sys->grid(), sys->soil_cells(),
                                            sys->kernel(), Vec<2>(0.0, 1.5), Vec<2>(0.0, 0.5),
                                            Vec<2>(1.0, 0.0), 0.05, nullptr, opt);
    REQUIRE(samples.size() == 20);
    for (const auto& s : samples) {
      CHECK(s.normal_pressure == Approx(4e4).epsilon(1e-12));
      // traction sigma n = (sxx, sxy); tangent (0, -1): tau = -sxy
      CHECK(s.shear_stress == Approx(-3e3).epsilon(1e-10));
      CHECK(s.support > 0.35);
      CHECK(s.support < 0.65);
      CHECK(s.point[0] == 0.0);
    }
    CHECK(samples.front().point[1] == Approx(1.475));
  }
}

TEST_CASE("Wall stress: the linear interpolation extrapolates a linear field to the face",
          "[sph][soil][wall]") {
  const double dx = 0.1;
  // sigma_xx = -(1e5 + 2e4 x + 3e4 y): the face value at x = 0 is -(1e5 + 3e4 y).
  const auto field = [](const Vec<2>& p) {
    return tensor(-(1e5 + 2e4 * p[0] + 3e4 * p[1]), -2e5, 0.0, -1e5);
  };
  auto sys = stressed_block(0.0, 2.0, 2.0, dx, field);
  WallStressOptions lin, she;
  lin.interpolation = WallStressInterpolation::linear;
  she.interpolation = WallStressInterpolation::shepard;
  const auto a = Vec<2>(0.0, 1.5), b = Vec<2>(0.0, 0.5), n = Vec<2>(1.0, 0.0);
  const auto sl = sample_wall_stress(*sys->soil, sys->grid(), sys->soil_cells(), sys->kernel(), a,
                                     b, n, 0.1, nullptr, lin);
  const auto ss = sample_wall_stress(*sys->soil, sys->grid(), sys->soil_cells(), sys->kernel(), a,
                                     b, n, 0.1, nullptr, she);
  REQUIRE(sl.size() == ss.size());
  for (std::size_t k = 0; k < sl.size(); ++k) {
    const double exact = 1e5 + 3e4 * sl[k].point[1];
    CHECK(sl[k].normal_pressure == Approx(exact).epsilon(1e-10));
    // Shepard: the average over the half support behind the face, 2e4 x_centroid too high
    CHECK(ss[k].normal_pressure > exact + 2e4 * 0.3 * sys->kernel().h());
  }
}

TEST_CASE("Wall stress: the structure hides the soil behind it", "[sph][soil][wall]") {
  const double dx = 0.1;
  // Soil on both sides of a wall 0.2 thick (x in [-0.2, 0]): the left block carries a different
  // stress, which must not leak into the samples on the right face.
  auto sys = stressed_block(-1.2, 2.4, 2.0, dx, [](const Vec<2>& p) {
    return p[0] > 0 ? tensor(-4e4, -1e5, 0, -5e4) : tensor(-9e5, -9e5, 0, -9e5);
  });
  // remove the particles inside the wall
  auto& s = *sys->soil;
  std::vector<std::size_t> keep;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (!(s.x[k][0] > -0.2 && s.x[k][0] < 0))
      keep.push_back(k);
  SoilPhase<2> kept;
  for (std::size_t k : keep)
    kept.push_back(s.x[k], s.m[k], s.rho[k], s.id[k]);
  kept.resize_fields();
  for (std::size_t k = 0; k < keep.size(); ++k)
    kept.set_stress(k, s.stress[keep[k]]);
  s = kept;
  sys->update_neighbours();
  Occluder<2> wall;
  wall.set_polygon({Vec<2>(-0.2, -1), Vec<2>(0, -1), Vec<2>(0, 3), Vec<2>(-0.2, 3)}, 1e-6);
  const auto seen =
      sample_wall_stress(*sys->soil, sys->grid(), sys->soil_cells(), sys->kernel(),
                         Vec<2>(0.0, 1.5), Vec<2>(0.0, 0.5), Vec<2>(1.0, 0.0), 0.1, &wall);
  const auto leaky =
      sample_wall_stress(*sys->soil, sys->grid(), sys->soil_cells(), sys->kernel(),
                         Vec<2>(0.0, 1.5), Vec<2>(0.0, 0.5), Vec<2>(1.0, 0.0), 0.1, nullptr);
  REQUIRE(seen.size() == 10);
  for (const auto& x : seen)
    CHECK(x.normal_pressure == Approx(4e4).epsilon(1e-10));
  // without the occluder the hidden block (9e5 Pa) leaks into the linear interpolant at the
  // face: 4.62e4 against 4e4 (its particles at the edge of the support, weighted little)
  REQUIRE(!leaky.empty());
  CHECK(leaky.front().normal_pressure > 1.1 * 4e4);
}

TEST_CASE("Wall stress bins: dt-weighted means per bin", "[sph][soil][wall]") {
  WallStressBins bins(1.0, 3);
  std::vector<WallStressSample> a(3), b(2);
  a[0].point = Vec<2>(0, -0.5); // depth 0.5: bin 0
  a[0].normal_pressure = 10;
  a[1].point = Vec<2>(0, -0.7); // bin 0
  a[1].normal_pressure = 20;
  a[2].point = Vec<2>(0, -2.5); // bin 2
  a[2].normal_pressure = 50;
  a[2].shear_stress = 5;
  b[0].point = Vec<2>(0, -0.2); // bin 0
  b[0].normal_pressure = 45;
  b[1].point = Vec<2>(0, -9.0); // beyond the bins
  const auto depth = [](const Vec<2>& p) { return -p[1]; };
  bins.add(a, depth, 1.0);
  bins.add(b, depth, 3.0);
  CHECK(bins.mean_normal(0) == Approx((15.0 * 1 + 45.0 * 3) / 4));
  CHECK(std::isnan(bins.mean_normal(1)));
  CHECK(bins.mean_normal(2) == Approx(50));
  CHECK(bins.mean_shear(2) == Approx(5));
  CHECK(bins.time(0) == 4.0);
  CHECK(bins.centre(2) == 2.5);
  bins.clear();
  CHECK(std::isnan(bins.mean_normal(0)));
  CHECK_THROWS_AS(WallStressBins(0.0, 3), std::invalid_argument);
}
