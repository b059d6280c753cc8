// SPH soil: conservation of the pair loops, the geostatic equilibrium, the wall stress
// conditions, the artificial stress and the stress update.
#include <catch2/catch.hpp>

#include <cmath>
#include <omp.h>

#include <random>

#include "sph/core/lattice.h"
#include "sph/solver/system.h"

using namespace caisson;
using namespace caisson::sph;

namespace {

SoilParameters sand() {
  SoilParameters p;
  p.grain_density = 2704;
  p.porosity = 0.422;
  p.constitutive.youngs_modulus = 45e6;
  p.constitutive.poisson_ratio = 0.3;
  p.constitutive.friction_angle = 36.2;
  return p;
}

std::unique_ptr<ParticleSystem<2>> soil_block(const SoilParameters& sp, double g, bool walls,
                                              WallSlip slip = WallSlip::no_slip,
                                              double width = 1.0, double depth = 1.0,
                                              double dx = 0.05) {
  KernelParameters kp;
  TimeSteppingParameters tp;
  auto sys = std::make_unique<ParticleSystem<2>>(dx, kp, tp, Vec<2>(0, -g));
  sys->soil_model = std::make_unique<SoilModel<2>>(sp, sys->gravity(), dx);
  sys->soil = std::make_unique<SoilPhase<2>>();
  std::int64_t id = 0;
  const double rho = sp.dry_density();
  for (const auto& p : lattice_in_box<2>(Vec<2>(0, 0), Vec<2>(width, depth), dx))
    sys->soil->push_back(p, rho * dx * dx, rho, id++);
  sys->soil->resize_fields();
  if (walls) {
    sys->walls = std::make_unique<WallPhase<2>>();
    const auto pts = tank_walls<2>(Vec<2>(0, 0), Vec<2>(width, 1.5 * depth), dx, 3);
    const auto nrm = normals_towards_box<2>(pts, Vec<2>(0, 0), Vec<2>(width, 1.5 * depth));
    for (std::size_t k = 0; k < pts.size(); ++k)
      sys->walls->push_back(pts[k], nrm[k], dx * dx, pts[k][1] < 0 ? WallSlip::no_slip : slip,
                            id++);
  }
  return sys;
}

} // namespace

TEST_CASE("Soil pair forces sum to zero", "[sph][soil][conservation]") {
  for (bool kgc : {false, true}) {
    SoilParameters sp = sand();
    sp.gradient_correction = kgc;
    sp.constitutive.cohesion = 5e3; // allows tensile states, so the artificial stress acts
    auto sys = soil_block(sp, 0.0, false);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    auto& s = *sys->soil;
    for (std::size_t k = 0; k < s.size(); ++k) {
      s.x[k] += Vec<2>(0.2 * 0.05 * u(rng), 0.2 * 0.05 * u(rng));
      s.v[k] = s.v_half[k] = Vec<2>(u(rng), u(rng));
      Tensor3 sig = Tensor3::Zero();
      sig(0, 0) = 2e4 * u(rng);
      sig(1, 1) = 2e4 * u(rng);
      sig(2, 2) = 1e4 * u(rng);
      sig(0, 1) = sig(1, 0) = 1e4 * u(rng);
      s.set_stress(k, sig);
    }
    sys->initialise();
    Vec<2> total = Vec<2>::Zero();
    double scale = 0;
    bool any_tensile = false;
    for (std::size_t k = 0; k < s.size(); ++k) {
      total += s.m[k] * s.a[k];
      scale += s.m[k] * s.a[k].norm();
      any_tensile = any_tensile || s.tensile[k];
    }
    INFO("gradient correction " << kgc);
    CHECK(any_tensile);
    CHECK(total.norm() < 1e-13 * scale);
  }
}

