// Unit tests of the Drucker–Prager soil model (sph/soil/drucker_prager.h).
//
// Tolerances: the model is a closed-form return, so most checks are at round-off level.  A
// relative tolerance of 1e-12 allows ~1e4 ulps; the exact results are within a few ulps per step
// and the tests run at most ~1e5 steps, whose round-off adds up like a random walk (~sqrt(n) ulps).
// Where a discretisation error is expected (step-size effects) the tolerance is derived in place.

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/parameters.h"
#include "sph/soil/drucker_prager.h"

using caisson::InputError;
using caisson::MapParameterReader;
using caisson::ParameterVisitor;
using caisson::Range;
using caisson::Section;
using caisson::sph::DruckerPrager;
using caisson::sph::DruckerPragerParameters;
using caisson::sph::Tensor3;
using Matching = DruckerPragerParameters::Matching;

namespace {

constexpr double pi = 3.14159265358979323846;

double i1_of(const Tensor3& s) {
  return s.trace();
}

Tensor3 dev(const Tensor3& s) {
  Tensor3 d = s;
  d.diagonal().array() -= s.trace() / 3.0;
  return d;
}

double j2_of(const Tensor3& s) {
  return 0.5 * dev(s).squaredNorm();
}
double j3_of(const Tensor3& s) {
  return dev(s).determinant();
}

/// A general symmetric 3D tensor with all six components non-zero.
Tensor3 sym(double xx, double yy, double zz, double xy, double xz, double yz) {
  Tensor3 t;
  t << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return t;
}

/// Strain and spin increments of a velocity gradient L times dt.
void split(const Tensor3& l_dt, Tensor3& d_eps, Tensor3& d_w) {
  d_eps = 0.5 * (l_dt + l_dt.transpose());
  d_w = 0.5 * (l_dt - l_dt.transpose());
}

DruckerPragerParameters params(double phi, double psi, double c, double e = 45e6, double nu = 0.3) {
  DruckerPragerParameters p;
  p.friction_angle = phi;
  p.dilatancy_angle = psi;
  p.cohesion = c;
  p.youngs_modulus = e;
  p.poisson_ratio = nu;
  return p;
}

/// f scaled by the size of the terms it is made of (so "on the surface" is a relative test);
/// f itself where all of them are zero (the apex of a cohesionless soil).
double relative_yield(const DruckerPrager& m, const Tensor3& s) {
  const double scale = std::sqrt(j2_of(s)) + m.alpha_phi() * std::abs(i1_of(s)) + m.k_c();
  return scale > 0.0 ? m.yield_function(s) / scale : m.yield_function(s);
}

/// The plastic strain increment of a step without spin, C^-1 (sigma_trial - sigma_end), from
/// the elastic constants alone (independent of the model's return).
Tensor3 plastic_strain(const DruckerPrager& m, const Tensor3& before, const Tensor3& d_eps,
                       const Tensor3& after) {
  const double k = m.bulk_modulus(), g = m.shear_modulus();
  const Tensor3 trial = before + 2.0 * g * dev(d_eps) + k * d_eps.trace() * Tensor3::Identity();
  const Tensor3 d_sigma_p = trial - after;
  return dev(d_sigma_p) / (2.0 * g) + d_sigma_p.trace() / (9.0 * k) * Tensor3::Identity();
}

} // namespace

// ---- constants ---------------------------------------------------------------------------------

