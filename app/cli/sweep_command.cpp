#include "app/cli/sweep_command.hpp"

#include "app/plots/plot_script.hpp"
#include "app/plots/sweep_plot_script.hpp" // generated from plot_sweep.py (app/CMakeLists.txt)
#include "app/sweep/sweep_study.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#ifdef PULVIS_HAVE_DEALII
#include "fem/substrate.hpp"
#endif

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace pulvis::app {

namespace {
namespace fs = std::filesystem;
using Json   = nlohmann::ordered_json;
using Clock  = std::chrono::steady_clock;

/// The environment without the MPI launcher's variables: each run is a process of its own, not a
/// rank of the sweep's job.
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v   = *e;
    bool              mpi = false;
    for (const char* prefix : {"OMPI_", "PMIX_", "PRTE_", "OPAL_", "PMI_", "HYDRA_"})
      mpi = mpi || v.rfind(prefix, 0) == 0;
    if (!mpi)
      env.push_back(v);
  }
  return env;
}

/// Starts `program args...` with stdout and stderr into `log`; returns its pid.
pid_t spawn(const std::string& program, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 2);
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  static const auto  env_text = child_environment();
  std::vector<char*> envp;
  envp.reserve(env_text.size() + 1);
  for (const auto& e : env_text)
    envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t     pid = 0;
  const int err = posix_spawn(&pid, program.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0)
    throw RunError(fmt::format("cannot start {}: {}", program, std::strerror(err)));
  return pid;
}

std::string describe_exit(int status) {
  if (WIFEXITED(status))
    return fmt::format("exit {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return fmt::format("killed by signal {}", WTERMSIG(status));
  return "ended abnormally";
}

std::optional<Json> read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in)
    return std::nullopt;
  try {
    return Json::parse(in);
  } catch (...) {
    return std::nullopt;
  }
}

/// summary.json's value at a dotted path ("analysis.boxes.0.porosity"); null if absent.
Json lookup(const Json& j, const std::string& path) {
  const Json*       cur = &j;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (cur->is_object() && cur->contains(part))
      cur = &(*cur)[part];
    else if (cur->is_array() && !part.empty() &&
             part.find_first_not_of("0123456789") == std::string::npos &&
             std::stoul(part) < cur->size())
      cur = &(*cur)[std::stoul(part)];
    else
      return nullptr;
  }
  return *cur;
}

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos)
    return v;
  std::string q = "\"";
  for (char c : v)
    q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

std::string json_text(const Json& v) {
  if (v.is_null())
    return "";
  if (v.is_string())
    return v.get<std::string>();
  if (v.is_number_float())
    return fmt::format("{}", v.get<double>());
  return v.dump();
}

/// The last "error: ..." line of a run's log (a refused scene says why there).
std::string log_error(const fs::path& log) {
  std::ifstream in(log);
  std::string   line, last;
  while (std::getline(in, line))
    if (line.rfind("error: ", 0) == 0)
      last = line.substr(7);
  return last;
}

struct RunState {
  StudyRun    run;
  fs::path    dir;
  bool        mine     = true;
  bool        finished = false; // earlier, or now
  bool        earlier  = false;
  std::string status; // ok, failed, refused
  std::string diagnosis;
  double      wall_s = 0;
};

Json run_record(const Study& s, const StudyRun& r) {
  Json p;
  for (std::size_t k = 0; k < s.parameters.size(); ++k)
    p[s.parameters[k].name] = s.parameters[k].values[r.value[k]];
  return {{"index", r.index},
          {"repeat", r.repeat},
          {"parameters", p},
          {"scene", s.scene},
          {"overrides", r.overrides}};
}

