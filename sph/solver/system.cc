#include "sph/solver/system.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "sph/contact/reinitialisation.h"

namespace caisson::sph {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
using Clock = std::chrono::steady_clock;
} // namespace

void KernelParameters::declare(ParameterVisitor& v) {
  v.real("smoothing_ratio", smoothing_ratio, "-", smoothing_ratio_range(),
         "Smoothing length over particle spacing h/dx (Wendland C2, support 2h)");
}

template <int dim>
ParticleSystem<dim>::ParticleSystem(double dx, const KernelParameters& kernel,
                                    const TimeSteppingParameters& time, const Vec<dim>& gravity,
                                    const std::string& dx_parameter)
    : dx_(dx)
    , kernel_(kernel.smoothing_ratio * dx)
    , time_params_(time)
    , gravity_(gravity) {
  if (!(dx > 0))
    throw_out_of_range(dx_parameter, dx, Range::positive(), "m");
  check_ranges(kernel, "Kernel");
  time.check("Time");
}

template <int dim>
void ParticleSystem<dim>::initialise() {
  const bool porous = mixture && water && soil;
  if (mixture && !porous)
    throw std::logic_error("ParticleSystem: a mixture needs a water and a soil phase");
  if (porous) {
    water_model->set_pore_diffusion_factor(mixture->parameters().pore_water_diffusion);
    // rate: the re-initialisations of the density (eq 23 near a structure, the Shepard filter)
    // act on rho, not on the state rho~ that carries the pressure
    if (mixture->parameters().pore_density == PoreDensity::rate) {
      if (water_model->parameters().shepard_interval > 0)
        throw InputError("Mixture/pore_density = rate: Water/shepard_interval must be 0 (the "
                         "Shepard filter re-initialises the apparent density only)");
      if (contact && contact->parameters().near_structure_density == NearStructureDensity::shepard)
        throw InputError("Mixture/pore_density = rate needs Contact/near_structure_density = "
                         "corrected_continuity (eq 23 re-initialises the apparent density only)");
    }
    mixture->set_particle_spacing(dx_);
  }
  if (contact) {
    const bool corrected =
        contact->parameters().near_structure_density == NearStructureDensity::corrected_continuity;
    if (water_model)
      water_model->set_corrected_continuity_near_structure(corrected);
    if (soil_model)
      soil_model->set_corrected_continuity_near_structure(corrected);
  }
  if (water)
    water->resize_fields(porous);
  if (water && !water_model)
    throw std::logic_error("ParticleSystem: a water phase needs a water model");
  if (soil && !soil_model)
    throw std::logic_error("ParticleSystem: a soil phase needs a soil model");
  if (soil) {
    const bool fresh = soil->stress.size() != soil->size();
    soil->resize_fields(porous);
    if (fresh)
      for (std::size_t k = 0; k < soil->size(); ++k)
        soil->x0[k] = soil->x[k];
  }
  if (walls)
    walls->resize_fields(water != nullptr, soil != nullptr);
  domain_ = BoundingBox<dim>();
  if (water)
    domain_.extend(bounding_box(water->x));
  if (soil)
    domain_.extend(bounding_box(soil->x));
  if (walls) {
    domain_.extend(bounding_box(walls->x));
    // Walls never move: sort them into cell order once.
    CellGrid<dim> g;
    g.setup(bounding_box(walls->x), kernel_.support());
    CellList<dim> l;
    l.build(g, walls->x);
    permute_particles(*walls, l.index());
  }
  // Grow the domain box by half its size: a particle beyond it has escaped.
  const Vec<dim> size = domain_.upper - domain_.lower;
  domain_.lower -= 0.5 * size + Vec<dim>::Constant(kernel_.support());
  domain_.upper += 0.5 * size + Vec<dim>::Constant(kernel_.support());
  initialised_ = true;

  // One evaluation of the initial state, to check a user-fixed step before the run.
  update_neighbours();
  if (porous && mixture->parameters().pore_density == PoreDensity::rate) {
    // the intrinsic density as a state: rho / n of the initial porosity (a restart reads it
    // from the checkpoint; one written without it continues with rho / n)
    update_porosity();
    water->initialise_pore_density();
  }
  compute_rates();
  try {
    choose_time_step();
  } catch (const InstabilityError& e) {
    if (time_params_.fixed_dt > 0)
      throw InputError(e.what());
    throw;
  }
}

