// Run::write_checkpoint and Run::resume: a checkpoint is the state of every part of a run (the
// solver's, the substrate's and the exchange's, each under its own prefix) and of the run loop
// itself (phase, output schedule, rows and frames written, the record), in one HDF5 file.
#include "app/run/run.hpp"

#include "base/archive.hpp"
#include "base/error.hpp"
#include "base/stopwatch.hpp"
#include "base/version.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string_view>

namespace pulvis::app {

namespace {

/// The checkpoint's format: another number is refused, never guessed at.
constexpr std::int64_t kFormatVersion = 1;
constexpr const char*  kFormatName    = "pulvis checkpoint";

void put_range(ArchiveWriter& out, const std::string& at, const dem::ColourRange& r) {
  out.put(at, std::vector<double>{r.lo, r.hi, r.seen ? 1.0 : 0.0});
}
dem::ColourRange get_range(const ArchiveReader& in, const std::string& at) {
  const auto v = in.doubles(at, 3);
  return {v[0], v[1], v[2] != 0};
}

void put_frames(ArchiveWriter& out, const std::string& at, const dem::VtkSeries& s) {
  std::vector<double>      times;
  std::vector<std::string> files;
  for (const auto& f : s.frames())
    times.push_back(f.time), files.push_back(f.file);
  out.put(at + "/times", std::span<const double>(times));
  out.put(at + "/files", files);
}
std::vector<dem::VtkSeries::Frame> get_frames(const ArchiveReader& in, const std::string& at) {
  const auto times = in.doubles(at + "/times");
  const auto files = in.texts(at + "/files");
  in.require(times.size() == files.size(), fmt::format("'{}' times and files disagree", at));
  std::vector<dem::VtkSeries::Frame> frames;
  for (std::size_t k = 0; k < times.size(); ++k)
    frames.push_back({times[k], files[k]});
  return frames;
}

} // namespace

namespace {

/// What a continuation may change: when it ends and what it writes (the end time, the output
/// intervals, the static stop, the analysis at the end, the title). Every other key of the scene
/// (with its --set overrides) must be the checkpoint's.
constexpr std::array<std::string_view, 5> kContinuationKeys{"time.end", "output.", "phases.static.",
                                                            "analysis.", "title"};

bool may_change(const std::string& key) {
  for (std::string_view k : kContinuationKeys)
    if (k.ends_with('.') ? key.starts_with(k) || key + "." == k : key == k)
      return true;
  return false;
}

/// The scene's keys as one text, a line "key = value" each (newlines in values escaped).
std::string keys_text(const std::vector<std::pair<std::string, std::string>>& keys) {
  std::string out;
  for (const auto& [k, v] : keys) {
    std::string value;
    for (char c : v)
      value += c == '\n' ? std::string("\\n") : std::string(1, c);
    out += k + " = " + value + "\n";
  }
  return out;
}

std::map<std::string, std::string> keys_of(const std::string& text) {
  std::map<std::string, std::string> out;
  std::size_t                        at = 0;
  while (at < text.size()) {
    const auto end  = text.find('\n', at);
    const auto line = text.substr(at, end == std::string::npos ? std::string::npos : end - at);
    if (const auto eq = line.find(" = "); eq != std::string::npos)
      out[line.substr(0, eq)] = line.substr(eq + 3);
    if (end == std::string::npos)
      break;
    at = end + 1;
  }
  return out;
}

/// The scene's keys and, for every key that names a data file (a key `file`, or ending in
/// `.file`: size tables, templates, body and particle files, STL walls, meshes), a key
/// `<key>.contents` with the file's size and 64-bit FNV-1a hash: a continuation with the same
/// names over other contents (a size table edited between the runs) is another run.
std::vector<std::pair<std::string, std::string>> keys_with_contents(const Scene& scene) {
  auto                        keys = scene.keys;
  const std::filesystem::path dir  = std::filesystem::path(scene.file).parent_path();
  for (const auto& [k, v] : scene.keys) {
    if (!(k == "file" || k.ends_with(".file")))
      continue;
    const std::filesystem::path path =
        std::filesystem::path(v).is_absolute() ? std::filesystem::path(v) : dir / v;
    std::ifstream in(path, std::ios::binary);
    if (!in)
      continue; // the scene's reader names a file it cannot open
    std::uint64_t hash = 1469598103934665603ULL, size = 0;
    char          buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      for (std::streamsize i = 0; i < in.gcount(); ++i)
        hash = (hash ^ std::uint8_t(buf[i])) * 1099511628211ULL;
      size += std::uint64_t(in.gcount());
    }
    keys.emplace_back(k + ".contents", fmt::format("{} bytes, FNV-1a {:016x}", size, hash));
  }
  return keys;
}

/// "key: a there, b here" for every key that differs and may not (sorted by key). A file's
/// `.contents` that the checkpoint does not hold (written before they were kept) is not compared.
std::vector<std::string> differences(const std::map<std::string, std::string>& then,
                                     const std::map<std::string, std::string>& now) {
  std::vector<std::string> out;
  for (const auto& [k, v] : then)
    if (!may_change(k)) {
      const auto it = now.find(k);
      if (it == now.end())
        out.push_back(fmt::format("{}: {} in the checkpoint's scene, not set here", k, v));
      else if (it->second != v)
        out.push_back(fmt::format("{}: {} in the checkpoint's scene, {} here", k, v, it->second));
    }
  for (const auto& [k, v] : now)
    if (!may_change(k) && !then.contains(k) && !k.ends_with(".contents"))
      out.push_back(fmt::format("{}: not set in the checkpoint's scene, {} here", k, v));
  return out;
}

} // namespace

