#include "apps/scene_types/mixture_setup.h"

#include "apps/scene_types/soil_setup.h"

namespace caisson::app {

void declare_saturated(ParameterVisitor& v, sph::SoilParameters& soil, sph::WaterParameters& water,
                       sph::MixtureParameters& mixture) {
  {
    Section s(v, "Soil");
    soil.declare(v);
  }
  {
    Section s(v, "Water");
    water.declare(v);
  }
  {
    Section s(v, "Mixture");
    mixture.declare(v);
  }
}

void check_saturated_soil(const sph::SoilParameters& soil, const sph::MixtureParameters& mixture) {
  if (!(soil.porosity > 0))
    throw_out_of_range("Soil/porosity", soil.porosity, Range::open(0, 1), "-",
                       "a saturated soil needs pores");
  if (mixture.min_porosity >= soil.porosity)
    throw_out_of_range("Mixture/min_porosity", mixture.min_porosity, Range::open(0, soil.porosity),
                       "-",
                       "below the initial porosity Soil/porosity = " + format_real(soil.porosity));
}

void add_saturated_soil(sph::ParticleSystem<2>& sys, const std::vector<sph::Vec<2>>& points,
                        double dx) {
  add_soil(sys, points, dx);
  if (!sys.water)
    sys.water = std::make_unique<sph::WaterPhase<2>>();
  std::int64_t id = static_cast<std::int64_t>(sys.water->size());
  const double rho0 = sys.water_model->eos().rho0();
  for (const auto& p : points)
    sys.water->push_back(p, rho0 * dx * dx, rho0, id++);
}

double buoyant_vertical_stress(const sph::ParticleSystem<2>& sys, double soil_surface,
                               double depth) {
  const auto& sp = sys.soil_model->parameters();
  const double g = sys.gravity().norm();
  const double p_h = sys.water_model->hydrostatic_pressure(sph::Vec<2>(0.0, soil_surface - depth)) -
                     sys.water_model->hydrostatic_pressure(sph::Vec<2>(0.0, soil_surface));
  return (1.0 - sp.porosity) * (sp.grain_density * g * depth - p_h);
}

void initialise_saturated(sph::ParticleSystem<2>& sys, double dx, double soil_surface, double k0) {
  auto& w = *sys.water;
  w.resize_fields(true);
  sys.soil->resize_fields(true);
  if (sys.walls)
    sys.walls->resize_fields(true, true);
  sys.update_neighbours();
  sys.update_porosity();
  for (std::size_t a = 0; a < w.size(); ++a) {
    const double rho = w.n[a] * sys.water_model->hydrostatic_density(w.x[a]);
    w.rho[a] = w.rho_half[a] = rho;
    w.m[a] = rho * dx * dx;
  }
  sys.soil_model->set_geostatic_stress(
      *sys.soil, soil_surface,
      [&](double depth) { return buoyant_vertical_stress(sys, soil_surface, depth); }, k0);
  sys.initialise();
}

} // namespace caisson::app