TEST_CASE("DruckerPrager constants from the Mohr-Coulomb matchings", "[soil][constitutive]") {
  SECTION("plane strain, validation.md section 4: alpha_phi = 0.1108 at phi = 19.8") {
    const DruckerPrager m(params(19.8, 0.0, 0.0));
    // validation.md quotes four digits; half a unit of the last digit.
    CHECK(m.alpha_phi() == Approx(0.1108).margin(5e-5));
    CHECK(m.alpha_psi() == 0.0);
    CHECK(m.k_c() == 0.0);
    CHECK(m.apex_I1() == 0.0);
  }
  SECTION("plane strain k_c = 3c / sqrt(9 + 12 tan^2 phi)") {
    const double phi = 30.0, c = 10e3;
    const DruckerPrager m(params(phi, 10.0, c));
    const double t = std::tan(phi * pi / 180.0);
    // tan(30 deg)^2 = 1/3: 9 + 12/3 = 13, alpha = (1/sqrt(3)) / sqrt(13), k_c = 3c / sqrt(13).
    CHECK(t * t == Approx(1.0 / 3.0).epsilon(1e-14));
    CHECK(m.alpha_phi() == Approx(1.0 / std::sqrt(3.0 * 13.0)).epsilon(1e-14));
    CHECK(m.k_c() == Approx(3.0 * c / std::sqrt(13.0)).epsilon(1e-14));
    const double tp = std::tan(10.0 * pi / 180.0);
    CHECK(m.alpha_psi() == Approx(tp / std::sqrt(9.0 + 12.0 * tp * tp)).epsilon(1e-14));
    CHECK(m.apex_I1() == Approx(m.k_c() / m.alpha_phi()).epsilon(1e-14));
  }
  SECTION("phi = 0 (cohesive, Tresca-like): alpha_phi = 0, k_c = c, no apex") {
    const DruckerPrager m(params(0.0, 0.0, 20e3));
    CHECK(m.alpha_phi() == 0.0);
    CHECK(m.k_c() == Approx(20e3).epsilon(1e-15));
    CHECK(std::isinf(m.apex_I1()));
  }
  SECTION("compression and extension cones at phi = 30 (sin = 1/2, cos = sqrt(3)/2)") {
    auto p = params(30.0, 30.0, 1.0);
    p.matching = Matching::compression_cone;
    const DruckerPrager mc(p);
    // alpha = 2 (1/2) / (sqrt(3) 2.5), k_c = 6 (sqrt(3)/2) / (sqrt(3) 2.5) = 1.2
    CHECK(mc.alpha_phi() == Approx(1.0 / (2.5 * std::sqrt(3.0))).epsilon(1e-14));
    CHECK(mc.alpha_psi() == Approx(mc.alpha_phi()).epsilon(1e-15));
    CHECK(mc.k_c() == Approx(1.2).epsilon(1e-14));
    p.matching = Matching::extension_cone;
    const DruckerPrager me(p);
    CHECK(me.alpha_phi() == Approx(1.0 / (3.5 * std::sqrt(3.0))).epsilon(1e-14));
    CHECK(me.k_c() == Approx(3.0 / 3.5).epsilon(1e-14));
  }
  SECTION("elastic moduli") {
    const DruckerPrager m(params(30.0, 0.0, 0.0, 45e6, 0.3));
    CHECK(m.bulk_modulus() == Approx(45e6 / (3.0 * 0.4)).epsilon(1e-15));
    CHECK(m.shear_modulus() == Approx(45e6 / 2.6).epsilon(1e-15));
    // M = E (1 - nu) / ((1 + nu)(1 - 2 nu)), the oedometric modulus.
    CHECK(m.constrained_modulus() == Approx(45e6 * 0.7 / (1.3 * 0.4)).epsilon(1e-14));
  }
}

// ---- elasticity --------------------------------------------------------------------------------

TEST_CASE("DruckerPrager elastic increment equals Hooke's law", "[soil][constitutive]") {
  const double e = 45e6, nu = 0.3;
  const DruckerPrager m(params(36.2, 0.0, 0.0, e, nu));
  const double lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double mu = e / (2.0 * (1.0 + nu));

  // Deep inside the cone: -100 kPa isotropic, small general increment (|d_sigma| ~ 50 Pa).
  Tensor3 stress = -100e3 * Tensor3::Identity();
  const Tensor3 start = stress;
  const Tensor3 d_eps = sym(1.0e-6, -0.7e-6, 0.3e-6, 0.4e-6, -0.2e-6, 0.5e-6);
  double eps_p = 0.25;
  const double dlambda = m.update(stress, d_eps, Tensor3::Zero(), eps_p);

  const Tensor3 hooke = lambda * d_eps.trace() * Tensor3::Identity() + 2.0 * mu * d_eps;
  // Relative to |d_sigma|: the subtraction stress - start costs |start|/|d_sigma| ~ 2e3 ulps.
  CHECK((stress - start - hooke).norm() <= 1e-12 * hooke.norm());
  CHECK(dlambda == 0.0);
  CHECK(eps_p == 0.25);
}

TEST_CASE("DruckerPrager confined (oedometric) elastic compression", "[soil][constitutive]") {
  // Default soil (phi = 36.2, nu = 0.3, c = 0): the oedometric path sqrt(J2) / (-I1) =
  // (1 - K0) / (sqrt(3) (1 + 2 K0)) = 0.178 stays below alpha_phi = 0.186, i.e. elastic.
  const DruckerPragerParameters p;
  const DruckerPrager m(p);
  const double nu = p.poisson_ratio;
  Tensor3 stress = Tensor3::Zero();
  Tensor3 d_eps = Tensor3::Zero();
  d_eps(1, 1) = -1e-5; // vertical compression, lateral and out-of-plane strain zero
  double eps_p = 0.0;
  for (int i = 0; i < 100; ++i)
    REQUIRE(m.update(stress, d_eps, Tensor3::Zero(), eps_p) == 0.0);
  CHECK(stress(0, 0) / stress(1, 1) == Approx(nu / (1.0 - nu)).epsilon(1e-12));
  CHECK(stress(2, 2) / stress(1, 1) == Approx(nu / (1.0 - nu)).epsilon(1e-12));
  CHECK(stress(1, 1) == Approx(m.constrained_modulus() * 100 * d_eps(1, 1)).epsilon(1e-12));
  CHECK(stress(0, 1) == 0.0);
  CHECK(eps_p == 0.0);
}

// ---- plasticity --------------------------------------------------------------------------------

