// Reading the `substrate:` section of a scene: values, defaults and validation messages.

#include "fem/scene_reader.hpp"

#include <gtest/gtest.h>

namespace {

using namespace pulvis;
using namespace pulvis::fem;

const char* kScene = R"(
substrate:
  materials:
    steel: {conductivity: 16, density: 8000, heat_capacity: 500}
    pa12_fused: {conductivity: 0.25, density: 1010, heat_capacity: 1700, initial_temperature: 420}
  mesh:
    lower: [0, 0, -0.002]
    upper: [0.004, 0.001, 0]
    cells: [8, 2, 4]
    material: steel
    blocks:
      - {material: pa12_fused, lower: [0.001, 0, -0.001], upper: [0.003, 0.001, 0]}
    top_refinement: {levels: 2, depth: 0.5e-3}
  initial_temperature: 300
  degree: 2
  lumped_mass: true
  time: {scheme: crank_nicolson, step: 1e-3, output_interval: 0.01}
  boundaries:
    - {faces: [bottom], type: dirichlet, schedule: {times: [0, 1], temperatures: [300, 430]}}
    - faces: [top]
      type: coupled
      convection: {h: 10, gas_temperature: 393}
      radiation: {emissivity: 0.8, background_temperature: 393}
    - {faces: [x_min, x_max], flux: -100}
)";

SubstrateSettings read(const std::string& text) {
  const SceneNode root = SceneNode::load_string(text, "scene.yaml");
  return read_substrate(root.child("substrate"));
}

TEST(SubstrateScene, ReadsEveryKey) {
  const SubstrateSettings s = read(kScene);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[1].name, "pa12_fused");
  EXPECT_DOUBLE_EQ(s.materials[1].initial_temperature, 420);
  EXPECT_TRUE(std::isnan(s.materials[0].initial_temperature));
  EXPECT_EQ(s.mesh.cells[0], 8u);
  EXPECT_EQ(s.mesh.cells[2], 4u);
  EXPECT_EQ(s.mesh.blocks.size(), 1u);
  EXPECT_EQ(s.mesh.top_refinement_levels, 2u);
  EXPECT_DOUBLE_EQ(s.mesh.top_refinement_depth, 0.5e-3);
  EXPECT_EQ(s.degree, 2u);
  EXPECT_TRUE(s.lumped_mass);
  EXPECT_DOUBLE_EQ(s.theta, 0.5);
  EXPECT_DOUBLE_EQ(s.time_step, 1e-3);
  ASSERT_EQ(s.boundaries.size(), 3u);
  EXPECT_TRUE(s.boundaries[0].dirichlet);
  EXPECT_DOUBLE_EQ(s.boundaries[0].temperature.at(0.5), 365);
  EXPECT_DOUBLE_EQ(s.boundaries[0].temperature.at(2.0), 430);
  EXPECT_TRUE(s.boundaries[1].coupled);
  EXPECT_DOUBLE_EQ(s.boundaries[1].convection_h, 10);
  EXPECT_DOUBLE_EQ(s.boundaries[1].emissivity, 0.8);
  EXPECT_DOUBLE_EQ(s.boundaries[2].flux, -100);
  EXPECT_NEAR(s.materials[0].diffusivity(), 4e-6, 1e-18);
  EXPECT_NEAR(s.materials[0].effusivity(), 8000, 1e-9);
}

void expect_input_error(const std::string& text, const std::string& needle) {
  try {
    (void)read(text);
    ADD_FAILURE() << "no error for: " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kScene;
  const auto  i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

TEST(SubstrateScene, RejectsBadInput) {
  expect_input_error(replaced("conductivity: 16", "conductivity: -16"), "conductivity");
  expect_input_error(replaced("conductivity: 16", "conductivty: 16"), "conductivity");
  expect_input_error(replaced("initial_temperature: 420", "initial_temperatur: 420"),
                     "did you mean");
  expect_input_error(replaced("scheme: crank_nicolson", "scheme: leapfrog"), "scheme");
  expect_input_error(replaced("material: steel", "material: copper"), "copper");
  expect_input_error(replaced("faces: [x_min, x_max]", "faces: [left]"), "left");
  expect_input_error(replaced("emissivity: 0.8", "emissivity: 1.8"), "emissivity");
  expect_input_error(replaced("cells: [8, 2, 4]", "cells: [8, 2]"), "cells");
  expect_input_error(replaced("temperatures: [300, 430]", "temperatures: [300]"), "times");
  expect_input_error(replaced("type: coupled", "type: dirichlet"), "temperature");
  expect_input_error(replaced("degree: 2", "degree: 3"), "degree");
  // The message names the file and line.
  expect_input_error(replaced("degree: 2", "degree: 3"), "scene.yaml:");
}

} // namespace
