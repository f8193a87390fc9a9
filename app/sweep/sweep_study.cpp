#include "app/sweep/sweep_study.hpp"

#include "base/error.hpp"
#include "base/scene_node.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <set>

namespace pulvis::app {

std::string StudyRun::folder() const {
  return fmt::format("r{:04d}", index);
}

namespace {
std::vector<std::string> yaml_list(const SceneNode& n, const std::string& key) {
  std::vector<std::string> out;
  for (const auto& v : n.list(key))
    out.push_back(v.as_yaml());
  if (out.empty())
    n.fail(key, "a non-empty list");
  return out;
}
/// "key=value" for every leaf of a map: nested maps give dotted keys ({time: {end: 1}} and
/// {time.end: 1} both set time.end), lists and scalars are values.
void flatten(const SceneNode& map, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& k : map.keys()) {
    const auto v = map.entry(k);
    if (v.is_map())
      flatten(v, prefix + k + ".", out);
    else
      out.push_back(prefix + k + "=" + v.as_yaml());
  }
}
} // namespace

Study read_study(const std::string& file, const std::vector<std::string>& overrides,
                 const std::string& size) {
  namespace fs   = std::filesystem;
  SceneNode root = SceneNode::load_file(file);
  if (!root.is_map())
    root.fail("", "a study file is a map (pulvis_study, scene, parameters, ...)");
  for (const auto& o : overrides)
    root.apply_override(o);
  Study s;
  s.file = file;
  (void)root.integer("pulvis_study", 1, 1, 1); // format version
  s.title = root.text("title", fs::path(file).stem().string());
  s.scene = root.file_path("scene");
  if (const auto set = root.optional_child("set")) {
    if (!set->is_map())
      root.fail("set", "a map of scene keys to values");
    flatten(*set, "", s.set);
  }
  std::set<std::string> names;
  for (const auto& p : root.list("parameters")) {
    StudyParameter sp;
    sp.name = p.text("name");
    if (sp.name.empty() || sp.name.find_first_of(",\"\n") != std::string::npos ||
        !names.insert(sp.name).second)
      p.fail("name", "a name of its own, without commas or quotes (a column of results.csv)");
    for (const auto& k : p.list("keys"))
      sp.keys.push_back(k.as_text());
    if (sp.keys.empty())
      p.fail("keys", "the scene keys the parameter sets, e.g. [materials.pa12.youngs_modulus]");
    sp.values = yaml_list(p, "values");
    if (const auto also = p.optional_child("also")) {
      for (const auto& k : also->keys()) {
        auto v = yaml_list(*also, k);
        if (v.size() != sp.values.size())
          also->fail(
              k, fmt::format("a list of {} values, one per value of `values`", sp.values.size()));
        sp.also.emplace_back(k, std::move(v));
      }
    }
    p.finish();
    s.parameters.push_back(std::move(sp));
  }
  if (s.parameters.empty())
    root.fail("parameters", "at least one parameter");
  s.zip = root.choice("combine", {"product", "zip"}, "product") == "zip";
  if (s.zip)
    for (const auto& p : s.parameters)
      if (p.values.size() != s.parameters.front().values.size())
        root.fail("combine",
                  fmt::format("zip needs value lists of one length: '{}' has {}, '{}' {}",
                              s.parameters.front().name, s.parameters.front().values.size(), p.name,
                              p.values.size()));
  s.repeats = int(root.integer("repeats", 1, 1, 1000));
  // Sizes: named variants of the scene (a reduced one for this machine, the chapter's full one),
  // each with its own scene, `set` (after the study's) and repeats.
  std::string chosen = size;
  if (const auto sizes = root.optional_child("sizes")) {
    const auto names_of = sizes->keys();
    if (names_of.empty())
      root.fail("sizes", "a map of size names to {scene, set, repeats}");
    if (chosen.empty())
      chosen = names_of.front();
    if (std::find(names_of.begin(), names_of.end(), chosen) == names_of.end())
      sizes->fail(chosen, fmt::format("--size must be one of {}", fmt::join(names_of, ", ")));
    for (const auto& n : names_of) {
      const auto v = sizes->entry(n);
      if (!v.is_map())
        sizes->fail(n, "a map with scene, set, repeats (each optional)");
      const bool mine = n == chosen;
      if (v.has("scene")) {
        const auto f = v.file_path("scene");
        if (mine)
          s.scene = f;
      }
      if (const auto set = v.optional_child("set")) {
        if (!set->is_map())
          v.fail("set", "a map of scene keys to values");
        std::vector<std::string> assignments;
        flatten(*set, "", assignments);
        if (mine)
          s.set.insert(s.set.end(), assignments.begin(), assignments.end());
      }
      const int r = int(v.integer("repeats", s.repeats, 1, 1000));
      if (mine && !root.overridden("repeats")) // --set repeats=N wins over every size's
        s.repeats = r;
      if (const auto also = v.optional_child("also")) // a parameter's `also` lists at this size
        for (const auto& name : also->keys()) {
          auto p = std::find_if(s.parameters.begin(), s.parameters.end(),
                                [&](const StudyParameter& q) { return q.name == name; });
          if (p == s.parameters.end())
            also->fail(name, "the name of a parameter");
          const auto lists = also->entry(name);
          for (const auto& key : lists.keys()) {
            auto values = yaml_list(lists, key);
            if (!mine) // checked when that size is chosen (its parameter may differ then)
              continue;
            if (values.size() != p->values.size())
              lists.fail(key, fmt::format("a list of {} values, one per value of '{}'",
                                          p->values.size(), name));
            auto a = std::find_if(p->also.begin(), p->also.end(),
                                  [&](const auto& kv) { return kv.first == key; });
            if (a == p->also.end())
              p->also.emplace_back(key, std::move(values));
            else
              a->second = std::move(values);
          }
        }
      v.finish();
    }
    s.size = chosen;
  } else if (!chosen.empty()) {
    root.fail("sizes", fmt::format("--size {}: this study has no `sizes`", chosen));
  }
  if (root.has("seeds"))
    for (const auto& k : root.list("seeds"))
      s.seed_keys.push_back(k.as_text());
  if (s.repeats > 1 && s.seed_keys.empty())
    root.fail("seeds", "the seed keys that differ between repeats (e.g. [particles.0.seed]); "
                       "repeats of the same seed would be the same run");
  s.seed_base = root.integer("seed_base", 1, 0, 1L << 40);
  // The count before anything is expanded: a study of 1e9 runs is a typo, not a plan.
  double runs = s.zip ? double(s.parameters.front().values.size()) : 1.0;
  if (!s.zip)
    for (const auto& p : s.parameters)
      runs *= double(p.values.size());
  runs *= s.repeats;
  if (runs > kMaxStudyRuns)
    root.fail("parameters", fmt::format("{:.4g} runs ({} x {} repeats): more than the {} runs a "
                                        "study may have; split it or use combine: zip",
                                        runs, s.zip ? "zipped values" : "the values' product",
                                        s.repeats, kMaxStudyRuns));
  if (const auto r = root.optional_child("results")) {
    if (!r->is_map())
      root.fail("results", "a map of column names to summary.json paths, e.g. {packing: "
                           "packing.mean}");
    for (const auto& k : r->keys()) {
      if (names.count(k))
        r->fail(k, "a column name that is not a parameter's name");
      s.results.emplace_back(k, r->entry(k).as_text());
    }
  }
  fs::path out_default = fs::path("out") / "studies" / fs::path(file).stem();
  if (!s.size.empty())
    out_default /= s.size;
  s.out = root.text("out", out_default.string());
  root.finish();
  return s;
}

