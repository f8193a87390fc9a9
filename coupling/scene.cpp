#include "coupling/scene.hpp"

#ifdef PULVIS_HAVE_DEALII
#include "fem/scene_reader.hpp"
#endif

namespace pulvis::coupling {

Scene load_scene(const std::string& file, const std::vector<std::string>& overrides, bool insert) {
  SceneNode root = SceneNode::load_file(file);
  if (!root.is_map()) root.fail("", "a scene file is a map of sections (domain, materials, ...)");
  for (const auto& o : overrides) root.apply_override(o);
  Scene scene;
  scene.file = file;
  (void)root.integer("pulvis", 1, 1, 1);  // format version
  scene.has_particles = root.has("particles");
  scene.has_substrate = root.has("substrate");
  if (!scene.has_particles && !scene.has_substrate)
    root.fail("particles", "a scene needs particles, a substrate, or both");
  if (scene.has_substrate) {
#ifdef PULVIS_HAVE_DEALII
    scene.substrate = fem::read_substrate(root.child("substrate"));
#else
    root.fail("substrate", "this build of pulvis has no substrate model (deal.II was not found "
                           "when it was built; ./setup.sh installs it)");
#endif
  }
  if (scene.has_particles && scene.has_substrate)
    root.fail("substrate", "this version runs particles alone or a substrate alone; the coupled "
                           "particle-substrate run comes with the coupling layer");
  if (scene.has_particles) {
    scene.dem   = dem::read_dem_scene(root, insert);
    scene.t_end = scene.dem.t_end;
  } else {
    const auto time = root.child("time");
    scene.t_end     = time.number("end", Range::positive());
    time.finish();
  }
  root.finish();
  return scene;
}

} // namespace pulvis::coupling
