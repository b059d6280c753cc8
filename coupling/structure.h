#pragma once
/// @file
/// The structure side of the coupled time loop: an abstract `Structure` (the caisson wall as the
/// particles see it) with a rigid and a finite-element implementation, the frame motion both
/// share (prescribed velocity schedule or Newton's law), the deal.II-free outline of the wall
/// section, and the factory the composition root calls.
///
/// One coupled step is that of CoupledStructure (coupling/coupled_structure.h): surface(),
/// set_contact_forces(contacts), advance(t, dt) (the frame moves from t to t + dt, by its
/// schedule or by Newton's law with the vertical contact resultant; the FE wall then solves).
///
/// ## Frames
///
/// The structure frame is the frame of fem::CaissonWallGeometry (tip at y = 0, outer face at
/// x = x_outer).  It moves rigidly and vertically: world = structure + T(t), no rotation
/// (RigidMotion::rotation stays 0; the code goes through RigidMotion::to_frame() anyway).  The
/// frame's reference point is the blade tip, the structure-frame point (x_outer, 0) =
/// RigidMotion::centre; in the world it is at centre + translation (reference_point()).
/// Moments are about that point, counter-clockwise positive.
///
/// ## deal.II
///
/// This header includes no deal.II header: the rigid path (RigidStructure) constructs no deal.II
/// object and FemStructure keeps its deal.II state behind a pointer to an incomplete type (in
/// coupling/fem_structure.cc).  An FE structure needs MPI (and Trilinos) initialised, e.g. by
/// dealii::Utilities::MPI::MPI_InitFinalize in main().

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/files.h"
#include "common/interface_data.h"
#include "common/output_mesh.h"
#include "common/parameters.h"
#include "common/state.h"
#include "coupling/coupled_structure.h"
#include "coupling/displacement_mapping.h"
#include "coupling/force_mapping.h"
#include "fem/elastic_structure_fwd.h"
#include "fem/parameters.h"

namespace caisson::coupling {

// ---- the wall section, deal.II-free ---------------------------------------------------------

/// The coupling boundary (ids 0..3) of the wall section of `geometry` as a polyline in the
/// structure frame: the same open chain and orientation as fem::ElasticStructure::
/// interface_polyline() (counter-clockwise, the structure on the left): from the top of the
/// inner face (x_inner, height) down the inner face (id 1), the bevel (id 2, if tip_width <
/// thickness), the tip flat (id 3, if tip_width > 0), up the outer face (id 0) to (x_outer,
/// height).  Each face is divided into equal segments no longer than `max_segment_length`.
/// Throws InputError if the geometry fails CaissonWallGeometry::check() and
/// std::invalid_argument unless max_segment_length > 0.
InterfacePolyline caisson_wall_outline(const fem::CaissonWallGeometry& geometry,
                                       double max_segment_length);

/// The area of the wall section below the structure-frame height y [m^2] (0 for y <= 0, the
/// whole section for y >= height); the width at height y is tip_width + (thickness -
/// tip_width) y / bevel_height in the blade and the thickness above it.
double caisson_wall_area_below(const fem::CaissonWallGeometry& geometry, double y);

/// The vertical resultant of a pressure field on `surface` (world frame): the sum over its
/// segments of -integral p n_y ds, n the outward normal (positive: up, an uplift), each segment by
/// the composite midpoint rule on `samples` equal parts (the pressure need not be linear).  The
/// caisson scene's buoyancy of the hydrostatic pore pressure (p = 0 above the water).  Throws
/// std::invalid_argument unless samples >= 1.
double pressure_uplift(const ContactSurface& surface,
                       const std::function<double(double x, double y)>& pressure, int samples);

// ---- parameters -------------------------------------------------------------------------------

/// The rigid motion of the structure frame (section "Structure/Motion"); used by both kinds of
/// structure (the FE caisson is carried by the same frame).  Vertical motion only.
///
/// `prescribed`: the vertical velocity of the frame follows `velocity_schedule`, a comma list of
/// time:velocity pairs "t0:v0, t1:v1, ..." [s:m/s] with t0 = 0 and increasing times (negative
/// velocity = down).  `interpolation` constant holds v_k on [t_k, t_{k+1}) (a run can sink,
/// pause with v = 0, resume); linear interpolates between the pairs; after the last time the
/// last velocity holds.  The position is the exact integral of that velocity, so it does not
/// depend on the time steps.
///
/// `free`: Newton's law for the vertical motion, M dv/dt = F_contact,y - M g - F_jack + F_b,
/// with M = mass_per_length, g = gravity, F_jack = jacking_force (downward positive) and the
/// buoyancy F_b: `contact` (none added: the water particles' contact forces carry it),
/// `hydrostatic` (water_density g times the wall's area below water_level, for runs without
/// water particles) or `given` (the value the caller sets before each advance,
/// FrameMotion::set_buoyancy: the caisson scene with Water/hydrostatic_split, whose water
/// contacts carry only the excess pore pressure).  The horizontal motion is held (the frame is
/// guided).
struct FrameMotionParameters {
  /// The motion (entry `mode`): "prescribed" or "free".
  enum class Mode { prescribed, free };
  /// Between the schedule's pairs (entry `interpolation`): "constant" or "linear".
  enum class Interpolation { constant, linear };
  /// The buoyancy in free mode (entry `buoyancy`): "contact", "hydrostatic" or "given".
  enum class Buoyancy { contact, hydrostatic, given };
  /// The parameter-file names of Buoyancy (entry `buoyancy`).
  static const std::vector<std::pair<std::string, Buoyancy>>& buoyancy_options();

