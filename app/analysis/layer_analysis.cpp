#include "app/analysis/layer_analysis.hpp"

#include "app/plots/plot_layer_script.hpp" // generated from plot_layer.py (app/CMakeLists.txt)
#include "app/plots/plot_script.hpp"
#include "dem/analysis/anisotropy.hpp"
#include "dem/analysis/box_packing.hpp"
#include "dem/analysis/surface.hpp"
#include "dem/analysis/tessellation.hpp"
#include "dem/io/clump_insertion.hpp"
#include "dem/io/insertion.hpp"
#include "dem/io/vtk_output.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace pulvis::app {

namespace {
using Json   = nlohmann::ordered_json;
namespace fs = std::filesystem;

Json vec_json(const Vec3& v) {
  return Json::array({v.x, v.y, v.z});
}

std::ofstream open_output(const fs::path& path) {
  std::ofstream out(path);
  if (!out)
    throw RunError(fmt::format("{}: cannot write the analysis file", path.string()));
  out.precision(10);
  return out;
}

void close_output(std::ofstream& out, const fs::path& path) {
  out.close();
  if (!out)
    throw RunError(fmt::format("{}: writing the analysis file failed (disk full?)", path.string()));
}

Json boxes_json(const AnalysisSettings& s, const dem::Grains& g) {
  Json out = Json::array();
  for (const auto& b : s.boxes) {
    const double phi = dem::box_packing_density(g, b.lower, b.upper);
    out.push_back({{"name", b.name},
                   {"lower_m", vec_json(b.lower)},
                   {"upper_m", vec_json(b.upper)},
                   {"packing_density", phi},
                   {"porosity", 1 - phi}});
  }
  return out;
}

Json surface_json(const SurfaceSettings& s, const dem::Grains& g, const fs::path& dir) {
  const double d_min = g.smallest_diameter();
  if (d_min <= 0)
    return {{"skipped", "no particles"}};
  const double h     = d_min / s.nodes_per_diameter;
  const double nodes = std::ceil((s.x1 - s.x0) / h) * std::ceil((s.y1 - s.y0) / h);
  if (nodes > 2e8) {
    log_warn("analysis.surface: {:.3g} nodes (d_min {:.3g} m over {} nodes per diameter) is too "
             "many; the surface analysis is skipped",
             nodes, d_min, s.nodes_per_diameter);
    return {{"skipped", fmt::format("{:.3g} grid nodes exceed 2e8", nodes)}};
  }
  const auto map   = dem::height_map(g, s.x0, s.x1, s.y0, s.y1, h, s.bottom);
  const auto rough = dem::roughness(map);
  const auto cols  = dem::height_profile_x(map);
  // The profile in bins of whole columns.
  const int           bins = std::min(s.bins, map.nx);
  std::vector<double> x(std::size_t(bins), 0.0), z(std::size_t(bins), 0.0);
  for (int b = 0; b < bins; ++b) {
    const int i0 = b * map.nx / bins, i1 = (b + 1) * map.nx / bins;
    for (int i = i0; i < i1; ++i)
      z[std::size_t(b)] += cols[std::size_t(i)] / (i1 - i0);
    x[std::size_t(b)] = s.x0 + 0.5 * (i0 + i1) * map.hx;
  }
  const fs::path path = dir / "height_map.csv";
  auto           out  = open_output(path);
  out << "# surface height z_s [m] on nx x ny nodes at x0 + (i + 1/2) dx, y0 + (j + 1/2) dy; one "
         "row per j\n# nx,ny,x0,y0,dx,dy,bottom\n# "
      << map.nx << ',' << map.ny << ',' << map.x0 << ',' << map.y0 << ',' << map.hx << ',' << map.hy
      << ',' << s.bottom << '\n';
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i)
      out << map.z[std::size_t(j) * std::size_t(map.nx) + std::size_t(i)]
          << (i + 1 < map.nx ? ',' : '\n');
  close_output(out, path);
  return {{"definition",
           "z_s(x, y): top of the highest particle above each grid node, the substrate height "
           "where none covers it; S_a = <|z_s - <z_s>|>, S_q = sqrt(<(z_s - <z_s>)^2>) over the "
           "window (ISO 25178 areal parameters, no filtering)"},
          {"x_m", {s.x0, s.x1}},
          {"y_m", {s.y0, s.y1}},
          {"substrate_height_m", s.bottom},
          {"grid",
           {{"nx", map.nx},
            {"ny", map.ny},
            {"dx_m", map.hx},
            {"dy_m", map.hy},
            {"smallest_diameter_m", d_min},
            {"nodes_per_diameter", s.nodes_per_diameter}}},
          {"mean_height_m", rough.mean_height},
          {"S_a_m", rough.s_a},
          {"S_q_m", rough.s_q},
          {"covered_fraction", rough.covered},
          {"height_profile", {{"x_m", x}, {"mean_height_m", z}}},
          {"file", "analysis/height_map.csv"}};
}

