// The part grown above the plate, layer by layer (HeatSolver::grow_part, heat_solver.hpp,
// "A growing part"; SubstrateSettings::part). The model followed is adamantine's (the deal.II
// additive-manufacturing code of ORNL, github.com/adamantine-sim/adamantine), which deposits
// material by switching cells from FE_Nothing to FE_Q.
//
// The mesh: the plate's box extended upward over its whole extent by the part's layers, its
// lateral lines through the footprint's edges (so that the footprint is a union of cells), one
// cell (2^r after r global refinements) per layer. A layer is activated by
// - moving the vertices of its top to the requested z_top (the fused layer shrinks: its top lies
//   below the nominal one) and those above by the same shift. The map z -> z' is continuous and
//   affine on every coarse cell, applied to every vertex of every cell on every level, on every
//   rank alike (each rank's triangulation holds its ghost and artificial cells too): the ranks
//   keep one geometry, and p4est's partition, which knows no coordinates, is unchanged;
// - switching its cells over the footprint to FE_Q (set_active_fe_indices) and distributing the
//   dofs again;
// - carrying the field over by mesh object: a dof keeps its value if its vertex, line, face or
//   cell carried one before (the top of the solid below), and gets the layer's temperature
//   otherwise. The key of an object is the sum of its vertices, taken in sorted order, over
//   their number, which every cell and rank computes as the same doubles: an exact match.
// The new cells' ∫ρcT, the heat that came with the layer, is booked as EnergyTerms::activated,
// so the account stays balanced across growths.

#include "fem/heat_solver.hpp"
#include "fem/heat_solver_points.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pulvis::fem {

using namespace dealii;

namespace internal::HeatSolverGrowth {

using Key = std::array<double, 4>; ///< an object's centre (zeros past dim) and its dimension

/// Step sizes over [lo, hi] whose lines include a and b (lo <= a < b <= hi): `n` cells shared
/// out over [lo, a], [a, b], [b, hi] in proportion to their lengths, at least one to each
/// non-empty interval (largest remainders first), uniform within each.
std::vector<double> steps_through(double lo, double hi, double a, double b, unsigned n) {
  const double                total     = hi - lo;
  const std::array<double, 3> lengths   = {a - lo, b - a, hi - b};
  std::array<unsigned, 3>     counts    = {0, 0, 0};
  std::array<double, 3>       remainder = {0, 0, 0};
  constexpr double            kEmpty    = 1e-12; // of the extent
  for (unsigned i = 0; i < 3; ++i) {
    if (lengths[i] <= kEmpty * total)
      continue;
    const double share = n * lengths[i] / total;
    counts[i]          = std::max(1u, unsigned(std::floor(share)));
    remainder[i]       = share - counts[i];
  }
  while (counts[0] + counts[1] + counts[2] < n) {
    unsigned best = 1;
    for (unsigned i = 0; i < 3; ++i)
      if (counts[i] > 0 && remainder[i] > remainder[best])
        best = i;
    ++counts[best];
    remainder[best] -= 1;
  }
  std::vector<double> steps;
  for (unsigned i = 0; i < 3; ++i)
    steps.insert(steps.end(), counts[i], counts[i] ? lengths[i] / counts[i] : 0.0);
  return steps;
}

using internal::inside;
using internal::to_point;

/// The concatenation over all ranks of `local`, on every rank.
std::vector<double> gather_to_all(const std::vector<double>& local, MPI_Comm comm) {
  const int        size = int(Utilities::MPI::n_mpi_processes(comm));
  const int        mine = int(local.size());
  std::vector<int> counts(size), offsets(size, 0);
  MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
  std::vector<double> all(std::size_t(offsets.back() + counts.back()));
  MPI_Allgatherv(local.data(), mine, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                 MPI_DOUBLE, comm);
  return all;
}

} // namespace internal::HeatSolverGrowth

namespace growth = internal::HeatSolverGrowth;

