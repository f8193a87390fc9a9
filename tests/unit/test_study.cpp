// Study files (app/sweep/sweep_study.hpp): expansion into runs and validation.
// - product: every combination once per repeat, the last parameter fastest; zip: the i-th values
//   together; `also` keys travel with their value; repeats get seed_base + repeat; `set` nested
//   maps become dotted keys and come first (a parameter overrides them).
// - bad studies are refused naming the key: zip of unequal lists, repeats without seeds, an
//   `also` list of the wrong length, a duplicate parameter name, a result named as a parameter.
#include "app/sweep/sweep_study.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace pulvis::app;

namespace {
std::string write_study(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "pulvis_test_study";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.yaml") << "pulvis: 1\n";
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}
const char* kBase = "pulvis_study: 1\nscene: scene.yaml\n";
} // namespace

TEST(Study, ProductWithAlsoSeedsAndSet) {
  const auto f    = write_study("a.yaml", std::string(kBase) + R"(
set: {time: {end: 0.3}, output.vtk_interval: 0}
parameters:
  - {name: e, keys: [materials.a.youngs_modulus, materials.b.youngs_modulus], values: [1e6, 1e7]}
  - {name: v, keys: [walls.0.motion.velocity], values: [[0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0]],
     also: {time.end: [3, 2, 1]}}
repeats: 2
seeds: [particles.0.seed]
seed_base: 10
results: {phi: packing.mean}
)");
  const auto s    = read_study(f, {});
  const auto runs = expand_study(s);
  ASSERT_EQ(runs.size(), 2u * 3u * 2u);
  EXPECT_EQ(runs[0].folder(), "r0000");
  // Repeats innermost, then the last parameter.
  EXPECT_EQ(runs[1].repeat, 1);
  EXPECT_EQ(runs[2].value, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(runs[6].value, (std::vector<std::size_t>{1, 0}));
  const auto&                    o = runs[3].overrides; // e = 1e6, v = 0.2, repeat 1
  const std::vector<std::string> want{"time.end=0.3",
                                      "output.vtk_interval=0",
                                      "materials.a.youngs_modulus=1e6",
                                      "materials.b.youngs_modulus=1e6",
                                      "walls.0.motion.velocity=[0.2, 0, 0]",
                                      "time.end=2",
                                      "particles.0.seed=11"};
  EXPECT_EQ(o, want);
  ASSERT_EQ(s.results.size(), 1u);
  EXPECT_EQ(s.results[0].second, "packing.mean");
}

TEST(Study, Zip) {
  const auto f    = write_study("z.yaml", std::string(kBase) + R"(
parameters:
  - {name: a, keys: [x.a], values: [1, 2, 3]}
  - {name: b, keys: [x.b], values: [4, 5, 6]}
combine: zip
)");
  const auto runs = expand_study(read_study(f, {}));
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[2].overrides, (std::vector<std::string>{"x.a=3", "x.b=6"}));
}

TEST(Study, BadStudiesAreRefusedNamingTheKey) {
  auto refused = [](const std::string& text, const std::string& key) {
    const auto f = write_study("bad.yaml", std::string(kBase) + text);
    try {
      (void)read_study(f, {});
    } catch (const pulvis::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << text;
  };
  refused("parameters: [{name: a, keys: [k], values: [1, 2]}, {name: b, keys: [j], values: [1]}]\n"
          "combine: zip\n",
          "combine");
  refused("parameters: [{name: a, keys: [k], values: [1, 2]}]\nrepeats: 3\n", "seeds");
  refused("parameters: [{name: a, keys: [k], values: [1, 2], also: {j: [1]}}]\n", "also.j");
  refused("parameters: [{name: a, keys: [k], values: [1]}, {name: a, keys: [j], values: [2]}]\n",
          "name");
  refused("parameters: [{name: a, keys: [k], values: [1]}]\nresults: {a: packing.mean}\n",
          "results.a");
  refused("parameters: [{name: a, keys: [k], values: []}]\n", "values");
  refused("parameters: [{name: a, keys: [k], values: [1], vlaues: 2}]\n", "vlaues");
}

TEST(Study, SizesPickSceneSetAndRepeats) {
  const auto f       = write_study("s.yaml", std::string(kBase) + R"(
set: {time.end: 1}
parameters: [{name: a, keys: [k], values: [1, 2]}]
seeds: [particles.0.seed]
sizes:
  reduced: {set: {domain.upper.1: 0.5e-3}}
  full: {scene: scene.yaml, repeats: 3, also: {a: {t.stop: [5, 6]}}}
)");
  const auto reduced = read_study(f, {});
  EXPECT_EQ(reduced.size, "reduced");
  EXPECT_EQ(reduced.repeats, 1);
  EXPECT_EQ(expand_study(reduced)[0].overrides,
            (std::vector<std::string>{"time.end=1", "domain.upper.1=0.5e-3", "k=1",
                                      "particles.0.seed=1"}));
  EXPECT_NE(reduced.out.find("reduced"), std::string::npos);
  const auto full = read_study(f, {}, "full");
  EXPECT_EQ(full.repeats, 3);
  EXPECT_EQ(expand_study(full).size(), 6u);
  EXPECT_EQ(expand_study(full)[0].overrides.front(), "time.end=1");
  EXPECT_EQ(expand_study(full)[3].overrides[2], "t.stop=6"); // a = 2, repeat 0
  EXPECT_EQ(expand_study(reduced)[1].overrides.size(), 4u);  // no `also` at the reduced size
  EXPECT_THROW((void)read_study(f, {}, "huge"), pulvis::InputError);
  EXPECT_EQ(read_study(f, {"repeats=2"}, "full").repeats, 2); // the command line wins
}
