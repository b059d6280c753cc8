/// The main job: the whole sinking process of an open caisson into saturated ground with
/// underwater excavation (the seed paper's section 3, validation.md section 7), in rigid or FE
/// caisson mode.
///
/// Half model in plane strain: the soil block [0, W] x [0, H] (soil and pore-water particles
/// overlapping), the symmetry plane x = 0 free-slip (boundary I), the far side and the bottom
/// no-slip (II), the water table at the soil surface.  The caisson wall (outer face at x_outer,
/// thickness D, 45-degree blade on the inner side) starts with its blade tip at the soil surface
/// and is moved by its velocity schedule (Structure/Motion) until the blade is at
/// Caisson/final_depth.  Each step (step()):
///   1. excavation, when due (section 3.1, eqs 26-28, sph/solver/excavation.h): once the blade
///      depth passes excavation_start, each time the caisson has advanced by excavation_step the
///      soil particles inside the well (x below the inner face less the clearance) above the
///      level excavation_level over the blade tip are removed and the water replenished;
///   2. particles thrown out of the model are removed and counted (remove_out_particles());
///   3. coupling::coupled_step(): surface -> contact (eqs 20-22, friction for soil, none for
///      water) -> structure (rigid: the frame; fem: the deal.II solve under the mapped contact
///      tractions) -> particles;
///   4. the contact forces are summed by face into the records (caisson_record.h), and a report
///      is written at each report depth.
///
/// Choices where the paper is silent (also in docs/caisson.md): caisson height 48 m; the
/// excavation step 0.6 m (dx/4) of advance and level at the blade tip; the contact forces that
/// give the sidewall pressure and the resistance are averaged over the last averaging_window of
/// blade advance before each report depth (the contact forces are per-step corrections, noisy
/// from step to step); EPWP "under the blade" is the mean over the water particles in the box
/// below the blade of width D and height epwp_box_height.
///
/// Self-weight sinking (Structure/Motion/mode = free; docs/caisson.md, "Self-weight sinking"):
/// the frame follows Newton's law M dv/dt = F_contact,y + F_b - M g - F_jack with M =
/// Structure/density times the wall section (per m of wall, plane strain: the half model's one
/// wall) plus Caisson/ballast; with Water/hydrostatic_split the water particles' contact forces
/// carry only the excess pore pressure and the scene gives the hydrostatic buoyancy F_b
/// (Structure/Motion/buoyancy = given), without it the contacts carry it (= contact).  The
/// excavation is then driven by a schedule (Caisson/excavation_control = interval or rate) of the
/// inner soil level, never below the blade tip + excavation_level, with an optional pause; the run
/// ends at final_depth or at Time/end_time.  The records split the vertical forces exactly into the
/// weight G, the hydrostatic buoyancy F_w, the side friction R_f (outer, inner) and the blade
/// resistance R_b (the soil's on bevel and tip, plus the water's contact force beyond F_w), so that
/// G - F_w - R_f - R_b = -M dv/dt at every step.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <omp.h>

#include "apps/scene.h"
#include "apps/scene_types/caisson_record.h"
#include "apps/scene_types/fe_setup.h"
#include "apps/scene_types/mixture_setup.h"
#include "apps/scene_types/soil_setup.h"
#include "apps/scene_types/water_setup.h"
#include "common/error.h"
#include "common/state.h"
#include "coupling/coupled_step.h"
#include "coupling/structure.h"
#include "sph/core/lattice.h"
#include "sph/soil/wall_stress.h"
#include "sph/solver/excavation.h"

namespace caisson::app {

namespace {

using namespace caisson_scene;

/// The tank walls stand kWallFreeboard H above the soil surface (their top at 1.25 H): room for
/// the water the caisson displaces and the waves of the excavation.  A particle above the wall
/// top, or more than kOutMargin dx beyond the side walls or the bottom, is out of the model.
constexpr double kWallFreeboard = 0.25;
constexpr double kOutMargin = 0.5;
/// Depths closer than this count as reached (report depths, excavation levels) [m].
constexpr double kDepthTolerance = 1e-9;
/// The sidewall stress measure samples the soil this many dx outside the outer face (beyond the
/// kernel support 2h = 2.8 dx that the wall truncates; issue 14, docs/validation.md).
constexpr double kStressOffset = 3.0;
/// The layout version of the scene's restart state (save_state()).  Version 2 stored every value
/// under its own name; version 3 adds the water level and the bevel-normal EPWP profile, 4 the
/// sidewall stress measure, 5 the self-weight sinking (buoyancy sums, the excavation schedule,
/// the events).  Other
/// versions (version 1: values in a fixed order) are refused.
constexpr double kStateVersion = 5;

class CaissonScene : public ParticleScene {
public:
  CaissonScene() {
    structure_.geometry.height = 48.0; // the paper gives no height: 12 m above the soil at 36 m
    structure_.motion.tip_position = {43.2, 108.0};
    structure_.motion.velocity_schedule = "0:-1";
    time_.end_time = 36.0; // not used: end_time() is the time the schedule takes to final_depth
    output_.particle_interval = 3.0;
    output_.timeseries_interval = 0.1;
    output_.checkpoint_interval = 6.0; // every 6 m of sinking at 1 m/s (--restart)
    // The caisson's numerics (issue 13; docs/caisson.md, "Spurious pore pressure"): h = 1.41 dx,
    // where the square lattice's zero-energy modes have a positive stiffness (at 1.3 they grew
    // under the 1 MPa background pressure of the 108 m domain), and the hydrostatic split of the
    // water's pressure term.
    kernel_.smoothing_ratio = 1.41;
    water_.hydrostatic_split = true;
    // and the renormalised continuity next to the structure instead of eq 23, which drains
    // the pore pressure there (tests/coupling/test_pore_pressure_wall.cc)
    contact_.near_structure_density = sph::NearStructureDensity::corrected_continuity;
    // free mode: the split's water contacts carry no hydrostatic pressure; the scene adds it
    structure_.motion.buoyancy = coupling::FrameMotionParameters::Buoyancy::given;
  }

  std::string type() const override { return "caisson"; }

  void declare(ParameterVisitor& v) override {
    {
      Section s(v, "Caisson");
      declare_caisson(v);
    }
    declare_saturated(v, soil_, water_, mixture_);
    {
      Section s(v, "Contact");
      contact_.declare(v);
    }
    {
      Section s(v, "Structure");
      structure_.declare(v);
    }
    declare_common(v, "Structure/Motion/mode = free: the simulated end time (the run also ends "
                      "when the blade reaches Caisson/final_depth); prescribed: not used (the run "
                      "ends when the velocity schedule, Structure/Motion/velocity_schedule, has "
                      "brought the blade tip to Caisson/final_depth)");
  }

  void check() const override {
    structure_.check();
    check_block();
    check_free_motion();
    if (!free_motion())
      (void)sinking_end_time(); // a schedule that never reaches final_depth is refused here
    check_saturated_soil(soil_, mixture_);
    check_excavation();
  }

  /// Output/* and these may change at a restart (main.cc): the end depth, the band statistics.
  std::vector<std::string> restart_free_parameters() const override {
    auto keys = ParticleScene::restart_free_parameters();
    keys.insert(keys.end(), {"Caisson/final_depth", "Caisson/report_band"});
    return keys;
  }

  /// Prescribed: the time at which the schedule brings the blade to final_depth (computed once,
  /// in build()); free: Time/end_time.
  double end_time() const override { return end_time_; }
  /// Free motion: the blade has reached final_depth.
  bool finished() const override {
    return free_motion() && structure_object_ && depth() >= final_depth_ - kDepthTolerance;
  }

  void build() override {
    end_time_ = free_motion() ? time_.end_time : sinking_end_time();
    // the caisson's mass from its concrete section (and the ballast): the frame's M
    structure_.motion.mass_per_length = caisson_mass();
    make_system(dx_, "Caisson/dx");
    auto& sys = *system_;
    sys.soil_model = std::make_unique<sph::SoilModel<2>>(soil_, sys.gravity(), dx_);
    sys.water_model = std::make_unique<sph::WaterModel<2>>(water_, sys.gravity(), soil_depth_);
    // the time scaling (Caisson/time_scale S): the hydraulic conductivity S times larger, the
    // excavation schedule S times faster (T_v = c_v t / L^2 unchanged)
    sph::MixtureParameters mixture = mixture_;
    mixture.hydraulic_conductivity *= time_scale_;
    sys.mixture = std::make_unique<sph::MixtureModel<2>>(mixture, soil_.grain_density,
                                                         water_.reference_density, gravity_);
    const sph::Vec<2> lo(0, 0), hi(soil_width_, soil_depth_);
    add_saturated_soil(sys, initial_lattice(lo, hi), dx_);
    wall_top_ = soil_depth_ + kWallFreeboard * soil_depth_;
    add_tank_walls(sys, lo, sph::Vec<2>(soil_width_, wall_top_), dx_, [](const sph::Vec<2>& p) {
      return p[0] < 0 && p[1] >= 0 ? sph::WallSlip::free_slip : sph::WallSlip::no_slip;
    });
    initialise_saturated(sys, dx_, soil_depth_, soil_.initial_k0());
    sys.contact = std::make_unique<sph::ContactModel<2>>(contact_, dx_, sys.kernel().support());
    if (structure_.kind == coupling::StructureParameters::Kind::fem)
      mpi_ = start_mpi(1);
    // a wished-in-place caisson (Caisson/initial_depth): the tip starts that far down
    coupling::StructureParameters placed = structure_;
    placed.motion.tip_position[1] -= initial_depth_;
    structure_object_ = coupling::make_structure(placed, dx_);
    hold_end_ = free_motion() ? 0.0 : schedule_hold_end();
    sys.set_structure_surface(structure_object_->surface());
    sys.initialise();
    initial_soil_ = sys.soil->size();
    for (double m : sys.soil->m)
      out_soil_.initial_mass += m;
    for (double m : sys.water->m)
      out_water_.initial_mass += m;
    next_excavation_ = excavation_start_;
    inner_level_ = soil_depth_;
    dug_level_ = soil_depth_;
    next_tick_ = excavation_interval_ / time_scale_;
    last_time_ = 0.0;
    dig_clock_ = 0.0;
    event_.reset(0.0, depth());
    std::sort(report_depths_.begin(), report_depths_.end());
  }

