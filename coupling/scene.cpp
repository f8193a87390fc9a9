#include "coupling/scene.hpp"

namespace pulvis::coupling {

Scene load_scene(const std::string& file, const std::vector<std::string>& overrides, bool insert) {
  SceneNode root = SceneNode::load_file(file);
  if (!root.is_map()) root.fail("", "a scene file is a map of sections (domain, materials, ...)");
  for (const auto& o : overrides) root.apply_override(o);
  Scene scene;
  scene.file = file;
  (void)root.integer("pulvis", 1, 1, 1);  // format version
  scene.dem = dem::read_dem_scene(root, insert);
  root.finish();
  return scene;
}

} // namespace pulvis::coupling
