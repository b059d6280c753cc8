#include "coupling/force_mapping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/error.h"

namespace caisson::coupling {

namespace {

constexpr double pi = 3.14159265358979323846;

/// 4-point Gauss-Legendre rule on [-1, 1] (exact to degree 7) for the sub-points.
constexpr double gauss_x[4] = {-0.86113631159405257522, -0.33998104358485626480,
                               0.33998104358485626480, 0.86113631159405257522};
constexpr double gauss_w[4] = {0.34785484513745385737, 0.65214515486254614263,
                               0.65214515486254614263, 0.34785484513745385737};

/// The 1D Wendland C2 shape on s = r/R in [0, 1).
double wendland(double s) {
  if (s >= 1.0)
    return 0.0;
  const double t = 1.0 - s;
  return t * t * t * (1.0 + 3.0 * s);
}

std::string sizes(std::size_t got, std::size_t expected) {
  return "has " + std::to_string(got) + " entries, expected " + std::to_string(expected);
}

} // namespace

// ---- parameters -------------------------------------------------------------------------------

void ForceMappingParameters::declare(ParameterVisitor& v) {
  v.real("spreading_length", spreading_length, "m", Range::positive(),
         "Spreading length h of a contact force along the structure boundary; the support "
         "radius is 2h (about 1-2 particle spacings)");
  v.real("max_normal_angle", max_normal_angle, "deg", Range::open_closed(90, 180),
         "Boundary faces whose normal turns by more than this from the normal of the face "
         "nearest the contact point are left out of its support (the far side of a thin wall)");
}

void ForceMappingParameters::check(const std::string& section) const {
  check_ranges(*this, section);
}

// ---- ForceMapping: faces and search grid ------------------------------------------------------

ForceMapping::ForceMapping(const InterfaceQuadrature& quadrature,
                           const ForceMappingParameters& parameters)
    : quadrature_(quadrature)
    , parameters_(parameters) {
  parameters_.check();
  const InterfaceQuadrature& q = quadrature_;
  if (q.dim != 2)
    throw std::invalid_argument("ForceMapping: InterfaceQuadrature::dim = " +
                                std::to_string(q.dim) + ", only dim = 2 is implemented");
  const std::size_t n = q.size();
  if (q.points.size() != 2 * n)
    throw std::invalid_argument("ForceMapping: InterfaceQuadrature::points " +
                                sizes(q.points.size(), 2 * n) + " (2 per weight)");
  if (q.normals.size() != 2 * n)
    throw std::invalid_argument("ForceMapping: InterfaceQuadrature::normals " +
                                sizes(q.normals.size(), 2 * n) + " (2 per weight)");
  if (q.face.size() != n)
    throw std::invalid_argument("ForceMapping: InterfaceQuadrature::face " +
                                sizes(q.face.size(), n) + " (1 per weight)");
  if (!q.boundary_id.empty() && q.boundary_id.size() != n)
    throw std::invalid_argument("ForceMapping: InterfaceQuadrature::boundary_id " +
                                sizes(q.boundary_id.size(), n) + " (1 per weight, or none)");
  if (n == 0)
    throw std::invalid_argument("ForceMapping: the quadrature has no points");
  int n_faces = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(q.weights[i] > 0.0) || !std::isfinite(q.weights[i]))
      throw std::invalid_argument("ForceMapping: quadrature weight (JxW) " + std::to_string(i) +
                                  " = " + format_real(q.weights[i]) + " is not positive");
    const double nn = std::hypot(q.normals[2 * i], q.normals[2 * i + 1]);
    if (std::abs(nn - 1.0) > 1e-6)
      throw std::invalid_argument("ForceMapping: the normal at quadrature point " +
                                  std::to_string(i) + " has length " + format_real(nn) +
                                  ", expected a unit normal");
    if (!std::isfinite(q.points[2 * i]) || !std::isfinite(q.points[2 * i + 1]))
      throw std::invalid_argument("ForceMapping: quadrature point " + std::to_string(i) +
                                  " is not finite");
    if (q.face[i] < 0)
      throw std::invalid_argument("ForceMapping: quadrature point " + std::to_string(i) +
                                  " has face index " + std::to_string(q.face[i]));
    n_faces = std::max(n_faces, q.face[i] + 1);
  }
  cos_max_normal_angle_ = parameters_.max_normal_angle >= 180.0
                              ? -2.0 // keep every face
                              : std::cos(parameters_.max_normal_angle * pi / 180.0);
  setup_faces(static_cast<std::size_t>(n_faces));
  setup_grid();
}

