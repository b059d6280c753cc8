#pragma once
/// @file
/// Time-step criteria and the leapfrog integrator.
///
/// Leapfrog (Bui et al. 2008, after Libersky & Petschek): positions at integer levels, velocity
/// and density (and soil stress) at half levels; one rate evaluation per step at the predicted
/// integer state:
///   predicted   v_n = v_{n-1/2} + dt_{n-1}/2 a_{n-1},   rho_n likewise
///   evaluate    a_n, drho_n at (x_n, v_n, rho_n)
///   kick        v_{n+1/2} = v_{n-1/2} + (dt_{n-1} + dt_n)/2 a_n,   rho_{n+1/2} likewise
///   drift       x_{n+1} = x_n + dt_n v_{n+1/2}
/// with v_{-1/2} = v_0 and dt_{-1} = 0 at the start.  The step is chosen after the evaluation
/// from every active criterion (acoustic CFL, body force, viscous; later phases add theirs):
///   acoustic  dt <= C_a h / max_a (c_a + |v_a|)
///   force     dt <= C_f sqrt(h / max_a |a_a|)
///   viscous   dt <= C_v h^2 rho0 / mu
///   mixture   dt <= C_a h / c_u (optional): c_u^2 = (M + K_f / n) / rho_sat, the undrained P-wave
///             of soil and pore water held together by the drag
/// The smallest limit wins; its name goes to the time series (`dt_criterion`).

#include <functional>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "sph/core/particles.h"

namespace caisson::sph {

/// Parameters of the time stepping (section "Time").
struct TimeSteppingParameters {
  double end_time = 1.0;         ///< [s]
  double acoustic_factor = 0.25; ///< C_a
  double force_factor = 0.25;    ///< C_f
  double viscous_factor = 0.125; ///< C_v
  double fixed_dt = 0.0;         ///< user step [s]; 0 = automatic
  double max_dt = 1.0;           ///< upper bound of the automatic step [s]
  double min_dt = 1e-12;         ///< a step below this stops the run as unstable [s]
  int reorder_interval = 20;     ///< sort particles by cell every N steps (0 = never)
  /// With soil and pore water: bound the step also by the undrained P-wave of the drag-locked
  /// mixture, dt <= C_a h / c_u (ParticleSystem::time_step_limits).  Off by default, so that
  /// the scenes whose step it would change (the caisson's, by 0.4%) keep their results.
  bool mixture_acoustic = false;

  /// Declares (or reads) every entry; a non-empty `end_time_doc` replaces the documentation of
  /// end_time (for a scene that takes its end time from other parameters and ignores it).
  void declare(ParameterVisitor& v, const std::string& end_time_doc = "");
  /// Re-checks the ranges and min_dt <= max_dt (InputError naming "<section>/<key>").
  void check(const std::string& section = "Time") const;
};

/// One time-step limit: its criterion, value, and the particle that sets it.
struct TimeStepLimit {
  std::string criterion; ///< "acoustic", "force", "viscous", ...
  double dt = 0.0;       ///< [s]
  std::string phase;     ///< phase of the limiting particle ("" if none)
  int particle = -1;     ///< index of the limiting particle in its phase (-1 if none)
};

/// The chosen step and every active limit.
struct TimeStepChoice {
  double dt = 0.0;
  std::string criterion;
  std::vector<TimeStepLimit> limits;

  /// The limit that set the step.
  const TimeStepLimit& limiting() const;
};

/// Shortens the chosen step so that the run ends exactly at `end_time`: dt = end_time - now when
/// the step would pass it and it is still ahead (the last step of Scene::step and
/// coupling::coupled_step).
void clamp_to_end_time(TimeStepChoice& choice, double now, double end_time);

/// Picks the step: the smallest limit (capped by max_dt), or the fixed step if the user set one
/// and it is stable; throws InstabilityError if the fixed step exceeds a limit or the automatic
/// step falls below min_dt.  `describe` names a particle ("water particle 12 (id 40) at (x, y)").
TimeStepChoice choose_time_step(const TimeSteppingParameters& params,
                                const std::vector<TimeStepLimit>& limits,
                                const std::function<std::string(const TimeStepLimit&)>& describe);

/// The leapfrog kick of the common arrays: v_half and rho_half advance by (dt_prev + dt)/2 with
/// the rates a and drho.
template <int dim>
void leapfrog_kick(ParticleArrays<dim>& p, double dt_prev, double dt);

/// The leapfrog drift and prediction: x advances by dt v_half; v and rho are predicted at the
/// next integer level with the rates a and drho.
template <int dim>
void leapfrog_drift(ParticleArrays<dim>& p, double dt);

/// Kick, then drift (see the file comment).
template <int dim>
void leapfrog_update(ParticleArrays<dim>& p, double dt_prev, double dt);

} // namespace caisson::sph