  sph::TimeStepChoice step() override {
    if (excavate_ && excavation_control_ == ExcavationControl::advance &&
        depth() >= next_excavation_ - kDepthTolerance) {
      excavate(tip_y() + excavation_level_);
      next_excavation_ = std::max(next_excavation_, excavation_start_);
      while (next_excavation_ <= depth() + kDepthTolerance)
        next_excavation_ += excavation_step_;
    }
    if (excavate_ && excavation_control_ != ExcavationControl::advance)
      scheduled_excavation();
    remove_out_particles();
    update_water_level();
    step_buoyancy_ = buoyancy_now();
    if (structure_.motion.buoyancy == coupling::FrameMotionParameters::Buoyancy::given)
      structure_object_->set_buoyancy(step_buoyancy_);
    const auto choice = coupling::coupled_step(*system_, *structure_object_, end_time());
    accumulate(choice.dt);
    return choice;
  }

  /// The caisson's outline (rigid, or the deformed FE boundary; block "caisson") and, FE, the
  /// wall's mesh (block "caisson_fe").
  std::vector<OutputMesh> output_meshes() const override {
    return structure_object_->output_meshes();
  }
  /// FE: the wall's VTU of this output time (structure-NNNNN.vtu, structure.pvd).
  void write_output_time(const std::string& out_dir) override {
    structure_object_->write_fields(out_dir, system_->step_count(), system_->time());
  }

  std::vector<std::string> columns() const override {
    std::vector<std::string> names = {"depth",
                                      "outer_friction",
                                      "inner_friction",
                                      "blade_resistance",
                                      "total_resistance",
                                      "water_force_y",
                                      "epwp_blade",
                                      "contacts",
                                      "soil_particles",
                                      "removed_soil_mass",
                                      "excavation_momentum_error",
                                      "out_water_particles",
                                      "out_soil_particles",
                                      "drag_iterations",
                                      "water_level",
                                      "epwp_abs_max",
                                      "sinking_velocity",
                                      "weight",
                                      "buoyancy",
                                      "water_excess_force",
                                      "resistance",
                                      "sinking_coefficient",
                                      "force_imbalance",
                                      "inner_soil_depth",
                                      "excavating"};
    if (!epwp_wide_box_.empty())
      names.push_back("epwp_blade_wide");
    return names;
  }

  std::vector<double> values() override {
    const ForceAverages& a = row_;
    const double t = a.time > 0 ? a.time : 1.0;
    const double total = (a.outer_friction + a.inner_friction + a.blade) / t;
    std::vector<double> out = {depth(),
                               a.outer_friction / t,
                               a.inner_friction / t,
                               a.blade / t,
                               total,
                               a.water_vertical / t,
                               a.epwp_time > 0 ? a.epwp_blade / a.epwp_time : NAN,
                               static_cast<double>(system_->contact_statistics().contacts),
                               static_cast<double>(system_->soil->size()),
                               excavation_.removed_mass,
                               excavation_.momentum_error,
                               static_cast<double>(out_water_.count),
                               static_cast<double>(out_soil_.count),
                               static_cast<double>(system_->mixture->report().iterations),
                               system_->water_model->reference_level(),
                               std::abs(field_epwp_now_),
                               -structure_object_->motion().velocity[1],
                               weight(),
                               a.buoyancy / t,
                               water_excess(a) / t,
                               resistance(a) / t,
                               sinking_coefficient(a),
                               a.time > 0 ? force_imbalance(a) : NAN,
                               soil_depth_ - inner_level_,
                               excavating_now() ? 1.0 : 0.0};
    if (!epwp_wide_box_.empty()) // sampled at the row's step (no state: restarts unchanged)
      out.push_back(epwp_in_box(tip_x() - 0.5 * (structure_.geometry.thickness + epwp_wide_box_[0]),
                                tip_x() - 0.5 * (structure_.geometry.thickness - epwp_wide_box_[0]),
                                tip_y() - epwp_wide_box_[1], tip_y(), nullptr));
    if (a.time > 0) {
      resistance_rows_.push_back({depth(), a.outer_friction / t, a.inner_friction / t, a.blade / t,
                                  total, a.epwp_time > 0 ? a.epwp_blade / a.epwp_time : NAN});
      last_total_ = total;
    }
    row_.clear();
    return out;
  }

  void finish(const std::string& out_dir, Json& summary) override {
    // a report depth the run ended on (final_depth) that was not yet written (not after an
    // instability: only the reports of good states are kept)
    const bool failed = summary.contains("message");
    while (!failed && next_report_ < report_depths_.size() &&
           report_depths_[next_report_] <= depth() + 0.5 * dx_)
      write_report(report_depths_[next_report_++]);
    structure_object_->write_output(out_dir, system_->step_count(), system_->time());
    write_resistance_csv(out_dir + "/resistance.csv", resistance_rows_);
    for (const auto& rep : reports_) {
      write_report_files(out_dir, rep);
      add_report_summary(summary["reports"][depth_tag(rep.depth)], rep, resistance_rows_, band_);
    }
    summary["caisson_mode"] = structure_object_->kind_name();
    summary["final_blade_depth"] = depth();
    add_sinking_summary(summary);
    summary["excavations"] = static_cast<double>(excavation_.excavations);
    summary["removed_soil_particles"] = static_cast<double>(initial_soil_ - system_->soil->size());
    summary["removed_soil_mass"] = excavation_.removed_mass;
    summary["excavation_momentum_error"] = excavation_.momentum_error;
    summary["total_resistance_final"] = last_total_;
    // the largest |EPWP| of any water particle at any step: the spurious-pressure check
    summary["epwp_field_extreme"]["value"] = field_epwp_extreme_[0];
    summary["epwp_field_extreme"]["time"] = field_epwp_extreme_[1];
    summary["epwp_field_extreme"]["x"] = field_epwp_extreme_[2];
    summary["epwp_field_extreme"]["y"] = field_epwp_extreme_[3];
    summary["out_water_particles"] = static_cast<double>(out_water_.count);
    summary["out_soil_particles"] = static_cast<double>(out_soil_.count);
    summary["out_water_mass_fraction"] = out_water_.mass / out_water_.initial_mass;
    add_paper_comparison(summary);
  }

  std::string plot_script() const override { return "plot_caisson.py"; }

  bool restartable() const override { return true; }
  void save_state(StateArchive& a) const override;
  void load_state(const StateArchive& a) override;

private:
  /// The mass a phase has lost to removal at the model's bounds (remove_out()).
  struct OutParticles {
    std::size_t count = 0;   ///< particles removed
    double mass = 0;         ///< their mass [kg/m]
    double initial_mass = 0; ///< the phase's mass at the start [kg/m]
  };

  /// The excavation's driver (Caisson/excavation_control).
  enum class ExcavationControl { advance, interval, rate };
  static const std::vector<std::pair<std::string, ExcavationControl>>&
  excavation_control_options() {
    static const std::vector<std::pair<std::string, ExcavationControl>> options = {
        {"advance", ExcavationControl::advance},
        {"interval", ExcavationControl::interval},
        {"rate", ExcavationControl::rate}};
    return options;
  }
  /// The water level in the well while digging (Caisson/well_water): only "kept" (the water
  /// replenishment keeps the well connected to the outer water, eqs 26-28).
  enum class WellWater { kept };
  /// One stagnation (the window mean sinking speed below rest_velocity for at least
  /// stagnation_duration) or sudden sinking (above sudden_sinking_velocity): where it started,
  /// when it ended (NaN: not yet), whether digging was paused when it started, and the largest
  /// window mean sinking speed during a sudden sinking.
  struct SinkingEvent {
    double time = 0, depth = 0, end_time = NAN, paused = 0, peak_velocity = 0;
  };
  /// The running sums of one event window (Caisson/event_window of model time): the force
  /// balance and the motion over it.
  struct EventWindow {
    double t0 = 0, depth0 = 0, max_speed = 0;
    ForceAverages forces;
    void reset(double t, double d) {
      t0 = t;
      depth0 = d;
      max_speed = 0;
      forces.clear();
    }
  };

