#include "coupling/run.hpp"
#include "coupling/contact_json.hpp"

#include "coupling/series.hpp"

#include "dem/io/insertion.hpp"
#include "dem/analysis/packing.hpp"
#include "dem/io/vtk_output.hpp"

#ifdef PULVIS_HAVE_DEALII
#include "coupling/plate_exchange.hpp"
#include "fem/substrate.hpp"
#endif

#include "base/error.hpp"
#include "base/log.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>

namespace pulvis::coupling {

namespace {

using Json = nlohmann::ordered_json;

enum class Phase { settle, spread };

struct TemperatureStats {
  double mean = 0, min = 0, max = 0;
};
TemperatureStats temperature_stats(const dem::ParticleStore& p) {
  if (p.n_local == 0) return {};
  TemperatureStats t{0, INFINITY, -INFINITY};
  for (std::size_t i = 0; i < p.n_local; ++i) {
    t.min = std::min(t.min, p.temperature[i]);
    t.max = std::max(t.max, p.temperature[i]);
    t.mean += p.temperature[i];
  }
  t.mean /= double(p.n_local);
  return t;
}


struct Monitor {
  double ke_per_particle = 0;
};

std::vector<std::string> series_columns(const dem::Solver& s) {
  std::vector<std::string> c{"time",           "step",          "phase",
                             "particles",      "contacts",      "ke_translational",
                             "ke_rotational",  "ke_per_particle", "max_overlap_fraction",
                             "removed"};
  for (const auto& w : s.walls())
    for (const char* k : {"fx", "fy", "fz"}) c.push_back(w.name() + "_" + k);
  if (s.has_heat()) {
    for (const char* k : {"temperature_mean", "temperature_min", "temperature_max"}) c.push_back(k);
    for (const auto& w : s.walls()) c.push_back("heat_from_" + w.name());
    for (const char* k : {"heat_convection", "heat_radiation", "heat_removed", "thermal_energy",
                          "energy_imbalance"})
      c.push_back(k);
  }
  return c;
}

std::vector<double> series_row(const dem::Solver& s, Phase phase) {
  const auto   e = s.energies();
  const double n = double(s.particles().n_local);
  std::vector<double> r{s.time(),
                        double(s.steps()),
                        phase == Phase::settle ? 0.0 : 1.0,
                        n,
                        double(s.n_contacts()),
                        e.translational,
                        e.rotational,
                        n > 0 ? e.kinetic() / n : 0.0,
                        s.max_overlap_fraction(),
                        double(s.n_removed())};
  for (const auto& w : s.walls()) {
    r.push_back(w.force.x);
    r.push_back(w.force.y);
    r.push_back(w.force.z);
  }
  if (s.has_heat()) {
    const auto& p = s.particles();
    const auto  t = temperature_stats(p);
    r.push_back(t.mean);
    r.push_back(t.min);
    r.push_back(t.max);
    const auto& ledger = s.heat_ledger();
    for (std::size_t k = 0; k < s.walls().size(); ++k)
      r.push_back(k < ledger.wall_in.size() ? ledger.wall_in[k] : 0.0);
    r.push_back(ledger.convection_in);
    r.push_back(ledger.radiation_in);
    r.push_back(ledger.removed_out);
    r.push_back(ledger.stored(p) - ledger.stored_initial);
    r.push_back(ledger.imbalance(p));
  }
  return r;
}

/// Translational kinetic energy per particle: what "settled" and "static" are judged by. Spin is
/// left out on purpose: a sphere resting on a plate may keep spinning about the contact normal,
/// which no sliding or rolling friction resists, while the bed does not move.
double kinetic_per_particle(const dem::Solver& s) {
  const auto& p = s.particles();
  double      k = 0;
  for (std::size_t i = 0; i < p.n_local; ++i) k += 0.5 * p.mass(i) * norm2(p.v[i]);
  return p.n_local ? k / double(p.n_local) : 0.0;
}

#ifdef PULVIS_HAVE_DEALII
const std::vector<std::string> kCoupledColumns{
    "substrate_temperature_mean", "substrate_stored_change", "heat_into_substrate",
    "heat_heater", "heat_substrate_surface", "coupled_energy_imbalance"};

/// One ledger over both models: particles and substrate stored energy against what came from
/// outside (heater, substrate surface, gas and radiation of the particles, particles removed).
/// The plate exchange is internal: the substrate receives exactly what the particles lose.
std::vector<double> coupled_row(const dem::Solver& s, const fem::Substrate& sub, std::size_t wall,
                                const PlateExchange& ex) {
  const auto&  ledger = s.heat_ledger();
  const auto   acc    = sub.account();
  const double d_p    = ledger.stored(s.particles()) - ledger.stored_initial;
  const double d_s    = acc.stored_change;
  double       other_walls = 0;
  for (std::size_t k = 0; k < ledger.wall_in.size(); ++k)
    if (k != wall) other_walls += ledger.wall_in[k];
  const double surface = acc.heat_in.flux + acc.heat_in.convection + acc.heat_in.radiation;
  const double external = acc.heat_in.dirichlet + surface + acc.heat_in.source +
                          ledger.convection_in + ledger.radiation_in - ledger.removed_out +
                          other_walls;
  // Relative to the energy turned over, but at least a millionth of the energy both models store
  // (relative to 0 K): before any real exchange the substrate's solver round-off (~1e-18 J) is
  // not an imbalance of the coupling.
  const double stored_total = std::abs(acc.stored_energy) +
                              std::abs(ledger.stored(s.particles()) +
                                       ledger.reference_temperature * [&] {
                                         double c = 0;
                                         for (double x : s.particles().heat_capacity) c += x;
                                         return c;
                                       }());
  const double turnover = std::max(ledger.turnover + std::abs(acc.heat_in.dirichlet) +
                                       std::abs(surface) + std::abs(ex.deposited()),
                                   1e-6 * stored_total);
  const double imbalance = turnover > 0 ? std::abs(d_p + d_s - external) / turnover : 0.0;
  return {sub.mean_temperature(), d_s, ex.deposited(), acc.heat_in.dirichlet, surface, imbalance};
}
#endif

Json vec_json(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

} // namespace

void run_scene(Scene& scene, const RunOptions& opt) {
  namespace fs = std::filesystem;
  fs::create_directories(opt.out_dir);
#ifdef PULVIS_HAVE_DEALII
  if (!scene.has_particles) {
    log_info("pulvis: substrate alone to t = {:g} s", scene.t_end);
    fem::run_substrate(*scene.substrate, scene.t_end, opt.out_dir);
    log_info("done; output in {}", opt.out_dir.string());
    return;
  }
#endif
  auto& ds = scene.dem;

  const auto   wall_start = std::chrono::steady_clock::now();
  dem::Solver  solver(ds.settings, std::move(ds.particles), std::move(ds.walls));
  const double dt = solver.dt();
  log_info("pulvis: {} particles, {} walls, dt = {:.4g} s, {} steps to t = {:g} s", solver.particles().n_local,
           solver.walls().size(), dt, long(std::ceil(ds.t_end / dt)), ds.t_end);

#ifdef PULVIS_HAVE_DEALII
  std::unique_ptr<fem::Substrate> substrate;
  std::unique_ptr<PlateExchange>  exchange;
  if (scene.has_substrate) {
    substrate = std::make_unique<fem::Substrate>(*scene.substrate, MPI_COMM_WORLD);
    exchange  = std::make_unique<PlateExchange>(solver, scene.coupled_wall, *substrate,
                                               *scene.substrate, scene.coupling);
    log_info("coupled: substrate {} dofs, {} scheme, macro step {:.4g} s = {} DEM steps{}, "
             "amplification factor {:.3g}",
             substrate->info().n_dofs, to_string(scene.coupling.scheme), scene.macro_step,
             scene.macro_steps_dem, scene.macro_step_auto ? " (automatic)" : "",
             scene.stability.factor());
  }
  auto columns = series_columns(solver);
  if (exchange) columns.insert(columns.end(), kCoupledColumns.begin(), kCoupledColumns.end());
  auto row_of = [&](Phase ph) {
    auto r = series_row(solver, ph);
    if (exchange) {
      const auto c = coupled_row(solver, *substrate, scene.coupled_wall, *exchange);
      r.insert(r.end(), c.begin(), c.end());
    }
    return r;
  };
  const long macro = exchange ? scene.macro_steps_dem : 1;
#else
  auto columns = series_columns(solver);
  auto row_of  = [&](Phase ph) { return series_row(solver, ph); };
  const long macro = 1;
#endif
  // With MPI every rank runs the same particles and its part of the substrate: all compute the
  // rows (their substrate terms are collective), rank 0 writes the files.
  bool root = true;
#ifdef PULVIS_HAVE_DEALII
  int mpi_running = 0;  // a DEM-only caller (a test) may not have started MPI
  MPI_Initialized(&mpi_running);
  root = !mpi_running || fem::ParallelSession::this_rank() == 0;
#endif
  std::optional<SeriesWriter> series_file;
  if (root) series_file.emplace((opt.out_dir / "series.csv").string(), columns);
  auto write_row = [&](Phase ph) {
    auto r = row_of(ph);
    if (series_file) series_file->row(r);
  };
  std::unique_ptr<dem::VtkSeries>              vtk_particles;
  std::vector<std::unique_ptr<dem::VtkSeries>> vtk_walls;
  const bool vtk = opt.vtk && ds.output.vtk_interval > 0;
  if (vtk && root) {
    vtk_particles = std::make_unique<dem::VtkSeries>(opt.out_dir, "particles");
    std::vector<std::string> names;
    for (const auto& w : solver.walls()) {
      names.push_back("wall_" + w.name());
      vtk_walls.push_back(std::make_unique<dem::VtkSeries>(opt.out_dir, names.back()));
    }
    std::vector<std::string> fields;
#ifdef PULVIS_HAVE_DEALII
    if (substrate) fields.push_back("substrate/substrate");
#endif
    dem::write_paraview_script(opt.out_dir, "particles", names, fields);
  }
  auto snapshot = [&] {
    if (!vtk) return;
    if (root) {
      dem::write_particles(*vtk_particles, solver.time(), solver.particles());
      for (std::size_t k = 0; k < vtk_walls.size(); ++k)
        dem::write_wall(*vtk_walls[k], solver.time(), solver.walls()[k]);
    }
#ifdef PULVIS_HAVE_DEALII
    if (substrate) substrate->write_output(opt.out_dir / "substrate", solver.time());
#endif
  };

  Phase  phase       = ds.phases.settle_max_time > 0 ? Phase::settle : Phase::spread;
  double settle_end  = 0;
  if (phase == Phase::spread) solver.start_motion();
  double motion_end = 0;
  for (const auto& w : solver.walls()) motion_end = std::max(motion_end, w.motion().end_time());

  const long   check_every = std::max(1L, long(ds.output.interval / dt / 10));
  double       next_row    = 0, next_vtk = 0;
  bool         moved       = false;
  std::string  stop_reason = "end time reached";
  Progress     progress(ds.t_end);
  const std::size_t n_start = solver.particles().n_local;
  long         steps_run = 0;
  double       particle_steps = 0;

  auto write_summary = [&](const std::string& status, const std::string& diagnosis) {
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    Json j;
    j["pulvis_version"] = "0.1.0";
    j["scene"]          = scene.file;
    j["title"]          = ds.title;
    j["status"]         = status;
    if (!diagnosis.empty()) j["diagnosis"] = diagnosis;
    j["stop_reason"]        = stop_reason;
    j["simulated_time"]     = solver.time();
    j["steps"]              = solver.steps();
    j["wall_time_s"]        = wall_s;
    j["particle_steps_per_s"] = wall_s > 0 ? particle_steps / wall_s : 0.0;
    j["time_step"] = {{"chosen_s", dt},
                      {"automatic", ds.time_step.automatic},
                      {"rayleigh_time_s", ds.time_step.rayleigh},
                      {"contact_time_s", ds.time_step.contact_time},
                      {"max_speed_m_per_s", ds.time_step.max_speed},
                      {"bound_s", ds.time_step.bound}};
    j["contact_law"] = contact_law_json(ds.settings.contact);
    j["settle_end_time"]  = settle_end;
    j["particles_initial"] = n_start;
    j["particles_final"]   = solver.particles().n_local;
    j["particles_removed"] = solver.n_removed();
    const auto e           = solver.energies();
    j["final"] = {{"ke_translational", e.translational},
                  {"ke_rotational", e.rotational},
                  {"contacts", solver.n_contacts()},
                  {"listed_pairs", solver.neighbors().n_pairs()},
                  {"list_builds", solver.neighbors().n_builds()},
                  {"ghosts", solver.particles().n_ghost()},
                  {"max_overlap_fraction", solver.max_overlap_fraction()}};
    Json walls = Json::array();
    for (const auto& w : solver.walls())
      walls.push_back({{"name", w.name()}, {"force", vec_json(w.force)}, {"torque", vec_json(w.torque)},
                       {"position", vec_json(w.pose().translation)}});
    j["walls"]        = walls;
    if (solver.has_heat()) {
      const auto& p      = solver.particles();
      const auto& ledger = solver.heat_ledger();
      const auto  t      = temperature_stats(p);
      Json heat_walls = Json::object();
      for (std::size_t k = 0; k < solver.walls().size(); ++k)
        heat_walls[solver.walls()[k].name()] = k < ledger.wall_in.size() ? ledger.wall_in[k] : 0.0;
      std::vector<double> sorted(p.temperature.begin(), p.temperature.begin() + long(p.n_local));
      std::sort(sorted.begin(), sorted.end());
      auto pct = [&](double q) {
        return sorted.empty() ? 0.0 : sorted[std::min(sorted.size() - 1, std::size_t(q * double(sorted.size())))];
      };
      double var = 0;
      for (double x : sorted) var += (x - t.mean) * (x - t.mean);
      double into = 0;
      for (double w : ledger.wall_in) into += w;
      j["heat"] = {{"temperature_mean_K", t.mean},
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
                   {"energy_imbalance", ledger.imbalance(p)},
                   {"shortest_time_constant_s", solver.heat().shortest_time_constant()}};
    }
#ifdef PULVIS_HAVE_DEALII
    if (exchange) {
      const auto acc = substrate->account();
      const auto c   = coupled_row(solver, *substrate, scene.coupled_wall, *exchange);
      j["coupling"] = {{"scheme", to_string(scene.coupling.scheme)},
                       {"relaxation", to_string(scene.coupling.relaxation)},
                       {"macro_step_s", scene.macro_step},
                       {"macro_step_dem_steps", scene.macro_steps_dem},
                       {"macro_step_automatic", scene.macro_step_auto},
                       {"amplification_factor", scene.stability.factor()},
                       {"windows", exchange->windows()},
                       {"substrate_solves", exchange->solves()},
                       {"mean_iterations", exchange->windows() ? double(exchange->solves()) / double(exchange->windows()) : 0.0},
                       {"max_iterations", exchange->max_iterations_used()},
                       {"unconverged_windows", exchange->unconverged()},
                       {"energy_imbalance", c.back()}};
      j["substrate"] = {{"dofs", substrate->info().n_dofs},
                        {"top_mesh_size_m", substrate->info().top_mesh_size},
                        {"temperature_min_K", substrate->min_temperature()},
                        {"temperature_mean_K", substrate->mean_temperature()},
                        {"temperature_max_K", substrate->max_temperature()},
                        {"heat_from_powder_J", exchange->deposited()},
                        {"heat_from_heater_J", acc.heat_in.dirichlet},
                        {"heat_through_surface_J", acc.heat_in.flux + acc.heat_in.convection + acc.heat_in.radiation},
                        {"stored_change_J", acc.stored_change}};
    }
#endif
    if (scene.packing) {
      const auto& pk = *scene.packing;
      const auto& dom = ds.settings.domain;
      const auto  prof = dem::packing_profile(solver.particles(), pk.x0, pk.x1, pk.bins, pk.z0, pk.height,
                                              dom.upper.y - dom.lower.y);
      j["packing"] = {{"x_m", prof.x}, {"density", prof.density}, {"mean", prof.mean},
                      {"layer", {{"x_start_m", pk.x0}, {"x_end_m", pk.x1}, {"bottom_m", pk.z0},
                                 {"height_m", pk.height}, {"bins", pk.bins}}}};
    }
    j["memory_bytes"] = solver.bytes();
    if (!root) return;
    std::ofstream out(opt.out_dir / "summary.json");
    out << j.dump(2) << '\n';
  };

  // A coupling window is open between begin_window and end_window; rows and snapshots are taken
  // between windows, where particles and substrate are at the same time.
  bool window_open = false;
  auto close_window = [&] {
#ifdef PULVIS_HAVE_DEALII
    if (exchange && window_open) exchange->end_window();
#endif
    window_open = false;
  };
  try {
    for (;;) {
      if (!window_open && solver.time() >= next_row - 0.5 * dt) {
        write_row(phase);
        next_row += ds.output.interval;
      }
      if (!window_open && vtk && solver.time() >= next_vtk - 0.5 * dt) {
        snapshot();
        next_vtk += ds.output.vtk_interval;
      }
      if (solver.time() >= ds.t_end - 0.5 * dt) break;
#ifdef PULVIS_HAVE_DEALII
      if (exchange && !window_open) {
        exchange->begin_window(scene.macro_step);
        window_open = true;
      }
#endif
      solver.step();
      ++steps_run;
      if (steps_run % macro == 0) close_window();
      particle_steps += double(solver.particles().n_local);
      if (steps_run % check_every == 0) {
        const double ke = kinetic_per_particle(solver);
        if (phase == Phase::settle) {
          moved = moved || ke > ds.phases.settle_ke;
          if ((moved && ke < ds.phases.settle_ke) || solver.time() >= ds.phases.settle_max_time) {
            phase      = Phase::spread;
            settle_end = solver.time();
            solver.start_motion();
            log_info("settled at t = {:.4g} s (kinetic energy per particle {:.3g} J); spreading starts",
                     solver.time(), ke);
          }
        } else if (ds.phases.stop_when_static && solver.motion_time() >= motion_end &&
                   ke < ds.phases.static_ke && solver.particles().n_local > 0) {
          stop_reason = fmt::format("static: kinetic energy per particle {:.3g} J below {:.3g} J", ke,
                                    ds.phases.static_ke);
          close_window();
          write_row(phase);
          snapshot();
          break;
        }
        progress.update(solver.time(), solver.steps(),
                        fmt::format("{} particles, {} contacts", solver.particles().n_local,
                                    solver.n_contacts()));
      }
    }
    if (window_open) {  // the end time fell inside a window: close it and record the end
      close_window();
      write_row(phase);
    }
  } catch (const Error& e) {
    progress.finish(solver.time(), solver.steps());
    stop_reason = "failed";
    try {
      write_row(phase);
      snapshot();
    } catch (...) {
    }
    const auto checkpoint = (opt.out_dir / "checkpoint_particles.csv").string();
    if (root) dem::write_particle_file(solver.particles(), checkpoint);
    write_summary("failed", e.what());
    throw RunError(fmt::format("{}\noutput so far is in {}; particle checkpoint: {}", e.what(),
                               opt.out_dir.string(), checkpoint));
  }
  progress.finish(solver.time(), solver.steps());
  if (root) dem::write_particle_file(solver.particles(), (opt.out_dir / "final_particles.csv").string());
  write_summary("ok", "");
  log_info("done: {} (t = {:.4g} s, {} steps); output in {}", stop_reason, solver.time(),
           solver.steps(), opt.out_dir.string());
}

} // namespace pulvis::coupling
