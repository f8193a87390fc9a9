// Checkpoint and restart of the substrate heat solver (HeatSolver::write_checkpoint and
// read_checkpoint, heat_solver.hpp): the state that the following steps depend on, written so
// that a restart on the same number of ranks continues bit for bit, and so that the field can be
// read on any number of ranks.
//
// What a step depends on, and so what is stored (under the caller's prefix):
// - discretisation/: dim, degree, n_cells, n_dofs, θ of the settings, mass lumping. Not state:
//   the fingerprint a reader compares with its own (InputError naming both values).
// - field/: Tⁿ and the linearisation point T* of the Jacobian in use, one entry per dof, keyed by
//   the dof's support point and the dimension of the mesh object it lives on (a Q2 dof on a
//   coarse edge or face and the hanging vertex dof at the same point are different dofs), sorted
//   by key. The key is computed on the cell with the smallest CellId among those holding the dof,
//   whose vertices are the same doubles on every partition, so the file is the same whatever the
//   partition and a reader finds each of its dofs by an exact match (none: another mesh).
// - time/: t, the step number (which also numbers the output files), the last Δt, θ now, the
//   Newton iterations of the last step.
// - jacobian/: the Δt and θ that J was assembled for (−1: none yet). solve_time_step() reuses J
//   and its preconditioner while Δt and θ equal these, and, with radiation, while no dof of the
//   iterate has moved by 2 % from T*; J itself is a function of T*, Δt and θ. The reader
//   assembles J again from exactly these (rebuild_jacobian): the same matrix, the same
//   preconditioner, the same reuse decisions, hence the same CG iterates.
// - account/: every field of the energy account, cumulative and of the last step (a checkpoint
//   written before EnergyTerms::activated existed reads as 0 there).
// - growth/ (with a part only): the part's settings, the fingerprint a reader compares, and the
//   top of every layer grown so far. The reader grows the same layers (at any temperature: the
//   field is read afterwards) before it reads the field, which therefore has the writer's dofs;
//   the vertices are moved by the same operations, so the geometry is the same doubles.
// - solver/: the preconditioner's name, the last Fourier number and the counters (setups, CG
//   solves and iterations), carried on so that summaries continue.
// - output/: the (time, file) records of substrate.pvd so far; frames a killed run wrote after
//   the checkpoint are dropped from the series at the next output and their files overwritten.
// Not stored: the deposits of an open window (write_checkpoint refuses them: checkpoints are
// taken between exchange windows), the save_state() slot (inside a window only; a restart
// invalidates it), probe sets (mesh data the caller registers again), source and Dirichlet
// functions (the caller's, functions of time).

#include "fem/heat_solver.hpp"

#include "base/archive.hpp"
#include "base/error.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <utility>

namespace pulvis::fem {

using namespace dealii;

namespace internal::HeatSolverCheckpoint {

constexpr std::int64_t kVersion = 1;

using Key = std::array<double, 4>; ///< support point (zeros past dim), object dimension

/// The named fields of an energy account, for writing and reading them by the same names.
std::vector<std::pair<std::string, double*>> account_fields(EnergyAccount& a) {
  std::vector<std::pair<std::string, double*>> out = {{"stored_energy", &a.stored_energy},
                                                      {"stored_change", &a.stored_change},
                                                      {"imbalance", &a.imbalance},
                                                      {"step_stored_change", &a.step_stored_change},
                                                      {"step_imbalance", &a.step_imbalance}};
  for (auto [name, terms] : {std::pair{"heat_in", &a.heat_in}, {"step_heat_in", &a.step_heat_in}})
    for (auto [route, value] : {std::pair{"dirichlet", &terms->dirichlet},
                                {"flux", &terms->flux},
                                {"convection", &terms->convection},
                                {"radiation", &terms->radiation},
                                {"source", &terms->source},
                                {"deposited", &terms->deposited},
                                {"activated", &terms->activated}})
      out.emplace_back(fmt::format("{}/{}", name, route), value);
  return out;
}

/// Throws InputError unless the checkpoint's `name` equals this solver's `ours`.
template <class T>
void require_same(const ArchiveReader& in, const std::string& name, const T& stored, const T& ours,
                  const char* what) {
  if (stored != ours)
    throw InputError(fmt::format("{}: '{}' is {} in the checkpoint but {} in this substrate "
                                 "({}): the checkpoint was written for another substrate",
                                 in.path().string(), name, stored, ours, what));
}

/// The concatenation over the ranks of `local` on rank 0 (empty elsewhere). Plain MPI_Gatherv:
/// Utilities::MPI::gather would serialise and compress the doubles.
std::vector<double> gather_to_root(const std::vector<double>& local, MPI_Comm comm) {
  const int        rank = int(Utilities::MPI::this_mpi_process(comm));
  const int        size = int(Utilities::MPI::n_mpi_processes(comm));
  const int        mine = int(local.size());
  std::vector<int> counts(rank == 0 ? size : 0), offsets(counts.size(), 0);
  MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = int(total);
    total += std::size_t(counts[r]);
  }
  std::vector<double> all(total);
  MPI_Gatherv(local.data(), mine, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
              0, comm);
  return all;
}

} // namespace internal::HeatSolverCheckpoint

