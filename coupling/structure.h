#pragma once
/// @file
/// The structure side of the coupled time loop: an abstract `Structure` (the caisson wall as the
/// particles see it) with a rigid and a finite-element implementation, the frame motion both
/// share (prescribed velocity schedule or Newton's law), the deal.II-free outline of the wall
/// section, and the factory the composition root calls.
///
/// ## One coupled step, as the time loop uses a Structure (dim = 2, world frame)
///
///  1. `surface()`: the contact surface the particle side contacts (segments, outward normals,
///     vertex velocities), valid for the step that starts now;
///  2. `set_contact_forces(points, forces)`: the contact reactions of this step, forces *on* the
///     structure at points on or near `surface()` [N per m out of plane];
///  3. `advance(t, dt)`: the frame moves from t to t + dt (schedule or Newton's law with the
///     resultant of step 2), the FE structure solves under the forces of step 2, and
///     `surface()` becomes the surface at t + dt.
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
/// object and FemStructure keeps its deal.II state behind a pointer to an incomplete type.  Only
/// coupling/fem_structure.cc includes fem/elastic_structure.h.  An FE structure needs MPI (and
/// Trilinos) initialised, e.g. by dealii::Utilities::MPI::MPI_InitFinalize in main().

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/files.h"
#include "common/interface_data.h"
#include "common/parameters.h"
#include "common/state.h"
#include "coupling/displacement_mapping.h"
#include "coupling/force_mapping.h"
#include "fem/parameters.h"

namespace caisson::fem {
template <int dim>
class ElasticStructure;
} // namespace caisson::fem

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
/// buoyancy F_b: `contact` (none added: the water particles' contact forces carry it) or
/// `hydrostatic` (water_density g times the wall's area below water_level, for runs without
/// water particles).  The horizontal motion is held (the frame is guided).
struct FrameMotionParameters {
  std::string mode = "prescribed";           ///< "prescribed" or "free"
  std::string velocity_schedule = "0:-1";    ///< time:velocity pairs [s:m/s]
  std::string interpolation = "constant";    ///< "constant" or "linear"
  std::vector<double> tip_position{43.2, 0}; ///< world (x, y) of the blade tip at t = 0 [m]
  double initial_velocity = 0.0;             ///< free mode: vertical velocity at t = 0 [m/s]
  double mass_per_length = 343800.0;         ///< free mode: M [kg/m]; default 2500 kg/m^3 times
                                             ///< the default wall section (137.52 m^2)
  double gravity = 9.81;                     ///< free mode: g, acting in -y [m/s^2]
  double jacking_force = 0.0;                ///< free mode: F_jack, downward positive [N/m]
  std::string buoyancy = "contact";          ///< free mode: "contact" or "hydrostatic"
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
  int solve_every = 1;          ///< FE solve every m-th advance(); displacement held between
  double spreading_factor = 1;  ///< force-mapping spreading length h = factor * particle spacing
  int output_every = 1;         ///< VTU field output at every N-th write_output() (0: never)
  double section_spacing = 1.0; ///< spacing of the section-resultant cuts along the height [m]
  bool average_loads = true;    ///< FE load = mean of the contact loads since the last solve
  /// tau [s]: the surface displacement relaxes towards the static solution u_s of each solve,
  /// u += min(1, interval / tau) (u_s - u) (Kelvin-Voigt dashpot beside the stiffness; the
  /// settled state is the static one).  The quasi-static, massless FE wall under the stiff
  /// contact penalty is a feedback loop of gain C M / dt^2 (C the wall's compliance, M the
  /// contact mass), far above 1 for a soft wall; with tau the gain is C M / (tau dt).  Stresses
  /// and section resultants are those of the static solution.
  double relaxation_time = 0.0;
  /// "newmark": the wall has mass, M u'' + K u = f (ElasticStructure::solve_dynamic, one
  /// Newmark step per coupling step, relative to the frame; the frame's own acceleration is
  /// not applied); "quasi_static": K u = f at every solve (with relaxation_time).  The dynamic
  /// wall breaks the quasi-static feedback loop: the contact penalty of a particle (m / dt^2)
  /// now acts against K + M / (beta dt^2), i.e. against the wall's mass.
  std::string dynamics = "newmark";
  /// Newmark gamma (beta = (gamma + 1/2)^2 / 4).  The default 0.9 damps the modes the coupled
  /// step cannot resolve (period below a few dt: a stiff wall's high modes, excited by the
  /// impulsive contact forces) and hardly the resolved ones (damping ratio ~ (gamma - 1/2)
  /// omega dt / 2: 0.5% for omega dt = 0.025, the caisson wall's first mode).  Measured: rigid
  /// against E = 3e13 Pa differ by 1.0% in the total resistance with gamma = 0.6, 0.2% with 0.9.
  double newmark_gamma = 0.9;
  /// The surface velocity the particles' contact (eqs 20-22) predicts with: "frame" (default),
  /// the frame's rigid velocity, the wall's deformation entering through the surface position
  /// only; "full": the FE nodal velocities added.  With "full" the explicit (staggered) contact
  /// feeds the wall's Newmark velocity, ~ (gamma / beta) / dt times each step's displacement,
  /// back into the next step's penalty: where one particle's penalty 2 m / dt^2 meets the few
  /// hundred kg of the sharp blade tip's nodes the loop gain exceeds 1.  Measured at the default
  /// caisson (concrete, 2.4 m particles): the wall's interface chattered at 0.2-0.4 m/s mean
  /// (up to 4 m/s) with "full", and with a hoop-stiffened wall (Structure/hoop_radius = 41.4)
  /// the tip force grew 3-fold per step at 31.9 m until the run stopped; "frame" from the same
  /// state ran to the end (docs/caisson.md).  Departure from a fully consistent contact; the
  /// wall's deformation rate (mm/s) is small against the frame's 1 m/s.
  std::string contact_velocity = "frame";

