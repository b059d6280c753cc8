// PlateStructure (coupling/plate_structure.h): the clamped elastic plate of the elastic_plate
// scene, an FE wall core (coupling/fe_wall.h) in a fixed frame.  Includes the deal.II headers
// that the header keeps out.
#include "coupling/plate_structure.h"

#include <deal.II/base/point.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/error.h"
#include "coupling/fe_wall.h"
#include "fem/elastic_structure.h"

namespace caisson::coupling {

namespace {

/// The top-face boundary id of subdivided_hyper_rectangle(..., colorize = true): y = max.
constexpr dealii::types::boundary_id top_id = 3;

} // namespace

// ---- parameters -------------------------------------------------------------------------------

fem::ElasticParameters PlateParameters::default_elastic() {
  fem::ElasticParameters e;
  e.youngs_modulus = 2e9;
  e.poisson_ratio = 0.3;
  e.density = 0.0;
  e.fe_degree = 2;
  e.plane = fem::PlaneAssumption::strain;
  e.solver = fem::LinearSolver::direct;
  return e;
}

void PlateParameters::declare(ParameterVisitor& v) {
  v.real("span", span, "m", Range::positive(),
         "distance L between the clamped ends (the inner width of the tank)");
  v.real("thickness", thickness, "m", Range::positive(),
         "plate thickness t; the top face (the tank bottom) is at y = 0, the bottom at y = -t");
  v.integer("cells_along", cells_along, Range::closed(1, 10000),
            "cells along the span (before Plate/refinements)");
  v.integer("cells_across", cells_across, Range::closed(1, 1000),
            "cells through the thickness (before Plate/refinements)");
  elastic.declare(v);
  v.integer("solve_every", solve_every, Range::at_least(1),
            "FE solve at every m-th coupling step (the first included); between solves the "
            "displacement is held");
  v.flag("average_loads", average_loads,
         "with solve_every > 1: the FE load is the mean of the contact loads of the steps since "
         "the last solve (true) or the load of the solve step alone (false)");
  v.real("spreading_factor", spreading_factor, "-", Range::positive(),
         "spreading length h of the contact forces along the top face, in particle spacings "
         "(the support radius is 2h)");
  v.real("relaxation_time", relaxation_time, "s", Range::non_negative(),
         "tau of the relaxation of the plate towards its static solution, tau du/dt = "
         "u_static - u (a dashpot k tau beside the stiffness; the settled state is the static "
         "one); 0: the static solution at every solve, stable only for a stiff plate");
}

void PlateParameters::check(const std::string& section) const {
  check_ranges(*this, section);
  elastic.check(section);
  if (elastic.gravity.size() != 2)
    throw InputError("Parameter '" + with_section(section, "gravity") + "' = '" +
                     format_reals(elastic.gravity) +
                     "' must be a list of 2 comma-separated values [m/s^2] (the plate is 2D).");
}

double plate_bending_stiffness(const PlateParameters& p) {
  const double E = p.elastic.youngs_modulus, nu = p.elastic.poisson_ratio;
  const double E_eff = p.elastic.plane_stress() ? E : E / (1.0 - nu * nu);
  return E_eff * p.thickness * p.thickness * p.thickness / 12.0;
}

double clamped_plate_deflection(const PlateParameters& p, const double q, const bool shear) {
  const double L = p.span, t = p.thickness;
  const double bending = q * L * L * L * L / (384.0 * plate_bending_stiffness(p));
  if (!shear)
    return bending;
  const double G = p.elastic.youngs_modulus / (2.0 * (1.0 + p.elastic.poisson_ratio));
  const double kappa = 5.0 / 6.0;
  return bending + q * L * L / (8.0 * kappa * G * t);
}

// ---- PlateStructure -----------------------------------------------------------------------------

/// The deal.II state.  Member order matters: the triangulation outlives the ElasticStructure,
/// and that the wall.
struct PlateStructure::Impl {
  explicit Impl(const PlateParameters& p)
      : parameters(p) {}

  PlateParameters parameters;
  dealii::Triangulation<2> triangulation;
  std::unique_ptr<fem::ElasticStructure<2>> elastic;
  std::unique_ptr<FeWall> wall; ///< on the closed plate outline, in the fixed frame

  std::size_t n_top = 0;      ///< top-face vertices (the first n_top of the outline)
  std::size_t mid_a = 0;      ///< top vertices bracketing x = L/2 ...
  std::size_t mid_b = 0;      ///<
  double mid_weight = 0;      ///< ... and the weight of mid_b in the interpolation
  std::vector<double> u_unit; ///< top-face displacement per unit pressure [m/Pa]
  std::vector<double> u_self; ///< top-face displacement under the self-weight [m]