template <int dim> void HeatSolver<dim>::check_part_settings() const {
  const PartGrowth&   g = *settings_.part;
  const MeshSettings& m = settings_.mesh;
  PULVIS_INPUT_CHECK(dim == 3 && m.source == MeshSource::boxes,
                     "substrate: part: a grown part needs the box mesh (mesh source boxes) in 3D");
  PULVIS_INPUT_CHECK(g.layers >= 1, "substrate: part: layers = 0: at least one layer");
  PULVIS_INPUT_CHECK(g.layer_height > 0 && std::isfinite(g.layer_height),
                     "substrate: part: layer_height = {} m must be positive", g.layer_height);
  PULVIS_INPUT_CHECK(g.x0 < g.x1 && g.y0 < g.y1,
                     "substrate: part: footprint [{}, {}] x [{}, {}] m is empty", g.x0, g.x1, g.y0,
                     g.y1);
  PULVIS_INPUT_CHECK(g.x0 >= m.lower.x && g.x1 <= m.upper.x && g.y0 >= m.lower.y &&
                         g.y1 <= m.upper.y,
                     "substrate: part: footprint [{}, {}] x [{}, {}] m is not inside the plate's "
                     "[{}, {}] x [{}, {}] m",
                     g.x0, g.x1, g.y0, g.y1, m.lower.x, m.upper.x, m.lower.y, m.upper.y);
  (void)settings_.material_index(g.material); // InputError naming the known ones
  PULVIS_INPUT_CHECK(m.top_refinement_levels == 0,
                     "substrate: part: top_refinement_levels = {} with a grown part: it would "
                     "refine the inactive extension (or make hanging nodes between active and "
                     "inactive cells); use global_refinements",
                     m.top_refinement_levels);
  PULVIS_INPUT_CHECK(!dirichlet_.count(2 * dim - 1),
                     "substrate: part: the top (z_max) holds a Dirichlet condition; with a grown "
                     "part the top's condition moves with the part's top and must be natural");
  PULVIS_INPUT_CHECK(!dirichlet_.count(kGrowthBoundaryId) && !natural_.count(kGrowthBoundaryId),
                     "substrate: part: boundary id {} is the extension's (the part's sides, "
                     "insulated) and takes no condition",
                     kGrowthBoundaryId);
}

template <int dim> void HeatSolver<dim>::make_part_grid() {
  const MeshSettings&              m = settings_.mesh;
  const PartGrowth&                g = *settings_.part;
  std::vector<std::vector<double>> steps(dim);
  steps[0] = growth::steps_through(m.lower.x, m.upper.x, g.x0, g.x1, m.cells[0]);
  steps[1] = growth::steps_through(m.lower.y, m.upper.y, g.y0, g.y1, m.cells[1]);
  steps[dim - 1].assign(m.cells[dim - 1], (m.upper.z - m.lower.z) / m.cells[dim - 1]);
  steps[dim - 1].insert(steps[dim - 1].end(), g.layers, g.layer_height);
  const Point<dim> lower = growth::to_point<dim>(m.lower);
  Point<dim>       upper = lower;
  for (unsigned d = 0; d < dim; ++d)
    upper[d] += std::accumulate(steps[d].begin(), steps[d].end(), 0.0);
  GridGenerator::subdivided_hyper_rectangle(triangulation_, steps, lower, upper, true);

  const double   plate_top = m.upper.z;
  const unsigned base      = settings_.material_index(m.material);
  const unsigned part      = settings_.material_index(g.material);
  for (const auto& cell : triangulation_.cell_iterators_on_level(0)) {
    unsigned id = base;
    for (const auto& b : m.blocks)
      if (growth::inside<dim>(cell->center(), b.lower, b.upper))
        id = settings_.material_index(b.material);
    if (cell->center()[dim - 1] > plate_top)
      id = part; // the extension: the part's material (active over the footprint only)
    cell->set_material_id(static_cast<types::material_id>(id));
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->center()[dim - 1] > plate_top)
        cell->face(f)->set_boundary_id(static_cast<types::boundary_id>(kGrowthBoundaryId));
  }
}

template <int dim> void HeatSolver<dim>::find_layer_levels() {
  const PartGrowth& g   = *settings_.part;
  const double      top = settings_.mesh.upper.z, tol = 1e-6 * g.layer_height;
  layer_levels_.assign(g.layers + 1, std::numeric_limits<double>::quiet_NaN());
  const auto& used = triangulation_.get_used_vertices();
  const auto& all  = triangulation_.get_vertices();
  for (std::size_t v = 0; v < all.size(); ++v) {
    if (!used[v])
      continue;
    const double z = all[v][dim - 1];
    const double j = std::round((z - top) / g.layer_height);
    if (j >= 0 && j <= g.layers && std::abs(z - (top + j * g.layer_height)) <= tol)
      layer_levels_[std::size_t(j)] = z;
  }
  for (const double z : layer_levels_)
    PULVIS_CHECK(std::isfinite(z), "substrate: part: a layer's level is missing in the mesh");
}

template <int dim> void HeatSolver<dim>::set_active_fe_indices() {
  if (dof_handler_.get_fe_collection().size() == 0)
    dof_handler_.distribute_dofs(fe_collection_); // the collection first, then the indices
  const PartGrowth& g   = *settings_.part;
  const double      top = part_top();
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    const Point<dim> c         = cell->center();
    const bool       footprint = c[0] > g.x0 && c[0] < g.x1 && c[1] > g.y0 && c[1] < g.y1;
    const bool       active = c[dim - 1] < layer_levels_.front() || (footprint && c[dim - 1] < top);
    cell->set_active_fe_index(active ? 0 : 1); // ghosts follow in distribute_dofs
  }
}

