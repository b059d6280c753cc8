// Water: equation of state, conservation of the pair loops, independence of the thread count,
// the time-step criteria and the leapfrog integrator.
#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "sph/core/lattice.h"
#include "sph/solver/system.h"

using namespace caisson;
using namespace caisson::sph;

TEST_CASE("Tait equation of state", "[sph][water][eos]") {
  const TaitEquationOfState eos(1000.0, 30.0, 7.0);
  CHECK(eos.b() == Approx(1000.0 * 900.0 / 7.0));
  CHECK(eos.pressure(1000.0) == 0.0);
  for (double p : {-5e4, 0.0, 1e3, 1.06e6}) // 1.06 MPa: hydrostatic at 108 m
    CHECK(eos.pressure(eos.density(p)) == Approx(p).margin(1e-6));
  // c^2 = dp/drho (central difference, error O(e^2) << 1e-7)
  for (double rho : {990.0, 1000.0, 1370.0}) {
    const double e = 1e-4;
    const double dpdrho = (eos.pressure(rho + e) - eos.pressure(rho - e)) / (2 * e);
    CHECK(eos.sound_speed(rho) * eos.sound_speed(rho) == Approx(dpdrho).epsilon(1e-7));
  }
  // a gamma other than 7 takes the general power
  const TaitEquationOfState eos5(1000.0, 30.0, 5.0);
  CHECK(eos5.pressure(1010.0) == Approx(1000.0 * 900.0 / 5.0 * (std::pow(1.01, 5) - 1)));
}

TEST_CASE("Weakly compressible hydrostatic state satisfies dp/dz = -rho g", "[sph][water]") {
  WaterParameters wp;
  wp.sound_speed = 30.0;
  const WaterModel<2> model(wp, Vec<2>(0, -9.81), 108.0);
  for (double y : {0.0, 50.0, 100.0}) {
    const double e = 1e-3;
    const double dpdy = (model.hydrostatic_pressure(Vec<2>(0, y + e)) -
                         model.hydrostatic_pressure(Vec<2>(0, y - e))) /
                        (2 * e);
    CHECK(dpdy == Approx(-model.hydrostatic_density(Vec<2>(0, y)) * 9.81).epsilon(1e-7));
    CHECK(model.eos().pressure(model.hydrostatic_density(Vec<2>(0, y))) ==
          Approx(model.hydrostatic_pressure(Vec<2>(0, y))).epsilon(1e-12));
  }
  // At 108 m with c_f = 30 m/s: rho/rho0 = 1.416 (validation.md notes 1.37 for the linear
  // pressure rho0 g d; the exact compressible column is denser).
  CHECK(model.hydrostatic_density(Vec<2>(0, 0)) / 1000.0 == Approx(1.416).epsilon(1e-3));
  CHECK(model.hydrostatic_pressure(Vec<2>(0, 200.0)) == 0.0);
}

namespace {

/// A random cloud of water particles (no walls), at random velocities and densities.
std::unique_ptr<ParticleSystem<2>> random_water(const WaterParameters& wp, unsigned seed,
                                                double gravity = 0.0) {
  const double dx = 0.01;
  KernelParameters kp;
  TimeSteppingParameters tp;
  auto sys = std::make_unique<ParticleSystem<2>>(dx, kp, tp, Vec<2>(0, -gravity));
  sys->water_model = std::make_unique<WaterModel<2>>(wp, sys->gravity(), 0.2);
  sys->water = std::make_unique<WaterPhase<2>>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3 * dx, 0.3 * dx), dv(-0.5, 0.5),
      drho(990, 1010);
  std::int64_t id = 0;
  for (const auto& p : lattice_in_box<2>(Vec<2>(0, 0), Vec<2>(0.3, 0.2), dx)) {
    const double rho = drho(rng);
    sys->water->push_back(p + Vec<2>(jitter(rng), jitter(rng)), rho * dx * dx, rho, id++);
    sys->water->v.back() = sys->water->v_half.back() = Vec<2>(dv(rng), dv(rng));
  }
  sys->initialise();
  return sys;
}

} // namespace