  void declare_caisson(ParameterVisitor& v);
  /// The soil block, the caisson and the final depth fit together (InputError otherwise).
  void check_block() const;
  /// Structure/Motion/mode = free: buoyancy, gravity and end time fit the scene (InputError).
  void check_free_motion() const;
  /// Whether the frame follows Newton's law (Structure/Motion/mode = free).
  bool free_motion() const {
    return structure_.motion.mode == coupling::FrameMotionParameters::Mode::free;
  }
  /// M = Structure/density times the wall section's area plus Caisson/ballast [kg/m].
  double caisson_mass() const {
    const auto& g = structure_.geometry;
    return structure_.elastic.density * coupling::caisson_wall_area_below(g, g.height) + ballast_;
  }
  /// G = M g + F_jack [N/m] (the frame's parameters: g = Structure/Motion/gravity).
  double weight() const {
    return caisson_mass() * structure_.motion.gravity + structure_.motion.jacking_force;
  }
  /// The hydrostatic buoyancy now: the uplift of the water model's hydrostatic pressure below
  /// the free water level (the level measured this step, inside the well as outside: the well's
  /// water is kept at the outer level) on the caisson's outline (coupling::pressure_uplift; the
  /// weakly compressible pressure, 1.9% above rho_w g z at 4 m and ~10% at 36 m with c_f = 30
  /// m/s).
  double buoyancy_now() const {
    const auto& model = *system_->water_model;
    return coupling::pressure_uplift(
        structure_object_->surface(),
        [&](double x, double y) {
          return std::max(0.0, model.hydrostatic_pressure({x, y}));
        },
        4);
  }
  /// Whether the water particles' contact forces carry the hydrostatic pore pressure (without
  /// Water/hydrostatic_split; with it they carry the excess only).
  bool hydrostatic_in_contacts() const { return !water_.hydrostatic_split; }
  /// R = R_f + R_b: the soil's vertical contact forces on all faces plus the water's beyond the
  /// hydrostatic buoyancy (sums times dt, like `a`).
  double resistance(const ForceAverages& a) const {
    return a.outer_friction + a.inner_friction + a.blade + water_excess(a);
  }
  /// The water's vertical force beyond the hydrostatic buoyancy (sum times dt): the contact
  /// force, less the buoyancy where the contacts carry it.
  double water_excess(const ForceAverages& a) const {
    return a.water_vertical - (hydrostatic_in_contacts() ? a.buoyancy : 0.0);
  }
  /// K_st = (G - F_w) / (R_f + R_b) of the sums `a` (NaN without any).
  double sinking_coefficient(const ForceAverages& a) const {
    return a.time > 0 ? (weight() * a.time - a.buoyancy) / resistance(a) : NAN;
  }
  /// (G - F_w - R) / G of the sums `a` (= -M dv/dt / G averaged, in free mode).
  double force_imbalance(const ForceAverages& a) const {
    return (weight() * a.time - a.buoyancy - resistance(a)) / (weight() * a.time);
  }
  /// Model time of digging in [t_a, t_b] (the pause window, divided by S, left out) [s].
  double digging_time(double t_a, double t_b) const;
  /// Whether the schedule digs at the current time (not in the pause window).
  bool excavating_now() const;
  /// Whether the model time t lies in the pause window (Caisson/excavation_pause / S).
  bool paused_at(double t) const;
  /// The scheduled excavation of this step (interval or rate): lowers the inner soil level,
  /// never below the blade tip + excavation_level, and digs when it has fallen far enough.
  void scheduled_excavation();
  /// Adds the step to the event window and closes the window when it is full (events, force
  /// balance at rest).
  void track_events(const FaceForces& forces, double f_w, double dt);
  /// summary.json's self-weight entries: weight, mass, the force balance, the events.
  void add_sinking_summary(Json& summary) const;
  /// The excavation level against the blade (InputError), the report depths and the start of
  /// the excavation against the final depth (warnings: nothing is removed or reported there).
  void check_excavation() const;
  /// The time at which the schedule brings the blade to final_depth (bisection on the exact
  /// integral of the schedule); InputError if it never does.
  double sinking_end_time() const;

  double tip_y() const { return structure_object_->reference_point()[1]; }
  double tip_x() const { return structure_object_->reference_point()[0]; }
  double depth() const { return soil_depth_ - tip_y(); }

  /// Soil removal inside the well above the world height y_limit and water replenishment (eqs
  /// 26-28, sph::excavate).
  void excavate(double y_limit) {
    const double x_limit = tip_x() - structure_.geometry.thickness - excavation_clearance_;
    sph::excavate<2>(
        *system_, [&](const sph::Vec<2>& x) { return x[0] < x_limit && x[1] > y_limit; },
        excavation_);
  }

  /// Particles thrown out of the model (above the tank walls, or beyond the side walls) are
  /// removed and counted, as DualSPHysics does with its "out" particles; more than
  /// max_out_fraction of a phase's mass out stops the run.
  template <class Phase>
  void remove_out(Phase& p, OutParticles& out, const char* name);
  void remove_out_particles() {
    remove_out(*system_->water, out_water_, "water");
    remove_out(*system_->soil, out_soil_, "soil");
  }
  /// The free water level in Caisson/water_level_band as it is now (sph::free_water_level, the
  /// tank floor y = 0 as the bottom), the water model's hydrostatic reference from this step on.
  void update_water_level() {
    const auto band = level_band();
    system_->water_model->set_reference_level(
        sph::free_water_level(*system_->water, band[0], band[1], dx_, 0.0));
  }
  /// Caisson/water_level_band, or when it is empty the default: from a fifth of the way from
  /// the outer face to the far wall, to 4 dx short of the far wall.
  std::array<double, 2> level_band() const {
    if (water_level_band_.size() == 2)
      return {water_level_band_[0], water_level_band_[1]};
    const double x_outer = structure_.geometry.x_outer;
    return {x_outer + 0.2 * (soil_width_ - x_outer), soil_width_ - 4 * dx_};
  }

  enum class Face { outer, inner, blade };
  /// The face of a contact from the boundary id of its surface segment (the wall outline's ids,
  /// coupling::caisson_wall_outline: 0 outer face, 1 inner face, 2 bevel, 3 tip flat).
  Face classify(int segment) const {
    const auto& surface = structure_object_->surface();
    const int id = surface.segment_boundary_id.at(static_cast<std::size_t>(segment));
    return id == 0 ? Face::outer : id == 1 ? Face::inner : Face::blade;
  }

  /// The vertical contact forces of the last step by face; in the averaging window also adds
  /// the outer face's horizontal forces times dt to the sidewall bins.
  FaceForces face_forces(double dt, bool in_window);
  /// Adds the last step to the records and writes the reports of the depths it passed.
  void accumulate(double dt);
  /// Whether report k is a held one: at or above Caisson/initial_depth (> 0).
  bool held_report(std::size_t k) const;
  /// Whether report k is due now: its depth reached, or, held, the schedule's hold over.
  bool report_due(std::size_t k) const;
  /// The lattice of the soil block [lo, hi] less the points inside the wished-in-place wall
  /// (Caisson/initial_depth > 0; all of it at 0).
  std::vector<sph::Vec<2>> initial_lattice(const sph::Vec<2>& lo, const sph::Vec<2>& hi) const;
  /// The time at which the velocity schedule first moves the frame (0 if at once) [s].
  double schedule_hold_end() const;
  /// Mean EPWP of the water particles in the box below the blade (and their largest value).
  double epwp_under_blade(double* max_value) const;
  /// Mean EPWP of the water particles in the box [x0, x1] x [y0, y1] (NaN if none; and their
  /// largest value).
  double epwp_in_box(double x0, double x1, double y0, double y1, double* max_value) const;
  /// The points of the bevel-normal profile: distance d = spacing, 2 spacing, ... up to
  /// Caisson/epwp_normal_length from the bevel's midpoint along its outward normal, and their
  /// world position (d, x, y).
  std::vector<std::array<double, 3>> bevel_normal_points() const;
  /// The EPWP at those points now (Shepard interpolation of the water's EPWP over the visible
  /// water particles; NaN where the kernel sum is below half a full support's).
  std::vector<double> epwp_along_bevel_normal() const;
  /// Adds the soil's effective pressure sampled outside the outer face (sph::sample_wall_stress)
  /// to the stress bins, weighted with dt.
  void sample_outer_face(double dt);
  /// Updates field_epwp_now_ and field_epwp_extreme_ from the water's EPWP of this step.
  void track_field_epwp();
  void write_report(double target);
  /// summary["paper"] and the relative distances from the paper's EPWP figures.
  void add_paper_comparison(Json& summary) const;

  double soil_width_ = 144.0, soil_depth_ = 108.0, dx_ = 2.4, final_depth_ = 36.0;
  double initial_depth_ = 0.0; ///< Caisson/initial_depth: 0 pushed in, > 0 wished in place
  double excavation_start_ = 7.2, excavation_step_ = 0.6, excavation_level_ = 0.0,
         excavation_clearance_ = 0.0;
  bool excavate_ = true;
  std::vector<double> report_depths_ = {7.0, 27.0, 36.0};
  std::vector<double> water_level_band_; // empty: level_band()'s default
  double window_ = 1.0, band_ = 3.0, epwp_box_height_ = 4.8, max_out_fraction_ = 0.01;
  double epwp_normal_length_ = 12.0, epwp_normal_spacing_ = 0.5;
  std::vector<double> epwp_wide_box_; ///< Caisson/epwp_wide_box (width, height); empty: off
  ExcavationControl excavation_control_ = ExcavationControl::advance;
  double excavation_interval_ = 10.0, excavation_rate_ = 0.1, time_scale_ = 1.0, ballast_ = 0.0;
  std::vector<double> excavation_pause_; // empty: none; else from, to [s, times S]
  WellWater well_water_ = WellWater::kept;
  double event_window_ = 1.0, rest_velocity_ = 0.01, rest_peak_velocity_ = 0.05,
         stagnation_duration_ = 2.0, sudden_sinking_velocity_ = 0.5;
  sph::SoilParameters soil_;
  sph::WaterParameters water_;
  sph::MixtureParameters mixture_;
  sph::ContactParameters contact_;
  coupling::StructureParameters structure_;

  std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi_; // before the structure
  std::unique_ptr<coupling::Structure> structure_object_;

