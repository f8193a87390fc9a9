#pragma once
/// @file scene.hpp
/// @brief A whole scene file: the DEM sections now, the substrate and coupling sections later.

#include "app/scene/analysis_settings.hpp"
#include "app/scene/build_settings.hpp"
#include "coupling/coupling_options.hpp"
#include "coupling/macro_step.hpp"
#include "dem/io/scene.hpp"

#include "base/scene_node.hpp"

#ifdef PULVIS_HAVE_DEALII
#include "fem/settings.hpp"
#endif

#include <optional>
#include <string>
#include <vector>

namespace pulvis::app {

// The coupling's options and its stability estimate are the scene's `coupling` section.
using coupling::CouplingOptions;
using coupling::CouplingScheme;
using coupling::ExchangeStability;
using coupling::MacroStep;
using coupling::MacroStepChoice;
using coupling::Relaxation;

/// A scene: particles (the DEM sections), a substrate (the `substrate` section, solved with
/// deal.II), or, with the coupling, both.
struct Scene {
  std::string              file;
  std::vector<std::string> overrides; ///< the `--set` assignments it was read with
  /// Every key of the file with the overrides applied (SceneNode::flatten): what a restart
  /// compares with its checkpoint's.
  std::vector<std::pair<std::string, std::string>> keys;
  bool                                             has_particles = false;
  bool                                             has_substrate = false;
  dem::DemScene                                    dem;
  double t_end = 0; ///< time.end, for a substrate-only scene
#ifdef PULVIS_HAVE_DEALII
  std::optional<fem::SubstrateSettings> substrate;
#endif
  // Coupled scenes (particles and substrate): the `coupling` section.
  std::size_t       coupled_wall = 0; ///< index of the DEM plane wall that is the substrate's top
  CouplingOptions   coupling;
  MacroStepChoice   macro_step_choice; ///< as the scene gave it
  MacroStep         macro_step;        ///< resolved by resolve_coupling
  ExchangeStability stability;         ///< set by resolve_coupling
  AnalysisSettings  analysis;
  std::optional<BuildSettings> build; ///< the `build` section: layer on layer
  bool                         coupling_resolved = false;
};

/// Reads and validates a scene file with `--set` overrides applied; rejects unknown keys anywhere.
/// With `insert` false no particles are created (for `pulvis check`).
#ifdef PULVIS_HAVE_DEALII
/// Completes the coupling of a scene once the substrate's mesh is known: the automatic macro step
/// and the stability analysis (stability.hpp). Throws InputError (naming the keys to change) when
/// the explicit scheme would be unstable; warns when its factor is above 0.5.
void resolve_coupling(Scene& scene, const fem::SubstrateInfo& info);
#endif

[[nodiscard]] Scene load_scene(const std::string& file, const std::vector<std::string>& overrides,
                               bool insert);

} // namespace pulvis::app
