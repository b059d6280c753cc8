#pragma once
/// @file
/// The soil skeleton: Drucker–Prager elastoplastic SPH (the seed paper's eqs 8–9 and the soil part
/// of eq 18; Bui, Fukagawa, Sako & Ohno 2008).  Stresses are effective stresses, tension positive.
///
///  momentum   dv_i/dt = sum_j m_j (sigma_i/rho_i^2 L_i + sigma_j/rho_j^2 L_j
///                                  + (R_i + R_j) f_ij^n - Pi_ij I) grad_i W_ij + g
///  velocity gradient   (grad v)_i = sum_j V_j (v_j - v_i) (x) L_i grad_i W_ij
///  continuity          drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij
///  stress      sigma_{n+1/2} = DruckerPrager::update(sigma_{n-1/2}, D dt, W dt)
///
/// L_i is the kernel gradient correction (Soil/gradient_correction; identity when off), in the
/// antisymmetric form that conserves linear momentum.  Pi_ij is Monaghan's artificial viscosity
/// with the soil's P-wave speed c = sqrt((K + 4G/3)/rho).  R_i f_ij^n is the artificial stress
/// against the tensile instability (Monaghan 2000; Gray, Monaghan & Swift 2001): in the frame of
/// the principal in-plane stresses R^a = -eps sigma^a / rho^2 where sigma^a > 0, else 0;
/// f_ij = W(r_ij)/W(dx).  For a cohesionless soil the stresses are compressive and R = 0.
///
/// Walls: the dummy particles take the effective stress from the soil around them,
///   sigma_w = sum_s sigma_s W_ws / sum_s W_ws - (g . sum_s rho_s x_ws W_ws / sum_s W_ws) I,
/// the soil counterpart of Adami et al.'s pressure extrapolation (the isotropic weight term keeps
/// the wall in equilibrium with the soil above it), and a velocity for the strain rate: no-slip
/// 2 v_wall - v~, free-slip and friction walls mirror only the normal component.  On free-slip
/// walls the wall shear stress sigma_nt is removed; on friction walls (Coulomb, delta =
/// Soil/wall_friction_angle) it is capped at tau_c = tan(delta) max(0, -sigma_nn) and, where the
/// soil slides along the wall (extrapolated slip velocity v_t), raised to at least
/// tau_c min(1, |v_t| / Soil/wall_slip_velocity) against the slip: the sliding friction of the
/// wall's normal stress (weight term included), which a sheet of soil one or two particles
/// thick cannot carry in its own stress (issue 14: the collapse's run-out sheet).
///
/// Coulomb walls (`coulomb`, issue 14 item 4): the dummies are free-slip (shear removed, the
/// tangential velocity mirrored), their force on a soil particle i is kept only along the
/// wall's normal, and i gets a Coulomb contact friction instead, the structure of the seed
/// paper's eqs 21-22 with the wall's normal force in place of the penalty force:
///   a_w,i = n_i . sum_b m_b ((sigma_i/rho_i^2 + sigma_b/rho_b^2) L_i grad_i W_ib
///                             - Pi_ib grad_i W_ib)    (the wall's push on i, a_w,i n_i kept)
///   a_n,i = max(0, a_w,i)
///   a_t' = -v_t / dt_k,   v_t the tangential part of v_{n+1/2} + dt_k a_i  (stick)
///   a_t  = a_t' capped at tan(delta) a_n,i                           (slip)
/// with n_i the kernel-weighted normal of the Coulomb dummies in i's support and dt_k the
/// leapfrog's kick (apply_wall_friction, after every other acceleration, before the kick).
/// Free-slip dummies repel a particle only through the stress and the normal artificial
/// viscosity, and particles of the first sliding wedge, which hit the floor at speed with their
/// stress near zero, went through it at dx = 2.5 mm; so a Coulomb wall is also a contact
/// (eq 20): where the predicted gap to its surface (half a spacing above the first dummy row)
/// falls below d0 = dx/4 the normal acceleration (1 - 0.05) (d0 - d_pred) / (dt dt_k) is
/// added and counts in a_n,i.  A particle resting on the floor sits near dx/2 and never feels
/// it.  The
/// wall's normal force on the particles is the weight and overburden they carry (summed over
/// the particles it is the basal normal force), whatever their own stress: a sheet one particle
/// thick whose stress is at the cone's apex gets m g from the dummies' weight term and slides
/// with the deceleration tan(delta) g, at any dx.