TEST_CASE("A geostatic soil block starts in equilibrium", "[sph][soil][geostatic]") {
  // With the kernel gradient correction and the walls' weight term, the initial accelerations
  // of the K0 state are small against g: below 2% of g in the interior, 5% next to the walls
  // (measured 0.4% and 4%).  Without the walls' weight term the bottom row, whose wall dummies
  // would carry the stress of the shallower soil above them, is pushed down by about g;
  // without the correction the interior accelerates at 2.6% of g (the lattice sum at
  // h/dx = 1.3).  The top row, whose support the free surface truncates, carries the SPH
  // free-surface error (measured 25% of g upwards, it relaxes within a few steps); the settled
  // state is checked by the geostatic scene (ctest geostatic).
  const SoilParameters sp = sand();
  auto sys = soil_block(sp, 9.81, true, WallSlip::free_slip);
  sys->soil_model->set_geostatic_stress(*sys->soil, 1.0, sp.dry_density() * 9.81,
                                        sp.initial_k0());
  sys->initialise();
  const auto& s = *sys->soil;
  double interior = 0, walls = 0, top = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double a = s.a[k].norm();
    if (s.x[k][1] > 0.85)
      top = std::max(top, a);
    else if (s.x[k][0] < 0.15 || s.x[k][0] > 0.85 || s.x[k][1] < 0.15)
      walls = std::max(walls, a);
    else
      interior = std::max(interior, a);
  }
  CHECK(interior < 0.02 * 9.81);
  CHECK(walls < 0.05 * 9.81);
  CHECK(top < 0.4 * 9.81);
}

TEST_CASE("Free-slip and friction walls limit the wall shear stress", "[sph][soil][walls]") {
  const double delta = 20.0;
  for (auto slip : {WallSlip::free_slip, WallSlip::friction, WallSlip::no_slip}) {
    SoilParameters sp = sand();
    sp.wall_friction_angle = delta;
    auto sys = soil_block(sp, 9.81, true, slip);
    auto& s = *sys->soil;
    // A sheared, compressed state: sigma_xy large against sigma_xx on the side walls.
    for (std::size_t k = 0; k < s.size(); ++k) {
      Tensor3 sig = Tensor3::Zero();
      sig(0, 0) = sig(1, 1) = sig(2, 2) = -1e4;
      sig(0, 1) = sig(1, 0) = 8e3;
      s.set_stress(k, sig);
    }
    sys->initialise();
    const auto& w = *sys->walls;
    for (std::size_t k = 0; k < w.size(); ++k) {
      if (w.slip[k] != static_cast<char>(slip) || std::abs(w.normal[k][1]) > 1e-12 ||
          w.soil_stress[k].isZero())
        continue; // side-wall particles only
      const Vec<2> n = w.normal[k];
      const Vec<2> t(-n[1], n[0]);
      const Mat<2> sig = w.soil_stress[k].topLeftCorner<2, 2>();
      const double snn = n.dot(sig * n), snt = t.dot(sig * n);
      if (slip == WallSlip::free_slip)
        CHECK(std::abs(snt) < 1e-9 * std::abs(snn));
      else if (slip == WallSlip::friction)
        CHECK(std::abs(snt) <= std::tan(delta * M_PI / 180) * -snn * (1 + 1e-12));
      else
        CHECK(std::abs(snt) > 0.5 * 8e3); // no-slip keeps the extrapolated shear
    }
  }
}

TEST_CASE("Soil rates do not depend on the thread count", "[sph][soil][threads]") {
  const SoilParameters sp = sand();
  const auto run = [&](int threads) {
    omp_set_num_threads(threads);
    auto sys = soil_block(sp, 9.81, true, WallSlip::free_slip, 0.6, 0.3);
    sys->initialise();
    for (int k = 0; k < 5; ++k) {
      sys->update_neighbours();
      sys->compute_rates();
      sys->integrate(sys->choose_time_step().dt);
    }
    return sys;
  };
  const int max_threads = omp_get_max_threads();
  auto one = run(1);
  auto two = run(std::max(2, max_threads));
  omp_set_num_threads(max_threads);
  for (std::size_t k = 0; k < one->soil->size(); ++k) {
    REQUIRE(one->soil->x[k] == two->soil->x[k]);
    REQUIRE(one->soil->stress[k] == two->soil->stress[k]);
  }
}