namespace ckpt = internal::HeatSolverCheckpoint;

template <int dim> std::vector<std::array<double, 4>> HeatSolver<dim>::owned_dof_keys() const {
  const Quadrature<dim> at_support(fe_.get_unit_support_points());
  FEValues<dim>         fe_values(mapping_, fe_, at_support, update_quadrature_points);
  const unsigned        n = fe_.n_dofs_per_cell();
  std::vector<types::global_dof_index> dofs(n);
  std::vector<ckpt::Key>               keys(locally_owned_dofs_.n_elements());
  std::vector<CellId>                  from(keys.size());
  std::vector<bool>                    seen(keys.size(), false);
  // Every cell that holds a locally owned dof is locally owned or a ghost.
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (cell->is_artificial() || !has_dofs(cell))
      continue;
    cell->get_dof_indices(dofs);
    const CellId id       = cell->id();
    bool         computed = false;
    for (unsigned i = 0; i < n; ++i) {
      if (!locally_owned_dofs_.is_element(dofs[i]))
        continue;
      const auto k = locally_owned_dofs_.index_within_set(dofs[i]);
      if (seen[k] && !(id < from[k]))
        continue;
      if (!computed) {
        fe_values.reinit(cell);
        computed = true;
      }
      const Point<dim>& x = fe_values.quadrature_point(i);
      ckpt::Key         key{0, 0, 0, 0};
      for (unsigned d = 0; d < dim; ++d)
        key[d] = x[d];
      key[3]  = i < fe_.get_first_line_index()   ? 0
                : i < fe_.get_first_quad_index() ? 1
                : i < fe_.get_first_hex_index()  ? 2
                                                 : 3;
      keys[k] = key;
      from[k] = id;
      seen[k] = true;
    }
  }
  return keys;
}