/// Reads how a run ended from its folder; false if it has not ended (or ran other assignments).
bool read_outcome(RunState& st, const Study& s, bool retry_failed) {
  const auto rec = read_json(st.dir / "sweep_run.json");
  if (!rec || (*rec)["overrides"] != Json(st.run.overrides) || (*rec)["scene"] != s.scene)
    return false;
  if (const auto sum = read_json(st.dir / "summary.json")) {
    // A run stopped by SIGINT or SIGTERM has not ended: a resumed sweep runs it again.
    if (sum->value("status", "") == "interrupted")
      return false;
    st.status    = sum->value("status", "failed");
    st.diagnosis = sum->value("diagnosis", "");
    st.wall_s    = sum->value("wall_time_s", 0.0);
  } else if (rec->contains("refused")) {
    st.status    = "refused";
    st.diagnosis = (*rec)["refused"].get<std::string>();
  } else {
    return false;
  }
  return !(retry_failed && st.status != "ok");
}

std::vector<std::string> run_args(const Study& s, const RunState& st) {
  std::vector<std::string> a{"run", s.scene, "--out", st.dir.string(), "--quiet"};
  for (const auto& o : st.run.overrides) {
    a.emplace_back("--set");
    a.push_back(o);
  }
  return a;
}

int dry_run(const Study& s, std::vector<RunState>& runs, const std::string& program,
            const fs::path& out, int jobs) {
  // The rate: measured by this study's finished runs, or a typical one of this machine.
  double rate     = 0;
  int    measured = 0;
  for (const auto& st : runs)
    if (const auto sum = read_json(st.dir / "summary.json");
        sum && sum->value("status", "") == "ok" && sum->value("particle_steps_per_s", 0.0) > 0) {
      rate += sum->value("particle_steps_per_s", 0.0);
      ++measured;
    }
  rate = measured ? rate / measured : 3e6;
  // The checks, `jobs` at a time, each into its own file.
  const fs::path dir = out / "dry_run";
  fs::create_directories(dir);
  std::vector<int>             statuses(runs.size(), 0);
  std::map<pid_t, std::size_t> running;
  for (std::size_t i = 0; i < runs.size() || !running.empty();) {
    if (i < runs.size() && int(running.size()) < jobs) {
      std::vector<std::string> a{"check", s.scene, "--json"};
      for (const auto& o : runs[i].run.overrides) {
        a.emplace_back("--set");
        a.push_back(o);
      }
      running[spawn(program, a, dir / (runs[i].run.folder() + ".json"))] = i;
      ++i;
      continue;
    }
    int         status = 0;
    const pid_t pid    = waitpid(-1, &status, 0);
    if (pid < 0)
      throw RunError(fmt::format("sweep: waiting for the checks failed: {}", std::strerror(errno)));
    if (const auto it = running.find(pid); it != running.end()) {
      statuses[it->second] = status;
      running.erase(it);
    }
  }
  double total = 0, expected = 0;
  int    errors = 0;
  log_info("{} runs of {} (scene {}):", runs.size(), s.file, s.scene);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    auto&          st     = runs[i];
    const int      status = statuses[i];
    const fs::path tmp    = dir / (st.run.folder() + ".json");
    std::string    what;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      const auto   j     = read_json(tmp);
      const double n     = j ? lookup(*j, "particles.estimated_count").get<double>() : 0.0;
      const double steps = j ? lookup(*j, "steps_to_run").get<double>() : 0.0;
      const double t_end = j ? lookup(*j, "end_time_s").get<double>() : 0.0;
      // A run that stops once static ends about when its walls stop, after settling: the settle
      // limit, the last motion's end and 0.03 s to come to rest (measured on the spreading
      // cases: 0.02-0.04 s), or t_end.
      double motion = 0;
      if (j && (*j)["walls"].is_array())
        for (const auto& w : (*j)["walls"])
          if (w.value("moves", false))
            motion = std::max(motion, w.value("motion_ends_s", 0.0));
      double end = t_end;
      if (j && lookup(*j, "phases.stop_when_static") == Json(true))
        end = std::min(t_end, lookup(*j, "phases.settle_max_time_s").get<double>() + motion + 0.03);
      const double ps = n * steps, likely = t_end > 0 ? ps * end / t_end : ps;
      total += ps;
      expected += likely;
      what = fmt::format("{:.3g} particles x {:.3g} steps = {:.3g} particle-steps at most, "
                         "{:.3g} expected (~{:.0f} min)",
                         n, steps, ps, likely, likely / rate / 60);
    } else {
      ++errors;
      std::ifstream in(tmp);
      std::string   msg((std::istreambuf_iterator<char>(in)), {});
      what = "REFUSED: " + msg.substr(0, msg.find('\n'));
    }
    std::string params;
    for (std::size_t k = 0; k < s.parameters.size(); ++k)
      params +=
          fmt::format("{}={} ", s.parameters[k].name, s.parameters[k].values[st.run.value[k]]);
    log_info("  {} {}repeat {}: {}", st.run.folder(), params, st.run.repeat, what);
  }
  fs::remove_all(dir);
  log_info("total {:.3g} particle-steps expected ({:.3g} at most, to every run's end time): "
           "about {:.2g} h on one core at {:.2g} particle-steps/s ({}){}",
           expected, total, expected / rate / 3600, rate,
           measured ? fmt::format("measured by {} finished runs of this study", measured)
                    : std::string("typical of the spreading cases on this machine"),
           errors ? fmt::format("; {} runs refused", errors) : std::string());
  return errors ? 2 : 0;
}

