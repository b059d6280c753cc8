#include "apps/scene_types/soil_setup.h"

#include <cmath>

namespace caisson::app {

void add_soil(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points, double dx) {
  if (!sys.soil)
    sys.soil = std::make_unique<sph::SoilPhase<2>>();
  const double rho = sys.soil_model->parameters().dry_density();
  std::int64_t id = static_cast<std::int64_t>(sys.soil->size());
  for (const auto& p : points)
    sys.soil->push_back(p, rho * dx * dx, rho, id++);
  sys.soil->resize_fields();
  for (std::size_t k = 0; k < sys.soil->size(); ++k)
    sys.soil->x0[k] = sys.soil->x[k];
}

double relative_l2(const std::vector<double>& values, const std::vector<double>& reference) {
  double num = 0, den = 0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    num += (values[k] - reference[k]) * (values[k] - reference[k]);
    den += reference[k] * reference[k];
  }
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

} // namespace caisson::app
