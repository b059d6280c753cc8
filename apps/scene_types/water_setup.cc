#include "apps/scene_types/water_setup.h"

#include <cmath>

#include "sph/core/lattice.h"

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

void add_walls(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points,
               const std::vector<sph::Vec<2>>& normals, double dx, sph::WallSlip slip) {
  if (!sys.walls)
    sys.walls = std::make_unique<sph::WallPhase<2>>();
  std::int64_t id = static_cast<std::int64_t>(sys.walls->size());
  for (std::size_t k = 0; k < points.size(); ++k)
    sys.walls->push_back(points[k], normals[k], dx * dx, slip, id++);
}

void add_tank_walls(sph::ParticleSystem<2>& sys, const sph::Vec<2>& lower,
                    const sph::Vec<2>& upper, double dx,
                    const std::function<sph::WallSlip(const sph::Vec<2>&)>& slip) {
  const auto points = sph::tank_walls<2>(lower, upper, dx, wall_layers(sys));
  const auto normals = sph::normals_towards_box<2>(points, lower, upper);
  if (!sys.walls)
    sys.walls = std::make_unique<sph::WallPhase<2>>();
  std::int64_t id = static_cast<std::int64_t>(sys.walls->size());
  for (std::size_t k = 0; k < points.size(); ++k)
    sys.walls->push_back(points[k], normals[k], dx * dx, slip(points[k]), id++);
}

int wall_layers(const sph::ParticleSystem<2>& sys) {
  return static_cast<int>(std::ceil(sys.kernel().support() / sys.dx() - 1e-9));
}

} // namespace caisson::app
