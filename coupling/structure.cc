// The deal.II-free part of coupling/structure.h: the wall outline, the parameters, the velocity
// schedule, the frame motion, the Structure base, the rigid structure and the factory.  The FE
// structure is in fem_structure.cc.
#include "coupling/structure.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "common/error.h"

namespace caisson::coupling {

namespace {

/// Appends the face a -> b, divided into equal segments no longer than `h`, without its end
/// vertex (the next face starts there).
void add_face(InterfacePolyline& p, const std::array<double, 2>& a, const std::array<double, 2>& b,
              int id, double h) {
  const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
  const int n = std::max(1, static_cast<int>(std::ceil(length / h - 1e-9)));
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / n;
    p.points.push_back(a[0] + s * (b[0] - a[0]));
    p.points.push_back(a[1] + s * (b[1] - a[1]));
    p.segment_boundary_id.push_back(id);
  }
}

} // namespace

// ---- the wall section -------------------------------------------------------------------------

InterfacePolyline caisson_wall_outline(const fem::CaissonWallGeometry& g,
                                       const double max_segment_length) {
  g.check();
  if (!(max_segment_length > 0) || !std::isfinite(max_segment_length))
    throw std::invalid_argument("caisson_wall_outline: max_segment_length = " +
                                format_real(max_segment_length) + " must be positive");
  const double x_o = g.x_outer, x_i = g.x_inner(), H = g.height, w = g.tip_width;
  const bool has_bevel = w < g.thickness;
  const double h_b = has_bevel ? g.bevel_height() : 0.0;
  InterfacePolyline p;
  p.dim = 2;
  p.closed = false;
  add_face(p, {x_i, H}, {x_i, h_b}, 1, max_segment_length);
  if (has_bevel)
    add_face(p, {x_i, h_b}, {x_o - w, 0.0}, 2, max_segment_length);
  if (w > 0)
    add_face(p, {x_o - w, 0.0}, {x_o, 0.0}, 3, max_segment_length);
  add_face(p, {x_o, 0.0}, {x_o, H}, 0, max_segment_length);
  p.points.push_back(x_o);
  p.points.push_back(H);
  return p;
}

double caisson_wall_area_below(const fem::CaissonWallGeometry& g, const double y) {
  const double T = g.thickness, w = g.tip_width;
  const double h_b = w < T ? g.bevel_height() : 0.0;
  const double yc = std::clamp(y, 0.0, g.height);
  if (yc <= h_b) // width w + (T - w) s / h_b
    return w * yc + 0.5 * (T - w) * yc * yc / h_b;
  return 0.5 * (T + w) * h_b + T * (yc - h_b);
}

double pressure_uplift(const ContactSurface& surface,
                       const std::function<double(double x, double y)>& pressure,
                       const int samples) {
  if (samples < 1)
    throw std::invalid_argument("pressure_uplift: samples = " + std::to_string(samples) +
                                " must be at least 1");
  double uplift = 0;
  for (std::size_t k = 0; k < surface.n_segments(); ++k) {
    const auto a = surface.point(k, 0.0), b = surface.point(k, 1.0);
    const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
    const double ny = surface.normals[2 * k + 1];
    double sum = 0;
    for (int j = 0; j < samples; ++j) {
      const double xi = (j + 0.5) / samples;
      sum += pressure(a[0] + xi * (b[0] - a[0]), a[1] + xi * (b[1] - a[1]));
    }
    uplift -= ny * length * sum / samples;
  }
  return uplift;
}

// ---- parameters -------------------------------------------------------------------------------

const std::vector<std::pair<std::string, FrameMotionParameters::Buoyancy>>&
FrameMotionParameters::buoyancy_options() {
  static const std::vector<std::pair<std::string, Buoyancy>> options = {
      {"contact", Buoyancy::contact},
      {"hydrostatic", Buoyancy::hydrostatic},
      {"given", Buoyancy::given}};
  return options;
}

