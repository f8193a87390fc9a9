#pragma once
/// @file fem_test_plate.hpp
/// @brief What the substrate tests share: a material, the 4 x 4 x 2 mm steel plate with a fused
/// PA12 block and hanging nodes, and points on every kind of its mesh entities.

#include "fem/settings.hpp"

#include "base/vec3.hpp"

#include <optional>
#include <string>
#include <vector>

namespace pulvis::fem::fixtures {

inline Material material(const std::string& name, double k, double rho, double c) {
  Material m;
  m.name          = name;
  m.conductivity  = k;
  m.density       = rho;
  m.heat_capacity = c;
  return m;
}

/// The bottom heater's ramp from 300 K: `temperature` [K] reached at `time` [s].
struct PlateHeater {
  double time        = 0;
  double temperature = 0;
};

/// A Dirichlet condition holding `faces` at `value` [K] for all time.
inline BoundaryCondition dirichlet(std::vector<std::string> faces, double value) {
  BoundaryCondition bc;
  bc.faces              = std::move(faces);
  bc.dirichlet          = true;
  bc.temperature.times  = {0.0};
  bc.temperature.values = {value};
  return bc;
}

/// A 4 x 4 x 2 mm steel plate (top at z = 0, `cells` cells along x and y, 2 along z) with a fused
/// PA12 block at 400 K below the top, one level of refinement in the top millimetre (hanging
/// nodes at z = -1 mm), FE degree `degree`. With a heater: the bottom held at its ramp, the top
/// coupled with convection (h = 10 W/(m^2 K)) and radiation (emissivity 0.8) to 393 K, a flux
/// of -2e4 W/m^2 through x_min; without one, no boundary conditions (insulated).
inline SubstrateSettings test_plate(unsigned degree, unsigned cells,
                                    std::optional<PlateHeater> heater) {
  SubstrateSettings s;
  Material          pa12   = material("pa12_fused", 0.25, 1010, 1700);
  pa12.initial_temperature = 400;
  s.materials              = {material("steel", 16, 8000, 500), pa12};
  s.mesh.lower             = {0, 0, -2e-3};
  s.mesh.upper             = {4e-3, 4e-3, 0};
  s.mesh.cells             = {cells, cells, 2};
  s.mesh.material          = "steel";
  s.mesh.blocks            = {MaterialBlock{"pa12_fused", {1e-3, 1e-3, -1e-3}, {3e-3, 3e-3, 0}}};
  s.mesh.top_refinement_levels = 1;
  s.mesh.top_refinement_depth  = 1e-3;
  s.initial_temperature        = 300;
  s.degree                     = degree;
  if (!heater)
    return s;
  BoundaryCondition bottom;
  bottom.faces              = {"bottom"};
  bottom.dirichlet          = true;
  bottom.temperature.times  = {0, heater->time};
  bottom.temperature.values = {300, heater->temperature};
  BoundaryCondition top;
  top.faces                  = {"top"};
  top.coupled                = true;
  top.convection_h           = 10;
  top.gas_temperature        = 393;
  top.emissivity             = 0.8;
  top.background_temperature = 393;
  BoundaryCondition side;
  side.faces   = {"x_min"};
  side.flux    = -2e4;
  s.boundaries = {bottom, top, side};
  return s;
}

/// Points on every kind of mesh entity of the test plate; -1 mm is the refinement interface
/// (hanging nodes). The heater-face corner is the only point on the bottom face.
inline std::vector<Vec3> special_points() {
  return {
      {1.3e-3, 2.7e-3, -0.6e-3}, // cell interior (refined layer)
      {2.6e-3, 0.4e-3, -1.7e-3}, // cell interior (coarse layer)
      {1e-3, 2.5e-3, -0.5e-3},   // on a face
      {1e-3, 2e-3, -0.25e-3},    // on an edge
      {1e-3, 1e-3, -1e-3},       // on a vertex of the refinement interface
      {1.5e-3, 1e-3, -1e-3},     // on a hanging node
      {2e-3, 2e-3, -1.5e-3},     // on an edge of the coarse layer
      {2.2e-3, 1.7e-3, 0},       // on the top surface
      {2e-3, 2e-3, 0},           // top surface vertex (the middle of the plate)
      {0, 0, -2e-3},             // corner on the heater face
      {4e-3, 4e-3, 0},           // top corner
      {2e-3, 0.75e-3, -0.5e-3},  // mid-plane x = 2 mm, where two ranks usually meet
  };
}

} // namespace pulvis::fem::fixtures