  /// The top-face displacement (all of u's top entries) of the FE solution.
  std::vector<double> top_displacements() const { return elastic->interface_displacements(); }

  /// Interpolated vertical component at x = L/2 of a top-face vertex array.
  double at_mid(const std::vector<double>& v) const {
    return (1.0 - mid_weight) * v[2 * mid_a + 1] + mid_weight * v[2 * mid_b + 1];
  }
};

PlateStructure::PlateStructure(const PlateParameters& parameters, const double particle_spacing,
                               const double ledge_width) {
  parameters.check();
  check_positive("PlateStructure", "particle_spacing", particle_spacing);
  if (!(ledge_width >= 0) || !std::isfinite(ledge_width))
    throw std::invalid_argument("PlateStructure: ledge_width = " + format_real(ledge_width) +
                                " must be finite and >= 0");
  impl_ = std::make_unique<Impl>(parameters);
  Impl& d = *impl_;
  const double L = parameters.span, t = parameters.thickness;

  // Boundary ids (colorize): 0 x = 0, 1 x = L, 2 y = -t, 3 y = 0.
  dealii::GridGenerator::subdivided_hyper_rectangle(
      d.triangulation,
      {static_cast<unsigned int>(parameters.cells_along),
       static_cast<unsigned int>(parameters.cells_across)},
      dealii::Point<2>(0.0, -t), dealii::Point<2>(L, 0.0), true);
  d.elastic = std::make_unique<fem::ElasticStructure<2>>(
      d.triangulation, parameters.elastic, std::vector<dealii::types::boundary_id>{top_id});
  d.elastic->add_dirichlet_boundary(0);
  d.elastic->add_dirichlet_boundary(1);
  d.elastic->setup_system();
  d.elastic->assemble_system();

  // The unit-pressure solution (the FE reference, by linearity), then the self-weight state.
  const std::size_t n_q = d.elastic->interface_quadrature().size();
  std::vector<double> unit(2 * n_q, 0.0);
  for (std::size_t q = 0; q < n_q; ++q)
    unit[2 * q + 1] = -1.0;
  d.elastic->set_interface_tractions(unit);
  d.elastic->solve();
  const std::vector<double> u_with_unit = d.top_displacements();
  d.elastic->set_interface_tractions(std::vector<double>(2 * n_q, 0.0));
  d.elastic->solve();
  d.u_self = d.top_displacements();
  d.u_unit.resize(u_with_unit.size());
  for (std::size_t i = 0; i < u_with_unit.size(); ++i)
    d.u_unit[i] = u_with_unit[i] - d.u_self[i];

  // The top face, walked from (L, 0) to (0, 0) (the plate on the left), closed by the bottom
  // corners on the clamped ends.
  const InterfacePolyline& top = d.elastic->interface_polyline();
  d.n_top = top.n_vertices();
  const double tol = 1e-9 * L;
  if (top.closed || d.n_top < 2 || std::abs(top.points[0] - L) > tol ||
      std::abs(top.points[2 * d.n_top - 2]) > tol)
    throw std::logic_error("PlateStructure: the FE top face does not run from (L, 0) to (0, 0)");
  InterfacePolyline outline = top;
  outline.closed = true;
  if (ledge_width > 0) {
    const double e = ledge_width;
    constexpr int ledge_id = 4;
    outline.points.insert(outline.points.end(), {-e, 0.0, -e, -t, L + e, -t, L + e, 0.0});
    outline.segment_boundary_id.insert(outline.segment_boundary_id.end(),
                                       {ledge_id, 0, 2, 1, ledge_id});
  } else {
    outline.points.insert(outline.points.end(), {0.0, -t, L, -t});
    outline.segment_boundary_id.insert(outline.segment_boundary_id.end(), {0, 2, 1});
  }

  // The vertices bracketing the mid-span (x decreases along the top face).
  for (std::size_t i = 0; i + 1 < d.n_top; ++i) {
    const double xa = top.points[2 * i], xb = top.points[2 * i + 2];
    if (xa >= 0.5 * L && xb <= 0.5 * L) {
      d.mid_a = i;
      d.mid_b = i + 1;
      d.mid_weight = xa > xb ? (xa - 0.5 * L) / (xa - xb) : 0.0;
      break;
    }
  }

  FeWallPolicy policy;
  policy.solve_every = parameters.solve_every;
  policy.average_loads = parameters.average_loads;
  policy.relaxation_time = parameters.relaxation_time;
  d.wall = std::make_unique<FeWall>(*d.elastic, outline, policy,
                                    parameters.spreading_factor * particle_spacing, 0.0, 0);
  d.wall->update_surface(RigidMotion{}, true, surface_);
}

PlateStructure::~PlateStructure() = default;

void PlateStructure::set_contact_forces(const ContactRecords& contacts) {
  check_contact_records(contacts, surface_, "Plate");
  resultant_ = resultant(contacts.points, contacts.forces, {0.5 * impl_->parameters.span, 0.0});
  impl_->wall->set_contact_load(contacts, surface_, RigidMotion{});
}

void PlateStructure::advance(const double t, const double dt) {
  check_time_step("PlateStructure::advance", t, dt);
  impl_->wall->advance(t + dt);
  impl_->wall->update_surface(RigidMotion{}, true, surface_);
}

void PlateStructure::preload(const double q) {
  if (!std::isfinite(q))
    throw std::invalid_argument("PlateStructure::preload: q = " + format_real(q) +
                                " must be finite");
  Impl& d = *impl_;
  std::vector<double> u(d.u_self.size());
  for (std::size_t i = 0; i < d.u_self.size(); ++i)
    u[i] = d.u_self[i] + q * d.u_unit[i];
  std::vector<double> tractions(d.wall->tractions().size());
  for (std::size_t k = 0; 2 * k < tractions.size(); ++k) {
    tractions[2 * k] = 0.0;
    tractions[2 * k + 1] = -q;
  }
  d.wall->preload(u, tractions);
  d.wall->update_surface(RigidMotion{}, true, surface_);
}

double PlateStructure::deflection_at(const double x) const {
  const Impl& d = *impl_;
  const InterfacePolyline& top = d.wall->outline().reference();
  const std::vector<double>& u = d.wall->displacements();
  // x decreases along the top face.
  for (std::size_t i = 0; i + 1 < d.n_top; ++i) {
    const double xa = top.points[2 * i], xb = top.points[2 * i + 2];
    if (x <= xa && x >= xb) {
      const double s = xa > xb ? (xa - x) / (xa - xb) : 0.0;
      return -((1.0 - s) * u[2 * i + 1] + s * u[2 * i + 3]);
    }
  }
  return 0.0;
}

Resultant PlateStructure::traction_resultant() const {
  return coupling::traction_resultant(impl_->elastic->interface_quadrature(),
                                      impl_->wall->tractions(),
                                      {0.5 * impl_->parameters.span, 0.0});
}

const std::vector<double>& PlateStructure::last_tractions() const {
  return impl_->wall->tractions();
}

const InterfaceQuadrature& PlateStructure::interface_quadrature() const {
  return impl_->elastic->interface_quadrature();
}

const ForceMapping& PlateStructure::force_mapping() const {
  return impl_->wall->force_mapping();
}

double PlateStructure::mid_deflection() const {
  return -impl_->at_mid(impl_->wall->displacements());
}

double PlateStructure::uniform_load_deflection(const double q) const {
  return -(impl_->at_mid(impl_->u_self) + q * impl_->at_mid(impl_->u_unit));
}

double PlateStructure::self_weight_deflection() const {
  return -impl_->at_mid(impl_->u_self);
}

std::vector<double> PlateStructure::top_face_x() const {
  std::vector<double> x(impl_->n_top);
  const InterfacePolyline& top = impl_->wall->outline().reference();
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = top.points[2 * i];
  return x;
}

std::vector<double> PlateStructure::top_face_deflection() const {
  std::vector<double> w(impl_->n_top);
  const std::vector<double>& u = impl_->wall->displacements();
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] = -u[2 * i + 1];
  return w;
}

std::vector<double> PlateStructure::uniform_load_profile(const double q) const {
  std::vector<double> w(impl_->n_top);
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] = -(impl_->u_self[2 * i + 1] + q * impl_->u_unit[2 * i + 1]);
  return w;
}

long PlateStructure::n_solves() const {
  return impl_->wall->n_solves();
}

double PlateStructure::solve_seconds() const {
  return impl_->wall->solve_seconds();
}

unsigned long long PlateStructure::n_dofs() const {
  return impl_->elastic->n_dofs();
}

const fem::ElasticStructure<2>& PlateStructure::elastic_structure() const {
  return *impl_->elastic;
}

const PlateParameters& PlateStructure::parameters() const {
  return impl_->parameters;
}

} // namespace caisson::coupling