template <int dim>
void ParticleSystem<dim>::set_structure_surface(const ContactSurface& surface) {
  if (!contact)
    throw std::logic_error("ParticleSystem: set_structure_surface needs a contact model");
  contact->set_surface(surface);
}

template <int dim>
const ContactStatistics& ParticleSystem<dim>::apply_contact(double dt) {
  contacts_.clear();
  contact_stats_ = ContactStatistics();
  if (!contact)
    return contact_stats_;
  const auto t0 = Clock::now();
  if (water) {
    const auto s = contact->apply(*water, ContactPhase::water, dt_prev_, dt, contacts_);
    contact_stats_.contacts += s.contacts;
    contact_stats_.max_penetration = std::max(contact_stats_.max_penetration, s.max_penetration);
  }
  if (soil) {
    const auto s = contact->apply(*soil, ContactPhase::soil, dt_prev_, dt, contacts_);
    contact_stats_.contacts += s.contacts;
    contact_stats_.max_penetration = std::max(contact_stats_.max_penetration, s.max_penetration);
  }
  timers_.interactions += seconds_since(t0);
  return contact_stats_;
}

template <int dim>
void ParticleSystem<dim>::update_neighbours() {
  const auto t0 = Clock::now();
  BoundingBox<dim> box;
  if (water)
    box.extend(bounding_box(water->x));
  if (soil)
    box.extend(bounding_box(soil->x));
  if (walls)
    box.extend(bounding_box(walls->x));
  grid_.setup(box, kernel_.support());
  const int every = time_params_.reorder_interval;
  const bool reorder = every > 0 && step_ % every == 0;
  if (water) {
    water_cells_.build(grid_, water->x);
    if (reorder) {
      permute_particles(*water, water_cells_.index());
      water_cells_.build(grid_, water->x);
    }
  }
  if (soil) {
    soil_cells_.build(grid_, soil->x);
    if (reorder) {
      permute_particles(*soil, soil_cells_.index());
      soil_cells_.build(grid_, soil->x);
    }
  }
  if (walls)
    wall_cells_.build(grid_, walls->x);
  if (contact) {
    // Near the structure: within a kernel support plus the contact distance.
    const double radius = kernel_.support() + contact->contact_distance();
    if (water)
      contact->mark_near(*water, radius);
    if (soil)
      contact->mark_near(*soil, radius);
  }
  timers_.neighbours += seconds_since(t0);
}

template <int dim>
const SystemRates& ParticleSystem<dim>::compute_rates() {
  const auto t0 = Clock::now();
  if (contact && contact->parameters().near_structure_density == NearStructureDensity::shepard) {
    if (water) {
      std::function<double(const Vec<dim>&)> hydrostatic;
      if (contact->parameters().hydrostatic_reinitialisation && water_model)
        hydrostatic = [this](const Vec<dim>& x) { return water_model->hydrostatic_density(x); };
      reinitialise_density_near(
          *water, grid_, water_cells_, kernel_,
          mixture && contact->parameters().intrinsic_reinitialisation ? &water->n : nullptr,
          hydrostatic);
    }
    if (soil)
      reinitialise_density_near(*soil, grid_, soil_cells_, kernel_, nullptr);
  }
  if (mixture)
    update_porosity();
  if (water) {
    const int shepard = water_model->parameters().shepard_interval;
    if (shepard > 0 && step_ > 0 && step_ % shepard == 0)
      water_model->shepard_filter(*water, grid_, water_cells_, kernel_);
    water_model->update_pressure(*water);
    if (walls)
      extrapolate_water_to_walls(*walls, *water, grid_, water_cells_, kernel_, *water_model);
    rates_.water = water_model->compute_rates(*water, grid_, water_cells_, walls.get(),
                                              walls ? &wall_cells_ : nullptr, kernel_);
  }
  if (mixture)
    mixture->compute_pore_pressure(*soil, *water, grid_, water_cells_, soil_cells_, kernel_,
                                   *water_model);
  if (soil) {
    if (walls)
      soil_model->extrapolate_to_walls(*walls, *soil, grid_, soil_cells_, kernel_);
    rates_.soil = soil_model->compute_rates(*soil, grid_, soil_cells_, walls.get(),
                                            walls ? &wall_cells_ : nullptr, kernel_);
  }
  if (mixture)
    mixture->add_interaction(*soil, *water);
  timers_.interactions += seconds_since(t0);
  return rates_;
}