/// Moments of a distribution and its count; null moments where it is empty (an empty layer).
Json moments_json(const dem::Moments& m) {
  if (m.count == 0)
    return {
        {"count", 0}, {"mean", nullptr}, {"std", nullptr}, {"skewness", nullptr}, {"sum", nullptr}};
  return {{"count", m.count},
          {"mean", m.mean},
          {"std", m.std},
          {"skewness", m.skewness},
          {"sum", m.sum}};
}

struct StructureResult {
  Json                json;
  std::vector<double> local_packing; ///< per grain (0: not computed)
  std::vector<double> q_mean;        ///< per grain, of its triangles (0: none)
  std::vector<double> in_layer;      ///< per grain, 1 if projected
};

StructureResult structure_json(const StructureSettings& s, const dem::Grains& g,
                               const dem::Domain& domain, const fs::path& dir) {
  StructureResult r;
  r.local_packing.assign(g.n_grains(), 0.0);
  r.q_mean.assign(g.n_grains(), 0.0);
  r.in_layer.assign(g.n_grains(), 0.0);
  const bool   py = domain.periodic[1];
  const double y0 = domain.lower.y, y1 = domain.upper.y, top_of_slab = s.bottom + s.height;

  // The projected layer: grains whose centre is in the window and the slab.
  std::vector<std::array<double, 2>> xy;
  std::vector<double>                radius;
  std::vector<std::size_t>           of;
  for (std::size_t k = 0; k < g.n_grains(); ++k) {
    const Vec3 c = domain.wrap(g.centre[k]);
    if (c.x < s.x0 || c.x > s.x1 || c.z < s.bottom || c.z > top_of_slab || c.y < y0 || c.y > y1)
      continue;
    xy.push_back({c.x, c.y});
    radius.push_back(g.equivalent_radius(k));
    of.push_back(k);
    r.in_layer[k] = 1;
  }
  const auto tess = dem::planar_tessellation(xy, radius, s.x0, s.x1, y0, y1, false, py);
  const std::array<double, 2> period{0.0, py ? y1 - y0 : 0.0};
  const auto                  q  = dem::q_values(xy, tess.offset, tess.triangles, period);
  const auto                  tg = dem::triangle_geometry(xy, tess.triangles, period);
  std::vector<double>         count(g.n_grains(), 0.0);
  for (std::size_t t = 0; t < q.size(); ++t)
    for (auto v : tess.triangles[t]) {
      r.q_mean[of[v]] += q[t];
      count[of[v]] += 1;
    }
  for (std::size_t k = 0; k < g.n_grains(); ++k)
    if (count[k] > 0)
      r.q_mean[k] /= count[k];
  const auto qm = dem::moments(q);

  const fs::path path = dir / "q_triangles.csv";
  auto           out  = open_output(path);
  out << "x,y,area,q,x1,y1,x2,y2,x3,y3\n";
  for (std::size_t t = 0; t < q.size(); ++t) {
    out << tg.centroid[t][0] << ',' << tg.centroid[t][1] << ',' << tg.area[t] << ',' << q[t];
    for (const auto& v : tg.vertices[t])
      out << ',' << v[0] << ',' << v[1];
    out << '\n';
  }
  close_output(out, path);

  // Local packing: the 3D radical cells in the window, from the slab's bottom to the top of the
  // highest sphere in it.
  double top = s.bottom;
  for (std::size_t i = 0; i < g.n_spheres(); ++i)
    if (g.x[i].x >= s.x0 && g.x[i].x <= s.x1 && g.x[i].z >= s.bottom)
      top = std::max(top, g.x[i].z + g.r[i]);
  std::vector<double> phi;
  if (top > s.bottom) {
    const auto lp =
        dem::local_packing(g, {s.x0, y0, s.bottom}, {s.x1, y1, top}, {false, py, false});
    for (std::size_t k = 0; k < g.n_grains(); ++k) {
      r.local_packing[k] = lp.density[k];
      if (r.in_layer[k] > 0 && lp.interior[k] && lp.density[k] > 0)
        phi.push_back(lp.density[k]);
    }
  }
  const auto pm = dem::moments(phi);
  r.json        = {
             {"definition",
              "radical (Laguerre) Voronoi tessellation (voro++) of the grain centres in the layer "
                     "projected onto the substrate plane, each grain weighted by its volume-equivalent radius; "
                     "C_i = cell centroid - centre; Q_k = A_k (div C)_k / <A> on each dual triangle (Rieser et "
                     "al., PRL 116, 088001, 2016), triangles with a cell on the window's x ends left out. Local "
                     "packing: grain volume over its 3D radical cells' volume, cells clipped by the window, the "
                     "slab bottom and the layer top; statistics over grains in the slab whose cells do not "
                     "touch the window's x ends"},
             {"x_m", {s.x0, s.x1}},
             {"bottom_m", s.bottom},
             {"height_m", s.height},
             {"projected_grains", xy.size()},
             {"triangles", q.size()},
             {"q", moments_json(qm)},
             {"local_packing", moments_json(pm)},
             {"file", "analysis/q_triangles.csv"}};
  return r;
}

} // namespace