void ForceMapping::setup_faces(std::size_t n_face_indices) {
  const InterfaceQuadrature& q = quadrature_;
  const std::size_t n = q.size();
  // Group the points by face (counting sort; faces without points are skipped).
  std::vector<int> count(n_face_indices + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    ++count[static_cast<std::size_t>(q.face[i]) + 1];
  for (std::size_t f = 1; f < count.size(); ++f)
    count[f] += count[f - 1];
  std::vector<int> by_face(n);
  {
    std::vector<int> fill(count.begin(), count.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      by_face[fill[static_cast<std::size_t>(q.face[i])]++] = static_cast<int>(i);
  }
  faces_.clear();
  face_points_.clear();
  face_xi_.clear();
  face_denominator_.clear();
  for (std::size_t f = 0; f < n_face_indices; ++f) {
    const int b = count[f], e = count[f + 1], m = e - b;
    if (m == 0)
      continue;
    if (m > max_points_per_face)
      throw std::invalid_argument("ForceMapping: face " + std::to_string(f) + " has " +
                                  std::to_string(m) + " quadrature points; at most " +
                                  std::to_string(max_points_per_face) + " are supported");
    if (m < 2)
      throw std::invalid_argument("ForceMapping: face " + std::to_string(f) +
                                  " has 1 quadrature point; at least 2 per face are needed "
                                  "(the face is interpolated through its points)");
    // Centroid, direction (towards the point farthest from the centroid), length = sum JxW.
    double cx = 0, cy = 0, len = 0, nx = 0, ny = 0;
    for (int j = b; j < e; ++j) {
      const int i = by_face[j];
      cx += q.weights[i] * q.points[2 * i];
      cy += q.weights[i] * q.points[2 * i + 1];
      len += q.weights[i];
      nx += q.normals[2 * i];
      ny += q.normals[2 * i + 1];
    }
    cx /= len;
    cy /= len;
    double tx = 0, ty = 0, far = -1;
    for (int j = b; j < e; ++j) {
      const int i = by_face[j];
      const double dx = q.points[2 * i] - cx, dy = q.points[2 * i + 1] - cy;
      if (dx * dx + dy * dy > far) {
        far = dx * dx + dy * dy;
        tx = dx;
        ty = dy;
      }
    }
    const double tl = std::hypot(tx, ty), nl = std::hypot(nx, ny);
    if (!(tl > 0.0) || !(nl > 0.0))
      throw std::invalid_argument("ForceMapping: the quadrature points of face " +
                                  std::to_string(f) +
                                  " coincide (or their normals cancel); a face needs distinct "
                                  "points");
    tx /= tl;
    ty /= tl;
    // Local coordinate xi in [-1, 1] of each point, sorted.
    std::vector<std::pair<double, int>> sorted;
    for (int j = b; j < e; ++j) {
      const int i = by_face[j];
      const double s = (q.points[2 * i] - cx) * tx + (q.points[2 * i + 1] - cy) * ty;
      sorted.emplace_back(2.0 * s / len, i);
    }
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t j = 0; j < sorted.size(); ++j) {
      const bool outside = std::abs(sorted[j].first) > 1.0 + 1e-6;
      const bool repeated = j > 0 && sorted[j].first - sorted[j - 1].first < 1e-9;
      if (outside || repeated)
        throw std::invalid_argument(
            "ForceMapping: the quadrature points of face " + std::to_string(f) +
            (outside ? " do not fit in a face of length sum(JxW) = " + format_real(len)
                     : std::string(" are not distinct along the face")) +
            "; expected the points and weights of a quadrature rule on that face");
    }
    Face face;
    face.first = static_cast<int>(face_points_.size());
    face.n = m;
    face.nx = nx / nl;
    face.ny = ny / nl;
    for (const auto& [xi, i] : sorted) {
      face_points_.push_back(i);
      face_xi_.push_back(xi);
    }
    for (int j = 0; j < m; ++j) {
      double d = 1.0;
      for (int l = 0; l < m; ++l)
        if (l != j)
          d *= face_xi_[face.first + j] - face_xi_[face.first + l];
      face_denominator_.push_back(d);
    }
    faces_.push_back(face);
    Face& added = faces_.back();
    const auto a = face_position(added, -1.0), z = face_position(added, 1.0);
    added.ax = a[0];
    added.ay = a[1];
    added.bx = z[0];
    added.by = z[1];
  }
}

void ForceMapping::lagrange(const Face& f, double xi, double* l, double* dl) const {
  const double* x = &face_xi_[static_cast<std::size_t>(f.first)];
  const double* den = &face_denominator_[static_cast<std::size_t>(f.first)];
  for (int j = 0; j < f.n; ++j) {
    double p = 1.0, dp = 0.0;
    for (int m = 0; m < f.n; ++m) {
      if (m == j)
        continue;
      dp = dp * (xi - x[m]) + p; // product rule, running
      p *= xi - x[m];
    }
    l[j] = p / den[j];
    if (dl)
      dl[j] = dp / den[j];
  }
}

std::array<double, 2> ForceMapping::face_position(const Face& f, double xi) const {
  double l[max_points_per_face];
  lagrange(f, xi, l, nullptr);
  std::array<double, 2> y{0.0, 0.0};
  for (int j = 0; j < f.n; ++j) {
    const int i = face_points_[static_cast<std::size_t>(f.first + j)];
    y[0] += l[j] * quadrature_.points[2 * i];
    y[1] += l[j] * quadrature_.points[2 * i + 1];
  }
  return y;
}

void ForceMapping::setup_grid() {
  const double* x = quadrature_.points.data();
  bbox_[0] = bbox_[1] = std::numeric_limits<double>::infinity();
  bbox_[2] = bbox_[3] = -std::numeric_limits<double>::infinity();
  std::vector<std::array<double, 4>> box(faces_.size());
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const Face& face = faces_[f];
    box[f] = {std::min(face.ax, face.bx), std::min(face.ay, face.by), std::max(face.ax, face.bx),
              std::max(face.ay, face.by)};
    for (int j = 0; j < face.n; ++j) {
      const int i = face_points_[static_cast<std::size_t>(face.first + j)];
      box[f][0] = std::min(box[f][0], x[2 * i]);
      box[f][1] = std::min(box[f][1], x[2 * i + 1]);
      box[f][2] = std::max(box[f][2], x[2 * i]);
      box[f][3] = std::max(box[f][3], x[2 * i + 1]);
    }
    for (int c = 0; c < 2; ++c) {
      bbox_[c] = std::min(bbox_[c], box[f][c]);
      bbox_[c + 2] = std::max(bbox_[c + 2], box[f][c + 2]);
    }
  }
  const double wx = bbox_[2] - bbox_[0], wy = bbox_[3] - bbox_[1];
  cell_size_ = 2.0 * parameters_.spreading_length;
  const double max_cells = 8.0 * static_cast<double>(faces_.size()) + 16.0;
  while ((std::floor(wx / cell_size_) + 1) * (std::floor(wy / cell_size_) + 1) > max_cells)
    cell_size_ *= 2.0;
  grid_nx_ = static_cast<int>(std::floor(wx / cell_size_)) + 1;
  grid_ny_ = static_cast<int>(std::floor(wy / cell_size_)) + 1;
  const auto cell = [&](double v, double v0, int nc) {
    return std::max(0, std::min(nc - 1, static_cast<int>(std::floor((v - v0) / cell_size_))));
  };
  // Each face goes into every cell its bounding box overlaps (CSR: two passes).
  cell_start_.assign(static_cast<std::size_t>(grid_nx_) * grid_ny_ + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (std::size_t c = 1; c < cell_start_.size(); ++c)
        cell_start_[c] += cell_start_[c - 1];
      cell_faces_.assign(static_cast<std::size_t>(cell_start_.back()), 0);
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (std::size_t f = 0; f < faces_.size(); ++f)
      for (int iy = cell(box[f][1], bbox_[1], grid_ny_); iy <= cell(box[f][3], bbox_[1], grid_ny_);
           ++iy)
        for (int ix = cell(box[f][0], bbox_[0], grid_nx_);
             ix <= cell(box[f][2], bbox_[0], grid_nx_); ++ix) {
          const std::size_t c = static_cast<std::size_t>(iy) * grid_nx_ + ix;
          if (pass == 0)
            ++cell_start_[c + 1];
          else
            cell_faces_[static_cast<std::size_t>(fill[c]++)] = static_cast<int>(f);
        }
  }
  face_stamp_.assign(faces_.size(), 0);
  stamp_ = 0;
  point_accumulator_.assign(4 * quadrature_.size(), 0.0);
  point_touched_.assign(quadrature_.size(), 0);
}

