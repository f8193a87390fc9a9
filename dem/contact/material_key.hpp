#pragma once
/// @file material_key.hpp
/// @brief A material property that a contact model reads from the scene: its YAML key, range and
/// meaning, declared by the model beside its equations.
///
/// The scene reader reads the keys of the models a scene chose (and refuses the keys of models it
/// did not choose, naming the model that would read them); docs/scene-format.md lists them.

#include "dem/contact/material.hpp"

#include "base/scene_node.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace pulvis::dem {

struct MaterialKey {
  std::string_view name;        ///< YAML key under materials.<name>
  Range            range;       ///< allowed values
  std::string_view description; ///< with its unit
  /// The typed Material field it fills; nullptr: Material::properties[name] (absent when the
  /// scene does not give it; the model's mixing rule then says what holds).
  double& (*field)(Material&) = nullptr;
};

/// One derived parameter of a material pair, for `pulvis check` (JSON key with its unit, symbol).
struct PairReportEntry {
  std::string key;
  std::string symbol;
  double      value = 0;
};
using PairReport = std::vector<PairReportEntry>;

} // namespace pulvis::dem