void Run::write_checkpoint() {
  const Stopwatch watch(times_.output);
  const auto      path = options_.out_dir / kCheckpointFile;
  ArchiveWriter   out(path, writer_);
  out.put("format", std::string(kFormatName));
  out.put_int("format_version", kFormatVersion);
  out.put("program_version", std::string(kVersion));
  out.put("scene", scene_.file);
  out.put("scene_keys", keys_text(keys_with_contents(scene_)));
  solver_.write_checkpoint(out, "dem");
  substrate_->write_checkpoint(out); // collective: gathers the field to the writing rank

  const double particle_steps =
      solver_.decomposed() ? solver_.halo()->sum(record_.particle_steps) : record_.particle_steps;
  out.put("run/schedule", std::vector<double>{next_row_, next_vtk_, next_checkpoint_,
                                              record_.settle_end, particle_steps});
  const double wall =
      wall_time_before_ +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  out.put("run/wall_time_s", wall);
  out.put("run/state",
          std::vector<std::int64_t>{phase_ == Phase::settle ? 0 : 1,
                                    (moved_ ? 1 : 0) | (moved_spreading_ ? 2 : 0), steps_run_,
                                    std::int64_t(record_.particles_initial),
                                    std::int64_t(series_ ? series_->rows() : 0)});
  if (build_)
    out.put("run/build", std::span<const std::int64_t>(build_->state()));
  out.put("run/build_part", std::span<const double>(build_->part_state()));
  if (vtk_particles_) {
    put_frames(out, "run/vtk/particles", *vtk_particles_);
    for (std::size_t k = 0; k < vtk_walls_.size(); ++k)
      put_frames(out, fmt::format("run/vtk/wall_{}", k), vtk_walls_[k]);
  }
  put_range(out, "run/view/speed", paraview_.speed);
  put_range(out, "run/view/temperature", paraview_.temperature);
  out.put("run/view/times",
          std::vector<double>{paraview_.start_time, paraview_.time,
                              paraview_.has_frames ? 1.0 : 0.0, paraview_.framed ? 1.0 : 0.0});
  out.put("run/view/box", std::vector<Vec3>{paraview_.frame_lower, paraview_.frame_upper});
  out.commit();
  last_checkpoint_ = solver_.time();
}

void Run::adopt_output(const std::filesystem::path& from) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path  source = from.empty() ? fs::path(".") : from;
  if (fs::equivalent(source, options_.out_dir, ec) || !fs::is_directory(source))
    return;
  // Continued into another folder: the new one gets the run so far (the rows and frames before
  // the checkpoint are cut to it below), so that it holds the whole run on its own.
  std::vector<fs::path> parts = {"series.csv", "particles", "particles.pvd", "substrate"};
  for (const auto& w : solver_.walls())
    parts.push_back("wall_" + w.name()), parts.push_back("wall_" + w.name() + ".pvd");
  for (const auto& part : parts)
    if (fs::exists(source / part)) {
      fs::copy(source / part, options_.out_dir / part,
               fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
      if (ec)
        throw RunError(fmt::format("--restart: cannot copy {} into {}: {}",
                                   (source / part).string(), options_.out_dir.string(),
                                   ec.message()));
    }
  log_info("continuing into {}: the output of the run so far copied from {}",
           options_.out_dir.string(), source.string());
}