  Mode mode = Mode::prescribed;                          ///< "prescribed" or "free"
  std::string velocity_schedule = "0:-1";                ///< time:velocity pairs [s:m/s]
  Interpolation interpolation = Interpolation::constant; ///< "constant" or "linear"
  std::vector<double> tip_position{43.2, 0}; ///< world (x, y) of the blade tip at t = 0 [m]
  double initial_velocity = 0.0;             ///< free mode: vertical velocity at t = 0 [m/s]
  double mass_per_length = 343800.0;         ///< free mode: M [kg/m]; default 2500 kg/m^3 times
                                             ///< the default wall section (137.52 m^2)
  double gravity = 9.81;                     ///< free mode: g, acting in -y [m/s^2]
  double jacking_force = 0.0;                ///< free mode: F_jack, downward positive [N/m]
  Buoyancy buoyancy = Buoyancy::contact;     ///< free mode: "contact", "hydrostatic", "given"
  double water_level = 0.0;                  ///< hydrostatic buoyancy: world y of the water [m]
  double water_density = 1000.0;             ///< hydrostatic buoyancy: rho_f [kg/m^3]

  /// Declares (or reads) every entry; the caller enters the section.
  void declare(ParameterVisitor& v);
  /// Re-checks every range and parses the schedule (see VelocitySchedule::parse); throws
  /// InputError naming "<section>/<key>".
  void check(const std::string& section = "Structure/Motion") const;
};

/// The name the coupling brief used for FrameMotionParameters.
using RigidStructureParameters = FrameMotionParameters;

/// Settings of the FE structure in the coupled loop (section "Structure/FE").
struct FemStructureParameters {
  /// The wall's dynamics (entry `dynamics`): "newmark" or "quasi_static".
  enum class Dynamics { newmark, quasi_static };
  /// The surface velocity of the contact's prediction (entry `contact_velocity`): "frame" or
  /// "full".
  enum class ContactVelocity { frame, full };