TEST_CASE("Water pair forces sum to zero (momentum conservation)", "[sph][water][conservation]") {
  for (bool kgc : {false, true}) {
    WaterParameters wp;
    wp.artificial_viscosity = 0.1;
    wp.dynamic_viscosity = 0.1; // large, so the laminar term matters in the sum
    wp.gradient_correction = kgc;
    auto sys = random_water(wp, 7);
    const auto& w = *sys->water;
    Vec<2> total = Vec<2>::Zero();
    double scale = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      total += w.m[i] * w.a[i];
      scale += w.m[i] * w.a[i].norm();
    }
    INFO("gradient correction " << kgc);
    // Each pair contributes +F and -F: round-off only (1e-13 of the sum of magnitudes).
    CHECK(total.norm() < 1e-13 * scale);
    // The density rates conserve mass in the sense sum_a (m_a/rho_a) drho_a = 0 only for the
    // diffusion term; the continuity term does not conserve that sum, so it is not tested.
  }
}

TEST_CASE("Rates do not depend on the thread count", "[sph][water][threads]") {
  WaterParameters wp;
  wp.gradient_correction = true;
  const int max_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = random_water(wp, 3, 9.81);
  for (int s = 0; s < 5; ++s) {
    one->update_neighbours();
    one->compute_rates();
    one->integrate(one->choose_time_step().dt);
  }
  omp_set_num_threads(std::max(2, max_threads));
  auto two = random_water(wp, 3, 9.81);
  for (int s = 0; s < 5; ++s) {
    two->update_neighbours();
    two->compute_rates();
    two->integrate(two->choose_time_step().dt);
  }
  omp_set_num_threads(max_threads);
  // The pair loops gather in a fixed order per particle: results are bit-identical.
  REQUIRE(one->water->size() == two->water->size());
  for (std::size_t i = 0; i < one->water->size(); ++i) {
    REQUIRE(one->water->x[i] == two->water->x[i]);
    REQUIRE(one->water->rho[i] == two->water->rho[i]);
  }
}

TEST_CASE("A fixed time step above the acoustic limit is refused", "[sph][time]") {
  WaterParameters wp;
  wp.sound_speed = 30;
  const double dx = 0.01;
  KernelParameters kp;
  TimeSteppingParameters tp;
  tp.fixed_dt = 1e-3; // limit: 0.25 * 1.3 dx / 30 = 1.1e-4 s
  ParticleSystem<2> sys(dx, kp, tp, Vec<2>(0, -9.81));
  sys.water_model = std::make_unique<WaterModel<2>>(wp, sys.gravity(), 0.1);
  sys.water = std::make_unique<WaterPhase<2>>();
  std::int64_t id = 0;
  for (const auto& p : lattice_in_box<2>(Vec<2>(0, 0), Vec<2>(0.1, 0.1), dx))
    sys.water->push_back(p, 1000 * dx * dx, 1000, id++);
  CHECK_THROWS_AS(sys.initialise(), InputError);
  try {
    sys.initialise();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    CHECK_THAT(msg, Catch::Contains("Time/fixed_dt = 0.001 s exceeds the stable limit"));
    CHECK_THAT(msg, Catch::Contains("'acoustic' criterion"));
    CHECK_THAT(msg, Catch::Contains("water particle"));
  }
}

TEST_CASE("Time-step choice takes the smallest limit and names it", "[sph][time]") {
  TimeSteppingParameters tp;
  const auto describe = [](const TimeStepLimit&) { return std::string("p"); };
  auto c =
      choose_time_step(tp, {{"acoustic", 2e-4, "water", 1}, {"force", 1e-4, "water", 2}}, describe);
  CHECK(c.dt == 1e-4);
  CHECK(c.criterion == "force");
  tp.min_dt = 1e-3;
  CHECK_THROWS_WITH(choose_time_step(tp, {{"acoustic", 2e-4, "water", 1}}, describe),
                    Catch::Contains("limited by the 'acoustic' criterion at p"));
}

TEST_CASE("Leapfrog integrates free fall exactly", "[sph][time]") {
  // Constant acceleration: the leapfrog is exact for positions at integer levels.
  ParticleArrays<2> p;
  p.push_back(Vec<2>(0, 0), 1.0, 1000.0, 0);
  p.v[0] = p.v_half[0] = Vec<2>(1.0, 0.0);
  const Vec<2> g(0, -9.81);
  double t = 0, dt_prev = 0;
  for (int s = 0; s < 100; ++s) {
    p.a[0] = g;
    const double dt = 1e-3 * (1 + 0.5 * std::sin(s)); // variable step
    leapfrog_update(p, dt_prev, dt);
    t += dt;
    dt_prev = dt;
  }
  CHECK(p.x[0][0] == Approx(t).epsilon(1e-12));
  CHECK(p.x[0][1] == Approx(-0.5 * 9.81 * t * t).epsilon(1e-10));
  CHECK(p.v[0][1] == Approx(-9.81 * t).epsilon(1e-10));
}

