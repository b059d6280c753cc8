#include "apps/scene_types/water_setup.h"

#include <cmath>

namespace caisson::app {

void add_hydrostatic_water(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points,
                           double dx) {
  if (!sys.water)
    sys.water = std::make_unique<sph::WaterPhase<2>>();
  std::int64_t id = static_cast<std::int64_t>(sys.water->size());
  for (const auto& p : points) {
    const double rho = sys.water_model->hydrostatic_density(p);
    sys.water->push_back(p, rho * dx * dx, rho, id++);
  }
}

void add_walls(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points, double dx,
               sph::WallSlip slip) {
  if (!sys.walls)
    sys.walls = std::make_unique<sph::WallPhase<2>>();
  std::int64_t id = static_cast<std::int64_t>(sys.walls->size());
  for (const auto& p : points)
    sys.walls->push_back(p, dx * dx, slip, id++);
}

int wall_layers(const sph::ParticleSystem<2>& sys) {
  return static_cast<int>(std::ceil(sys.kernel().support() / sys.dx() - 1e-9));
}

} // namespace caisson::app
