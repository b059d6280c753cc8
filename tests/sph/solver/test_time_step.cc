// The time-step choice (sph/solver/time_step.h) and the leapfrog integrator.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "common/error.h"
#include "sph/core/lattice.h"
#include "sph/solver/system.h"

using namespace caisson;
using namespace caisson::sph;

namespace {
std::string name_of(const TimeStepLimit& l) {
  return l.phase + " particle " + std::to_string(l.particle);
}
} // namespace

TEST_CASE("The automatic step is the smallest limit, capped by max_dt", "[sph][time]") {
  TimeSteppingParameters tp;
  tp.max_dt = 1e-3;
  auto c = choose_time_step(tp, {{"acoustic", 2e-4, "water", 1}, {"viscous", 5e-4, "water", -1}},
                            name_of);
  CHECK(c.dt == 2e-4);
  CHECK(c.criterion == "acoustic");
  CHECK(c.limiting().particle == 1);
  CHECK(c.limits.size() == 2);
  // every limit above max_dt: max_dt sets the step
  c = choose_time_step(tp, {{"acoustic", 2e-3, "water", 1}}, name_of);
  CHECK(c.dt == 1e-3);
  CHECK(c.criterion == "max_dt");
  CHECK(c.limiting().criterion == "none");
  // no limits at all (no particles)
  CHECK(choose_time_step(tp, {}, name_of).dt == 1e-3);
}

TEST_CASE("A fixed step is taken when it is stable and refused when it is not", "[sph][time]") {
  TimeSteppingParameters tp;
  tp.fixed_dt = 1e-4;
  const auto c = choose_time_step(tp, {{"acoustic", 2e-4, "water", 3}}, name_of);
  CHECK(c.dt == 1e-4);
  CHECK(c.criterion == "fixed");
  tp.fixed_dt = 3e-4;
  CHECK_THROWS_AS(choose_time_step(tp, {{"acoustic", 2e-4, "water", 3}}, name_of),
                  InstabilityError);
  CHECK_THROWS_WITH(choose_time_step(tp, {{"acoustic", 2e-4, "water", 3}}, name_of),
                    "The fixed time step Time/fixed_dt = 0.0003 s exceeds the stable limit "
                    "0.0002 s of the 'acoustic' criterion (set by water particle 3).");
}

TEST_CASE("A limit that is not positive and finite stops the run", "[sph][time]") {
  TimeSteppingParameters tp;
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL})
    CHECK_THROWS_WITH(choose_time_step(tp, {{"force", bad, "soil", 4}}, name_of),
                      Catch::StartsWith("Unstable: the 'force' time-step limit is") &&
                          Catch::EndsWith("at soil particle 4."));
}

TEST_CASE("The last step is shortened to end at the end time", "[sph][time]") {
  TimeStepChoice c;
  c.dt = 0.3;
  clamp_to_end_time(c, 0.8, 1.0);
  CHECK(c.dt == 1.0 - 0.8);
  c.dt = 0.1;
  clamp_to_end_time(c, 0.5, 1.0); // the end is further away: unchanged
  CHECK(c.dt == 0.1);
  c.dt = 0.1;
  clamp_to_end_time(c, 1.0, 1.0); // at (or past) the end: unchanged, never zero
  CHECK(c.dt == 0.1);
  clamp_to_end_time(c, 1.5, 1.0);
  CHECK(c.dt == 0.1);
}

TEST_CASE("The acoustic limit of water at rest is C_a h / c0", "[sph][time]") {
  const double dx = 0.01;
  KernelParameters kp;
  TimeSteppingParameters tp;
  ParticleSystem<2> sys(dx, kp, tp, Vec<2>(0, 0));
  WaterParameters wp;
  wp.sound_speed = 20;
  wp.dynamic_viscosity = 0;
  sys.water_model = std::make_unique<WaterModel<2>>(wp, sys.gravity(), 0.1);
  sys.water = std::make_unique<WaterPhase<2>>();
  std::int64_t id = 0;
  for (const auto& p : lattice_in_box<2>(Vec<2>(0, 0), Vec<2>(0.1, 0.1), dx))
    sys.water->push_back(p, 1000 * dx * dx, 1000, id++);
  sys.initialise();
  const auto c = sys.choose_time_step();
  CHECK(c.criterion == "acoustic");
  CHECK(c.dt == Approx(tp.acoustic_factor * kp.smoothing_ratio * dx / 20.0).epsilon(1e-12));
}

TEST_CASE("Leapfrog: kick then drift is the update, second order in dt", "[sph][time]") {
  // A harmonic oscillator x'' = -x from x = 1, v = 0, to t = 1 with N steps.
  const auto run = [](int steps) {
    ParticleArrays<2> p;
    p.push_back(Vec<2>(1, 0), 1.0, 1000.0, 0);
    const double dt = 1.0 / steps;
    double dt_prev = 0;
    for (int s = 0; s < steps; ++s) {
      p.a[0] = -p.x[0];
      p.drho[0] = -p.x[0][0]; // a density rate, integrated the same way
      leapfrog_update(p, dt_prev, dt);
      dt_prev = dt;
    }
    return p;
  };
  const auto coarse = run(50), fine = run(100);
  const double e_coarse = std::abs(coarse.x[0][0] - std::cos(1.0));
  const double e_fine = std::abs(fine.x[0][0] - std::cos(1.0));
  CHECK(e_fine < 1e-4);
  CHECK(e_coarse / e_fine == Approx(4.0).epsilon(0.05));
  // kick + drift = update, bit for bit
  ParticleArrays<2> a, b;
  for (auto* p : {&a, &b}) {
    p->push_back(Vec<2>(0.3, -0.2), 1.0, 1000.0, 0);
    p->v_half[0] = Vec<2>(0.5, 0.25);
    p->a[0] = Vec<2>(-1.5, 2.0);
    p->drho[0] = 3.0;
  }
  leapfrog_update(a, 1e-3, 2e-3);
  leapfrog_kick(b, 1e-3, 2e-3);
  leapfrog_drift(b, 2e-3);
  CHECK(a.x[0] == b.x[0]);
  CHECK(a.v[0] == b.v[0]);
  CHECK(a.v_half[0] == b.v_half[0]);
  CHECK(a.rho[0] == b.rho[0]);
  // the kick uses the mean of the two steps, the drift the new one
  CHECK(b.v_half[0][0] == Approx(0.5 - 1.5 * 1.5e-3));
  CHECK(b.x[0][0] == Approx(0.3 + 2e-3 * b.v_half[0][0]));
  CHECK(b.v[0][0] == Approx(b.v_half[0][0] - 1.5 * 1e-3)); // predicted at the integer level
  CHECK(b.rho_half[0] == Approx(1000.0 + 3.0 * 1.5e-3));
}

TEST_CASE("A smallest step above the largest is refused by name", "[sph][time]") {
  TimeSteppingParameters p;
  p.min_dt = 1.0;
  p.max_dt = 0.1;
  CHECK_THROWS_WITH(p.check("Time"), "Parameter 'Time/min_dt' = 1 is out of the allowed range "
                                     "(0, 0.1] [s] (at most Time/max_dt = 0.1 s, the largest "
                                     "step).");
  p.min_dt = 0.1; // equal is allowed
  CHECK_NOTHROW(p.check("Time"));
  p.max_dt = -1;
  CHECK_THROWS_WITH(p.check("Time"), Catch::Contains("Parameter 'Time/max_dt' = -1"));
}
