#pragma once
/// @file clump_scene.hpp
/// @brief The clump parts of a scene: the `templates` section and the `templates` key of a
/// `particles` entry (docs/scene-format.md, "Clumps").

#include "dem/clumps/clump_shape.hpp"

#include "base/scene_node.hpp"

#include <cstdint>
#include <vector>

namespace pulvis::dem {

/// Reads the optional top-level `templates` list: each entry `name` and either `spheres`
/// (a list of [x, y, z, r] in m) or `file` (text, one `x y z r` per line), with an optional
/// `scale` (lengths times scale) and `tolerance` (of the union integration). Every template is
/// validated (exit 2 naming file, line and reason) and its union integrated once.
[[nodiscard]] std::vector<ClumpShape> read_templates(const SceneNode& root);

/// Which templates a `particles` entry uses and in what number fractions: `templates` is a list of
/// names (equal fractions) or a map name -> fraction (normalised; each > 0), counted by
/// `fraction_basis`: `number` (default) or `volume` (of the bodies).
void read_template_choice(const SceneNode& entry, const std::vector<ClumpShape>& shapes,
                          std::vector<std::uint16_t>& chosen, std::vector<double>& fractions);

} // namespace pulvis::dem
