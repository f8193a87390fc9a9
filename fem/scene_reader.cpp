#include "fem/scene_reader.hpp"

#include "fem/gmsh_check.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <cmath>

namespace pulvis::fem {
namespace {

const std::vector<std::string> kFaceNames = {"x_min", "x_max", "y_min",  "y_max",
                                             "z_min", "z_max", "bottom", "top"};

/// Refuses a material name that `substrate.materials` does not define, at its key.
void known_material(const SubstrateSettings& s, const SceneNode& n, const std::string& key,
                    const std::string& name) {
  try {
    (void)s.material_index(name);
  } catch (const InputError&) {
    std::string known;
    for (const auto& m : s.materials)
      known += (known.empty() ? "" : ", ") + m.name;
    n.fail(key, fmt::format("not a material of substrate.materials ({})", known));
  }
}

Material read_material(const std::string& name, const SceneNode& n) {
  Material m;
  m.name          = name;
  m.conductivity  = n.number("conductivity", Range::positive());
  m.density       = n.number("density", Range::positive());
  m.heat_capacity = n.number("heat_capacity", Range::positive());
  if (n.has("initial_temperature"))
    m.initial_temperature = n.number("initial_temperature", Range::positive());
  n.finish();
  return m;
}

Vec3 box_corner(const SceneNode& n, const std::string& key) {
  return n.vector(key);
}

void check_box(const SceneNode& n, const Vec3& lo, const Vec3& hi, bool need_z) {
  for (int d = 0; d < (need_z ? 3 : 2); ++d)
    if (!(hi[d] > lo[d]))
      n.fail("upper", fmt::format("upper must exceed lower along every axis (axis {}: {} <= {})", d,
                                  hi[d], lo[d]));
}

MeshSettings read_mesh(const SceneNode& n, SubstrateSettings& s) {
  MeshSettings m;
  if (n.has("gmsh")) {
    const SceneNode g    = n.child("gmsh");
    m.source             = MeshSource::gmsh;
    m.gmsh_file          = g.file_path("file");
    const SceneNode mats = g.child("materials");
    if (!mats.is_map() || mats.keys().empty())
      mats.fail("", "a map material name -> physical tag (integer) is required");
    for (const auto& key : mats.keys()) {
      known_material(s, mats, key, key);
      const SceneNode tag = mats.entry(key);
      const double    v   = tag.as_number(Range::non_negative());
      if (v != std::floor(v))
        mats.fail(key, "a physical tag is a non-negative integer");
      m.gmsh_materials[static_cast<int>(v)] = key;
    }
    g.finish();
    std::set<int> tags;
    for (const auto& [tag, name] : m.gmsh_materials)
      tags.insert(tag);
    try {
      check_gmsh_file(m.gmsh_file, tags);
    } catch (const InputError& e) {
      g.fail("file", e.what());
    }
  } else {
    m.source     = MeshSource::boxes;
    m.lower      = box_corner(n, "lower");
    m.upper      = box_corner(n, "upper");
    const auto c = n.numbers("cells");
    if (c.size() != 3)
      n.fail("cells", "a list of 3 cell counts [nx, ny, nz] is required");
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i] < 1 || c[i] != std::floor(c[i]) || c[i] > 100000)
        n.fail("cells", fmt::format("item {} must be an integer in [1, 100000]", i));
      m.cells[i] = static_cast<unsigned>(c[i]);
    }
    check_box(n, m.lower, m.upper, true);
    m.material = n.text("material");
    known_material(s, n, "material", m.material);
    if (n.has("blocks")) {
      for (const auto& b : n.list("blocks")) {
        MaterialBlock blk;
        blk.material = b.text("material");
        known_material(s, b, "material", blk.material);
        blk.lower = b.vector("lower");
        blk.upper = b.vector("upper");
        check_box(b, blk.lower, blk.upper, true);
        for (int d = 0; d < 3; ++d)
          if (blk.lower[d] >= m.upper[d] || blk.upper[d] <= m.lower[d])
            b.fail("lower", fmt::format("the block lies outside the mesh along {} (mesh [{:g}, "
                                        "{:g}]): it would mark no cell",
                                        "xyz"[d], m.lower[d], m.upper[d]));
        b.finish();
        m.blocks.push_back(blk);
      }
    }
  }
  m.global_refinements = static_cast<unsigned>(n.integer("global_refinements", 0, 0, 6));
  if (const auto tr = n.optional_child("top_refinement")) {
    m.top_refinement_levels = static_cast<unsigned>(tr->integer("levels", 1, 8));
    m.top_refinement_depth  = tr->number("depth", Range::positive());
    tr->finish();
  }
  n.finish();
  return m;
}

