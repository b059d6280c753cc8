#pragma once
/// @file
/// Parameters of the finite-element structure (fem/): the material and discretisation of the
/// elastic structure and the caisson wall section (the cantilever check's are in
/// fem/cantilever.h).
///
/// Each struct follows the parameter contract of common/parameters.h: `declare()` lists every
/// entry once (unit, range, doc) and the caller enters the section; `check()` re-checks a struct
/// that was filled in code against the same ranges, plus the rules that tie entries together,
/// and throws InputError naming the key as "<section>/<key>".  This header does not include
/// deal.II.

#include <string>
#include <vector>

#include "common/parameters.h"

namespace caisson::fem {

/// The 2D assumption of the elastic law (entry `plane`: "strain" or "stress").
enum class PlaneAssumption { strain, stress };

/// The linear solver of the FE system (entry `solver`): "direct" (Amesos KLU, factorised once)
/// or "cg_amg" (CG with an ML algebraic multigrid preconditioner built once).
enum class LinearSolver { direct, cg_amg };

/// Material, discretisation and solver of the linear-elastic structure (section "Structure").
struct ElasticParameters {
  double youngs_modulus = 30e9;          ///< E [Pa], (0, inf); default: C30 concrete.
  double poisson_ratio = 0.2;            ///< nu [-], (-1, 0.5).
  double density = 2500.0;               ///< rho [kg/m^3], [0, inf); self-weight rho g.
  std::vector<double> gravity{0, -9.81}; ///< g [m/s^2], dim components (structure's frame).
  int fe_degree = 2;                     ///< polynomial degree of the Q_p elements, [1, 4].
  int refinements = 0;                   ///< global refinements of the given mesh, [0, 10].
  PlaneAssumption plane = PlaneAssumption::strain; ///< 2D assumption: "strain" or "stress".
  LinearSolver solver = LinearSolver::direct;      ///< "direct" or "cg_amg".
  double solver_tolerance = 1e-12;                 ///< relative residual of "cg_amg", (0, 1).
  /// Mean radius R [m] of a circular shaft whose section the 2D model is, [0, inf); 0: none (a
  /// plane-strain strip).  With R > 0 the hoop (ring) action of the shaft resists the radial
  /// displacement, taken as the x component (the half model's symmetry plane x = 0 is the
  /// shaft's axis): an elastic foundation of E / R^2 per unit volume, i.e. E t / R^2 per unit
  /// wall area, the thin-shell ring stiffness (the Poisson coupling of the hoop strain into the
  /// section is neglected).  With the plane-strain bending stiffness this is the classical
  /// axisymmetric cylindrical-shell equation D w_(4) + (E t / R^2) w = p.
  double hoop_radius = 0.0;

  /// Declares (or reads, depending on the visitor) every entry; the caller enters the section.
  void declare(ParameterVisitor& v);
  /// Re-checks every range and that gravity has 2 or 3 components; throws InputError naming
  /// the key as "<section>/<key>".
  void check(const std::string& section = "Structure") const;
  /// Whether the 2D model is plane stress (otherwise plane strain).
  bool plane_stress() const { return plane == PlaneAssumption::stress; }
};

/// The half-model wall section of the open caisson, in the structure's own frame (section
/// "Structure/Geometry").
///
/// ```
///   y = height  +--------+            boundary ids:
///               |        |              0  outer face   x = x_outer, 0 <= y <= height
///     inner (1) |        | outer (0)    1  inner face   x = x_outer - thickness,
///               |        |                              bevel_height <= y <= height
///  bevel_height +        |              2  blade bevel  from the inner face down to the tip
///                 \      |              3  tip flat     y = 0, width tip_width (if > 0)
///          bevel (2)\    |              4  top          y = height (held by the sinking frame)
///                     \  |
///   y = 0              +-+  tip (3)   symmetry plane of the half model at x = 0 (to the left)
///           x_outer - tip_width   x_outer
/// ```
/// bevel_height = (thickness - tip_width) tan(blade_angle).  The coupling boundary (soil and
/// water contact) is ids 0, 1, 2, 3.  The seed paper (Table 1) gives thickness D = 3.6 m, the
/// blade angle 45 degrees and the full width 86.4 m (x_outer = 43.2 m); it does not give the
/// height of the wall, so `height` is a free parameter (default 40 m, enough for the 36 m
/// sinking depth).  The paper also shows no tip flat: tip_width = 0 is a sharp edge.
struct CaissonWallGeometry {
  double thickness = 3.6;  ///< wall thickness D [m], (0, inf).
  double height = 40.0;    ///< wall height H_c [m], (0, inf); not given by the paper.
  double blade_angle = 45; ///< angle between the bevel and the horizontal [deg], (0, 90).
  double tip_width = 0.0;  ///< flat width of the tip [m], [0, thickness]; 0 = sharp edge.
  double x_outer = 43.2;   ///< x of the outer face [m], at least thickness (half model).
  double cell_size = 0.6;  ///< target edge length of the cells [m], (0, thickness].

  /// Declares (or reads) every entry; the caller enters the section.
  void declare(ParameterVisitor& v);
  /// Re-checks the ranges and the rules tip_width <= thickness, cell_size <= thickness,
  /// x_outer >= thickness, bevel_height < height; throws InputError naming "<section>/<key>".
  void check(const std::string& section = "Structure/Geometry") const;

  /// x of the inner face [m].
  double x_inner() const { return x_outer - thickness; }
  /// Height of the bevel above the tip [m]: (thickness - tip_width) tan(blade_angle).
  double bevel_height() const;
};

} // namespace caisson::fem