void ForceMapping::find_faces(double px, double py, double radius, std::vector<int>& out) {
  out.clear();
  const auto range = [&](double lo, double hi, double v0, int nc, int& a, int& b) {
    const double fa = std::floor((lo - v0) / cell_size_), fb = std::floor((hi - v0) / cell_size_);
    if (fb < 0.0 || fa > nc - 1)
      return false;
    a = static_cast<int>(std::max(0.0, fa));
    b = static_cast<int>(std::min(static_cast<double>(nc - 1), fb));
    return true;
  };
  int ix0, ix1, iy0, iy1;
  if (!range(px - radius, px + radius, bbox_[0], grid_nx_, ix0, ix1) ||
      !range(py - radius, py + radius, bbox_[1], grid_ny_, iy0, iy1))
    return;
  if (++stamp_ == 0) { // wrapped: reset the marks
    std::fill(face_stamp_.begin(), face_stamp_.end(), 0u);
    stamp_ = 1;
  }
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * grid_nx_ + ix;
      for (int j = cell_start_[c]; j < cell_start_[c + 1]; ++j) {
        const int f = cell_faces_[static_cast<std::size_t>(j)];
        if (face_stamp_[static_cast<std::size_t>(f)] != stamp_) {
          face_stamp_[static_cast<std::size_t>(f)] = stamp_;
          out.push_back(f);
        }
      }
    }
}