BoundaryCondition read_boundary(const SceneNode& b, MeshSource source) {
  BoundaryCondition bc;
  if (b.has("faces")) {
    for (const auto& f : b.list("faces")) {
      const std::string name = f.as_text();
      bool              ok   = false;
      for (const auto& k : kFaceNames)
        ok = ok || k == name;
      if (!ok) {
        std::string allowed;
        for (const auto& k : kFaceNames)
          allowed += (allowed.empty() ? "" : ", ") + k;
        f.fail("", fmt::format("'{}' is not a face; allowed: {}", name, allowed));
      }
      bc.faces.push_back(name);
    }
  }
  if (b.has("ids")) {
    for (double v : b.numbers("ids")) {
      if (v < 0 || v != std::floor(v) || v > 255)
        b.fail("ids", "boundary ids are integers in [0, 255]");
      bc.ids.push_back(static_cast<unsigned>(v));
    }
  }
  if (bc.faces.empty() && bc.ids.empty())
    b.fail("faces", "name the boundary parts with `faces` (boxes) or `ids` (Gmsh tags)");
  if (source == MeshSource::gmsh && !bc.faces.empty())
    b.fail("faces", "a Gmsh mesh names its boundary parts by physical tag: use `ids`");

  const std::string type =
      b.choice("type", {"dirichlet", "natural", "coupled", "insulated"}, std::string("natural"));
  bc.dirichlet = type == "dirichlet";
  bc.coupled   = type == "coupled";
  if (bc.dirichlet) {
    if (b.has("temperature")) {
      bc.temperature.times  = {0.0};
      bc.temperature.values = {b.number("temperature", Range::positive())};
    } else if (const auto sch = b.optional_child("schedule")) {
      bc.temperature.times  = sch->numbers("times");
      bc.temperature.values = sch->numbers("temperatures");
      if (bc.temperature.times.empty() ||
          bc.temperature.times.size() != bc.temperature.values.size())
        sch->fail("times", "`times` and `temperatures` need the same, non-zero length");
      for (std::size_t i = 1; i < bc.temperature.times.size(); ++i)
        if (!(bc.temperature.times[i] > bc.temperature.times[i - 1]))
          sch->fail("times", "times must increase strictly");
      for (double v : bc.temperature.values)
        if (!(v > 0))
          sch->fail("temperatures", "temperatures are positive (K)");
      sch->finish();
    } else {
      b.fail("temperature", "a Dirichlet boundary needs `temperature` or `schedule`");
    }
    for (const char* k : {"flux", "convection", "radiation"})
      if (b.has(k))
        b.fail(k, "a Dirichlet boundary takes no flux, convection or radiation");
  } else if (type == "insulated") {
    for (const char* k : {"flux", "convection", "radiation", "temperature", "schedule"})
      if (b.has(k))
        b.fail(k, "an insulated boundary takes no further keys");
  } else {
    if (b.has("temperature") || b.has("schedule"))
      b.fail(b.has("temperature") ? "temperature" : "schedule",
             "a prescribed temperature needs `type: dirichlet`");
    bc.flux = b.number("flux", 0.0);
    if (const auto c = b.optional_child("convection")) {
      bc.convection_h    = c->number("h", Range::non_negative());
      bc.gas_temperature = c->number("gas_temperature", Range::positive());
      c->finish();
    }
    if (const auto r = b.optional_child("radiation")) {
      bc.emissivity             = r->number("emissivity", Range::unit_closed());
      bc.background_temperature = r->number("background_temperature", Range::positive());
      r->finish();
    }
  }
  b.finish();
  return bc;
}

} // namespace