  // derived in build()
  double end_time_ = NAN, wall_top_ = 0;
  double hold_end_ = 0; ///< prescribed: the end of the schedule's leading hold [s]
  std::size_t initial_soil_ = 0;
  // restart state (save_state())
  std::size_t next_report_ = 0;
  OutParticles out_water_, out_soil_;
  double next_excavation_ = 0, last_total_ = NAN;
  /// the scheduled inner soil level and the level of the last scheduled dig (world y) [m], the
  /// model time of the next interval tick and of the last step [s]
  double inner_level_ = 0, dug_level_ = 0, next_tick_ = 0, last_time_ = 0;
  double dig_clock_ = 0;     ///< interval: the digging time so far (pause left out) [s]
  double step_buoyancy_ = 0; ///< the hydrostatic buoyancy of this step (buoyancy_now()) [N/m]
  EventWindow event_;
  /// the largest |G - F_w - R| / G of the event windows at rest, and how many there were
  double balance_at_rest_ = NAN, rest_windows_ = 0;
  double rest_largest_speed_ = 0; ///< the largest |v| of any step in a window at rest [m/s]
  /// the same over the still windows (mean speed below rest_velocity, whatever the chatter)
  double balance_still_ = NAN, still_windows_ = 0, still_largest_speed_ = 0;
  double rest_run_start_ = NAN, rest_run_depth_ = NAN; ///< the current run of still windows
  bool in_stagnation_ = false, in_sudden_ = false;
  std::vector<SinkingEvent> stagnations_, sudden_sinkings_;
  /// The EPWP of largest magnitude of the water now, and over the run (value [Pa], time [s],
  /// position [m]).
  double field_epwp_now_ = 0;
  std::vector<double> field_epwp_extreme_ = {0.0, 0.0, NAN, NAN};
  sph::ExcavationTotals excavation_;
  ForceAverages row_, window_sum_;
  std::vector<double> bins_; ///< sidewall: sum of the outer face's horizontal force dt per dx
  /// sidewall, the stress measure: sum of p_n dt and of dt per bin of dx (sample_outer_face)
  std::vector<double> stress_bins_, stress_time_;
  std::vector<Report> reports_;
  std::vector<ResistanceRow> resistance_rows_;
};

// ---- parameters ------------------------------------------------------------------------------

void CaissonScene::declare_caisson(ParameterVisitor& v) {
  v.real("soil_width", soil_width_, "m", Range::positive(),
         "Width W of the soil block of the half model (symmetry plane at x = 0)");
  v.real("soil_depth", soil_depth_, "m", Range::positive(),
         "Depth H of the soil block; the water table is at its surface");
  v.real("dx", dx_, "m", Range::positive(), "Particle spacing (both phases)");
  v.real("final_depth", final_depth_, "m", Range::positive(),
         "Blade depth below the soil surface at which the run ends");
  v.real("initial_depth", initial_depth_, "m", Range::non_negative(),
         "Blade depth at the start: 0 (default) starts the blade at Structure/Motion/tip_position "
         "and pushes the wall into the soil; > 0 starts a wished-in-place caisson, its tip that "
         "far below the soil surface (tip_position must be at the surface) and no particles "
         "generated inside the wall, the soil around it in the geostatic K0 state.  Hold it with "
         "a leading zero velocity in Structure/Motion/velocity_schedule (e.g. '0:0, 10:-1'); a "
         "report depth at or above initial_depth is then written when the hold ends, averaged "
         "over its last averaging_window seconds.  At or below excavation_start the first step "
         "excavates the well down to the tip");
  v.real("excavation_start", excavation_start_, "m", Range::non_negative(),
         "Blade depth after which the excavation inside the well starts");
  v.real("excavation_step", excavation_step_, "m", Range::positive(),
         "Blade advance between two excavations");
  v.real("excavation_level", excavation_level_, "m", Range::any(),
         "Level above the blade tip down to which the soil inside the well is removed");
  v.real("excavation_clearance", excavation_clearance_, "m", Range::non_negative(),
         "Soil within this distance of the inner face is left in place");
  v.flag("excavation", excavate_, "Excavate inside the well (false: sinking only)");
  v.choice("excavation_control", excavation_control_, excavation_control_options(),
           "What drives the excavation: advance (every excavation_step of blade advance from "
           "excavation_start, down to excavation_level above the tip), interval (the inner soil "
           "level falls by excavation_step every excavation_interval) or rate (it falls at "
           "excavation_rate); with interval and rate the level never goes below the blade tip + "
           "excavation_level (the excavator waits for the caisson) and digging starts at t = 0");
  v.real("excavation_interval", excavation_interval_, "s", Range::positive(),
         "excavation_control = interval: time between two layers of excavation_step (divided "
         "by time_scale)");
  v.real("excavation_rate", excavation_rate_, "m/s", Range::positive(),
         "excavation_control = rate: the rate at which the inner soil level is lowered (times "
         "time_scale); the soil is removed whenever the level has fallen by excavation_step");
  v.reals("excavation_pause", excavation_pause_, "s", Range::non_negative(),
          "excavation_control = interval or rate: a time window 'from, to' in which no soil is "
          "dug (the times divided by time_scale; empty: none), e.g. to produce a stagnation");
  v.choice("well_water", well_water_, {{"kept", WellWater::kept}},
           "The water level in the well while digging: kept (at the outer level: the "
           "replenishment keeps the number of water particles, eqs 26-28); lowering it (dry "
           "excavation, dewatering) is not supported");
  v.real("time_scale", time_scale_, "-", Range::positive(),
         "Speed-up S of the consolidation-preserving time scaling: the excavation schedule runs "
         "S times faster (interval and pause times / S, rate x S) and the soil's hydraulic "
         "conductivity is S times Mixture/hydraulic_conductivity, so that the consolidation "
         "time factor T_v = c_v t / L^2 of the schedule is unchanged (inertia is not scaled: "
         "S is safe while it stays negligible); 1: no scaling");
  v.real("ballast", ballast_, "kg/m", Range::non_negative(),
         "Structure/Motion/mode = free: mass added to the concrete wall (its weight and its "
         "inertia), per m of wall; the wall's own mass is Structure/density times the section");
  v.real("event_window", event_window_, "s", Range::positive(),
         "Structure/Motion/mode = free: the model time over which the sinking speed and the "
         "force balance are averaged for the events and errors.force_balance_at_rest");
  v.real("rest_velocity", rest_velocity_, "m/s", Range::positive(),
         "Structure/Motion/mode = free: the caisson is still in an event window when its mean "
         "sinking speed there (blade advance / window) is below this in magnitude (it does not "
         "advance: stagnation); at rest when also its speed stays below rest_peak_velocity");
  v.real("rest_peak_velocity", rest_peak_velocity_, "m/s", Range::positive(),
         "Structure/Motion/mode = free: a still event window is at rest (the windows of "
         "errors.force_balance_at_rest) when the caisson's speed stays below this at every step "
         "of it (a caisson that chatters faster is not at rest: its window's inertia M dv / (G "
         "T) can reach 2 rest_peak_velocity / (g T))");
  v.real("stagnation_duration", stagnation_duration_, "s", Range::positive(),
         "Structure/Motion/mode = free: still windows (rest_velocity) for at least this long "
         "are a stagnation event");
  v.real("sudden_sinking_velocity", sudden_sinking_velocity_, "m/s", Range::positive(),
         "Structure/Motion/mode = free: a window whose mean sinking speed exceeds this starts a "
         "sudden-sinking event");
  v.reals("report_depths", report_depths_, "m", Range::positive(),
          "Blade depths at which the sidewall pressure and EPWP profiles are written");
  v.real("averaging_window", window_, "m", Range::positive(),
         "Blade advance over which the contact forces are averaged for each report");
  v.real("report_band", band_, "m", Range::positive(),
         "Blade advance before each report depth over which summary.json also gives the "
         "mean and spread of the resistance.csv rows (the single 1 m window is one sample "
         "of a noisy quantity)");
  v.real("epwp_box_height", epwp_box_height_, "m", Range::positive(),
         "Height of the box below the blade over which the EPWP is averaged");
  v.reals("epwp_wide_box", epwp_wide_box_, "m", Range::positive(),
          "A second EPWP box below the blade, 'width, height': centred on the blade's "
          "horizontal midpoint, from the tip down; its mean EPWP at each row's step is "
          "timeseries.csv's column epwp_blade_wide (a measure with more water particles than "
          "the blade-wide box: 10.8, 9.6 holds about 16 at dx = 2.4 m).  Empty (default): off, "
          "no column");
  v.real("epwp_normal_length", epwp_normal_length_, "m", Range::positive(),
         "Length of the EPWP profile along the bevel's outward normal from its midpoint (the "
         "paper's elliptic zone, Figure 5); its peak is reports.dXm.epwp_normal_peak");
  v.real("epwp_normal_spacing", epwp_normal_spacing_, "m", Range::positive(),
         "Spacing of the points of that profile (a fixed physical spacing at every dx)");
  v.real("max_out_fraction", max_out_fraction_, "-", Range::closed(0.0, 1.0),
         "Largest fraction of a phase's mass that may be thrown out of the model (removed "
         "and counted) before the run stops");
  v.reals("water_level_band", water_level_band_, "m", Range::non_negative(),
          "x range 'from, to' outside the caisson over which the free water level is measured "
          "every step (the area the water fills per unit width, sph::free_water_level); the "
          "hydrostatic state of the excess pore pressure (and of Water/hydrostatic_split) is "
          "referred to that level as it is now, not to the initial soil surface.  Empty: from "
          "x_outer + (soil_width - x_outer) / 5 to soil_width - 4 dx (63.4-134.4 m in "
          "caisson.prm)");
}

void CaissonScene::check_block() const {
  if (dx_ > 0.25 * std::min(soil_width_, soil_depth_))
    throw_out_of_range("Caisson/dx", dx_,
                       Range::open_closed(0, 0.25 * std::min(soil_width_, soil_depth_)), "m",
                       "at least 4 particles across the soil block");
  const auto& g = structure_.geometry;
  if (g.x_outer + 4 * dx_ > soil_width_)
    throw_out_of_range("Structure/Geometry/x_outer", g.x_outer,
                       Range::closed(g.thickness, soil_width_ - 4 * dx_), "m",
                       "the caisson must stand inside the soil block");
  if (final_depth_ > soil_depth_ - 4 * dx_)
    throw_out_of_range("Caisson/final_depth", final_depth_,
                       Range::open_closed(0, soil_depth_ - 4 * dx_), "m",
                       "at least 4 particle rows below the final blade position");
  if (final_depth_ > g.height - 2 * dx_)
    throw_out_of_range("Caisson/final_depth", final_depth_,
                       Range::open_closed(0, g.height - 2 * dx_), "m",
                       "the caisson top must stay above the soil surface");
  if (initial_depth_ >= final_depth_)
    throw_out_of_range("Caisson/initial_depth", initial_depth_, Range::closed_open(0, final_depth_),
                       "m", "the wished-in-place blade starts above Caisson/final_depth");
  const auto& tip = structure_.motion.tip_position;
  if (initial_depth_ > 0 && tip.size() == 2 && std::abs(tip[1] - soil_depth_) > 1e-9 * soil_depth_)
    throw InputError(
        "Parameter 'Structure/Motion/tip_position' (y) = " + format_real(tip[1]) +
        " m must be the soil surface, Caisson/soil_depth = " + format_real(soil_depth_) +
        " m, with Caisson/initial_depth = " + format_real(initial_depth_) +
        " m (the wished-in-place tip starts initial_depth below the surface).");
  if (tip.size() != 2 || std::abs(tip[0] - g.x_outer) > 1e-9 * g.x_outer)
    throw InputError("Parameter 'Structure/Motion/tip_position' must be (x_outer, y) = (" +
                     format_real(g.x_outer) +
                     ", ...) for the caisson scene: the blade tip is "
                     "on the outer face.");
  if (tip[1] < soil_depth_ || tip[1] > soil_depth_ + 0.5 * g.height)
    throw_out_of_range("Structure/Motion/tip_position (y)", tip[1],
                       Range::closed(soil_depth_, soil_depth_ + 0.5 * g.height), "m",
                       "the blade starts at or above the soil surface");
  const auto band = level_band();
  if ((water_level_band_.size() != 2 && !water_level_band_.empty()) || !(band[0] < band[1]) ||
      band[0] < g.x_outer + 2 * dx_ || band[1] > soil_width_ - dx_)
    throw InputError("Parameter 'Caisson/water_level_band' = '" + format_reals(water_level_band_) +
                     "' must be 'from, to' with " + format_real(g.x_outer + 2 * dx_) +
                     " <= from < to <= " + format_real(soil_width_ - dx_) +
                     " m (outside the caisson, 2 dx clear of it, inside the soil block).");
}

void CaissonScene::check_free_motion() const {
  const auto& m = structure_.motion;
  if (!free_motion()) {
    if (excavation_control_ != ExcavationControl::advance)
      throw InputError("Parameter 'Caisson/excavation_control' = '" +
                       choice_name(excavation_control_options(), excavation_control_) +
                       "' needs Structure/Motion/mode = free (a prescribed caisson's excavation "
                       "follows its advance; allowed: advance).");
    return;
  }
  using B = coupling::FrameMotionParameters::Buoyancy;
  const std::string given =
      choice_name(coupling::FrameMotionParameters::buoyancy_options(), m.buoyancy);
  if (water_.hydrostatic_split && m.buoyancy != B::given)
    throw InputError("Parameter 'Structure/Motion/buoyancy' = '" + given +
                     "': with Water/hydrostatic_split = true the water particles' contact forces "
                     "carry only the excess pore pressure, and the scene adds the hydrostatic "
                     "buoyancy itself (allowed: given).");
  if (!water_.hydrostatic_split && m.buoyancy != B::contact)
    throw InputError("Parameter 'Structure/Motion/buoyancy' = '" + given +
                     "': with Water/hydrostatic_split = false the water particles' contact forces "
                     "carry the whole pore pressure, buoyancy included, and adding it would count "
                     "it twice (allowed: contact).");
  if (std::abs(m.gravity - gravity_) > 1e-12 * std::max(1.0, gravity_))
    throw InputError("Parameter 'Structure/Motion/gravity' = " + format_real(m.gravity) +
                     " m/s^2 must equal Gravity/g = " + format_real(gravity_) +
                     " m/s^2 (the caisson and the particles fall under the same gravity).");
  if (!(time_.end_time > 0) || !std::isfinite(time_.end_time))
    throw_out_of_range("Time/end_time", time_.end_time, Range::positive(), "s",
                       "a free caisson runs until then or until the blade is at "
                       "Caisson/final_depth");
}

void CaissonScene::check_excavation() const {
  // Below the tip the level would dig under the blade, outside the well the blade cuts: at most
  // the blade's own height (its bevel) is allowed; above the caisson top nothing is ever removed.
  const auto& g = structure_.geometry;
  const Range level = Range::closed(-g.bevel_height(), g.height);
  if (!level.contains(excavation_level_))
    throw_out_of_range("Caisson/excavation_level", excavation_level_, level, "m",
                       "above the blade tip; below it by at most the blade's height (its bevel, "
                       "Structure/Geometry/thickness x tan(blade_angle)), at most the caisson "
                       "height Structure/Geometry/height");
  std::string beyond;
  for (double d : report_depths_)
    if (d > final_depth_ + 0.5 * dx_)
      beyond += (beyond.empty() ? "" : ", ") + format_real(d);
  if (!beyond.empty())
    std::cerr << "warning: Caisson/report_depths " << beyond
              << " m lie below Caisson/final_depth = " << format_real(final_depth_)
              << " m: no report is written for them.\n";
  if (!epwp_wide_box_.empty() && epwp_wide_box_.size() != 2)
    throw InputError("Parameter 'Caisson/epwp_wide_box' = '" + format_reals(epwp_wide_box_) +
                     "' must be empty or 'width, height' with width, height > 0 [m].");
  if (!excavation_pause_.empty() &&
      (excavation_pause_.size() != 2 || !(excavation_pause_[0] < excavation_pause_[1])))
    throw InputError("Parameter 'Caisson/excavation_pause' = '" + format_reals(excavation_pause_) +
                     "' must be empty or 'from, to' with 0 <= from < to [s].");
  if (excavation_control_ == ExcavationControl::advance && !excavation_pause_.empty())
    throw InputError("Parameter 'Caisson/excavation_pause' = '" + format_reals(excavation_pause_) +
                     "' applies to Caisson/excavation_control = interval or rate (allowed with "
                     "advance: empty; a prescribed caisson pauses by its velocity schedule).");
  if (excavate_ && excavation_control_ == ExcavationControl::advance &&
      excavation_start_ >= final_depth_)
    std::cerr << "warning: Caisson/excavation_start = " << format_real(excavation_start_)
              << " m is not above Caisson/final_depth = " << format_real(final_depth_)
              << " m: no soil is excavated (Caisson/excavation = true).\n";
}

double CaissonScene::sinking_end_time() const {
  const auto schedule = coupling::VelocitySchedule::parse(
      "Structure/Motion/velocity_schedule", structure_.motion.velocity_schedule,
      structure_.motion.interpolation == coupling::FrameMotionParameters::Interpolation::linear);
  const double travel =
      structure_.motion.tip_position[1] - initial_depth_ - (soil_depth_ - final_depth_);
  double hi = 1.0;
  while (-schedule.displacement(hi) < travel) {
    hi *= 2;
    if (hi > 1e9)
      throw InputError("Parameter 'Structure/Motion/velocity_schedule' = '" +
                       structure_.motion.velocity_schedule +
                       "' never brings the blade to Caisson/final_depth = " +
                       format_real(final_depth_) + " m (a negative velocity sinks).");
  }
  double lo = 0.0;
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (-schedule.displacement(mid) < travel ? lo : hi) = mid;
  }
  return hi;
}

std::vector<sph::Vec<2>> CaissonScene::initial_lattice(const sph::Vec<2>& lo,
                                                       const sph::Vec<2>& hi) const {
  auto points = sph::lattice_in_box<2>(lo, hi, dx_);
  if (!(initial_depth_ > 0))
    return points;
  // The wall section with its tip at (x_outer, surface - initial_depth), as the closed outline
  // tip flat -> bevel -> inner face -> top -> outer face.  A point inside it, or closer to it
  // than the contact distance d0 (which the contact would expel in one step, a blast that
  // shakes the whole block), is not generated: the lattice's dx/2 from a face on a lattice
  // line is kept.
  const auto& g = structure_.geometry;
  const double xo = g.x_outer, yt = soil_depth_ - initial_depth_;
  // coupling::caisson_wall_outline (one segment per face), at the tip's height and closed by the
  // wall's top
  const auto wall = coupling::caisson_wall_outline(g, g.height + g.thickness);
  std::vector<sph::Vec<2>> outline;
  for (std::size_t k = 0; k < wall.n_vertices(); ++k)
    outline.emplace_back(wall.points[2 * k], wall.points[2 * k + 1] + yt);
  outline.push_back(outline.front());
  const double d0 = contact_.distance * dx_ * (1.0 - 1e-9);
  const auto inside = [&](const sph::Vec<2>& p) {
    const double s = p[1] - yt;
    const double width = s >= g.bevel_height()
                             ? g.thickness
                             : g.tip_width + (g.thickness - g.tip_width) * s / g.bevel_height();
    return s >= 0 && p[0] <= xo && p[0] >= xo - width;
  };
  const auto near = [&](const sph::Vec<2>& p) {
    for (std::size_t k = 0; k + 1 < outline.size(); ++k) {
      const sph::Vec<2> a = outline[k], e = outline[k + 1] - a;
      const double len2 = e.dot(e);
      const double u = len2 > 0 ? std::clamp((p - a).dot(e) / len2, 0.0, 1.0) : 0.0;
      if ((p - (a + u * e)).norm() < d0)
        return true;
    }
    return false;
  };
  points.erase(std::remove_if(points.begin(), points.end(),
                              [&](const sph::Vec<2>& p) { return inside(p) || near(p); }),
               points.end());
  return points;
}

double CaissonScene::schedule_hold_end() const {
  const auto schedule = coupling::VelocitySchedule::parse(
      "Structure/Motion/velocity_schedule", structure_.motion.velocity_schedule,
      structure_.motion.interpolation == coupling::FrameMotionParameters::Interpolation::linear);
  const auto& t = schedule.times();
  const auto& v = schedule.velocities();
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k] != 0.0) // linear: the ramp to v_k starts at t_{k-1}
      return k == 0 ? 0.0 : schedule.linear() ? t[k - 1] : t[k];
  return end_time_;
}

