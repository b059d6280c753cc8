#pragma once
/// @file
/// Support-domain truncation at a structure (the seed paper's section 2.5, Figure 1): a particle
/// pair whose connecting segment crosses the structure does not interact.  The structure is a
/// closed polygon (the caisson wall section in 2D); the pair loops ask `blocked(x_i, x_j)` only
/// for pairs of particles that are both within a kernel support of the structure ("near";
/// a crossing pair always is), so the test costs nothing away from the structure.

#include <vector>

#include "sph/core/neighbour_search.h"
#include "sph/core/types.h"

namespace caisson::sph {

/// A closed polygon that blocks particle pairs (2D).
template <int dim>
class Occluder {
public:
  /// The polygon's vertices in order (closed: the last joins the first).  Nearly collinear
  /// consecutive edges are merged (deviation below `tolerance`), so that a finely subdivided or
  /// slightly deformed surface costs as little as its corners.
  void set_polygon(const std::vector<Vec<dim>>& vertices, double tolerance);

  /// Whether the segment a-b crosses the polygon's boundary or lies inside it.
  bool blocked(const Vec<dim>& a, const Vec<dim>& b) const;
  /// Whether x lies inside the polygon.
  bool inside(const Vec<dim>& x) const;
  /// Distance from x to the polygon's boundary.
  double distance(const Vec<dim>& x) const;

  const std::vector<Vec<dim>>& polygon() const { return polygon_; }
  bool empty() const { return polygon_.size() < 3; }

  /// Flags the points within `radius` of the polygon (or inside it).
  void mark_near(const std::vector<Vec<dim>>& x, double radius, std::vector<char>& near) const;

private:
  std::vector<Vec<dim>> polygon_;
  BoundingBox<dim> box_;
};

/// What a pair loop needs to skip the pairs the structure blocks: the occluder and the "near"
/// flags of the query and the source particles (any null: nothing is blocked).
template <int dim>
struct Visibility {
  const Occluder<dim>* occluder = nullptr;
  const char* query_near = nullptr;
  const char* source_near = nullptr;
};

/// The visibility between a query phase and a source phase (both ParticleArrays-like).
template <int dim, class Query, class Source>
Visibility<dim> visibility(const Query& query, const Source& source) {
  Visibility<dim> v;
  v.occluder = query.occluder;
  v.query_near = query.near.empty() ? nullptr : query.near.data();
  v.source_near = source.near.empty() ? nullptr : source.near.data();
  return v;
}

/// for_each_neighbour, skipping the neighbours the structure hides from particle i.
template <int dim, class F>
inline void for_each_visible_neighbour(const CellGrid<dim>& grid, const CellList<dim>& list,
                                       const Vec<dim>& xi, std::size_t i, double r2_max,
                                       const Visibility<dim>& vis, F&& f) {
  if (vis.occluder == nullptr || vis.query_near == nullptr || vis.source_near == nullptr ||
      !vis.query_near[i]) {
    for_each_neighbour(grid, list, xi, r2_max, f);
    return;
  }
  for_each_neighbour(grid, list, xi, r2_max, [&](int j, const Vec<dim>& d, double r2) {
    if (vis.source_near[j] && vis.occluder->blocked(xi, Vec<dim>(xi - d)))
      return;
    f(j, d, r2);
  });
}

} // namespace caisson::sph