  /// Declares (or reads) every entry; the caller enters the section.
  void declare(ParameterVisitor& v);
  /// Re-checks every range; throws InputError naming "<section>/<key>".
  void check(const std::string& section = "Structure/FE") const;
};

/// Everything a structure is built from (section "Structure" and its subsections), for the
/// factory: kind, the elastic material (entries of "Structure" itself), "Structure/Geometry",
/// "Structure/Motion", "Structure/FE".
struct StructureParameters {
  std::string kind = "rigid";        ///< "rigid" or "fem"
  fem::ElasticParameters elastic;    ///< fem only
  fem::CaissonWallGeometry geometry; ///< the wall section (both kinds)
  FrameMotionParameters motion;      ///< the frame motion (both kinds)
  FemStructureParameters fe;         ///< fem only
  double rigid_segment_length = 0.0; ///< rigid only: outline subdivision [m]; 0 = dx / 2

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
  /// The hydrostatic buoyancy rho_f g A_submerged at the current state (0 unless buoyancy is
  /// "hydrostatic") [N/m].
  double buoyancy_force() const;
  /// The parameters.
  const FrameMotionParameters& parameters() const { return parameters_; }
  /// The velocity schedule (prescribed mode).
  const VelocitySchedule& schedule() const { return schedule_; }

  /// Restart: time, displacement and velocity of the frame under `prefix`.
  void save_state(StateArchive& archive, const std::string& prefix) const;
  void load_state(const StateArchive& archive, const std::string& prefix);

private:
  FrameMotionParameters parameters_;
  fem::CaissonWallGeometry geometry_;
  VelocitySchedule schedule_;
  bool free_ = false;
  double time_ = 0.0;
  double displacement_ = 0.0; ///< vertical displacement of the frame since t = 0 [m]
  double velocity_ = 0.0;     ///< vertical velocity [m/s]
  std::array<double, 2> translation0_{0.0, 0.0};
  RigidMotion motion_;