// ---- self-weight sinking: the excavation schedule, the events ---------------------------------

double CaissonScene::digging_time(const double t_a, const double t_b) const {
  double active = t_b - t_a;
  if (excavation_pause_.size() == 2) {
    const double p0 = excavation_pause_[0] / time_scale_, p1 = excavation_pause_[1] / time_scale_;
    active -= std::max(0.0, std::min(t_b, p1) - std::max(t_a, p0));
  }
  return std::max(0.0, active);
}

bool CaissonScene::paused_at(const double t) const {
  return excavation_pause_.size() == 2 && t >= excavation_pause_[0] / time_scale_ &&
         t < excavation_pause_[1] / time_scale_;
}

bool CaissonScene::excavating_now() const {
  if (!excavate_)
    return false;
  if (excavation_control_ == ExcavationControl::advance)
    return depth() >= excavation_start_ - kDepthTolerance;
  return !paused_at(system_->time());
}

void CaissonScene::scheduled_excavation() {
  const double t = system_->time();
  const double active = digging_time(last_time_, t);
  last_time_ = t;
  const double floor_level = tip_y() + excavation_level_; // never dig below this
  bool tick = false;
  if (excavation_control_ == ExcavationControl::rate) {
    inner_level_ = std::max(inner_level_ - time_scale_ * excavation_rate_ * active, floor_level);
  } else {
    // the interval's clock runs on digging time only: next_tick_ is in digging time
    dig_clock_ += active;
    while (dig_clock_ >= next_tick_ - 1e-12) {
      inner_level_ -= excavation_step_;
      next_tick_ += excavation_interval_ / time_scale_;
      tick = true;
    }
    if (tick)
      inner_level_ = std::max(inner_level_, floor_level);
  }
  // dig when the level has fallen by a layer (rate) or at a tick (interval), to the level
  const bool due = excavation_control_ == ExcavationControl::rate
                       ? inner_level_ <= dug_level_ - excavation_step_ + kDepthTolerance
                       : tick && inner_level_ < dug_level_ - kDepthTolerance;
  if (!due)
    return;
  excavate(inner_level_);
  dug_level_ = inner_level_;
}

