// A free rigid block in water alone floats at the draught of Archimedes (issue 18, item 5a): the
// caisson's free frame (coupling::FrameMotion, mode = free) with the caisson scene's numerics
// (h = 1.41 dx, the hydrostatic split, the corrected continuity next to the structure, c_f = 30
// m/s).  With the split the water particles' contact forces carry only the excess pressure, and
// the buoyancy is the uplift of the water model's hydrostatic pressure on the outline
// (coupling::pressure_uplift, buoyancy "given"), as in the caisson scene; the excess pressure
// must then be ~0 at equilibrium and the heave must settle about the right draught.
//
// A tank 20 m x 10 m of water (dx = 0.5 m), a rectangular block 3 m wide (the caisson wall's
// section with tip_width = thickness: a flat bottom) released with its bottom 4.0 m below the
// water surface; its mass M per m is such that the equilibrium draught is d = 4.2 m: the
// pressure on the flat bottom balances the weight, p_h(d) B = M g, with p_h the weakly
// compressible hydrostatic pressure of the water model at depth d (1.9% above rho_0 g d at
// c_f = 30 m/s; the vertical faces carry no vertical force).  The block heaves about its
// equilibrium (period ~4.6 s) and the fluid damps it little: the draught is averaged over 10-30
// s (more than 4 periods, so the average of an undamped heave of the initial 0.2 m amplitude is
// within 0.2% of its centre).  Bound: 1% (the issue's).  The draught is measured from the free
// water level outside the block (sph::free_water_level over x in [1, 7] m), which the block's
// displaced volume raises by ~3.5 cm.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "apps/scene_types/water_setup.h"
#include "coupling/coupled_step.h"
#include "coupling/structure.h"
#include "sph/core/lattice.h"
#include "sph/water/water.h"

#include <algorithm>

using namespace caisson;
using namespace caisson::sph;

namespace {

struct Floating {
  double draught = 0; ///< mean draught over [kAverageFrom, kEnd] [m]
  double force = 0;   ///< mean vertical force of the water on the block (contacts + given) [N/m]
  double weight = 0;  ///< M g [N/m]
  double lo = 1e9, hi = -1e9;
  long steps = 0;
};

constexpr double kDx = 0.5, kWidth = 20.0, kDepth = 10.0, kB = 3.0, kXOuter = 11.5;
constexpr double kDraught = 4.2, kStart = 4.0, kEnd = 30.0, kAverageFrom = 10.0;

/// The block released at kStart, with the hydrostatic split (the scene adds the uplift of the
/// hydrostatic pressure, buoyancy "given") or without (the water contacts carry it).
Floating run(bool split) {
  KernelParameters kp;
  kp.smoothing_ratio = 1.41;
  TimeSteppingParameters tp;
  ParticleSystem<2> sys(kDx, kp, tp, Vec<2>(0, -9.81));
  WaterParameters wp;
  wp.sound_speed = 30;
  wp.density_diffusion = DensityDiffusion::antuono;
  wp.hydrostatic_split = split;
  sys.water_model = std::make_unique<WaterModel<2>>(wp, sys.gravity(), kDepth);
  // M from p_h(d) B = M g at the water model's reference level (the surface, density rho_0)
  const double p_d = sys.water_model->hydrostatic_pressure(Vec<2>(0.0, kDepth - kDraught));
  const double mass = p_d * kB / 9.81;
  const double bottom0 = kDepth - kStart;
  std::vector<Vec<2>> points;
  for (const auto& p : lattice_in_box<2>(Vec<2>(0, 0), Vec<2>(kWidth, kDepth), kDx))
    if (!(p[0] > kXOuter - kB && p[0] < kXOuter && p[1] > bottom0))
      points.push_back(p); // the lattice lies d0 = dx/2 off the block's faces
  caisson::app::add_hydrostatic_water(sys, points, kDx);
  caisson::app::add_tank_walls(sys, Vec<2>(0, 0), Vec<2>(kWidth, 1.5 * kDepth), kDx,
                               [](const Vec<2>&) { return WallSlip::no_slip; });
  ContactParameters cp;
  cp.near_structure_density = NearStructureDensity::corrected_continuity;
  sys.contact = std::make_unique<ContactModel<2>>(cp, kDx, sys.kernel().support());

  fem::CaissonWallGeometry g;
  g.x_outer = kXOuter;
  g.thickness = kB;
  g.tip_width = kB;
  g.height = 8.0;
  g.cell_size = 0.5;
  coupling::FrameMotionParameters m;
  m.mode = coupling::FrameMotionParameters::Mode::free;
  m.mass_per_length = mass;
  m.tip_position = {kXOuter, bottom0};
  m.buoyancy = split ? coupling::FrameMotionParameters::Buoyancy::given
                     : coupling::FrameMotionParameters::Buoyancy::contact;
  coupling::RigidStructure block(m, g, 0.5 * kDx);
  sys.set_structure_surface(block.surface());
  sys.initialise();

  Floating f;
  f.weight = mass * 9.81;
  double sum_draught = 0, sum_force = 0, time = 0;
  while (sys.time() < kEnd - 1e-9) {
    const double level = free_water_level(*sys.water, 1.0, 7.0, kDx, 0.0);
    sys.water_model->set_reference_level(level);
    if (split) // the caisson scene's buoyancy: the hydrostatic pressure's uplift on the outline
      block.set_buoyancy(coupling::pressure_uplift(
          block.surface(),
          [&](double x, double y) {
            return std::max(0.0, sys.water_model->hydrostatic_pressure(Vec<2>(x, y)));
          },
          4));
    const auto choice = coupling::coupled_step(sys, block, kEnd);
    if (std::getenv("CAISSON_FLOAT_TRACE") && sys.step_count() % 200 == 0)
      std::printf("t %.3f draught %.4f v %.4f F %.1f dt %.2e level %.3f\n", sys.time(),
                  level - block.reference_point()[1], block.motion().velocity[1],
                  block.contact_resultant().force[1], choice.dt, level);
    if (sys.time() > kAverageFrom) {
      const double d = level - block.reference_point()[1];
      sum_draught += d * choice.dt;
      sum_force +=
          (block.contact_resultant().force[1] + block.frame().buoyancy_force()) * choice.dt;
      time += choice.dt;
      f.lo = std::min(f.lo, d);
      f.hi = std::max(f.hi, d);
    }
  }
  f.draught = sum_draught / time;
  f.force = sum_force / time;
  f.steps = sys.step_count();
  std::printf("floating block (hydrostatic split %s): mean draught %.4f m (Archimedes %.4f m, "
              "error %.3f%%), range %.3f-%.3f m; mean water force %.1f N/m against M g = %.1f N/m "
              "(%.3f%%); %ld steps\n",
              split ? "on, buoyancy given" : "off, buoyancy in the contacts", f.draught, kDraught,
              100 * (f.draught / kDraught - 1), f.lo, f.hi, f.force, f.weight,
              100 * (f.force / f.weight - 1), f.steps);
  return f;
}

} // namespace