Json analyze_layer(const AnalysisSettings& settings, const dem::Grains& grains,
                   const dem::Domain& domain, double time, const fs::path& out_dir) {
  const fs::path dir = out_dir / "analysis";
  fs::create_directories(dir);
  Json j;
  j["time_s"]  = time;
  j["grains"]  = grains.n_grains();
  j["spheres"] = grains.n_spheres();
  if (!settings.boxes.empty())
    j["boxes"] = boxes_json(settings, grains);
  if (settings.surface)
    j["surface"] = surface_json(*settings.surface, grains, dir);
  std::vector<dem::PointArray> arrays{{"radius", grains.r}, {"grain", {}}};
  for (auto k : grains.grain)
    arrays[1].values.push_back(double(k));
  if (settings.structure) {
    auto st         = structure_json(*settings.structure, grains, domain, dir);
    j["structure"]  = st.json;
    auto per_sphere = [&](const std::vector<double>& per_grain, const char* name) {
      dem::PointArray a{name, {}};
      for (auto k : grains.grain)
        a.values.push_back(per_grain[k]);
      arrays.push_back(std::move(a));
    };
    per_sphere(st.local_packing, "local_packing");
    per_sphere(st.q_mean, "q_k");
    per_sphere(st.in_layer, "in_layer");
  }
  dem::VtkSeries layer(dir, "layer");
  dem::write_points(layer, time, grains.x, arrays);
  j["paraview"] = "analysis/layer.pvd";
  if (settings.pictures && (settings.surface || settings.structure)) {
    { // the numbers, for the pictures' titles
      const fs::path path = dir / "analysis.json";
      auto           out  = open_output(path);
      out << j.dump(2) << '\n';
      close_output(out, path);
    }
    (void)run_plot_script(kPlotLayerScript, dir / "plot_layer.py", dir, "analysis: the pictures");
    j["pictures"] = Json::array();
    for (const char* png : {"height_map.png", "q_field.png"})
      if (fs::exists(dir / png))
        j["pictures"].push_back(std::string("analysis/") + png);
  }
  return j;
}

dem::Grains saved_grains(const fs::path& dir, const std::vector<dem::ClumpShape>& shapes,
                         const dem::Domain& domain) {
  dem::ParticleStore p;
  dem::BodyStore     bodies;
  std::uint32_t      next_id = 0, next_body = 0;
  const fs::path     spheres = dir / "final_particles.csv", clumps = dir / "final_bodies.csv";
  if (!fs::exists(spheres))
    throw InputError(fmt::format("{}: no final_particles.csv (is it the output folder of a "
                                 "finished `pulvis run`?)",
                                 dir.string()));
  // The particle file lists clumps' sub-spheres too (body >= 0); read_particle_file skips them,
  // and the bodies file restores them from their poses.
  (void)dem::read_particle_file(p, spheres.string(), 0, 1.0, next_id, true);
  if (fs::exists(clumps))
    (void)dem::read_body_file(p, bodies, shapes, clumps.string(), 1.0, 0, next_id, next_body);
  p.n_local = p.x.size();
  return dem::grains_of(p, bodies, shapes, dem::periods(domain));
}

} // namespace pulvis::app