  void update_motion();
};

// ---- the Structure interface ------------------------------------------------------------------

/// The structure as the coupled time loop sees it; see the file comment for one step.
class Structure {
public:
  /// Virtual: structures are owned through std::unique_ptr<Structure>.
  virtual ~Structure() = default;

  /// "rigid" or "fem".
  virtual std::string kind() const = 0;
  /// The current contact surface in the world frame (segments, outward normals, vertex
  /// velocities); open, the structure on the left of the vertex order.
  virtual const ContactSurface& surface() const = 0;
  /// The contact forces of this step: points on or near surface() and the forces ON the
  /// structure, world frame, flat x0, y0, x1, y1, ... [N per m out of plane].  They stay in
  /// force until replaced.  Throws std::invalid_argument on a size mismatch and
  /// InstabilityError for a value that is not finite.
  virtual void set_contact_forces(const std::vector<double>& points,
                                  const std::vector<double>& forces) = 0;
  /// Advances from t to t + dt: the rigid motion of the frame, then (FE) the elastic solve;
  /// updates surface().
  virtual void advance(double t, double dt) = 0;
  /// The rigid motion of the frame (world frame).
  virtual const RigidMotion& motion() const = 0;
  /// The frame (its parameters and state: tip position, velocity, applied forces).
  virtual const FrameMotion& frame() const = 0;
  /// The resultant of the last contact forces: force and moment about the frame's reference
  /// point (reference_point() when they were set).
  virtual Resultant contact_resultant() const = 0;
  /// Writes the outputs of an output time into the existing folder `dir`: `structure.csv` (one
  /// row per call: time, step and figures()) and, FE, the VTU + PVD field output
  /// (`structure-NNNNN.vtu`, the step zero-padded to 5 digits, and `structure.pvd`; fields in
  /// the structure frame) and `structure_sections.csv` (section resultants N, V, M at cuts
  /// y = section_spacing, 2 section_spacing, ... of the structure frame, one row per cut).
  virtual void write_output(const std::string& dir, long step, double time);
  /// Restart: everything the structure needs to continue bit-for-bit (frame motion; FE:
  /// displacements, rates, load sums, solution), stored under `prefix` ("structure.").
  virtual void save_state(StateArchive& archive, const std::string& prefix) const = 0;
  /// Restores save_state() and the contact surface that follows from it.
  virtual void load_state(const StateArchive& archive, const std::string& prefix) = 0;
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
  /// Restart helpers: the contact resultant under `prefix`.
  static void save_resultant(StateArchive& archive, const std::string& prefix, const Resultant& r);
  static Resultant load_resultant(const StateArchive& archive, const std::string& prefix);
  /// Throws InputError unless the checkpoint's structure kind is this one.
  void check_kind(const StateArchive& archive, const std::string& prefix) const;
  /// Checks the sizes and values of a set_contact_forces() call (see there).
  static void check_contact_forces(const std::vector<double>& points,
                                   const std::vector<double>& forces);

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

  /// "rigid".
  std::string kind() const override { return "rigid"; }
  /// The outline moved by the frame; vertex velocities = the frame velocity.
  const ContactSurface& surface() const override { return surface_; }
  /// Stores the resultant of the forces (the rigid body needs nothing else).
  void set_contact_forces(const std::vector<double>& points,
                          const std::vector<double>& forces) override;
  /// Moves the frame (the free mode with the vertical contact resultant) and the surface.
  void advance(double t, double dt) override;
  /// The frame motion.
  const RigidMotion& motion() const override { return frame_.motion(); }
  /// The resultant of the last contact forces.
  Resultant contact_resultant() const override { return resultant_; }
  void save_state(StateArchive& archive, const std::string& prefix) const override;
  void load_state(const StateArchive& archive, const std::string& prefix) override;

  /// The frame and its state.
  const FrameMotion& frame() const override { return frame_; }
  /// The outline in the structure frame.
  const InterfacePolyline& outline() const { return mapping_.reference(); }

private:
  FrameMotion frame_;
  DisplacementMapping mapping_;
  ContactSurface surface_;
  Resultant resultant_;
};

