#pragma once
/// @file
/// Building blocks of saturated-soil scenes: soil particles with co-located pore-water
/// particles, initialised in the hydrostatic / geostatic state under a water table.

#include <vector>

#include "sph/mixture/mixture.h"
#include "sph/soil/soil.h"
#include "sph/solver/system.h"

namespace caisson::app {

/// The cross-parameter checks of a saturated soil (InputError naming the key): Soil/porosity in
/// (0, 1) (a saturated soil needs pores), and Mixture/min_porosity, the lower bound of the
/// interpolated water porosity, below the initial porosity (a bound above it would replace the
/// porosity of the whole soil from the first step).
void check_saturated_soil(const sph::SoilParameters& soil, const sph::MixtureParameters& mixture);

/// Declares the sections Soil, Water and Mixture (in this order) of a saturated-soil scene.
void declare_saturated(ParameterVisitor& v, sph::SoilParameters& soil, sph::WaterParameters& water,
                       sph::MixtureParameters& mixture);

/// Adds soil particles at `points` and a water particle at each of them (densities and masses
/// of the water are set by initialise_saturated).
void add_saturated_soil(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points,
                        double dx);

/// Vertical effective stress at `depth` below the soil surface of a soil of initial porosity n0
/// and grain density rho~_s under weakly compressible water standing at or above the soil
/// surface:  sigma'_v = (1 - n0) (rho~_s g d - (p_h(d) - p_h(0))),  p_h the water's
/// hydrostatic pressure, which is (1 - n0)(rho~_s - rho~_f) g d for incompressible water.
double buoyant_vertical_stress(const sph::ParticleSystem<2>& sys, double soil_surface,
                               double depth);

/// Interpolates the porosity at every water particle (eq 15), sets each water particle's
/// apparent density n rho~_h (hydrostatic below the water model's reference level) and mass
/// (n rho~_h dx^2), sets the soil's geostatic effective stress (buoyant below the water table,
/// with K0), and initialises the system.  Pure-water particles (n = 1) are set the same way.
void initialise_saturated(sph::ParticleSystem<2>& sys, double dx, double soil_surface, double k0);

} // namespace caisson::app
