#pragma once
/// @file
/// Drucker–Prager elastic–perfectly-plastic soil skeleton with non-associated flow
/// (Bui, Fukagawa, Sako & Ohno 2008, IJNAMG 32:1537; seed paper eqs 8–9).
///
/// Conventions: tension positive (as Bui 2008); the stress is the EFFECTIVE stress; all tensors
/// are 3x3, so plane strain keeps sigma_zz (the caller passes strain_zz increment = 0).
///   I1 = tr(sigma),  s = sigma - I1/3 1,  J2 = s:s/2.
///   yield function     f = sqrt(J2) + alpha_phi I1 - k_c         (elastic for f <= 0)
///   plastic potential  g = sqrt(J2) + alpha_psi I1,  dg/dsigma = s/(2 sqrt(J2)) + alpha_psi 1
/// The constants come from the Mohr–Coulomb angles phi (friction), psi (dilatancy) and cohesion c
/// by one of three matchings (Soil/matching):
///   plane_strain      alpha(x) = tan x / sqrt(9 + 12 tan^2 x),  k_c = 3 c / sqrt(9 + 12 tan^2 phi)
///   compression_cone  alpha(x) = 2 sin x / (sqrt(3) (3 - sin x)),
///                     k_c = 6 c cos phi / (sqrt(3) (3 - sin phi))
///   extension_cone    alpha(x) = 2 sin x / (sqrt(3) (3 + sin x)),
///                     k_c = 6 c cos phi / (sqrt(3) (3 + sin phi))
/// with alpha_phi = alpha(phi), alpha_psi = alpha(psi).  phi = 0 gives a von Mises cylinder with
/// sqrt(J2) <= k_c (k_c = c for the plane-strain matching); it has no apex.  The plane_strain
/// formula is the Drucker & Prager (1952) fit for associated flow; with psi = 0 the steady
/// plane-strain flow has s_zz = 0 and mobilises sin(phi_eff) = 3 alpha_phi (c = 0), e.g.
/// phi_eff = 34.0 deg for phi = 36.2 deg and 19.4 deg for phi = 19.8 deg.
///
/// The paper's rate form (eq 8, with Bui's spin  w_ab = (dv_a/dx_b - dv_b/dx_a)/2):
///   dsigma_ab/dt = sigma_ag w_bg + sigma_bg w_ag + 2G de_ab/dt + K deps_gg/dt delta_ab
///                  - dlambda/dt [3 K alpha_psi delta_ab + G/sqrt(J2) s_ab]
///   dlambda/dt   = [3 alpha_phi K deps_gg/dt + (G/sqrt(J2)) s_ab deps_ab/dt]
///                  / (9 alpha_phi alpha_psi K + G)                               (eq 9)
/// In matrix form the first two terms are  W sigma - sigma W  (the Jaumann rate).
///
/// DruckerPrager::update() integrates one step with the increments d_eps = D dt, d_w = W dt:
///  1. Objective rotation: sigma <- Q sigma Q^T with Q = exp(d_w) (Rodrigues' formula; a Taylor
///     series for rotation angles below 1e-2 rad).  This is the exact solution of
///     dsigma/dt = W sigma - sigma W over the step for constant W; to first order it is the
///     paper's  sigma + sigma d_w^T + d_w sigma.  DEPARTURE: the paper's forward-Euler form
///     changes J2 by O(|d_w|^2) each step (|d_w sigma - sigma d_w|^2 / 2), so a spinning particle
///     slowly gains deviatoric stress; Q sigma Q^T keeps every invariant to round-off.
///  2. Elastic trial:  sigma_tr = sigma + 2G de + K d_eps_v 1  (de = dev(d_eps), d_eps_v = tr).
///     If f(sigma_tr) <= 0 the step is elastic and the multiplier is 0.
///  3. Plastic step: backward-Euler (closest-point type) return of the non-associated model.
///     DEPARTURE: the paper integrates eqs 8–9 explicitly (forward Euler in the rate form) and
///     then corrects the drift off the surface by scaling; the return below is the implicit
///     integral of the same equations, equals eq 9 times dt to first order for small increments
///     (checked in the tests), and ends exactly on the surface for any increment size.
///     Cone return (valid while sqrt(J2_tr) - G dlambda >= 0, i.e. s keeps its direction):
///        dlambda = f(sigma_tr) / (G + 9 K alpha_phi alpha_psi)
///        s   = s_tr (1 - G dlambda / sqrt(J2_tr)),   I1 = I1_tr - 9 K alpha_psi dlambda
///     Apex return (when sqrt(J2_tr) - G dlambda < 0; only possible with alpha_phi > 0):
///        sigma = I1_apex/3 1,  I1_apex = k_c / alpha_phi,
///        dlambda = (I1_tr - I1_apex) / (9 K alpha_psi)   for psi > 0 (the backward-Euler
///                  solution: the plastic strain lies in the normal cone of g at s = 0, which
///                  holds because this dlambda >= sqrt(J2_tr)/G exactly when the cone return
///                  fails),
///        dlambda = sqrt(J2_tr) / G                       for psi = 0.
///     With psi = 0 the flow has no volumetric part, so backward Euler has NO solution beyond the
///     apex (I1_tr > I1_apex); the stress is put on the apex as in Bui's tension-cracking
///     treatment, the multiplier counts only the deviatoric plastic flow and the volumetric
///     excess is a tensile "crack opening".
///  4. Safeguards, Bui et al. 2008, applied to the scalars of the returned state: tension
///     cracking (I1 > I1_apex: shift the hydrostatic part to the apex) and stress scaling
///     (sqrt(J2) > k_c - alpha_phi I1: scale the deviator onto the surface).  After the
///     closed-form return they only clip round-off, so the returned stress satisfies
///     f <= ~1e-15 (|k_c| + alpha_phi |I1| + sqrt(J2)) and I1 <= I1_apex (I1 <= 0 for c = 0).
/// The equivalent plastic strain increment is  sqrt(2/3 d_eps_p : d_eps_p)  with
/// d_eps_p = C^-1 (sigma_tr - sigma_end), i.e. everything the elastic law did not take up
/// (for the cone return  dlambda sqrt(1/3 + 2 alpha_psi^2)).
///
/// Interface for soil models: a model is a small immutable object built from its parameter
/// struct with `double update(Tensor3& stress, const Tensor3& strain_increment,
/// const Tensor3& spin_increment, double& equivalent_plastic_strain) const` (returns the plastic
/// multiplier increment), plus bulk_modulus(), shear_modulus() and constrained_modulus() for the
/// time-step criteria.  A future model (Mohr–Coulomb, hypoplastic, ...) sits beside this one with
/// the same signature.  update() allocates nothing and is defined inline in this header so that
/// the particle loop can inline it; the rotation is a free function other models can reuse.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "common/parameters.h"
#include "sph/core/types.h"