// ---- the FE structure ------------------------------------------------------------------------

/// The caisson wall as a linear-elastic deal.II model (fem::ElasticStructure<2>) carried by the
/// frame: the top (id 4) is held by the frame (u = 0 relative to it), ids 0..3 are the coupling
/// boundary, the self-weight acts always.
///
/// advance(): the frame moves; every `solve_every`-th call (the first call included) the
/// contact forces (turned into the structure frame, their points taken back to the reference
/// configuration, see below) are mapped to tractions at the FE boundary quadrature points
/// (ForceMapping, force and moment exact) and the FE problem is solved with the factorisation
/// of the constructor.  With `average_loads` the load of a solve is the mean of the loads of
/// the advance() calls since the previous solve (each mapped at its own points), otherwise the
/// load of the current call.  Between solves the displacement is held.
///
/// Contact point p (world), found on the current surface at (segment s, xi): its reference
/// point is X(s, xi) + R^T (p - x(s, xi)): the polyline point of the reference configuration
/// plus the offset of p from the deformed surface, so that the load moment about the tip is
/// kept exactly in the rigid part of the motion (the FE displacement shifts it by u x F, the
/// small-deformation assumption of the FE model).
///
/// Surface: the FE polyline (face support points) deformed by the FE displacement and moved by
/// the frame.  Vertex velocities: frame velocity + (u_k - u_{k-1}) / (t_k - t_{k-1}), the mean
/// rate over the last solve interval, held until the next solve (its time integral then equals
/// the displacement increments).  The state at construction is the self-weight solution (so a
/// first solve does not show the self-weight as a velocity).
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

  /// "fem".
  std::string kind() const override { return "fem"; }
  /// The deformed FE polyline in the world.
  const ContactSurface& surface() const override { return surface_; }
  /// Stores the forces in the structure frame at their reference points (see the class
  /// comment) and their resultant.
  void set_contact_forces(const std::vector<double>& points,
                          const std::vector<double>& forces) override;
  /// Moves the frame; maps the load and solves on the solve steps; updates the surface.
  void advance(double t, double dt) override;
  /// The frame motion.
  const RigidMotion& motion() const override;
  /// The resultant of the last contact forces.
  Resultant contact_resultant() const override { return resultant_; }
  void save_state(StateArchive& archive, const std::string& prefix) const override;
  void load_state(const StateArchive& archive, const std::string& prefix) override;
  /// structure.csv, plus VTU + PVD (every output_every-th call) and the section resultants.
  void write_output(const std::string& dir, long step, double time) override;
  /// The rigid figures plus the FE ones (see Structure::figures()).
  std::vector<std::pair<std::string, double>> figures() const override;
  std::vector<std::array<double, 6>> section_table() const override;

  /// The FE model (for checks and outputs; include fem/elastic_structure.h to use it).
  const fem::ElasticStructure<2>& elastic_structure() const;
  /// The frame and its state.
  const FrameMotion& frame() const override;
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
  ContactSurface surface_;
  Resultant resultant_;
};

// ---- factory --------------------------------------------------------------------------------

/// Builds the structure of `parameters.kind`: "rigid" (a RigidStructure with outline segments
/// no longer than particle_spacing / 2; no deal.II object is built) or "fem" (a FemStructure
/// with the force mapping's h = spreading_factor * particle_spacing).  Throws InputError for an
/// unknown kind or bad parameters and std::invalid_argument unless particle_spacing > 0.
std::unique_ptr<Structure> make_structure(const StructureParameters& parameters,
                                          double particle_spacing);

/// make_structure() with the kind given separately (overrides parameters.kind).
std::unique_ptr<Structure> make_structure(const std::string& kind,
                                          const StructureParameters& parameters,
                                          double particle_spacing);

} // namespace caisson::coupling