TEST_CASE("DruckerPrager plastic oedometric loading of a cohesionless soil",
          "[soil][constitutive]") {
  // phi = 19.8: the elastic oedometric path (ratio 0.178 above) lies outside this cone
  // (alpha_phi = 0.111), so the soil yields at once and stays on the cone.  With
  // sigma_xx = sigma_zz = K sigma_yy on the cone  (1 - K)/sqrt(3) = alpha (1 + 2K):
  //   K = (1 - sqrt(3) alpha) / (1 + 2 sqrt(3) alpha),
  // the same for any dilatancy (the flow rule changes the strains, not the surface; psi < 0:
  // plastic contraction, the flow rule's volumetric part negative).
  const double psi = GENERATE(-10.0, 0.0, 10.0, 19.8);
  const DruckerPrager m(params(19.8, psi, 0.0, 0.84e6, 0.3));
  const double a = m.alpha_phi();
  const double k_theory = (1.0 - std::sqrt(3.0) * a) / (1.0 + 2.0 * std::sqrt(3.0) * a);

  Tensor3 stress = Tensor3::Zero();
  Tensor3 d_eps = Tensor3::Zero();
  d_eps(1, 1) = -1e-4;
  double eps_p = 0.0, sum_dlambda = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Tensor3 before = stress;
    const double eps_p_before = eps_p;
    const double dlambda = m.update(stress, d_eps, Tensor3::Zero(), eps_p);
    sum_dlambda += dlambda;
    REQUIRE(std::abs(relative_yield(m, stress)) < 1e-12);
    REQUIRE(stress(0, 0) / stress(1, 1) == Approx(k_theory).epsilon(1e-12));
    REQUIRE(stress(2, 2) / stress(1, 1) == Approx(k_theory).epsilon(1e-12));
    // Non-associated flow rule: d_eps_p = dlambda (s / (2 sqrt(J2)) + alpha_psi 1) at the end
    // of the step (backward Euler), and the equivalent plastic strain sqrt(2/3 d_eps_p:d_eps_p).
    // d_eps_p is recovered from a difference of stresses ~1e3 times larger than it (~1e-13).
    const Tensor3 d_eps_p = plastic_strain(m, before, d_eps, stress);
    const Tensor3 flow = dlambda * (dev(stress) / (2.0 * std::sqrt(j2_of(stress))) +
                                    m.alpha_psi() * Tensor3::Identity());
    REQUIRE((d_eps_p - flow).norm() <= 1e-10 * flow.norm());
    REQUIRE(eps_p - eps_p_before ==
            Approx(std::sqrt(2.0 / 3.0 * d_eps_p.squaredNorm())).epsilon(1e-10));
  }
  CHECK(sum_dlambda > 0.0);
  CHECK(eps_p > 0.0);

  SECTION("with cohesion the ratio approaches the same constant") {
    // c > 0 shifts the apex to I1 = k_c/alpha; the ratio tends to K as k_c / |I1| -> 0.
    const DruckerPrager mc(params(19.8, psi, 1e3, 0.84e6, 0.3));
    Tensor3 s = Tensor3::Zero();
    double ratio_prev = 0.0, ratio = 0.0;
    for (int i = 0; i < 4000; ++i) {
      if (mc.update(s, d_eps, Tensor3::Zero(), eps_p) > 0.0)
        REQUIRE(std::abs(relative_yield(mc, s)) < 1e-12);
      ratio_prev = ratio;
      ratio = s(0, 0) / s(1, 1);
    }
    // Along the cone (K - 1) sigma_v / sqrt(3) + alpha (1 + 2K) sigma_v = k_c, so
    // K - K_theory = k_c / (sigma_v (1/sqrt(3) + 2 alpha)): about 2e-2 at sigma_v ~ -2.6e5 Pa.
    const double sigma_v = s(1, 1);
    const double k_expected = k_theory + mc.k_c() / (sigma_v * (1.0 / std::sqrt(3.0) + 2 * a));
    CHECK(ratio == Approx(k_expected).epsilon(1e-12));
    CHECK(std::abs(ratio - ratio_prev) < 1e-5);
    CHECK(std::abs(ratio - k_theory) < 0.05 * k_theory);
  }
}