namespace caisson::sph {

/// Parameters of the Drucker–Prager soil skeleton (section "Soil" of a scene file).
struct DruckerPragerParameters {
  /// How the Drucker–Prager cone is fitted to the Mohr–Coulomb hexagon.
  enum class Matching {
    plane_strain,     ///< Plane-strain fit (Drucker & Prager 1952; Bui et al. 2008); default.
    compression_cone, ///< Outer cone through the triaxial-compression corners.
    extension_cone    ///< Inner cone through the triaxial-extension corners.
  };

  double youngs_modulus = 45e6;               ///< Young's modulus E [Pa], (0, inf).
  double poisson_ratio = 0.3;                 ///< Poisson's ratio nu [-], (-1, 0.5).
  double friction_angle = 36.2;               ///< Friction angle phi [deg], [0, 90).
  double dilatancy_angle = 0.0;               ///< Dilatancy angle psi [deg], [-phi, phi].
  double cohesion = 0.0;                      ///< Cohesion c [Pa], [0, inf); > 0 when phi = 0.
  Matching matching = Matching::plane_strain; ///< Fit of the cone to Mohr–Coulomb.

  /// Declares (or reads, depending on the visitor) every entry; the caller enters the section.
  void declare(ParameterVisitor& v);
  /// Re-checks every range (the struct may be filled in code) and the cross-parameter rules
  /// (|psi| <= phi, a contraction the elastic law can carry; c > 0 when phi = 0); throws
  /// InputError naming the key as "Soil/<key>".
  void check() const;