void FrameMotionParameters::declare(ParameterVisitor& v) {
  v.choice("mode", mode, {{"prescribed", Mode::prescribed}, {"free", Mode::free}},
           "motion of the structure frame: prescribed (the velocity schedule) or free "
           "(Newton's law: contact forces, self-weight, jacking force, buoyancy; vertical only)");
  v.text("velocity_schedule", velocity_schedule,
         "prescribed mode: vertical velocity of the frame as comma-separated time:velocity "
         "pairs [s:m/s], the first at time 0, times increasing, negative = down "
         "(e.g. '0:-1, 36:-1, 40:0': sink at 1 m/s, stop at 40 s)");
  v.choice("interpolation", interpolation,
           {{"constant", Interpolation::constant}, {"linear", Interpolation::linear}},
           "prescribed mode: between the schedule's times the velocity is held (constant, "
           "until the next time) or interpolated linearly; after the last time it is held");
  v.reals("tip_position", tip_position, "m", Range::any(),
          "world position x, y of the blade tip (the structure-frame point (x_outer, 0)) at "
          "t = 0; the default is the default geometry's tip (world = structure frame)",
          2);
  v.real("initial_velocity", initial_velocity, "m/s", Range::any(),
         "free mode: vertical velocity of the frame at t = 0");
  v.real("mass_per_length", mass_per_length, "kg/m", Range::positive(),
         "free mode: mass of the structure per unit length out of plane (default: 2500 kg/m^3 "
         "times the default wall section, 137.52 m^2)");
  v.real("gravity", gravity, "m/s^2", Range::non_negative(),
         "free mode: gravitational acceleration, acting in -y");
  v.real("jacking_force", jacking_force, "N/m", Range::any(),
         "free mode: force of the jacks (or ballast) on the frame, downward positive");
  v.choice("buoyancy", buoyancy, buoyancy_options(),
           "free mode: buoyancy already in the water particles' contact forces (contact: "
           "nothing added), water_density g times the wall area below water_level "
           "(hydrostatic: for runs without water particles), or set by the scene at every step "
           "(given: the caisson scene with Water/hydrostatic_split = true, whose water contacts "
           "carry only the excess pore pressure; it integrates the water model's hydrostatic "
           "pressure over the submerged outline)");
  v.real("water_level", water_level, "m", Range::any(),
         "hydrostatic buoyancy: world y of the water surface");
  v.real("water_density", water_density, "kg/m^3", Range::positive(),
         "hydrostatic buoyancy: density of the water");
}

void FrameMotionParameters::check(const std::string& section) const {
  check_ranges(*this, section);
  VelocitySchedule::parse(with_section(section, "velocity_schedule"), velocity_schedule,
                          interpolation == Interpolation::linear);
}

void FemStructureParameters::declare(ParameterVisitor& v) {
  v.integer("solve_every", solve_every, Range::at_least(1),
            "FE solve at every m-th coupling step (the first included); between solves the "
            "displacement is held");
  v.real("spreading_factor", spreading_factor, "-", Range::positive(),
         "spreading length h of the contact forces along the FE boundary, in particle "
         "spacings (the support radius is 2h)");
  v.integer("output_every", output_every, Range::at_least(0),
            "VTU + PVD field output at every N-th output time (0: never); the section "
            "resultants are written at every output time");
  v.real("section_spacing", section_spacing, "m", Range::positive(),
         "spacing of the horizontal cuts of the section resultants (N, V, M) along the height");
  v.flag("average_loads", average_loads,
         "with solve_every > 1: the FE load is the mean of the contact loads of the steps since "
         "the last solve (true) or the load of the solve step alone (false)");
  v.choice("dynamics", dynamics,
           {{"newmark", Dynamics::newmark}, {"quasi_static", Dynamics::quasi_static}},
           "newmark: the wall has mass (M u'' + K u = f, one Newmark step per solve); "
           "quasi_static: K u = f at every solve (a massless wall, see relaxation_time)");
  v.real("newmark_gamma", newmark_gamma, "-", Range::closed(0.5, 1.0),
         "Newmark gamma (beta = (gamma + 1/2)^2 / 4); 1/2 conserves energy, larger values damp "
         "the highest modes");
  v.real("relaxation_time", relaxation_time, "s", Range::non_negative(),
         "tau of the surface's relaxation towards the static FE solution, tau du/dt = "
         "u_static - u (0: the surface takes the static solution at once; see coupling/"
         "structure.h)");
  v.choice("contact_velocity", contact_velocity,
           {{"frame", ContactVelocity::frame}, {"full", ContactVelocity::full}},
           "surface velocity of the contact's prediction (eqs 20-22): the frame's rigid "
           "velocity (frame; the deformation enters through the surface position) or with the "
           "FE nodal velocities added (full; the explicit coupling of the nodal velocities "
           "into the penalty is unstable at the light blade tip, see coupling/structure.h)");
  v.real("max_displacement_ratio", max_displacement_ratio, "-", Range::open_closed(0.0, 1.0),
         "the run stops when the wall's largest displacement (relative to the frame) exceeds "
         "this fraction of its height: beyond it the linear, small-displacement FE model and "
         "the contact's displacement mapping do not hold");
}