template <int dim>
void HeatSolver<dim>::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  const unsigned rank = Utilities::MPI::this_mpi_process(mpi_communicator_);
  PULVIS_CHECK(Utilities::MPI::max(out.active() && rank != 0 ? 1 : 0, mpi_communicator_) == 0,
               "substrate checkpoint: the writer must be the one of rank 0 of the substrate's "
               "communicator");
  PULVIS_CHECK(deposited_joules_ == 0 && deposits_raw_.linfty_norm() == 0,
               "substrate checkpoint at t = {} s: {} J of deposits are pending (a checkpoint is "
               "taken between exchange windows, after advance())",
               time_, deposited_joules_);
  const std::string p = prefix + "/";

  // The field and the linearisation point, six doubles per dof (key, T, T*), to rank 0.
  const auto          keys = owned_dof_keys();
  std::vector<double> local;
  local.reserve(6 * keys.size());
  std::size_t k = 0;
  for (const auto i : locally_owned_dofs_) {
    local.insert(local.end(), keys[k].begin(), keys[k].end());
    local.push_back(solution_(i));
    local.push_back(linearisation_(i));
    ++k;
  }
  const auto                 all = ckpt::gather_to_root(local, mpi_communicator_);
  std::vector<const double*> rows;
  for (std::size_t at = 0; at < all.size(); at += 6)
    rows.push_back(all.data() + at);
  std::sort(rows.begin(), rows.end(), [](const double* a, const double* b) {
    return std::lexicographical_compare(a, a + 4, b, b + 4);
  });
  std::vector<Vec3>         points;
  std::vector<std::uint8_t> objects;
  std::vector<double>       temperature, linearisation;
  for (const double* row : rows) {
    points.push_back({row[0], row[1], row[2]});
    objects.push_back(static_cast<std::uint8_t>(row[3]));
    temperature.push_back(row[4]);
    linearisation.push_back(row[5]);
  }

  out.put_int(p + "version", ckpt::kVersion);
  out.put_int(p + "discretisation/dim", dim);
  out.put_int(p + "discretisation/degree", fe_.degree);
  out.put_int(p + "discretisation/n_cells", std::int64_t(n_cells()));
  out.put_int(p + "discretisation/n_dofs", std::int64_t(n_dofs()));
  out.put(p + "discretisation/theta", settings_.theta);
  out.put_int(p + "discretisation/lumped_mass", settings_.lumped_mass ? 1 : 0);
  out.put(p + "field/points", std::span<const Vec3>(points));
  out.put(p + "field/objects", std::span<const std::uint8_t>(objects));
  out.put(p + "field/temperature", std::span<const double>(temperature));
  out.put(p + "field/linearisation", std::span<const double>(linearisation));
  out.put(p + "time/time", time_);
  out.put_int(p + "time/step_number", timestep_number_);
  out.put(p + "time/step", time_step_);
  out.put(p + "time/theta", theta_);
  out.put_int(p + "time/newton_iterations", newton_iterations_);
  out.put(p + "jacobian/dt", matrix_dt_);
  out.put(p + "jacobian/theta", matrix_theta_);
  EnergyAccount account = account_;
  for (const auto& [name, value] : ckpt::account_fields(account))
    out.put(p + "account/" + name, *value);
  out.put(p + "solver/preconditioner", stats_.preconditioner);
  out.put(p + "solver/max_fourier", stats_.max_fourier);
  out.put_int(p + "solver/setups", std::int64_t(stats_.setups));
  out.put_int(p + "solver/linear_solves", std::int64_t(stats_.linear_solves));
  out.put_int(p + "solver/cg_iterations", std::int64_t(stats_.cg_iterations));
  std::vector<double>      times;
  std::vector<std::string> files;
  for (const auto& [t, file] : pvd_records_) {
    times.push_back(t);
    files.push_back(file);
  }
  out.put(p + "output/times", std::span<const double>(times));
  out.put(p + "output/files", files);
  if (settings_.part) {
    const PartGrowth& g = *settings_.part;
    out.put(p + "growth/footprint", std::span<const double>(std::vector{g.x0, g.x1, g.y0, g.y1}));
    out.put_int(p + "growth/layers", g.layers);
    out.put(p + "growth/layer_height", g.layer_height);
    out.put(p + "growth/material", g.material);
    out.put(p + "growth/tops", std::span<const double>(grown_tops_));
  }
}

