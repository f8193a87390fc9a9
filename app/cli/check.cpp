#include "app/cli/check.hpp"

#include "app/output/cohesion_json.hpp"
#include "app/output/contact_json.hpp"
#include "dem/contact/effective_moduli.hpp"
#include "dem/contact/pair_params.hpp"

#include <nlohmann/json.hpp>

#ifdef PULVIS_HAVE_DEALII
#include "coupling/stability.hpp"
#include "fem/substrate.hpp"
#endif

#include <cmath>
#include <numbers>
#include <variant>
#include <vector>

namespace pulvis::app {

namespace {
using Json = nlohmann::ordered_json;

const char* wall_type(const dem::Wall& w) {
  switch (w.geometry().index()) {
  case 0:
    return "plane";
  case 1:
    return "box";
  case 2:
    return "cylinder";
  default:
    return "mesh";
  }
}

/// The narrowest gap between each moving wall and each plane wall at the start: the least height
/// of its surface's points above the plane (exact for boxes and meshes; a cylinder's 48-gon is
/// within 0.2 % of its radius). A particle wider than the gap that is caught there is squeezed
/// by a prescribed motion, which no contact force slows (docs/clumps.md, "Depth limit").
Json wall_gaps(const std::vector<dem::Wall>& walls) {
  Json out = Json::array();
  for (const auto& m : walls) {
    if (!m.motion().moves() || std::holds_alternative<dem::PlaneGeometry>(m.geometry()))
      continue;
    std::vector<Vec3>                         points;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    dem::wall_surface(m.geometry(), points, triangles);
    for (const auto& w : walls) {
      const auto* plane = std::get_if<dem::PlaneGeometry>(&w.geometry());
      if (!plane)
        continue;
      const Vec3 origin = w.pose().to_world(plane->point);
      const Vec3 normal = w.pose().direction_to_world(plane->normal);
      double     gap    = INFINITY;
      for (const auto& q : points)
        gap = std::min(gap, dot(m.pose().to_world(q) - origin, normal));
      if (gap > 0 && std::isfinite(gap))
        out.push_back({{"wall", m.name()}, {"above", w.name()}, {"gap_m", gap}});
    }
  }
  return out;
}

/// The derived parameters of every pair of materials, for orientation with speed-dependent values
/// for two particles of the geometric-mean diameter.
std::vector<std::pair<std::string, dem::PairReport>> pair_reports(const Scene& scene) {
  const auto&          ds = scene.dem;
  const auto&          st = ds.settings;
  const dem::PairTable pairs(st.materials, st.contact);
  const double r = 0.5 * std::sqrt(ds.time_step.smallest_diameter * ds.time_step.largest_diameter);
  std::vector<std::pair<std::string, dem::PairReport>> out;
  for (std::size_t a = 0; a < st.materials.size(); ++a)
    for (std::size_t b = a; b < st.materials.size(); ++b) {
      const double m = st.materials[a].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      out.emplace_back(st.materials[a].name + "-" + st.materials[b].name,
                       dem::report_pair(st.contact, pairs(a, b), r, m));
    }
  return out;
}

/// The explicit dashpots at the deepest contact a run allows (the depth limit) on the lightest
/// contact of the smallest body, against the step (damping_limit.hpp): c dt / m_eff with
/// m_eff = f m* along the normal and (2/7) f m* along the surface, f the lightest fraction of a
/// body a contact moves. Velocity Verlet multiplies the contact's relative velocity by
/// 1 - c dt / m_eff per step: beyond 1 the dashpot reverses the motion every step, beyond 2 it
/// diverges (docs/clumps.md, "The squeeze that was a damping instability"). Pairs: the powder's
/// materials with themselves (two such bodies) and with each wall's (a body on the wall).
Json dashpot_json(const Scene& scene) {
  const auto&          ds = scene.dem;
  const auto&          st = ds.settings;
  const auto&          ts = ds.time_step;
  const dem::PairTable table(st.materials, st.contact,
                             dem::ConductionOptions{st.heat.radius_exponent}, st.core,
                             st.max_overlap_fraction, st.damping_limit);
  const double         r_body = 0.5 * ts.smallest_particle_diameter;
  const double         r_sub  = 0.5 * ts.smallest_diameter;
  const double         f      = st.damping_limit.mass_fraction;
  const double         xi     = st.max_overlap_fraction * r_body;
  double               normal = 0, tangential = 0;
  std::string          worst;
  for (const auto& ins : ds.insertions)
    for (std::size_t a = 0; a < st.materials.size(); ++a) {
      if (st.materials[a].name != ins.material)
        continue;
      const double mass =
          st.materials[a].density * std::numbers::pi / 6 * 8 * r_body * r_body * r_body;
      auto weigh = [&](std::size_t b, double r_star, double m_star, const std::string& what) {
        const auto   d = dem::dashpots_of(st.contact, table(a, b), xi, r_star, m_star, st.dt);
        const double n = d.normal * st.dt / (f * m_star);
        const double t = d.tangential * st.dt / (2.0 / 7.0 * f * m_star);
        if (std::max(n, t) > std::max(normal, tangential))
          worst = what;
        normal     = std::max(normal, n);
        tangential = std::max(tangential, t);
      };
      weigh(a, 0.5 * r_sub, 0.5 * mass, st.materials[a].name + "-" + st.materials[a].name);
      for (const auto& w : ds.walls)
        weigh(w.material(), r_sub, mass, st.materials[a].name + " on wall '" + w.name() + "'");
    }
  return {{"overlap_m", xi},  {"body_diameter_m", 2 * r_body}, {"contact_mass_fraction", f},
          {"normal", normal}, {"tangential", tangential},      {"worst_contact", worst}};
}

Json build(const Scene& scene) {
  const auto& ds = scene.dem;
  const auto& st = ds.settings;
  Json        j;
  j["scene"]  = scene.file;
  j["title"]  = ds.title;
  j["domain"] = {
      {"lower", {st.domain.lower.x, st.domain.lower.y, st.domain.lower.z}},
      {"upper", {st.domain.upper.x, st.domain.upper.y, st.domain.upper.z}},
      {"periodic", {st.domain.periodic[0], st.domain.periodic[1], st.domain.periodic[2]}}};
  j["contact_law"] = contact_law_json(st.contact);
  Json jp          = Json::array();
  for (const auto& [pair, report] : pair_reports(scene)) {
    Json e{{"pair", pair}};
    for (const auto& entry : report)
      e[entry.key] = entry.value;
    jp.push_back(e);
  }
  j["material_pairs"] = jp;
  Json ins            = Json::array();
  for (const auto& r : ds.insertions)
    ins.push_back({{"name", r.name},
                   {"material", r.material},
                   {"estimated_count", std::round(r.estimated_count)},
                   {"estimated_bodies", std::round(r.estimated_bodies)},
                   {"bulk_volume_m3", r.volume}});
  Json templates = Json::array();
  for (const auto& t : ds.shapes) {
    const auto& u = t.properties;
    const auto& d = t.descriptors;
    templates.push_back({{"name", t.name()},
                         {"spheres", t.spheres.size()},
                         {"volume_m3", u.volume},
                         {"equivalent_diameter_m", t.equivalent_diameter()},
                         {"surface_area_m2", u.surface_area},
                         {"principal_moments_per_density_m5", u.principal},
                         {"relative_error", u.relative_error},
                         {"exact", u.exact},
                         {"aspect_ratio", d.aspect},
                         {"elongation_ratio", d.elongation},
                         {"flatness_ratio", d.flatness},
                         {"sphericity", d.sphericity}});
  }
  if (!templates.empty())
    j["templates"] = templates;
  j["particles"] = {{"estimated_count", std::round(ds.estimated_particles)},
                    {"estimated_bodies", std::round(ds.estimated_bodies)},
                    {"smallest_diameter_m", ds.time_step.smallest_diameter},
                    {"largest_diameter_m", ds.time_step.largest_diameter},
                    {"smallest_body_diameter_m", ds.time_step.smallest_particle_diameter},
                    {"largest_body_diameter_m", ds.time_step.largest_particle_diameter},
                    {"insertions", ins}};
  const auto& ts = ds.time_step;
  {
    std::vector<char> used(st.materials.size(), 0);
    for (const auto& r : ds.insertions)
      for (std::size_t m = 0; m < st.materials.size(); ++m)
        if (st.materials[m].name == r.material)
          used[m] = 1;
    std::vector<std::uint16_t> walls;
    for (const auto& w : ds.walls)
      walls.push_back(w.material());
    const auto c = cohesion_json(
        st, used, {ts.smallest_particle_diameter, ts.median_diameter, ts.largest_particle_diameter},
        walls);
    if (!c.is_null())
      j["cohesion"] = c;
  }
  j["time_step"] = {{"rayleigh_time_s", ts.rayleigh},
                    {"hertz_contact_time_s", ts.contact_time},
                    {"max_speed_m_per_s", ts.max_speed},
                    {"pair_closing_speed_m_per_s", ts.pair_closing_speed},
                    {"wall_closing_speed_m_per_s", ts.wall_closing_speed},
                    {"critical_step_s", ts.bound},
                    {"chosen_step_s", ts.chosen},
                    {"automatic", ts.automatic},
                    {"steps_per_contact", ts.contact_time / ts.chosen}};
  {
    // The stiff core (overlap_core.hpp) for a sphere of the median diameter of the first
    // material on a plane: its spring against the soft law's stiffness at the onset.
    const auto& core = st.core;
    Json        jc   = {{"enabled", core.enabled}};
    if (core.enabled && !st.materials.empty() && ts.median_diameter > 0) {
      const dem::Material& m      = st.materials[0];
      const double         r      = 0.5 * ts.median_diameter;
      const double         mass   = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      const double         w      = 2 * std::numbers::pi / (core.steps_per_period * ts.chosen);
      const double         onset  = core.onset * st.max_overlap_fraction * r;
      const double         e_star = dem::effective_youngs(m, m);
      jc["onset_fraction_of_depth_limit"]          = core.onset;
      jc["steps_per_period"]                       = core.steps_per_period;
      jc["median_onset_overlap_m"]                 = onset;
      jc["median_stiffness_N_per_m"]               = mass * w * w;
      jc["median_soft_stiffness_at_onset_N_per_m"] = 2 * e_star * std::sqrt(r * onset);
    }
    j["contact_core"]  = jc;
    j["dashpots"]      = dashpot_json(scene);
    const auto& lim    = st.damping_limit;
    j["damping_limit"] = {{"enabled", lim.enabled},
                          {"fraction", lim.fraction},
                          {"contact_mass_fraction", lim.mass_fraction}};
  }
  if (ds.settings.heat.enabled) {
    const auto& tt  = ds.thermal_times;
    auto        fin = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
    j["heat"]       = {{"contact_time_constant_s", fin(tt.contact)},
                       {"wall_time_constant_s", fin(tt.wall)},
                       {"convection_time_constant_s", fin(tt.convection)},
                       {"radiation_time_constant_s", fin(tt.radiation)},
                       {"shortest_time_constant_s", fin(tt.shortest())},
                       {"steps_per_shortest_time_constant", fin(tt.shortest() / ts.chosen)},
                       {"softening", ds.settings.heat.softening},
                       {"softening_floor_temperature_K", fin(ds.settings.heat.floor_temperature())}};
  }
  j["end_time_s"] = ds.t_end;
  if (const auto& b = scene.build) {
    j["build"] = {{"layers", b->layers},
                  {"layer_thickness_m", b->layer_thickness},
                  {"spreader", ds.walls[b->spreader].name()},
                  {"first_gap_m", b->gap},
                  {"last_gap_m", b->gap + b->layer_thickness * (b->layers - 1)},
                  {"speed_m_per_s", b->speed},
                  {"return_speed_m_per_s", b->return_speed},
                  {"travel_m", b->travel},
                  {"lift_m", b->lift},
                  {"dwell_s", b->dwell},
                  {"dose_factor", b->dose_factor},
                  {"fall_time_s", b->fall_time},
                  {"dose_times_s", b->dose_time},
                  {"cycles_end_s", b->end}};
    if (const auto& part = b->part) {
      j["build"]["part"] = {{"footprint_m", {part->x0, part->x1, part->y0, part->y1}},
                            {"area_m2", part->area()},
                            {"wall", ds.walls[part->wall].name()}};
      if (scene.has_substrate)
        j["build"]["part"]["fusion_temperature_K"] = part->fusion_temperature;
    }
  }
  j["steps_to_run"]              = std::ceil(ds.t_end / ts.chosen);
  j["neighbor_skin_m"]           = st.skin;
  const double mem               = dem::estimate_memory(ds, ds.estimated_particles);
  j["memory_estimate_bytes"]     = std::round(mem);
  j["memory_per_particle_bytes"] = ds.estimated_particles > 0 ? mem / ds.estimated_particles : 0.0;
  Json walls                     = Json::array();
  for (const auto& w : ds.walls)
    walls.push_back({{"name", w.name()},
                     {"type", wall_type(w)},
                     {"material", st.materials[w.material()].name},
                     {"moves", w.motion().moves()},
                     {"motion_ends_s", w.motion().end_time()}});
  j["walls"] = walls;
  if (Json gaps = wall_gaps(ds.walls); !gaps.empty())
    j["wall_gaps"] = gaps;
  j["phases"] = {{"settle_max_time_s", ds.phases.settle_max_time},
                 {"settle_kinetic_energy_per_particle_J", ds.phases.settle_ke},
                 {"stop_when_static", ds.phases.stop_when_static},
                 {"static_kinetic_energy_per_particle_J", ds.phases.static_ke}};
  j["output"] = {{"interval_s", ds.output.interval}, {"vtk_interval_s", ds.output.vtk_interval}};
  return j;
}
/// Lines for `pulvis check` on the coupling: scheme, macro step, the stability estimate.
std::string coupling_report(const Scene& scene) {
  if (!scene.coupling_resolved)
    return {};
  const auto& s = scene.stability;
  const auto& o = scene.coupling;
  std::string out;
  out += fmt::format("coupling         {} scheme", to_string(o.scheme));
  if (o.scheme == CouplingScheme::implicit)
    out += fmt::format(" ({} relaxation, factor {:g}, tolerance {:g} K, at most {} iterations)",
                       to_string(o.relaxation), o.omega, o.tolerance, o.max_iterations);
  out += fmt::format("; macro step {:.4g} s = {} DEM steps{}\n", scene.macro_step.seconds(),
                     scene.macro_step.dem_steps(),
                     scene.macro_step.automatic()
                         ? fmt::format(" (automatic: {:g} of min(substrate mesh "
                                       "time {:.3g} s, powder wall time {:.3g} s))",
                                       scene.macro_step_choice.fraction, s.substrate_time,
                                       s.powder_time)
                         : "");
  out += fmt::format(
      "stability        Dirichlet-Neumann factor Y_powder/Y_substrate = {:.3g} / {:.3g} "
      "W/(m^2 K) = {:.3g}: {} (particles take the plate temperature, the substrate "
      "takes the heat); optimal relaxation {:.3g}\n",
      s.powder_admittance, s.substrate_admittance, s.factor(),
      s.factor() < 1 ? "stable" : "UNSTABLE for the explicit scheme", s.optimal_relaxation());
  out += fmt::format(
      "stability        the reversed assignment (substrate takes temperature, particles "
      "take heat) would have the factor {:.3g}: {}\n",
      s.reversed_factor(), s.reversed_factor() < 1 ? "stable" : "unstable");
  return out;
}

} // namespace

std::string substrate_lines(const Scene& scene) {
  std::string out;
#ifdef PULVIS_HAVE_DEALII
  if (scene.has_substrate)
    out = fem::substrate_check_report(*scene.substrate);
#endif
  return out + coupling_report(scene); // empty unless a substrate's coupling was resolved
}

std::string check_report_json(const Scene& scene) {
  Json j =
      scene.has_particles ? build(scene) : Json{{"scene", scene.file}, {"end_time_s", scene.t_end}};
  if (scene.has_substrate)
    j["substrate_report"] = substrate_lines(scene);
  if (scene.coupling_resolved) {
    const auto& s = scene.stability;
    j["coupling"] = {{"scheme", to_string(scene.coupling.scheme)},
                     {"relaxation", to_string(scene.coupling.relaxation)},
                     {"macro_step_s", scene.macro_step.seconds()},
                     {"macro_step_dem_steps", scene.macro_step.dem_steps()},
                     {"macro_step_automatic", scene.macro_step.automatic()},
                     {"substrate_mesh_time_s", s.substrate_time},
                     {"powder_wall_time_s", s.powder_time},
                     {"powder_admittance_W_per_m2K", s.powder_admittance},
                     {"substrate_admittance_W_per_m2K", s.substrate_admittance},
                     {"amplification_factor", s.factor()},
                     {"reversed_amplification_factor", s.reversed_factor()},
                     {"optimal_relaxation", s.optimal_relaxation()},
                     {"explicit_stable", s.factor() < 1}};
  }
  return j.dump(2) + "\n";
}

std::string check_report(const Scene& scene) {
  if (!scene.has_particles)
    return fmt::format("scene            {}\nend time         {:g} s\n{}", scene.file, scene.t_end,
                       substrate_lines(scene));
  const Json  j  = build(scene);
  const auto& ts = j["time_step"];
  std::string s;
  s += fmt::format("scene            {}{}\n", scene.file,
                   scene.dem.title.empty() ? "" : "  (" + scene.dem.title + ")");
  s += fmt::format("contact models   {}\n", scene.dem.settings.contact.describe());
  for (const auto& [pair, report] : pair_reports(scene)) {
    s += fmt::format("  pair {:<18}", pair);
    for (std::size_t k = 0; k < report.size(); ++k)
      s += fmt::format("{}{} = {:.4g}", k ? ", " : " ", report[k].symbol, report[k].value);
    s += "\n";
  }
  const auto& jpart = j["particles"];
  if (const double bodies = jpart["estimated_bodies"].get<double>(); bodies > 0) {
    double in_clumps = 0; // sub-spheres
    for (const auto& r : jpart["insertions"])
      if (r["estimated_bodies"].get<double>() > 0)
        in_clumps += r["estimated_count"].get<double>();
    const double all = jpart["estimated_count"].get<double>();
    s += fmt::format("particles        about {:.0f} clumps of {:.0f} sub-spheres{} (sphere "
                     "diameters {:.3g} .. {:.3g} m; clumps d_eq {:.3g} .. {:.3g} m)\n",
                     bodies, in_clumps,
                     all > in_clumps ? fmt::format(" and {:.0f} spheres", all - in_clumps) : "",
                     jpart["smallest_diameter_m"].get<double>(),
                     jpart["largest_diameter_m"].get<double>(),
                     jpart["smallest_body_diameter_m"].get<double>(),
                     jpart["largest_body_diameter_m"].get<double>());
  } else
    s += fmt::format("particles        about {:.0f} (diameters {:.3g} .. {:.3g} m)\n",
                     jpart["estimated_count"].get<double>(),
                     jpart["smallest_diameter_m"].get<double>(),
                     jpart["largest_diameter_m"].get<double>());
  for (const auto& r : jpart["insertions"]) {
    const double bodies = r["estimated_bodies"].get<double>();
    s += fmt::format("  {:<16} {}{:.0f} {} of {}, bulk volume {:.4g} m^3\n",
                     r["name"].get<std::string>(),
                     bodies > 0 ? fmt::format("{:.0f} clumps, ", bodies) : std::string(),
                     r["estimated_count"].get<double>(), bodies > 0 ? "sub-spheres" : "particles",
                     r["material"].get<std::string>(), r["bulk_volume_m3"].get<double>());
  }
  if (j.contains("templates"))
    for (const auto& t : j["templates"]) {
      const auto& m = t["principal_moments_per_density_m5"];
      s += fmt::format(
          "  template {:<12} {} spheres, union volume {:.4g} m^3 ({}), d_eq {:.4g} m, "
          "I/rho = {:.4g}, {:.4g}, {:.4g} m^5, aspect {:.3f}, elongation {:.3f}\n",
          t["name"].get<std::string>(), t["spheres"].get<std::size_t>(),
          t["volume_m3"].get<double>(),
          t["exact"].get<bool>() ? std::string("exact")
                                 : fmt::format("+-{:.1e}", t["relative_error"].get<double>()),
          t["equivalent_diameter_m"].get<double>(), m[0].get<double>(), m[1].get<double>(),
          m[2].get<double>(), t["aspect_ratio"].get<double>(), t["elongation_ratio"].get<double>());
    }
  if (j.contains("cohesion"))
    s += cohesion_lines(j["cohesion"]);
  s += fmt::format("Rayleigh time    {:.4g} s (smallest particle)\n",
                   ts["rayleigh_time_s"].get<double>());
  // An adhesive normal law's contact time is the shorter of the impact and its neck's period.
  const bool adhesive = scene.dem.settings.contact.get<dem::NormalRole>().visit(
      []<class Normal>() { return dem::is_adhesive<Normal>; });
  s += fmt::format(
      "{}{:.4g} s at closing speeds of {:.3g} m/s (pairs head-on at the largest "
      "expected speed {:.3g} m/s) and {:.3g} m/s (walls){}\n",
      adhesive ? "contact time     " : "Hertz contact    ",
      ts["hertz_contact_time_s"].get<double>(), ts["pair_closing_speed_m_per_s"].get<double>(),
      ts["max_speed_m_per_s"].get<double>(), ts["wall_closing_speed_m_per_s"].get<double>(),
      adhesive ? " (the Hertz impact, or the adhesive neck's half period if shorter)" : "");
  s += fmt::format(
      "time step        {:.4g} s ({}), critical bound {:.4g} s, {:.0f} steps per contact\n",
      ts["chosen_step_s"].get<double>(),
      ts["automatic"].get<bool>() ? "automatic" : "from the scene",
      ts["critical_step_s"].get<double>(), ts["steps_per_contact"].get<double>());
  if (const auto& c = j["contact_core"]; c["enabled"].get<bool>() && c.contains("steps_per_period"))
    s += fmt::format("stiff core       beyond {:.0f} % of the depth limit ({:.3g} m for a median "
                     "sphere on a wall), a spring of {:g} steps' period: {:.3g} N/m, {:.3g} times "
                     "the soft law's stiffness there\n",
                     100 * c["onset_fraction_of_depth_limit"].get<double>(),
                     c["median_onset_overlap_m"].get<double>(), c["steps_per_period"].get<double>(),
                     c["median_stiffness_N_per_m"].get<double>(),
                     c["median_stiffness_N_per_m"].get<double>() /
                         c["median_soft_stiffness_at_onset_N_per_m"].get<double>());
  else
    s += "stiff core       off (contact.core: off)\n";
  if (const auto& d = j["damping_limit"]; d["enabled"].get<bool>())
    s += fmt::format("damping limit    c dt / m* <= {:.3g} normal, {:.3g} tangential (kappa {:g} "
                     "times the lightest a contact finds a body, {:.3g} of its mass)\n",
                     d["fraction"].get<double>() * d["contact_mass_fraction"].get<double>(),
                     d["fraction"].get<double>() * d["contact_mass_fraction"].get<double>() * 2 / 7,
                     d["fraction"].get<double>(), d["contact_mass_fraction"].get<double>());
  else
    s += "damping limit    off (contact.damping_limit: off)\n";
  if (j.contains("dashpots")) {
    const auto&  d = j["dashpots"];
    const double n = d["normal"].get<double>(), t = d["tangential"].get<double>();
    s +=
        fmt::format("dashpots         c dt / m_eff = {:.3g} normal, {:.3g} tangential at the depth "
                    "limit ({:.3g} m) of the smallest body (d = {:.3g} m, {:.3g} of its mass at a "
                    "contact), worst {}: {}\n",
                    n, t, d["overlap_m"].get<double>(), d["body_diameter_m"].get<double>(),
                    d["contact_mass_fraction"].get<double>(), d["worst_contact"].get<std::string>(),
                    std::max(n, t) <= 1 ? "no reversal (<= 1)"
                    : std::max(n, t) < 2
                        ? "the dashpot reverses the relative motion every step (1 to 2)"
                        : "the explicit dashpot diverges (>= 2): keep contact.damping_limit on, "
                          "or lower time.step");
  }
  if (j.contains("heat")) {
    const auto& h   = j["heat"];
    auto        val = [&](const char* k) {
      return h[k].is_null() ? std::string("-") : fmt::format("{:.4g} s", h[k].get<double>());
    };
    s += fmt::format(
        "thermal          time constants of the smallest particle: contacts {}, wall {}, "
        "convection {}, radiation {}; shortest = {} mechanical steps\n",
        val("contact_time_constant_s"), val("wall_time_constant_s"),
        val("convection_time_constant_s"), val("radiation_time_constant_s"),
        h["steps_per_shortest_time_constant"].is_null()
            ? std::string("-")
            : fmt::format("{:.3g}", h["steps_per_shortest_time_constant"].get<double>()));
    if (h["softening"].get<bool>() && !h["softening_floor_temperature_K"].is_null())
      s += fmt::format("softening        E*(T) reaches its floor above {:.2f} K\n",
                       h["softening_floor_temperature_K"].get<double>());
  }
  s += fmt::format("steps to run     {:.0f} (to t = {:g} s)\n", j["steps_to_run"].get<double>(),
                   j["end_time_s"].get<double>());
  s += fmt::format("memory estimate  {:.1f} MB ({:.0f} bytes per particle)\n",
                   j["memory_estimate_bytes"].get<double>() / 1e6,
                   j["memory_per_particle_bytes"].get<double>());
  for (const auto& w : j["walls"])
    s += fmt::format("wall             {} ({}, {}{})\n", w["name"].get<std::string>(),
                     w["type"].get<std::string>(), w["material"].get<std::string>(),
                     w["moves"].get<bool>() ? ", moving" : "");
  if (j.contains("wall_gaps")) {
    const double d_sphere = jpart["largest_diameter_m"].get<double>();
    const double d_body   = jpart["largest_body_diameter_m"].get<double>();
    const bool   clumps   = jpart["estimated_bodies"].get<double>() > 0;
    for (const auto& g : j["wall_gaps"]) {
      const double gap = g["gap_m"].get<double>();
      std::string  fit;
      if (d_sphere > gap)
        fit = fmt::format(
            "{} up to {:.3g} m{} do not fit under it: caught there, they are squeezed by its "
            "prescribed motion (contact.max_overlap_fraction, docs/clumps.md \"Depth limit\")",
            clumps ? "sub-spheres" : "particles", d_sphere,
            clumps ? fmt::format(" (of clumps up to d_eq {:.3g} m)", d_body) : std::string());
      else if (clumps && d_body > gap)
        fit = fmt::format("clumps up to d_eq {:.3g} m are wider than it, their sub-spheres "
                          "(up to {:.3g} m) are not",
                          d_body, d_sphere);
      else
        fit = fmt::format("wider than the largest particle ({:.3g} m)", clumps ? d_body : d_sphere);
      s += fmt::format("gap              {} {:.3g} m above {}: {}\n", g["wall"].get<std::string>(),
                       gap, g["above"].get<std::string>(), fit);
    }
  }
  if (j.contains("build")) {
    const auto& b = j["build"];
    s += fmt::format(
        "build            {} layers of {:.3g} m: {} from a gap of {:.3g} m to {:.3g} m "
        "at {:.3g} m/s over {:.3g} m, lifted {:.3g} m for the return; a dose of {:g} "
        "x the first entry per layer, {:.3g} s to fall; the cycles end {:.4g} s "
        "after the settle phase\n",
        b["layers"].get<int>(), b["layer_thickness_m"].get<double>(),
        b["spreader"].get<std::string>(), b["first_gap_m"].get<double>(),
        b["last_gap_m"].get<double>(), b["speed_m_per_s"].get<double>(),
        b["travel_m"].get<double>(), b["lift_m"].get<double>(), b["dose_factor"].get<double>(),
        b["fall_time_s"].get<double>(), b["cycles_end_s"].get<double>());
    if (b.contains("part")) {
      const auto& f = b["part"]["footprint_m"];
      s += fmt::format(
          "part             over x [{:.4g}, {:.4g}] m, y [{:.4g}, {:.4g}] m ({:.3g} m^2): "
          "the powder over it fuses at the end of each layer{}\n",
          f[0].get<double>(), f[1].get<double>(), f[2].get<double>(), f[3].get<double>(),
          b["part"]["area_m2"].get<double>(),
          b["part"].contains("fusion_temperature_K")
              ? fmt::format(", into the substrate's part at {:g} K",
                            b["part"]["fusion_temperature_K"].get<double>())
              : "");
    }
  }
  if (scene.has_substrate)
    s += substrate_lines(scene);
  return s;
}

} // namespace pulvis::app
