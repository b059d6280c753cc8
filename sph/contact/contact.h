#pragma once
/// @file
/// Frictional sliding contact of the particles with a structure surface (the seed paper's
/// eqs 20-22, after Wang et al.): partial penetration is allowed; a particle whose predicted
/// position comes closer to the surface than the contact distance d0 gets a normal force that
/// removes the fraction (1 - varsigma) of the predicted penetration in this step,
///   F_n = (1 - varsigma) m (d0 - d_pred) / (dt dt_k) n,
/// and a tangential force that would stop its sliding relative to the surface,
///   F_t' = -m v_t / dt_k,   capped by Coulomb:  |F_t| <= xi |F_n|   (eq 22),
/// with F_t = 0 for water (frictionless).  d_pred is the signed distance of the predicted
/// position x + dt v_{n+1/2} relative to the moving surface, dt_k = (dt_{n-1} + dt_n)/2 the
/// leapfrog's kick.  (The paper writes 2 m / dt^2 for its position-Verlet update
/// x += v dt + a dt^2/2; the leapfrog's x += dt (v + dt_k a) needs m / (dt dt_k) for the same
/// correction.)  The reaction -F acts on the structure at the particle's closest surface point.
///
/// The sharp corner of the blade: the closest surface point of a particle is a vertex there, and
/// the contact normal is the direction from that vertex to the particle, so particles are
/// pushed radially away from the tip and slide round it; pairs across the wedge are blocked by
/// the support-domain truncation (sph/core/occluder.h).

#include <vector>

#include "common/interface_data.h"
#include "common/parameters.h"
#include "sph/core/occluder.h"
#include "sph/core/particles.h"

namespace caisson::sph {

/// How the density of particles next to the structure is kept (ContactParameters).
enum class NearStructureDensity { corrected_continuity, shepard, none };

/// Parameters of the particle–structure contact (section "Contact").
struct ContactParameters {
  double residual_penetration = 0.05; ///< varsigma, the fraction of the penetration left [-]
  double soil_friction = 0.472;       ///< xi, Coulomb coefficient soil–structure [-]
  double distance = 0.5;              ///< d0 in units of dx [-]
  bool truncate_support = true;       ///< block particle pairs across the structure
  /// The density of the particles next to the structure (within 2h + d0), whose support the
  /// structure truncates: `corrected_continuity` (the caisson scenes' default) integrates the
  /// continuity equation
  /// with the renormalised velocity divergence, drho/dt = -rho L_a sum_b V_b (v_b - v_a) . grad W,
  /// exact for a linear velocity field on a one-sided support and without the smoothing of a
  /// Shepard filter; `shepard` (default, the paper's) is eq 23, a Shepard re-initialisation
  /// every step
  /// (with the two departures below), which acts as a diffusion of the pore pressure with a
  /// diffusivity of order h^2/dt next to the wall; `none` keeps the plain continuity sum.
  NearStructureDensity near_structure_density = NearStructureDensity::shepard;
  /// shepard: eq 23 on the pore water's intrinsic density (true) or on its apparent density
  bool intrinsic_reinitialisation = true;
  /// shepard: eq 23 on the water's deviation from the hydrostatic density (true) or on the
  /// density itself (false: the one-sided Shepard average pumps density from the deeper
  /// neighbours)
  bool hydrostatic_reinitialisation = true;
  double step_factor = 0.25; ///< dt <= factor d0 / max |v_surface|

  void declare(ParameterVisitor& v);
};

/// Totals of the last contact evaluation.
struct ContactStatistics {
  std::size_t contacts = 0;     ///< particles in contact
  double max_penetration = 0.0; ///< largest d0 - d before the correction [m]
};

template <int dim>
class ContactModel {
public:
  ContactModel(const ContactParameters& params, double dx, double support);

  const ContactParameters& parameters() const { return params_; }
  /// The contact distance d0 [m].
  double contact_distance() const { return d0_; }

  /// The structure's current surface (world frame); an open surface is closed by joining its
  /// ends for the support-domain truncation.
  void set_surface(const ContactSurface& surface);
  const ContactSurface& surface() const { return surface_; }
  const Occluder<dim>& occluder() const { return occluder_; }

  /// Marks the particles within `radius` of the structure (p.near) and attaches the occluder.
  void mark_near(ParticleArrays<dim>& p, double radius) const;

  /// Adds the contact accelerations of this step to the particles of `phase` near the
  /// structure (friction for the soil, eq 22; the water is frictionless) and appends one record
  /// per contact to `records`: the closest surface point, the reaction on the structure (world
  /// frame), the segment of that point and `phase`.
  ContactStatistics apply(ParticleArrays<dim>& p, ContactPhase phase, double dt_prev, double dt,
                          ContactRecords& records) const;

  /// dt <= step_factor d0 / max |vertex velocity| (infinite for a structure at rest).
  double time_step_limit() const;

private:
  /// Closest surface point of x: segment, local coordinate, point, outward normal, signed
  /// distance (negative inside the structure).
  struct Closest {
    std::size_t segment = 0;
    double xi = 0.0;
    Vec<dim> point = Vec<dim>::Zero();
    Vec<dim> normal = Vec<dim>::Zero();
    double distance = 0.0;
  };
  Closest closest(const Vec<dim>& x) const;

  ContactParameters params_;
  double d0_, support_;
  ContactSurface surface_;
  Occluder<dim> occluder_;
};

} // namespace caisson::sph