template <int dim> double HeatSolver<dim>::part_top() const {
  if (settings_.part)
    return layer_levels_[grown_tops_.size()];
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& v : triangulation_.get_vertices())
    top = std::max(top, v[dim - 1]);
  return top;
}

template <int dim> void HeatSolver<dim>::move_layer_top(const unsigned k, const double z_top) {
  const double below = layer_levels_[k], old_top = layer_levels_[k + 1];
  const double tol   = 1e-6 * settings_.part->layer_height;
  const double scale = (z_top - below) / (old_top - below), shift = z_top - old_top;
  const auto   moved_z = [&](const double z) {
    if (z <= below + tol)
      return z; // the active body and the plate
    if (std::abs(z - old_top) <= tol)
      return z_top;
    if (z < old_top)
      return below + (z - below) * scale; // inside layer k (refined meshes)
    return z + shift;
  };
  std::vector<bool> moved(triangulation_.n_vertices(), false);
  for (const auto& cell : triangulation_.cell_iterators())
    for (const auto v : cell->vertex_indices()) {
      const auto index = cell->vertex_index(v);
      if (moved[index])
        continue;
      cell->vertex(v)[dim - 1] = moved_z(cell->vertex(v)[dim - 1]);
      moved[index]             = true;
    }
  triangulation_.signals.mesh_movement();
  layer_levels_[k + 1] = z_top;
  for (std::size_t j = k + 2; j < layer_levels_.size(); ++j)
    layer_levels_[j] += shift; // as their vertices: z + shift
}

template <int dim>
std::vector<std::array<double, 4>> HeatSolver<dim>::owned_dof_object_keys() const {
  const unsigned                       n = fe_.n_dofs_per_cell();
  std::vector<types::global_dof_index> dofs(n);
  std::vector<growth::Key>             keys(locally_owned_dofs_.n_elements());
  std::vector<bool>                    seen(keys.size(), false);
  std::vector<Point<dim>>              corners;
  const auto                           less = [](const Point<dim>& a, const Point<dim>& b) {
    for (unsigned d = 0; d < dim; ++d)
      if (a[d] != b[d])
        return a[d] < b[d];
    return false;
  };
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (cell->is_artificial() || !has_dofs(cell))
      continue;
    cell->get_dof_indices(dofs);
    for (unsigned i = 0; i < n; ++i) {
      if (!locally_owned_dofs_.is_element(dofs[i]))
        continue;
      const auto k = locally_owned_dofs_.index_within_set(dofs[i]);
      if (seen[k])
        continue;
      // The mesh object of local dof i (Q1 and Q2: one dof per object).
      corners.clear();
      unsigned object = dim;
      if (i < fe_.get_first_line_index()) {
        object = 0;
        corners.push_back(cell->vertex(i / fe_.n_dofs_per_vertex()));
      } else if (i < fe_.get_first_quad_index()) {
        object          = 1;
        const auto line = cell->line((i - fe_.get_first_line_index()) / fe_.n_dofs_per_line());
        corners         = {line->vertex(0), line->vertex(1)};
      } else if (dim == 3 && i < fe_.n_dofs_per_cell() - fe_.n_dofs_per_hex()) {
        object          = 2;
        const auto face = cell->face((i - fe_.get_first_quad_index()) / fe_.n_dofs_per_quad());
        for (const auto v : face->vertex_indices())
          corners.push_back(face->vertex(v));
      } else {
        for (const auto v : cell->vertex_indices())
          corners.push_back(cell->vertex(v));
      }
      std::sort(corners.begin(), corners.end(), less);
      Point<dim> sum;
      for (const auto& p : corners)
        sum += p;
      growth::Key key{0, 0, 0, double(object)};
      for (unsigned d = 0; d < dim; ++d)
        key[d] = sum[d] / double(corners.size());
      keys[k] = key;
      seen[k] = true;
    }
  }
  return keys;
}