  /// Bulk modulus K = E / (3 (1 - 2 nu)) [Pa].
  double bulk_modulus() const { return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
  /// Shear modulus G = E / (2 (1 + nu)) [Pa].
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

/// alpha of the Drucker–Prager cone for a Mohr–Coulomb angle [deg] (alpha_phi from phi,
/// alpha_psi from psi) under the given matching.
double drucker_prager_alpha(double angle_deg, DruckerPragerParameters::Matching matching);
/// k_c of the Drucker–Prager cone for cohesion c [Pa] and friction angle phi [deg].
double drucker_prager_k_c(double cohesion, double friction_angle_deg,
                          DruckerPragerParameters::Matching matching);

/// Objective (Jaumann) rotation of a symmetric tensor by one spin increment d_w = W dt
/// (antisymmetric, W = (L - L^T)/2): t <- Q t Q^T, Q = exp(d_w).  Exact for constant W over the
/// step, so every invariant of t is kept to round-off.  Reads the axial vector
/// (d_w(2,1), d_w(0,2), d_w(1,0)) only; t must be symmetric and stays exactly symmetric.
/// Plane strain (spin about z only) takes a cheaper path.
inline void rotate_objectively(Tensor3& t, const Tensor3& spin_increment) {
  const double wx = spin_increment(2, 1), wy = spin_increment(0, 2), wz = spin_increment(1, 0);
  const double theta2 = wx * wx + wy * wy + wz * wz;
  if (theta2 == 0.0)
    return;
  // Rodrigues: Q = I + a K + b K^2 with K the cross-product matrix of w, K^2 = w w^T - theta^2 I,
  // a = sin(theta)/theta, b = (1 - cos(theta))/theta^2.
  double a, b;
  if (theta2 < 1e-4) {
    // theta < 1e-2: the next series terms are theta^6/5040 and theta^6/40320 < 2e-16.
    a = 1.0 - theta2 * (1.0 / 6.0) * (1.0 - theta2 * (1.0 / 20.0));
    b = 0.5 - theta2 * (1.0 / 24.0) * (1.0 - theta2 * (1.0 / 30.0));
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  // Both paths add an increment built from A = Q - I = O(theta) to t instead of forming Q: the
  // rounding of Q's diagonal (1 - b theta^2, up to 1 ulp, the same every step) would otherwise
  // scale t by the same factor every step and make J2 drift linearly in the number of steps.
  if (wx == 0.0 && wy == 0.0) {
    // Rotation about z by theta: sin = a wz, cos - 1 = -b theta^2.  The in-plane part
    // (d, t_xy), d = (t_xx - t_yy)/2, turns by 2 theta: cos(2 theta) - 1 = -2 sin^2,
    // sin(2 theta) = 2 sin cos; t_xx + t_yy, t_zz are unchanged.
    const double sn = a * wz, cm1 = -b * theta2;
    const double c2m1 = -2.0 * sn * sn, s2 = 2.0 * sn * (1.0 + cm1);
    const double d = 0.5 * (t(0, 0) - t(1, 1)), txy = t(0, 1);
    const double dd = d * c2m1 - txy * s2;
    const double dxy = d * s2 + txy * c2m1;
    t(0, 0) += dd;
    t(1, 1) -= dd;
    t(0, 1) += dxy;
    t(1, 0) = t(0, 1);
    const double txz = t(0, 2), tyz = t(1, 2);
    t(0, 2) += cm1 * txz - sn * tyz;
    t(1, 2) += sn * txz + cm1 * tyz;
    t(2, 0) = t(0, 2);
    t(2, 1) = t(1, 2);
    return;
  }
  // General axis: Q t Q^T = t + M + M^T + M A^T with M = A t.
  const double w[3] = {wx, wy, wz};
  double am[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      am[i][j] = b * w[i] * w[j];
  for (int i = 0; i < 3; ++i)
    am[i][i] -= b * theta2;
  am[0][1] -= a * wz;
  am[1][0] += a * wz;
  am[0][2] += a * wy;
  am[2][0] -= a * wy;
  am[1][2] -= a * wx;
  am[2][1] += a * wx;
  double m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m[i][j] = am[i][0] * t(0, j) + am[i][1] * t(1, j) + am[i][2] * t(2, j);
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      const double v = t(i, j) + m[i][j] + m[j][i] +
                       (m[i][0] * am[j][0] + m[i][1] * am[j][1] + m[i][2] * am[j][2]);
      t(i, j) = v;
      t(j, i) = v;
    }
}

/// Drucker–Prager elastic–perfectly-plastic model; see the file comment for the equations.
/// Immutable after construction, so one instance serves all particles of a soil and all threads.
class DruckerPrager {
public:
  /// Builds the model; calls p.check() (throws InputError for bad parameters).
  explicit DruckerPrager(const DruckerPragerParameters& p);

  /// The parameters the model was built from.
  const DruckerPragerParameters& parameters() const { return p_; }

  /// Bulk modulus K = E / (3 (1 - 2 nu)) [Pa].
  double bulk_modulus() const { return bulk_; }
  /// Shear modulus G = E / (2 (1 + nu)) [Pa].
  double shear_modulus() const { return shear_; }
  /// Constrained (oedometric, P-wave) modulus K + 4G/3 [Pa]; sound speed sqrt(M / rho).
  double constrained_modulus() const { return bulk_ + 4.0 / 3.0 * shear_; }
  /// Drucker–Prager friction constant alpha_phi [-].
  double alpha_phi() const { return alpha_phi_; }
  /// Drucker–Prager dilatancy constant alpha_psi [-] (<= alpha_phi).
  double alpha_psi() const { return alpha_psi_; }
  /// Drucker–Prager cohesion constant k_c [Pa].
  double k_c() const { return k_c_; }
  /// I1 at the apex of the cone, k_c / alpha_phi [Pa]; +inf when alpha_phi = 0 (no apex).
  double apex_I1() const { return apex_I1_; }

  /// f = sqrt(J2) + alpha_phi I1 - k_c [Pa] of an (effective, tension-positive) stress.
  double yield_function(const Tensor3& stress) const {
    const double i1 = stress.trace();
    Tensor3 s = stress;
    s.diagonal().array() -= i1 / 3.0;
    return std::sqrt(0.5 * s.squaredNorm()) + alpha_phi_ * i1 - k_c_;
  }

  /// One step of the stress update: `stress` (effective, at the start of the step) is replaced
  /// by the stress at the end.  strain_increment = D dt (symmetric, zz = 0 in plane strain),
  /// spin_increment = W dt (antisymmetric, W = (L - L^T)/2 of the velocity gradient
  /// L_ab = dv_a/dx_b).  Returns the plastic multiplier increment (>= 0) and adds the
  /// equivalent plastic strain increment to `equivalent_plastic_strain`.  Reads the upper
  /// triangle of `stress` and `strain_increment` (both symmetric); `stress` stays symmetric.
  double update(Tensor3& stress, const Tensor3& strain_increment, const Tensor3& spin_increment,
                double& equivalent_plastic_strain) const;

private:
  DruckerPragerParameters p_;
  double bulk_ = 0.0;
  double shear_ = 0.0;
  double alpha_phi_ = 0.0;
  double alpha_psi_ = 0.0;
  double k_c_ = 0.0;
  double apex_I1_ = std::numeric_limits<double>::infinity();
  double lame_lambda_ = 0.0;                   // K - 2G/3
  double inverse_cone_denominator_ = 1.0;      // 1 / (G + 9 K alpha_phi alpha_psi)
  double cone_equivalent_strain_factor_ = 0.0; // sqrt(1/3 + 2 alpha_psi^2)
};

// ---- inline implementation -------------------------------------------------------------------

inline double DruckerPrager::update(Tensor3& stress, const Tensor3& strain_increment,
                                    const Tensor3& spin_increment,
                                    double& equivalent_plastic_strain) const {
  assert((strain_increment - strain_increment.transpose()).norm() <=
             1e-12 * strain_increment.norm() &&
         "strain_increment must be symmetric");

  // 1. Objective rotation.
  rotate_objectively(stress, spin_increment);

  // 2. Elastic trial  sigma + 2G de + K d_eps_v 1 = sigma + 2G d_eps + (K - 2G/3) d_eps_v 1,
  // on the six independent components.
  const Tensor3& de = strain_increment;
  const double two_g = 2.0 * shear_;
  const double lam_dv = lame_lambda_ * (de(0, 0) + de(1, 1) + de(2, 2));
  const double txx = stress(0, 0) + two_g * de(0, 0) + lam_dv;
  const double tyy = stress(1, 1) + two_g * de(1, 1) + lam_dv;
  const double tzz = stress(2, 2) + two_g * de(2, 2) + lam_dv;
  const double txy = stress(0, 1) + two_g * de(0, 1);
  const double txz = stress(0, 2) + two_g * de(0, 2);
  const double tyz = stress(1, 2) + two_g * de(1, 2);
  const double i1_tr = txx + tyy + tzz;
  const double mean_tr = i1_tr * (1.0 / 3.0);
  const double sxx = txx - mean_tr, syy = tyy - mean_tr, szz = tzz - mean_tr;
  const double j2_tr =
      0.5 * (sxx * sxx + syy * syy + szz * szz) + txy * txy + txz * txz + tyz * tyz;
  const double q_tr = std::sqrt(j2_tr);
  const double f_tr = q_tr + alpha_phi_ * i1_tr - k_c_;
  if (!(f_tr > 0.0)) {
    stress(0, 0) = txx;
    stress(1, 1) = tyy;
    stress(2, 2) = tzz;
    stress(0, 1) = stress(1, 0) = txy;
    stress(0, 2) = stress(2, 0) = txz;
    stress(1, 2) = stress(2, 1) = tyz;
    return 0.0;
  }

  // 3. Plastic return.
  double dlambda = f_tr * inverse_cone_denominator_;
  double q = q_tr - shear_ * dlambda;
  double i1;
  double d_eps_p_eq; // sqrt(2/3 d_eps_p : d_eps_p)
  if (q >= 0.0) {
    // Cone return; d_eps_p : d_eps_p = dlambda^2 (1/2 + 3 alpha_psi^2).
    i1 = i1_tr - 9.0 * bulk_ * alpha_psi_ * dlambda;
    d_eps_p_eq = cone_equivalent_strain_factor_ * dlambda;
  } else {
    // Apex return (alpha_phi > 0 here: with alpha_phi = 0, q = k_c >= 0).
    const double excess = i1_tr - apex_I1_;
    i1 = apex_I1_;
    q = 0.0;
    dlambda = alpha_psi_ > 0.0 ? excess / (9.0 * bulk_ * alpha_psi_) : q_tr / shear_;
    d_eps_p_eq = std::sqrt(
        2.0 / 3.0 * (j2_tr / (2.0 * shear_ * shear_) + excess * excess / (27.0 * bulk_ * bulk_)));
  }

  // 4. Safeguards (Bui 2008): tension cracking, then stress scaling; they clip round-off only.
  if (i1 > apex_I1_)
    i1 = apex_I1_;
  const double q_max = std::max(k_c_ - alpha_phi_ * i1, 0.0);
  if (q > q_max)
    q = q_max;

  // sigma = (q / q_tr) s_tr + I1/3 1 (q_tr > 0 here unless the state is the apex, q = 0).
  const double scale = q_tr > 0.0 ? q / q_tr : 0.0;
  const double mean = i1 * (1.0 / 3.0);
  stress(0, 0) = scale * sxx + mean;
  stress(1, 1) = scale * syy + mean;
  stress(2, 2) = scale * szz + mean;
  stress(0, 1) = stress(1, 0) = scale * txy;
  stress(0, 2) = stress(2, 0) = scale * txz;
  stress(1, 2) = stress(2, 1) = scale * tyz;
  equivalent_plastic_strain += d_eps_p_eq;
  return dlambda;
}

} // namespace caisson::sph
