// The deal.II-free facade (substrate.hpp) over HeatSolver<3>, the plate heat-up runner and the
// `pulvis check` report.

#include "fem/substrate.hpp"

#include "base/error.hpp"
#include "base/log.hpp"
#include "fem/heat_solver.hpp"

#include <deal.II/base/mpi.h>

#include <cmath>
#include <fstream>
#include <functional>

namespace pulvis::fem {

using dealii::Point;

// ------------------------------------------------------------------------------------------------

struct ParallelSession::Impl {
  Impl(int& argc, char**& argv) : session(argc, argv, 1) {}
  dealii::Utilities::MPI::MPI_InitFinalize session;
};

ParallelSession::ParallelSession(int& argc, char**& argv)
    : impl_(std::make_unique<Impl>(argc, argv)) {}
ParallelSession::~ParallelSession() = default;

unsigned ParallelSession::this_rank(MPI_Comm comm) {
  return dealii::Utilities::MPI::this_mpi_process(comm);
}
unsigned ParallelSession::n_ranks(MPI_Comm comm) {
  return dealii::Utilities::MPI::n_mpi_processes(comm);
}

// ------------------------------------------------------------------------------------------------

namespace {
std::vector<Point<3>> to_points(const std::vector<Vec3>& v) {
  std::vector<Point<3>> out;
  out.reserve(v.size());
  for (const auto& p : v)
    out.emplace_back(p.x, p.y, p.z);
  return out;
}
void require_mpi() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  PULVIS_CHECK(initialized, "substrate: MPI/PETSc are not initialised (create a "
                            "pulvis::fem::ParallelSession at the start of main)");
}
} // namespace

struct Substrate::Impl {
  Impl(const SubstrateSettings& s, MPI_Comm comm) : solver(s, comm) {}
  HeatSolver<3> solver;
};

Substrate::Substrate(const SubstrateSettings& settings, MPI_Comm comm)
    : impl_((require_mpi(), std::make_unique<Impl>(settings, comm))) {}
Substrate::~Substrate()                               = default;
Substrate::Substrate(Substrate&&) noexcept            = default;
Substrate& Substrate::operator=(Substrate&&) noexcept = default;

void Substrate::advance(double dt) {
  impl_->solver.advance(dt);
}
void Substrate::deposit(const std::vector<Vec3>& points, const std::vector<double>& joules) {
  impl_->solver.add_point_deposits(to_points(points), joules);
}
double Substrate::grow_part(double z_top, double temperature) {
  return impl_->solver.grow_part(z_top, temperature);
}
double Substrate::part_top() const {
  return impl_->solver.part_top();
}
unsigned Substrate::part_layers_grown() const {
  return impl_->solver.part_layers_grown();
}
std::vector<double> Substrate::temperature_at(const std::vector<Vec3>& points) const {
  return impl_->solver.point_temperatures(to_points(points));
}
unsigned Substrate::add_probe_set(const std::vector<Vec3>& points) {
  return impl_->solver.add_probe_set(to_points(points));
}
std::vector<double> Substrate::probe_temperatures(unsigned set) const {
  return impl_->solver.probe_temperatures(set);
}
std::vector<double> Substrate::conductivity_at(const std::vector<Vec3>& points) const {
  return impl_->solver.point_conductivities(to_points(points));
}
void Substrate::save_state() {
  impl_->solver.save_state();
}
void Substrate::restore_state() {
  impl_->solver.restore_state();
}
void Substrate::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  impl_->solver.write_checkpoint(out, prefix);
}
void Substrate::read_checkpoint(const ArchiveReader& in, const std::string& prefix) {
  impl_->solver.read_checkpoint(in, prefix);
}
EnergyAccount Substrate::account() const {
  return impl_->solver.account();
}
double Substrate::min_temperature() const {
  return impl_->solver.temperature_stats().min;
}
double Substrate::mean_temperature() const {
  return impl_->solver.temperature_stats().mean;
}
double Substrate::max_temperature() const {
  return impl_->solver.temperature_stats().max;
}
void Substrate::write_output(const std::filesystem::path& dir, double time) {
  impl_->solver.output_results(dir, time);
}
SubstrateInfo Substrate::info() const {
  return impl_->solver.info();
}
double Substrate::time() const {
  return impl_->solver.time();
}
SolverStats Substrate::solver_stats() const {
  return impl_->solver.solver_stats();
}

// ------------------------------------------------------------------------------------------------

