// FemStructure (coupling/structure.h): the deal.II caisson wall carried by the frame.  The only
// file of the Structure implementations that includes deal.II headers.
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "common/error.h"
#include "common/files.h"
#include "coupling/interface_load.h"
#include "coupling/structure.h"
#include "fem/elastic_structure.h"
#include "fem/geometry.h"

namespace caisson::coupling {

/// The deal.II state of a FemStructure.  Member order matters: the triangulation outlives the
/// ElasticStructure that refers to it.
struct FemStructure::Impl {
  Impl(const FemStructureParameters& p, const fem::CaissonWallGeometry& g,
       const FrameMotionParameters& m)
      : parameters(p)
      , geometry(g)
      , frame(m, g) {}

  FemStructureParameters parameters;
  fem::CaissonWallGeometry geometry;
  FrameMotion frame;
  dealii::Triangulation<2> triangulation;
  std::unique_ptr<fem::ElasticStructure<2>> elastic;
  std::unique_ptr<ForceMapping> force_mapping;
  std::unique_ptr<DisplacementMapping> displacement_mapping;

  std::vector<double> u;    ///< FE displacement at the polyline vertices, frame-relative [m]
  std::vector<double> rate; ///< (u_k - u_{k-1}) / (t_k - t_{k-1}) of the last solve [m/s]
  double last_solve_time = 0.0;
  long n_calls = 0;
  long n_solves = 0;

  std::vector<double> reference_points; ///< contact points in the reference configuration
  std::vector<double> frame_forces;     ///< contact forces in the structure frame
  std::vector<double> step_tractions;   ///< tractions of the current call's load
  TractionAverage load;                 ///< the loads since the last solve
  std::vector<double> tractions;        ///< the load of the last solve

  std::size_t tip_vertex = 0; ///< polyline vertex at the blade tip (x_outer, 0)
  std::vector<double> section_heights;
  long n_outputs = 0;
  CsvWriter sections_csv;
  std::string sections_path;
  std::vector<double> zero_rate; ///< the surface rate of contact_velocity = frame

  /// The surface the particles see: the deformed wall, moving with the frame's velocity
  /// (contact_velocity = frame) or with the FE nodal velocities added (full).  d.rate stays the
  /// wall's own state (checkpoints, outputs) either way.
  void update_surface(ContactSurface& surface) {
    const bool full = parameters.contact_velocity == "full";
    if (!full)
      zero_rate.assign(rate.size(), 0.0);
    displacement_mapping->update(u, full ? rate : zero_rate, frame.motion(), surface);
    double speed = 0.0;
    if (!full)
      for (std::size_t k = 0; k + 1 < rate.size(); k += 2)
        speed = std::max(speed, std::hypot(rate[k], rate[k + 1]));
    surface.hidden_speed = speed;
  }
};

FemStructure::FemStructure(const FemStructureParameters& parameters,
                           const fem::ElasticParameters& elastic,
                           const fem::CaissonWallGeometry& geometry,
                           const FrameMotionParameters& motion, const double particle_spacing) {
  parameters.check();
  if (!(particle_spacing > 0) || !std::isfinite(particle_spacing))
    throw std::invalid_argument(
        "FemStructure: particle_spacing = " + format_real(particle_spacing) + " must be positive");
  impl_ = std::make_unique<Impl>(parameters, geometry, motion);
  Impl& d = *impl_;
  fem::make_caisson_wall(d.triangulation, geometry);
  d.elastic = std::make_unique<fem::ElasticStructure<2>>(
      d.triangulation, elastic, std::vector<dealii::types::boundary_id>{0, 1, 2, 3});
  d.elastic->add_dirichlet_boundary(4);
  d.elastic->setup_system();
  d.elastic->assemble_system();
  d.elastic->solve(); // the self-weight state: the start of the coupled run
  d.n_solves = 1;
  if (parameters.dynamics == "newmark") {
    const double gamma = parameters.newmark_gamma;
    d.elastic->start_dynamics(0.25 * (gamma + 0.5) * (gamma + 0.5), gamma);
  }
  d.u = d.elastic->interface_displacements();
  d.rate.assign(d.u.size(), 0.0);
  d.last_solve_time = d.frame.time();
  d.tractions.assign(2 * d.elastic->interface_quadrature().size(), 0.0);
  d.load.reset(d.tractions.size());

  ForceMappingParameters mapping;
  mapping.spreading_length = parameters.spreading_factor * particle_spacing;
  d.force_mapping = std::make_unique<ForceMapping>(d.elastic->interface_quadrature(), mapping);
  const InterfacePolyline& polyline = d.elastic->interface_polyline();
  d.displacement_mapping =
      std::make_unique<DisplacementMapping>(polyline, PolylineOrientation::structure_on_left);

  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polyline.n_vertices(); ++i) {
    const double dist =
        std::hypot(polyline.points[2 * i] - geometry.x_outer, polyline.points[2 * i + 1]);
    if (dist < best) {
      best = dist;
      d.tip_vertex = i;
    }
  }
  for (int k = 1; k * parameters.section_spacing < geometry.height * (1 - 1e-9); ++k)
    d.section_heights.push_back(k * parameters.section_spacing);

