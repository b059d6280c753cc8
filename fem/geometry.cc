#include "fem/geometry.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/point.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"

namespace caisson::fem {

using namespace dealii;

namespace {

std::string point_to_string(const Point<2>& p) {
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ")";
  return s.str();
}

/// Collects structured patches of quadrilaterals and turns them into one coarse mesh.
class PatchMesh {
public:
  /// Adds an nx by ny grid over the bilinear quadrilateral with corners p00 (s = 0, t = 0),
  /// p10 (s = 1, t = 0), p01 (s = 0, t = 1), p11; its cells are oriented positively whatever
  /// the orientation of the corners.
  void add_patch(Point<2> p00, Point<2> p10, Point<2> p01, Point<2> p11, unsigned int nx,
                 unsigned int ny) {
    const Tensor<1, 2> a = p10 - p00, b = p01 - p00;
    if (a[0] * b[1] - a[1] * b[0] < 0) {
      std::swap(p10, p01);
      std::swap(nx, ny);
    }
    const unsigned int base = vertices_.size();
    for (unsigned int j = 0; j <= ny; ++j)
      for (unsigned int i = 0; i <= nx; ++i) {
        const double s = static_cast<double>(i) / nx, t = static_cast<double>(j) / ny;
        vertices_.push_back(Point<2>((1 - s) * (1 - t) * p00 + s * (1 - t) * p10 +
                                     (1 - s) * t * p01 + s * t * p11));
      }
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i) {
        CellData<2> cell;
        const unsigned int v = base + j * (nx + 1) + i;
        cell.vertices = {v, v + 1, v + nx + 1, v + nx + 2};
        cell.material_id = 0;
        cells_.push_back(cell);
      }
  }

  /// Merges the vertices that patches share (closer than `tolerance` in each coordinate) and
  /// creates the coarse mesh.
  void create(Triangulation<2>& tria, const double tolerance) {
    SubCellData subcell_data;
    std::vector<unsigned int> considered_vertices;
    GridTools::delete_duplicated_vertices(vertices_, cells_, subcell_data, considered_vertices,
                                          tolerance);
    GridTools::consistently_order_cells(cells_);
    tria.create_triangulation(vertices_, cells_, subcell_data);
  }

private:
  std::vector<Point<2>> vertices_;
  std::vector<CellData<2>> cells_;
};

unsigned int cells_for(const double length, const double cell_size) {
  return std::max(1u, static_cast<unsigned int>(std::ceil(length / cell_size - 1e-9)));
}

void check_beam_arguments(const char* what, const double L, const double t, const unsigned int n_x,
                          const unsigned int n_y) {
  if (!(L > 0) || !(t > 0) || n_x == 0 || n_y == 0)
    throw InputError(std::string(what) + ": the length (" + format_real(L) + " m) and depth (" +
                     format_real(t) + " m) must be positive and the cell counts (" +
                     std::to_string(n_x) + ", " + std::to_string(n_y) + ") at least 1.");
}

} // namespace

void make_cantilever(Triangulation<2>& tria, const double L, const double D, const unsigned int n_x,
                     const unsigned int n_y) {
  check_beam_arguments("make_cantilever", L, D, n_x, n_y);
  // colorize = true: ids 0 (x = 0), 1 (x = L), 2 (y = -D/2), 3 (y = D/2).
  GridGenerator::subdivided_hyper_rectangle(tria, {n_x, n_y}, Point<2>(0.0, -D / 2),
                                            Point<2>(L, D / 2), true);
}

void make_plate_strip(Triangulation<2>& tria, const double L, const double t,
                      const unsigned int n_x, const unsigned int n_y) {
  check_beam_arguments("make_plate_strip", L, t, n_x, n_y);
  GridGenerator::subdivided_hyper_rectangle(tria, {n_x, n_y}, Point<2>(0.0, -t / 2),
                                            Point<2>(L, t / 2), true);
}

