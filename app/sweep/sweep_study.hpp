#pragma once
/// @file sweep_study.hpp
/// @brief A study file (`pulvis sweep STUDY.yaml`): a base scene, parameters as lists of values
/// combined as a product or zipped, repeats with different seeds, and the summary values to
/// collect. docs/scene-format.md, "Study files", has the keys. This part reads and expands a study
/// into its runs; sweep_command.hpp runs them.
///
///   pulvis_study: 1
///   scene: ../../cases/heated_plate_spreading/scene_short.yaml   # relative to the study file
///   set: {time.end: 0.3}                # for every run; nested maps are dotted keys
///   parameters:
///     - {name: alpha, keys: [materials.pa12.softening.alpha], values: [2, 5, 20, 50]}
///     - name: speed
///       keys: [walls.1.motion.velocity.0]
///       values: [0.05, 0.25]
///       also: {walls.1.motion.end: [0.1, 0.02]}                 # set with each value
///   combine: product                                             # or zip
///   repeats: 3
///   seeds: [particles.0.seed]        # set to seed_base + repeat in repeat 0, 1, ...
///   results: {packing: packing.mean, roughness_m: analysis.surface.S_q_m}
///   sizes:                           # optional; chosen with --size (default: the first)
///     reduced: {set: {domain.upper.1: 0.5e-3}}
///     full:
///       scene: ../heated_plate_spreading/scene.yaml
///       repeats: 3
///       also: {speed: {walls.1.motion.end: [0.22, 0.044]}}   # a parameter's `also` at this size

#include <map>
#include <string>
#include <vector>

namespace pulvis::app {

/// The most runs a study may expand to (`pulvis sweep` refuses more, with the count, exit 2).
inline constexpr double kMaxStudyRuns = 100000;

struct StudyParameter {
  std::string                                                   name;
  std::vector<std::string>                                      keys;   ///< each gets the value
  std::vector<std::string>                                      values; ///< YAML text, flow style
  std::vector<std::pair<std::string, std::vector<std::string>>> also;   ///< key, a value per value
};

struct Study {
  std::string                                      file;
  std::string                                      title;
  std::string                                      scene; ///< resolved path
  std::vector<std::string>                         set;   ///< "key=value" for every run
  std::vector<StudyParameter>                      parameters;
  bool                                             zip     = false;
  int                                              repeats = 1;
  std::vector<std::string>                         seed_keys;
  long                                             seed_base = 1;
  std::vector<std::pair<std::string, std::string>> results; ///< column, dotted summary path
  std::string                                      out;     ///< default output folder
  std::string                                      size;    ///< the chosen `sizes` entry
};

/// One run of a study.
struct StudyRun {
  std::size_t               index  = 0;
  int                       repeat = 0;
  std::vector<std::size_t>  value;          ///< per parameter, the index of its value
  std::vector<std::string>  overrides;      ///< the `--set` assignments of this run, in order
  [[nodiscard]] std::string folder() const; ///< "r0007"
};

/// Reads and validates a study file (file, line and key in every error, exit 2).
/// `size` picks an entry of `sizes` (empty: the first; an error if the study has none).
[[nodiscard]] Study read_study(const std::string& file, const std::vector<std::string>& overrides,
                               const std::string& size = "");

/// The runs: the parameters' values combined (product: the last parameter varies fastest; zip:
/// all lists of one length), each combination `repeats` times.
[[nodiscard]] std::vector<StudyRun> expand_study(const Study& s);

} // namespace pulvis::app
