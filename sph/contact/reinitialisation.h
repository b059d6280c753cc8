#pragma once
/// @file
/// Density re-initialisation next to the structure (the seed paper's eq 23): where the support
/// domain is truncated at the blade, the continuity equation of a particle loses neighbours and
/// its density drifts; every step the particles flagged near the structure get the Shepard
/// average of their visible neighbours of the same phase instead.

#include <cmath>
#include <functional>
#include <vector>

#include "sph/core/kernel.h"
#include "sph/core/neighbour_search.h"
#include "sph/core/occluder.h"

namespace caisson::sph {

/// Shepard re-initialisation (eq 23) of the particles flagged near the structure (p.near), over
/// their visible neighbours of the same phase; the half-level density moves by the same amount.
///
/// `porosity` (pore water of a mixture; null otherwise): the density is the apparent one,
/// rho = n rho~, and what is averaged is the intrinsic density rho~ (which sets the pressure):
///     rho_i = n_i sum_j (m_j / n_j) W_ij / sum_j (m_j / rho_j) W_ij.
/// A departure from eq 23 as written, which averages rho itself: averaging the apparent density
/// mixes the porosities, so next to the excavated well pore water at n = 0.4 beside free water
/// at n = 1 got an intrinsic density of ~1.75 rho0 (and the excess pore pressure under a
/// stationary blade grew).  With n = 1 both forms are eq 23.
///
/// `reference` (may be empty): a reference (intrinsic) density rho~_h(x), the hydrostatic one;
/// then what is averaged is the deviation from it,
///     rho~_i = rho~_h(x_i) + sum_j V_j (rho~_j - rho~_h(x_j)) W_ij / sum_j V_j W_ij.
/// A second departure from eq 23: near the blade and the free surface the support is one-sided,
/// and the Shepard average of a density that grows with depth takes the deeper neighbours'
/// value; repeated every step it pumped the pore water under the blade to ~40 kPa of excess
/// pressure while the blade was still 3 m above the soil (docs/caisson.md).  A hydrostatic
/// state is kept exactly; any other density field is filtered as before.
template <int dim, class Phase>
void reinitialise_density_near(Phase& p, const CellGrid<dim>& grid, const CellList<dim>& cells,
                               const WendlandC2<dim>& kernel, const std::vector<double>* porosity,
                               const std::function<double(const Vec<dim>&)>& reference = {}) {
  if (p.near.size() != p.size())
    return;
  const double* n_of = porosity && porosity->size() == p.size() ? porosity->data() : nullptr;
  const Visibility<dim> vis = visibility<dim>(p, p);
  std::vector<double> filtered(p.size(), 0.0);
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static)
  for (long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    filtered[i] = p.rho[i];
    if (!p.near[i])
      continue;
    double num = 0.0, den = 0.0;
    for_each_visible_neighbour(grid, cells, p.x[i], i, kernel.support2(), vis,
                               [&](int jj, const Vec<dim>& xij, double r2) {
                                 const auto j = static_cast<std::size_t>(jj);
                                 const double w = kernel.w(std::sqrt(r2));
                                 const double vj = p.m[j] / p.rho[j];
                                 // V_j rho~_j = m_j / n_j (the intrinsic density's mass)
                                 num += (n_of ? p.m[j] / n_of[j] : p.m[j]) * w;
                                 if (reference)
                                   num -= vj * reference(Vec<dim>(p.x[i] - xij)) * w;
                                 den += vj * w;
                               });
    if (den > 0)
      filtered[i] = (n_of ? n_of[i] : 1.0) * ((reference ? reference(p.x[i]) : 0.0) + num / den);
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.rho_half[i] += filtered[i] - p.rho[i];
    p.rho[i] = filtered[i];
  }
}

} // namespace caisson::sph
