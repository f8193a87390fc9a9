// open_in_paraview.pvsm: a ParaView XML state (ServerManagerState) that the GUI loads without
// Python. A state file lists proxies (readers, representations, colour maps, the view, the time
// keeper and the animation scene) by group and type, each with the properties it sets; ParaView
// creates every proxy with its defaults and then applies the listed properties, so only what
// differs from the defaults is written. Checked against Debian 12's ParaView 5.11 by
// tests/cli/test_paraview.sh, which loads it in the GUI and in pvbatch and checks the pictures.
#include "dem/io/paraview_view.hpp"

#include "base/output_file.hpp"
#include "dem/io/text_escape.hpp"

#include <fmt/format.h>

#include <functional>
#include <map>
#include <utility>

namespace pulvis::dem {

namespace fs = std::filesystem;

namespace {

std::string number(double v) {
  return fmt::format("{:.17g}", v);
}

/// Builds the XML: proxies with ids, and the named collections ParaView lists them in.
class StateXml {
public:
  int new_id() { return next_id_++; }

  /// A property holding values (numbers or strings).
  static std::string values(int proxy, const std::string& name,
                            const std::vector<std::string>& items) {
    std::string s =
        fmt::format("      <Property name=\"{}\" id=\"{}.{}\" number_of_elements=\"{}\">\n", name,
                    proxy, name, items.size());
    for (std::size_t k = 0; k < items.size(); ++k)
      s += fmt::format("        <Element index=\"{}\" value=\"{}\"/>\n", k, xml_escape(items[k]));
    return s + "      </Property>\n";
  }
  static std::string numbers(int proxy, const std::string& name, const std::vector<double>& v) {
    std::vector<std::string> items;
    for (const double x : v)
      items.push_back(number(x));
    return values(proxy, name, items);
  }
  static std::string vec(int proxy, const std::string& name, const Vec3& v) {
    return numbers(proxy, name, {v.x, v.y, v.z});
  }
  /// A property referring to other proxies (`port`: to a source's output port 0).
  static std::string proxies(int proxy, const std::string& name, const std::vector<int>& ids,
                             bool port = false) {
    std::string s =
        fmt::format("      <Property name=\"{}\" id=\"{}.{}\" number_of_elements=\"{}\">\n", name,
                    proxy, name, ids.size());
    for (const int id : ids)
      s += fmt::format("        <Proxy value=\"{}\"{}/>\n", id, port ? " output_port=\"0\"" : "");
    return s + "      </Property>\n";
  }

  void add(const std::string& group, const std::string& type, int id,
           const std::vector<std::string>& properties) {
    // Time keeper, animation and layout live on the client (servers="16"), the rest on the
    // data and render servers too (21), as ParaView writes them.
    const bool client = group == "animation" || group == "misc";
    body_ += fmt::format("    <Proxy group=\"{}\" type=\"{}\" id=\"{}\" servers=\"{}\">\n", group,
                         type, id, client ? 16 : 21);
    for (const auto& p : properties)
      body_ += p;
    body_ += "    </Proxy>\n";
  }
  void raw(const std::string& text) { body_ += text; }
  void list(const std::string& collection, int id, const std::string& name) {
    collections_[collection].emplace_back(id, name);
  }