#include <functional>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "sph/core/kernel.h"
#include "sph/core/neighbour_search.h"
#include "sph/core/particles.h"
#include "sph/soil/drucker_prager.h"
#include "sph/water/water.h"

namespace caisson::sph {

template <int dim>
struct WallPhase;

/// Coulomb walls: the contact distance d0 of their no-penetration backstop, in units of dx.
constexpr double kWallContactDistance = 0.25;
/// Coulomb walls: the share of the predicted penetration left after the backstop (varsigma).
constexpr double kWallResidualPenetration = 0.05;

/// How the initial horizontal stress follows from the vertical one.
enum class EarthPressure { jaky, elastic, value };

/// Parameters of the soil phase (section "Soil").
struct SoilParameters {
  double grain_density = 2704.0; ///< rho~_s, density of the soil grains [kg/m^3]
  double porosity = 0.422;       ///< n0, initial porosity [-]; the dry density is (1 - n0) rho~_s
  DruckerPragerParameters constitutive;     ///< E, nu, phi, psi, c, matching (same section)
  double artificial_viscosity = 0.1;        ///< Monaghan alpha [-]
  double artificial_viscosity_beta = 0.0;   ///< Monaghan beta [-]
  double artificial_stress = 0.5;           ///< eps of the artificial stress (Gray et al. 2001) [-]
  double artificial_stress_exponent = 2.55; ///< n of f_ij^n [-]
  bool gradient_correction = true;          ///< kernel gradient correction
  /// the correction also next to a structure (true) or plain gradients there (false)
  bool structure_gradient_correction = true;
  double damping = 0.0;             ///< velocity damping xi: a -= xi (c/h) v [-]
  double wall_friction_angle = 0.0; ///< delta of friction walls [deg]
  /// friction walls: the slip speed of full friction [m/s].  Below it the friction is a viscous
  /// drag of rate tan(delta) |sigma_nn| / (rho dx v_slip), explicit-stable while that rate
  /// times dt stays below 2 (1e-3 m/s went unstable in the collapse at dx = 2.5 mm; 0.02: 0.1)
  double wall_slip_velocity = 0.02;
  EarthPressure earth_pressure = EarthPressure::jaky; ///< initial K0
  double k0 = 0.5;                                    ///< K0 when earth_pressure = value [-]