namespace {

/// Distance from p to the chord segment a-b.
double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
  double t = l2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / l2 : 0.0;
  t = std::max(0.0, std::min(1.0, t));
  const double dx = ax + t * ex - px, dy = ay + t * ey - py;
  return std::sqrt(dx * dx + dy * dy);
}

} // namespace

// ---- ForceMapping: the operator ---------------------------------------------------------------

void ForceMapping::build(const std::vector<double>& points) {
  if (points.size() % 2 != 0)
    throw std::invalid_argument("ForceMapping::build: the contact points have " +
                                std::to_string(points.size()) +
                                " coordinates, not a multiple of dim = 2");
  const std::size_t n_forces = points.size() / 2;
  const double base_radius = 2.0 * parameters_.spreading_length;

  offsets_.assign(1, 0);
  offsets_.reserve(n_forces + 1);
  columns_.clear();
  blocks_.clear();
  report_ = ForceMappingReport{};
  report_.n_forces = n_forces;

  for (std::size_t k = 0; k < n_forces; ++k) {
    const double px = points[2 * k], py = points[2 * k + 1];
    if (!std::isfinite(px) || !std::isfinite(py))
      throw std::invalid_argument("ForceMapping::build: contact point " + std::to_string(k) +
                                  " is not finite");
    // The radius beyond which the support holds the whole boundary.
    const double far_x = std::max(std::abs(px - bbox_[0]), std::abs(px - bbox_[2]));
    const double far_y = std::max(std::abs(py - bbox_[1]), std::abs(py - bbox_[3]));
    const double all_radius = std::hypot(far_x, far_y) * (1.0 + 1e-12) + 1e-300;

    // The face nearest p: its distance is reported, its normal is the thin-wall guard's.
    double d_min = 0;
    double searched = 0; // faces_found_ holds the faces near p within this radius
    const int nearest = find_nearest_face(px, py, base_radius, all_radius, d_min, searched);
    report_.max_distance = std::max(report_.max_distance, d_min);

    const Support support =
        find_support(k, px, py, faces_[static_cast<std::size_t>(nearest)], all_radius, searched);
    if (support.radius > base_radius)
      ++report_.n_widened;
    report_.max_support_radius = std::max(report_.max_support_radius, support.radius);

    add_blocks(support);
    offsets_.push_back(columns_.size());
  }
  report_.n_entries = columns_.size();
}

