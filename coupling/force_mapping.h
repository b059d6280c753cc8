#pragma once
/// @file
/// Conservative mapping of particle contact forces onto the tractions at the quadrature points of
/// the structure's coupling boundary (preCICE's "conservative" direction), and the rigid-body
/// reduction of the same forces to a resultant force and moment.
///
/// ## Contract (dim = 2; flat arrays in the x0, y0, x1, y1, ... layout)
///
/// In:  an InterfaceQuadrature (common/interface_data.h): points x_q, outward unit normals n_q,
///      weights JxW_q > 0, face indices (at least 2 points per face: the points of a quadrature
///      rule on that face, e.g. deal.II's QGauss(n) mapped to the face); the contact points p_k
///      of n point forces and the forces F_k [N per unit thickness], dim per point, in the frame
///      of x_q (the structure's reference configuration).
/// Out: tractions t_q at every quadrature point [Pa], dim per point, such that
///        sum_q t_q JxW_q                 = sum_k F_k                    (force),
///        sum_q (x_q - o) x t_q JxW_q     = sum_k (p_k - o) x F_k        (moment about any o),
///      both exact to round-off, for contact points on the boundary *and* off it, at corners,
///      on faces of any length.
///
/// ## Method
///
/// 1. Continuous boundary.  Each face f is the curve y_f(xi) = sum_q l_q(xi) x_q, xi in [-1, 1],
///    through its own quadrature points (l_q: the Lagrange polynomials on the points' local
///    coordinates; a straight face is reproduced exactly).
/// 2. Kernel on the boundary.  A force at p is spread over the boundary within R = 2h of p
///    (h = spreading length) with the Wendland C2 shape phi = (1 - s)^3 (1 + 3 s), s = |y - p|/R.
///    The boundary integrals are evaluated on sub-points y_j = y_f(xi_j) (4-point Gauss on
///    pieces of length <= R, split at the point nearest p), weights psi_j = omega_j phi_j
///    (omega_j: arc-length weight).
/// 3. Force and moment equivalence (minimum norm).  The sub-point forces g_j minimise
///    sum_j |g_j|^2 / psi_j  subject to  sum_j g_j = F  and  sum_j (y_j - p) x g_j = 0.  With
///    Phi = sum psi_j, rbar = sum psi_j r_j / Phi (r_j = y_j - p), r'_j = r_j - rbar,
///    V = sum psi_j |r'_j|^2 and a^perp = (-a_y, a_x):
///        g_j = psi_j [ F / Phi  -  r'_j^perp (rbar x F) / V ],
///    the load a rigid cap spreads over elastic supports.  On a straight face with p on it and a
///    symmetric support rbar = 0 and g_j = psi_j F / Phi (the kernel, parallel to F); otherwise
///    the second term (a linear correction, a traction couple) moves the load's centroid onto
///    p's line of action, which also carries the moment of an offset p exactly.
/// 4. Lumping.  Quadrature point q of face f receives  sum_{j on f} l_q(xi_j) g_j, and
///    t_q = that / JxW_q.  For a Gauss rule this is the L2 projection of the line load onto the
///    degree-(n-1) polynomials of the face: the FE load vector sum_q N_i(x_q) t_q JxW_q is the
///    consistent load of the spread line load, and a uniform line load gives a uniform traction
///    however coarse or uneven the faces are.
///
/// Exactness: sum_q l_q = 1 and sum_q l_q(xi) x_q = y_f(xi) hold identically, so the lumping
/// keeps the sub-points' force and moment, and those are exact by construction for any weights
/// (sum psi_j r'_j = 0;  sum r_j x g_j = rbar x F - rbar x F = 0), provided V > 0.  Linearity:
/// t = M f with a sparse operator M (one 2x2 block per pair (force, quadrature point of a face in
/// its support)) that depends on the contact points only: build() once, apply() to any forces;
/// call build() again when the contact points move.
/// Smoothness and locality: a force reaches the quadrature points of the faces within R of it
/// and no others.  Faces much longer than 2h cannot hold a narrow bump, so their traction is
/// the polynomial with the same moments (it may change sign) and the FE load is still the
/// consistent one.  Choose h >= dx (the particle spacing: the ripple of sampling the kernel at
/// the forces) and 2h >= L (the face length) where the quadrature points should share a force;
/// the measured shares and ripples are in docs/architecture.md ("Measured").
///
/// ## Widening and the thin-wall guard
///
/// If less than R/2 of boundary lies within R of p (p far off the boundary) the support radius is
/// doubled until it does; widened supports are counted in ForceMappingReport, never silently
/// dropped.  Faces whose normal turns by more than `max_normal_angle` from the normal of the face
/// nearest p are left out, so that a force on one face of a wall thinner than R does not load
/// the opposite face (a 45-degree knife edge has 135 degrees between its normals and is kept
/// whole with the default 150).  Only if no finite length of boundary can take the force is the
/// mapping impossible (std::runtime_error).
///
/// Preconditions: faces are straight or gently curved (the part of a face within R of p is
/// found on its chord); contact points are on or near the boundary (farther points are still
/// mapped exactly, over a widened support, and show up as ForceMappingReport::max_distance);
/// positions and forces are in the structure's reference frame (coupling/displacement_mapping.h
/// maps deformed contact points back to it).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "common/interface_data.h"
#include "common/parameters.h"