TEST_CASE("DruckerPrager continued simple shear stays on the yield surface",
          "[soil][constitutive]") {
  // Simple shear v_x = gamma_dot y, L = [[0, g], [0, 0]], with psi = 0: tr D = 0 and no plastic
  // volume change, so I1 stays at its initial value and the yield stress Y = k_c - alpha_phi I1
  // is constant.  Stationary state of the Jaumann-rate model (W sigma - sigma W balancing the
  // elastic rate, D^p = lambda_dot s / (2 sqrt(J2)), w = gamma_dot / 2): s_zz = 0,
  // s_xx = -s_yy = u and tau with  u^2 - G u + tau^2 = 0  and  u^2 + tau^2 = Y^2, so
  //   u = Y^2/G,  tau = Y sqrt(1 - r^2),  r = Y/G,
  //   dlambda/dt = gamma_dot sqrt(1 - r^2),  d(eps_p)/dt = gamma_dot sqrt(1 - r^2) / sqrt(3).
  // The stress ratio is tau/(-p) = 3 alpha_phi sqrt(1 - r^2) (c = 0).  The normal-stress
  // difference u is a pure Jaumann effect: a reversed rotation gives u = -Y^2/G, none gives 0.
  struct Case {
    const char* name;
    double phi, c, p0;
  };
  const Case cs = GENERATE(Case{"sand phi = 19.8, c = 0", 19.8, 0.0, 10e3},
                           Case{"clay phi = 0, c = 20 kPa (footing soil)", 0.0, 20e3, 50e3});
  INFO(cs.name);
  const DruckerPrager m(params(cs.phi, 0.0, cs.c, 0.84e6, 0.3));
  const double g = m.shear_modulus();
  Tensor3 stress = -cs.p0 * Tensor3::Identity();
  const double i1_0 = stress.trace();
  const double y = m.k_c() - m.alpha_phi() * i1_0;
  const double r = y / g; // 0.010 (sand), 0.062 (clay)

  const double d_gamma = 1e-5;
  Tensor3 l_dt = Tensor3::Zero(), d_eps, d_w;
  l_dt(0, 1) = d_gamma;
  split(l_dt, d_eps, d_w);

  // The transient after first yield decays within a shear strain of a few tens of Y/G (measured:
  // below 1e-13 at 32 Y/G); run to 40 Y/G.
  const int n = static_cast<int>(40.0 * r / d_gamma);
  double eps_p = 0.0, eps_p_prev = 0.0, dlambda = 0.0;
  for (int i = 0; i < n; ++i) {
    eps_p_prev = eps_p;
    dlambda = m.update(stress, d_eps, d_w, eps_p);
    if (dlambda > 0.0)
      REQUIRE(std::abs(m.yield_function(stress)) < 1e-9 * y);
  }
  CHECK(std::abs(m.yield_function(stress)) < 1e-12 * y);
  // Round-off of I1: at most ~1 ulp per step, n <= 2.5e5 steps.
  CHECK(stress.trace() == Approx(i1_0).epsilon(n * 2.3e-16));
  CHECK(dlambda > 0.0);

  // Stationary values.  The step (exact rotation, elastic trial, return) shifts them by
  // ~ -d_gamma^2/6 relative in u and less in tau (measured 1.7e-9 in u at d_gamma = 1e-4); the
  // rest is round-off in u, a difference of size r Y (~1e-10).
  const double tau = y * std::sqrt(1.0 - r * r);
  const double u = y * r;
  const double mean = stress.trace() / 3.0;
  CHECK(stress(0, 1) == Approx(tau).epsilon(1e-10));
  CHECK(stress(0, 0) - mean == Approx(u).epsilon(1e-8));
  CHECK(stress(1, 1) - mean == Approx(-u).epsilon(1e-8));
  CHECK(std::abs(stress(2, 2) - mean) < 1e-8 * u);
  if (cs.c == 0.0)
    CHECK(stress(0, 1) / (-i1_0 / 3.0) ==
          Approx(3.0 * m.alpha_phi() * std::sqrt(1.0 - r * r)).epsilon(1e-10));
  // The multiplier of one step is first-order accurate in the step: measured -(r/2) d_gamma
  // relative (3e-7 for the clay); d_gamma bounds it for any r < 1.
  CHECK(dlambda == Approx(d_gamma * std::sqrt(1.0 - r * r)).epsilon(d_gamma));
  CHECK(eps_p - eps_p_prev ==
        Approx(d_gamma * std::sqrt(1.0 - r * r) / std::sqrt(3.0)).epsilon(d_gamma));
}