int ForceMapping::find_nearest_face(const double px, const double py, const double base_radius,
                                    const double all_radius, double& d_min, double& searched) {
  int nearest = -1;
  d_min = std::numeric_limits<double>::infinity();
  searched = base_radius;
  for (double r = base_radius;; r *= 2.0) {
    searched = r;
    find_faces(px, py, r, faces_found_);
    for (const int f : faces_found_) {
      const Face& face = faces_[static_cast<std::size_t>(f)];
      const double d = segment_distance(px, py, face.ax, face.ay, face.bx, face.by);
      if (d < d_min) {
        d_min = d;
        nearest = f;
      }
    }
    if ((nearest >= 0 && d_min < r) || r >= all_radius)
      break;
  }
  return nearest;
}

ForceMapping::Support ForceMapping::find_support(const std::size_t k, const double px,
                                                 const double py, const Face& nearest,
                                                 const double all_radius, double searched) {
  const double gnx = nearest.nx, gny = nearest.ny;
  // Sub-points of the support, widened while the support is degenerate.
  Support w;
  w.radius = 2.0 * parameters_.spreading_length;
  for (;;) {
    const double radius = w.radius;
    sub_points_.clear();
    if (radius != searched)
      find_faces(px, py, radius, faces_found_);
    searched = radius;
    double length = 0; // of the boundary inside the support
    for (const int f : faces_found_) {
      const Face& face = faces_[static_cast<std::size_t>(f)];
      if (face.nx * gnx + face.ny * gny < cos_max_normal_angle_)
        continue; // the far side of a thin wall
      add_sub_points(f, px, py, radius, length);
    }
    // The weights psi = omega phi, their centroid rbar (relative to p) and spread V.
    w.phi_sum = w.rbx = w.rby = w.var = 0;
    for (const SubPoint& s : sub_points_) {
      w.phi_sum += s.psi;
      w.rbx += s.psi * s.rx;
      w.rby += s.psi * s.ry;
    }
    if (w.phi_sum > 0) {
      w.rbx /= w.phi_sum;
      w.rby /= w.phi_sum;
      for (const SubPoint& s : sub_points_)
        w.var += s.psi * ((s.rx - w.rbx) * (s.rx - w.rbx) + (s.ry - w.rby) * (s.ry - w.rby));
    }
    const bool spread = w.phi_sum > 0 && w.var > 1e-18 * radius * radius * w.phi_sum;
    if (spread && length >= 0.5 * radius)
      return w;
    if (radius >= all_radius) {
      if (spread)
        return w; // the whole boundary, and it is short
      throw std::runtime_error(
          "ForceMapping::build: the force at contact point " + std::to_string(k) + " (" +
          format_real(px) + ", " + format_real(py) +
          ") cannot be spread over a finite length of the boundary: its moment cannot be "
          "conserved (check the quadrature and max_normal_angle)");
    }
    w.radius *= 2.0;
  }
}