template <int dim>
void HeatSolver<dim>::read_checkpoint(const ArchiveReader& in, const std::string& prefix) {
  const std::string p = prefix + "/";
  // Everything is read and checked before anything changes. Every rank reads the whole file:
  // the substrate is small (thousands of dofs), and each rank picks its own dofs by their keys.
  // The checks below see the same data on every rank, so they throw on all ranks together.
  ckpt::require_same(in, p + "version", in.integer(p + "version"), ckpt::kVersion,
                     "checkpoint format version");
  ckpt::require_same(in, p + "discretisation/dim", in.integer(p + "discretisation/dim"),
                     std::int64_t(dim), "dimension");
  ckpt::require_same(in, p + "discretisation/degree", in.integer(p + "discretisation/degree"),
                     std::int64_t(fe_.degree), "element degree");
  ckpt::require_same(in, p + "discretisation/n_cells", in.integer(p + "discretisation/n_cells"),
                     std::int64_t(n_cells()), "number of cells: another mesh");
  ckpt::require_same(in, p + "discretisation/theta", in.scalar(p + "discretisation/theta"),
                     settings_.theta, "theta of the time scheme");
  ckpt::require_same(in, p + "discretisation/lumped_mass",
                     in.integer(p + "discretisation/lumped_mass"),
                     std::int64_t(settings_.lumped_mass ? 1 : 0), "lumped heat capacity");
  // The part's layers (the only change before the field is read: the dofs must be the writer's).
  grow_as_in(in, p);
  ckpt::require_same(in, p + "discretisation/n_dofs", in.integer(p + "discretisation/n_dofs"),
                     std::int64_t(n_dofs()), "number of dofs: another mesh");

  const std::size_t n           = n_dofs();
  const auto        points      = in.vec3s(p + "field/points");
  const auto        objects     = in.uint8s(p + "field/objects");
  const auto        temperature = in.doubles(p + "field/temperature", n);
  const auto        lin_values  = in.doubles(p + "field/linearisation", n);
  in.require(points.size() == n && objects.size() == n,
             fmt::format("'{}field/points' and '{}field/objects' have {} and {} entries, not {}", p,
                         p, points.size(), objects.size(), n));
  std::vector<ckpt::Key> stored(n);
  for (std::size_t j = 0; j < n; ++j) {
    stored[j] = {points[j].x, points[j].y, points[j].z, double(objects[j])};
    in.require(j == 0 || stored[j - 1] < stored[j],
               fmt::format("'{}field/points' is not sorted by point (entry {})", p, j));
  }

  // This rank's dofs by exact match of their keys.
  const auto          keys = owned_dof_keys();
  std::vector<double> owned_t(keys.size()), owned_lin(keys.size());
  std::size_t         missing = 0, first_missing = 0;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const auto at = std::lower_bound(stored.begin(), stored.end(), keys[k]);
    if (at == stored.end() || *at != keys[k]) {
      if (missing++ == 0)
        first_missing = k;
      continue;
    }
    owned_t[k]   = temperature[std::size_t(at - stored.begin())];
    owned_lin[k] = lin_values[std::size_t(at - stored.begin())];
  }
  const auto total_missing = Utilities::MPI::sum(missing, mpi_communicator_);
  if (total_missing > 0) {
    // The first unmatched dof of the lowest rank that has one, for the message on all ranks.
    const unsigned n_ranks = Utilities::MPI::n_mpi_processes(mpi_communicator_);
    const unsigned rank    = Utilities::MPI::this_mpi_process(mpi_communicator_);
    const unsigned root    = Utilities::MPI::min(missing > 0 ? rank : n_ranks, mpi_communicator_);
    ckpt::Key      example = missing > 0 ? keys[first_missing] : ckpt::Key{};
    MPI_Bcast(example.data(), 4, MPI_DOUBLE, int(root), mpi_communicator_);
    throw InputError(fmt::format("{}: '{}field/points': {} of this substrate's {} dofs have no "
                                 "support point in the checkpoint, e.g. ({}, {}, {}): written "
                                 "for another mesh",
                                 in.path().string(), p, total_missing, n, example[0], example[1],
                                 example[2]));
  }

  const double  time         = in.scalar(p + "time/time");
  const auto    step_number  = in.integer(p + "time/step_number");
  const double  time_step    = in.scalar(p + "time/step");
  const double  theta        = in.scalar(p + "time/theta");
  const auto    newton       = in.integer(p + "time/newton_iterations");
  const double  matrix_dt    = in.scalar(p + "jacobian/dt");
  const double  matrix_theta = in.scalar(p + "jacobian/theta");
  EnergyAccount account;
  for (const auto& [name, value] : ckpt::account_fields(account))
    *value = name.ends_with("/activated") && !in.has(p + "account/" + name)
                 ? 0.0
                 : in.scalar(p + "account/" + name);
  SolverStats stats;
  stats.preconditioner           = in.text(p + "solver/preconditioner");
  stats.max_fourier              = in.scalar(p + "solver/max_fourier");
  const std::int64_t counters[3] = {in.integer(p + "solver/setups"),
                                    in.integer(p + "solver/linear_solves"),
                                    in.integer(p + "solver/cg_iterations")};
  in.require(counters[0] >= 0 && counters[1] >= 0 && counters[2] >= 0,
             fmt::format("'{}solver' holds negative counters", p));
  stats.setups        = static_cast<unsigned long>(counters[0]);
  stats.linear_solves = static_cast<unsigned long>(counters[1]);
  stats.cg_iterations = static_cast<unsigned long>(counters[2]);
  const auto times    = in.doubles(p + "output/times");
  const auto files    = in.texts(p + "output/files");
  in.require(times.size() == files.size(),
             fmt::format("'{}output/times' and '{}output/files' have {} and {} entries", p, p,
                         times.size(), files.size()));
  in.require(step_number >= 0 && newton >= 0 && theta >= 0.5 && theta <= 1 &&
                 (matrix_dt < 0 || (matrix_theta >= 0.5 && matrix_theta <= 1)),
             fmt::format("'{}time' or '{}jacobian' hold values out of range", p, p));

  // The state.
  PETScWrappers::MPI::Vector owned(locally_owned_dofs_, mpi_communicator_);
  std::size_t                k = 0;
  for (const auto i : locally_owned_dofs_) {
    owned(i)          = owned_t[k];
    linearisation_(i) = owned_lin[k];
    ++k;
  }
  owned.compress(VectorOperation::insert);
  linearisation_.compress(VectorOperation::insert);
  solution_          = owned; // and its ghosts
  time_              = time;
  timestep_number_   = unsigned(step_number);
  time_step_         = time_step;
  theta_             = theta;
  newton_iterations_ = unsigned(newton);
  matrix_dt_         = matrix_dt;
  matrix_theta_      = matrix_theta;
  account_           = account;
  stats_             = stats;
  pvd_records_.clear();
  for (std::size_t j = 0; j < times.size(); ++j)
    pvd_records_.emplace_back(times[j], files[j]);
  deposits_raw_       = 0;
  deposits_condensed_ = 0;
  deposited_joules_   = 0;
  saved_.valid        = false;
  preconditioner_.reset();
  if (matrix_dt_ > 0)
    rebuild_jacobian();
}

