#include "fem/parameters.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fem/cantilever.h"

namespace caisson::fem {

namespace {

constexpr double pi = 3.14159265358979323846;

} // namespace

// ---- ElasticParameters ------------------------------------------------------------------------

void ElasticParameters::declare(ParameterVisitor& v) {
  v.real("youngs_modulus", youngs_modulus, "Pa", Range::positive(),
         "Young's modulus E of the structure");
  v.real("poisson_ratio", poisson_ratio, "-", Range::open(-1.0, 0.5),
         "Poisson's ratio nu of the structure");
  v.real("density", density, "kg/m^3", Range::non_negative(),
         "mass density rho of the structure; the self-weight is rho g (0: weightless)");
  v.reals("gravity", gravity, "m/s^2", Range::any(),
          "gravitational acceleration g in the structure's frame, one component per dimension");
  v.integer("fe_degree", fe_degree, Range::closed(1, 4),
            "polynomial degree p of the Q_p Lagrange elements (2: quadratic)");
  v.integer("refinements", refinements, Range::closed(0, 10),
            "global refinements of the mesh before the solve (each halves the cell size)");
  v.choice("plane", plane,
           {{"strain", PlaneAssumption::strain}, {"stress", PlaneAssumption::stress}},
           "2D assumption: plane strain (a long wall; the caisson) or plane stress (a thin "
           "plate loaded in its plane; the cantilever reference)");
  v.choice("solver", solver, {{"direct", LinearSolver::direct}, {"cg_amg", LinearSolver::cg_amg}},
           "linear solver: direct (Amesos KLU, factorised once and reused) or cg_amg (CG with "
           "an ML algebraic multigrid preconditioner built once)");
  v.real("solver_tolerance", solver_tolerance, "-", Range::open(0.0, 1.0),
         "relative residual at which cg_amg stops");
  v.real("hoop_radius", hoop_radius, "m", Range::non_negative(),
         "mean radius R of a circular shaft whose section the 2D model is: its hoop (ring) "
         "stiffness E / R^2 per unit volume resists the x (radial) displacement (thin-shell "
         "ring; the symmetry plane x = 0 is the shaft's axis); 0: none, a plane-strain strip");
}

void ElasticParameters::check(const std::string& section) const {
  check_ranges(*this, section);
  if (gravity.size() != 2 && gravity.size() != 3)
    throw InputError("Parameter '" + with_section(section, "gravity") + "' = '" +
                     format_reals(gravity) + "' must be a list of 2 or 3 comma-separated values " +
                     "[m/s^2].");
}

// ---- CaissonWallGeometry ----------------------------------------------------------------------

void CaissonWallGeometry::declare(ParameterVisitor& v) {
  v.real("thickness", thickness, "m", Range::positive(),
         "wall thickness D (seed paper Table 1: 3.6 m)");
  v.real("height", height, "m", Range::positive(),
         "wall height H_c from the tip to the top (not given by the seed paper)");
  v.real("blade_angle", blade_angle, "deg", Range::open(0.0, 90.0),
         "angle between the blade bevel and the horizontal (seed paper: 45 deg)");
  v.real("tip_width", tip_width, "m", Range::non_negative(),
         "flat width of the cutting-edge tip at the outer face, at most the thickness "
         "(0: a sharp edge)");
  v.real("x_outer", x_outer, "m", Range::positive(),
         "x of the outer face from the symmetry plane, at least the thickness (seed paper: "
         "half of L = 86.4 m)");
  v.real("cell_size", cell_size, "m", Range::positive(),
         "target edge length of the cells, at most the thickness");
}

double CaissonWallGeometry::bevel_height() const {
  // tan(45 deg) evaluates to 1 - 1.1e-16; snap such round-off to the integer so that the
  // seed paper's 45-degree bevel is exactly as high as the wall is thick.
  double slope = std::tan(blade_angle * pi / 180.0);
  if (std::abs(slope - std::round(slope)) < 1e-12 * std::max(1.0, slope))
    slope = std::round(slope);
  return (thickness - tip_width) * slope;
}

void CaissonWallGeometry::check(const std::string& section) const {
  check_ranges(*this, section);
  if (tip_width > thickness)
    throw_out_of_range(with_section(section, "tip_width"), tip_width, Range::closed(0.0, thickness),
                       "m", "must not exceed " + with_section(section, "thickness"));
  if (cell_size > thickness)
    throw_out_of_range(with_section(section, "cell_size"), cell_size,
                       Range::open_closed(0.0, thickness), "m",
                       "must not exceed " + with_section(section, "thickness"));
  if (x_outer < thickness)
    throw_out_of_range(with_section(section, "x_outer"), x_outer, Range::at_least(thickness), "m",
                       "the inner face must not cross the symmetry plane x = 0");
  if (bevel_height() >= height)
    throw_out_of_range(with_section(section, "height"), height,
                       Range::open(bevel_height(), Range::inf()), "m",
                       "the wall must be higher than its bevel, (thickness - tip_width) "
                       "tan(blade_angle)");
}

// ---- CantileverParameters ---------------------------------------------------------------------

void CantileverParameters::declare(ParameterVisitor& v) {
  v.real("length", length, "m", Range::positive(), "length L of the cantilever");
  v.real("depth", depth, "m", Range::positive(), "depth D of the cantilever");
  v.real("youngs_modulus", youngs_modulus, "Pa", Range::positive(), "Young's modulus E");
  v.real("poisson_ratio", poisson_ratio, "-", Range::open(-1.0, 0.5), "Poisson's ratio nu");
  v.real("load", load, "N/m", Range::any(),
         "resultant P of the parabolic end shear (per unit thickness; positive upwards)");
  v.integer("n_x", n_x, Range::closed(1, 10000), "cells along the beam");
  v.integer("n_y", n_y, Range::closed(2, 10000),
            "cells across the depth (even, so that the tip point y = 0 is a node)");
  v.integer("fe_degree", fe_degree, Range::closed(1, 4), "degree p of the Q_p elements");
  v.integer("refinements", refinements, Range::closed(0, 10),
            "global refinements of the n_x by n_y mesh");
  v.choice("plane", plane,
           {{"stress", PlaneAssumption::stress}, {"strain", PlaneAssumption::strain}},
           "2D assumption (the reference is plane stress)");
  v.choice("clamp", clamp, clamp_options(),
           "support at x = 0: exact (the exact solution's displacements, the reference's own "
           "support) or full (u = 0, built in)");
  v.choice("solver", solver, {{"direct", LinearSolver::direct}, {"cg_amg", LinearSolver::cg_amg}},
           "linear solver");
  v.text("output_directory", output_directory,
         "folder for the VTU + PVD output of the solution (empty: no output)");
}

void CantileverParameters::check(const std::string& section) const {
  check_ranges(*this, section);
  if (n_y % 2 != 0)
    throw InputError("Parameter '" + with_section(section, "n_y") + "' = " + std::to_string(n_y) +
                     " must be even (the tip deflection is read at the node y = 0).");
}

const std::vector<std::pair<std::string, CantileverClamp>>& CantileverParameters::clamp_options() {
  static const std::vector<std::pair<std::string, CantileverClamp>> options{
      {"exact", CantileverClamp::exact}, {"full", CantileverClamp::full}};
  return options;
}

double cantilever_reference_deflection(const CantileverParameters& p) {
  double E = p.youngs_modulus, nu = p.poisson_ratio;
  if (p.plane == PlaneAssumption::strain) {
    E = E / (1.0 - nu * nu);
    nu = nu / (1.0 - nu);
  }
  const double I = p.depth * p.depth * p.depth / 12.0;
  const double L = p.length, D = p.depth, P = p.load;
  return P * L * L * L / (3.0 * E * I) + (4.0 + 5.0 * nu) * P * D * D * L / (24.0 * E * I);
}

} // namespace caisson::fem