SubstrateSettings read_substrate(const SceneNode& node) {
  if (!node.is_map())
    node.fail("", "`substrate` is a map (materials, mesh, boundaries, ...)");
  SubstrateSettings s;
  const SceneNode   mats = node.child("materials");
  if (!mats.is_map() || mats.keys().empty())
    mats.fail("", "a map of material name -> {conductivity, density, heat_capacity} is required");
  for (const auto& name : mats.keys())
    s.materials.push_back(read_material(name, mats.entry(name)));

  s.mesh                = read_mesh(node.child("mesh"), s);
  s.initial_temperature = node.number("initial_temperature", 293.15, Range::positive());
  s.degree              = static_cast<unsigned>(node.integer("degree", 1, 1, 2));
  if (s.mesh.source == MeshSource::boxes) // a Gmsh mesh is counted when read (heat_solver.cc)
    refuse_oversized_substrate(
        estimated_cells(s.mesh, double(s.mesh.cells[0]) * s.mesh.cells[1] * s.mesh.cells[2],
                        s.mesh.upper.z - s.mesh.lower.z),
        s.degree,
        fmt::format("{}: substrate.mesh (cells [{}, {}, {}], global_refinements {}, top_refinement "
                    "levels {})",
                    node.child("mesh").where(), s.mesh.cells[0], s.mesh.cells[1], s.mesh.cells[2],
                    s.mesh.global_refinements, s.mesh.top_refinement_levels));
  s.lumped_mass = node.boolean("lumped_mass", false);

  if (const auto t = node.optional_child("time")) {
    const std::string scheme =
        t->choice("scheme", {"backward_euler", "crank_nicolson"}, std::string("backward_euler"));
    s.theta           = scheme == "crank_nicolson" ? 0.5 : 1.0;
    s.time_step       = t->number("step", 0.0, Range::non_negative());
    s.output_interval = t->number("output_interval", 0.0, Range::non_negative());
    t->finish();
  }
  if (const auto sol = node.optional_child("solver")) {
    s.solver_tolerance = sol->number("tolerance", 1e-12, Range{1e-16, 1e-3});
    s.newton_tolerance = sol->number("newton_tolerance", 1e-10, Range{1e-16, 1e-2});
    const std::string pre =
        sol->choice("preconditioner", {"auto", "amg", "jacobi"}, std::string("auto"));
    s.preconditioner = pre == "amg"      ? SubstrateSettings::Preconditioner::amg
                       : pre == "jacobi" ? SubstrateSettings::Preconditioner::jacobi
                                         : SubstrateSettings::Preconditioner::automatic;
    s.max_newton_iterations =
        static_cast<unsigned>(sol->integer("max_newton_iterations", 25, 1, 200));
    sol->finish();
  }
  if (node.has("boundaries")) {
    // Each boundary part takes one condition: a second one for the same face or id is refused
    // here, where the entry's line is known (3D ids: x_min 0 .. z_max 5, bottom = z_min, top).
    std::map<unsigned, std::size_t> owner;
    const auto                      list = node.list("boundaries");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const auto& b = list[k];
      s.boundaries.push_back(read_boundary(b, s.mesh.source));
      std::vector<std::pair<unsigned, std::string>> parts;
      for (const auto& f : s.boundaries.back().faces) {
        const auto at = std::find(kFaceNames.begin(), kFaceNames.end(), f) - kFaceNames.begin();
        parts.emplace_back(at < 6 ? unsigned(at) : unsigned(at - 2), "faces");
      }
      for (unsigned id : s.boundaries.back().ids)
        parts.emplace_back(id, "ids");
      for (const auto& [id, key] : parts) {
        const auto [it, fresh] = owner.emplace(id, k);
        if (!fresh && it->second != k)
          b.fail(key, fmt::format("boundary id {} already has a condition from boundaries[{}]; "
                                  "each boundary part takes one",
                                  id, it->second));
      }
    }
  }
  node.finish();
  return s;
}

} // namespace pulvis::fem