void CaissonScene::track_events(const FaceForces& forces, const double f_w, const double dt) {
  if (!free_motion())
    return;
  event_.forces.add(forces, NAN, dt);
  event_.forces.add_buoyancy(f_w, dt);
  event_.max_speed = std::max(event_.max_speed, std::abs(structure_object_->motion().velocity[1]));
  const double t = system_->time();
  if (t - event_.t0 < event_window_ - 1e-12)
    return;
  const double mean_speed = (depth() - event_.depth0) / (t - event_.t0); // sinking: positive
  // still: the window's mean speed is small (the caisson does not advance; stagnation).  At rest
  // (the force balance check): also its speed at every step (the caisson rides the soil's
  // vertical ringing, docs/caisson.md: a window mean of zero is no rest, and its inertia
  // M dv / (G T) is what the balance would measure)
  const bool still = std::abs(mean_speed) < rest_velocity_;
  if (still) {
    const double imbalance = std::abs(force_imbalance(event_.forces));
    // the largest so far (NaN: none yet)
    const auto raise = [](double& worst, double v) {
      worst = std::isnan(worst) ? v : std::max(worst, v);
    };
    raise(balance_still_, imbalance);
    ++still_windows_;
    still_largest_speed_ = std::max(still_largest_speed_, event_.max_speed);
    if (event_.max_speed < rest_peak_velocity_) {
      raise(balance_at_rest_, imbalance);
      ++rest_windows_;
      rest_largest_speed_ = std::max(rest_largest_speed_, event_.max_speed);
    }
    if (std::isnan(rest_run_start_)) {
      rest_run_start_ = event_.t0;
      rest_run_depth_ = event_.depth0;
    }
    if (!in_stagnation_ && t - rest_run_start_ >= stagnation_duration_ - 1e-12) {
      SinkingEvent e;
      e.time = rest_run_start_;
      e.depth = rest_run_depth_;
      e.paused = paused_at(rest_run_start_) ? 1.0 : 0.0;
      stagnations_.push_back(e);
      in_stagnation_ = true;
    }
  } else {
    if (in_stagnation_)
      stagnations_.back().end_time = event_.t0;
    in_stagnation_ = false;
    rest_run_start_ = NAN;
    rest_run_depth_ = NAN;
  }
  if (mean_speed > sudden_sinking_velocity_) {
    if (!in_sudden_) {
      SinkingEvent e;
      e.time = event_.t0;
      e.depth = event_.depth0;
      e.paused = paused_at(event_.t0) ? 1.0 : 0.0;
      sudden_sinkings_.push_back(e);
      in_sudden_ = true;
    }
    sudden_sinkings_.back().peak_velocity =
        std::max(sudden_sinkings_.back().peak_velocity, mean_speed);
  } else {
    if (in_sudden_)
      sudden_sinkings_.back().end_time = event_.t0;
    in_sudden_ = false;
  }
  event_.reset(t, depth());
}

void CaissonScene::add_sinking_summary(Json& summary) const {
  Json& w = summary["self_weight"];
  w["mode"] = free_motion() ? "free" : "prescribed";
  w["mass_per_length"] = caisson_mass();
  w["wall_area"] =
      coupling::caisson_wall_area_below(structure_.geometry, structure_.geometry.height);
  w["weight"] = weight();
  w["jacking_force"] = structure_.motion.jacking_force;
  w["ballast"] = ballast_;
  w["time_scale"] = time_scale_;
  w["inner_soil_depth"] = soil_depth_ - inner_level_;
  if (!free_motion())
    return;
  w["final_velocity"] = -structure_object_->motion().velocity[1];
  w["rest_windows"] = rest_windows_;
  // the largest instantaneous speed in a window at rest (below rest_peak_velocity)
  w["rest_largest_speed"] = rest_largest_speed_;
  // the still windows (mean speed below rest_velocity): how many, their chatter (the largest
  // instantaneous speed) and their largest |G - F_w - R| / G (the inertia of the chatter)
  w["still_windows"] = still_windows_;
  w["still_largest_speed"] = still_largest_speed_;
  w["force_balance_still"] = balance_still_;
  // the largest |G - F_w - R| / G over the event windows at rest (none: NaN, i.e. null)
  summary["errors"]["force_balance_at_rest"] = balance_at_rest_;
  const auto events = [](const std::vector<SinkingEvent>& list, bool sudden) {
    Json a = Json::array();
    for (const auto& e : list) {
      Json j = Json::object();
      j["time"] = e.time;
      j["depth"] = e.depth;
      j["end_time"] = e.end_time;
      j["digging_paused"] = e.paused > 0.5;
      if (sudden)
        j["peak_velocity"] = e.peak_velocity;
      a.push_back(j);
    }
    return a;
  };
  summary["events"]["stagnation"] = events(stagnations_, false);
  summary["events"]["sudden_sinking"] = events(sudden_sinkings_, true);
  summary["events"]["stagnation_count"] = static_cast<double>(stagnations_.size());
  summary["events"]["sudden_sinking_count"] = static_cast<double>(sudden_sinkings_.size());
}

// ---- particle removal at the model's bounds ----------------------------------------------------

template <class Phase>
void CaissonScene::remove_out(Phase& p, OutParticles& out, const char* name) {
  std::vector<char> remove(p.size(), 0);
  std::size_t count = 0;
  const double margin = kOutMargin * dx_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& x = p.x[i];
    if (x[1] > wall_top_ || x[0] < -margin || x[0] > soil_width_ + margin || x[1] < -margin) {
      remove[i] = 1;
      out.mass += p.m[i];
      ++count;
    }
  }
  if (count == 0)
    return;
  sph::erase_particles(p, remove);
  out.count += count;
  if (out.mass > max_out_fraction_ * out.initial_mass)
    throw InstabilityError(
        std::string("Unstable: ") + std::to_string(out.count) + " " + name + " particles (" +
        format_real(100 * out.mass / out.initial_mass) +
        "% of the phase's mass) were thrown out of the model (above y = " + format_real(wall_top_) +
        " m or beyond the side walls), more than "
        "Caisson/max_out_fraction = " +
        format_real(max_out_fraction_) + " (time " + format_real(system_->time()) + " s).");
}

