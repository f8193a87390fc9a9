#pragma once
/// @file scene.hpp
/// @brief A whole scene file: the DEM sections now, the substrate and coupling sections later.

#include "dem/scene.hpp"

#include "base/scene_node.hpp"

#include <string>
#include <vector>

namespace pulvis::coupling {

struct Scene {
  std::string    file;
  dem::DemScene  dem;
};

/// Reads and validates a scene file with `--set` overrides applied; rejects unknown keys anywhere.
/// With `insert` false no particles are created (for `pulvis check`).
[[nodiscard]] Scene load_scene(const std::string& file, const std::vector<std::string>& overrides,
                               bool insert);

} // namespace pulvis::coupling