void write_results(const Study& s, const std::vector<RunState>& runs, const fs::path& out) {
  std::ofstream csv(out / "results.csv");
  csv << "run,repeat";
  for (const auto& p : s.parameters)
    csv << ',' << csv_field(p.name);
  csv << ",status,wall_time_s";
  for (const auto& r : s.results)
    csv << ',' << csv_field(r.first);
  csv << ",diagnosis\n";
  for (const auto& st : runs) {
    csv << st.run.folder() << ',' << st.run.repeat;
    for (std::size_t k = 0; k < s.parameters.size(); ++k)
      csv << ',' << csv_field(s.parameters[k].values[st.run.value[k]]);
    csv << ',' << (st.finished ? st.status : "not run") << ',' << st.wall_s;
    const auto sum = read_json(st.dir / "summary.json");
    for (const auto& r : s.results) {
      const Json v = sum && st.status == "ok" ? lookup(*sum, r.second) : Json();
      csv << ',' << csv_field(json_text(v));
    }
    csv << ',' << csv_field(st.diagnosis) << '\n';
  }
  csv.close();
  if (!csv)
    throw RunError(fmt::format("{}: cannot write results.csv (disk full?)", out.string()));
}

int rank() {
#ifdef PULVIS_HAVE_DEALII
  return int(fem::ParallelSession::this_rank());
#else
  return 0;
#endif
}
int n_ranks() {
#ifdef PULVIS_HAVE_DEALII
  return int(fem::ParallelSession::n_ranks());
#else
  return 1;
#endif
}
void barrier() {
#ifdef PULVIS_HAVE_DEALII
  MPI_Barrier(MPI_COMM_WORLD);
#endif
}
} // namespace