TEST_CASE("DruckerPrager plastic multiplier matches Bui's rate form for small increments",
          "[soil][constitutive]") {
  // From a stress on the surface, the backward-Euler multiplier equals eq 9 times dt to first
  // order: the relative difference is O(G |d_eps| / Y).  Checked by its convergence: ten times
  // smaller increments give a (nearly) ten times smaller difference.
  const double psi = GENERATE(0.0, 15.0);
  const DruckerPrager m(params(30.0, psi, 5e3));
  const double k = m.bulk_modulus(), g = m.shear_modulus();
  const double a1 = m.alpha_phi(), a2 = m.alpha_psi();

  // A stress on the surface: deviator direction d, I1 = -150 kPa, sqrt(J2) = k_c - a1 I1.
  const Tensor3 d = dev(sym(1.0, -0.5, 0.2, 0.3, -0.1, 0.25));
  const double i1 = -150e3;
  const double q = m.k_c() - a1 * i1;
  const Tensor3 s_on = d * (q / std::sqrt(0.5 * d.squaredNorm()));
  const Tensor3 sigma0 = s_on + i1 / 3.0 * Tensor3::Identity();
  REQUIRE(std::abs(relative_yield(m, sigma0)) < 1e-14);

  // Loading (f_tr > 0): shear along the current deviator plus some dilation, and a
  // perpendicular part so that the deviator also turns.
  const Tensor3 direction = s_on / s_on.norm() + 0.2 * Tensor3::Identity() +
                            0.5 * dev(sym(0.0, 0.0, 0.0, 0.0, 1.0, -1.0));
  double rel_diff[2];
  for (int j = 0; j < 2; ++j) {
    const Tensor3 d_eps = direction * (j == 0 ? 1e-7 : 1e-8);
    Tensor3 stress = sigma0;
    double eps_p = 0.0;
    const double dlambda = m.update(stress, d_eps, Tensor3::Zero(), eps_p);
    const double rate =
        (3.0 * a1 * k * d_eps.trace() + g / q * (s_on.array() * d_eps.array()).sum()) /
        (9.0 * a1 * a2 * k + g); // eq 9 times dt
    REQUIRE(rate > 0.0);
    rel_diff[j] = std::abs(dlambda - rate) / rate;
    // Eq 8 times dt (no spin) against the returned stress increment.
    const Tensor3 d_sigma_rate = 2.0 * g * dev(d_eps) + k * d_eps.trace() * Tensor3::Identity() -
                                 rate * (3.0 * k * a2 * Tensor3::Identity() + g / q * s_on);
    CHECK((stress - sigma0 - d_sigma_rate).norm() <= 1e-2 * d_sigma_rate.norm());
    CHECK(std::abs(relative_yield(m, stress)) < 1e-14);
  }
  CHECK(rel_diff[0] < 1e-2);
  CHECK(rel_diff[1] < 0.2 * rel_diff[0]);
}

TEST_CASE("DruckerPrager apex return in tension", "[soil][constitutive]") {
  const Tensor3 start = sym(-50e3, -80e3, -60e3, 12e3, 0.0, 0.0);

  SECTION("cohesionless soil pulled apart in one step ends at sigma = 0") {
    const double psi = GENERATE(0.0, 10.0);
    const DruckerPrager m(params(30.0, psi, 0.0));
    Tensor3 stress = start;
    double eps_p = 0.0;
    const double dlambda = m.update(stress, 1e-3 * Tensor3::Identity(), Tensor3::Zero(), eps_p);
    CHECK(stress.norm() == 0.0); // the apex is sigma = 0 exactly (i1 = 0, deviator scaled by 0)
    CHECK(dlambda > 0.0);
    const Tensor3 d_eps_p = plastic_strain(m, start, 1e-3 * Tensor3::Identity(), stress);
    CHECK(eps_p == Approx(std::sqrt(2.0 / 3.0 * d_eps_p.squaredNorm())).epsilon(1e-12));
    if (psi > 0.0) {
      // Backward-Euler apex solution: all volumetric excess is plastic, 3 alpha_psi dlambda,
      // and the plastic strain lies in the normal cone of g at s = 0: |dev| <= dlambda/sqrt(2).
      const double excess = start.trace() + 9.0 * m.bulk_modulus() * 1e-3;
      CHECK(dlambda == Approx(excess / (9.0 * m.bulk_modulus() * m.alpha_psi())).epsilon(1e-14));
      CHECK(d_eps_p.trace() == Approx(3.0 * m.alpha_psi() * dlambda).epsilon(1e-12));
      CHECK(dev(d_eps_p).norm() <= dlambda / std::sqrt(2.0));
    } else {
      const double j2_tr = j2_of(start); // isotropic strain does not change the deviator
      CHECK(dlambda == Approx(std::sqrt(j2_tr) / m.shear_modulus()).epsilon(1e-14));
    }
  }
  SECTION("cohesionless soil pulled apart in many steps: f <= 0 and I1 <= 0 on the way") {
    const double psi = GENERATE(0.0, 10.0);
    const DruckerPrager m(params(30.0, psi, 0.0));
    Tensor3 stress = start;
    Tensor3 d_eps = Tensor3::Zero();
    d_eps(0, 0) = 2e-5; // uniaxial extension in x
    double eps_p = 0.0;
    for (int i = 0; i < 2000; ++i) {
      m.update(stress, d_eps, Tensor3::Zero(), eps_p);
      REQUIRE(relative_yield(m, stress) < 1e-14);
      REQUIRE(stress.trace() <= 0.0);
    }
    CHECK(stress.norm() <= 1e-12 * start.norm());
  }
  SECTION("cohesive soil ends at the apex I1 = k_c / alpha_phi") {
    const DruckerPrager m(params(30.0, 0.0, 10e3));
    Tensor3 stress = start;
    double eps_p = 0.0;
    for (int i = 0; i < 10; ++i)
      m.update(stress, 1e-3 * Tensor3::Identity(), Tensor3::Zero(), eps_p);
    CHECK(stress.trace() == Approx(m.k_c() / m.alpha_phi()).epsilon(1e-14));
    CHECK(j2_of(stress) == 0.0);
    CHECK(std::abs(m.yield_function(stress)) <= 1e-14 * m.k_c());
  }
  SECTION("beyond-apex trial with pure shear and tension") {
    // A large mixed increment from the apex region: the returned state must be admissible.
    const DruckerPrager m(params(30.0, 10.0, 10e3));
    Tensor3 stress = start;
    double eps_p = 0.0;
    m.update(stress, sym(2e-3, 1e-3, 0.0, 3e-3, 0.0, 0.0), Tensor3::Zero(), eps_p);
    CHECK(relative_yield(m, stress) < 1e-14);
    CHECK(stress.trace() <= m.apex_I1() * (1.0 + 1e-15));
  }
}

