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

/// The smallest kernel completeness sum_b V_b W_ab (self included) of a particle next to a
/// structure for the renormalised continuity equation (Contact/near_structure_density =
/// corrected_continuity, in the water and the soil models): a particle dx/2 from a flat wall
/// keeps ~0.7 of its support (h = 1.3-1.41 dx), one in the corner of the wall and a free surface
/// ~0.35; there M_a is ill-conditioned and the plain continuity sum is kept.
constexpr double kMinCorrectedSupport = 0.5;

/// Adds sum_b V_b x_ba (x) grad_a W_ab over the particles b of `source` (volumes
/// `volume[b]`) to m[a] for every query position x[a].
template <int dim>
void add_correction_moments(std::vector<Mat<dim>>& m, const std::vector<Vec<dim>>& x,
                            const CellGrid<dim>& grid, const CellList<dim>& source,
                            const double* volume, const WendlandC2<dim>& kernel,
                            const Visibility<dim>& visibility = {});

/// The default det M_a below which invert_correction keeps the plain gradient.
constexpr double kCorrectionMinDeterminant = 0.25;

/// One neighbour's term of M_a: V_b x_ba (x) grad_a W_ab = -(V_b F) x_ab x_ab^T, given V_b F.
template <int dim>
Mat<dim> correction_moment(double volume_f, const Vec<dim>& xab) {
  return -(volume_f * (xab * xab.transpose()));
}

/// L_a from the summed M_a: its inverse where det M_a > min_det, the identity elsewhere.
template <int dim>
Mat<dim> inverted_correction(const Mat<dim>& m, double min_det = kCorrectionMinDeterminant) {
  return m.determinant() > min_det ? Mat<dim>(m.inverse()) : Mat<dim>::Identity();
}

/// Replaces every M_a by its inverse where det M_a > min_det, by the identity elsewhere.
template <int dim>
void invert_correction(std::vector<Mat<dim>>& m, double min_det = kCorrectionMinDeterminant);

} // namespace caisson::sph
