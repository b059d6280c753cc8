#pragma once
/// @file
/// Particle lattices for building scenes: a square (cubic) lattice of spacing dx filling a box,
/// and the dummy-particle layers of a rectangular tank.

#include <array>
#include <functional>
#include <vector>

#include "sph/core/types.h"

namespace caisson::sph {

/// Points (lower + (i + 1/2) dx) of the square lattice inside [lower, upper] (cell-centred:
/// each point owns a dx^dim cell of the box).  Points for which `keep` returns false are left
/// out.
template <int dim>
std::vector<Vec<dim>> lattice_in_box(const Vec<dim>& lower, const Vec<dim>& upper, double dx,
                                     const std::function<bool(const Vec<dim>&)>& keep = {});

/// The wall layers of a tank whose inner (fluid) region is [lower, upper]: every lattice point
/// of spacing dx (aligned with the inner lattice) within `layers * dx` outside the region, on
/// the bottom and the sides; the top is left open when `open_top` (the last coordinate is up).
template <int dim>
std::vector<Vec<dim>> tank_walls(const Vec<dim>& lower, const Vec<dim>& upper, double dx,
                                 int layers, bool open_top = true);

/// Unit normals of wall points outside the box [lower, upper], pointing into the box: the
/// direction from each point to its closest point of the box (diagonal at the corners).
template <int dim>
std::vector<Vec<dim>> normals_towards_box(const std::vector<Vec<dim>>& points,
                                          const Vec<dim>& lower, const Vec<dim>& upper);

} // namespace caisson::sph
