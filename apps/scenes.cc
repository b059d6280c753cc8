/// The registry of scene types.
#include <functional>
#include <utility>

#include "apps/scene.h"
#include "common/error.h"

namespace caisson::app {

std::unique_ptr<Scene> make_hydrostatic_scene();
std::unique_ptr<Scene> make_dam_break_scene();
std::unique_ptr<Scene> make_geostatic_scene();
std::unique_ptr<Scene> make_column_collapse_scene();
std::unique_ptr<Scene> make_saturated_column_scene();
std::unique_ptr<Scene> make_consolidation_scene();
std::unique_ptr<Scene> make_footing_scene();
std::unique_ptr<Scene> make_earth_pressure_scene();
std::unique_ptr<Scene> make_cantilever_scene();
std::unique_ptr<Scene> make_elastic_plate_scene();
std::unique_ptr<Scene> make_caisson_scene();

namespace {
using Factory = std::unique_ptr<Scene> (*)();
const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> r = {
      {"caisson", make_caisson_scene},
      {"hydrostatic", make_hydrostatic_scene},
      {"dam_break", make_dam_break_scene},
      {"geostatic", make_geostatic_scene},
      {"column_collapse", make_column_collapse_scene},
      {"saturated_column", make_saturated_column_scene},
      {"consolidation", make_consolidation_scene},
      {"footing", make_footing_scene},
      {"earth_pressure", make_earth_pressure_scene},
      {"cantilever", make_cantilever_scene},
      {"elastic_plate", make_elastic_plate_scene},
  };
  return r;
}
} // namespace

std::vector<std::string> scene_types() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry())
    names.push_back(name);
  return names;
}

std::unique_ptr<Scene> make_scene(const std::string& type) {
  for (const auto& [name, factory] : registry())
    if (name == type)
      return factory();
  parse_choice("Scene/type", type, scene_types()); // throws the standard message
  return nullptr;
}

} // namespace caisson::app