void FemStructureParameters::check(const std::string& section) const {
  check_ranges(*this, section);
  if (dynamics == Dynamics::newmark && relaxation_time > 0)
    throw InputError("Parameter '" + with_section(section, "relaxation_time") +
                     "' = " + format_real(relaxation_time) + " applies to " +
                     with_section(section, "dynamics") +
                     " = quasi_static only (allowed with newmark: 0).");
}

const std::vector<std::pair<std::string, StructureParameters::Kind>>&
StructureParameters::kind_options() {
  static const std::vector<std::pair<std::string, Kind>> options{{"rigid", Kind::rigid},
                                                                 {"fem", Kind::fem}};
  return options;
}

void StructureParameters::declare(ParameterVisitor& v) {
  v.choice("kind", kind, kind_options(),
           "the caisson as a rigid body (rigid) or a linear-elastic finite-element model carried "
           "by the frame (fem)");
  elastic.declare(v);
  v.real("rigid_segment_length", rigid_segment_length, "m", Range::non_negative(),
         "rigid kind: largest segment of the wall outline the particles see (0: half the "
         "particle spacing)");
  {
    Section s(v, "Geometry");
    geometry.declare(v);
  }
  {
    Section s(v, "Motion");
    motion.declare(v);
  }
  {
    Section s(v, "FE");
    fe.declare(v);
  }
}

void StructureParameters::check(const std::string& section) const {
  geometry.check(with_section(section, "Geometry"));
  motion.check(with_section(section, "Motion"));
  // The FE entries are checked for either kind: a bad value is reported wherever it is.
  elastic.check(section);
  fe.check(with_section(section, "FE"));
}

// ---- VelocitySchedule ------------------------------------------------------------------------

VelocitySchedule VelocitySchedule::parse(const std::string& path, const std::string& text,
                                         const bool linear) {
  const std::string shown = trim(text);
  const auto fail = [&](const std::string& why) {
    throw InputError("Parameter '" + path + "' = '" + shown + "' " + why +
                     "; expected comma-separated time:velocity pairs [s:m/s], the first at "
                     "time 0, times increasing (e.g. '0:-1, 36:-1, 40:0').");
  };
  const auto number = [&](const std::string& item, std::size_t k, const char* what) {
    const std::string t = trim(item);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
      fail("has entry " + std::to_string(k + 1) + " with " + what + " '" + t +
           "' that is not a finite real number");
    return v;
  };
  VelocitySchedule s;
  s.linear_ = linear;
  std::stringstream ss(text);
  std::string item;
  std::size_t k = 0;
  while (std::getline(ss, item, ',')) {
    if (trim(item).empty())
      continue;
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos)
      fail("has entry " + std::to_string(k + 1) + " '" + trim(item) + "' without ':'");
    const double t = number(item.substr(0, colon), k, "time");
    const double v = number(item.substr(colon + 1), k, "velocity");
    if (k == 0 && t != 0.0)
      fail("starts at time " + format_real(t) + ", not 0");
    if (k > 0 && !(t > s.times_.back()))
      fail("has time " + format_real(t) + " (entry " + std::to_string(k + 1) +
           ") not after the time " + format_real(s.times_.back()) + " before it");
    s.times_.push_back(t);
    s.velocities_.push_back(v);
    ++k;
  }
  if (s.times_.empty())
    fail("has no time:velocity pair");
  s.displacement_at_.assign(s.times_.size(), 0.0);
  for (std::size_t j = 1; j < s.times_.size(); ++j) {
    const double dt = s.times_[j] - s.times_[j - 1];
    const double mean =
        s.linear_ ? 0.5 * (s.velocities_[j - 1] + s.velocities_[j]) : s.velocities_[j - 1];
    s.displacement_at_[j] = s.displacement_at_[j - 1] + mean * dt;
  }
  return s;
}

double VelocitySchedule::velocity(const double t) const {
  if (t < times_.front())
    return velocities_.front();
  // k: the last pair with times_[k] <= t.
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) -
      1;
  if (k + 1 == times_.size() || !linear_)
    return velocities_[k];
  const double s = (t - times_[k]) / (times_[k + 1] - times_[k]);
  return velocities_[k] + s * (velocities_[k + 1] - velocities_[k]);
}