template <int dim>
void ParticleSystem<dim>::update_porosity() {
  mixture->update_porosity(*water, *soil, grid_, water_cells_, soil_cells_, kernel_);
}

template <int dim>
std::vector<TimeStepLimit> ParticleSystem<dim>::time_step_limits() const {
  std::vector<TimeStepLimit> limits;
  const double h = kernel_.h();
  if (water && water->size() > 0) {
    const auto& r = rates_.water;
    limits.push_back({"acoustic", time_params_.acoustic_factor * h / r.max_signal_speed, "water",
                      r.max_signal_particle});
    if (r.max_acceleration > 0)
      limits.push_back({"force", time_params_.force_factor * std::sqrt(h / r.max_acceleration),
                        "water", r.max_acceleration_particle});
    const double mu = water_model->parameters().dynamic_viscosity;
    if (mu > 0)
      limits.push_back(
          {"viscous",
           time_params_.viscous_factor * h * h * water_model->parameters().reference_density / mu,
           "water", -1});
  }
  if (soil && soil->size() > 0) {
    const auto& r = rates_.soil;
    limits.push_back({"soil_acoustic", time_params_.acoustic_factor * h / r.max_signal_speed,
                      "soil", r.max_signal_particle});
    if (r.max_acceleration > 0)
      limits.push_back({"soil_force", time_params_.force_factor * std::sqrt(h / r.max_acceleration),
                        "soil", r.max_acceleration_particle});
  }
  if (time_params_.mixture_acoustic && mixture && soil && water && soil->size() > 0 &&
      water->size() > 0) {
    // The undrained P-wave of the drag-locked mixture (docs/validation.md, Terzaghi): where the
    // drag holds the phases together, the skeleton's constrained modulus M and the pore water's
    // K_f / n act on the saturated density, c_u^2 = (M + K_f / n) / ((1 - n) rho~_s + n rho~_f),
    // faster than either phase's own speed when neither dominates (139 m/s against 92 and
    // 100 m/s in consolidation.prm: the 40-row column's top rows went unstable at the phases'
    // step).  M = rho_s c_s^2 and K_f = rho~_f c_f^2 from the phases' signal speeds; c_u^2 is
    // the mean of c_s^2 and c_f^2 / n^2 weighted by rho_s and n rho~_f, so it exceeds c_s only
    // where c_f / n > c_s (the caisson's deep water at c_f = 30 m/s: its step would be 0.4%
    // smaller, so Time/mixture_acoustic is off by default).
    const double n = soil_model->parameters().porosity;
    const double rho_s = (1.0 - n) * soil_model->parameters().grain_density;
    const double rho_f = water_model->parameters().reference_density;
    const double cs = rates_.soil.max_signal_speed, cf = rates_.water.max_signal_speed;
    const double cu = std::sqrt((rho_s * cs * cs + rho_f * cf * cf / n) / (rho_s + n * rho_f));
    if (n > 0 && cu > 0)
      limits.push_back({"mixture_acoustic", time_params_.acoustic_factor * h / cu, "", -1});
  }
  if (contact) {
    const double limit = contact->time_step_limit();
    if (std::isfinite(limit))
      limits.push_back({"contact", limit, "", -1});
  }
  if (mixture && mixture->parameters().drag == DragIntegration::explicit_)
    limits.push_back(
        {"drag", mixture->parameters().drag_factor * mixture->relaxation_time(), "", -1});
  return limits;
}

template <int dim>
TimeStepChoice
ParticleSystem<dim>::choose_time_step(const std::vector<TimeStepLimit>& extra) const {
  auto limits = time_step_limits();
  limits.insert(limits.end(), extra.begin(), extra.end());
  return sph::choose_time_step(time_params_, limits,
                               [this](const TimeStepLimit& l) { return describe(l); });
}

