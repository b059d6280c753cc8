// FemStructure (coupling/structure.h): the deal.II caisson wall carried by the frame, an FE wall
// core (coupling/fe_wall.h) in the moving frame.  Includes the deal.II headers that
// coupling/structure.h keeps out.
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "common/error.h"
#include "common/files.h"
#include "coupling/fe_wall.h"
#include "coupling/structure.h"
#include "fem/elastic_structure.h"
#include "fem/geometry.h"

namespace caisson::coupling {

/// The deal.II state of a FemStructure.  Member order matters: the triangulation outlives the
/// ElasticStructure that refers to it, and that the wall.
struct FemStructure::Impl {
  Impl(const FemStructureParameters& p, const fem::CaissonWallGeometry& g)
      : parameters(p)
      , geometry(g) {}

  FemStructureParameters parameters;
  fem::CaissonWallGeometry geometry;
  dealii::Triangulation<2> triangulation;
  std::unique_ptr<fem::ElasticStructure<2>> elastic;
  std::unique_ptr<FeWall> wall;

  std::size_t tip_vertex = 0; ///< polyline vertex at the blade tip (x_outer, 0)
  double gravity = 0;         ///< g of the wall's self-weight, -Structure/gravity[1] [m/s^2]
  std::vector<double> section_heights;
  long n_outputs = 0;
  CsvWriter sections_csv;
  std::string sections_path;

  /// The largest nodal displacement relative to the frame [m].
  double max_displacement() const {
    const std::vector<double>& u = wall->displacements();
    double u_max = 0.0;
    for (std::size_t i = 0; 2 * i < u.size(); ++i)
      u_max = std::max(u_max, std::hypot(u[2 * i], u[2 * i + 1]));
    return u_max;
  }