namespace caisson::coupling {

/// Parameters of the force mapping (section "Coupling/Force mapping" by default).
struct ForceMappingParameters {
  double spreading_length = 0.1; ///< h; the support radius is 2h (1-2 particle spacings) [m]
  double max_normal_angle = 150; ///< faces whose normal turns more than this are left out [deg]

  void declare(ParameterVisitor& v);
  /// Re-checks the declared ranges (for structs filled in code, check_ranges()); throws
  /// InputError naming `section` + "/" + key.
  void check(const std::string& section = "Coupling/Force mapping") const;
};

/// What the last build() had to do.
struct ForceMappingReport {
  std::size_t n_forces = 0;         ///< contact forces in the operator
  std::size_t n_entries = 0;        ///< (force, quadrature point) pairs in the operator
  std::size_t n_widened = 0;        ///< forces whose support radius had to be widened beyond 2h
  double max_support_radius = 0;    ///< largest support radius used [m]
  double max_distance = 0;          ///< largest distance from a contact point to the boundary
                                    ///< (to the nearest face chord) [m]
  std::size_t max_support_size = 0; ///< most quadrature points one force reaches
};

/// The resultant of a set of point forces (or of tractions): force and moment about a point.
struct Resultant {
  std::array<double, 2> force{0.0, 0.0}; ///< sum of the forces [N/m in 2D]
  double moment = 0.0;                   ///< z-moment about the reference point [N m/m in 2D]
};

/// The sparse operator from point forces to tractions at the quadrature points.
class ForceMapping {
public:
  /// Keeps a copy of `quadrature` (dim must be 2), reconstructs its faces and sorts them into a
  /// search grid.  Throws std::invalid_argument for an inconsistent quadrature (array sizes,
  /// JxW <= 0, non-unit normals, a face with fewer than 2 points or points that do not fit a
  /// face of length sum JxW) and InputError for parameters out of range.
  ForceMapping(const InterfaceQuadrature& quadrature, const ForceMappingParameters& parameters);

  /// Builds the operator for contact points `points` (dim per point, reference frame).  Call
  /// again whenever the contact points move; the storage is reused.
  void build(const std::vector<double>& points);

  /// tractions = M forces: `forces` has dim entries per contact point of the last build();
  /// `tractions` is resized to dim entries per quadrature point and overwritten [Pa].
  void apply(const std::vector<double>& forces, std::vector<double>& tractions) const;

  /// build(points) followed by apply(forces).
  std::vector<double> map(const std::vector<double>& points, const std::vector<double>& forces);
  /// The same into `tractions`, reusing the storage; no contact points: zero tractions (the
  /// operator of the last build() is kept).
  void map_into(const std::vector<double>& points, const std::vector<double>& forces,
                std::vector<double>& tractions);

  /// The number of contact points of the last build().
  std::size_t n_forces() const { return offsets_.size() - 1; }
  /// The number of quadrature points.
  std::size_t n_quadrature_points() const { return quadrature_.size(); }
  /// The quadrature points of force k's support (indices into the quadrature).
  std::vector<int> support(std::size_t k) const;
  /// The traction at quadrature point q per unit force k, as a row-major 2x2 block
  /// (t_q = B F_k); zero if q is not in k's support.
  std::array<double, 4> block(std::size_t k, std::size_t q) const;
  /// What the last build() did.
  const ForceMappingReport& report() const { return report_; }
  const InterfaceQuadrature& quadrature() const { return quadrature_; }
  const ForceMappingParameters& parameters() const { return parameters_; }

private:
  static constexpr int max_points_per_face = 16;