  d.update_surface(surface_);
}

FemStructure::~FemStructure() = default;

const RigidMotion& FemStructure::motion() const {
  return impl_->frame.motion();
}
const FrameMotion& FemStructure::frame() const {
  return impl_->frame;
}
const fem::ElasticStructure<2>& FemStructure::elastic_structure() const {
  return *impl_->elastic;
}
const ForceMapping& FemStructure::force_mapping() const {
  return *impl_->force_mapping;
}
const DisplacementMapping& FemStructure::displacement_mapping() const {
  return *impl_->displacement_mapping;
}
const std::vector<double>& FemStructure::interface_displacements() const {
  return impl_->u;
}
long FemStructure::n_solves() const {
  return impl_->n_solves;
}
const std::vector<double>& FemStructure::last_tractions() const {
  return impl_->tractions;
}

void FemStructure::set_contact_forces(const std::vector<double>& points,
                                      const std::vector<double>& forces) {
  check_contact_forces(points, forces);
  Impl& d = *impl_;
  resultant_ = resultant(points, forces, reference_point());
  const RigidMotion& m = d.frame.motion();
  const std::size_t n = points.size() / 2;
  d.reference_points.resize(points.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::array<double, 2> p{points[2 * k], points[2 * k + 1]};
    const SurfacePoint sp = closest_point(surface_, p);
    const std::array<double, 2> x = surface_.point(sp.segment, sp.xi);
    const std::array<double, 2> X = d.displacement_mapping->reference_point(sp.segment, sp.xi);
    const std::array<double, 2> offset = m.to_frame({p[0] - x[0], p[1] - x[1]});
    d.reference_points[2 * k] = X[0] + offset[0];
    d.reference_points[2 * k + 1] = X[1] + offset[1];
  }
  d.frame_forces = vectors_to_frame(m, forces);
}

void FemStructure::advance(const double t, const double dt) {
  Impl& d = *impl_;
  d.frame.advance(t, dt, resultant_.force[1]);
  const bool solve_now = d.n_calls % d.parameters.solve_every == 0;
  ++d.n_calls;
  if (d.parameters.average_loads || solve_now) {
    d.force_mapping->map_into(d.reference_points, d.frame_forces, d.step_tractions);
    d.load.add(d.step_tractions);
  }
  if (solve_now) {
    d.load.take_mean(d.tractions);
    d.elastic->set_interface_tractions(d.tractions);
    const double interval = d.frame.time() - d.last_solve_time;
    if (d.elastic->dynamic()) {
      d.elastic->solve_dynamic(interval);
      d.u = d.elastic->interface_displacements();
      d.rate = d.elastic->interface_velocities();
    } else {
      d.elastic->solve();
      relax_displacement(d.u, d.rate, d.elastic->interface_displacements(), interval,
                         d.parameters.relaxation_time);
    }
    ++d.n_solves;
    d.last_solve_time = d.frame.time();
  }
  d.update_surface(surface_);
}

std::vector<std::pair<std::string, double>> FemStructure::figures() const {
  const Impl& d = *impl_;
  auto f = Structure::figures();
  double u_max = 0.0;
  for (std::size_t i = 0; 2 * i < d.u.size(); ++i)
    u_max = std::max(u_max, std::hypot(d.u[2 * i], d.u[2 * i + 1]));
  f.emplace_back("tip_displacement_x", d.u[2 * d.tip_vertex]);
  f.emplace_back("tip_displacement_y", d.u[2 * d.tip_vertex + 1]);
  f.emplace_back("max_displacement", u_max);
  f.emplace_back("max_von_mises", d.elastic->max_von_mises_stress());
  f.emplace_back("fe_solves", static_cast<double>(d.n_solves));
  f.emplace_back("kinetic_energy", d.elastic->kinetic_energy());
  return f;
}

