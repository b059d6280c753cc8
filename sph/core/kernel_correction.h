#pragma once
/// @file
/// Kernel gradient correction (Bonet & Lok 1999; Randles & Libersky 1996):
///   grad W -> L_a grad W,   L_a = M_a^-1,   M_a = sum_b V_b x_ba (x) grad_a W_ab,
/// which makes the SPH gradient of any linear field exact.  M_a is summed over every phase the
/// particle sees (its own, the walls, ...), one add_correction_moments() call per phase, and
/// inverted by invert_correction().  Near a free surface M_a loses rank; there the plain
/// gradient is kept (det M_a below a threshold).

#include <vector>

#include "sph/core/kernel.h"
#include "sph/core/neighbour_search.h"
#include "sph/core/occluder.h"

namespace caisson::sph {

/// Adds sum_b V_b x_ba (x) grad_a W_ab over the particles b of `source` (volumes
/// `volume[b]`) to m[a] for every query position x[a].
template <int dim>
void add_correction_moments(std::vector<Mat<dim>>& m, const std::vector<Vec<dim>>& x,
                            const CellGrid<dim>& grid, const CellList<dim>& source,
                            const double* volume, const WendlandC2<dim>& kernel,
                            const Visibility<dim>& visibility = {});

/// Replaces every M_a by its inverse where det M_a > min_det, by the identity elsewhere.
template <int dim>
void invert_correction(std::vector<Mat<dim>>& m, double min_det = 0.25);

} // namespace caisson::sph