template <int dim> void HeatSolver<dim>::grow_as_in(const ArchiveReader& in, const std::string& p) {
  const bool stored = in.has(p + "growth/tops");
  if (!stored && !settings_.part)
    return;
  if (stored != bool(settings_.part))
    throw InputError(fmt::format("{}: the checkpoint was written for a substrate {} a grown part, "
                                 "this one has {}",
                                 in.path().string(), stored ? "with" : "without",
                                 settings_.part ? "one" : "none"));
  const PartGrowth& g          = *settings_.part;
  const auto        footprint  = in.doubles(p + "growth/footprint", 4);
  const auto        tops       = in.doubles(p + "growth/tops");
  const char*       what       = "the grown part: another part";
  const auto        ours_print = fmt::format("[{}, {}, {}, {}]", g.x0, g.x1, g.y0, g.y1);
  ckpt::require_same(
      in, p + "growth/footprint",
      fmt::format("[{}, {}, {}, {}]", footprint[0], footprint[1], footprint[2], footprint[3]),
      ours_print, what);
  ckpt::require_same(in, p + "growth/layers", in.integer(p + "growth/layers"),
                     std::int64_t(g.layers), what);
  ckpt::require_same(in, p + "growth/layer_height", in.scalar(p + "growth/layer_height"),
                     g.layer_height, what);
  ckpt::require_same(in, p + "growth/material", in.text(p + "growth/material"), g.material, what);
  in.require(
      tops.size() <= g.layers,
      fmt::format("'{}growth/tops' holds {} layers, the part has {}", p, tops.size(), g.layers));
  // This substrate's layers must be the first of the checkpoint's (a fresh one has none).
  const bool prefix = grown_tops_.size() <= tops.size() &&
                      std::equal(grown_tops_.begin(), grown_tops_.end(), tops.begin());
  if (!prefix)
    throw InputError(fmt::format("{}: '{}growth/tops': this substrate has grown {} layers that are "
                                 "not the checkpoint's first (it holds {})",
                                 in.path().string(), p, grown_tops_.size(), tops.size()));
  deposits_raw_       = 0; // dropped anyway; grow_part refuses pending ones
  deposits_condensed_ = 0;
  deposited_joules_   = 0;
  for (std::size_t j = grown_tops_.size(); j < tops.size(); ++j)
    (void)grow_part(tops[j], settings_.initial_temperature);
}

template void HeatSolver<2>::grow_as_in(const ArchiveReader&, const std::string&);
template void HeatSolver<3>::grow_as_in(const ArchiveReader&, const std::string&);
template std::vector<std::array<double, 4>> HeatSolver<2>::owned_dof_keys() const;
template std::vector<std::array<double, 4>> HeatSolver<3>::owned_dof_keys() const;
template void HeatSolver<2>::write_checkpoint(ArchiveWriter&, const std::string&) const;
template void HeatSolver<3>::write_checkpoint(ArchiveWriter&, const std::string&) const;
template void HeatSolver<2>::read_checkpoint(const ArchiveReader&, const std::string&);
template void HeatSolver<3>::read_checkpoint(const ArchiveReader&, const std::string&);

} // namespace pulvis::fem