// ---- objectivity -------------------------------------------------------------------------------

TEST_CASE("DruckerPrager rotation is objective", "[soil][constitutive]") {
  const DruckerPrager m(params(30.0, 0.0, 50e3));
  const Tensor3 start = sym(-50e3, -80e3, -60e3, 12e3, -7e3, 9e3); // inside the cone

  SECTION("single small step agrees with the paper's sigma + sigma w^T + w sigma (eq 8)") {
    // Guards the sign: the paper's form is the first-order term of Q sigma Q^T, so the two agree
    // to O(theta^2 |sigma|) = 1e-12 |sigma|, while a reversed sign is off by ~2 theta |sigma|.
    // Plane strain (spin about z: the in-plane path) and a general axis.
    const bool plane = GENERATE(true, false);
    Tensor3 l_dt = Tensor3::Zero();
    l_dt(0, 1) = 0.7e-6;
    l_dt(1, 0) = -0.2e-6;
    if (!plane)
      l_dt(2, 0) = 0.4e-6;
    Tensor3 d_eps, d_w;
    split(l_dt, d_eps, d_w);
    Tensor3 ours = start;
    caisson::sph::rotate_objectively(ours, d_w);
    const Tensor3 paper = start + start * d_w.transpose() + d_w * start.transpose();
    CHECK((ours - paper).norm() <= 1e-11 * start.norm());
    CHECK((ours - start).norm() >= 1e-7 * start.norm());
  }
  SECTION("pure spin keeps I1, J2, J3 over many steps") {
    const bool plane = GENERATE(true, false); // spin about z only, or a varying axis
    Tensor3 stress = start;
    const double i1 = i1_of(start), j2 = j2_of(start), j3 = j3_of(start);
    double eps_p = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const double t = 0.001 * i;
      const Eigen::Vector3d axis = plane ? Eigen::Vector3d(0.0, 0.0, 1.0)
                                         : Eigen::Vector3d(std::sin(t), std::cos(3 * t), 0.5);
      // Angles from 1e-4 rad and just below 1e-2 rad (series branch, whose truncation matters
      // most there) to 0.3 rad (trigonometric branch).
      const double angle = (i % 10 == 0) ? 0.3 : (i % 2 == 0 ? 0.0099 : 1e-4);
      const Eigen::Vector3d w = angle * axis.normalized();
      Tensor3 d_w;
      d_w << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
      REQUIRE(m.update(stress, Tensor3::Zero(), d_w, eps_p) == 0.0);
    }
    CHECK(i1_of(stress) == Approx(i1).epsilon(1e-12));
    CHECK(j2_of(stress) == Approx(j2).epsilon(1e-12));
    CHECK(j3_of(stress) == Approx(j3).epsilon(1e-12));
    CHECK((stress - stress.transpose()).norm() == 0.0);
    CHECK((stress - start).norm() > 1e-2 * start.norm()); // it did rotate
  }
  SECTION("rigid rotation by small spin steps equals R sigma R^T") {
    // Velocity field of a rigid rotation Omega about an axis: v = Omega x, L = [Omega]_x.
    // 90 degrees about z alone cannot detect a reversed rotation in the plane (R(180) leaves
    // in-plane components unchanged), so the stress has xz and yz shear, and a 30-degree case
    // about a tilted axis is added.
    struct Case {
      double angle_deg;
      Eigen::Vector3d axis;
    };
    const Case cs =
        GENERATE(Case{90.0, Eigen::Vector3d(0, 0, 1)}, Case{30.0, Eigen::Vector3d(0, 0, 1)},
                 Case{90.0, Eigen::Vector3d(1, 2, 3).normalized()});
    const int n = 900;
    const double omega_dt = cs.angle_deg * pi / 180.0 / n;
    const Eigen::Vector3d om = omega_dt * cs.axis;
    Tensor3 l_dt; // dv_a/dx_b of v = om x x
    l_dt << 0.0, -om.z(), om.y(), om.z(), 0.0, -om.x(), -om.y(), om.x(), 0.0;
    Tensor3 d_eps, d_w;
    split(l_dt, d_eps, d_w);
    REQUIRE(d_eps.norm() == 0.0);
    Tensor3 stress = start;
    double eps_p = 0.0;
    for (int i = 0; i < n; ++i)
      m.update(stress, d_eps, d_w, eps_p);
    const Tensor3 r = Eigen::AngleAxisd(cs.angle_deg * pi / 180.0, cs.axis).toRotationMatrix();
    const Tensor3 expected = r * start * r.transpose();
    CHECK((stress - expected).norm() <= 1e-12 * start.norm());
    const Tensor3 reversed = r.transpose() * start * r;
    CHECK((reversed - expected).norm() > 1e-2 * start.norm()); // the check can tell the sign
  }
  SECTION("the whole update (plastic step with spin) is frame indifferent") {
    const DruckerPrager mp(params(30.0, 10.0, 5e3));
    const Tensor3 d_eps = sym(-2e-3, 1e-3, 0.0, 1.5e-3, 0.0, 0.0);
    Tensor3 d_w = Tensor3::Zero();
    d_w(0, 1) = 4e-3;
    d_w(1, 0) = -4e-3;
    const Tensor3 q =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    Tensor3 s1 = start, s2 = q * start * q.transpose();
    double e1 = 0.0, e2 = 0.0;
    const double l1 = mp.update(s1, d_eps, d_w, e1);
    const double l2 = mp.update(s2, q * d_eps * q.transpose(), q * d_w * q.transpose(), e2);
    REQUIRE(l1 > 0.0);
    CHECK(l2 == Approx(l1).epsilon(1e-12));
    CHECK(e2 == Approx(e1).epsilon(1e-12));
    CHECK((s2 - q * s1 * q.transpose()).norm() <= 1e-12 * s1.norm());
  }
}

