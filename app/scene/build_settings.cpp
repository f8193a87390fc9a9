#include "app/scene/build_settings.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <variant>

namespace pulvis::app {

namespace {

/// The lowest point of the spreader over the plate z = 0 (its gap), from its shape.
double lowest_point(const dem::WallGeometry& g) {
  if (const auto* box = std::get_if<dem::BoxGeometry>(&g))
    return box->lower.z;
  if (const auto* c = std::get_if<dem::CylinderGeometry>(&g))
    return c->base.z - c->radius;
  return std::nan("");
}

} // namespace

dem::BoxGeometry part_box(const BuildPart& part, const dem::Domain& domain, double z) {
  // Across a periodic axis that the footprint spans whole, the box reaches beyond the period, so
  // that its sides there are never the nearest face of a particle.
  dem::BoxGeometry box{{part.x0, part.y0, std::min(z, part.plate_z) - 1e-3}, {part.x1, part.y1, z}};
  for (int a = 0; a < 2; ++a) {
    const double lo = a == 0 ? part.x0 : part.y0, hi = a == 0 ? part.x1 : part.y1;
    if (domain.periodic[a] && lo <= domain.lower[a] && hi >= domain.upper[a]) {
      box.lower[a] = domain.lower[a] - domain.length()[a];
      box.upper[a] = domain.upper[a] + domain.length()[a];
    }
  }
  return box;
}

namespace {

/// The plate: the first plane wall facing up that does not move.
const dem::Wall* plate_of(const SceneNode& node, const std::string& key,
                          const dem::DemScene& scene) {
  for (const auto& w : scene.walls)
    if (const auto* pl = std::get_if<dem::PlaneGeometry>(&w.geometry());
        pl && pl->normal == Vec3{0, 0, 1} && !w.motion().moves())
      return &w;
  node.fail(key, "this needs the plate: a plane wall with normal [0, 0, 1] that does not move");
}

/// `build.chamber`: the build area [x0, x1] between two walls whose tops follow the spreader's
/// gap, rising by t while the spreader comes down (`down`: the motion-time windows, one per layer
/// but the last): what holds the powder bed in a machine, whose platform lowers inside them.
/// The far wall's top may lie a drop below the gap (`overflow_drop`): over an edge flush with the
/// blade's lower face nothing yields, and a clump's sub-sphere wedged between the two faces is
/// squeezed without end (a sphere rolls ahead of the blade's front).
void add_chamber(const SceneNode& node, dem::DemScene& scene, const BuildSettings& b,
                 const std::vector<std::pair<double, double>>& down) {
  const auto  x   = node.numbers("x");
  const auto& dom = scene.settings.domain;
  if (x.size() != 2 || !(x[1] > x[0]))
    node.fail("x", "the build area's ends [x0, x1] in m, x1 > x0");
  if (!(x[0] > dom.lower.x && x[1] < dom.upper.x))
    node.fail("x", fmt::format("inside the domain's x extent ({:g}, {:g}) m: the walls lie "
                               "between the domain's ends and the build area's",
                               dom.lower.x, dom.upper.x));
  const double drop =
      node.number("overflow_drop", 0.0, Range{0.0, b.gap}); // the edge stays above the plate
  node.finish();
  const dem::Wall* plate = plate_of(node, "x", scene);
  const double     z0    = std::get<dem::PlaneGeometry>(plate->geometry()).point.z - 1e-3;
  const auto       mat   = plate->material();
  std::vector<dem::MotionComponent> rise;
  for (const auto& [t0, t1] : down)
    rise.push_back(dem::LinearMotion{{0, 0, b.layer_thickness / (t1 - t0)}, t0, t1});
  const double ly = dom.upper.y - dom.lower.y, lx = dom.upper.x - dom.lower.x;
  const Vec3   near_lo{dom.lower.x - lx, dom.lower.y - ly, z0},
      near_hi{x[0], dom.upper.y + ly, b.gap};
  const Vec3 far_lo{x[1], dom.lower.y - ly, z0},
      far_hi{dom.upper.x + lx, dom.upper.y + ly, b.gap - drop};
  scene.walls.emplace_back("chamber_near", dem::BoxGeometry{near_lo, near_hi}, mat,
                           dem::WallMotion(rise));
  scene.walls.emplace_back("chamber_far", dem::BoxGeometry{far_lo, far_hi}, mat,
                           dem::WallMotion(rise));
}

/// `build.part`: the footprint, the fusion temperature, the materials; adds the part's wall.
BuildPart read_part(const SceneNode& node, dem::DemScene& scene, const BuildSettings& b,
                    fem::SubstrateSettings* substrate) {
  BuildPart   part;
  const auto& dom   = scene.settings.domain;
  const auto  lower = node.numbers("lower"), upper = node.numbers("upper");
  if (lower.size() != 2)
    node.fail("lower", "the footprint's lower corner [x, y] in m");
  if (upper.size() != 2)
    node.fail("upper", "the footprint's upper corner [x, y] in m");
  part.x0 = lower[0], part.y0 = lower[1], part.x1 = upper[0], part.y1 = upper[1];
  if (!(part.x1 > part.x0) || !(part.y1 > part.y0))
    node.fail("upper", "must exceed lower along x and y");
  if (part.x0 < dom.lower.x || part.x1 > dom.upper.x || part.y0 < dom.lower.y ||
      part.y1 > dom.upper.y)
    node.fail("lower", fmt::format("the footprint [{:g}, {:g}] x [{:g}, {:g}] m must lie in the "
                                   "domain's x-y extent [{:g}, {:g}] x [{:g}, {:g}] m",
                                   part.x0, part.x1, part.y0, part.y1, dom.lower.x, dom.upper.x,
                                   dom.lower.y, dom.upper.y));
  const dem::Wall* plate = plate_of(node, "lower", scene);
  part.plate_z           = std::get<dem::PlaneGeometry>(plate->geometry()).point.z;
  if (!(b.gap > part.plate_z))
    node.fail("lower", "the spreader's first gap must lie above the plate");
  std::uint16_t material = plate->material();
  if (node.has("wall_material")) {
    const auto  name = node.text("wall_material");
    const auto& ms   = scene.settings.materials;
    const auto  it =
        std::find_if(ms.begin(), ms.end(), [&](const auto& m) { return m.name == name; });
    if (it == ms.end())
      node.fail("wall_material", fmt::format("no material named '{}' in materials", name));
    material = std::uint16_t(it - ms.begin());
  }
  if (substrate != nullptr) { // never in a build without deal.II: load_scene refuses one there
#ifdef PULVIS_HAVE_DEALII
    part.fusion_temperature = node.number("fusion_temperature", Range::positive());
    const auto name         = node.text("material");
    (void)substrate->material_index(name); // refuses an unknown name
    substrate->part = fem::PartGrowth{
        part.x0, part.x1, part.y0, part.y1, unsigned(b.layers), b.layer_thickness, name};
#endif
  } else if (node.has("fusion_temperature") || node.has("material")) {
    node.fail(node.has("material") ? "material" : "fusion_temperature",
              "the part's solid (its material and fusion temperature) lives in the substrate "
              "model: this scene has no `substrate`");
  }
  node.finish();
  part.wall = scene.walls.size();
  dem::Wall wall("part", part_box(part, dom, part.plate_z - 1e-3), material);
  wall.thermal = plate->thermal; // without a substrate the part conducts as the plate does
  scene.walls.push_back(std::move(wall));
  return part;
}

} // namespace

BuildSettings read_build(const SceneNode& node, dem::DemScene& scene,
                         const std::vector<dem::ParticleSource>& sources,
                         fem::SubstrateSettings*                 substrate) {
  BuildSettings b;
  b.layers               = int(node.integer("layers", 1, 1000));
  b.layer_thickness      = node.number("layer_thickness", Range::positive());
  const std::string name = node.text("spreader");
  const auto        it   = std::find_if(scene.walls.begin(), scene.walls.end(),
                                        [&](const dem::Wall& w) { return w.name() == name; });
  if (it == scene.walls.end())
    node.fail("spreader", fmt::format("no wall named '{}' in walls", name));
  b.spreader = std::size_t(it - scene.walls.begin());
  b.gap      = lowest_point(it->geometry());
  if (!std::isfinite(b.gap))
    node.fail("spreader", "the spreader is a box (a blade) or a cylinder (a roller)");
  // The scene's spreading pass: the spreader's one linear motion with a stop.
  const dem::LinearMotion*          pass = nullptr;
  std::vector<dem::MotionComponent> kept;
  for (const auto& part : it->motion().parts()) {
    if (const auto* lin = std::get_if<dem::LinearMotion>(&part)) {
      if (pass != nullptr || !std::isfinite(lin->stop) || lin->velocity.y != 0 ||
          lin->velocity.z != 0)
        node.fail("spreader", fmt::format("wall '{}' needs exactly one linear motion along x with "
                                          "a stop (the spreading pass the build repeats)",
                                          name));
      pass = lin;
    } else if (std::holds_alternative<dem::LoweringMotion>(part)) {
      node.fail("spreader", fmt::format("wall '{}' lowers: the build raises the spreader by the "
                                        "layer thickness itself",
                                        name));
    } else {
      kept.push_back(part); // a roller's rotation, a blade's vibration: as the scene gives them
    }
  }
  if (pass == nullptr)
    node.fail("spreader", fmt::format("wall '{}' has no linear motion with a stop: give its "
                                      "spreading pass (e.g. velocity [0.05, 0, 0], stop 0.11)",
                                      name));
  b.speed          = std::abs(pass->velocity.x);
  b.travel         = b.speed * (pass->stop - pass->start);
  const double dir = pass->velocity.x > 0 ? 1.0 : -1.0;
  b.lift           = node.number("lift", 5 * b.layer_thickness, Range::positive());
  if (b.lift <= b.layer_thickness)
    node.fail("lift", fmt::format("the lift ({:g} m) must exceed the layer thickness ({:g} m): "
                                  "the spreader returns above the layer it spread",
                                  b.lift, b.layer_thickness));
  b.dwell = node.number("dwell", 0.0, Range::non_negative());
  // The lift, the return and the way down happen above the powder: a machine makes them faster.
  b.return_speed = node.number("return_speed", b.speed, Range::positive());
  // Powder buried deeper than K layers is frozen (docs/build.md, "Frozen powder": what K costs and
  // changes, measured).
  b.freeze_depth = kDefaultFreezeDepth;
  if (node.has("freeze_depth")) {
    const SceneNode   v    = node.entry("freeze_depth");
    const std::string word = v.is_scalar() ? node.text("freeze_depth") : "";
    long              k    = 0;
    const auto [end, ec]   = std::from_chars(word.data(), word.data() + word.size(), k);
    if (word == "none")
      b.freeze_depth = 0;
    else if (ec == std::errc{} && end == word.data() + word.size() && k >= 1 && k <= 1000)
      b.freeze_depth = int(k);
    else
      node.fail("freeze_depth", fmt::format("'{}': a whole number of layers from 1 to 1000 (the "
                                            "powder deeper under the top is frozen), or none",
                                            v.is_scalar() ? word : v.as_yaml()));
  }

  // The dose: the first particles entry, a region fill.
  if (sources.empty() || sources[0].file_particles || !sources[0].body_file.empty())
    node.fail("layers", "a build doses the scene's first particles entry again each layer: it "
                        "must be a region fill (region with count or bulk_volume), not a file");
  b.dose              = sources[0];
  const double height = b.dose.fill.upper.z - b.dose.fill.lower.z;
  const double g      = std::abs(scene.settings.gravity.z);
  if (g <= 0)
    node.fail("layers", "a build needs gravity along -z (the doses fall onto the bed)");
  std::optional<SceneNode> dose;
  if (node.has("dose"))
    dose = node.child("dose");
  b.dose_factor = dose ? dose->number("factor", 1.0, Range::positive()) : 1.0;
  // Free fall from the region's top to its bottom, twice over: the dose lands and comes to rest.
  const double fall = 2 * std::sqrt(2 * height / g);
  b.fall_time       = dose ? dose->number("fall_time", fall, Range::non_negative()) : fall;
  if (dose)
    dose->finish();
  std::optional<SceneNode> part_node, chamber_node;
  if (node.has("part"))
    part_node = node.child("part");
  if (node.has("chamber"))
    chamber_node = node.child("chamber");
  node.finish();
  std::vector<std::pair<double, double>> down_windows; // the spreader's way down, all but the last

  // The schedule, in motion time: layer n's pass is the scene's, shifted by shift_n.
  std::vector<dem::MotionComponent> parts     = kept;
  const double                      pass_time = pass->stop - pass->start;
  const double                      v_back    = b.return_speed;
  double                            shift     = 0;
  for (int n = 0; n < b.layers; ++n) {
    const double dose_t = n == 0 ? 0.0 : shift + pass->start - b.fall_time;
    b.dose_time.push_back(dose_t);
    b.spread_time.push_back(shift + pass->start);
    double t = shift + pass->start;
    parts.push_back(dem::LinearMotion{pass->velocity, t, t + pass_time});
    t += pass_time;
    parts.push_back(dem::LinearMotion{{0, 0, v_back}, t, t + b.lift / v_back});
    t += b.lift / v_back;
    const double back = b.travel / v_back;
    parts.push_back(dem::LinearMotion{{-dir * v_back, 0, 0}, t, t + back});
    t += back;
    const double down = b.lift - b.layer_thickness;
    parts.push_back(dem::LinearMotion{{0, 0, -v_back}, t, t + down / v_back});
    if (n + 1 < b.layers)
      down_windows.emplace_back(t, t + down / v_back);
    t += down / v_back + b.dwell;
    b.end = t;
    // The next dose falls while nothing moves; its pass starts fall_time after it.
    shift = t + b.fall_time - pass->start;
  }
  dem::Wall moved(it->name(), it->geometry(), it->material(), dem::WallMotion(std::move(parts)));
  moved.thermal = it->thermal; // its temperature, as the scene gave it
  *it           = std::move(moved);
  if (part_node)
    b.part = read_part(*part_node, scene, b, substrate);
  if (chamber_node)
    add_chamber(*chamber_node, scene, b, down_windows);
  return b;
}

} // namespace pulvis::app
