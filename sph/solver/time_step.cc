#include "sph/solver/time_step.h"

#include <cmath>

#include "common/error.h"

namespace caisson::sph {

void TimeSteppingParameters::declare(ParameterVisitor& v, const std::string& end_time_doc) {
  v.real("end_time", end_time, "s", Range::positive(),
         end_time_doc.empty() ? "Simulated end time" : end_time_doc);
  v.real("acoustic_factor", acoustic_factor, "-", Range::open_closed(0.0, 1.0),
         "Courant number C_a of the acoustic criterion dt <= C_a h / (c + |v|)");
  v.real("force_factor", force_factor, "-", Range::open_closed(0.0, 1.0),
         "Factor C_f of the body-force criterion dt <= C_f sqrt(h / |a|)");
  v.real("viscous_factor", viscous_factor, "-", Range::open_closed(0.0, 1.0),
         "Factor C_v of the viscous criterion dt <= C_v h^2 / nu");
  v.real("fixed_dt", fixed_dt, "s", Range::non_negative(),
         "Fixed time step; 0 = automatic. A fixed step above a stable limit is refused");
  v.real("max_dt", max_dt, "s", Range::positive(), "Largest automatic time step");
  v.real("min_dt", min_dt, "s", Range::positive(),
         "An automatic step below this stops the run as unstable");
  v.integer("reorder_interval", reorder_interval, Range::closed(0, 1e9),
            "Sort the particles by cell every N steps for memory locality; 0 = never");
  v.flag("mixture_acoustic", mixture_acoustic,
         "With soil and pore water: bound the step also by the undrained P-wave of the mixture, "
         "dt <= C_a h / c_u, c_u^2 = (M + K_f / n) / ((1 - n) rho_s + n rho_f) with M and K_f "
         "from the phases' signal speeds; it exceeds both phases' speeds where neither "
         "dominates (docs/validation.md, Terzaghi)");
}

void TimeSteppingParameters::check(const std::string& section) const {
  check_ranges(*this, section);
  if (min_dt > max_dt)
    throw_out_of_range(with_section(section, "min_dt"), min_dt, Range::open_closed(0.0, max_dt),
                       "s",
                       "at most " + with_section(section, "max_dt") + " = " + format_real(max_dt) +
                           " s, the largest step");
}

const TimeStepLimit& TimeStepChoice::limiting() const {
  for (const auto& l : limits)
    if (l.criterion == criterion)
      return l;
  static const TimeStepLimit none{"none", 0.0, "", -1};
  return none;
}

void clamp_to_end_time(TimeStepChoice& choice, double now, double end_time) {
  const double left = end_time - now;
  if (choice.dt > left && left > 0)
    choice.dt = left;
}

TimeStepChoice choose_time_step(const TimeSteppingParameters& params,
                                const std::vector<TimeStepLimit>& limits,
                                const std::function<std::string(const TimeStepLimit&)>& describe) {
  TimeStepChoice choice;
  choice.limits = limits;
  choice.dt = params.max_dt;
  choice.criterion = "max_dt";
  for (const auto& l : limits) {
    if (!(l.dt > 0) || !std::isfinite(l.dt)) {
      throw InstabilityError("Unstable: the '" + l.criterion + "' time-step limit is " +
                             std::to_string(l.dt) + " s" +
                             (l.particle >= 0 ? " at " + describe(l) : std::string()) + ".");
    }
    if (l.dt < choice.dt) {
      choice.dt = l.dt;
      choice.criterion = l.criterion;
    }
  }
  if (params.fixed_dt > 0) {
    if (params.fixed_dt > choice.dt * (1 + 1e-12)) {
      const auto& l = choice.limiting();
      throw InstabilityError("The fixed time step Time/fixed_dt = " + format_real(params.fixed_dt) +
                             " s exceeds the stable limit " + format_real(choice.dt) +
                             " s of the '" + choice.criterion + "' criterion" +
                             (l.particle >= 0 ? " (set by " + describe(l) + ")" : std::string()) +
                             ".");
    }
    choice.dt = params.fixed_dt;
    choice.criterion = "fixed";
    return choice;
  }
  if (choice.dt < params.min_dt) {
    const auto& l = choice.limiting();
    throw InstabilityError("Unstable: the time step fell to " + format_real(choice.dt) +
                           " s (below Time/min_dt = " + format_real(params.min_dt) +
                           " s), limited by the '" + choice.criterion + "' criterion" +
                           (l.particle >= 0 ? " at " + describe(l) : std::string()) + ".");
  }
  return choice;
}

template <int dim>
void leapfrog_kick(ParticleArrays<dim>& p, double dt_prev, double dt) {
  const double kick = 0.5 * (dt_prev + dt);
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static)
  for (long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    p.v_half[i] += kick * p.a[i];
    p.rho_half[i] += kick * p.drho[i];
  }
}

template <int dim>
void leapfrog_drift(ParticleArrays<dim>& p, double dt) {
  const double half = 0.5 * dt;
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static)
  for (long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    p.x[i] += dt * p.v_half[i];
    p.v[i] = p.v_half[i] + half * p.a[i];
    p.rho[i] = p.rho_half[i] + half * p.drho[i];
  }
}

template <int dim>
void leapfrog_update(ParticleArrays<dim>& p, double dt_prev, double dt) {
  leapfrog_kick(p, dt_prev, dt);
  leapfrog_drift(p, dt);
}

template void leapfrog_kick(ParticleArrays<2>&, double, double);
template void leapfrog_kick(ParticleArrays<3>&, double, double);
template void leapfrog_drift(ParticleArrays<2>&, double);
template void leapfrog_drift(ParticleArrays<3>&, double);
template void leapfrog_update(ParticleArrays<2>&, double, double);
template void leapfrog_update(ParticleArrays<3>&, double, double);

} // namespace caisson::sph