// ---- parameters --------------------------------------------------------------------------------

namespace {

DruckerPragerParameters read(const std::map<std::string, std::string>& values) {
  MapParameterReader reader(values);
  DruckerPragerParameters p;
  {
    Section s(reader, "Soil");
    p.declare(reader);
  }
  REQUIRE(reader.unused().empty());
  return p;
}

/// Records what declare() lists.
class Recorder : public ParameterVisitor {
public:
  struct Entry {
    std::string key, unit, doc;
  };
  std::vector<Entry> entries;

  void enter(const std::string&) override {}
  void leave() override {}
  void real(const std::string& key, double&, const std::string& unit, const Range&,
            const std::string& doc) override {
    entries.push_back({key, unit, doc});
  }
  void integer(const std::string& key, int&, const Range&, const std::string& doc) override {
    entries.push_back({key, "-", doc});
  }
  void flag(const std::string& key, bool&, const std::string& doc) override {
    entries.push_back({key, "-", doc});
  }
  void choice(const std::string& key, std::string&, const std::vector<std::string>&,
              const std::string& doc) override {
    entries.push_back({key, "-", doc});
  }
  void text(const std::string& key, std::string&, const std::string& doc) override {
    entries.push_back({key, "-", doc});
  }
  void file(const std::string& key, std::string&, const std::string& doc) override {
    entries.push_back({key, "-", doc});
  }
  void reals(const std::string& key, std::vector<double>&, const std::string& unit, const Range&,
             const std::string& doc, int) override {
    entries.push_back({key, unit, doc});
  }
  using ParameterVisitor::choice;
};

} // namespace

TEST_CASE("DruckerPrager parameters are declared and read", "[soil][constitutive][parameters]") {
  Recorder rec;
  DruckerPragerParameters defaults;
  defaults.declare(rec);
  std::vector<std::string> keys;
  for (const auto& e : rec.entries) {
    keys.push_back(e.key);
    CHECK_FALSE(e.doc.empty());
    CHECK_FALSE(e.unit.empty());
  }
  CHECK(keys == std::vector<std::string>{"youngs_modulus", "poisson_ratio", "friction_angle",
                                         "dilatancy_angle", "cohesion", "matching"});

  const auto p = read({{"Soil/youngs_modulus", "1e7"},
                       {"Soil/poisson_ratio", "0.25"},
                       {"Soil/friction_angle", "19.8"},
                       {"Soil/dilatancy_angle", "5"},
                       {"Soil/cohesion", "2000"},
                       {"Soil/matching", "extension_cone"}});
  CHECK(p.youngs_modulus == 1e7);
  CHECK(p.poisson_ratio == 0.25);
  CHECK(p.friction_angle == 19.8);
  CHECK(p.dilatancy_angle == 5.0);
  CHECK(p.cohesion == 2000.0);
  CHECK(p.matching == Matching::extension_cone);
  CHECK_NOTHROW(DruckerPrager(p));
}

