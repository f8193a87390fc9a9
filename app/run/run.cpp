#include "app/run/run.hpp"

#include "app/analysis/layer_analysis.hpp"
#include "base/interrupt.hpp"
#include "dem/io/clump_insertion.hpp"

#include "dem/io/insertion.hpp"

#include "base/error.hpp"
#include "base/output_file.hpp"
#include "base/stopwatch.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>

namespace pulvis::app {

namespace {
/// `text` as one shell word: itself when it needs no quoting, else in single quotes.
std::string shell_quoted(const std::string& text) {
  const bool plain =
      !text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                              "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-./=+,:@%") == std::string::npos;
  if (plain)
    return text;
  std::string out = "'";
  for (char c : text)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
} // namespace

Run::Run(Scene& scene, RunOptions options)
    : scene_(scene), ds_(scene.dem), options_(std::move(options)),
      started_(std::chrono::steady_clock::now()),
      solver_(ds_.settings, std::move(scene.dem.particles), std::move(scene.dem.walls),
              std::move(scene.dem.bodies)),
      progress_(ds_.t_end) {
  const double dt = solver_.dt();
  const auto   n  = solver_.totals().particles; // every rank's
  log_info("pulvis: {} particles, {} walls, dt = {:.4g} s, {} steps to t = {:g} s{}", n,
           solver_.walls().size(), dt, long(std::ceil(ds_.t_end / dt)), ds_.t_end,
           solver_.decomposed() ? fmt::format(" (particles in {} slabs along x, one per rank)",
                                              solver_.halo()->size())
                                : "");
  substrate_ = make_substrate_link(scene_, solver_);

  // With MPI every rank runs the same particles and its part of the substrate: all compute the
  // rows (their substrate terms are collective), one writes the files.
  writer_ = is_writing_rank();
  if (scene_.build)
    build_.emplace(scene_, options_.out_dir, writer_);
  columns_     = series_columns(solver_);
  auto coupled = substrate_->columns();
  columns_.insert(columns_.end(), coupled.begin(), coupled.end());
  if (writer_ && options_.restart.empty()) // a continued run opens it in resume()
    series_.emplace((options_.out_dir / "series.csv").string(), columns_);

  vtk_ = options_.vtk && ds_.output.vtk_interval > 0;
  if (vtk_ && writer_) {
    vtk_particles_.emplace(options_.out_dir, "particles");
    for (const auto& w : solver_.walls()) {
      paraview_.walls.push_back({"wall_" + w.name()});
      vtk_walls_.emplace_back(options_.out_dir, paraview_.walls.back().file);
    }
  }

  phase_ = ds_.phases.settle_max_time > 0 ? Phase::settle : Phase::spread;
  if (phase_ == Phase::spread)
    solver_.start_motion();
  for (const auto& w : solver_.walls())
    motion_end_ = std::max(motion_end_, w.motion().end_time());
  check_every_ = std::max(1L, long(ds_.output.interval / dt / 10));
  expect_end(phase_ == Phase::settle ? ds_.phases.settle_max_time : 0.0);
  record_.particles_initial = n;
  next_checkpoint_          = ds_.output.checkpoint_interval;
  if (!options_.restart.empty())
    resume(options_.restart);
}

void Run::execute() {
  const double half_dt = 0.5 * solver_.dt();
  try {
    for (;;) {
      // A layer boundary: a checkpoint there, for a restart from any layer.
      if (build_ && !window_open_ && phase_ == Phase::spread && build_->due(solver_, *substrate_))
        write_checkpoint();
      output_due();
      checkpoint_due();
      if (solver_.time() >= ds_.t_end - half_dt)
        break;
      step();
      if (steps_run_ % check_every_ == 0 && watch_phases())
        break;
      if (interrupted())
        break;
    }
    if (window_open_) { // the end time fell inside a window: close it and record the end
      close_window();
      write_row();
    }
  } catch (const Error& e) {
    stop_with("failed", e.what());
    throw RunError(fmt::format("{}\noutput so far is in {}; the particles at the failure: {}{}",
                               e.what(), options_.out_dir.string(), checkpoint_path(),
                               restart_hint(true)));
  }
  if (signal_ != 0) {
    const auto why =
        fmt::format("interrupted by {} at t = {:.4g} s", signal_name(signal_), solver_.time());
    stop_with("interrupted", why);
    throw Interrupted(signal_, fmt::format("{}; output so far is in {}; particle checkpoint: {}{}",
                                           why, options_.out_dir.string(), checkpoint_path(),
                                           restart_hint(false)));
  }
  progress_.finish(solver_.time(), solver_.steps());
  if (ds_.phases.stop_when_static && !moved_spreading_ &&
      record_.stop_reason == RunRecord{}.stop_reason)
    record_.stop_reason += fmt::format(
        "; the powder never moved above the static threshold ({:.3g} J per particle) while "
        "spreading, so it was never judged at rest",
        ds_.phases.static_ke);
  if (build_)
    build_->finish(solver_, *substrate_);
  report((options_.out_dir / "final_particles.csv").string());
  log_info("done: {} (t = {:.4g} s, {} steps); output in {}", record_.stop_reason, solver_.time(),
           solver_.steps(), options_.out_dir.string());
}

void Run::expect_end(double spread_start) {
  // A run that stops once static ends soon after its walls stop: guess 10 % of the motion
  // beyond that for the powder to come to rest (the progress line's ETA counts towards it).
  if (ds_.phases.stop_when_static && motion_end_ > 0)
    progress_.expect_end(spread_start + 1.1 * motion_end_);
}

bool Run::interrupted() {
  // All ranks stop at the same step: the substrate's solves are collective, and the signal is
  // asked for at the phase checks only.
  if (signal_ == 0 && steps_run_ % check_every_ == 0 &&
      substrate_->any_rank(interrupt_signal() != 0))
    signal_ = interrupt_signal() != 0 ? interrupt_signal() : SIGTERM;
  // The window in progress is finished first (at most one macro step): the checkpoint is then
  // the state the uninterrupted run had at that step, and a restart continues it exactly.
  if (signal_ == 0 || window_open_)
    return false;
  write_checkpoint();
  write_row();
  snapshot();
  return true;
}

std::string Run::restart_hint(bool failed) const {
  if (last_checkpoint_ < 0)
    return "";
  // The command as the run was started (its folder and overrides), so that pasted it continues
  // this run.
  std::string sets;
  for (const auto& o : scene_.overrides)
    sets += " --set " + shell_quoted(o);
  return fmt::format("\n{} t = {:.6g} s: pulvis run {} --out {}{}{} --restart {}{}",
                     failed ? "the last checkpoint is from" : "to continue from", last_checkpoint_,
                     shell_quoted(scene_.file), shell_quoted(options_.out_dir.string()), sets,
                     options_.vtk ? "" : " --no-vtk",
                     shell_quoted((options_.out_dir / kCheckpointFile).string()),
                     failed ? " (with the scene changed as the diagnosis says, e.g. --set ..., "
                              "and --allow-changes)"
                            : "");
}

std::string Run::checkpoint_path() const {
  return (options_.out_dir / "checkpoint_particles.csv").string();
}

void Run::checkpoint_due() {
  const double interval = ds_.output.checkpoint_interval;
  if (window_open_ || interval <= 0 || solver_.time() < next_checkpoint_ - 0.5 * solver_.dt())
    return;
  while (next_checkpoint_ <= solver_.time() + 0.5 * solver_.dt())
    next_checkpoint_ += interval; // the next one is part of the state written now
  write_checkpoint();
}

void Run::stop_with(const std::string& status, const std::string& diagnosis) {
  progress_.finish(solver_.time(), solver_.steps());
  record_.stop_reason = status;
  record_.status      = status;
  record_.diagnosis   = diagnosis;
  if (status == "failed") {
    try {
      write_row();
      snapshot();
    } catch (...) { // the failure's own output may fail too: the checkpoint matters more
    }
  }
  try {
    report(checkpoint_path());
  } catch (const Error& e) { // keep the first cause in front; say what could not be kept
    log_warn("{}", e.what());
  }
}

void Run::step() {
  if (!window_open_) {
    const Stopwatch watch(times_.substrate);
    substrate_->begin_window();
    window_open_ = true;
  }
  {
    const double    messages = solver_.decomposed() ? solver_.halo()->comm_seconds() : 0.0;
    const Stopwatch watch(times_.particles);
    solver_.step();
    if (solver_.decomposed())
      times_.messages += solver_.halo()->comm_seconds() - messages;
  }
  ++steps_run_;
  if (substrate_->macro_step().ends_window(steps_run_))
    close_window();
  record_.particle_steps += double(solver_.particles().n_local);
}

bool Run::watch_phases() {
  const auto   totals = solver_.totals(); // collective: once per check
  const double ke     = kinetic_per_particle(totals);
  if (phase_ == Phase::settle) {
    moved_ = moved_ || ke > ds_.phases.settle_ke;
    if ((moved_ && ke < ds_.phases.settle_ke) || solver_.time() >= ds_.phases.settle_max_time) {
      phase_             = Phase::spread;
      record_.settle_end = solver_.time();
      solver_.start_motion();
      expect_end(solver_.time());
      log_info("settled at t = {:.4g} s (kinetic energy per particle {:.3g} J); spreading starts",
               solver_.time(), ke);
    }
  } else {
    // Static means come to rest: the powder moved above the threshold while spreading and is below
    // it again (two spheres drifting towards each other below it are not at rest; such a run goes
    // on to time.end, and its summary says it never moved).
    moved_spreading_ = moved_spreading_ || ke >= ds_.phases.static_ke;
    if (ds_.phases.stop_when_static && moved_spreading_ && solver_.motion_time() >= motion_end_ &&
        ke < ds_.phases.static_ke && totals.particles > 0) {
      record_.stop_reason = fmt::format(
          "static: kinetic energy per particle {:.3g} J below {:.3g} J", ke, ds_.phases.static_ke);
      close_window();
      write_row();
      snapshot();
      return true;
    }
  }
  progress_.update(solver_.time(), solver_.steps(),
                   fmt::format("{} particles, {} contacts", totals.particles, totals.contacts));
  return false;
}

void Run::output_due() {
  if (window_open_)
    return;
  const double half_dt = 0.5 * solver_.dt();
  if (solver_.time() >= next_row_ - half_dt) {
    write_row();
    next_row_ += ds_.output.interval;
  }
  if (vtk_ && solver_.time() >= next_vtk_ - half_dt) {
    snapshot();
    next_vtk_ += ds_.output.vtk_interval;
  }
}

void Run::write_row() {
  const Stopwatch watch(times_.output);
  auto            row     = series_row(solver_, phase_);
  const auto      coupled = substrate_->row();
  row.insert(row.end(), coupled.begin(), coupled.end());
  if (series_)
    series_->row(row);
}

Run::OutputState Run::output_state() {
  if (!solver_.decomposed())
    return {solver_.particles(), solver_.bodies()};
  gathered_ = solver_.gather(0);
  return {gathered_.particles, gathered_.bodies};
}

void Run::snapshot() {
  if (!vtk_)
    return;
  const Stopwatch watch(times_.output);
  const auto [particles, bodies] = output_state();
  if (writer_) {
    dem::write_particles(*vtk_particles_, solver_.time(), particles, &bodies);
    for (std::size_t k = 0; k < vtk_walls_.size(); ++k)
      dem::write_wall(vtk_walls_[k], solver_.time(), solver_.walls()[k]);
  }
  substrate_->snapshot(options_.out_dir, solver_.time());
  // The ParaView state and script follow the frames: ranges over all of them, the last one shown.
  paraview_.include_particles(solver_.time(), particles);
  substrate_->add_to_view(paraview_); // collective: every rank
  if (writer_)
    dem::write_paraview_files(options_.out_dir, paraview_);
}

void Run::close_window() {
  if (window_open_) {
    const Stopwatch watch(times_.substrate);
    substrate_->end_window();
  }
  window_open_ = false;
}

void Run::report(const std::string& particle_file) {
  record_.wall_time_s =
      wall_time_before_ +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const auto [particles, bodies] = output_state();
  RunRecord record               = record_;
  times_.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const auto&         w = times_;
  std::vector<double> mine{w.total, w.particles, w.messages, w.substrate, w.output};
  if (solver_.decomposed()) { // each rank counted its own
    record.particle_steps = solver_.halo()->sum(record.particle_steps);
    mine                  = solver_.halo()->all_gather(mine);
  }
  for (std::size_t k = 0; k + 4 < mine.size(); k += 5)
    record.wall_times.push_back({mine[k], mine[k + 1], mine[k + 2], mine[k + 3], mine[k + 4]});
  auto summary = run_summary(scene_, solver_, particles, bodies, *substrate_, record);
  if (!writer_)
    return;
  if (record_.status == "ok" && scene_.analysis.layer()) {
    const auto& dom    = ds_.settings.domain;
    const auto  grains = dem::grains_of(particles, bodies, ds_.shapes, dem::periods(dom));
    summary["analysis"] =
        analyze_layer(scene_.analysis, grains, dom, solver_.time(), options_.out_dir);
  }
  dem::write_particle_file(particles, particle_file);
  if (!bodies.empty()) { // clumps: their bodies beside their sub-spheres
    std::string body_file = particle_file;
    body_file.replace(body_file.rfind("particles"), 9, "bodies");
    dem::write_body_file(bodies, ds_.shapes, body_file);
  }
  write_text_atomically(options_.out_dir / "summary.json", summary.dump(2) + "\n");
}

void prepare_output(const std::filesystem::path& dir, bool restarting) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(fmt::format("--out {}: cannot create the output folder: {}", dir.string(),
                                 ec ? ec.message() : "a file of that name is in the way"));
  const fs::path probe = dir / ".pulvis_write_test";
  if (!std::ofstream(probe))
    throw InputError(fmt::format("--out {}: cannot write in the output folder: {}", dir.string(),
                                 std::strerror(errno)));
  fs::remove(probe, ec);
  // What an earlier run left here would read as this run's: a checkpoint beside a finished run,
  // or an old summary when this one fails before writing its own.
  for (const char* stale : {"checkpoint_particles.csv", "checkpoint_bodies.csv", "summary.json",
                            "final_particles.csv", "final_bodies.csv"})
    fs::remove(dir / stale, ec);
  // A fresh run's checkpoint is its own; a continued run overwrites the one it came from.
  if (!restarting)
    fs::remove(dir / kCheckpointFile, ec);
}

void run_scene(Scene& scene, const RunOptions& options) {
  if (!options.restart.empty() && !scene.has_particles)
    throw InputError(fmt::format("--restart {}: the scene {} has no particles; a substrate alone "
                                 "is not restarted (it runs from its initial state)",
                                 options.restart.string(), scene.file));
  prepare_output(options.out_dir, !options.restart.empty());
  if (!scene.has_particles) {
    run_substrate_alone(scene, options.out_dir);
    return;
  }
  choose_decomposition(scene);
  Run(scene, options).execute();
}

void choose_decomposition(Scene& scene) {
  int mpi = 0, ranks = 1;
  MPI_Initialized(&mpi);
  if (mpi)
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (ranks > 1)
    scene.dem.settings.decomposition = MPI_COMM_WORLD;
}

} // namespace pulvis::app
