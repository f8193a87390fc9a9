#include "app/output/summary.hpp"

#include "app/output/cohesion_json.hpp"

#include "app/output/contact_json.hpp"
#include "app/output/series_rows.hpp"
#include "dem/analysis/packing.hpp"

#include "base/version.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace pulvis::app {

namespace {
using Json = nlohmann::ordered_json;
Json vec_json(const Vec3& v) {
  return Json::array({v.x, v.y, v.z});
}
} // namespace

Json run_summary(const Scene& scene, const dem::Solver& solver, const dem::ParticleStore& p,
                 const dem::BodyStore& bodies, const SubstrateLink& substrate,
                 const RunRecord& record) {
  const auto& ds     = scene.dem;
  const auto  totals = solver.totals(); // over all ranks (collective)
  Json        j;
  j["pulvis_version"] = std::string(kVersion);
  j["scene"]          = scene.file;
  j["overrides"]      = scene.overrides;
  j["title"]          = ds.title;
  j["status"]         = record.status;
  if (!record.diagnosis.empty())
    j["diagnosis"] = record.diagnosis;
  j["stop_reason"]    = record.stop_reason;
  j["simulated_time"] = solver.time();
  j["steps"]          = solver.steps();
  j["wall_time_s"]    = record.wall_time_s;
  if (!record.restarted_from.empty())
    j["restarted_from"] = {{"checkpoint", record.restarted_from}, {"time_s", record.restart_time}};
  j["particle_steps_per_s"] =
      record.wall_time_s > 0 ? record.particle_steps / record.wall_time_s : 0.0;
  if (!record.wall_times.empty()) { // each rank's, since this process started
    Json parts;
    auto column = [&](const char* key, auto get) {
      Json v = Json::array();
      for (const auto& w : record.wall_times)
        v.push_back(get(w));
      parts[key] = v;
    };
    using W = RunRecord::WallTimes;
    column("total", [](const W& w) { return w.total; });
    column("particles", [](const W& w) { return w.particles; });
    column("of_which_messages", [](const W& w) { return w.messages; });
    column("substrate", [](const W& w) { return w.substrate; });
    column("output", [](const W& w) { return w.output; });
    column("other", [](const W& w) { return w.total - w.particles - w.substrate - w.output; });
    j["wall_time_breakdown_s"] = parts;
  }
  j["time_step"]   = {{"chosen_s", solver.dt()},
                      {"automatic", ds.time_step.automatic},
                      {"rayleigh_time_s", ds.time_step.rayleigh},
                      {"contact_time_s", ds.time_step.contact_time},
                      {"max_speed_m_per_s", ds.time_step.max_speed},
                      {"bound_s", ds.time_step.bound}};
  j["contact_law"] = contact_law_json(ds.settings.contact);
  {
    // A particle's diameter: a sphere's, or a clump's volume-equivalent one (as in check).
    std::vector<char>   used(ds.settings.materials.size(), 0), seen(bodies.size(), 0);
    std::vector<double> d;
    for (std::size_t i = 0; i < p.n_local; ++i) {
      used[p.material[i]] = 1;
      const auto b        = p.body.empty() ? dem::ParticleStore::kFree : p.body[i];
      if (b == dem::ParticleStore::kFree)
        d.push_back(2 * p.radius[i]);
      else if (!seen[b]) {
        seen[b] = 1;
        d.push_back(std::cbrt(6 / std::numbers::pi * bodies.mass(b) /
                              ds.settings.materials[p.material[i]].density));
      }
    }
    std::sort(d.begin(), d.end());
    std::vector<std::uint16_t> walls;
    for (const auto& w : solver.walls())
      walls.push_back(w.material());
    if (!d.empty()) {
      const auto c =
          cohesion_json(ds.settings, used, {d.front(), d[d.size() / 2], d.back()}, walls);
      if (!c.is_null())
        j["cohesion"] = c;
    }
  }
  j["settle_end_time"]   = record.settle_end;
  j["particles_initial"] = record.particles_initial;
  j["particles_final"]   = totals.particles;
  j["particles_removed"] = totals.removed;
  const auto e           = solver.energies();
  j["final"]             = {{"ke_translational", e.translational},
                            {"ke_rotational", e.rotational},
                            {"contacts", totals.contacts},
                            {"listed_pairs", totals.listed_pairs},
                            {"list_builds", solver.neighbors().n_builds()},
                            {"ghosts", totals.ghosts},
                            {"max_overlap_fraction", totals.max_overlap_fraction}};
  if (solver.decomposed())
    j["ranks"] = solver.halo()->size();
  Json walls = Json::array();
  for (std::size_t k = 0; k < solver.walls().size(); ++k) {
    const auto& w = solver.walls()[k];
    walls.push_back({{"name", w.name()},
                     {"force", vec_json(totals.wall_force[k])},
                     {"torque", vec_json(totals.wall_torque[k])},
                     {"position", vec_json(w.pose().translation)}});
  }
  j["walls"] = walls;
  if (solver.has_heat()) {
    const auto& ledger = totals.ledger;
    const auto  t =
        TemperatureStats{totals.temperature_mean, totals.temperature_min, totals.temperature_max};
    Json heat_walls = Json::object();
    for (std::size_t k = 0; k < solver.walls().size(); ++k)
      heat_walls[solver.walls()[k].name()] = k < ledger.wall_in.size() ? ledger.wall_in[k] : 0.0;
    std::vector<double> sorted(p.temperature.begin(), p.temperature.begin() + long(p.n_local));
    std::sort(sorted.begin(), sorted.end());
    auto pct = [&](double q) {
      return sorted.empty()
                 ? 0.0
                 : sorted[std::min(sorted.size() - 1, std::size_t(q * double(sorted.size())))];
    };
    double var = 0;
    for (double x : sorted)
      var += (x - t.mean) * (x - t.mean);
    double into = 0;
    for (double w : ledger.wall_in)
      into += w;
    j["heat"] = {
        {"temperature_mean_K", t.mean},
        {"temperature_min_K", t.min},
        {"temperature_max_K", t.max},
        {"temperature_std_K", sorted.empty() ? 0.0 : std::sqrt(var / double(sorted.size()))},
        {"temperature_p10_K", pct(0.1)},
        {"temperature_median_K", pct(0.5)},
        {"temperature_p90_K", pct(0.9)},
        {"heat_into_powder_total_J", into},
        {"heat_into_powder_J", heat_walls},
        {"convection_J", ledger.convection_in},
        {"radiation_J", ledger.radiation_in},
        {"removed_with_particles_J", ledger.removed_out},
        {"energy_imbalance", totals.imbalance},
        {"shortest_time_constant_s", solver.heat().shortest_time_constant()}};
  }
  substrate.summarize(j);
  if (scene.analysis.packing) {
    const auto& pk     = *scene.analysis.packing;
    const auto& dom    = ds.settings.domain;
    const auto  factor = dem::clump_volume_factors(p, bodies, ds.shapes);
    const auto  prof   = dem::packing_profile(p, pk.x0, pk.x1, pk.bins, pk.z0, pk.height,
                                              dom.upper.y - dom.lower.y, factor);
    j["packing"]       = {{"x_m", prof.x},
                          {"density", prof.density},
                          {"mean", prof.mean},
                          {"layer",
                           {{"x_start_m", pk.x0},
                            {"x_end_m", pk.x1},
                            {"bottom_m", pk.z0},
                            {"height_m", pk.height},
                            {"bins", pk.bins}}}};
  }
  j["memory_bytes"] = totals.memory_bytes;
  return j;
}

} // namespace pulvis::app
