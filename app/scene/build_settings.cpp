#include "app/scene/build_settings.hpp"

#include "base/error.hpp"

#include <algorithm>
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

BuildSettings read_build(const SceneNode& node, dem::DemScene& scene,
                         const std::vector<dem::ParticleSource>& sources) {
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
  node.finish();

  // The schedule, in motion time: layer n's pass is the scene's, shifted by shift_n.
  std::vector<dem::MotionComponent> parts     = kept;
  const double                      pass_time = pass->stop - pass->start;
  const double                      v_vert    = b.speed;
  double                            shift     = 0;
  for (int n = 0; n < b.layers; ++n) {
    const double dose_t = n == 0 ? 0.0 : shift + pass->start - b.fall_time;
    b.dose_time.push_back(dose_t);
    b.spread_time.push_back(shift + pass->start);
    double t = shift + pass->start;
    parts.push_back(dem::LinearMotion{pass->velocity, t, t + pass_time});
    t += pass_time;
    parts.push_back(dem::LinearMotion{{0, 0, v_vert}, t, t + b.lift / v_vert});
    t += b.lift / v_vert;
    parts.push_back(dem::LinearMotion{{-dir * b.speed, 0, 0}, t, t + pass_time});
    t += pass_time;
    const double down = b.lift - b.layer_thickness;
    parts.push_back(dem::LinearMotion{{0, 0, -v_vert}, t, t + down / v_vert});
    t += down / v_vert + b.dwell;
    b.end = t;
    // The next dose falls while nothing moves; its pass starts fall_time after it.
    shift = t + b.fall_time - pass->start;
  }
  dem::Wall moved(it->name(), it->geometry(), it->material(), dem::WallMotion(std::move(parts)));
  moved.thermal = it->thermal; // its temperature, as the scene gave it
  *it           = std::move(moved);
  return b;
}

} // namespace pulvis::app