  void declare(ParameterVisitor& v);
  /// Re-checks the ranges (for structs filled in code); throws InputError.
  void check() const;
  /// Dry (apparent) density (1 - n0) rho~_s.
  double dry_density() const { return (1.0 - porosity) * grain_density; }
  /// The initial earth-pressure coefficient: Jaky 1 - sin(phi), elastic nu/(1 - nu), or k0.
  double initial_k0() const;
};

/// The soil particles: the common arrays plus stress and plastic state.
template <int dim>
struct SoilPhase : ParticleArrays<dim> {
  std::vector<Tensor3> stress;        ///< effective stress at the integer level (predicted) [Pa]
  std::vector<Tensor3> stress_half;   ///< effective stress at the half level [Pa]
  std::vector<Tensor3> stress_rate;   ///< rate of the last stress update [Pa/s]
  std::vector<double> plastic_strain; ///< equivalent plastic strain [-]
  std::vector<Vec<dim>> x0;           ///< initial position [m]
  std::vector<Mat<dim>> grad_v;       ///< velocity gradient (scratch) [1/s]
  std::vector<Mat<dim>> L;            ///< kernel gradient correction (scratch)
  std::vector<double> volume;         ///< m / rho (scratch)
  std::vector<Mat<dim>> art_stress;   ///< artificial stress R (scratch)
  std::vector<char> tensile;          ///< whether R != 0 (scratch)
  std::vector<double> c;              ///< P-wave speed (scratch) [m/s]
  std::vector<Mat<dim>> stress_rho2;  ///< in-plane stress / rho^2, the momentum sum's (scratch)
  // ---- mixture only (empty otherwise; sph/mixture/mixture.h) ----
  std::vector<double> pore_pressure;    ///< pore water pressure interpolated at the particle [Pa]
  std::vector<double> epwp;             ///< excess pore water pressure [Pa]
  std::vector<double> porosity;         ///< 1 - rho / rho~_s [-]
  std::vector<Vec<dim>> grad_p;         ///< pore pressure gradient [Pa/m]
  std::vector<Vec<dim>> a_drag;         ///< drag acceleration of the last step [m/s^2]
  std::vector<Vec<dim>> drag_force;     ///< D_i r_i, the drag row's force of the last step [N]
  std::vector<Vec<dim>> drag_force_old; ///< drag_force of the step before [N]
  // ---- Coulomb walls (WallSlip::coulomb; zero away from them) ----
  std::vector<double> wall_push;          ///< a_n, the Coulomb walls' normal push [m/s^2]
  std::vector<Vec<dim>> wall_push_normal; ///< n_i, their kernel-weighted unit normal
  std::vector<double> wall_gap;           ///< distance to the Coulomb walls' surface [m]
  // ---- a scene's external load (empty unless a scene sets it) ----
  std::vector<Vec<dim>> a_ext; ///< external acceleration (a surcharge) [m/s^2]

  template <class F>
  void for_each_array(F&& f) {
    ParticleArrays<dim>::for_each_array(f);
    f("stress", stress, kState | kOutput);
    f("stress_half", stress_half, kState);
    f("stress_rate", stress_rate, kState);
    f("plastic_strain", plastic_strain, kState | kOutput);
    f("initial_position", x0, kState | kOutput);
    f("velocity_gradient", grad_v, kScratch);
    f("gradient_correction", L, kScratch);
    f("volume", volume, kScratch);
    f("artificial_stress", art_stress, kScratch);
    f("tensile", tensile, kScratch);
    f("sound_speed", c, kScratch);
    f("stress_over_density2", stress_rho2, kScratch);
    f("pore_pressure", pore_pressure, kOutput);
    f("excess_pore_pressure", epwp, kOutput);
    f("porosity", porosity, kOutput);
    f("pore_pressure_gradient", grad_p, kScratch);
    f("drag_acceleration", a_drag, kState);
    f("drag_force", drag_force, kState);
    f("drag_force_old", drag_force_old, kState);
    f("wall_push", wall_push, kScratch);
    f("wall_push_normal", wall_push_normal, kScratch);
    f("wall_gap", wall_gap, kScratch);
    f("external_acceleration", a_ext, kState);
  }
  /// Sizes the per-particle arrays that ParticleArrays::push_back does not (the mixture fields
  /// only when `mixture`).
  void resize_fields(bool mixture = false) {
    const std::size_t n = this->size();
    const std::size_t m = mixture ? n : 0;
    pore_pressure.resize(m, 0.0);
    epwp.resize(m, 0.0);
    porosity.resize(m, 0.0);
    grad_p.resize(m, Vec<dim>::Zero());
    stress.resize(n, Tensor3::Zero());
    stress_half.resize(n, Tensor3::Zero());
    stress_rate.resize(n, Tensor3::Zero());
    plastic_strain.resize(n, 0.0);
    x0.resize(n, Vec<dim>::Zero());
    grad_v.resize(n, Mat<dim>::Zero());
    L.resize(n, Mat<dim>::Identity());
    volume.resize(n, 0.0);
    art_stress.resize(n, Mat<dim>::Zero());
    tensile.resize(n, 0);
    c.resize(n, 0.0);
    stress_rho2.resize(n, Mat<dim>::Zero());
    wall_push.resize(n, 0.0);
    wall_push_normal.resize(n, Vec<dim>::Zero());
    wall_gap.resize(n, 0.0);
  }
  /// Sets stress and stress_half of particle k (a prescribed initial state).
  void set_stress(std::size_t k, const Tensor3& s) {
    stress[k] = stress_half[k] = s;
    stress_rate[k].setZero();
  }
};

/// The soil model: parameters, Drucker–Prager, gravity.
template <int dim>
class SoilModel {
public:
  /// dx is the initial particle spacing (for the artificial stress's f = W(r)/W(dx)).
  SoilModel(const SoilParameters& params, const Vec<dim>& gravity, double dx);

