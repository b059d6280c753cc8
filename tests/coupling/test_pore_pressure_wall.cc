// An excess pore pressure next to a stationary structure wall dissipates as Darcy's law says
// (issue 13, item 3): the near-structure density treatment must not drain it faster.
//
// Saturated soil, no gravity, a thin rigid wall (a RigidPolygon at rest) standing in the block;
// at t = 0 a Gaussian bump of excess pore pressure, e0 = A exp(-r^2 / (2 s^2)), centred on the
// wall's face.  The wall is a no-flux plane through the bump's centre, so by the image method the
// bump diffuses as a free one: e(r, t) = A s^2 / S^2 exp(-r^2 / (2 S^2)), S^2 = s^2 + 2 c_v t,
// with the consolidation coefficient of the skeleton's constrained modulus M and the pore water's
// bulk modulus K_f (validation.md section 2): c_v = k / (gamma_w (1/M + n/K_f)).  (Biot's
// equations for a source in an unbounded medium decouple with exactly this c_v; the skeleton here
// is 30 times stiffer than the water, so the first, undrained response keeps ~97% of A.)
// Measured: the mean EPWP over the half disc of radius R = 1 m on the soil side of the face,
// against the same mean of the series (c_f = 30 m/s, k = 1e-2 m/s, dx = 0.5 m, h = 1.41 dx).
// Later than ~0.6 s the pore water of this unconfined, weightless block develops a
// particle-scale oscillation (with any near-structure treatment, and without the wall): the
// test stops at 0.4 s.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "coupling/coupled_step.h"
#include "coupling/rigid_polygon.h"
#include "sph/core/lattice.h"

using namespace caisson;
using namespace caisson::sph;

namespace {

constexpr double kDx = 0.5, kSide = 20.0, kBump = 1.5, kAmplitude = 1e4, kRadius = 1.0;
constexpr double kFace = 9.5;     // the wall's left face; the wall is [9.5, 10.5] x [5, 15]
constexpr double kCentreY = 10.0; // the bump's centre (kFace, kCentreY)
constexpr double kK = 1e-2;       // hydraulic conductivity [m/s]

struct Setup {
  std::unique_ptr<ParticleSystem<2>> sys;
  std::unique_ptr<coupling::RigidPolygon> wall;
  double cv = 0;
};

Setup make(NearStructureDensity near, double wall_x = kFace) {
  Setup b;
  KernelParameters kp;
  kp.smoothing_ratio = 1.41;
  TimeSteppingParameters tp;
  b.sys = std::make_unique<ParticleSystem<2>>(kDx, kp, tp, Vec<2>(0, 0));
  auto& s = *b.sys;
  SoilParameters sp;
  sp.porosity = 0.42;
  sp.grain_density = 2700;
  sp.constitutive.youngs_modulus = 45e6;
  sp.constitutive.poisson_ratio = 0.3;
  sp.constitutive.cohesion = 1e8; // elastic, as the theory
  WaterParameters wp;
  wp.sound_speed = 30;
  wp.density_diffusion = DensityDiffusion::antuono;
  MixtureParameters mp;
  mp.hydraulic_conductivity = kK;
  mp.solver_tolerance = 1e-8;
  ContactParameters cp;
  cp.near_structure_density = near;
  s.soil_model = std::make_unique<SoilModel<2>>(sp, s.gravity(), kDx);
  s.water_model = std::make_unique<WaterModel<2>>(wp, s.gravity(), kSide);
  s.mixture = std::make_unique<MixtureModel<2>>(mp, sp.grain_density, wp.reference_density, 9.81);
  s.soil = std::make_unique<SoilPhase<2>>();
  s.water = std::make_unique<WaterPhase<2>>();
  std::int64_t id = 0;
  for (const auto& p : lattice_in_box<2>(Vec<2>(0, 0), Vec<2>(kSide, kSide), kDx)) {
    if (p[0] > wall_x && p[0] < wall_x + 1.0 && p[1] > 5.0 && p[1] < 15.0)
      continue; // the wall
    s.soil->push_back(p, sp.dry_density() * kDx * kDx, sp.dry_density(), id);
    s.water->push_back(p, sp.porosity * 1000 * kDx * kDx, sp.porosity * 1000, id++);
  }
  s.contact = std::make_unique<ContactModel<2>>(cp, kDx, s.kernel().support());
  b.wall = std::make_unique<coupling::RigidPolygon>(
      std::vector<double>{wall_x, 5.0, wall_x + 1.0, 5.0, wall_x + 1.0, 15.0, wall_x, 15.0},
      kDx / 2, [](double) {
        return std::array<double, 2>{0.0, 0.0};
      });
  s.set_structure_surface(b.wall->surface());
  // the bump: each water particle's intrinsic density from e0 through the equation of state,
  // its apparent density and mass with its interpolated porosity
  auto& w = *s.water;
  w.resize_fields(true);
  s.soil->resize_fields(true);
  s.update_neighbours();
  s.update_porosity();
  for (std::size_t a = 0; a < w.size(); ++a) {
    const double dx = w.x[a][0] - kFace, dy = w.x[a][1] - kCentreY;
    const double e0 = kAmplitude * std::exp(-(dx * dx + dy * dy) / (2 * kBump * kBump));
    const double rho = w.n[a] * s.water_model->eos().density(e0);
    w.rho[a] = w.rho_half[a] = rho;
    w.m[a] = rho * kDx * kDx;
  }
  s.initialise();
  const double m_v = 1.0 / s.soil_model->constitutive().constrained_modulus();
  const double k_f = wp.reference_density * wp.sound_speed * wp.sound_speed; // tangent at rho0
  b.cv = kK / (1000 * 9.81 * (m_v + sp.porosity / k_f));
  return b;
}

/// Mean EPWP of the water particles within kRadius of the bump's centre on the soil side.
double mean_near_face(const ParticleSystem<2>& s) {
  double sum = 0;
  int n = 0;
  for (std::size_t a = 0; a < s.water->size(); ++a) {
    const double dx = s.water->x[a][0] - kFace, dy = s.water->x[a][1] - kCentreY;
    if (dx < 0 && dx * dx + dy * dy < kRadius * kRadius) {
      sum += s.water->epwp[a];
      ++n;
    }
  }
  return n ? sum / n : NAN;
}

/// The same mean of the diffusion solution, up to its amplitude: the Gaussian of variance S^2
/// averaged over the disc of radius R, 2 S^2 / R^2 (1 - exp(-R^2 / (2 S^2))) / S^2 * s^2.
double series_mean(double t, double cv) {
  const double s2 = kBump * kBump + 2 * cv * t;
  return kBump * kBump / s2 * 2 * s2 / (kRadius * kRadius) *
         (1 - std::exp(-kRadius * kRadius / (2 * s2)));
}

/// Runs to each time of `times` and returns the mean EPWP near the face there [Pa].
std::vector<double> run_to(Setup& b, const std::vector<double>& times) {
  auto& s = *b.sys;
  std::vector<double> out;
  for (double t : times) {
    while (s.time() < t - 1e-12)
      coupling::coupled_step(s, *b.wall, t);
    s.refresh_output_fields();
    out.push_back(mean_near_face(s));
  }
  return out;
}

} // namespace