std::vector<std::array<double, 6>> FemStructure::section_table() const {
  std::vector<std::array<double, 6>> rows;
  for (const fem::SectionResultant& s : impl_->elastic->section_resultants(impl_->section_heights))
    rows.push_back({s.height, s.x_min, s.x_max, s.normal_force, s.shear_force, s.bending_moment});
  return rows;
}

void FemStructure::write_output(const std::string& dir, const long step, const double time) {
  Impl& d = *impl_;
  Structure::write_output(dir, step, time);
  if (d.parameters.output_every > 0 && d.n_outputs % d.parameters.output_every == 0)
    d.elastic->output_results(dir, static_cast<unsigned int>(step), time);
  ++d.n_outputs;

  const std::string path = (std::filesystem::path(dir) / "structure_sections.csv").string();
  if (path != d.sections_path || !d.sections_csv.is_open()) {
    d.sections_csv = CsvWriter(path, {"time", "step", "height", "x_min", "x_max", "normal_force",
                                      "shear_force", "bending_moment"});
    d.sections_path = path;
  }
  for (const fem::SectionResultant& s : d.elastic->section_resultants(d.section_heights))
    d.sections_csv.row({format_real(time), std::to_string(step), format_real(s.height),
                        format_real(s.x_min), format_real(s.x_max), format_real(s.normal_force),
                        format_real(s.shear_force), format_real(s.bending_moment)});
}

} // namespace caisson::coupling

namespace caisson::coupling {

void FemStructure::save_state(StateArchive& archive, const std::string& prefix) const {
  const Impl& d = *impl_;
  archive.put_text(prefix + "kind", kind());
  d.frame.save_state(archive, prefix);
  save_resultant(archive, prefix, resultant_);
  archive.put(prefix + "u", d.u);
  archive.put(prefix + "rate", d.rate);
  archive.put(prefix + "last_solve_time", d.last_solve_time);
  archive.put_count(prefix + "n_calls", d.n_calls);
  archive.put_count(prefix + "n_solves", d.n_solves);
  archive.put(prefix + "load_sum", d.load.sum());
  archive.put_count(prefix + "load_count", d.load.count());
  archive.put(prefix + "tractions", d.tractions);
  archive.put(prefix + "solution", d.elastic->solution_values());
  archive.put(prefix + "dynamic_state", d.elastic->dynamic_state_values());
  archive.put_count(prefix + "n_outputs", d.n_outputs);
}

void FemStructure::load_state(const StateArchive& archive, const std::string& prefix) {
  Impl& d = *impl_;
  check_kind(archive, prefix);
  const auto sized = [&](const std::string& name, std::size_t n) -> const std::vector<double>& {
    const auto& v = archive.array(prefix + name);
    if (v.size() != n)
      throw InputError("Restart: checkpoint entry '" + prefix + name + "' has " +
                       std::to_string(v.size()) + " values, this FE caisson " + std::to_string(n) +
                       " (another mesh or Structure/FE parameters?).");
    return v;
  };
  d.frame.load_state(archive, prefix);
  resultant_ = load_resultant(archive, prefix);
  d.u = sized("u", d.u.size());
  d.rate = sized("rate", d.rate.size());
  d.last_solve_time = archive.real(prefix + "last_solve_time");
  d.n_calls = archive.count(prefix + "n_calls");
  d.n_solves = archive.count(prefix + "n_solves");
  d.load.restore(sized("load_sum", d.load.sum().size()),
                 static_cast<int>(archive.count(prefix + "load_count")));
  d.tractions = sized("tractions", d.tractions.size());
  d.elastic->set_interface_tractions(d.tractions);
  d.elastic->set_solution_values(archive.array(prefix + "solution"));
  d.elastic->set_dynamic_state_values(archive.array(prefix + "dynamic_state"));
  d.n_outputs = archive.count(prefix + "n_outputs");
  d.update_surface(surface_);
}

} // namespace caisson::coupling