TEST_CASE("The free water level is the water's area per unit width of the band",
          "[sph][water][level]") {
  // A pool 10 m wide on y = 0 at dx = 0.5: 20 columns of 14 rows, so the level is 7 m; a
  // pore-water particle counts with its apparent volume m / rho (here n = 0.4 of its cell).
  const double dx = 0.5;
  WaterPhase<2> w;
  std::int64_t id = 0;
  for (const auto& p : lattice_in_box<2>(Vec<2>(0, 0), Vec<2>(10, 7), dx))
    w.push_back(p, 1000 * dx * dx, 1000, id++);
  CHECK(free_water_level(w, 2.0, 8.0, 0.0, 0.0) == Approx(7.0).epsilon(1e-12));
  CHECK(free_water_level(w, 2.0, 8.0, 2 * dx, 0.0) == Approx(7.0).epsilon(1e-12));
  // pores: the apparent volume is the cell's, whatever the porosity (the level of the mixture)
  WaterPhase<2> pores = w;
  for (std::size_t a = 0; a < pores.size(); ++a) {
    pores.m[a] *= 0.4;
    pores.rho[a] *= 0.4;
  }
  CHECK(free_water_level(pores, 2.0, 8.0, dx, 0.0) == Approx(7.0).epsilon(1e-12));
  // one more particle on the surface inside the band raises the level by dx^2 / width
  WaterPhase<2> more = w;
  more.push_back(Vec<2>(5.25, 7.25), 1000 * dx * dx, 1000, id++);
  CHECK(free_water_level(more, 2.0, 8.0, 0.0, 0.0) == Approx(7.0 + dx * dx / 6.0).epsilon(1e-12));
  // a particle moving out through the band's end changes the level continuously (taper)
  double previous = NAN, largest_jump = 0;
  for (double x = 7.0; x < 10.0; x += 0.01) {
    more.x.back()[0] = x;
    const double level = free_water_level(more, 2.0, 8.0, 2 * dx, 0.0);
    if (!std::isnan(previous))
      largest_jump = std::max(largest_jump, std::abs(level - previous));
    previous = level;
  }
  CHECK(largest_jump < 0.01 * dx * dx / 6.0 * 10); // steps of 0.01 m over a 1 m taper
  CHECK(previous == Approx(7.0).epsilon(1e-12));   // beyond the taper: not counted
  CHECK_THROWS(free_water_level(w, 8.0, 2.0, 0.0, 0.0));
}

TEST_CASE("The bulk viscosity conserves momentum and only dissipates", "[sph][water][viscosity]") {
  // Water/bulk_viscosity adds q_a = -alpha_b rho c h (div v)_a to the pair sum's pressure.  Its
  // share of the accelerations, a_q = a(alpha_b) - a(0), conserves momentum (pair sum) and its
  // power sum_a m_a v_a . a_q = -sum_a V_a alpha_b rho_a c_a h (div v)_a^2 is negative (the
  // divergence is the continuity sum, so the identity is exact up to round-off).
  WaterParameters wp;
  wp.artificial_viscosity = 0.0;
  wp.dynamic_viscosity = 0.0;
  wp.density_diffusion = DensityDiffusion::none;
  auto plain = random_water(wp, 11);
  wp.bulk_viscosity = 0.5;
  auto damped = random_water(wp, 11);
  const auto& w0 = *plain->water;
  const auto& w1 = *damped->water;
  REQUIRE(w0.size() == w1.size());
  Vec<2> momentum = Vec<2>::Zero();
  double scale = 0.0, power = 0.0, expected = 0.0;
  const double h = 1.3 * 0.01; // KernelParameters' default smoothing ratio, dx = 0.01
  for (std::size_t a = 0; a < w0.size(); ++a) {
    const Vec<2> aq = w1.a[a] - w0.a[a];
    momentum += w1.m[a] * aq;
    scale += w1.m[a] * aq.norm();
    power += w1.m[a] * w1.v[a].dot(aq);
    const double div = -w1.drho[a] / w1.rho[a]; // no density diffusion: the continuity sum
    expected -= w1.m[a] / w1.rho[a] * 0.5 * w1.rho[a] * w1.c[a] * h * div * div;
  }
  REQUIRE(scale > 0);
  CHECK(momentum.norm() < 1e-12 * scale);
  CHECK(power < 0);
  CHECK(power == Approx(expected).epsilon(1e-9));
}