  /// The surface the particles see: the deformed wall moving with the frame's velocity
  /// (contact_velocity = frame) or with the FE nodal velocities added (full).
  void update_surface(const RigidMotion& frame, ContactSurface& surface) {
    wall->update_surface(
        frame, parameters.contact_velocity == FemStructureParameters::ContactVelocity::full,
        surface);
  }
};

FemStructure::FemStructure(const FemStructureParameters& parameters,
                           const fem::ElasticParameters& elastic,
                           const fem::CaissonWallGeometry& geometry,
                           const FrameMotionParameters& motion, const double particle_spacing)
    : Structure(motion, geometry) {
  parameters.check();
  check_positive("FemStructure", "particle_spacing", particle_spacing);
  impl_ = std::make_unique<Impl>(parameters, geometry);
  Impl& d = *impl_;
  d.gravity = elastic.gravity.size() > 1 ? -elastic.gravity[1] : 0.0;
  fem::make_caisson_wall(d.triangulation, geometry);
  d.elastic = std::make_unique<fem::ElasticStructure<2>>(
      d.triangulation, elastic, std::vector<dealii::types::boundary_id>{0, 1, 2, 3});
  d.elastic->add_dirichlet_boundary(4);
  d.elastic->setup_system();
  d.elastic->assemble_system();
  d.elastic->solve(); // the self-weight state: the start of the coupled run
  if (parameters.dynamics == FemStructureParameters::Dynamics::newmark) {
    const double gamma = parameters.newmark_gamma;
    d.elastic->start_dynamics(0.25 * (gamma + 0.5) * (gamma + 0.5), gamma);
  }
  const InterfacePolyline& polyline = d.elastic->interface_polyline();
  FeWallPolicy policy;
  policy.solve_every = parameters.solve_every;
  policy.average_loads = parameters.average_loads;
  policy.relaxation_time = parameters.relaxation_time;
  d.wall =
      std::make_unique<FeWall>(*d.elastic, polyline, policy,
                               parameters.spreading_factor * particle_spacing, frame_.time(), 1);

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

  d.update_surface(frame_.motion(), surface_);
}

FemStructure::~FemStructure() = default;

const fem::ElasticStructure<2>& FemStructure::elastic_structure() const {
  return *impl_->elastic;
}
const ForceMapping& FemStructure::force_mapping() const {
  return impl_->wall->force_mapping();
}
const DisplacementMapping& FemStructure::displacement_mapping() const {
  return impl_->wall->outline();
}
const std::vector<double>& FemStructure::interface_displacements() const {
  return impl_->wall->displacements();
}
long FemStructure::n_solves() const {
  return impl_->wall->n_solves();
}
const std::vector<double>& FemStructure::last_tractions() const {
  return impl_->wall->tractions();
}

void FemStructure::set_contact_forces(const ContactRecords& contacts) {
  Structure::set_contact_forces(contacts);
  impl_->wall->set_contact_load(contacts, surface_, frame_.motion());
}

void FemStructure::advance(const double t, const double dt) {
  Structure::advance(t, dt);
  // a free frame accelerates: the wall's body force in it is rho (g + a_y) (see the class)
  if (frame_.parameters().mode == FrameMotionParameters::Mode::free && impl_->gravity != 0)
    impl_->elastic->set_body_force_scale((impl_->gravity + frame_.acceleration()) / impl_->gravity);
  impl_->wall->advance(frame_.time());
  const double u_max = impl_->max_displacement();
  const double limit = impl_->parameters.max_displacement_ratio * impl_->geometry.height;
  if (!(u_max <= limit))
    throw InstabilityError(
        "Unstable: the FE wall's largest displacement relative to the frame is " +
        format_real(u_max) + " m, more than Structure/FE/max_displacement_ratio = " +
        format_real(impl_->parameters.max_displacement_ratio) + " of its height (" +
        format_real(limit) +
        " m): outside the linear, small-displacement FE model (a wall "
        "this soft, Structure/youngs_modulus, needs a large-deformation model)");
  impl_->update_surface(frame_.motion(), surface_);
}

std::vector<std::pair<std::string, double>> FemStructure::figures() const {
  const Impl& d = *impl_;
  auto f = Structure::figures();
  const std::vector<double>& u = d.wall->displacements();
  const double u_max = d.max_displacement();
  f.emplace_back("tip_displacement_x", u[2 * d.tip_vertex]);
  f.emplace_back("tip_displacement_y", u[2 * d.tip_vertex + 1]);
  f.emplace_back("max_displacement", u_max);
  f.emplace_back("max_von_mises", d.elastic->max_von_mises_stress());
  f.emplace_back("fe_solves", static_cast<double>(d.wall->n_solves()));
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

namespace {

/// The frame's translation as a deal.II offset (the frame does not rotate).
dealii::Tensor<1, 2> frame_offset(const RigidMotion& motion) {
  if (motion.rotation != 0.0)
    throw std::logic_error("FemStructure: the output assumes a frame without rotation");
  dealii::Tensor<1, 2> offset;
  offset[0] = motion.translation[0];
  offset[1] = motion.translation[1];
  return offset;
}

} // namespace

std::vector<OutputMesh> FemStructure::output_meshes() const {
  std::vector<OutputMesh> meshes = Structure::output_meshes();
  meshes.push_back(impl_->elastic->output_mesh("caisson_fe", frame_offset(frame_.motion())));
  return meshes;
}

void FemStructure::write_fields(const std::string& dir, const long step, const double time) {
  Impl& d = *impl_;
  if (d.parameters.output_every > 0 && d.n_outputs % d.parameters.output_every == 0)
    d.elastic->output_results(dir, static_cast<unsigned int>(step), time,
                              frame_offset(frame_.motion()));
  ++d.n_outputs;
}

void FemStructure::save_state(StateArchive& archive, const std::string& prefix) const {
  Structure::save_state(archive, prefix);
  impl_->wall->save_state(archive, prefix);
  archive.put_count(prefix + "n_outputs", impl_->n_outputs);
  std::vector<std::pair<std::string, double>> records;
  for (const auto& [time, file] : impl_->elastic->pvd_records())
    records.emplace_back(file, time);
  archive.put_named(prefix + "vtu_records", records);
}

void FemStructure::load_state(const StateArchive& archive, const std::string& prefix) {
  Impl& d = *impl_;
  Structure::load_state(archive, prefix);
  d.wall->load_state(archive, prefix);
  d.n_outputs = archive.count(prefix + "n_outputs");
  // the VTUs written before the checkpoint stay in structure.pvd (checkpoints written before
  // the VTU series have none)
  std::vector<std::pair<double, std::string>> records;
  if (archive.has(prefix + "vtu_records.values"))
    for (const auto& [file, time] : archive.named(prefix + "vtu_records"))
      records.emplace_back(time, file);
  d.elastic->set_pvd_records(std::move(records));
  d.update_surface(frame_.motion(), surface_);
}

} // namespace caisson::coupling
