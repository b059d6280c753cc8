/// The registry of scene types.
#include "apps/scene.h"
#include "common/error.h"

namespace caisson::app {

std::unique_ptr<Scene> make_hydrostatic_scene();
std::unique_ptr<Scene> make_dam_break_scene();

std::vector<std::string> scene_types() {
  return {"hydrostatic", "dam_break"};
}

std::unique_ptr<Scene> make_scene(const std::string& type) {
  if (type == "hydrostatic")
    return make_hydrostatic_scene();
  if (type == "dam_break")
    return make_dam_break_scene();
  std::string list;
  for (const auto& t : scene_types())
    list += (list.empty() ? "" : ", ") + t;
  throw InputError("Parameter 'Scene/type' = '" + type + "' is not one of: " + list + ".");
}

} // namespace caisson::app