void Run::resume(const std::filesystem::path& file) {
  const ArchiveReader in(file);
  in.require(in.has("format") && in.text("format") == kFormatName,
             "not a Pulvis checkpoint (no 'format' of that name)");
  const auto version = in.integer("format_version");
  if (version != kFormatVersion)
    throw InputError(fmt::format("{}: checkpoint format version {}, this pulvis {} reads version "
                                 "{} only",
                                 file.string(), version, kVersion, kFormatVersion));
  // The physics and geometry must be the checkpoint's: every key but what a continuation may
  // change, overrides included (before the state is read, whose own checks are narrower).
  in.require(in.has("scene_keys"), "the checkpoint holds no scene keys (an older version)");
  const auto changed =
      differences(keys_of(in.text("scene_keys")), keys_of(keys_text(keys_with_contents(scene_))));
  if (!changed.empty()) {
    std::string list;
    for (const auto& c : changed)
      list += "\n  " + c;
    if (!options_.allow_changes)
      throw InputError(fmt::format(
          "{}: this scene (with its --set options) is not the one the checkpoint was written by; "
          "a continuation may change only time.end, output.*, phases.static.*, analysis.* and "
          "title. Differences:{}\nRun with the checkpoint's scene and options, or add "
          "--allow-changes to continue with the changed scene anyway (after a failure, say)",
          file.string(), list));
    log_warn("continuing {} with a changed scene (--allow-changes): the continuation is not the "
             "run the checkpoint was part of. Changed:{}",
             file.string(), list);
  }
  const double dt_before = in.doubles("dem/clock", 3)[2];
  try {
    solver_.read_checkpoint(in, "dem");
    substrate_->read_checkpoint(in);
  } catch (const InputError& e) { // say whose checkpoint it is
    const auto written_by = in.text("scene");
    if (written_by == scene_.file)
      throw;
    throw InputError(fmt::format("{}; it was written by a run of {}, this scene is {}", e.what(),
                                 written_by, scene_.file));
  }

  const auto schedule = in.doubles("run/schedule", 5);
  next_row_           = schedule[0];
  next_vtk_           = schedule[1];
  next_checkpoint_    = schedule[2];
  record_.settle_end  = schedule[3];
  // Each rank counts its own particle-steps; the checkpoint holds all ranks' on rank 0.
  record_.particle_steps = solver_.decomposed() && solver_.halo()->rank() != 0 ? 0.0 : schedule[4];
  wall_time_before_      = in.scalar("run/wall_time_s");
  const auto state       = in.int64s("run/state");
  in.require(state.size() == 5, "'run/state' is not the five entries of this version");
  phase_                    = state[0] == 0 ? Phase::settle : Phase::spread;
  moved_                    = (state[1] & 1) != 0;
  moved_spreading_          = (state[1] & 2) != 0;
  steps_run_                = long(state[2]);
  record_.particles_initial = std::size_t(state[3]);
  if (writer_) {
    adopt_output(file.parent_path());
    series_.emplace((options_.out_dir / "series.csv").string(), columns_, std::size_t(state[4]));
  }
  if (build_) {
    in.require(in.has("run/build"), "the checkpoint is not of a build (no 'run/build')");
    in.require(in.has("run/build_part"), "the checkpoint holds no part state ('run/build_part')");
    build_->resume(in.int64s("run/build"), in.doubles("run/build_part", 5), solver_, *substrate_);
  }
  if (vtk_particles_ && in.has("run/vtk/particles")) {
    vtk_particles_->resume(get_frames(in, "run/vtk/particles"));
    for (std::size_t k = 0; k < vtk_walls_.size(); ++k)
      vtk_walls_[k].resume(get_frames(in, fmt::format("run/vtk/wall_{}", k)));
  }
  paraview_.speed       = get_range(in, "run/view/speed");
  paraview_.temperature = get_range(in, "run/view/temperature");
  const auto times      = in.doubles("run/view/times", 4);
  paraview_.start_time  = times[0];
  paraview_.time        = times[1];
  paraview_.has_frames  = times[2] != 0;
  paraview_.framed      = times[3] != 0;
  const auto box        = in.vec3s("run/view/box");
  in.require(box.size() == 2, "'run/view/box' is not two corners");
  paraview_.frame_lower = box[0];
  paraview_.frame_upper = box[1];

  // The phase the run was in: wall motion started or not, as the solver has it.
  if (phase_ == Phase::settle)
    expect_end(ds_.phases.settle_max_time);
  else
    expect_end(record_.settle_end);
  last_checkpoint_       = solver_.time();
  record_.restarted_from = file.string();
  record_.restart_time   = solver_.time();
  log_info("continuing from {} at t = {:.6g} s (step {}){}", file.string(), solver_.time(),
           solver_.steps(),
           dt_before == solver_.dt()
               ? ""
               : fmt::format("; the time step changed from {:.4g} s to {:.4g} s: the "
                             "continuation is not the one the first run would have taken",
                             dt_before, solver_.dt()));
}

} // namespace pulvis::app
