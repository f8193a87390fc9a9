// Scene validation: every bad input stops before the run with file:line, key, value and what is
// allowed (InputError, exit code 2 in the program).
#include "app/scene/scene.hpp"

#include "base/error.hpp"
#include "base/resources.hpp"
#include "base/scene_node.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace pulvis;

namespace {
const char* kGood = R"(pulvis: 1
domain:
  lower: [0, 0, 0]
  upper: [1.0e-3, 1.0e-3, 2.0e-3]
  periodic: [true, true, false]
materials:
  powder: {density: 1000, youngs_modulus: 1.0e6, poisson_ratio: 0.3, restitution: 0.5, restitution_diameter: 50e-6}
particles:
  - material: powder
    region: {lower: [0, 0, 0.1e-3], upper: [1.0e-3, 1.0e-3, 1.9e-3]}
    count: 50
    diameter: {distribution: constant, value: 50e-6}
walls:
  - {name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: powder}
time:
  end: 0.01
)";

std::string write_scene(const std::string& text, const std::string& name = "scene.yaml") {
  const auto dir = std::filesystem::temp_directory_path() / "pulvis_test_scene";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

/// The message of the InputError thrown when loading `text` with `overrides`.
std::string error_of(const std::string& text, std::vector<std::string> overrides = {}) {
  try {
    (void)app::load_scene(write_scene(text), overrides, false);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}
} // namespace

TEST(Scene, GoodSceneLoadsAndInserts) {
  const auto scene = app::load_scene(write_scene(kGood), {}, true);
  EXPECT_EQ(scene.dem.particles.n_local, 50u);
  EXPECT_GT(scene.dem.settings.dt, 0);
  EXPECT_LE(scene.dem.settings.dt, scene.dem.time_step.bound);
}

TEST(Scene, UnknownKeyNamesLineAndSuggestion) {
  const auto msg = error_of(replace(kGood, "poisson_ratio: 0.3", "poison_ratio: 0.3"));
  EXPECT_NE(msg.find("scene.yaml:7:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("materials.powder.poison_ratio"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'poisson_ratio'"), std::string::npos) << msg;
}

TEST(Scene, WrongTypeAndRange) {
  auto msg = error_of(replace(kGood, "density: 1000", "density: heavy"));
  EXPECT_NE(msg.find("materials.powder.density = heavy"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a number"), std::string::npos) << msg;
  msg = error_of(replace(kGood, "density: 1000", "density: -5"));
  EXPECT_NE(msg.find("must be a number in (0, 1e+06]"), std::string::npos) << msg;
  msg = error_of(replace(kGood, "value: 50e-6", "value: 0"));
  EXPECT_NE(msg.find("value = 0"), std::string::npos) << msg;
}

TEST(Scene, EmptyAndOverlappingRegions) {
  auto msg = error_of(
      replace(kGood, "upper: [1.0e-3, 1.0e-3, 1.9e-3]", "upper: [1.0e-3, 1.0e-3, 0.1e-3]"));
  EXPECT_NE(msg.find("region is empty"), std::string::npos) << msg;
  const std::string two = replace(kGood, "walls:", R"(  - material: powder
    region: {lower: [0, 0, 1.0e-3], upper: [1.0e-3, 1.0e-3, 1.5e-3]}
    count: 5
    diameter: {distribution: constant, value: 50e-6}
walls:)");
  msg                   = error_of(two);
  EXPECT_NE(msg.find("overlaps the region of an earlier"), std::string::npos) << msg;
  msg = error_of(replace(kGood, "point: [0, 0, 0]", "point: [0, 0, 0.5e-3]"));
  EXPECT_NE(msg.find("behind the plane wall 'floor'"), std::string::npos) << msg;
}

TEST(Scene, TimeStepAboveBoundIsRefusedWithTheBound) {
  const auto   scene = app::load_scene(write_scene(kGood), {}, false);
  const double bound = scene.dem.time_step.bound;
  const auto   msg   = error_of(kGood, {fmt::format("time.step={:g}", 1.5 * bound)});
  EXPECT_NE(msg.find("above the stable bound"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(set on the command line: --set time.step="), std::string::npos) << msg;
  EXPECT_NE(msg.find(fmt::format("{:.4g}", bound)), std::string::npos) << msg;
  EXPECT_NO_THROW((void)app::load_scene(write_scene(kGood),
                                        {fmt::format("time.step={:g}", 0.5 * bound)}, false));
}

// The automatic step is min(rayleigh_fraction t_R, t_c / steps_per_contact): where the contact
// time binds (a fraction of the Rayleigh time far above it), the step is t_c / N exactly; fewer
// than the refusal's 10 steps per contact are refused when read.
TEST(Scene, StepsPerContactSetsTheAutomaticStep) {
  const std::vector<std::string> contact_binds{"time.rayleigh_fraction=0.3"};
  auto                           with = [&](const std::string& n) {
    auto o = contact_binds;
    o.push_back("time.steps_per_contact=" + n);
    return o;
  };
  const auto  a  = app::load_scene(write_scene(kGood), with("30"), false);
  const auto  b  = app::load_scene(write_scene(kGood), with("12"), false);
  const auto& ta = a.dem.time_step;
  ASSERT_LT(ta.contact_time / 12, 0.3 * ta.rayleigh) << "the test needs the contact time to bind";
  EXPECT_DOUBLE_EQ(a.dem.settings.dt, ta.contact_time / 30);
  EXPECT_DOUBLE_EQ(b.dem.settings.dt, ta.contact_time / 12);
  EXPECT_DOUBLE_EQ(b.dem.time_step.contact_time, ta.contact_time) << "N changes the step only";
  EXPECT_LE(b.dem.settings.dt, b.dem.time_step.bound);
  const auto msg = error_of(kGood, with("9"));
  EXPECT_NE(msg.find("time.steps_per_contact = 9"), std::string::npos) << msg;
  EXPECT_NE(msg.find(">= 10"), std::string::npos) << msg;
}

TEST(Scene, UnknownMaterialAndChoice) {
  auto msg = error_of(replace(kGood, "- material: powder", "- material: powdr"));
  EXPECT_NE(msg.find("did you mean 'powder'"), std::string::npos) << msg;
  msg = error_of(replace(kGood, "type: plane", "type: plain"));
  EXPECT_NE(msg.find("must be one of plane, box, cylinder, mesh (did you mean 'plane'?)"),
            std::string::npos)
      << msg;
}

TEST(Scene, OverrideOfMissingPathAndBadSyntax) {
  auto msg = error_of(kGood, {"time.ends=3"});
  EXPECT_NE(msg.find("unknown key 'time.ends'"), std::string::npos) << msg;
  msg = error_of(kGood, {"noequals"});
  EXPECT_NE(msg.find("expected key.path=value"), std::string::npos) << msg;
}

// What YAML allows but a scene must not: each refused with the place, never silently ignored.
TEST(Scene, DuplicateKeysSecondDocumentsAndMisplacedLists) {
  auto msg = error_of(replace(kGood, "density: 1000,", "density: 1000, density: -5,"));
  EXPECT_NE(msg.find("scene.yaml:7:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("key 'materials.powder.density' appears twice"), std::string::npos) << msg;
  msg = error_of(
      replace(kGood, "particles:", "  powder: {density: 1, youngs_modulus: 1}\nparticles:"));
  EXPECT_NE(msg.find("key 'materials.powder' appears twice"), std::string::npos) << msg;
  msg = error_of(std::string(kGood) + "---\ntime: {end: 5}\n");
  EXPECT_NE(msg.find("a second YAML document begins here"), std::string::npos) << msg;
  msg = error_of(std::string(kGood) + "contact: [1, 2]\n");
  EXPECT_NE(msg.find("contact = [1, 2]: expected a map of keys"), std::string::npos) << msg;
  msg = error_of(replace(kGood, "  lower: [0, 0, 0]\n", ""));
  EXPECT_NE(msg.find("domain.lower: required: a list of numbers"), std::string::npos) << msg;
}

TEST(Scene, OverridesIntoListsAndValues) {
  auto msg = error_of(kGood, {"particles.x=1"});
  EXPECT_NE(msg.find("'particles' is a list, so 'x' must be an index (0 to 0)"), std::string::npos)
      << msg;
  msg = error_of(kGood, {"particles.3.count=1"});
  EXPECT_NE(msg.find("index 3 is past the end of 'particles', a list of 1"), std::string::npos)
      << msg;
  msg = error_of(kGood, {"time.end.x=1"});
  EXPECT_NE(msg.find("'time.end' is a value (0.01), not a section"), std::string::npos) << msg;
  msg = error_of(kGood, {"particles.0.count=-1"});
  EXPECT_NE(msg.find("(set on the command line: --set particles.0.count=...)"), std::string::npos)
      << msg;
  msg = error_of(kGood, {"a.b.c=1"});
  EXPECT_NE(msg.find("--set a.b.c=...: unknown key 'a'"), std::string::npos) << msg;
}

// Absurd sizes are refused with the numbers before anything is allocated.
TEST(Scene, WhatCannotFitOrFinishIsRefused) {
  auto msg = error_of(kGood, {"time.end=1e300"});
  EXPECT_NE(msg.find("steps a run may take"), std::string::npos) << msg;
  // 1e8 particles need about 60 GB (estimate_memory): more than machines of up to 64 GB have.
  if (physical_memory_bytes() < 6.4e10) {
    msg = error_of(kGood, {"particles.0.count=100000000", "domain.upper=[1, 1, 2]",
                           "particles.0.region.upper=[1, 1, 1.9]"});
    EXPECT_NE(msg.find("GB of memory"), std::string::npos) << msg;
  }
  msg = error_of(kGood, {"domain.upper=[1.0e-4, 1.0e-3, 2.0e-3]",
                         "particles.0.region.upper=[1.0e-4, 1.0e-3, 1.9e-3]"});
  EXPECT_NE(msg.find("below twice the interaction range"), std::string::npos) << msg;
}

TEST(Scene, DidYouMean) {
  EXPECT_EQ(did_you_mean("frction", {"friction", "density"}), "friction");
  EXPECT_EQ(did_you_mean("zzzzzz", {"friction", "density"}), "");
}

// A lowering motion ends after its duration; a `stop` on it would be ignored, so it is refused.
// And nested aliases that expand past kMaxSceneNodes are refused when read, not walked for ever.
TEST(Scene, LoweringStopAndAliasBombsAreRefused) {
  const std::string lowering =
      replace(kGood, "material: powder}\ntime:",
              "material: powder,\n     motion: [{type: lowering, depth: 1e-4, duration: 0.01, "
              "stop: 0.5}]}\ntime:");
  auto msg = error_of(lowering);
  EXPECT_NE(msg.find("walls[0].motion[0].stop"), std::string::npos) << msg;
  EXPECT_NE(msg.find("takes no stop"), std::string::npos) << msg;
  std::string bomb = "x0: &x0 lol\n";
  for (int k = 1; k <= 9; ++k) {
    bomb += fmt::format("x{}: &x{} [", k, k);
    for (int i = 0; i < 10; ++i)
      bomb += fmt::format("{}*x{}", i ? ", " : "", k - 1);
    bomb += "]\n";
  }
  msg = error_of(bomb + kGood);
  EXPECT_NE(msg.find("more than 1000000 YAML nodes"), std::string::npos) << msg;
  EXPECT_NE(msg.find("scene.yaml:"), std::string::npos) << msg;
}

// Analysis windows outside the domain measure nothing: refused with the key and the domain's
// extent.
TEST(Scene, AnalysisWindowsOutsideTheDomainAreRefused) {
  auto msg = error_of(std::string(kGood) + "analysis: {packing: {x: [0, 2.0e-3], height: 1e-4}}\n");
  EXPECT_NE(msg.find("analysis.packing.x"), std::string::npos) << msg;
  EXPECT_NE(msg.find("inside the domain, [0, 0.001] m along x"), std::string::npos) << msg;
  msg = error_of(std::string(kGood) + "analysis: {packing: {x: [0, 1.0e-3], height: 1}}\n");
  EXPECT_NE(msg.find("analysis.packing.height"), std::string::npos) << msg;
  msg = error_of(std::string(kGood) +
                 "analysis: {packing: {x: [0, 1.0e-3], height: 1e-4, bottom: -1}}\n");
  EXPECT_NE(msg.find("analysis.packing.bottom"), std::string::npos) << msg;
  msg = error_of(std::string(kGood) + "analysis: {structure: {x: [0, 1.0e-3], height: 5e-3}}\n");
  EXPECT_NE(msg.find("analysis.structure.height"), std::string::npos) << msg;
  EXPECT_EQ(error_of(std::string(kGood) + "analysis: {packing: {x: [0, 1.0e-3], height: 1e-4}}\n"),
            "");
}
