#pragma once
/// @file
/// A small mesh written beside the particles at each output time (sph/io/particle_output.h):
/// a structure's outline (line cells) or its finite-element mesh (quadrilaterals), in the world
/// frame, with fields on its points or cells.  The flat-array contract between the structure
/// side (coupling/, fem/) and the particle output (sph/io/), like common/interface_data.h;
/// deal.II-free.  Layout of the files: docs/output.md.

#include <cstddef>
#include <string>
#include <vector>

#include "common/interface_data.h"

namespace caisson {

/// An unstructured 2D mesh of one cell type with named point and cell fields.
struct OutputMesh {
  /// The cell type: two-node lines (an outline) or four-node quadrilaterals
  /// (counter-clockwise).
  enum class CellType { line, quadrilateral };

  /// One field: `components` values per point (cell = false) or per cell (cell = true); 1 (a
  /// scalar), 3 (a vector, z = 0 in 2D) or 9 (a 3x3 tensor, row major).
  struct Field {
    std::string name;
    int components = 1;
    bool cell = false;
    std::vector<double> values; ///< components per point (or cell), point (cell) after point
  };

  std::string name;                    ///< the block name in the output ("caisson")
  CellType cell_type = CellType::line; ///< line or quadrilateral
  std::vector<double> points;          ///< x, y per point, world frame [m]
  std::vector<int> connectivity;       ///< nodes_per_cell() point indices per cell
  std::vector<Field> fields;           ///< the point and cell fields

  /// 2 (line) or 4 (quadrilateral).
  int nodes_per_cell() const { return cell_type == CellType::line ? 2 : 4; }
  std::size_t n_points() const { return points.size() / 2; }
  std::size_t n_cells() const {
    return connectivity.size() / static_cast<std::size_t>(nodes_per_cell());
  }
  /// Throws std::invalid_argument naming the mesh unless the name is a plain word (letters,
  /// digits, '_'), the arrays fit together (2 coordinates per point, whole cells, indices in
  /// range, components 1, 3 or 9, values per point or cell) and the field names are unique.
  void check() const;
};

/// The outline of a contact surface as a mesh of line cells named `name`: the surface's
/// vertices and segments and, for an open surface, one more segment from its last vertex back
/// to its first, so that the outline is closed (the top of the caisson wall).  Point field
/// `velocity` (the vertex velocities, 3 components) and cell fields `normal` (the outward unit
/// normal, 3 components; the closing segment's is its right-hand normal, outward for an outline
/// with the structure on the left) and `boundary_id` (the segment's boundary id from the
/// polyline, -1 for the closing segment or where the surface has none).
OutputMesh outline_mesh(const std::string& name, const ContactSurface& surface);

} // namespace caisson