TEST_CASE("DruckerPrager rejects every bad parameter with a clear message",
          "[soil][constitutive][parameters]") {
  SECTION("values read from a scene") {
    CHECK_THROWS_AS(read({{"Soil/youngs_modulus", "-1"}}), InputError);
    CHECK_THROWS_WITH(read({{"Soil/youngs_modulus", "-1"}}),
                      "Parameter 'Soil/youngs_modulus' = -1 is out of the allowed range "
                      "(0, inf) [Pa].");
    CHECK_THROWS_WITH(read({{"Soil/youngs_modulus", "0"}}),
                      "Parameter 'Soil/youngs_modulus' = 0 is out of the allowed range "
                      "(0, inf) [Pa].");
    CHECK_THROWS_WITH(read({{"Soil/poisson_ratio", "0.5"}}),
                      "Parameter 'Soil/poisson_ratio' = 0.5 is out of the allowed range "
                      "(-1, 0.5).");
    CHECK_THROWS_WITH(read({{"Soil/poisson_ratio", "-1"}}),
                      "Parameter 'Soil/poisson_ratio' = -1 is out of the allowed range "
                      "(-1, 0.5).");
    CHECK_THROWS_WITH(read({{"Soil/friction_angle", "90"}}),
                      "Parameter 'Soil/friction_angle' = 90 is out of the allowed range "
                      "[0, 90) [deg].");
    CHECK_THROWS_WITH(read({{"Soil/friction_angle", "-0.5"}}),
                      "Parameter 'Soil/friction_angle' = -0.5 is out of the allowed range "
                      "[0, 90) [deg].");
    CHECK_THROWS_WITH(read({{"Soil/dilatancy_angle", "-90"}}),
                      "Parameter 'Soil/dilatancy_angle' = -90 is out of the allowed range "
                      "(-90, 90) [deg].");
    CHECK_THROWS_WITH(read({{"Soil/cohesion", "-1"}}),
                      "Parameter 'Soil/cohesion' = -1 is out of the allowed range "
                      "[0, inf) [Pa].");
    CHECK_THROWS_WITH(read({{"Soil/cohesion", "abc"}}),
                      "Parameter 'Soil/cohesion' = 'abc' is not a real number; allowed range "
                      "[0, inf) [Pa].");
    CHECK_THROWS_WITH(read({{"Soil/matching", "triaxial"}}),
                      "Parameter 'Soil/matching' = 'triaxial' is not one of: plane_strain, "
                      "compression_cone, extension_cone.");
  }
  SECTION("cross-parameter checks after reading") {
    const auto p = read({{"Soil/friction_angle", "30"}, {"Soil/dilatancy_angle", "40"}});
    CHECK_THROWS_WITH(p.check(), "Parameter 'Soil/dilatancy_angle' = 40 is out of the allowed "
                                 "range [-30, 30] [deg] (must lie within +-Soil/friction_angle).");
    CHECK_THROWS_AS(DruckerPrager(p), InputError);
    CHECK_THROWS_WITH(
        read({{"Soil/friction_angle", "30"}, {"Soil/dilatancy_angle", "-35"}}).check(),
        "Parameter 'Soil/dilatancy_angle' = -35 is out of the allowed range [-30, 30] [deg] "
        "(must lie within +-Soil/friction_angle).");
    // a contractive flow that the elastic law cannot carry: nu = 0.45 (K = 9.7 G), psi = -30:
    // G + 9 K alpha_phi alpha_psi = -1.2 G
    CHECK_THROWS_WITH(read({{"Soil/friction_angle", "30"},
                            {"Soil/dilatancy_angle", "-30"},
                            {"Soil/poisson_ratio", "0.45"}})
                          .check(),
                      Catch::Contains("makes the plastic flow unstable"));
    CHECK_NOTHROW(
        DruckerPrager(read({{"Soil/friction_angle", "30"}, {"Soil/dilatancy_angle", "-30"}})));
    const auto q = read({{"Soil/friction_angle", "0"}, {"Soil/cohesion", "0"}});
    CHECK_THROWS_WITH(DruckerPrager(q),
                      "Parameter 'Soil/cohesion' = 0 is out of the allowed range (0, inf) [Pa] "
                      "(a soil with Soil/friction_angle = 0 has no strength without cohesion).");
    CHECK_NOTHROW(
        DruckerPrager(read({{"Soil/friction_angle", "30"}, {"Soil/dilatancy_angle", "30"}})));
  }
  SECTION("structs filled in code get the same messages from the constructor") {
    DruckerPragerParameters p;
    p.youngs_modulus = -1.0;
    CHECK_THROWS_WITH(DruckerPrager(p), "Parameter 'Soil/youngs_modulus' = -1 is out of the "
                                        "allowed range (0, inf) [Pa].");
    p = DruckerPragerParameters();
    p.poisson_ratio = 0.5;
    CHECK_THROWS_WITH(DruckerPrager(p), "Parameter 'Soil/poisson_ratio' = 0.5 is out of the "
                                        "allowed range (-1, 0.5).");
    p = DruckerPragerParameters();
    p.friction_angle = 90.0;
    CHECK_THROWS_WITH(DruckerPrager(p), "Parameter 'Soil/friction_angle' = 90 is out of the "
                                        "allowed range [0, 90) [deg].");
    p = DruckerPragerParameters();
    p.cohesion = std::nan("");
    CHECK_THROWS_WITH(DruckerPrager(p), "Parameter 'Soil/cohesion' = nan is out of the allowed "
                                        "range [0, inf) [Pa].");
    p = DruckerPragerParameters();
    p.matching = static_cast<Matching>(7);
    CHECK_THROWS_AS(DruckerPrager(p), InputError);
    CHECK_NOTHROW(DruckerPrager(DruckerPragerParameters()));
  }
}
