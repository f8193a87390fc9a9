#include "dem/io/clump_scene.hpp"

#include "dem/clumps/template_file.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace pulvis::dem {

std::vector<ClumpShape> read_templates(const SceneNode& root) {
  std::vector<ClumpShape> shapes;
  if (!root.has("templates"))
    return shapes;
  std::set<std::string> names;
  for (const auto& n : root.list("templates")) {
    ClumpTemplate t;
    t.name = n.text("name");
    if (!names.insert(t.name).second)
      n.fail("name", fmt::format("template '{}' is defined twice", t.name));
    if (n.has("spheres") == n.has("file"))
      n.fail("spheres", "give exactly one of spheres (a list of [x, y, z, r]) and file");
    const double scale = n.number("scale", 1.0, Range::positive());
    if (n.has("file")) {
      const std::string name = t.name;
      const std::string file = n.file_path("file");
      try {
        t = read_template_file(file, scale);
      } catch (const InputError& e) {
        n.fail("file", e.what());
      }
      t.name = name;
    } else {
      const auto list = n.child("spheres").items();
      for (std::size_t k = 0; k < list.size(); ++k) {
        const auto& s = list[k];
        if (!s.is_list() || s.items().size() != 4)
          n.fail("spheres", fmt::format("entry {} must be [x, y, z, r] (four numbers, in m)", k));
        const auto   v = s.items();
        const double r = v[3].as_number();
        t.center.push_back(Vec3{v[0].as_number(), v[1].as_number(), v[2].as_number()} * scale);
        t.radius.push_back(r * scale);
      }
    }
    UnionIntegration how;
    how.tolerance = n.number("tolerance", how.tolerance, Range{1e-6, 0.1});
    n.finish();
    try {
      shapes.push_back(make_clump_shape(t, how));
    } catch (const InputError& e) {
      n.fail(n.has("file") ? "file" : "spheres", e.what());
    }
  }
  PULVIS_INPUT_CHECK(shapes.size() < 65535, "too many templates ({})", shapes.size());
  return shapes;
}

void read_template_choice(const SceneNode& entry, const std::vector<ClumpShape>& shapes,
                          std::vector<std::uint16_t>& chosen, std::vector<double>& fractions) {
  auto index = [&](const std::string& name) {
    for (std::size_t k = 0; k < shapes.size(); ++k)
      if (shapes[k].name() == name)
        return std::uint16_t(k);
    std::string list;
    for (const auto& s : shapes)
      list += (list.empty() ? "" : ", ") + s.name();
    entry.fail("templates", fmt::format("unknown template '{}'; defined: {}", name,
                                        list.empty() ? "none (add a `templates` section)" : list));
    return std::uint16_t(0);
  };
  const auto node = entry.child("templates");
  if (node.is_map()) {
    for (const auto& name : node.keys()) {
      chosen.push_back(index(name));
      fractions.push_back(node.number(name, Range::positive()));
    }
  } else {
    for (const auto& item : node.items()) {
      chosen.push_back(index(item.as_text()));
      fractions.push_back(1.0);
    }
  }
  if (chosen.empty())
    entry.fail("templates", "names no template");
  // Volume fractions become number fractions through the bodies' volumes. With a diameter
  // distribution every template is scaled to the same distribution: the bodies' mean volumes are
  // equal and the two bases agree.
  if (entry.choice("fraction_basis", {"number", "volume"}, "number") == "volume" &&
      !entry.has("diameter"))
    for (std::size_t k = 0; k < chosen.size(); ++k)
      fractions[k] /= shapes[chosen[k]].properties.volume;
  // Relative weights: scaled by the largest first, so that 1e308 + 1e308 does not overflow.
  const double largest = *std::max_element(fractions.begin(), fractions.end());
  if (!std::isfinite(largest))
    entry.fail("templates", "weights that are finite numbers");
  double sum = 0;
  for (double& f : fractions)
    sum += f /= largest;
  for (double& f : fractions)
    f /= sum;
}

} // namespace pulvis::dem