  [[nodiscard]] std::string text() const {
    std::string s =
        "<?xml version=\"1.0\"?>\n"
        "<!-- Written by Pulvis, rewritten after every frame. Open it in ParaView with File, Load "
        "State, or from a shell with paraview and its state option (README.md). -->\n"
        "<ParaView>\n  <ServerManagerState version=\"5.11.0\">\n" +
        body_;
    for (const auto& [name, items] : collections_) {
      s += fmt::format("    <ProxyCollection name=\"{}\">\n", name);
      for (const auto& [id, item] : items)
        s += fmt::format("      <Item id=\"{}\" name=\"{}\"/>\n", id, xml_escape(item));
      s += "    </ProxyCollection>\n";
    }
    return s + "  </ServerManagerState>\n</ParaView>\n";
  }

private:
  int                                                             next_id_ = 1000;
  std::string                                                     body_;
  std::map<std::string, std::vector<std::pair<int, std::string>>> collections_;
};

/// A colour map over [lo, hi]: ParaView's default "Cool to Warm" (diverging, Moreland 2009),
/// fixed (never rescaled to a frame's data), with its opacity function and scalar bar.
struct ColourMap {
  int lut = 0;
  int bar = 0;
};

ColourMap add_colour_map(StateXml& xml, const std::string& array, const std::string& unit,
                         const ColourRange& range, bool bar_shown) {
  const double lo = range.shown_lo(), hi = range.shown_hi(), mid = 0.5 * (lo + hi);
  ColourMap    m{xml.new_id(), xml.new_id()};
  const int    opacity = xml.new_id();
  xml.add("piecewise_functions", "PiecewiseFunction", opacity,
          {StateXml::numbers(opacity, "Points", {lo, 0, 0.5, 0, hi, 1, 0.5, 0})});
  xml.add("lookup_tables", "PVLookupTable", m.lut,
          {StateXml::numbers(m.lut, "RGBPoints",
                             {lo, 0.231373, 0.298039, 0.752941, mid, 0.865003, 0.865003, 0.865003,
                              hi, 0.705882, 0.0156863, 0.14902}),
           StateXml::numbers(m.lut, "ColorSpace", {3}),                 // diverging
           StateXml::numbers(m.lut, "AutomaticRescaleRangeMode", {-1}), // never
           StateXml::numbers(m.lut, "ScalarRangeInitialized", {1}),
           StateXml::proxies(m.lut, "ScalarOpacityFunction", {opacity})});
  xml.add("representations", "ScalarBarWidgetRepresentation", m.bar,
          {StateXml::proxies(m.bar, "LookupTable", {m.lut}),
           StateXml::values(m.bar, "Title", {array}),
           StateXml::values(m.bar, "ComponentTitle", {unit}),
           StateXml::values(m.bar, "RangeLabelFormat", {"%-#.4g"}),
           StateXml::numbers(m.bar, "Visibility", {bar_shown ? 1.0 : 0.0}),
           StateXml::numbers(m.bar, "Enabled", {bar_shown ? 1.0 : 0.0})});
  xml.list("lookup_tables", m.lut, array + ".PVLookupTable");
  xml.list("piecewise_functions", opacity, array + ".PiecewiseFunction");
  xml.list("scalar_bars", m.bar, "ScalarBar " + array);
  return m;
}

std::string absolute_pvd(const fs::path& dir, const std::string& file) {
  return fs::absolute(dir / (file + ".pvd")).lexically_normal().string();
}

} // namespace

void write_paraview_state(const fs::path& dir, const ParaviewView& view) {
  StateXml   xml;
  const int  view_id = xml.new_id(), keeper = xml.new_id(), scene = xml.new_id();
  const int  cue = xml.new_id(), layout = xml.new_id();
  const bool by_temperature = view.particles_have_temperature;
  const bool field_shown    = !view.fields.empty();
  const auto speed =
      add_colour_map(xml, "speed", "[m/s]", view.speed, !view.particles.empty() && !by_temperature);
  const auto temperature =
      add_colour_map(xml, "temperature", "[K]", view.temperature, by_temperature || field_shown);

  std::vector<int> readers, shown{speed.bar, temperature.bar};
  // One reader and one display per series; `props` gives the display's properties by its id.
  auto add_series = [&](const std::string& file, const std::string& representation,
                        const std::function<std::vector<std::string>(int)>& props, bool visible) {
    const int reader = xml.new_id(), display = xml.new_id();
    xml.add("sources", "PVDReader", reader,
            {StateXml::values(reader, "FileName", {absolute_pvd(dir, file)})});
    auto p = props(display);
    p.push_back(StateXml::proxies(display, "Input", {reader}, true));
    p.push_back(StateXml::numbers(display, "Visibility", {visible ? 1.0 : 0.0}));
    xml.add("representations", representation, display, p);
    xml.list("sources", reader, file);
    xml.list("representations", display, file + " display");
    readers.push_back(reader);
    shown.push_back(display);
  };

  for (const auto& f : view.fields)
    add_series(
        f.file, "UnstructuredGridRepresentation",
        [&](int d) {
          return std::vector<std::string>{
              StateXml::values(d, "Representation", {"Surface"}),
              StateXml::values(d, "ColorArrayName", {"", "", "", "0", "temperature"}),
              StateXml::proxies(d, "LookupTable", {temperature.lut})};
        },
        f.shown);
  for (const auto& w : view.walls)
    add_series(
        w.file, "GeometryRepresentation",
        [](int d) {
          return std::vector<std::string>{
              StateXml::values(d, "Representation", {"Surface"}),
              StateXml::values(d, "ColorArrayName", {"", "", "", "", ""}),
              StateXml::numbers(d, "DiffuseColor", {0.62, 0.64, 0.70}),
              StateXml::numbers(d, "AmbientColor", {0.62, 0.64, 0.70}),
              StateXml::numbers(d, "Opacity", {0.35})};
        },
        w.shown);
  if (!view.particles.empty())
    // Point Gaussian sphere impostors of each particle's radius: GaussianRadius 1 times the
    // "radius" array with the scale function off; millions of spheres stay interactive.
    add_series(
        view.particles, "GeometryRepresentation",
        [&](int d) {
          return std::vector<std::string>{
              StateXml::values(d, "Representation", {"Point Gaussian"}),
              StateXml::values(d, "ColorArrayName",
                               {"", "", "", "0", by_temperature ? "temperature" : "speed"}),
              StateXml::proxies(d, "LookupTable", {by_temperature ? temperature.lut : speed.lut}),
              StateXml::numbers(d, "ShaderPreset", {1}), // sphere
              StateXml::numbers(d, "ScaleByArray", {1}),
              StateXml::values(d, "SetScaleArray", {"", "", "", "0", "radius"}),
              StateXml::numbers(d, "UseScaleFunction", {0}),
              StateXml::numbers(d, "GaussianRadius", {1})};
        },
        true);

  const Vec3 lower  = view.framed ? view.frame_lower : Vec3(0, 0, 0);
  const Vec3 upper  = view.framed ? view.frame_upper : Vec3(1e-3, 1e-3, 1e-3);
  const auto camera = frame_camera(lower, upper);
  xml.add("views", "RenderView", view_id,
          {StateXml::proxies(view_id, "Representations", shown),
           StateXml::numbers(view_id, "ViewTime", {view.time}),
           StateXml::vec(view_id, "CameraPosition", camera.position),
           StateXml::vec(view_id, "CameraFocalPoint", camera.focal_point),
           StateXml::vec(view_id, "CameraViewUp", camera.view_up),
           StateXml::vec(view_id, "CenterOfRotation", camera.focal_point),
           StateXml::numbers(view_id, "CameraViewAngle", {30})});
  xml.add("misc", "TimeKeeper", keeper,
          {StateXml::proxies(keeper, "TimeSources", readers),
           StateXml::proxies(keeper, "Views", {view_id}),
           StateXml::numbers(keeper, "Time", {view.time})});
  xml.add("animation", "TimeAnimationCue", cue,
          {StateXml::proxies(cue, "AnimatedProxy", {keeper}),
           StateXml::values(cue, "AnimatedPropertyName", {"Time"}),
           StateXml::numbers(cue, "UseAnimationTime", {1})});
  xml.add("animation", "AnimationScene", scene,
          {StateXml::numbers(scene, "AnimationTime", {view.time}),
           StateXml::proxies(scene, "Cues", {cue}),
           StateXml::proxies(scene, "TimeKeeper", {keeper}),
           StateXml::proxies(scene, "ViewModules", {view_id}),
           StateXml::numbers(scene, "PlayMode", {2}), // snap to the data's time steps
           StateXml::numbers(scene, "StartTime", {view.start_time}),
           StateXml::numbers(scene, "EndTime", {view.time})});
  xml.raw(fmt::format("    <Proxy group=\"misc\" type=\"ViewLayout\" id=\"{}\" servers=\"16\">\n"
                      "      <Layout number_of_elements=\"1\">\n"
                      "        <Item direction=\"0\" fraction=\"0.5\" view=\"{}\"/>\n"
                      "      </Layout>\n    </Proxy>\n",
                      layout, view_id));
  xml.list("views", view_id, "RenderView1");
  xml.list("timekeeper", keeper, "TimeKeeper1");
  xml.list("animation", scene, "AnimationScene1");
  xml.list("animation", cue, "TimeAnimationCue1");
  xml.list("layouts", layout, "Layout #1");

  make_directories(dir);
  write_text_atomically(dir / "open_in_paraview.pvsm", xml.text());
}

} // namespace pulvis::dem