  int solve_every = 1;          ///< FE solve every m-th advance(); displacement held between
  double spreading_factor = 1;  ///< force-mapping spreading length h = factor * particle spacing
  int output_every = 1;         ///< VTU field output at every N-th write_fields() (0: never)
  double section_spacing = 1.0; ///< spacing of the section-resultant cuts along the height [m]
  bool average_loads = true;    ///< FE load = mean of the contact loads since the last solve
  /// tau [s] of quasi_static: the surface displacement relaxes towards the static solution u_s
  /// of each solve, u += min(1, interval / tau) (u_s - u) (a Kelvin-Voigt dashpot beside the
  /// stiffness; the settled state is the static one).  The massless wall under the stiff
  /// contact penalty is a feedback loop of gain C M / dt^2 (C the wall's compliance, M the
  /// contact mass), far above 1 for a soft wall; with tau the gain is C M / (tau dt).  Stresses
  /// and section resultants are those of the static solution.
  double relaxation_time = 0.0;
  /// newmark: the wall has mass, M u'' + K u = f (ElasticStructure::solve_dynamic, one Newmark
  /// step per solve, relative to the frame; the frame's own acceleration is not applied): the
  /// contact penalty of a particle (m / dt^2) acts against K + M / (beta dt^2), which breaks
  /// the quasi-static feedback loop; quasi_static: K u = f at every solve (with
  /// relaxation_time).
  Dynamics dynamics = Dynamics::newmark;
  /// Newmark gamma (beta = (gamma + 1/2)^2 / 4).  The default 0.9 damps the modes the coupled
  /// step cannot resolve (period below a few dt: a stiff wall's high modes, excited by the
  /// impulsive contact forces) and hardly the resolved ones (damping ratio ~ (gamma - 1/2)
  /// omega dt / 2); measurements in docs/architecture.md ("Departures").
  double newmark_gamma = 0.9;
  /// frame (default): the contact (eqs 20-22) predicts with the frame's rigid velocity, the
  /// wall's deformation entering through the surface position only (its speed through
  /// ContactSurface::hidden_speed); full: with the FE nodal velocities added.  The explicit
  /// coupling of full feeds the wall's Newmark velocity back into the next step's penalty,
  /// unstable where a particle's penalty meets the light nodes of the sharp blade tip
  /// (docs/architecture.md, "Departures"; docs/caisson.md).
  ContactVelocity contact_velocity = ContactVelocity::frame;
  /// The run stops (InstabilityError) when the wall's largest displacement relative to the
  /// frame exceeds this fraction of the wall's height: the FE model is linear (small
  /// displacements and rotations), and the contact maps its displacement onto the surface.
  double max_displacement_ratio = 0.05;

  /// Declares (or reads) every entry; the caller enters the section.
  void declare(ParameterVisitor& v);
  /// Re-checks every range; throws InputError naming "<section>/<key>".
  void check(const std::string& section = "Structure/FE") const;
};

/// Everything a structure is built from (section "Structure" and its subsections), for the
/// factory: kind, the elastic material (entries of "Structure" itself), "Structure/Geometry",
/// "Structure/Motion", "Structure/FE".
struct StructureParameters {
  /// The kind of structure (entry `kind`): "rigid" or "fem".
  enum class Kind { rigid, fem };

  Kind kind = Kind::rigid;           ///< "rigid" or "fem"
  fem::ElasticParameters elastic;    ///< fem only
  fem::CaissonWallGeometry geometry; ///< the wall section (both kinds)
  FrameMotionParameters motion;      ///< the frame motion (both kinds)
  FemStructureParameters fe;         ///< fem only
  double rigid_segment_length = 0.0; ///< rigid only: outline subdivision [m]; 0 = dx / 2

  /// The names of the kinds in a parameter file ("rigid", "fem").
  static const std::vector<std::pair<std::string, Kind>>& kind_options();
  /// Declares (or reads) `kind`, the elastic entries and the three subsections; the caller
  /// enters "Structure".
  void declare(ParameterVisitor& v);
  /// Checks every part, the FE ones for either kind (sections named from `section`); throws
  /// InputError.
  void check(const std::string& section = "Structure") const;
};

// ---- the frame motion -----------------------------------------------------------------------

/// A piecewise constant or piecewise linear velocity of time, and its exact integral.
class VelocitySchedule {
public:
  /// Parses "t0:v0, t1:v1, ..." (t0 = 0, strictly increasing times, finite values; empty
  /// entries are skipped), interpolated linearly or held constant.  Throws InputError naming
  /// `path`.
  static VelocitySchedule parse(const std::string& path, const std::string& text, bool linear);

  /// The velocity at time t: constant: v_k for t_k <= t < t_{k+1} (right-continuous); linear:
  /// interpolated; before t0 = 0 the first value, after the last time the last value [m/s].
  double velocity(double t) const;
  /// The integral of velocity() from 0 to t (negative for t < 0), exact to round-off [m].
  double displacement(double t) const;

  /// The times of the pairs [s].
  const std::vector<double>& times() const { return times_; }
  /// The velocities of the pairs [m/s].
  const std::vector<double>& velocities() const { return velocities_; }
  /// Whether the velocity is interpolated linearly between the pairs.
  bool linear() const { return linear_; }

private:
  std::vector<double> times_;
  std::vector<double> velocities_;
  std::vector<double> displacement_at_; ///< the integral from 0 to times_[k]
  bool linear_ = false;
};

/// The rigid, vertical motion of the structure frame (see FrameMotionParameters) and its state.
class FrameMotion {
public:
  /// Checks `parameters` (InputError) and sets the state at t = 0: the tip at
  /// parameters.tip_position, the velocity schedule.velocity(0) or initial_velocity (free).
  FrameMotion(const FrameMotionParameters& parameters, const fem::CaissonWallGeometry& geometry);