void ForceMapping::add_sub_points(const int f, const double px, const double py,
                                  const double radius, double& length) {
  const Face& face = faces_[static_cast<std::size_t>(f)];
  // The interval of xi whose chord point lies within `radius` of p.
  const double mx = 0.5 * (face.ax + face.bx) - px, my = 0.5 * (face.ay + face.by) - py;
  const double hx = 0.5 * (face.bx - face.ax), hy = 0.5 * (face.by - face.ay);
  const double A = hx * hx + hy * hy, B = hx * mx + hy * my;
  const double disc = B * B - A * (mx * mx + my * my - radius * radius);
  if (disc <= 0.0)
    return;
  const double sq = std::sqrt(disc);
  const double xi_a = std::max(-1.0, (-B - sq) / A), xi_b = std::min(1.0, (-B + sq) / A);
  if (!(xi_b > xi_a))
    return;
  const double xi_0 = std::max(xi_a, std::min(xi_b, -B / A)); // nearest p: kernel peak
  const double half_len = std::sqrt(A);
  for (const auto& [lo, hi] : {std::pair<double, double>{xi_a, xi_0}, {xi_0, xi_b}}) {
    if (!(hi > lo))
      continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil((hi - lo) * half_len / radius)));
    const double dxi = (hi - lo) / pieces;
    for (int s = 0; s < pieces; ++s)
      for (int g = 0; g < 4; ++g) {
        const double xi = lo + dxi * (s + 0.5 * (1.0 + gauss_x[g]));
        double l[max_points_per_face], dl[max_points_per_face];
        lagrange(face, xi, l, dl);
        double yx = 0, yy = 0, jx = 0, jy = 0;
        for (int j = 0; j < face.n; ++j) {
          const int i = face_points_[static_cast<std::size_t>(face.first + j)];
          yx += l[j] * quadrature_.points[2 * i];
          yy += l[j] * quadrature_.points[2 * i + 1];
          jx += dl[j] * quadrature_.points[2 * i];
          jy += dl[j] * quadrature_.points[2 * i + 1];
        }
        const double omega = std::sqrt(jx * jx + jy * jy) * 0.5 * dxi * gauss_w[g];
        const double rx = yx - px, ry = yy - py;
        const double phi = wendland(std::sqrt(rx * rx + ry * ry) / radius);
        length += omega;
        if (phi > 0.0)
          sub_points_.push_back({f, xi, rx, ry, omega * phi});
      }
  }
}

void ForceMapping::add_blocks(const Support& w) {
  // Sub-point j carries  G_j F = psi_j [ F / Phi - r'_j^perp (rbar x F) / V ]  (2x2 block
  // G_j); quadrature point q of its face receives  l_q(xi_j) G_j  (traction: / JxW_q).
  const double* jxw = quadrature_.weights.data();
  const double rbx = w.rbx, rby = w.rby;
  const double inv_phi = 1.0 / w.phi_sum, inv_var = 1.0 / w.var;
  const double rpx = -rby, rpy = rbx; // rbar^perp
  touched_.clear();
  for (const SubPoint& s : sub_points_) {
    const double ax = -(s.ry - rby), ay = s.rx - rbx; // r'^perp
    const double c = s.psi * inv_var, d = s.psi * inv_phi;
    const double g[4] = {d - c * ax * rpx, -c * ax * rpy, -c * ay * rpx, d - c * ay * rpy};
    const Face& face = faces_[static_cast<std::size_t>(s.face)];
    double l[max_points_per_face];
    lagrange(face, s.xi, l, nullptr);
    for (int j = 0; j < face.n; ++j) {
      const int i = face_points_[static_cast<std::size_t>(face.first + j)];
      if (!point_touched_[static_cast<std::size_t>(i)]) {
        point_touched_[static_cast<std::size_t>(i)] = 1;
        touched_.push_back(i);
      }
      double* acc = &point_accumulator_[4 * static_cast<std::size_t>(i)];
      for (int e = 0; e < 4; ++e)
        acc[e] += l[j] * g[e];
    }
  }
  std::sort(touched_.begin(), touched_.end());
  for (const int i : touched_) {
    double* acc = &point_accumulator_[4 * static_cast<std::size_t>(i)];
    const double inv_w = 1.0 / jxw[i];
    columns_.push_back(i);
    for (int e = 0; e < 4; ++e) {
      blocks_.push_back(acc[e] * inv_w);
      acc[e] = 0.0;
    }
    point_touched_[static_cast<std::size_t>(i)] = 0;
  }
  report_.max_support_size = std::max(report_.max_support_size, touched_.size());
}

void ForceMapping::apply(const std::vector<double>& forces, std::vector<double>& tractions) const {
  if (forces.size() != 2 * n_forces())
    throw std::invalid_argument("ForceMapping::apply: forces " +
                                sizes(forces.size(), 2 * n_forces()) +
                                " (dim = 2 per contact point of the last build())");
  tractions.assign(2 * quadrature_.size(), 0.0);
  for (std::size_t k = 0; k < n_forces(); ++k) {
    const double fx = forces[2 * k], fy = forces[2 * k + 1];
    for (std::size_t e = offsets_[k]; e < offsets_[k + 1]; ++e) {
      const double* b = &blocks_[4 * e];
      const std::size_t q = static_cast<std::size_t>(columns_[e]);
      tractions[2 * q] += b[0] * fx + b[1] * fy;
      tractions[2 * q + 1] += b[2] * fx + b[3] * fy;
    }
  }
}