int run_sweep_command(const SweepCommand& c) {
  const Study           s   = read_study(c.study, c.overrides, c.size);
  const fs::path        out = c.out.empty() ? fs::path(s.out) : fs::path(c.out);
  const int             me = rank(), ranks = n_ranks();
  std::vector<RunState> runs;
  for (const auto& r : expand_study(s)) {
    RunState st;
    st.run  = r;
    st.dir  = out / "runs" / r.folder();
    st.mine = int(r.index % std::size_t(ranks)) == me;
    runs.push_back(std::move(st));
  }
  const int jobs =
      c.jobs > 0 ? c.jobs : (ranks > 1 ? 1 : std::max(1, int(std::thread::hardware_concurrency())));
  if (c.dry_run)
    return me == 0 ? dry_run(s, runs, c.program, out, jobs) : 0;

  if (me == 0) {
    fs::create_directories(out / "runs");
    Json j{{"study", s.file},
           {"title", s.title},
           {"scene", s.scene},
           {"set", s.set},
           {"combine", s.zip ? "zip" : "product"},
           {"repeats", s.repeats}};
    for (const auto& p : s.parameters)
      j["parameters"].push_back({{"name", p.name}, {"keys", p.keys}, {"values", p.values}});
    for (const auto& r : s.results)
      j["results"].push_back({{"name", r.first}, {"path", r.second}});
    for (const auto& st : runs)
      j["runs"].push_back(run_record(s, st.run));
    std::ofstream(out / "study.json") << j.dump(2) << '\n';
  }
  barrier();

  std::vector<RunState*> todo;
  std::size_t            earlier = 0;
  for (auto& st : runs) {
    if (!st.mine)
      continue;
    if (read_outcome(st, s, c.retry_failed)) {
      st.finished = st.earlier = true;
      ++earlier;
    } else {
      todo.push_back(&st);
    }
  }
  log_info("sweep {}: {} runs{}, {} finished earlier, {} to run, {} at a time{}", s.title,
           runs.size(),
           ranks > 1 ? fmt::format(" ({} on this rank of {})", todo.size() + earlier, ranks) : "",
           earlier, todo.size(), jobs, ranks > 1 ? " per rank" : "");

  std::map<pid_t, RunState*> running;
  std::size_t                next = 0, done = 0;
  const auto                 started = Clock::now();
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && int(running.size()) < jobs) {
      RunState& st = *todo[next++];
      fs::create_directories(st.dir);
      fs::remove(st.dir / "summary.json");
      std::ofstream(st.dir / "sweep_run.json") << run_record(s, st.run).dump(2) << '\n';
      running[spawn(c.program, run_args(s, st), st.dir / "log.txt")] = &st;
    }
    int         status = 0;
    const pid_t pid    = waitpid(-1, &status, 0);
    if (pid < 0)
      throw RunError(fmt::format("sweep: waiting for the runs failed: {}", std::strerror(errno)));
    const auto it = running.find(pid);
    if (it == running.end())
      continue;
    RunState& st = *it->second;
    running.erase(it);
    st.finished       = true;
    const bool exited = WIFEXITED(status);
    if (exited && WEXITSTATUS(status) == 2) { // refused before it ran: record why
      st.status      = "refused";
      st.diagnosis   = log_error(st.dir / "log.txt");
      auto rec       = run_record(s, st.run);
      rec["refused"] = st.diagnosis;
      std::ofstream(st.dir / "sweep_run.json") << rec.dump(2) << '\n';
    } else if (!read_outcome(st, s, false)) {
      st.status    = "failed";
      st.diagnosis = describe_exit(status) + ": " + log_error(st.dir / "log.txt");
    }
    ++done;
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    const double eta     = elapsed / double(done) * double(todo.size() - done);
    log_info("[{}/{}] {}: {}{} ({:.0f} s; ETA {:.0f} min)", done, todo.size(), st.run.folder(),
             st.status, st.diagnosis.empty() ? "" : " - " + st.diagnosis.substr(0, 200), st.wall_s,
             eta / 60);
  }
  barrier();
  if (me != 0)
    return 0;
  // Rank 0 reads every run's outcome from its folder (others ran on other ranks).
  int failed = 0;
  for (auto& st : runs) {
    if (!st.mine)
      st.finished = read_outcome(st, s, false);
    if (st.finished && st.status != "ok")
      ++failed;
  }
  write_results(s, runs, out);
  (void)run_plot_script(kPlotSweepScript, out / "plot_sweep.py", out, "sweep: the plots");
  log_info("sweep {}: {} runs, {} ok, {} failed or refused; {}", s.title, runs.size(),
           runs.size() - std::size_t(failed), failed, (out / "results.csv").string());
  for (const auto& st : runs)
    if (st.finished && st.status != "ok")
      log_warn("  {} {}: {}", st.run.folder(), st.status, st.diagnosis);
  return failed ? 1 : 0;
}

} // namespace pulvis::app