std::vector<StudyRun> expand_study(const Study& s) {
  std::vector<std::vector<std::size_t>> combos;
  if (s.zip) {
    for (std::size_t i = 0; i < s.parameters.front().values.size(); ++i)
      combos.emplace_back(s.parameters.size(), i);
  } else {
    combos.emplace_back();
    for (const auto& p : s.parameters) {
      std::vector<std::vector<std::size_t>> next;
      for (const auto& c : combos)
        for (std::size_t i = 0; i < p.values.size(); ++i) {
          auto d = c;
          d.push_back(i);
          next.push_back(std::move(d));
        }
      combos = std::move(next);
    }
  }
  std::vector<StudyRun> runs;
  for (const auto& c : combos)
    for (int r = 0; r < s.repeats; ++r) {
      StudyRun run;
      run.index     = runs.size();
      run.repeat    = r;
      run.value     = c;
      run.overrides = s.set;
      for (std::size_t k = 0; k < s.parameters.size(); ++k) {
        const auto& p = s.parameters[k];
        for (const auto& key : p.keys)
          run.overrides.push_back(key + "=" + p.values[c[k]]);
        for (const auto& [key, values] : p.also)
          run.overrides.push_back(key + "=" + values[c[k]]);
      }
      for (const auto& key : s.seed_keys)
        run.overrides.push_back(fmt::format("{}={}", key, s.seed_base + r));
      runs.push_back(std::move(run));
    }
  return runs;
}

} // namespace pulvis::app
