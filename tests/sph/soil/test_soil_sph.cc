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
                                              WallSlip slip = WallSlip::no_slip, double width = 1.0,
                                              double depth = 1.0, double dx = 0.05) {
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
  sys->soil_model->set_geostatic_stress(*sys->soil, 1.0, sp.dry_density() * 9.81, sp.initial_k0());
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

namespace {

/// Bui et al.'s (2008) aluminium bars.
SoilParameters aluminium_bars() {
  SoilParameters p;
  p.grain_density = 2650;
  p.porosity = 0;
  p.constitutive.youngs_modulus = 0.84e6;
  p.constitutive.poisson_ratio = 0.3;
  p.constitutive.friction_angle = 19.8;
  p.wall_friction_angle = 19.8;
  return p;
}

/// A layer of `rows` x 0.1 m of soil (rows of spacing dx, geostatic stress) sliding at v0 = 1
/// m/s along a floor of condition `slip` (three rows of dummies, no side walls).  Returns the
/// mass-weighted mean horizontal velocity at the times `at` (ascending) and, in `push`, the
/// dt-weighted mean of the dummies' normal push sum_i m_i a_n,i over the weight between the
/// first two times (without the no-penetration backstop's share).
std::vector<double> slide(const SoilParameters& sp, WallSlip slip, double dx, int rows,
                          const std::vector<double>& at, double& push) {
  const double g = 9.81;
  KernelParameters kp;
  TimeSteppingParameters tp;
  ParticleSystem<2> sys(dx, kp, tp, Vec<2>(0, -g));
  sys.soil_model = std::make_unique<SoilModel<2>>(sp, sys.gravity(), dx);
  sys.soil = std::make_unique<SoilPhase<2>>();
  std::int64_t id = 0;
  const double rho = sp.dry_density();
  for (const auto& p : lattice_in_box<2>(Vec<2>(0, 0), Vec<2>(0.1, rows * dx), dx))
    sys.soil->push_back(p, rho * dx * dx, rho, id++);
  sys.soil->resize_fields();
  auto& s = *sys.soil;
  for (std::size_t k = 0; k < s.size(); ++k)
    s.v[k] = s.v_half[k] = Vec<2>(1.0, 0.0);
  sys.soil_model->set_geostatic_stress(s, rows * dx, rho * g, sp.initial_k0());
  sys.walls = std::make_unique<WallPhase<2>>();
  for (int k = 0; k < 3; ++k)
    for (double x = -0.1 + 0.5 * dx; x < 0.7; x += dx)
      sys.walls->push_back(Vec<2>(x, -(k + 0.5) * dx), Vec<2>(0, 1), dx * dx, slip, id++);
  sys.initialise();
  std::vector<double> mean;
  double push_dt = 0, time = 0;
  for (std::size_t n = 0; n < at.size(); ++n) {
    while (sys.time() < at[n]) {
      sys.update_neighbours();
      sys.compute_rates();
      const double dt = sys.choose_time_step().dt;
      if (n == 1) {
        double f = 0, mass = 0;
        for (std::size_t k = 0; k < s.size(); ++k) {
          f += s.m[k] * s.wall_push[k];
          mass += s.m[k];
        }
        push_dt += f / (mass * g) * dt;
        time += dt;
      }
      sys.integrate(dt);
    }
    double mv = 0, m = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      mv += s.m[k] * s.v[k][0];
      m += s.m[k];
    }
    mean.push_back(mv / m);
  }
  push = time > 0 ? push_dt / time : 0.0;
  return mean;
}

} // namespace

TEST_CASE("A soil layer slides on a Coulomb floor at the deceleration tan(delta) g",
          "[sph][soil][walls][coulomb]") {
  // Aluminium bars on a floor with delta = 19.8 deg: the layer slides from v0 = 1 m/s and
  // decelerates at tan(delta) g = 3.53 m/s^2 (stopping at 0.28 s), measured as the mean
  // velocity's drop between 0.05 and 0.15 s (after the start-up transient of the vertical
  // equilibrium), for a sheet one particle thick (its stress ~0, the issue-14 run-out sheet)
  // and a layer four rows thick, at dx = 5 and 2.5 mm.  Measured within 0.8%; the bound is 3%.
  // The dummies' push is the weight within 0.5% for the sheet; the four-row layer sinks
  // towards the floor as it slides (its lowest particles from 0.5 dx to the backstop's 0.25 dx
  // above the surface within 0.1 s), and then the backstop carries 2.5% of its weight.  The floor's
  // tangential force is only the friction: with the dummies' tangential share kept (the particle's
  // own shear stress against the free-slip dummies) the four-row layer decelerated at 1.2
  // tan(delta) g; the stress-based `friction` floor gives 0.67-0.73 tan(delta) g for it, the
  // no-slip floor 0.93-1.07 (it brakes by its stress and the artificial viscosity, not by Coulomb).
  // After it stops the layer sticks (no creep): at 0.4 s its mean speed is below 1 mm/s (measured
  // 0.5 mm/s and less).
  const double decel = std::tan(19.8 * M_PI / 180) * 9.81;
  SoilParameters sp = aluminium_bars();
  for (int rows : {1, 4})
    for (double dx : {0.005, 0.0025}) {
      double push = 0;
      const auto v = slide(sp, WallSlip::coulomb, dx, rows, {0.05, 0.15, 0.4}, push);
      const double measured = (v[0] - v[1]) / 0.1;
      INFO("rows " << rows << " dx " << dx << ": mean v " << v[0] << " " << v[1] << " " << v[2]
                   << ", deceleration " << measured << " against " << decel << ", push/weight "
                   << push);
      CHECK(std::abs(measured - decel) < 0.03 * decel);
      CHECK(push > 0.9); // the dummies' share of the floor's normal force (the rest: eq 20)
      CHECK(std::abs(v[2]) < 1e-3);
    }
  // Without friction (delta = 0) the layer keeps its speed.
  sp.wall_friction_angle = 0;
  double push = 0;
  const auto v = slide(sp, WallSlip::coulomb, 0.005, 4, {0.05, 0.15}, push);
  CHECK(std::abs(v[1] - 1.0) < 0.01);
}
