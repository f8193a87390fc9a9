// The coupled substrate of a run: the deal.II plate and its exchange with the powder
// (plate_exchange.hpp), behind the SubstrateLink the run loop sees.
#include "app/substrate/substrate_link.hpp"
#include "base/interrupt.hpp"
#include "coupling/plate_exchange.hpp"

#include "fem/substrate.hpp"

#include "base/log.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>

namespace pulvis::app {

namespace {

using Json = nlohmann::ordered_json;

class PlateLink final : public SubstrateLink {
public:
  PlateLink(const Scene& scene, dem::Solver& solver)
      : scene_(scene), solver_(solver), substrate_(*scene.substrate, MPI_COMM_WORLD),
        exchange_(solver, scene.coupled_wall, substrate_, *scene.substrate, scene.coupling) {
    if (scene.build && scene.build->part) {
      const auto& part = *scene.build->part;
      exchange_.add_part(part.wall, part.x0, part.x1, part.y0, part.y1);
    }
    log_info("coupled: substrate {} dofs, {} scheme, macro step {:.4g} s = {} DEM steps{}, "
             "amplification factor {:.3g}",
             substrate_.info().n_dofs, to_string(scene.coupling.scheme), scene.macro_step.seconds(),
             scene.macro_step.dem_steps(), scene.macro_step.automatic() ? " (automatic)" : "",
             scene.stability.factor());
  }

  [[nodiscard]] const coupling::MacroStep& macro_step() const override { return scene_.macro_step; }
  void begin_window() override { exchange_.begin_window(scene_.macro_step.seconds()); }
  void end_window() override { (void)exchange_.end_window(); }

  [[nodiscard]] std::vector<std::string> columns() const override {
    return {"substrate_temperature_mean", "substrate_stored_change",
            "heat_into_substrate",        "heat_heater",
            "heat_substrate_surface",     "coupled_energy_imbalance"};
  }
  [[nodiscard]] std::vector<double> row() const override;
  void snapshot(const std::filesystem::path& out_dir, double t) override {
    substrate_.write_output(out_dir / "substrate", t);
  }
  void add_to_view(dem::ParaviewView& view) const override {
    view.fields = {{"substrate/substrate"}};
    if (scene_.coupled_wall < view.walls.size())
      view.walls[scene_.coupled_wall].shown = false;
    const auto info = substrate_.info();
    view.include_box(info.lower, info.upper);
    view.temperature.include(substrate_.min_temperature(), substrate_.max_temperature());
  }
  void               summarize(Json& j) const override;
  [[nodiscard]] bool any_rank(bool local) const override {
    int in = local ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    return out != 0;
  }

  double grow_part(double z_top, double temperature) override {
    const double joules = substrate_.grow_part(z_top, temperature);
    exchange_.set_part_top(z_top);
    return joules;
  }
  void                 set_part_top(double z) override { exchange_.set_part_top(z); }
  [[nodiscard]] double part_top_temperature() const override {
    const auto&       part = *scene_.build->part;
    const double      z    = substrate_.info().upper.z;
    std::vector<Vec3> points;
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        points.push_back({part.x0 + (part.x1 - part.x0) * (i + 0.5) / 5,
                          part.y0 + (part.y1 - part.y0) * (j + 0.5) / 5, z});
    const auto t   = substrate_.temperature_at(points);
    double     sum = 0;
    for (double v : t)
      sum += v;
    return sum / double(t.size());
  }

