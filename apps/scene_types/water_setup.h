#pragma once
/// @file
/// Building blocks of water scenes: water particles initialised at hydrostatic pressure, and
/// wall dummy particles.

#include <functional>
#include <vector>

#include "sph/solver/system.h"

namespace caisson::app {

/// Adds water particles at `points` (spacing dx).  Their density is that of the weakly
/// compressible hydrostatic state below the water model's reference level
/// (WaterModel::hydrostatic_density), so a column starts in equilibrium even when the water is
/// strongly compressed (as with c_f = 30 m/s); their mass is rho dx^2.
void add_hydrostatic_water(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points,
                           double dx);

/// Adds wall dummy particles at `points` (volume dx^2) with the given slip condition and unit
/// normals (into the domain).
void add_walls(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points,
               const std::vector<sph::Vec<2>>& normals, double dx, sph::WallSlip slip);

/// The dummy layers of a tank whose inner region is [lower, upper] (open top), with their
/// normals; `slip(p)` picks the condition of each particle.
void add_tank_walls(sph::ParticleSystem<2>& sys, const sph::Vec<2>& lower,
                    const sph::Vec<2>& upper, double dx,
                    const std::function<sph::WallSlip(const sph::Vec<2>&)>& slip);

/// Number of dummy layers that cover the kernel support: ceil(2h/dx).
int wall_layers(const sph::ParticleSystem<2>& sys);

} // namespace caisson::app