// ---- records: force sums, sidewall bins, reports ---------------------------------------------

FaceForces CaissonScene::face_forces(double dt, bool in_window) {
  const ContactRecords& contacts = system_->contacts();
  const auto& pts = contacts.points;
  const auto& f = contacts.forces;
  FaceForces sum;
  for (std::size_t k = 0; 2 * k + 1 < pts.size(); ++k) {
    const double fy = f[2 * k + 1];
    if (contacts.phases[k] == ContactPhase::water) {
      sum.water += fy;
      continue;
    }
    switch (classify(contacts.segments[k])) {
    case Face::outer: {
      sum.outer += fy;
      if (in_window) {
        const double d = soil_depth_ - pts[2 * k + 1];
        if (d >= 0) {
          const auto b = static_cast<std::size_t>(d / dx_);
          if (b < bins_.size())
            bins_[b] = std::fma(-f[2 * k], dt, bins_[b]); // the soil pushes towards -x
        }
      }
      break;
    }
    case Face::inner:
      sum.inner += fy;
      break;
    case Face::blade:
      sum.blade += fy;
      break;
    }
  }
  return sum;
}

bool CaissonScene::held_report(std::size_t k) const {
  return initial_depth_ > 0 && report_depths_[k] <= initial_depth_ + kDepthTolerance;
}

bool CaissonScene::report_due(std::size_t k) const {
  if (held_report(k))
    return system_->time() >= hold_end_ - kDepthTolerance;
  return depth() >= report_depths_[k] - kDepthTolerance;
}

void CaissonScene::accumulate(double dt) {
  // a report at the initial depth of a wished-in-place caisson averages the held state over
  // the last averaging_window seconds of the hold (there is no advance to average over)
  const bool in_window =
      next_report_ < report_depths_.size() &&
      (held_report(next_report_) ? system_->time() >= hold_end_ - window_
                                 : depth() >= report_depths_[next_report_] - window_);
  if (in_window && bins_.empty()) {
    bins_.assign(static_cast<std::size_t>(std::ceil(soil_depth_ / dx_)) + 1, 0.0);
    stress_bins_.assign(bins_.size(), 0.0);
    stress_time_.assign(bins_.size(), 0.0);
  }
  const FaceForces forces = face_forces(dt, in_window);
  const double f_w = step_buoyancy_;
  const double epwp = epwp_under_blade(nullptr);
  track_field_epwp();
  row_.add(forces, epwp, dt);
  row_.add_buoyancy(f_w, dt);
  track_events(forces, f_w, dt);
  if (in_window) {
    window_sum_.add(forces, epwp, dt);
    window_sum_.add_buoyancy(f_w, dt);
    window_sum_.add_profile(epwp_along_bevel_normal(), dt);
    sample_outer_face(dt);
  }
  while (next_report_ < report_depths_.size() && report_due(next_report_))
    write_report(report_depths_[next_report_++]);
}

void CaissonScene::sample_outer_face(double dt) {
  // The soil's effective stress 3 dx outside the outer face (beyond the wall's truncated
  // support, which unloads the soil next to it: docs/validation.md, "Earth pressure on a rigid
  // wall"), from the soil surface down to the tip, first-order MLS of the visible soil.
  const auto& sys = *system_;
  const double x_face = tip_x();
  const auto samples = sph::sample_wall_stress(
      *sys.soil, sys.grid(), sys.soil_cells(), sys.kernel(), sph::Vec<2>(x_face, soil_depth_ + dx_),
      sph::Vec<2>(x_face, tip_y()), sph::Vec<2>(1.0, 0.0), 0.5 * dx_, &sys.contact->occluder(),
      sph::WallStressOptions{sph::WallStressInterpolation::linear, kStressOffset * dx_, 0.3});
  for (const auto& sample : samples) {
    const double d = soil_depth_ - sample.point[1];
    if (d < 0)
      continue;
    const auto b = static_cast<std::size_t>(d / dx_);
    if (b < stress_bins_.size()) {
      stress_bins_[b] = std::fma(sample.normal_pressure, dt, stress_bins_[b]);
      stress_time_[b] += dt;
    }
  }
}

void CaissonScene::track_field_epwp() {
  const auto& w = *system_->water;
  std::size_t arg = w.size();
  double largest = 0;
  for (std::size_t a = 0; a < w.size(); ++a)
    if (std::abs(w.epwp[a]) > largest) {
      largest = std::abs(w.epwp[a]);
      arg = a;
    }
  field_epwp_now_ = arg < w.size() ? w.epwp[arg] : 0.0;
  if (arg < w.size() && largest > std::abs(field_epwp_extreme_[0]))
    field_epwp_extreme_ = {w.epwp[arg], system_->time(), w.x[arg][0], w.x[arg][1]};
}

std::vector<std::array<double, 3>> CaissonScene::bevel_normal_points() const {
  // The bevel from the tip flat's inner end to the inner face (structure frame, tip at y = 0),
  // its outward normal (away from the wall: down and into the well) and midpoint, in the world.
  const auto& g = structure_.geometry;
  const double ax = g.x_outer - g.tip_width, ay = 0.0, bx = g.x_inner(), by = g.bevel_height();
  const double len = std::hypot(bx - ax, by - ay);
  const double nx = -(by - ay) / len, ny = (bx - ax) / len; // the left normal of A -> B
  const double mx = 0.5 * (ax + bx) - g.x_outer + tip_x(), my = 0.5 * (ay + by) + tip_y();
  std::vector<std::array<double, 3>> points;
  for (double d = epwp_normal_spacing_; d <= epwp_normal_length_ + 1e-9; d += epwp_normal_spacing_)
    points.push_back({d, mx + d * nx, my + d * ny});
  return points;
}

std::vector<double> CaissonScene::epwp_along_bevel_normal() const {
  // Shepard interpolation of the water's EPWP at each point, over the water particles the
  // structure does not hide from it; NaN where the point has too little water around.
  const auto& sys = *system_;
  const auto& w = *sys.water;
  const auto& occluder = sys.contact->occluder();
  const auto& kernel = sys.kernel();
  std::vector<double> profile;
  for (const auto& p : bevel_normal_points()) {
    const sph::Vec<2> x(p[1], p[2]);
    double num = 0, den = 0;
    sph::for_each_neighbour(sys.grid(), sys.water_cells(), x, kernel.support2(),
                            [&](int ja, const sph::Vec<2>&, double r2) {
                              const auto a = static_cast<std::size_t>(ja);
                              if (occluder.blocked(x, w.x[a]))
                                return;
                              const double wv = w.m[a] / w.rho[a] * kernel.w(std::sqrt(r2));
                              num += wv * w.epwp[a];
                              den += wv;
                            });
    profile.push_back(den > 0.5 ? num / den : NAN); // sum V W is ~1 in a full support
  }
  return profile;
}

double CaissonScene::epwp_under_blade(double* max_value) const {
  const double x1 = tip_x(), y1 = tip_y();
  return epwp_in_box(x1 - structure_.geometry.thickness, x1, y1 - epwp_box_height_, y1, max_value);
}

double CaissonScene::epwp_in_box(double x0, double x1, double y0, double y1,
                                 double* max_value) const {
  const auto& w = *system_->water;
  double sum = 0, mx = -std::numeric_limits<double>::infinity();
  std::size_t n = 0;
  for (std::size_t a = 0; a < w.size(); ++a)
    if (w.x[a][0] >= x0 && w.x[a][0] <= x1 && w.x[a][1] >= y0 && w.x[a][1] <= y1) {
      sum += w.epwp[a];
      mx = std::max(mx, w.epwp[a]);
      ++n;
    }
  if (max_value)
    *max_value = n ? mx : NAN;
  return n ? sum / static_cast<double>(n) : NAN;
}

