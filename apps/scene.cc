#include "apps/scene.h"

#include <algorithm>

namespace caisson::app {

void OutputParameters::declare(ParameterVisitor& v) {
  Section s(v, "Output");
  v.real("particle_interval", particle_interval, "s", Range::non_negative(),
         "Time between particle outputs (HDF5 + XDMF); 0 = first and last state only");
  v.real("timeseries_interval", timeseries_interval, "s", Range::non_negative(),
         "Time between rows of timeseries.csv; 0 = every step");
  v.flag("particles", particles, "Write the particle fields");
  v.flag("plots", plots, "Make the PNG plots at the end (needs python3-matplotlib)");
  v.real("checkpoint_interval", checkpoint_interval, "s", Range::non_negative(),
         "Simulated time between checkpoints (checkpoints/step_N.h5, also one at the end); 0 = "
         "none.  Only scenes that support --restart write them");
  v.integer("checkpoint_keep", checkpoint_keep, Range::closed(1, 1000),
            "Number of the newest checkpoints kept (older ones are deleted)");
}

Motion& Motion::add(const sph::ParticleArrays<2>& phase) {
  for (std::size_t i = 0; i < phase.size(); ++i) {
    kinetic_energy += 0.5 * phase.m[i] * phase.v[i].squaredNorm();
    max_speed = std::max(max_speed, phase.v[i].norm());
  }
  return *this;
}

std::vector<std::string> Scene::restart_free_parameters() const {
  return {"Output/particle_interval",   "Output/timeseries_interval",
          "Output/particles",           "Output/plots",
          "Output/checkpoint_interval", "Output/checkpoint_keep"};
}

std::vector<std::string> ParticleScene::restart_free_parameters() const {
  auto keys = Scene::restart_free_parameters();
  keys.push_back("Time/end_time");
  return keys;
}

void ParticleScene::check_common() const {
  time_.check("Time");
}

sph::TimeStepChoice Scene::step() {
  auto& sys = *particles();
  sys.update_neighbours();
  sys.compute_rates();
  auto choice = sys.choose_time_step();
  sph::clamp_to_end_time(choice, sys.time(), end_time());
  sys.integrate(choice.dt, choice.criterion);
  sys.check_state();
  return choice;
}

void ParticleScene::declare_common(ParameterVisitor& v, const std::string& end_time_doc) {
  {
    Section s(v, "Time");
    time_.declare(v, end_time_doc);
  }
  {
    Section s(v, "Kernel");
    kernel_.declare(v);
  }
  {
    Section s(v, "Gravity");
    v.real("g", gravity_, "m/s^2", Range::non_negative(),
           "Gravitational acceleration, acting in -y");
  }
  output_.declare(v);
}

void ParticleScene::make_system(double dx, const std::string& dx_parameter) {
  system_ = std::make_unique<sph::ParticleSystem<2>>(dx, kernel_, time_,
                                                     sph::Vec<2>(0.0, -gravity_), dx_parameter);
}

} // namespace caisson::app
