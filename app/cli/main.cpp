// pulvis: the command-line program.
//
//   pulvis run SCENE.yaml [--out DIR] [--set key.path=value ...] [--no-vtk] [--quiet]
//              [--restart DIR/checkpoint.h5]
//   pulvis check SCENE.yaml [--json] [--set key.path=value ...]
//   pulvis analyze OUTDIR [--scene SCENE.yaml] [--set key.path=value ...]
//   pulvis plot OUTDIR
//   pulvis sweep STUDY.yaml [--jobs N] [--size NAME] [--dry-run] [--out DIR] [--retry-failed]
//                [--set ...]
//   pulvis clump (--stl FILE | --ellipsoid a,b,c | --superquadric a,b,c,e1,e2) [options]
//
// Exit codes: 0 ok, 2 bad input (scene or command line), 1 failure during the run, 128 + N when
// signal N (SIGINT, SIGTERM) stopped the run after it wrote its output.

#include "app/cli/analyze_command.hpp"
#include "app/cli/check.hpp"
#include "app/cli/clump_command.hpp"
#include "app/cli/plot_command.hpp"
#include "app/cli/sweep_command.hpp"
#include "app/run/run.hpp"
#include "app/scene/scene.hpp"
#include "base/interrupt.hpp"
#include "dem/contact/contact_laws.hpp"
#include "dem/parallel/message_transport.hpp"

#include "base/error.hpp"
#include "base/log.hpp"
#include "base/version.hpp"

#ifdef PULVIS_HAVE_DEALII
#include "fem/substrate.hpp"
#endif

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

namespace {

int pulvis_main(int argc, char** argv) {
  using namespace pulvis;
  dem::prefer_copied_messages(); // before MPI starts
#ifdef PULVIS_HAVE_DEALII
  // MPI and PETSc for the substrate model (all ranks run the same particles).
  fem::ParallelSession parallel(argc, argv);
#endif
  CLI::App app{"Pulvis: DEM simulation of powder spreading for powder bed fusion"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pulvis " + std::string(kVersion));

  std::string              scene_file;
  std::vector<std::string> overrides;
  std::string              out_dir;
  bool                     no_vtk = false, quiet = false, json = false;

  auto* run = app.add_subcommand("run", "Run a scene");
  run->add_option("scene", scene_file, "Scene file (YAML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out,-o", out_dir, "Output directory (default: out/<scene name>)");
  run->add_option("--set,-s", overrides, "Override a scene key: key.path=value (repeatable)");
  run->add_flag("--no-vtk", no_vtk, "Write no ParaView files");
  std::string restart;
  run->add_option("--restart", restart,
                  "Continue from a checkpoint (OUT/checkpoint.h5) of a run of this scene")
      ->check(CLI::ExistingFile);
  bool allow_changes = false;
  run->add_flag("--allow-changes", allow_changes,
                "With --restart: continue although the scene differs from the checkpoint's in "
                "more than time.end, output.*, phases.static.*, analysis.* and title (listed)");
  run->add_flag("--quiet,-q", quiet, "No progress or log lines");

  auto* check = app.add_subcommand("check", "Validate a scene and report what it implies");
  check->add_option("scene", scene_file, "Scene file (YAML)")->required()->check(CLI::ExistingFile);
  check->add_option("--set,-s", overrides, "Override a scene key: key.path=value (repeatable)");
  check->add_flag("--json", json, "Print the report as JSON");

  app::AnalyzeCommand analyze_options;
  auto*               analyze = app.add_subcommand(
                    "analyze", "Analyse the deposited layer of a finished run (the scene's `analysis`)");
  analyze->add_option("outdir", analyze_options.out_dir, "Output folder of the run")
      ->required()
      ->check(CLI::ExistingDirectory);
  analyze
      ->add_option("--scene", analyze_options.scene,
                   "Scene file (default: the one in summary.json)")
      ->check(CLI::ExistingFile);
  analyze->add_option("--set,-s", analyze_options.overrides,
                      "Override a scene key: key.path=value (repeatable), e.g. an analysis box");

  app::SweepCommand sweep_options;
  auto*             sweep = app.add_subcommand(
                  "sweep", "Run a parameter study: a base scene, parameters as lists, repeats (docs/studies)");
  sweep->add_option("study", sweep_options.study, "Study file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  sweep
      ->add_option("--jobs,-j", sweep_options.jobs,
                   "Runs at a time (default: the cores; 1 per rank under mpirun)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--out,-o", sweep_options.out, "Output folder (default: the study's `out`)");
  sweep->add_option("--size", sweep_options.size,
                    "Which of the study's `sizes` (default: the first, e.g. reduced)");
  sweep->add_option("--set,-s", sweep_options.overrides,
                    "Override a key of the study file: key.path=value (repeatable)");
  sweep->add_flag("--dry-run", sweep_options.dry_run,
                  "List the runs and their estimated cost (from pulvis check); run nothing");
  sweep->add_flag("--retry-failed", sweep_options.retry_failed,
                  "Run the runs that failed or were refused again");

  std::string plot_dir;
  auto*       plot = app.add_subcommand(
            "plot",
            "Draw a run's plots (temperatures, heat routes, energy, wall forces, packing) as PNGs");
  plot->add_option("outdir", plot_dir, "Output folder of the run")
      ->required()
      ->check(CLI::ExistingDirectory);

  auto* models = app.add_subcommand(
      "models", "List the contact models by role, with the material keys each reads");

  app::ClumpCommand clump_options;
  auto*             clump = app::add_clump_subcommand(app, clump_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (quiet)
      set_log_level(LogLevel::quiet);
#ifdef PULVIS_HAVE_DEALII
    if (fem::ParallelSession::this_rank() != 0)
      set_log_level(LogLevel::quiet); // rank 0 speaks
#endif
    if (*models) {
      std::cout << dem::registry_report();
      return 0;
    }
    if (*plot) {
      app::run_plot_command(plot_dir);
      return 0;
    }
    if (*analyze) {
      app::run_analyze_command(analyze_options);
      return 0;
    }
    if (*sweep) {
      sweep_options.program = std::filesystem::read_symlink("/proc/self/exe").string();
      return app::run_sweep_command(sweep_options);
    }
    if (*clump) {
      app::run_clump_command(clump_options, std::cout);
      return 0;
    }
    if (*check) {
      const auto scene = app::load_scene(scene_file, overrides, false);
      std::cout << (json ? app::check_report_json(scene) : app::check_report(scene));
      return 0;
    }
    auto            scene = app::load_scene(scene_file, overrides, true);
    app::RunOptions opt;
    opt.out_dir       = out_dir.empty() ? std::filesystem::path("out") /
                                        std::filesystem::path(scene_file).parent_path().filename()
                                        : std::filesystem::path(out_dir);
    opt.vtk           = !no_vtk;
    opt.restart       = restart;
    opt.allow_changes = allow_changes;
    catch_interrupts();
    app::run_scene(scene, opt);
    return 0;
  } catch (const Interrupted& e) {
    std::cerr << "stopped: " << e.what() << '\n';
    return 128 + e.signal();
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const Error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}

} // namespace

int main(int argc, char** argv) {
  // Everything, the command line's set-up included, reports a failure as a message and an exit
  // code, never as an escaped exception.
  try {
    return pulvis_main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