TEST_CASE("An excess pore pressure next to a stationary wall dissipates at Darcy's rate",
          "[coupling][contact][mixture]") {
  // c_v = 2.1 m^2/s: S^2 doubles from s^2 in 0.53 s.  Measured e / (A series): 0.93, 0.88, 0.93
  // at 0.1, 0.25, 0.4 s with the corrected continuity (the plain continuity sum, `none`: 0.98,
  // 0.95, 0.99); eq 23 (`shepard`): 0.56 after 0.004 s (two steps), 0.34 at 0.1 s.
  const std::vector<double> times = {0.1, 0.25, 0.4};
  auto corrected = make(NearStructureDensity::corrected_continuity);
  const double cv = corrected.cv;
  const auto e = run_to(corrected, times);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double theory = kAmplitude * series_mean(times[k], cv);
    INFO("t = " << times[k] << " s: e = " << e[k] << " Pa, Darcy " << theory << " Pa");
    // 15%: the bump is 3 particle spacings wide and the kernel 2.8 spacings (the resolution's
    // smoothing of the initial bump and of its spread); the undrained response keeps ~97%
    CHECK(e[k] == Approx(theory).epsilon(0.15));
  }
  // The paper's eq 23 every step: the Shepard average over the wall's one-sided support is a
  // diffusion of the pore pressure of order h^2/dt next to the wall (~100 m^2/s here, against
  // c_v = 2.1 m^2/s): it halves the bump in two steps.
  auto shepard = make(NearStructureDensity::shepard);
  const double q = run_to(shepard, {times[0]})[0];
  const double theory = kAmplitude * series_mean(times[0], cv);
  INFO("eq 23: e = " << q << " Pa at " << times[0] << " s, Darcy " << theory << " Pa");
  CHECK(q < 0.5 * theory);
}