TEST_CASE("free block in water: the draught of Archimedes within 1% (hydrostatic split)",
          "[coupling][structure][floating]") {
  const Floating f = run(true);
  CHECK(std::abs(f.draught / kDraught - 1) < 0.01);
  CHECK(std::abs(f.force / f.weight - 1) < 0.01);
}

// Without the split the water contacts carry the whole pressure (buoyancy "contact"): the
// weight is balanced by them (the mean over 10-30 s within 1%, measured -0.001%), but at a draught
// 8.4% (0.35 m, 0.7 dx) deeper than Archimedes' (measured 2026-12-18: 4.553 m): the contact's
// share of the bottom pressure is short by the truncated support next to the wall.  This is a
// known limit of the contact-carried buoyancy (docs/caisson.md, "Self-weight sinking"), the
// reason the caisson scene adds the hydrostatic uplift itself; the bound 10% is a regression
// bound on the measured 8.4%.
TEST_CASE("free block in water: the draught without the split (contact-carried buoyancy)",
          "[coupling][structure][floating]") {
  const Floating f = run(false);
  CHECK(std::abs(f.force / f.weight - 1) < 0.01);
  CHECK(std::abs(f.draught / kDraught - 1) < 0.10);
}

TEST_CASE("pressure uplift: a linear pressure on the caisson outline is Archimedes' force",
          "[coupling][structure]") {
  // The paper's wall (45-degree bevel, sharp tip) in water to 10 m above its tip: the uplift of
  // p = rho g (L - y) on the open outline is rho g times the section's area below L (the
  // vertical faces carry none); the midpoint rule is exact for a linear pressure.
  fem::CaissonWallGeometry g;
  g.height = 24;
  coupling::FrameMotionParameters m;
  m.tip_position = {g.x_outer, 5.0};
  m.mode = coupling::FrameMotionParameters::Mode::free;
  m.buoyancy = coupling::FrameMotionParameters::Buoyancy::given;
  coupling::RigidStructure wall(m, g, 0.3);
  const double level = 15.0, rho_g = 1000 * 9.81;
  const auto p = [&](double, double y) { return std::max(0.0, rho_g * (level - y)); };
  const double expected = rho_g * coupling::caisson_wall_area_below(g, level - 5.0);
  CHECK(coupling::pressure_uplift(wall.surface(), p, 1) == Approx(expected).epsilon(1e-3));
  CHECK(coupling::pressure_uplift(wall.surface(), p, 4) == Approx(expected).epsilon(1e-12));
  CHECK_THROWS_AS(coupling::pressure_uplift(wall.surface(), p, 0), std::invalid_argument);
  // buoyancy "given": the frame accelerates under the set buoyancy and its weight
  wall.set_buoyancy(0.5 * m.mass_per_length * m.gravity);
  CHECK(wall.frame().buoyancy_force() == Approx(0.5 * m.mass_per_length * m.gravity));
  wall.set_contact_forces({});
  wall.advance(0.0, 0.1);
  CHECK(wall.motion().velocity[1] == Approx(-0.5 * m.gravity * 0.1).epsilon(1e-12));
  CHECK_THROWS_AS(wall.set_buoyancy(NAN), std::invalid_argument);
}
