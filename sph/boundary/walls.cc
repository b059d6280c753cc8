#include "sph/boundary/walls.h"

#include <cmath>

#include "sph/water/water.h"

namespace caisson::sph {

const char* wall_slip_name(WallSlip slip) {
  switch (slip) {
  case WallSlip::no_slip:
    return "no_slip";
  case WallSlip::free_slip:
    return "free_slip";
  case WallSlip::friction:
    return "friction";
  case WallSlip::coulomb:
    return "coulomb";
  }
  return "?";
}

std::vector<std::pair<std::string, WallSlip>>
wall_slip_options(std::initializer_list<WallSlip> slips) {
  std::vector<std::pair<std::string, WallSlip>> options;
  for (WallSlip s : slips)
    options.emplace_back(wall_slip_name(s), s);
  return options;
}

template <int dim>
void extrapolate_water_to_walls(WallPhase<dim>& walls, const WaterPhase<dim>& water,
                                const CellGrid<dim>& grid, const CellList<dim>& water_cells,
                                const WendlandC2<dim>& kernel, const WaterModel<dim>& model) {
  const long n = static_cast<long>(walls.size());
  const Vec<dim> g = model.gravity();
  const auto& eos = model.eos();
#pragma omp parallel for schedule(static)
  for (long iw = 0; iw < n; ++iw) {
    const auto w = static_cast<std::size_t>(iw);
    double sum_w = 0.0, sum_pw = 0.0;
    Vec<dim> sum_rho_r = Vec<dim>::Zero();
    Vec<dim> sum_v = Vec<dim>::Zero();
    for_each_neighbour(grid, water_cells, walls.x[w], kernel.support2(),
                       [&](int jf, const Vec<dim>& xwf, double r2) {
                         const auto f = static_cast<std::size_t>(jf);
                         const double wk = kernel.w(std::sqrt(r2));
                         sum_w += wk;
                         sum_pw += water.p[f] * wk;
                         sum_rho_r += (water.intrinsic_density(f) * wk) * xwf;
                         sum_v += wk * water.v[f];
                       });
    double p = 0.0;
    Vec<dim> v_tilde = Vec<dim>::Zero();
    if (sum_w > 0.0) {
      // Fixed walls: a_w = 0.
      p = (sum_pw + g.dot(sum_rho_r)) / sum_w;
      v_tilde = sum_v / sum_w;
    }
    // Keep the dummy density physical (the EOS inverse needs p > -B).
    const double p_min = -0.9 * eos.b();
    if (p < p_min)
      p = p_min;
    // Intrinsic density and mass (the water's momentum terms use intrinsic quantities).
    const double rho_i = eos.density(p);
    walls.p[w] = p;
    walls.rho[w] = rho_i;
    walls.m[w] = rho_i * walls.volume[w];
    // the pair sum's pressure (WaterParameters::hydrostatic_split: the excess over p_h)
    const double p_pair =
        model.parameters().hydrostatic_split ? p - model.hydrostatic_pressure(walls.x[w]) : p;
    walls.p_rho2[w] = p_pair / (rho_i * rho_i);
    walls.c[w] = eos.sound_speed(rho_i);
    const bool no_slip = walls.slip[w] == static_cast<char>(WallSlip::no_slip);
    walls.v_visc[w] = no_slip ? Vec<dim>(2.0 * walls.v_wall[w] - v_tilde) : v_tilde;
    // The continuity equation: a slip wall's dummies slide with the water beside them (only the
    // normal motion is the wall's).  With the wall's own velocity there, the dummies' share of
    // the divergence of a flow along the wall was missing: a column four particles wide between
    // free-slip walls, compressed undrained, got 13% less density change than its strain, and
    // its pore pressure was low by as much (docs/validation.md).
    const Vec<dim>& n_w = walls.normal[w];
    walls.v_cont[w] =
        no_slip ? walls.v_wall[w] : Vec<dim>(v_tilde - (v_tilde - walls.v_wall[w]).dot(n_w) * n_w);
  }
}

template void extrapolate_water_to_walls(WallPhase<2>&, const WaterPhase<2>&, const CellGrid<2>&,
                                         const CellList<2>&, const WendlandC2<2>&,
                                         const WaterModel<2>&);
template void extrapolate_water_to_walls(WallPhase<3>&, const WaterPhase<3>&, const CellGrid<3>&,
                                         const CellList<3>&, const WendlandC2<3>&,
                                         const WaterModel<3>&);

} // namespace caisson::sph
