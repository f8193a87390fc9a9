#pragma once
/// @file scene_reader.hpp
/// @brief Reads the `substrate:` section of a scene into SubstrateSettings.
///
/// The keys are documented in docs/scene-format.md, section "`substrate`". Every number is
/// range-checked and every map rejects unknown keys (SceneNode::finish()), so a wrong scene stops
/// with "file:line:column: substrate.key = value: what is allowed" before anything runs.

#include "base/scene_node.hpp"
#include "fem/settings.hpp"

namespace pulvis::fem {

/// Reads a `substrate:` map. Throws InputError on bad input.
/// @param node the `substrate` node itself (not the scene root)
[[nodiscard]] SubstrateSettings read_substrate(const pulvis::SceneNode& node);

} // namespace pulvis::fem