  /// Moves the frame from t to t + dt.  Prescribed: position and velocity of the schedule at
  /// t + dt (exact for any dt; the velocity is the right-continuous value).  Free: with
  /// a = (contact_force_y + applied_force_y()) / M held over the step,
  ///   v(t + dt) = v + a dt,   y(t + dt) = y + dt (v + v(t + dt)) / 2,
  /// the exact motion under the step's constant force (second order for a force that varies).
  /// Throws std::invalid_argument unless dt > 0 and the values are finite.
  void advance(double t, double dt, double contact_force_y);

  /// The frame motion in the form the displacement mapping takes (rotation 0, centre = the tip
  /// in the structure frame, (x_outer, 0)).
  const RigidMotion& motion() const { return motion_; }
  /// The time of the current state [s].
  double time() const { return time_; }
  /// The world position of the blade tip [m].
  std::array<double, 2> tip_position() const;
  /// The vertical force on the frame other than contact at the current state, -M g - F_jack +
  /// F_b (whatever the mode, from the free-mode parameters) [N/m].
  double applied_force_y() const;
  /// The buoyancy added to the frame: hydrostatic, rho_f g A_submerged at the current state;
  /// given, the last set_buoyancy(); contact, 0 [N/m].
  double buoyancy_force() const;
  /// Buoyancy "given": the buoyancy [N/m] of the following advance() calls (upward positive;
  /// ignored otherwise).  Throws std::invalid_argument unless finite.
  void set_buoyancy(double force);
  /// The parameters.
  const FrameMotionParameters& parameters() const { return parameters_; }
  /// The velocity schedule (prescribed mode).
  const VelocitySchedule& schedule() const { return schedule_; }
  /// Free mode: the vertical acceleration of the last advance(), (F_contact,y + applied) / M
  /// [m/s^2] (0 before the first and in prescribed mode).
  double acceleration() const { return acceleration_; }

  /// Restart: time, displacement and velocity of the frame under `prefix`.
  void save_state(StateArchive& archive, const std::string& prefix) const;
  void load_state(const StateArchive& archive, const std::string& prefix);

private:
  FrameMotionParameters parameters_;
  fem::CaissonWallGeometry geometry_;
  VelocitySchedule schedule_;
  bool free_ = false;
  double time_ = 0.0;
  double displacement_ = 0.0;   ///< vertical displacement of the frame since t = 0 [m]
  double velocity_ = 0.0;       ///< vertical velocity [m/s]
  double given_buoyancy_ = 0.0; ///< buoyancy "given": the last set_buoyancy() [N/m]
  double acceleration_ = 0.0;   ///< free mode: the acceleration of the last advance() [m/s^2]
  std::array<double, 2> translation0_{0.0, 0.0};
  RigidMotion motion_;

  void update_motion();
};

// ---- the Structure interface ------------------------------------------------------------------

/// The caisson wall as the coupled time loop sees it (see CoupledStructure for one step), carried
/// by the frame: set_contact_forces() keeps the resultant about the frame's reference point,
/// advance() moves the frame (free mode: with the vertical resultant) before the
/// implementation's own part.
class Structure : public CoupledStructure {
public:
  /// The kind of the structure.
  using Kind = StructureParameters::Kind;

  /// Checks the parameters (InputError) and sets the frame at t = 0.
  Structure(const FrameMotionParameters& motion, const fem::CaissonWallGeometry& geometry);