void CaissonScene::write_report(double target) {
  Report r;
  r.depth = target;
  r.actual_depth = depth();
  const ForceAverages& a = window_sum_;
  const double t = a.time > 0 ? a.time : NAN;
  r.outer = a.outer_friction / t;
  r.inner = a.inner_friction / t;
  r.blade = a.blade / t;
  r.total = r.outer + r.inner + r.blade;
  r.weight = weight();
  r.buoyancy = a.buoyancy / t;
  r.water_excess = water_excess(a) / t;
  r.sinking_coefficient = sinking_coefficient(a);
  r.epwp_blade = a.epwp_time > 0 ? a.epwp_blade / a.epwp_time : NAN;
  epwp_under_blade(&r.epwp_max);
  const double k0 = soil_.initial_k0();
  r.peak_pressure = -std::numeric_limits<double>::infinity();
  r.peak_stress = NAN;
  r.peak_stress_depth = NAN;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    const double d = (static_cast<double>(b) + 0.5) * dx_;
    if (d > r.actual_depth)
      break;
    const double p = bins_[b] / (t * dx_);
    r.bin_depth.push_back(d);
    r.pressure.push_back(p);
    const double ps =
        b < stress_time_.size() && stress_time_[b] > 0 ? stress_bins_[b] / stress_time_[b] : NAN;
    r.stress_pressure.push_back(ps);
    if (std::isfinite(ps) && !(ps <= r.peak_stress)) {
      r.peak_stress = ps;
      r.peak_stress_depth = d;
    }
    r.k0_reference.push_back(k0 * buoyant_vertical_stress(*system_, soil_depth_, d));
    if (p > r.peak_pressure) {
      r.peak_pressure = p;
      r.peak_depth = d;
    }
  }
  system_->refresh_output_fields();
  const auto& w = *system_->water;
  const auto& model = *system_->water_model;
  r.water_level = model.reference_level();
  for (std::size_t k = 0; k < w.size(); ++k) {
    r.x.push_back(w.x[k][0]);
    r.y.push_back(w.x[k][1]);
    r.pwp.push_back(w.p[k]);
    r.epwp.push_back(w.epwp[k]);
    r.p_hydrostatic.push_back(model.hydrostatic_pressure(w.x[k]));
  }
  // the bevel-normal profile averaged over the window, at the points of the report's position
  const auto points = bevel_normal_points();
  r.normal_peak = NAN;
  r.normal_peak_distance = NAN;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const bool sampled = k < a.normal_time.size() && a.normal_time[k] > 0;
    const double e = sampled ? a.normal_epwp[k] / a.normal_time[k] : NAN;
    r.normal_distance.push_back(points[k][0]);
    r.normal_x.push_back(points[k][1]);
    r.normal_y.push_back(points[k][2]);
    r.normal_epwp.push_back(e);
    if (std::isfinite(e) && !(e <= r.normal_peak)) {
      r.normal_peak = e;
      r.normal_peak_distance = points[k][0];
    }
  }
  const std::vector<double>& outline = structure_object_->surface().vertices;
  for (std::size_t k = 0; 2 * k + 1 < outline.size(); ++k) {
    r.outline_x.push_back(outline[2 * k]);
    r.outline_y.push_back(outline[2 * k + 1]);
  }
  r.structure_figures = structure_object_->figures();
  r.sections = structure_object_->section_table();
  reports_.push_back(std::move(r));
  window_sum_.clear();
  bins_.clear();
  stress_bins_.clear();
  stress_time_.clear();
}

void CaissonScene::add_paper_comparison(Json& summary) const {
  summary["paper"] = "EPWP under the blade 200-240 kPa at 7 m, above 500 kPa at 36 m; sidewall "
                     "effective pressure rises with depth, peaks and falls towards the blade";
  // The paper's figures as loose bands (the scene has no exact reference): errors/ holds the
  // relative distance of the EPWP under the blade from the paper's values.
  for (const auto& rep : reports_) {
    if (std::abs(rep.depth - 7.0) < 1e-6)
      summary["errors"]["epwp_blade_7m_vs_paper_220kPa"] = std::abs(rep.epwp_blade - 220e3) / 220e3;
    if (std::abs(rep.depth - 36.0) < 1e-6)
      summary["errors"]["epwp_blade_36m_vs_paper_500kPa"] =
          std::abs(rep.epwp_blade - 500e3) / 500e3;
  }
}

// ---- restart state ---------------------------------------------------------------------------

void CaissonScene::save_state(StateArchive& a) const {
  a.put("scene.state_version", kStateVersion);
  a.put_count("scene.next_report", static_cast<long>(next_report_));
  a.put_count("scene.initial_soil", static_cast<long>(initial_soil_));
  a.put_count("scene.out_water", static_cast<long>(out_water_.count));
  a.put_count("scene.out_soil", static_cast<long>(out_soil_.count));
  a.put("scene.out_water_mass", out_water_.mass);
  a.put("scene.out_soil_mass", out_soil_.mass);
  a.put("scene.next_excavation", next_excavation_);
  a.put_count("scene.excavations", excavation_.excavations);
  a.put("scene.removed_mass", excavation_.removed_mass);
  a.put("scene.momentum_error", excavation_.momentum_error);
  a.put("scene.last_total", last_total_);
  a.put("scene.field_epwp_now", field_epwp_now_);
  a.put("scene.field_epwp_extreme", field_epwp_extreme_);
  a.put("scene.schedule", std::vector<double>{inner_level_, dug_level_, next_tick_, last_time_,
                                              dig_clock_, step_buoyancy_});
  a.put("scene.event_window", std::vector<double>{event_.t0, event_.depth0, event_.max_speed});
  event_.forces.save(a, "scene.event_window.");
  a.put("scene.rest", std::vector<double>{balance_at_rest_, rest_windows_, rest_run_start_,
                                          rest_run_depth_, in_stagnation_ ? 1.0 : 0.0,
                                          in_sudden_ ? 1.0 : 0.0, rest_largest_speed_});
  a.put("scene.still", std::vector<double>{balance_still_, still_windows_, still_largest_speed_});
  for (const auto* list : {&stagnations_, &sudden_sinkings_}) {
    std::vector<double> flat;
    for (const auto& e : *list)
      flat.insert(flat.end(), {e.time, e.depth, e.end_time, e.paused, e.peak_velocity});
    a.put(list == &stagnations_ ? "scene.stagnations" : "scene.sudden_sinkings", flat);
  }
  row_.save(a, "scene.row.");
  window_sum_.save(a, "scene.window_sum.");
  a.put("scene.bins", bins_);
  a.put("scene.stress_bins", stress_bins_);
  a.put("scene.stress_time", stress_time_);
  save_table(a, "scene.resistance.", kResistanceColumns, resistance_rows_);
  a.put_count("scene.reports", static_cast<long>(reports_.size()));
  for (std::size_t k = 0; k < reports_.size(); ++k)
    reports_[k].save(a, "scene.report" + std::to_string(k) + ".");
  structure_object_->save_state(a, "structure.");
}

void CaissonScene::load_state(const StateArchive& a) {
  if (!a.has("scene.state_version") || a.real("scene.state_version") != kStateVersion)
    throw InputError("Restart: the checkpoint holds the caisson scene's state in layout " +
                     (a.has("scene.state_version") ? format_real(a.real("scene.state_version"))
                                                   : std::string("1 (values in a fixed order)")) +
                     "; this program reads layout " + format_real(kStateVersion) +
                     " (3: with the water level and the bevel-normal EPWP; 4: the sidewall stress "
                     "measure; 5: the self-weight sinking).  Continue it with the program "
                     "that wrote it, or start the run again.");
  next_report_ = a.size_count("scene.next_report");
  initial_soil_ = a.size_count("scene.initial_soil");
  out_water_.count = a.size_count("scene.out_water");
  out_soil_.count = a.size_count("scene.out_soil");
  out_water_.mass = a.real("scene.out_water_mass");
  out_soil_.mass = a.real("scene.out_soil_mass");
  next_excavation_ = a.real("scene.next_excavation");
  excavation_.excavations = a.count("scene.excavations");
  excavation_.removed_mass = a.real("scene.removed_mass");
  excavation_.momentum_error = a.real("scene.momentum_error");
  last_total_ = a.real("scene.last_total");
  field_epwp_now_ = a.real("scene.field_epwp_now");
  field_epwp_extreme_ = a.array("scene.field_epwp_extreme");
  const auto array_of = [&](const std::string& key, std::size_t n) {
    const auto& v = a.array(key);
    if (v.size() != n)
      throw InputError("Restart: checkpoint entry '" + key + "' has " + std::to_string(v.size()) +
                       " values, expected " + std::to_string(n) + ".");
    return v;
  };
  const auto sched = array_of("scene.schedule", 6);
  step_buoyancy_ = sched[5];
  inner_level_ = sched[0];
  dug_level_ = sched[1];
  next_tick_ = sched[2];
  last_time_ = sched[3];
  dig_clock_ = sched[4];
  const auto ew = array_of("scene.event_window", 3);
  event_.t0 = ew[0];
  event_.depth0 = ew[1];
  event_.max_speed = ew[2];
  event_.forces.load(a, "scene.event_window.");
  const auto rest = array_of("scene.rest", 7);
  rest_largest_speed_ = rest[6];
  balance_at_rest_ = rest[0];
  rest_windows_ = rest[1];
  rest_run_start_ = rest[2];
  rest_run_depth_ = rest[3];
  in_stagnation_ = rest[4] > 0.5;
  in_sudden_ = rest[5] > 0.5;
  // checkpoints written before the still windows were counted have none
  if (a.has("scene.still")) {
    const auto still = array_of("scene.still", 3);
    balance_still_ = still[0];
    still_windows_ = still[1];
    still_largest_speed_ = still[2];
  }
  for (auto* list : {&stagnations_, &sudden_sinkings_}) {
    const auto& flat =
        a.array(list == &stagnations_ ? "scene.stagnations" : "scene.sudden_sinkings");
    list->clear();
    for (std::size_t k = 0; k + 4 < flat.size(); k += 5)
      list->push_back({flat[k], flat[k + 1], flat[k + 2], flat[k + 3], flat[k + 4]});
  }
  row_.load(a, "scene.row.");
  window_sum_.load(a, "scene.window_sum.");
  bins_ = a.array("scene.bins");
  stress_bins_ = a.array("scene.stress_bins");
  stress_time_ = a.array("scene.stress_time");
  resistance_rows_ = load_table(a, "scene.resistance.", kResistanceColumns);
  reports_.assign(a.size_count("scene.reports"), Report());
  for (std::size_t k = 0; k < reports_.size(); ++k)
    reports_[k].load(a, "scene.report" + std::to_string(k) + ".");
  structure_object_->load_state(a, "structure.");
}

} // namespace

std::unique_ptr<Scene> make_caisson_scene() {
  return std::make_unique<CaissonScene>();
}

} // namespace caisson::app
