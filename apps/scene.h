#pragma once
/// @file
/// A scene: what to build, which parameters it reads, which columns it adds to the time series,
/// and how its result is checked against its reference.  The run loop (run.h) is shared by all
/// scenes; a scene composes physics modules, it does not copy them.

#include <memory>
#include <string>
#include <vector>

#include "common/json.h"
#include "common/output_mesh.h"
#include "common/parameters.h"
#include "common/state.h"
#include "sph/solver/system.h"

namespace caisson::app {

/// Output settings (section "Output").
struct OutputParameters {
  double particle_interval = 0.1;    ///< time between particle outputs [s]; 0 = first and last
  double timeseries_interval = 0.01; ///< time between time-series rows [s]; 0 = every step
  bool particles = true;             ///< write particle fields (HDF5 + XDMF)
  bool plots = true;                 ///< make the PNG plots at the end
  double checkpoint_interval = 0.0;  ///< time between checkpoints [s]; 0 = none
  int checkpoint_keep = 2;           ///< newest checkpoints kept

  void declare(ParameterVisitor& v);
};

/// The interface every scene implements.
class Scene {
public:
  virtual ~Scene() = default;

  /// The scene type (the value of Scene/type).
  virtual std::string type() const = 0;
  /// Declares every parameter the scene uses: its own section and those of its modules.
  /// Called twice: once to declare (defaults), once to read the parsed values.
  virtual void declare(ParameterVisitor& v) = 0;
  /// Cross-parameter checks after reading (InputError naming the parameter).
  virtual void check() const {}
  /// The checks of the sections a kind of scene shares (ParticleScene: Time); main() calls it
  /// before check().
  virtual void check_common() const {}
  /// Builds everything the scene needs (only that).
  virtual void build() = 0;

  /// The particle system (null for a scene without particles).
  virtual sph::ParticleSystem<2>* particles() { return nullptr; }
  /// Advances one step; returns the step taken.  Default: the SPH-only step.
  virtual sph::TimeStepChoice step();
  /// Simulated end time [s].
  virtual double end_time() const = 0;
  /// Whether the run ends now, before end_time() (e.g. a free caisson that has reached its final
  /// depth); the time loop asks after every step.
  virtual bool finished() const { return false; }
  /// The output settings.
  virtual const OutputParameters& output() const = 0;

  /// The meshes written with the particles at each particle output (a structure's outline, an
  /// FE mesh; world frame; docs/output.md).  Default: none.
  virtual std::vector<OutputMesh> output_meshes() const { return {}; }
  /// Called at each particle output time (even with Output/particles = false): the scene's own
  /// files of that time (the FE caisson's VTU).  Default: none.
  virtual void write_output_time(const std::string& /*out_dir*/) {}

  /// The scene's own time-series columns and their values at the current state.
  virtual std::vector<std::string> columns() const { return {}; }
  virtual std::vector<double> values() { return {}; }

  /// After the last step: errors against the reference (summary["errors"]), scene figures, and
  /// any extra files (CSV for the plots).
  virtual void finish(const std::string& out_dir, Json& summary) = 0;
  /// The plot script in apps/scripts (empty = none); it is called as `python3 script OUT_DIR`.
  virtual std::string plot_script() const { return ""; }

  /// Restart (sph/io/checkpoint.h): whether the scene can write checkpoints and continue from
  /// one bit-for-bit, and what it keeps beyond the particles (accumulators, counters, the
  /// structure's state).  load_state() is called after build().
  virtual bool restartable() const { return false; }
  /// The parameters a restart may change: those that cannot alter the model (geometry,
  /// resolution, materials, numerics), only how far it runs and what it writes.  Every other
  /// difference from the checkpoint's parameters is refused (main.cc).  Default: Output/*.
  virtual std::vector<std::string> restart_free_parameters() const;
  virtual void save_state(StateArchive& /*archive*/) const {}
  virtual void load_state(const StateArchive& /*archive*/) {}

  /// Scenes without a time loop (FE only) return false and do their work in run_static().
  virtual bool has_time_loop() const { return true; }
  virtual void run_static(const std::string& /*out_dir*/, Json& /*summary*/) {}
};

/// The scene types, in the order --help lists them.
std::vector<std::string> scene_types();
/// Creates a scene by type; throws InputError for an unknown type.
std::unique_ptr<Scene> make_scene(const std::string& type);

/// The kinetic energy sum m |v|^2 / 2 [J/m] and the largest speed |v| [m/s] of particle phases,
/// for a scene's time series: `Motion().add(soil).add(water)`.
struct Motion {
  double kinetic_energy = 0;
  double max_speed = 0;
  /// Adds the particles of `phase` (integer-level velocities), in index order.
  Motion& add(const sph::ParticleArrays<2>& phase);
};

/// The parameters every particle scene has (sections Time, Kernel, Output, Gravity) and the
/// particle system they build; scenes derive from it.
class ParticleScene : public Scene {
public:
  sph::ParticleSystem<2>* particles() override { return system_.get(); }
  double end_time() const override { return time_.end_time; }
  const OutputParameters& output() const override { return output_; }
  /// Time/min_dt <= Time/max_dt.
  void check_common() const override;
  /// Output/* and Time/end_time.
  std::vector<std::string> restart_free_parameters() const override;

protected:
  /// Declares Time, Kernel and Output (a scene calls it from declare()).  A scene whose
  /// end_time() does not use Time/end_time says so in `end_time_doc`, the entry's documentation.
  void declare_common(ParameterVisitor& v, const std::string& end_time_doc = "");
  /// Creates the particle system with spacing dx, the value of the parameter `dx_parameter`
  /// ("Caisson/dx").
  void make_system(double dx, const std::string& dx_parameter);

  sph::TimeSteppingParameters time_;
  sph::KernelParameters kernel_;
  OutputParameters output_;
  double gravity_ = 9.81; ///< |g| [m/s^2], acting in -y
  std::unique_ptr<sph::ParticleSystem<2>> system_;
};

} // namespace caisson::app