  /// A boundary face: its quadrature points (sorted along it), chord and mean normal.
  struct Face {
    int first = 0;                         ///< into face_points_, face_xi_, face_denominator_
    int n = 0;                             ///< number of quadrature points
    double ax = 0, ay = 0, bx = 0, by = 0; ///< end points y(-1), y(1)
    double nx = 0, ny = 0;                 ///< mean outward normal
  };
  /// A point of the boundary inside a force's support.
  struct SubPoint {
    int face;
    double xi;
    double rx, ry; ///< position relative to the contact point
    double psi;    ///< arc-length weight times kernel
  };

  /// A force's support: its radius and the moments of its sub-points' weights psi (sum Phi,
  /// centroid rbar relative to the contact point, spread V).
  struct Support {
    double radius = 0;
    double phi_sum = 0, rbx = 0, rby = 0, var = 0;
  };

  void setup_faces(std::size_t n_face_indices);
  /// build(), per force: the face nearest (px, py) (searched within base_radius, doubled up to
  /// all_radius) and its chord distance d_min; faces_found_ then holds the faces within
  /// `searched`.
  int find_nearest_face(double px, double py, double base_radius, double all_radius, double& d_min,
                        double& searched);
  /// The support of force k at (px, py): the sub-points (sub_points_) within the radius 2h,
  /// doubled while less than half a radius of boundary or no spread lies within it; throws
  /// std::runtime_error if even the whole boundary cannot take the force.
  Support find_support(std::size_t k, double px, double py, const Face& nearest, double all_radius,
                       double searched);
  /// Appends the sub-points of face f within `radius` of (px, py) (4-point Gauss on pieces no
  /// longer than the radius, split at the point nearest p) and adds their arc-length weights
  /// to `length`.
  void add_sub_points(int f, double px, double py, double radius, double& length);
  /// The operator's blocks of one force from its sub-points (appended to columns_, blocks_).
  void add_blocks(const Support& support);
  void setup_grid();
  /// Lagrange polynomials of face f at xi (and their derivatives if dl is not null).
  void lagrange(const Face& f, double xi, double* l, double* dl) const;
  /// y_f(xi).
  std::array<double, 2> face_position(const Face& f, double xi) const;
  /// The faces whose bounding box meets the square of half-width `radius` around (px, py).
  void find_faces(double px, double py, double radius, std::vector<int>& out);

  InterfaceQuadrature quadrature_;
  ForceMappingParameters parameters_;
  double cos_max_normal_angle_ = -1.0;

  std::vector<Face> faces_;
  std::vector<int> face_points_;         ///< quadrature point indices, face by face
  std::vector<double> face_xi_;          ///< their local coordinates
  std::vector<double> face_denominator_; ///< Lagrange denominators prod_{m != j} (xi_j - xi_m)

  // Uniform search grid over the faces (cell lists in CSR form).
  double cell_size_ = 1;
  int grid_nx_ = 1, grid_ny_ = 1;
  double bbox_[4] = {0, 0, 0, 0}; ///< xmin, ymin, xmax, ymax of the boundary
  std::vector<int> cell_start_;
  std::vector<int> cell_faces_;

  // The operator in CSR form: force k owns entries offsets_[k] .. offsets_[k + 1].
  std::vector<std::size_t> offsets_{0};
  std::vector<int> columns_;   ///< quadrature point of each entry
  std::vector<double> blocks_; ///< 4 per entry: traction per unit force, row-major 2x2
  ForceMappingReport report_;

  // Scratch of build().
  std::vector<int> faces_found_;
  std::vector<unsigned> face_stamp_;
  unsigned stamp_ = 0;
  std::vector<SubPoint> sub_points_;
  std::vector<int> touched_;
  std::vector<char> point_touched_;
  std::vector<double> point_accumulator_;
};

/// Throws std::invalid_argument ("<who>: points have ... and forces ... entries; ...") unless
/// `points` and `forces` have the same number of entries, 2 per point.
void check_point_forces(const std::string& who, const std::vector<double>& points,
                        const std::vector<double>& forces);

/// The resultant force and moment about `reference` of point forces `forces` acting at `points`
/// (dim = 2, flat arrays, dim per point).  Throws std::invalid_argument on a size mismatch.
Resultant resultant(const std::vector<double>& points, const std::vector<double>& forces,
                    const std::array<double, 2>& reference);

/// The resultant force and moment about `reference` of tractions given at the quadrature points:
/// sum_q t_q JxW_q and sum_q (x_q - reference) x t_q JxW_q.
Resultant traction_resultant(const InterfaceQuadrature& quadrature,
                             const std::vector<double>& tractions,
                             const std::array<double, 2>& reference);

} // namespace caisson::coupling