double VelocitySchedule::displacement(const double t) const {
  if (t < times_.front())
    return velocities_.front() * (t - times_.front());
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) -
      1;
  const double tau = t - times_[k];
  if (k + 1 == times_.size() || !linear_)
    return displacement_at_[k] + velocities_[k] * tau;
  const double slope = (velocities_[k + 1] - velocities_[k]) / (times_[k + 1] - times_[k]);
  return displacement_at_[k] + velocities_[k] * tau + 0.5 * slope * tau * tau;
}

// ---- FrameMotion ----------------------------------------------------------------------------

FrameMotion::FrameMotion(const FrameMotionParameters& p, const fem::CaissonWallGeometry& g)
    : parameters_(p)
    , geometry_(g) {
  parameters_.check();
  geometry_.check();
  schedule_ =
      VelocitySchedule::parse("Structure/Motion/velocity_schedule", p.velocity_schedule,
                              p.interpolation == FrameMotionParameters::Interpolation::linear);
  free_ = p.mode == FrameMotionParameters::Mode::free;
  translation0_ = {p.tip_position[0] - g.x_outer, p.tip_position[1]};
  motion_.centre = {g.x_outer, 0.0};
  velocity_ = free_ ? p.initial_velocity : schedule_.velocity(0.0);
  update_motion();
}

void FrameMotion::update_motion() {
  motion_.translation = {translation0_[0], translation0_[1] + displacement_};
  motion_.velocity = {0.0, velocity_};
  motion_.rotation = 0.0;
  motion_.angular_velocity = 0.0;
}

std::array<double, 2> FrameMotion::tip_position() const {
  return {motion_.centre[0] + motion_.translation[0], motion_.centre[1] + motion_.translation[1]};
}

void FrameMotion::set_buoyancy(const double force) {
  if (!std::isfinite(force))
    throw std::invalid_argument("FrameMotion::set_buoyancy: the force " + format_real(force) +
                                " is not finite");
  given_buoyancy_ = force;
}

double FrameMotion::buoyancy_force() const {
  if (parameters_.buoyancy == FrameMotionParameters::Buoyancy::given)
    return given_buoyancy_;
  if (parameters_.buoyancy != FrameMotionParameters::Buoyancy::hydrostatic)
    return 0.0;
  const double submerged_height = parameters_.water_level - tip_position()[1];
  return parameters_.water_density * parameters_.gravity *
         caisson_wall_area_below(geometry_, submerged_height);
}

double FrameMotion::applied_force_y() const {
  return -parameters_.mass_per_length * parameters_.gravity - parameters_.jacking_force +
         buoyancy_force();
}

void FrameMotion::advance(const double t, const double dt, const double contact_force_y) {
  check_time_step("FrameMotion::advance", t, dt);
  if (!std::isfinite(contact_force_y))
    throw InstabilityError("Structure: the vertical contact force on the frame is not finite (" +
                           format_real(contact_force_y) + ") at t = " + format_real(t) + " s");
  if (free_) {
    const double a = (contact_force_y + applied_force_y()) / parameters_.mass_per_length;
    acceleration_ = a;
    const double v_new = velocity_ + a * dt;
    displacement_ += 0.5 * dt * (velocity_ + v_new);
    velocity_ = v_new;
  } else {
    displacement_ = schedule_.displacement(t + dt);
    velocity_ = schedule_.velocity(t + dt);
  }
  time_ = t + dt;
  update_motion();
}

void FrameMotion::save_state(StateArchive& archive, const std::string& prefix) const {
  archive.put(prefix + "frame_time", time_);
  archive.put(prefix + "frame_displacement", displacement_);
  archive.put(prefix + "frame_velocity", velocity_);
  archive.put(prefix + "frame_buoyancy", given_buoyancy_);
  archive.put(prefix + "frame_acceleration", acceleration_);
}

void FrameMotion::load_state(const StateArchive& archive, const std::string& prefix) {
  time_ = archive.real(prefix + "frame_time");
  displacement_ = archive.real(prefix + "frame_displacement");
  velocity_ = archive.real(prefix + "frame_velocity");
  // checkpoints written before the given buoyancy have none (0 until the scene sets it)
  given_buoyancy_ =
      archive.has(prefix + "frame_buoyancy") ? archive.real(prefix + "frame_buoyancy") : 0.0;
  acceleration_ = archive.has(prefix + "frame_acceleration")
                      ? archive.real(prefix + "frame_acceleration")
                      : 0.0;
  update_motion();
}

// ---- Structure --------------------------------------------------------------------------------

Structure::Structure(const FrameMotionParameters& motion, const fem::CaissonWallGeometry& geometry)
    : frame_(motion, geometry) {}

