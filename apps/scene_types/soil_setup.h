#pragma once
/// @file
/// Building blocks of soil scenes.

#include <vector>

#include "sph/solver/system.h"

namespace caisson::app {

/// Adds soil particles at `points` (spacing dx) at the soil model's dry density, mass rho dx^2.
void add_soil(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points, double dx);

/// Relative L2 error of a set of values against references: sqrt(sum (v - r)^2 / sum r^2).
double relative_l2(const std::vector<double>& values, const std::vector<double>& reference);

} // namespace caisson::app