void make_caisson_wall(Triangulation<2>& tria, const CaissonWallGeometry& g) {
  g.check();
  const double x_o = g.x_outer, x_i = g.x_inner(), H = g.height, w = g.tip_width;
  const bool has_bevel = w < g.thickness;
  const double h_b = has_bevel ? g.bevel_height() : 0.0;
  const unsigned int k = cells_for(g.thickness / 2, g.cell_size);

  PatchMesh mesh;
  // The shaft above the bevel: 2k cells across.
  mesh.add_patch(Point<2>(x_i, h_b), Point<2>(x_o, h_b), Point<2>(x_i, H), Point<2>(x_o, H), 2 * k,
                 cells_for(H - h_b, g.cell_size));
  if (has_bevel && w == 0.0) {
    // Sharp tip: the triangle tip A, outer corner B, inner corner C in three quadrilaterals
    // through the centroid G and the side midpoints; each k x k, so that the triangle's top
    // side B-C has the shaft's 2k cells.
    const Point<2> A(x_o, 0.0), B(x_o, h_b), C(x_i, h_b);
    const Point<2> m_AB = 0.5 * (A + B), m_BC = 0.5 * (B + C), m_CA = 0.5 * (C + A);
    const Point<2> G = (A + B + C) / 3.0;
    mesh.add_patch(A, m_AB, m_CA, G, k, k);
    mesh.add_patch(B, m_BC, m_AB, G, k, k);
    mesh.add_patch(C, m_CA, m_BC, G, k, k);
  } else if (has_bevel) {
    // Flat tip: the trapezoid under the shaft as one patch.
    mesh.add_patch(Point<2>(x_o - w, 0.0), Point<2>(x_o, 0.0), Point<2>(x_i, h_b),
                   Point<2>(x_o, h_b), 2 * k, cells_for(h_b, g.cell_size));
  }
  mesh.create(tria, 1e-6 * g.cell_size / k);
  set_caisson_wall_boundary_ids(tria, g);
}

void set_caisson_wall_boundary_ids(Triangulation<2>& tria, const CaissonWallGeometry& g) {
  const double x_o = g.x_outer, x_i = g.x_inner(), H = g.height, w = g.tip_width;
  const bool has_bevel = w < g.thickness;
  const double h_b = has_bevel ? g.bevel_height() : 0.0;
  const double tol = 1e-8 * (g.height + g.thickness);
  // The bevel from the tip's inner end P = (x_o - w, 0) to the inner corner C = (x_i, h_b).
  const Point<2> P(x_o - w, 0.0), C(x_i, h_b);
  const Tensor<1, 2> along = (C - P) / (C - P).norm();
  const auto off_bevel = [&](const Point<2>& p) {
    const Tensor<1, 2> d = p - P;
    return std::abs(d[0] * along[1] - d[1] * along[0]);
  };

  for (const auto& cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary())
        continue;
      const Point<2> a = cell->face(f)->vertex(0), b = cell->face(f)->vertex(1);
      const auto both = [&](const auto& test) { return test(a) && test(b); };
      types::boundary_id id;
      if (both([&](const Point<2>& p) { return std::abs(p[0] - x_o) < tol; }))
        id = 0;
      else if (both([&](const Point<2>& p) { return std::abs(p[1] - H) < tol; }))
        id = 4;
      else if (both([&](const Point<2>& p) { return std::abs(p[1]) < tol; }))
        id = 3;
      else if (both([&](const Point<2>& p) {
                 return std::abs(p[0] - x_i) < tol && p[1] > h_b - tol;
               }))
        id = 1;
      else if (has_bevel && both([&](const Point<2>& p) {
                 return off_bevel(p) < tol && p[1] > -tol && p[1] < h_b + tol;
               }))
        id = 2;
      else
        throw InputError("The mesh does not fit the caisson wall geometry: the boundary face " +
                         point_to_string(a) + " - " + point_to_string(b) +
                         " lies on none of its faces (outer, inner, bevel, tip, top).");
      cell->face(f)->set_boundary_id(id);
    }
}

void read_gmsh(Triangulation<2>& tria, const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError("Cannot open the Gmsh mesh '" + path + "'.");
  GridIn<2> grid_in;
  grid_in.attach_triangulation(tria);
  try {
    grid_in.read_msh(in);
  } catch (const ExceptionBase& e) {
    throw InputError("Cannot read the Gmsh mesh '" + path + "': " + e.get_exc_name());
  }
}

} // namespace caisson::fem