template <int dim> double HeatSolver<dim>::grow_part(const double z_top, const double temperature) {
  PULVIS_CHECK(settings_.part, "substrate: grow_part() without a part (SubstrateSettings::part)");
  const PartGrowth& g     = *settings_.part;
  const unsigned    k     = part_layers_grown();
  const double      below = part_top();
  if (k >= g.layers)
    throw RunError(fmt::format("substrate: grow_part: all {} layers of the part are grown (its top "
                               "at z = {} m)",
                               g.layers, below));
  const double lo = below + 0.05 * g.layer_height, hi = below + 3 * g.layer_height;
  PULVIS_INPUT_CHECK(z_top >= lo && z_top <= hi,
                     "substrate: grow_part: layer {}'s top z = {} m is outside [{}, {}] m (the "
                     "previous top {} m plus 0.05 to 3 layer heights of {} m)",
                     k, z_top, lo, hi, below, g.layer_height);
  PULVIS_INPUT_CHECK(std::isfinite(temperature) && temperature > 0,
                     "substrate: grow_part: temperature {} K must be positive", temperature);
  PULVIS_CHECK(Utilities::MPI::max(z_top, mpi_communicator_) ==
                       Utilities::MPI::min(z_top, mpi_communicator_) &&
                   Utilities::MPI::max(temperature, mpi_communicator_) ==
                       Utilities::MPI::min(temperature, mpi_communicator_),
               "substrate: grow_part: the ranks passed different arguments");
  PULVIS_CHECK(deposited_joules_ == 0 && deposits_raw_.linfty_norm() == 0,
               "substrate: grow_part at t = {} s: {} J of deposits are pending (grow between "
               "steps, after advance())",
               time_, deposited_joules_);

  // The field by object key, on every rank: a dof at the new layer's bottom may change owner.
  const auto          old_keys = owned_dof_object_keys();
  std::vector<double> local;
  local.reserve(5 * old_keys.size());
  std::size_t at = 0;
  for (const auto i : locally_owned_dofs_) {
    local.insert(local.end(), old_keys[at].begin(), old_keys[at].end());
    local.push_back(solution_(i));
    ++at;
  }
  const auto                 all = growth::gather_to_all(local, mpi_communicator_);
  std::vector<const double*> rows;
  for (std::size_t r = 0; r < all.size(); r += 5)
    rows.push_back(all.data() + r);
  const auto by_key = [](const double* a, const double* b) {
    return std::lexicographical_compare(a, a + 4, b, b + 4);
  };
  std::sort(rows.begin(), rows.end(), by_key);

  move_layer_top(k, z_top);
  grown_tops_.push_back(z_top);
  setup_system(); // the new layer's cells become Q_p; dofs, constraints, matrix, vectors

  const auto                 new_keys = owned_dof_object_keys();
  PETScWrappers::MPI::Vector owned(locally_owned_dofs_, mpi_communicator_);
  at = 0;
  for (const auto i : locally_owned_dofs_) {
    const double* key   = new_keys[at++].data();
    const auto    found = std::lower_bound(rows.begin(), rows.end(), key, by_key);
    owned(i) = found != rows.end() && std::equal(key, key + 4, *found) ? (*found)[4] : temperature;
  }
  owned.compress(VectorOperation::insert);
  hanging_constraints_.distribute(owned);
  solution_      = owned;
  cache_         = std::make_unique<GridTools::Cache<dim>>(triangulation_, mapping_);
  locate_margin_ = -1;

  // The new cells' heat: the stored energy rose by exactly this (the old cells are unchanged).
  const double activated = stored_energy_above(below);
  account_.heat_in.activated += activated;
  account_.stored_change += activated;
  account_.stored_energy = stored_energy();
  account_.imbalance     = account_.stored_change - account_.heat_in.total();
  for (std::size_t s = 0; s < probe_sets_.size(); ++s)
    probe_sets_[s] = locate(probe_points_[s]);
  saved_.valid = false;
  if (log_level() >= LogLevel::debug && Utilities::MPI::this_mpi_process(mpi_communicator_) == 0)
    log_line(fmt::format("substrate: part layer {} grown to z = {} m at {} K: {} J, {} dofs", k,
                         z_top, temperature, activated, dof_handler_.n_dofs()));
  return activated;
}

#define PULVIS_GROWTH_INSTANTIATE(D)                                                               \
  template void                               HeatSolver<D>::check_part_settings() const;          \
  template void                               HeatSolver<D>::make_part_grid();                     \
  template void                               HeatSolver<D>::find_layer_levels();                  \
  template void                               HeatSolver<D>::set_active_fe_indices();              \
  template double                             HeatSolver<D>::part_top() const;                     \
  template void                               HeatSolver<D>::move_layer_top(unsigned, double);     \
  template std::vector<std::array<double, 4>> HeatSolver<D>::owned_dof_object_keys() const;        \
  template double                             HeatSolver<D>::grow_part(double, double);
PULVIS_GROWTH_INSTANTIATE(2)
PULVIS_GROWTH_INSTANTIATE(3)
#undef PULVIS_GROWTH_INSTANTIATE

} // namespace pulvis::fem
