#pragma once
/// @file scene.hpp
/// @brief A whole scene file: the DEM sections now, the substrate and coupling sections later.

#include "dem/scene.hpp"

#include "base/scene_node.hpp"

#ifdef PULVIS_HAVE_DEALII
#include "fem/settings.hpp"
#endif

#include <optional>
#include <string>
#include <vector>

namespace pulvis::coupling {

/// A scene: particles (the DEM sections), a substrate (the `substrate` section, solved with
/// deal.II), or, with the coupling, both.
struct Scene {
  std::string   file;
  bool          has_particles = false;
  bool          has_substrate = false;
  dem::DemScene dem;
  double        t_end = 0;  ///< time.end, for a substrate-only scene
#ifdef PULVIS_HAVE_DEALII
  std::optional<fem::SubstrateSettings> substrate;
#endif
  // Coupled scenes (particles and substrate): the `coupling` section.
  std::size_t coupled_wall = 0;   ///< index of the DEM plane wall that is the substrate's top
  double      macro_step   = 0;   ///< [s], a whole number of DEM steps
  long        macro_steps_dem = 1; ///< DEM steps per macro step
};

/// Reads and validates a scene file with `--set` overrides applied; rejects unknown keys anywhere.
/// With `insert` false no particles are created (for `pulvis check`).
[[nodiscard]] Scene load_scene(const std::string& file, const std::vector<std::string>& overrides,
                               bool insert);

} // namespace pulvis::coupling