  void write_checkpoint(ArchiveWriter& out) const override {
    substrate_.write_checkpoint(out, "fem");
    exchange_.write_checkpoint(out, "coupling");
  }
  void read_checkpoint(const ArchiveReader& in) override {
    substrate_.read_checkpoint(in, "fem");
    exchange_.read_checkpoint(in, "coupling");
  }

private:
  const Scene&            scene_;
  dem::Solver&            solver_;
  fem::Substrate          substrate_;
  coupling::PlateExchange exchange_;
};

/// One ledger over both models: particles and substrate stored energy against what came from
/// outside (heater, substrate surface, gas and radiation of the particles, particles removed).
/// The plate exchange is internal: the substrate receives exactly what the particles lose.
std::vector<double> PlateLink::row() const {
  const auto   totals      = solver_.totals(); // every rank's particles (collective)
  const auto&  ledger      = totals.ledger;
  const auto   acc         = substrate_.account();
  const double d_p         = totals.stored - ledger.stored_initial;
  const double d_s         = acc.stored_change;
  double       other_walls = 0;
  const auto&  coupled     = exchange_.coupled_walls(); // their heat went into the substrate
  for (std::size_t k = 0; k < ledger.wall_in.size(); ++k)
    if (std::find(coupled.begin(), coupled.end(), std::uint32_t(k)) == coupled.end())
      other_walls += ledger.wall_in[k];
  const double surface = acc.heat_in.flux + acc.heat_in.convection + acc.heat_in.radiation;
  // Fused powder leaves the particles' ledger (removed_out) and its solid enters the substrate's
  // (activated): the difference is the heat the fusion put in.
  const double external = acc.heat_in.dirichlet + surface + acc.heat_in.source +
                          acc.heat_in.activated + ledger.convection_in + ledger.radiation_in -
                          ledger.removed_out + other_walls;
  // Relative to the energy turned over, but at least a millionth of the energy both models store
  // (relative to 0 K): before any real exchange the substrate's solver round-off (~1e-18 J) is
  // not an imbalance of the coupling.
  const double stored_total =
      std::abs(acc.stored_energy) +
      std::abs(totals.stored + ledger.reference_temperature * totals.heat_capacity);
  const double turnover =
      std::max(ledger.turnover + std::abs(acc.heat_in.dirichlet) + std::abs(surface) +
                   std::abs(exchange_.deposited()) + std::abs(acc.heat_in.activated),
               1e-6 * stored_total);
  const double imbalance = turnover > 0 ? std::abs(d_p + d_s - external) / turnover : 0.0;
  return {substrate_.mean_temperature(), d_s,     exchange_.deposited(),
          acc.heat_in.dirichlet,         surface, imbalance};
}

void PlateLink::summarize(Json& j) const {
  const auto acc     = substrate_.account();
  const auto windows = exchange_.windows();
  j["coupling"]      = {
           {"scheme", to_string(scene_.coupling.scheme)},
           {"relaxation", to_string(scene_.coupling.relaxation)},
           {"macro_step_s", scene_.macro_step.seconds()},
           {"macro_step_dem_steps", scene_.macro_step.dem_steps()},
           {"macro_step_automatic", scene_.macro_step.automatic()},
           {"amplification_factor", scene_.stability.factor()},
           {"windows", windows},
           {"substrate_solves", exchange_.solves()},
           {"mean_iterations", windows ? double(exchange_.solves()) / double(windows) : 0.0},
           {"max_iterations", exchange_.max_iterations_used()},
           {"unconverged_windows", exchange_.unconverged()},
           {"energy_imbalance", row().back()}};
  const fem::SolverStats stats = substrate_.solver_stats();
  j["substrate"]               = {
                    {"dofs", substrate_.info().n_dofs},
                    {"top_mesh_size_m", substrate_.info().top_mesh_size},
                    {"temperature_min_K", substrate_.min_temperature()},
                    {"temperature_mean_K", substrate_.mean_temperature()},
                    {"temperature_max_K", substrate_.max_temperature()},
                    {"heat_from_powder_J", exchange_.deposited()},
                    {"heat_from_heater_J", acc.heat_in.dirichlet},
                    {"heat_through_surface_J", acc.heat_in.flux + acc.heat_in.convection + acc.heat_in.radiation},
                    {"stored_change_J", acc.stored_change},
                    {"linear_solver",
                     {{"preconditioner", stats.preconditioner},
                      {"max_cell_fourier_number", stats.max_fourier},
                      {"setups", stats.setups},
                      {"cg_solves", stats.linear_solves},
                      {"mean_cg_iterations",
         stats.linear_solves ? double(stats.cg_iterations) / double(stats.linear_solves) : 0.0}}}};
}

} // namespace

std::unique_ptr<SubstrateLink> make_substrate_link(const Scene& scene, dem::Solver& solver) {
  if (scene.has_particles && scene.has_substrate)
    return std::make_unique<PlateLink>(scene, solver);
  return std::make_unique<SubstrateLink>();
}

bool is_writing_rank() {
  int mpi_running = 0; // a DEM-only caller (a test) may not have started MPI
  MPI_Initialized(&mpi_running);
  return !mpi_running || fem::ParallelSession::this_rank() == 0;
}

void run_substrate_alone(const Scene& scene, const std::filesystem::path& out_dir) {
  log_info("pulvis: substrate alone to t = {:g} s", scene.t_end);
  fem::SubstrateRunRecord record;
  const bool              completed = fem::run_substrate(
                   *scene.substrate, scene.t_end, out_dir, [] { return interrupt_signal() != 0; }, &record);
  if (is_writing_rank()) { // the ParaView view of the substrate's series, as a run with particles
    dem::ParaviewView view;
    view.particles = "";
    view.fields    = {{"substrate"}};
    view.time      = record.t_last;
    view.include_box(record.lower, record.upper);
    view.temperature.include(record.t_min, record.t_max);
    dem::write_paraview_files(out_dir, view);
  }
  if (!completed) {
    const int sig = interrupt_signal() != 0 ? interrupt_signal() : SIGTERM;
    throw Interrupted(sig, fmt::format("interrupted by {}; output so far is in {}",
                                       signal_name(sig), out_dir.string()));
  }
  log_info("done; output in {}", out_dir.string());
}

} // namespace pulvis::app