  /// The kind (rigid or fem).
  virtual Kind kind() const = 0;
  /// Its name, "rigid" or "fem".
  std::string kind_name() const;
  /// The current contact surface in the world frame (segments, outward normals, vertex
  /// velocities); open, the structure on the left of the vertex order.
  const ContactSurface& surface() const final { return surface_; }
  /// Checks the records (check_contact_records) and keeps their resultant.
  void set_contact_forces(const ContactRecords& contacts) override;
  /// Moves the frame from t to t + dt (FrameMotion::advance with the vertical resultant).
  void advance(double t, double dt) override;
  /// The resultant of the last contact forces: force and moment about the frame's reference
  /// point (reference_point() when they were set).
  const Resultant& contact_resultant() const final { return resultant_; }
  /// The rigid motion of the frame (world frame).
  const RigidMotion& motion() const { return frame_.motion(); }
  /// The frame (its parameters and state: tip position, velocity, applied forces).
  const FrameMotion& frame() const { return frame_; }
  /// FrameMotion::set_buoyancy (buoyancy "given").
  void set_buoyancy(double force) { frame_.set_buoyancy(force); }
  /// Writes the results at `time` into the existing folder `dir`: `structure.csv` (one row per
  /// call: time, step and figures()) and, FE, `structure_sections.csv` (section resultants N,
  /// V, M at cuts y = section_spacing, 2 section_spacing, ... of the structure frame, one row
  /// per cut).
  virtual void write_output(const std::string& dir, long step, double time);
  /// The meshes of an output time, world frame (common/output_mesh.h): the outline of
  /// surface(), closed by the top (block "caisson", outline_mesh()); FE adds the wall's mesh
  /// (block "caisson_fe", fem::ElasticStructure::output_mesh(), moved by the frame).
  virtual std::vector<OutputMesh> output_meshes() const;
  /// The field files of an output time in `dir`: FE, every output_every-th call, the wall's VTU
  /// (`structure-NNNNN.vtu`, the step zero-padded to 5 digits; the undeformed mesh moved by the
  /// frame into the world frame, with the displacement relative to the frame) and the index
  /// `structure.pvd` of every VTU so far (kept across a restart); rigid: none.
  virtual void write_fields(const std::string& /*dir*/, long /*step*/, double /*time*/) {}
  /// Restart: everything the structure needs to continue bit-for-bit under `prefix`
  /// ("structure."): the kind, the frame motion and the resultant (FE: and the wall's state).
  virtual void save_state(StateArchive& archive, const std::string& prefix) const;
  /// Restores save_state(); throws InputError for a checkpoint of another kind.  An
  /// implementation restores its own part and the contact surface that follows.
  virtual void load_state(const StateArchive& archive, const std::string& prefix);
  /// Scalar figures for the time series and the summary, names stable per kind:
  /// tip_position_x, tip_position_y [m], frame_velocity_y [m/s], contact_force_x,
  /// contact_force_y [N/m], contact_moment [N m/m], applied_force_y [N/m]; FE adds
  /// tip_displacement_x, tip_displacement_y, max_displacement [m], max_von_mises [Pa],
  /// fe_solves [-], kinetic_energy [J/m] (0 when quasi-static) (the FE solve time is
  /// elastic_structure().last_solve_seconds(); it is not a figure because figures must be
  /// reproducible).
  virtual std::vector<std::pair<std::string, double>> figures() const;
  /// The wall's section resultants now, one row per cut along the height: height, x_min,
  /// x_max, normal force N, shear force V, bending moment M (fem/elastic_structure.h
  /// SectionResultant); empty for a rigid structure.
  virtual std::vector<std::array<double, 6>> section_table() const { return {}; }

  /// The frame's reference point in the world: motion().centre + motion().translation, the
  /// blade tip [m].
  std::array<double, 2> reference_point() const;

protected:
  FrameMotion frame_;      ///< the frame motion
  ContactSurface surface_; ///< the current contact surface (world frame)
  Resultant resultant_;    ///< the resultant of the last contact forces

private:
  CsvWriter csv_;
  std::string csv_path_;
};

// ---- the rigid structure ----------------------------------------------------------------------

/// The caisson wall as a rigid body: the outline of the wall section moved by the frame.
class RigidStructure : public Structure {
public:
  /// The outline is caisson_wall_outline(geometry, max_segment_length) (the caller passes about
  /// half the particle spacing so that contact points localise).  Throws InputError for bad
  /// parameters.
  RigidStructure(const FrameMotionParameters& motion, const fem::CaissonWallGeometry& geometry,
                 double max_segment_length);

  /// Kind::rigid.
  Kind kind() const override { return Kind::rigid; }
  /// Moves the frame (the free mode with the vertical contact resultant) and the surface, whose
  /// vertex velocities are the frame's.
  void advance(double t, double dt) override;
  void load_state(const StateArchive& archive, const std::string& prefix) override;