std::vector<double> ForceMapping::map(const std::vector<double>& points,
                                      const std::vector<double>& forces) {
  build(points);
  std::vector<double> tractions;
  apply(forces, tractions);
  return tractions;
}

void ForceMapping::map_into(const std::vector<double>& points, const std::vector<double>& forces,
                            std::vector<double>& tractions) {
  if (points.empty()) {
    tractions.assign(2 * quadrature_.size(), 0.0);
    return;
  }
  build(points);
  apply(forces, tractions);
}

std::vector<int> ForceMapping::support(std::size_t k) const {
  if (k >= n_forces())
    throw std::invalid_argument("ForceMapping::support: force " + std::to_string(k) +
                                " does not exist (" + std::to_string(n_forces()) + " forces)");
  return std::vector<int>(columns_.begin() + static_cast<std::ptrdiff_t>(offsets_[k]),
                          columns_.begin() + static_cast<std::ptrdiff_t>(offsets_[k + 1]));
}

std::array<double, 4> ForceMapping::block(std::size_t k, std::size_t q) const {
  if (k >= n_forces() || q >= quadrature_.size())
    throw std::invalid_argument("ForceMapping::block: (force " + std::to_string(k) +
                                ", quadrature point " + std::to_string(q) + ") out of range (" +
                                std::to_string(n_forces()) + " forces, " +
                                std::to_string(quadrature_.size()) + " points)");
  for (std::size_t e = offsets_[k]; e < offsets_[k + 1]; ++e)
    if (static_cast<std::size_t>(columns_[e]) == q)
      return {blocks_[4 * e], blocks_[4 * e + 1], blocks_[4 * e + 2], blocks_[4 * e + 3]};
  return {0.0, 0.0, 0.0, 0.0};
}

// ---- rigid-body reduction ---------------------------------------------------------------------

void check_point_forces(const std::string& who, const std::vector<double>& points,
                        const std::vector<double>& forces) {
  if (points.size() != forces.size() || points.size() % 2 != 0)
    throw std::invalid_argument(who + ": points have " + std::to_string(points.size()) +
                                " and forces " + std::to_string(forces.size()) +
                                " entries; expected the same number, 2 per point");
}

Resultant resultant(const std::vector<double>& points, const std::vector<double>& forces,
                    const std::array<double, 2>& reference) {
  check_point_forces("resultant", points, forces);
  Resultant r;
  for (std::size_t k = 0; 2 * k < points.size(); ++k) {
    const double fx = forces[2 * k], fy = forces[2 * k + 1];
    r.force[0] += fx;
    r.force[1] += fy;
    r.moment += (points[2 * k] - reference[0]) * fy - (points[2 * k + 1] - reference[1]) * fx;
  }
  return r;
}

Resultant traction_resultant(const InterfaceQuadrature& quadrature,
                             const std::vector<double>& tractions,
                             const std::array<double, 2>& reference) {
  const std::size_t n = quadrature.size();
  if (quadrature.dim != 2 || quadrature.points.size() != 2 * n || tractions.size() != 2 * n)
    throw std::invalid_argument("traction_resultant: tractions " + sizes(tractions.size(), 2 * n) +
                                " (dim = 2 per quadrature point; quadrature points " +
                                std::to_string(quadrature.points.size()) + ")");
  Resultant r;
  for (std::size_t q = 0; q < n; ++q) {
    const double fx = tractions[2 * q] * quadrature.weights[q];
    const double fy = tractions[2 * q + 1] * quadrature.weights[q];
    r.force[0] += fx;
    r.force[1] += fy;
    r.moment += (quadrature.points[2 * q] - reference[0]) * fy -
                (quadrature.points[2 * q + 1] - reference[1]) * fx;
  }
  return r;
}

} // namespace caisson::coupling