template <int dim>
void ParticleSystem<dim>::integrate(double dt, const std::string& criterion) {
  const auto t0 = Clock::now();
  dt_criterion_ = criterion;
  if (soil) {
    soil_model->update_stress(*soil, dt_prev_, dt);
    if (walls) // the Coulomb walls' friction, after every other acceleration (the contact's)
      soil_model->apply_wall_friction(*soil, dt_prev_, dt);
  }
  if (water) {
    leapfrog_kick(*water, dt_prev_, dt);
    pore_density_kick(*water, dt_prev_, dt);
  }
  if (soil)
    leapfrog_kick(*soil, dt_prev_, dt);
  if (mixture)
    mixture->solve_drag(*soil, *water, 0.5 * (dt_prev_ + dt));
  if (water) {
    leapfrog_drift(*water, dt);
    pore_density_drift(*water, dt);
  }
  if (soil)
    leapfrog_drift(*soil, dt);
  time_ += dt;
  dt_prev_ = dt;
  ++step_;
  timers_.integration += seconds_since(t0);
}

template <int dim>
std::string ParticleSystem<dim>::describe(const std::string& phase, int particle) const {
  std::ostringstream s;
  const auto write = [&](const auto& p) {
    if (particle < 0 || static_cast<std::size_t>(particle) >= p.size()) {
      s << phase << " particle " << particle;
      return;
    }
    const auto k = static_cast<std::size_t>(particle);
    s << phase << " particle " << particle << " (id " << p.id[k] << ") at (";
    for (int d = 0; d < dim; ++d)
      s << (d ? ", " : "") << format_real(p.x[k][d]);
    s << ")";
  };
  if (phase == "water" && water)
    write(*water);
  else if (phase == "soil" && soil)
    write(*soil);
  else if (phase == "wall" && walls)
    write(*walls);
  else
    s << phase << " particle " << particle;
  return s.str();
}

template <int dim>
void ParticleSystem<dim>::check_state() const {
  const auto t0 = Clock::now();
  const auto check = [&](const auto& p, const std::string& name, double rho0, const auto& density) {
    const long n = static_cast<long>(p.size());
    long bad = n;
    const auto is_bad = [&](std::size_t k) {
      const bool finite = p.x[k].allFinite() && p.v[k].allFinite() && std::isfinite(p.rho[k]);
      const double ratio = density(k) / rho0;
      bool outside = false;
      for (int d = 0; d < dim; ++d)
        outside = outside || p.x[k][d] < domain_.lower[d] || p.x[k][d] > domain_.upper[d];
      return !finite || !(ratio > kMinDensityRatio && ratio < kMaxDensityRatio) || outside;
    };
#pragma omp parallel for schedule(static) reduction(min : bad)
    for (long i = 0; i < n; ++i)
      if (is_bad(static_cast<std::size_t>(i)))
        bad = std::min(bad, i);
    if (bad == n)
      return;
    const auto k = static_cast<std::size_t>(bad);
    std::string cause;
    if (!(p.x[k].allFinite() && p.v[k].allFinite() && std::isfinite(p.rho[k])))
      cause = "non-finite position, velocity or density";
    else if (!(density(k) / rho0 > kMinDensityRatio && density(k) / rho0 < kMaxDensityRatio))
      cause = "density ratio rho/rho0 = " + format_real(density(k) / rho0) + " outside " +
              Range::open(kMinDensityRatio, kMaxDensityRatio).to_string();
    else
      cause = "particle left the domain";
    throw InstabilityError(
        "Unstable at t = " + format_real(time_) + " s (step " + std::to_string(step_) +
        ", dt = " + format_real(dt_prev_) + " s" +
        (dt_criterion_.empty() ? std::string() : " set by the '" + dt_criterion_ + "' criterion") +
        "): " + cause + " at " + describe(name, static_cast<int>(bad)) + ".");
  };
  // Water: the intrinsic density (in a mixture the apparent one is n rho~).
  if (water)
    check(*water, "water", water_model->eos().rho0(),
          [&](std::size_t k) { return water->intrinsic_density(k); });
  if (soil)
    check(*soil, "soil", soil_model->parameters().dry_density(),
          [&](std::size_t k) { return soil->rho[k]; });
  timers_.integration += seconds_since(t0);
}

template <int dim>
void ParticleSystem<dim>::refresh_output_fields() {
  if (water)
    water_model->update_pressure(*water);
}

template <int dim>
void ParticleSystem<dim>::set_clock(double time, long step, double dt_prev,
                                    const std::string& criterion) {
  time_ = time;
  step_ = step;
  dt_prev_ = dt_prev;
  dt_criterion_ = criterion;
}

template class ParticleSystem<2>;
template class ParticleSystem<3>;

} // namespace caisson::sph
