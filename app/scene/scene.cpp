#include "app/scene/scene.hpp"

#include "base/log.hpp"
#include "base/resources.hpp"

#include <algorithm>
#include <cmath>

#ifdef PULVIS_HAVE_DEALII
#include "fem/scene_reader.hpp"
#include "fem/substrate.hpp"
#endif

namespace pulvis::app {

namespace {
/// The `coupling` section of a scene with particles and a substrate (plate_exchange.hpp).
void read_coupling(const SceneNode& root, Scene& scene) {
  const auto  c    = root.child("coupling");
  const auto& dem  = scene.dem;
  const auto  name = c.text("wall");
  if (!dem.settings.heat.enabled)
    c.fail("wall", "coupling particles with a substrate needs a `heat` section");
  std::size_t k = 0;
  while (k < dem.walls.size() && dem.walls[k].name() != name)
    ++k;
  if (k == dem.walls.size())
    c.fail("wall", "no wall of that name");
  const auto* plane = std::get_if<dem::PlaneGeometry>(&dem.walls[k].geometry());
#ifdef PULVIS_HAVE_DEALII
  const double top = scene.substrate->mesh.upper.z;
#else
  const double top = 0;
#endif
  if (!plane || std::abs(plane->normal.z - 1) > 1e-12 || std::abs(plane->point.z - top) > 1e-12)
    c.fail("wall", fmt::format("must be a plane wall with normal [0, 0, 1] at the substrate's top "
                               "surface z = {:g}",
                               top));
#ifdef PULVIS_HAVE_DEALII
  // Contacts beyond the substrate's top surface would be clamped to its edge and still exchange
  // heat: the top must cover the particles' domain across x and y (boxes; a Gmsh mesh is
  // trusted to).
  const auto& mesh = scene.substrate->mesh;
  if (mesh.source == fem::MeshSource::boxes)
    for (int d = 0; d < 2; ++d)
      if (mesh.lower[d] > dem.settings.domain.lower[d] + 1e-12 ||
          mesh.upper[d] < dem.settings.domain.upper[d] - 1e-12)
        c.fail("wall", fmt::format("the substrate's top [{:g}, {:g}] along {} does not cover the "
                                   "particles' domain [{:g}, {:g}]: particles beyond it would "
                                   "exchange heat with its edge; enlarge substrate.mesh",
                                   mesh.lower[d], mesh.upper[d], "xy"[d],
                                   dem.settings.domain.lower[d], dem.settings.domain.upper[d]));
  // The powder's heat goes into the substrate through its coupled top: without one it would go
  // nowhere the substrate's account sees.
  const bool coupled_top =
      std::any_of(scene.substrate->boundaries.begin(), scene.substrate->boundaries.end(),
                  [](const fem::BoundaryCondition& b) { return b.coupled; });
  if (!coupled_top)
    c.fail("wall", "the substrate has no `coupled` boundary: give its top `type: coupled` (the "
                   "surface the powder's heat enters by)");
#endif
  if (dem.walls[k].thermal.mode != dem::WallThermal::Mode::adiabatic)
    c.fail("wall",
           "the coupled wall takes its temperature from the substrate: remove its `temperature`");
  if (dem.settings.materials[dem.walls[k].material()].thermal_conductivity <= 0)
    c.fail("wall", "the coupled wall's material needs a thermal_conductivity");
  scene.coupled_wall = k;
  auto& m            = scene.macro_step_choice;
  m.automatic        = !c.has("macro_step") || c.text("macro_step") == "auto";
  if (!m.automatic)
    m.seconds = c.number("macro_step", Range::positive());
  m.fraction   = c.number("macro_step_fraction", 0.1, Range{0.0, 1.0, true, false});
  auto& o      = scene.coupling;
  o.scheme     = c.choice("scheme", {"explicit", "implicit"}, "explicit") == "implicit"
                     ? CouplingScheme::implicit
                     : CouplingScheme::explicit_staggered;
  o.relaxation = c.choice("relaxation", {"aitken", "constant"}, "aitken") == "aitken"
                     ? Relaxation::aitken
                     : Relaxation::constant;
  // 0: the optimal factor 1 / (1 + rho) of the stability estimate (resolve_coupling).
  o.omega = c.has("relaxation_factor") ? c.number("relaxation_factor", Range{0.0, 1.0, true, false})
                                       : 0.0;
  o.tolerance          = c.number("tolerance", 1e-6, Range::positive());
  o.max_iterations     = int(c.integer("max_iterations", 30, 1, 1000));
  o.record_limit_bytes = c.number("record_limit", 4e9, Range::positive());
  if (o.scheme == CouplingScheme::explicit_staggered)
    for (const char* key :
         {"relaxation", "relaxation_factor", "tolerance", "max_iterations", "record_limit"})
      if (c.has(key))
        log_warn("{}: coupling.{} applies to scheme: implicit only; ignored with explicit",
                 c.where(), key);
  c.finish();
}
} // namespace

Scene load_scene(const std::string& file, const std::vector<std::string>& overrides, bool insert) {
  SceneNode root = SceneNode::load_file(file);
  if (!root.is_map())
    root.fail("", "a scene file is a map of sections (domain, materials, ...)");
  for (const auto& o : overrides)
    root.apply_override(o);
  Scene scene;
  scene.file      = file;
  scene.overrides = overrides;
  scene.keys      = root.flatten();
  (void)root.integer("pulvis", 1, 1, 1); // format version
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
  if (scene.has_particles) {
    auto description = dem::parse_dem_scene(root);
    if (root.has("build")) {
#ifdef PULVIS_HAVE_DEALII
      fem::SubstrateSettings* substrate = scene.substrate ? &*scene.substrate : nullptr;
#else
      fem::SubstrateSettings* substrate = nullptr; // refused above: no substrate in this build
#endif
      scene.build =
          read_build(root.child("build"), description.scene, description.sources, substrate);
    }
    scene.dem =
        insert ? dem::build_dem_scene(std::move(description)) : std::move(description.scene);
    scene.t_end = scene.dem.t_end;
    if (scene.has_substrate)
      read_coupling(root, scene);
    if (root.has("analysis"))
      scene.analysis = read_analysis(root.child("analysis"), scene.dem.settings.domain);
  } else {
    const auto time = root.child("time");
    scene.t_end     = time.number("end", Range::positive());
#ifdef PULVIS_HAVE_DEALII
    if (!(scene.substrate->time_step > 0)) {
      const auto sub = root.child("substrate");
      if (sub.has("time"))
        sub.child("time").fail("step", "a substrate alone needs a step > 0 [s]");
      sub.fail("time", "a substrate alone needs time: {step: ...} (> 0) [s]");
    }
    if (const double step = scene.substrate->time_step; step > 0 && scene.t_end / step > kMaxSteps)
      root.child("substrate")
          .child("time")
          .fail("step",
                fmt::format("{:.3g} steps to reach t = {:g} s: more than the {:g} steps a run "
                            "may take",
                            scene.t_end / step, scene.t_end, kMaxSteps));
#endif
    time.finish();
  }
  root.finish();
#ifdef PULVIS_HAVE_DEALII
  if (scene.has_particles && scene.has_substrate)
    resolve_coupling(scene, fem::substrate_info(*scene.substrate));
#endif
  return scene;
}

} // namespace pulvis::app
