#pragma once
/// @file
/// Building blocks of water scenes: water particles initialised at hydrostatic pressure, and
/// wall dummy particles.

#include <vector>

#include "sph/solver/system.h"

namespace caisson::app {

/// Adds water particles at `points` (spacing dx).  Their density is that of the weakly
/// compressible hydrostatic state below the water model's reference level
/// (WaterModel::hydrostatic_density), so a column starts in equilibrium even when the water is
/// strongly compressed (as with c_f = 30 m/s); their mass is rho dx^2.
void add_hydrostatic_water(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points,
                           double dx);

/// Adds wall dummy particles at `points` (volume dx^2) with the given slip condition.
void add_walls(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points, double dx,
               sph::WallSlip slip);

/// Number of dummy layers that cover the kernel support: ceil(2h/dx).
int wall_layers(const sph::ParticleSystem<2>& sys);

} // namespace caisson::app
