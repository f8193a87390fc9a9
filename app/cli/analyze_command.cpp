#include "app/cli/analyze_command.hpp"

#include "app/analysis/layer_analysis.hpp"
#include "app/scene/scene.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <filesystem>
#include <fstream>

namespace pulvis::app {

void run_analyze_command(const AnalyzeCommand& c) {
  namespace fs       = std::filesystem;
  const fs::path dir = c.out_dir;
  const fs::path sp  = dir / "summary.json";
  std::ifstream  in(sp);
  if (!in)
    throw InputError(fmt::format("{}: no summary.json (is it the output folder of a `pulvis run`?)",
                                 dir.string()));
  nlohmann::ordered_json summary;
  try {
    summary = nlohmann::ordered_json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: not a readable summary ({})", sp.string(), e.what()));
  }
  if (summary.value("status", "") != "ok")
    throw InputError(fmt::format("{}: the run did not finish (status '{}'); its final state is "
                                 "not saved",
                                 sp.string(), summary.value("status", "?")));
  std::string scene_file = c.scene;
  if (scene_file.empty()) {
    scene_file = summary.value("scene", "");
    if (!fs::exists(scene_file))
      throw InputError(fmt::format("{}: the run's scene '{}' is not found from here; name it with "
                                   "--scene",
                                   sp.string(), scene_file));
  }
  std::vector<std::string> overrides;
  if (summary.contains("overrides"))
    overrides = summary["overrides"].get<std::vector<std::string>>();
  overrides.insert(overrides.end(), c.overrides.begin(), c.overrides.end());
  const auto scene = load_scene(scene_file, overrides, false);
  if (!scene.analysis.layer())
    throw InputError(fmt::format("{}: the scene has no `analysis` boxes, surface or structure "
                                 "(add them, or give them with --set analysis...)",
                                 scene_file));
  const auto& domain = scene.dem.settings.domain;
  const auto  grains = saved_grains(dir, scene.dem.shapes, domain);
  summary["analysis"] =
      analyze_layer(scene.analysis, grains, domain, summary.value("simulated_time", 0.0), dir);
  const fs::path tmp = dir / "summary.json.tmp";
  {
    std::ofstream out(tmp);
    out << summary.dump(2) << '\n';
    out.close();
    if (!out)
      throw RunError(fmt::format("{}: cannot write (disk full?)", tmp.string()));
  }
  fs::rename(tmp, sp);
  log_info("analysis of {} ({} grains) written to {} and {}", dir.string(), grains.n_grains(),
           sp.string(), (dir / "analysis").string());
}

} // namespace pulvis::app