bool run_substrate(const SubstrateSettings& settings, double t_end,
                   const std::filesystem::path& out_dir, const std::function<bool()>& stop,
                   SubstrateRunRecord* record) {
  require_mpi();
  PULVIS_INPUT_CHECK(settings.time_step > 0,
                     "substrate.time.step is required (> 0) to run the substrate alone");
  PULVIS_INPUT_CHECK(t_end > 0, "substrate run: end time {} s must be positive", t_end);
  const double  interval = settings.output_interval > 0 ? settings.output_interval : t_end / 20;
  const bool    root     = ParallelSession::this_rank() == 0;
  HeatSolver<3> solver(settings, MPI_COMM_WORLD);
  if (root)
    std::filesystem::create_directories(out_dir);
  std::ofstream csv;
  if (root) {
    csv.open(out_dir / "series.csv");
    PULVIS_CHECK(csv.good(), "cannot write {}", (out_dir / "series.csv").string());
    csv << "time,stored_energy,stored_change,heat_dirichlet,heat_flux,heat_convection,"
           "heat_radiation,heat_source,heat_deposited,energy_imbalance,t_min,t_mean,t_max\n";
  }
  SubstrateRunRecord seen;
  {
    const auto info = solver.info();
    seen.lower      = info.lower;
    seen.upper      = info.upper;
    const auto s0   = solver.temperature_stats();
    seen.t_min      = s0.min;
    seen.t_max      = s0.max;
  }
  auto row = [&] {
    const auto& a = solver.account();
    const auto  s = solver.temperature_stats();
    seen.t_min    = std::min(seen.t_min, s.min);
    seen.t_max    = std::max(seen.t_max, s.max);
    seen.t_last   = solver.time();
    if (record)
      *record = seen;
    if (root)
      csv << fmt::format("{:.9g},{:.12g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},"
                         "{:.9g},{:.9g},{:.9g}\n",
                         solver.time(), a.stored_energy, a.stored_change, a.heat_in.dirichlet,
                         a.heat_in.flux, a.heat_in.convection, a.heat_in.radiation,
                         a.heat_in.source, a.heat_in.deposited, a.imbalance, s.min, s.mean, s.max);
    if (root) {
      csv.flush();
      PULVIS_CHECK(csv.good(), "{}: writing a row failed (disk full?)",
                   (out_dir / "series.csv").string());
    }
  };
  Progress progress(t_end);
  row();
  double next_output = 0;
  while (solver.time() < t_end * (1 - 1e-12)) {
    if (solver.time() >= next_output * (1 - 1e-12)) {
      solver.output_results(out_dir);
      next_output += interval;
    }
    solver.advance(std::min(settings.time_step, t_end - solver.time()));
    row();
    if (root)
      progress.update(solver.time(), solver.step_number());
    // Every rank stops at the same step (the solves are collective).
    int local = stop && stop() ? 1 : 0, any = 0;
    MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    if (any) {
      solver.output_results(out_dir);
      if (root)
        progress.finish(solver.time(), solver.step_number());
      return false;
    }
  }
  solver.output_results(out_dir);
  if (root)
    progress.finish(solver.time(), solver.step_number());
  return true;
}

SubstrateInfo substrate_info(const SubstrateSettings& settings) {
  require_mpi();
  const HeatSolver<3> solver(settings, MPI_COMM_WORLD);
  return solver.info();
}

std::string substrate_check_report(const SubstrateSettings& settings) {
  require_mpi();
  const HeatSolver<3> solver(settings, MPI_COMM_WORLD);
  const SubstrateInfo in = solver.info();
  std::string         out;
  out += fmt::format("substrate: {} cells, {} dofs (Q{}), {} MPI rank(s)\n", in.n_cells, in.n_dofs,
                     settings.degree, in.n_ranks);
  out += fmt::format("substrate: top-surface mesh size {:.4g} m, thickness {:.4g} m\n",
                     in.top_mesh_size, in.thickness);
  out += fmt::format("substrate: diffusion time L^2/alpha {:.4g} s\n", in.diffusion_time);
  out += fmt::format("substrate: time scheme {}", settings.theta == 1.0   ? "backward Euler"
                                                  : settings.theta == 0.5 ? "Crank-Nicolson"
                                                                          : "theta");
  if (settings.time_step > 0)
    out += fmt::format(", step {:.4g} s ({:.3g} diffusion times)", settings.time_step,
                       settings.time_step / in.diffusion_time);
  out += "\n";
  if (settings.part) {
    const PartGrowth& g = *settings.part;
    out += fmt::format("substrate: part grown above the plate's top (z = {:.4g} m): {} layers of "
                       "{:.4g} m of {} over [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] m\n",
                       in.plate_top, g.layers, g.layer_height, g.material, g.x0, g.x1, g.y0, g.y1);
  }
  for (const auto& m : settings.materials)
    out += fmt::format("substrate: material {}: k {:.4g} W/(m K), rho c {:.4g} J/(m^3 K), "
                       "alpha {:.4g} m^2/s, effusivity {:.4g}\n",
                       m.name, m.conductivity, m.volumetric_heat_capacity(), m.diffusivity(),
                       m.effusivity());
  for (const auto& bc : settings.boundaries) {
    std::string parts;
    for (const auto& f : bc.faces)
      parts += (parts.empty() ? "" : " ") + f;
    for (unsigned id : bc.ids)
      parts += fmt::format("{}id {}", parts.empty() ? "" : " ", id);
    std::string what;
    if (bc.dirichlet)
      what = bc.temperature.values.size() == 1
                 ? fmt::format("T = {:.6g} K", bc.temperature.values[0])
                 : fmt::format("T scheduled ({} points, {:.6g} .. {:.6g} K)",
                               bc.temperature.values.size(), bc.temperature.values.front(),
                               bc.temperature.values.back());
    else {
      if (bc.coupled)
        what += "coupled (point deposits)";
      if (bc.flux != 0)
        what += fmt::format("{}flux {:.4g} W/m^2", what.empty() ? "" : ", ", bc.flux);
      if (bc.convection_h > 0)
        what += fmt::format("{}convection h {:.4g}, T_gas {:.6g} K", what.empty() ? "" : ", ",
                            bc.convection_h, bc.gas_temperature);
      if (bc.emissivity > 0)
        what += fmt::format("{}radiation eps {:.3g}, T_bg {:.6g} K", what.empty() ? "" : ", ",
                            bc.emissivity, bc.background_temperature);
      if (what.empty())
        what = "insulated";
    }
    out += fmt::format("substrate: boundary {}: {}\n", parts, what);
  }
  return out;
}

} // namespace pulvis::fem
