#pragma once
/// @file
/// Coarse meshes of the structures, generated in code, and the reading of Gmsh meshes.
///
/// Every generator fills an empty Triangulation<2> (serial, parallel::shared or
/// parallel::distributed: the coarse mesh is the same on every process) with quadrilaterals
/// and sets the boundary ids documented below; refinement is left to the caller
/// (ElasticParameters::refinements).  Coordinates are in the structure's own frame [m].

#include <deal.II/grid/tria.h>

#include <string>

#include "fem/parameters.h"

namespace caisson::fem {

/// The cantilever [0, L] x [-D/2, D/2] with n_x by n_y cells.  Boundary ids: 0 the held end
/// x = 0, 1 the loaded end x = L, 2 the bottom y = -D/2, 3 the top y = D/2.
void make_cantilever(dealii::Triangulation<2>& tria, double L, double D, unsigned int n_x,
                     unsigned int n_y);

/// The plate strip (a beam in plane strain) [0, L] x [-t/2, t/2] with n_x by n_y cells.
/// Boundary ids: 0 the end x = 0, 1 the end x = L (both clamped for the clamped–clamped
/// strip), 2 the bottom y = -t/2, 3 the top y = t/2 (the loaded face).
void make_plate_strip(dealii::Triangulation<2>& tria, double L, double t, unsigned int n_x,
                      unsigned int n_y);

/// The half-model caisson wall section of CaissonWallGeometry (see its drawing): tip at y = 0,
/// top at y = height, outer face at x = x_outer.  Boundary ids: 0 outer face, 1 inner face,
/// 2 blade bevel, 3 tip flat (only if tip_width > 0), 4 top.  Material id 0.
///
/// The mesh: the shaft above the bevel (bevel_height <= y <= height) is a structured grid of
/// 2k cells across the thickness (k = ceil(thickness / (2 cell_size))) and
/// ceil((height - bevel_height) / cell_size) cells along the height.  The blade below it is
///  - for a sharp tip (tip_width = 0), the triangle tip / outer-face corner / inner-face corner,
///    split into three quadrilaterals through its centroid and the midpoints of its sides
///    (each quadrilateral is convex, its angles are those of the triangle or between them), each
///    quadrilateral with k x k cells, so the 2k cells of the triangle's top side match the shaft;
///  - for a flat tip (tip_width > 0), the trapezoid below the shaft as one structured patch of
///    2k cells across and ceil(bevel_height / cell_size) cells up (narrow tips give cells that
///    are thin across the tip);
///  - for tip_width = thickness, nothing: the shaft reaches y = 0 and its bottom is the tip.
/// Throws InputError if the geometry does not pass CaissonWallGeometry::check().
void make_caisson_wall(dealii::Triangulation<2>& tria, const CaissonWallGeometry& geometry);

/// Sets the boundary ids 0..4 of make_caisson_wall() on the boundary faces of `tria` by where
/// they lie (outer face, top, tip, inner face, bevel).  For a mesh read from a file that was
/// made for `geometry` (e.g. meshes/caisson_wall.geo); call it on the coarse mesh.  Throws
/// InputError if a boundary face lies on none of these lines (the mesh does not fit).
void set_caisson_wall_boundary_ids(dealii::Triangulation<2>& tria,
                                   const CaissonWallGeometry& geometry);

/// Reads a Gmsh mesh (.msh, format 2.2 or 4.1) into the empty `tria` with dealii::GridIn;
/// physical curve tags become boundary ids and physical surface tags material ids (faces
/// without a tag get boundary id 0).  Throws InputError if the file cannot be read.
void read_gmsh(dealii::Triangulation<2>& tria, const std::string& path);

} // namespace caisson::fem