std::string Structure::kind_name() const {
  return choice_name(StructureParameters::kind_options(), kind());
}

void Structure::set_contact_forces(const ContactRecords& contacts) {
  check_contact_records(contacts, surface_, "Structure");
  resultant_ = resultant(contacts.points, contacts.forces, reference_point());
}

void Structure::advance(const double t, const double dt) {
  frame_.advance(t, dt, resultant_.force[1]);
}

void Structure::save_state(StateArchive& archive, const std::string& prefix) const {
  archive.put_text(prefix + "kind", kind_name());
  frame_.save_state(archive, prefix);
  archive.put(prefix + "resultant",
              std::vector<double>{resultant_.force[0], resultant_.force[1], resultant_.moment});
}

void Structure::load_state(const StateArchive& archive, const std::string& prefix) {
  const std::string& saved = archive.text(prefix + "kind");
  if (saved != kind_name())
    throw InputError("Restart: the checkpoint holds a '" + saved +
                     "' structure and this run has Structure/kind = '" + kind_name() + "'.");
  frame_.load_state(archive, prefix);
  const auto& r = archive.array(prefix + "resultant");
  if (r.size() != 3)
    throw InputError("Restart: checkpoint entry '" + prefix + "resultant' has " +
                     std::to_string(r.size()) + " values, expected 3.");
  resultant_.force = {r[0], r[1]};
  resultant_.moment = r[2];
}

std::array<double, 2> Structure::reference_point() const {
  const RigidMotion& m = motion();
  return {m.centre[0] + m.translation[0], m.centre[1] + m.translation[1]};
}

std::vector<std::pair<std::string, double>> Structure::figures() const {
  const Resultant r = contact_resultant();
  const std::array<double, 2> tip = reference_point();
  return {{"tip_position_x", tip[0]},
          {"tip_position_y", tip[1]},
          {"frame_velocity_y", motion().velocity[1]},
          {"contact_force_x", r.force[0]},
          {"contact_force_y", r.force[1]},
          {"contact_moment", r.moment},
          {"applied_force_y", frame().applied_force_y()}};
}

std::vector<OutputMesh> Structure::output_meshes() const {
  return {outline_mesh("caisson", surface_)};
}

void Structure::write_output(const std::string& dir, const long step, const double time) {
  const auto f = figures();
  const std::string path = (std::filesystem::path(dir) / "structure.csv").string();
  if (path != csv_path_ || !csv_.is_open()) {
    std::vector<std::string> columns{"time", "step"};
    for (const auto& [name, value] : f)
      columns.push_back(name);
    csv_ = CsvWriter(path, columns);
    csv_path_ = path;
  }
  std::vector<std::string> cells{format_real(time), std::to_string(step)};
  for (const auto& [name, value] : f)
    cells.push_back(format_real(value));
  csv_.row(cells);
}

// ---- RigidStructure ---------------------------------------------------------------------------

RigidStructure::RigidStructure(const FrameMotionParameters& motion,
                               const fem::CaissonWallGeometry& geometry,
                               const double max_segment_length)
    : Structure(motion, geometry)
    , mapping_(caisson_wall_outline(geometry, max_segment_length),
               PolylineOrientation::structure_on_left) {
  mapping_.update({}, {}, frame_.motion(), surface_);
}

void RigidStructure::advance(const double t, const double dt) {
  Structure::advance(t, dt);
  mapping_.update({}, {}, frame_.motion(), surface_);
}

void RigidStructure::load_state(const StateArchive& archive, const std::string& prefix) {
  Structure::load_state(archive, prefix);
  mapping_.update({}, {}, frame_.motion(), surface_);
}

// ---- factory --------------------------------------------------------------------------------

std::unique_ptr<Structure> make_structure(const StructureParameters& p,
                                          const double particle_spacing) {
  check_positive("make_structure", "particle_spacing", particle_spacing);
  p.check();
  if (p.kind == StructureParameters::Kind::rigid)
    return std::make_unique<RigidStructure>(p.motion, p.geometry,
                                            p.rigid_segment_length > 0 ? p.rigid_segment_length
                                                                       : 0.5 * particle_spacing);
  return std::make_unique<FemStructure>(p.fe, p.elastic, p.geometry, p.motion, particle_spacing);
}

std::unique_ptr<Structure> make_structure(const StructureParameters::Kind kind,
                                          const StructureParameters& p,
                                          const double particle_spacing) {
  StructureParameters q = p;
  q.kind = kind;
  return make_structure(q, particle_spacing);
}

} // namespace caisson::coupling