  /// The outline in the structure frame.
  const InterfacePolyline& outline() const { return mapping_.reference(); }

private:
  DisplacementMapping mapping_;
};

// ---- the FE structure ------------------------------------------------------------------------

/// The caisson wall as a linear-elastic deal.II model (fem::ElasticStructure<2>) carried by the
/// frame: the top (id 4) is held by the frame (u = 0 relative to it), ids 0..3 are the coupling
/// boundary, the self-weight acts always.  The load, the solve policy (solve_every,
/// average_loads; Newmark or quasi-static with relaxation_time) and the surface are those of
/// the FE wall core (coupling/fe_wall.h) in the moving frame.
///
/// Surface: the FE polyline (face support points) deformed by the FE displacement and moved by
/// the frame; vertex velocities: the frame's (contact_velocity = frame) or the frame's plus the
/// wall's rate of the last solve (full).  The state at construction is the self-weight solution
/// (so a first solve does not show the self-weight as a velocity).
///
/// Free frame (Structure/Motion/mode = free): the FE solves the deformation relative to the frame,
/// which accelerates with a (FrameMotion::acceleration()); in that frame the wall's body force is
/// rho (g + a_y) downwards, so every solve scales the self-weight by (g + a_y) / g
/// (fem::ElasticStructure::set_body_force_scale; g from Structure/gravity, skipped if it is 0).
/// The wall's mass is Structure/density times its section, the same as the frame's M without
/// ballast (the caisson scene: M = rho A + ballast, the ballast lumped in the frame).  With
/// solve_every > 1 the scale is that of the solve step (the loads are averaged, the scale is
/// not).  A prescribed frame keeps rho g (a schedule's velocity steps are impulses).
class FemStructure : public Structure {
public:
  /// Builds the mesh (fem::make_caisson_wall), the FE system and its factorisation, and solves
  /// for the self-weight.  The force mapping's spreading length is spreading_factor *
  /// particle_spacing.  Throws InputError for bad parameters.  Needs MPI initialised.
  FemStructure(const FemStructureParameters& parameters, const fem::ElasticParameters& elastic,
               const fem::CaissonWallGeometry& geometry, const FrameMotionParameters& motion,
               double particle_spacing);
  /// Releases the FE model before its triangulation.
  ~FemStructure() override;
  /// Not copyable (owns the deal.II model).
  FemStructure(const FemStructure&) = delete;
  /// Not copyable.
  FemStructure& operator=(const FemStructure&) = delete;

  /// Kind::fem.
  Kind kind() const override { return Kind::fem; }
  /// Keeps the resultant and the wall's load (FeWall::set_contact_load in the frame).
  void set_contact_forces(const ContactRecords& contacts) override;
  /// Moves the frame; maps the load and solves on the solve steps; updates the surface.
  void advance(double t, double dt) override;
  void save_state(StateArchive& archive, const std::string& prefix) const override;
  void load_state(const StateArchive& archive, const std::string& prefix) override;
  /// structure.csv and the section resultants.
  void write_output(const std::string& dir, long step, double time) override;
  /// The outline and the wall's mesh ("caisson_fe").
  std::vector<OutputMesh> output_meshes() const override;
  /// The wall's VTU and structure.pvd (every output_every-th call).
  void write_fields(const std::string& dir, long step, double time) override;
  /// The rigid figures plus the FE ones (see Structure::figures()).
  std::vector<std::pair<std::string, double>> figures() const override;
  std::vector<std::array<double, 6>> section_table() const override;

  /// The FE model (for checks and outputs; include fem/elastic_structure.h to use it).
  const fem::ElasticStructure<2>& elastic_structure() const;
  /// The force mapping (its report() tells what the last build did).
  const ForceMapping& force_mapping() const;
  /// The displacement mapping of the FE polyline (reference configuration).
  const DisplacementMapping& displacement_mapping() const;
  /// The FE displacement at the polyline vertices, relative to the frame [m].
  const std::vector<double>& interface_displacements() const;
  /// The number of FE solves so far (the self-weight solve of the constructor included).
  long n_solves() const;
  /// The tractions of the last solve at the interface quadrature points [Pa].
  const std::vector<double>& last_tractions() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---- factory --------------------------------------------------------------------------------

/// Builds the structure of `parameters.kind`: rigid (a RigidStructure with outline segments no
/// longer than particle_spacing / 2, or rigid_segment_length; no deal.II object is built) or
/// fem (a FemStructure with the force mapping's h = spreading_factor * particle_spacing).
/// Throws InputError for bad parameters and std::invalid_argument unless particle_spacing > 0.
std::unique_ptr<Structure> make_structure(const StructureParameters& parameters,
                                          double particle_spacing);

/// make_structure() with the kind given separately (overrides parameters.kind).
std::unique_ptr<Structure> make_structure(StructureParameters::Kind kind,
                                          const StructureParameters& parameters,
                                          double particle_spacing);

} // namespace caisson::coupling
