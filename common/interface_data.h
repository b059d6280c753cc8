#pragma once
/// @file
/// The coupling contract between a structure solver (fem/) and the particle solver (sph/), as
/// flat arrays in the preCICE layout (x0, y0, x1, y1, ... for dim = 2).  Neither side includes
/// the other; coupling/ maps between them.  All positions are in the *reference* configuration
/// of the structure's own frame unless a field says otherwise.
///
/// Preconditions every producer guarantees (and every consumer may assert):
///  - `points.size() == dim * n`, `normals.size() == dim * n`, `weights.size() == n`, ...
///  - normals are outward unit normals of the structure;
///  - quadrature points of one face are contiguous and faces are numbered 0..n_faces-1.

#include <cstddef>
#include <vector>

namespace caisson {

/// The quadrature points of the structure's coupling boundary.  A traction t_q given at every
/// point q is the load  sum_q t_q * weights[q]  (weights are JxW: length in 2D, area in 3D).
struct InterfaceQuadrature {
  int dim = 2;
  std::vector<double> points;   ///< position of each quadrature point, dim per point [m]
  std::vector<double> normals;  ///< outward unit normal at each point, dim per point
  std::vector<double> weights;  ///< JxW of each point [m^(dim-1)]
  std::vector<int> face;        ///< index of the boundary face that holds the point
  std::vector<int> boundary_id; ///< boundary id of that face (see the producer's docs)

  std::size_t size() const { return weights.size(); }
};

/// The coupling boundary as a polyline (2D) through the support points of the boundary faces,
/// ordered along the boundary.  A structure solver reports displacements and velocities at
/// these vertices; the particle side sees the deformed polyline as its contact surface.
struct InterfacePolyline {
  int dim = 2;
  std::vector<double> points;           ///< vertices, dim per vertex, reference configuration [m]
  std::vector<int> segment_boundary_id; ///< boundary id of segment k = (vertex k, vertex k+1)
  bool closed = true;                   ///< whether the last vertex connects back to the first

  std::size_t n_vertices() const {
    return dim > 0 ? points.size() / static_cast<std::size_t>(dim) : 0;
  }
  std::size_t n_segments() const {
    const std::size_t n = n_vertices();
    return n < 2 ? 0 : (closed ? n : n - 1);
  }
};

} // namespace caisson