  const SoilParameters& parameters() const { return params_; }
  const DruckerPrager& constitutive() const { return dp_; }
  const Vec<dim>& gravity() const { return gravity_; }

  /// P-wave speed sqrt((K + 4G/3)/rho) [m/s].
  double sound_speed(double rho) const { return std::sqrt(dp_.constrained_modulus() / rho); }

  /// Geostatic stress below `surface_level` (height along -g): sigma_v = -unit_weight * depth,
  /// sigma_h = k0 sigma_v (tension positive); `unit_weight` is the effective one [N/m^3].
  void set_geostatic_stress(SoilPhase<dim>& s, double surface_level, double unit_weight,
                            double k0) const;
  /// The same with the vertical effective stress given as a function of depth (>= 0) [Pa,
  /// compression positive], e.g. for a soil under weakly compressible water.
  void set_geostatic_stress(SoilPhase<dim>& s, double surface_level,
                            const std::function<double(double)>& vertical_stress, double k0) const;

  /// Effective stress, density and strain-rate velocity of every wall dummy (file comment).
  void extrapolate_to_walls(WallPhase<dim>& walls, const SoilPhase<dim>& soil,
                            const CellGrid<dim>& grid, const CellList<dim>& soil_cells,
                            const WendlandC2<dim>& kernel) const;

  /// Velocity gradient, density rate and acceleration of every soil particle (walls may be
  /// null).  Writes s.grad_v, s.drho, s.a (gravity included).
  RateStatistics compute_rates(SoilPhase<dim>& s, const CellGrid<dim>& grid,
                               const CellList<dim>& soil_cells, const WallPhase<dim>* walls,
                               const CellList<dim>* wall_cells,
                               const WendlandC2<dim>& kernel) const;

  /// The Coulomb walls' friction (file comment) added to s.a from s.wall_push of the last
  /// compute_rates, for the kick (dt_prev + dt)/2: call after every other acceleration (the
  /// structure's contact included), before the kick.  Does nothing without Coulomb walls.
  void apply_wall_friction(SoilPhase<dim>& s, double dt_prev, double dt) const;

  /// The leapfrog stress update over the kick (dt_prev + dt)/2 with the velocity gradient of
  /// the last rate evaluation, and the predicted stress at the next integer level.
  void update_stress(SoilPhase<dim>& s, double dt_prev, double dt) const;

  /// Particles flagged near a structure (ParticleArrays::near) take their density rate from the
  /// (corrected) velocity gradient, drho/dt = -rho tr(grad v), instead of the plain continuity
  /// sum: exact for a linear velocity field on the one-sided support next to the structure
  /// (Contact/near_structure_density = corrected_continuity; ParticleSystem sets it).
  void set_corrected_continuity_near_structure(bool on) { corrected_near_ = on; }

private:
  void compute_artificial_stress(SoilPhase<dim>& s) const;

  SoilParameters params_;
  DruckerPrager dp_;
  Vec<dim> gravity_;
  double w_dx_ = 1.0; ///< W(dx) for the artificial stress
  double dx_;
  bool corrected_near_ = false;
};

} // namespace caisson::sph
