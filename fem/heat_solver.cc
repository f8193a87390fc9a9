// The substrate heat solver (model and discretisation: heat_solver.hpp). One translation unit
// with the explicit instantiations for dim = 2 and 3, since deal.II headers compile slowly.

#include "fem/heat_solver.hpp"
#include "fem/heat_solver_points.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace pulvis::fem {

using namespace dealii;

namespace internal::HeatSolverImplementation {

/// T_D(t) of a scheduled Dirichlet part (constant in space).
template <int dim> class ScheduledValue : public Function<dim> {
public:
  explicit ScheduledValue(Schedule s) : Function<dim>(1), schedule_(std::move(s)) {}
  double value(const Point<dim>&, const unsigned int) const override {
    return schedule_.at(this->get_time());
  }

private:
  Schedule schedule_;
};

/// The heat flux density −k∇T [W/m²], k of the cell's material.
template <int dim> class HeatFlux : public DataPostprocessorVector<dim> {
public:
  explicit HeatFlux(std::vector<double> k)
      : DataPostprocessorVector<dim>("heat_flux", update_gradients), k_(std::move(k)) {}
  void evaluate_scalar_field(const DataPostprocessorInputs::Scalar<dim>& inputs,
                             std::vector<Vector<double>>&                computed) const override {
    const auto   cell = inputs.template get_cell<dim>();
    const double k    = k_[cell->material_id()];
    for (std::size_t q = 0; q < computed.size(); ++q)
      for (unsigned d = 0; d < dim; ++d)
        computed[q](d) = -k * inputs.solution_gradients[q][d];
  }

private:
  std::vector<double> k_;
};

/// Boundary id of a named face of a colourised box (GridGenerator numbering).
template <int dim> unsigned face_id(const std::string& name) {
  if (name == "bottom")
    return 2 * dim - 2;
  if (name == "top")
    return 2 * dim - 1;
  static const char* kNames[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  for (unsigned i = 0; i < 2 * dim; ++i)
    if (name == kNames[i])
      return i;
  throw InputError(fmt::format("substrate: face '{}' does not exist in {}D", name, dim));
}

using internal::inside;
using internal::to_point;

double radiation_flux(const BoundaryCondition& bc, double t) {
  const double tb = bc.background_temperature;
  return bc.emissivity * kStefanBoltzmann * (tb * tb * tb * tb - t * t * t * t);
}

/// A ghosted vector's locally relevant entries, read once per pass over the cells and gathered
/// per cell. FEValues::get_function_values on a PETSc vector copies the cell's values through a
/// newly allocated deal.II vector on every call: that was about 40 % of a substrate step.
class RelevantValues {
public:
  RelevantValues(const PETScWrappers::MPI::Vector& v, const IndexSet& relevant)
      : relevant_(relevant), values_(relevant.n_elements()) {
    std::vector<types::global_dof_index> indices;
    relevant.fill_index_vector(indices);
    v.extract_subvector_to(indices.begin(), indices.end(), values_.begin());
  }
  /// out[i] = v(dofs[i]).
  void gather(const std::vector<types::global_dof_index>& dofs, std::vector<double>& out) const {
    for (std::size_t i = 0; i < dofs.size(); ++i)
      out[i] = values_[relevant_.index_within_set(dofs[i])];
  }

private:
  const IndexSet&     relevant_;
  std::vector<double> values_;
};

/// Σ_i u_i φ_i(x_q) at the quadrature points of `fe` (cell or face), u the cell's dof values.
template <int dim>
void values_at(const FEValuesBase<dim>& fe, const std::vector<double>& u,
               std::vector<double>& out) {
  for (unsigned q = 0; q < fe.n_quadrature_points; ++q) {
    double sum = 0;
    for (unsigned i = 0; i < u.size(); ++i)
      sum += u[i] * fe.shape_value(i, q);
    out[q] = sum;
  }
}

/// Σ_i u_i ∇φ_i(x_q) at the quadrature points of `fe`.
template <int dim>
void gradients_at(const FEValuesBase<dim>& fe, const std::vector<double>& u,
                  std::vector<Tensor<1, dim>>& out) {
  for (unsigned q = 0; q < fe.n_quadrature_points; ++q) {
    Tensor<1, dim> sum;
    for (unsigned i = 0; i < u.size(); ++i)
      sum += u[i] * fe.shape_grad(i, q);
    out[q] = sum;
  }
}

/// The fields of one cell that the assembly and the energy account both need: T and ∇T at the
/// quadrature points for the new and the old level (`cell_dofs` its dof indices, read from
/// `all_new` and `all_old`), and the source at both levels (left as it is without a source).
template <int dim> struct CellFields {
  std::vector<double>         u_new, u_old; ///< the cell's dof values
  std::vector<double>         t_new, t_old, source_new, source_old;
  std::vector<Tensor<1, dim>> grad_new, grad_old;
  CellFields(unsigned n_dofs, unsigned n_q)
      : u_new(n_dofs), u_old(n_dofs), t_new(n_q), t_old(n_q), source_new(n_q, 0.0),
        source_old(n_q, 0.0), grad_new(n_q), grad_old(n_q) {}
  void evaluate(const FEValues<dim>& fe, const std::vector<types::global_dof_index>& cell_dofs,
                const RelevantValues& all_new, const RelevantValues& all_old, Function<dim>* source,
                double time, double dt) {
    all_new.gather(cell_dofs, u_new);
    all_old.gather(cell_dofs, u_old);
    values_at(fe, u_new, t_new);
    values_at(fe, u_old, t_old);
    gradients_at(fe, u_new, grad_new);
    gradients_at(fe, u_old, grad_old);
    if (source) {
      source->set_time(time + dt);
      source->value_list(fe.get_quadrature_points(), source_new);
      source->set_time(time);
      source->value_list(fe.get_quadrature_points(), source_old);
    }
  }
};

/// Calls visit(bc) for every face of `cell` with a natural condition `bc` (face_id(cell, f): the
/// boundary id whose condition holds there, if any), after reinitialising `face_values` on it
/// and evaluating the cell's dof values `u_new` and `u_old` at its quadrature points into t_new
/// and t_old: the one loop over the face terms that the assembly and the energy account share.
template <int dim, class Cell, class FaceId, class Visit>
void for_each_natural_face(const Cell& cell, const std::map<unsigned, BoundaryCondition>& natural,
                           const FaceId& face_id, FEFaceValues<dim>& face_values,
                           const std::vector<double>& u_new, const std::vector<double>& u_old,
                           std::vector<double>& t_new, std::vector<double>& t_old, Visit&& visit) {
  for (const auto f : cell->face_indices()) {
    const std::optional<unsigned> id = face_id(cell, f);
    if (!id)
      continue;
    const auto it = natural.find(*id);
    if (it == natural.end())
      continue;
    face_values.reinit(cell, f);
    values_at(face_values, u_new, t_new);
    values_at(face_values, u_old, t_old);
    visit(it->second);
  }
}

} // namespace internal::HeatSolverImplementation

namespace impl = internal::HeatSolverImplementation;

// ------------------------------------------------------------------------------------------------
// Construction: mesh, dofs, initial field.

template <int dim>
HeatSolver<dim>::HeatSolver(const SubstrateSettings& settings, MPI_Comm comm)
    : settings_(settings), mpi_communicator_(comm), triangulation_(comm), fe_(settings.degree),
      fe_collection_(fe_), dof_handler_(triangulation_), theta_(settings.theta) {
  PULVIS_INPUT_CHECK(!settings_.materials.empty(), "substrate: no material given");
  PULVIS_INPUT_CHECK(settings_.degree == 1 || settings_.degree == 2,
                     "substrate: degree = {}: 1 (Q1) or 2 (Q2)", settings_.degree);
  PULVIS_INPUT_CHECK(theta_ >= 0.5 && theta_ <= 1.0, "substrate: theta = {}: in [0.5, 1]", theta_);
  for (const auto& m : settings_.materials) {
    conductivity_.push_back(m.conductivity);
    heat_capacity_.push_back(m.volumetric_heat_capacity());
  }
  for (const auto& bc : settings_.boundaries) {
    std::vector<unsigned> ids = bc.ids;
    for (const auto& f : bc.faces)
      ids.push_back(impl::face_id<dim>(f));
    for (unsigned id : ids) {
      PULVIS_INPUT_CHECK(!dirichlet_.count(id) && !natural_.count(id),
                         "substrate: boundary id {} is given two conditions", id);
      if (bc.dirichlet)
        dirichlet_[id] = std::make_shared<impl::ScheduledValue<dim>>(bc.temperature);
      else if (bc.flux != 0 || bc.convection_h > 0 || bc.emissivity > 0 || bc.coupled)
        natural_[id] = bc;
      has_radiation_ = has_radiation_ || (!bc.dirichlet && bc.emissivity > 0);
    }
  }
  if (settings_.part) {
    check_part_settings();
    fe_collection_.push_back(FE_Nothing<dim>()); // not dominating: see the header
  }
  make_grid();
  setup_system();
  interpolate_material_initial_temperature();
}

template <int dim> HeatSolver<dim>::~HeatSolver() {
  // The preconditioner refers to the matrix; release it first.
  preconditioner_.reset();
  dof_handler_.clear();
}

template <int dim> void HeatSolver<dim>::make_grid() {
  const MeshSettings& m = settings_.mesh;
  if (settings_.part) {
    make_part_grid();
  } else if (m.source == MeshSource::boxes) {
    std::vector<unsigned> reps(dim);
    for (unsigned d = 0; d < dim; ++d)
      reps[d] = m.cells[d];
    GridGenerator::subdivided_hyper_rectangle(triangulation_, reps, impl::to_point<dim>(m.lower),
                                              impl::to_point<dim>(m.upper), true);
    const unsigned base = settings_.material_index(m.material);
    for (const auto& cell : triangulation_.cell_iterators_on_level(0)) {
      unsigned id = base;
      for (const auto& b : m.blocks)
        if (impl::inside<dim>(cell->center(), b.lower, b.upper))
          id = settings_.material_index(b.material);
      cell->set_material_id(static_cast<types::material_id>(id));
    }
  } else {
    GridIn<dim> grid_in;
    grid_in.attach_triangulation(triangulation_);
    std::ifstream file(m.gmsh_file);
    PULVIS_INPUT_CHECK(file.good(), "substrate: cannot read the Gmsh file {}",
                       m.gmsh_file.string());
    try {
      grid_in.read_msh(file);
    } catch (const ExceptionBase& e) { // deal.II's text carries a stack trace: keep the reason
      std::ostringstream why;
      e.print_info(why);
      std::string reason = why.str();
      reason.erase(reason.find_last_not_of(" \n") + 1);
      throw InputError(fmt::format("substrate: {} is not a Gmsh mesh deal.II can read: {}",
                                   m.gmsh_file.string(),
                                   reason.empty() ? e.get_exc_name() : reason));
    }
    double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
    for (const auto& v : triangulation_.get_vertices()) {
      z_lo = std::min(z_lo, v[dim - 1]);
      z_hi = std::max(z_hi, v[dim - 1]);
    }
    refuse_oversized_substrate(
        estimated_cells(m, triangulation_.n_active_cells(), z_hi - z_lo), settings_.degree,
        fmt::format("substrate: {} ({} cells, global_refinements {})", m.gmsh_file.string(),
                    triangulation_.n_active_cells(), m.global_refinements));
    for (const auto& cell : triangulation_.cell_iterators_on_level(0)) {
      const auto it = m.gmsh_materials.find(static_cast<int>(cell->material_id()));
      PULVIS_INPUT_CHECK(it != m.gmsh_materials.end(),
                         "substrate: {} has cells with physical tag {}, which names no material",
                         m.gmsh_file.string(), static_cast<int>(cell->material_id()));
      cell->set_material_id(static_cast<types::material_id>(settings_.material_index(it->second)));
    }
  }
  if (m.global_refinements > 0)
    triangulation_.refine_global(m.global_refinements);

  // Refinement towards the top: the top is the largest last coordinate of any vertex.
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& v : triangulation_.get_vertices())
    top = std::max(top, v[dim - 1]);
  for (unsigned level = 1; level <= m.top_refinement_levels; ++level) {
    const double depth = m.top_refinement_depth * std::pow(0.5, static_cast<double>(level - 1));
    for (const auto& cell : triangulation_.active_cell_iterators())
      if (cell->is_locally_owned() && top - cell->center()[dim - 1] < depth)
        cell->set_refine_flag();
    triangulation_.execute_coarsening_and_refinement();
  }
  if (settings_.part)
    find_layer_levels();
  cache_         = std::make_unique<GridTools::Cache<dim>>(triangulation_, mapping_);
  locate_margin_ = -1;
}

template <int dim> void HeatSolver<dim>::setup_system() {
  if (settings_.part)
    set_active_fe_indices();
  dof_handler_.distribute_dofs(fe_collection_); // {fe_} alone: as distribute_dofs(fe_)
  locally_owned_dofs_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, locally_relevant_dofs_);

  hanging_constraints_.clear();
  hanging_constraints_.reinit(locally_relevant_dofs_);
  DoFTools::make_hanging_node_constraints(dof_handler_, hanging_constraints_);
  hanging_constraints_.close();

  homogeneous_constraints_.clear();
  homogeneous_constraints_.reinit(locally_relevant_dofs_);
  DoFTools::make_hanging_node_constraints(dof_handler_, homogeneous_constraints_);
  for (const auto& [id, g] : dirichlet_)
    VectorTools::interpolate_boundary_values(
        mapping_, dof_handler_, static_cast<types::boundary_id>(id), Functions::ZeroFunction<dim>(),
        homogeneous_constraints_);
  homogeneous_constraints_.close();

  DynamicSparsityPattern dsp(locally_relevant_dofs_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, homogeneous_constraints_, false);
  SparsityTools::distribute_sparsity_pattern(dsp, locally_owned_dofs_, mpi_communicator_,
                                             locally_relevant_dofs_);
  system_matrix_.reinit(locally_owned_dofs_, locally_owned_dofs_, dsp, mpi_communicator_);

  solution_.reinit(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  old_solution_.reinit(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  iterate_.reinit(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  system_rhs_.reinit(locally_owned_dofs_, mpi_communicator_);
  deposits_raw_.reinit(locally_owned_dofs_, mpi_communicator_);
  deposits_condensed_.reinit(locally_owned_dofs_, mpi_communicator_);
  linearisation_.reinit(locally_owned_dofs_, mpi_communicator_);
  preconditioner_.reset();
  matrix_dt_ = matrix_theta_ = -1;
}

template <int dim> void HeatSolver<dim>::interpolate_material_initial_temperature() {
  // A dof on an interface between materials of different initial temperature gets the mean
  // over the cells that share it.
  PETScWrappers::MPI::Vector           sum(locally_owned_dofs_, mpi_communicator_);
  PETScWrappers::MPI::Vector           count(locally_owned_dofs_, mpi_communicator_);
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  std::vector<double>                  values(fe_.n_dofs_per_cell());
  const std::vector<double>            ones(fe_.n_dofs_per_cell(), 1.0);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() || !has_dofs(cell))
      continue;
    const Material& mat = settings_.materials[cell->material_id()];
    const double    t0  = std::isnan(mat.initial_temperature) ? settings_.initial_temperature
                                                              : mat.initial_temperature;
    cell->get_dof_indices(dofs);
    std::fill(values.begin(), values.end(), t0);
    sum.add(dofs, values);
    count.add(dofs, ones);
  }
  sum.compress(VectorOperation::add);
  count.compress(VectorOperation::add);
  PETScWrappers::MPI::Vector owned(locally_owned_dofs_, mpi_communicator_);
  for (const auto i : locally_owned_dofs_)
    owned(i) = count(i) > 0 ? sum(i) / count(i) : 0.0;
  owned.compress(VectorOperation::insert);
  hanging_constraints_.distribute(owned);
  solution_              = owned;
  account_               = EnergyAccount{};
  account_.stored_energy = stored_energy();
}

template <int dim> void HeatSolver<dim>::set_initial_temperature(const Function<dim>& initial) {
  PETScWrappers::MPI::Vector owned(locally_owned_dofs_, mpi_communicator_);
  VectorTools::interpolate(mapping_, dof_handler_, initial, owned);
  hanging_constraints_.distribute(owned);
  solution_              = owned;
  account_               = EnergyAccount{};
  account_.stored_energy = stored_energy();
}

template <int dim> void HeatSolver<dim>::set_source(std::shared_ptr<Function<dim>> source) {
  source_ = std::move(source);
}

template <int dim>
void HeatSolver<dim>::set_dirichlet_function(unsigned                       boundary_id,
                                             std::shared_ptr<Function<dim>> g) {
  const bool is_new = !dirichlet_.count(boundary_id);
  natural_.erase(boundary_id);
  dirichlet_[boundary_id] = std::move(g);
  if (is_new) {
    // The constrained set changes: rebuild the constraints, the pattern and the vectors.
    PETScWrappers::MPI::Vector owned(locally_owned_dofs_, mpi_communicator_);
    owned = solution_;
    setup_system();
    solution_ = owned;
  }
}

template <int dim> void HeatSolver<dim>::set_theta(double theta) {
  PULVIS_CHECK(theta >= 0.5 && theta <= 1.0, "theta = {}: in [0.5, 1]", theta);
  theta_ = theta;
}

template <int dim> void HeatSolver<dim>::make_constraints(double t) {
  constraints_.clear();
  constraints_.reinit(locally_relevant_dofs_);
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  for (const auto& [id, g] : dirichlet_) {
    g->set_time(t);
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_,
                                             static_cast<types::boundary_id>(id), *g, constraints_);
  }
  constraints_.close();
}

// ------------------------------------------------------------------------------------------------
// Assembly of the Newton system J δ = −R(T*), see the header for R.

template <int dim> void HeatSolver<dim>::assemble_system(bool assemble_matrix) {
  if (assemble_matrix)
    system_matrix_ = 0;
  system_rhs_ = 0;

  const QGauss<dim>        quadrature(fe_.degree + 1);
  const QGauss<dim - 1>    face_quadrature(fe_.degree + 1);
  FEValues<dim>            fe_values(mapping_, fe_, quadrature,
                                     update_values | update_gradients | update_JxW_values |
                                         update_quadrature_points);
  FEFaceValues<dim>        fe_face_values(mapping_, fe_, face_quadrature,
                                          update_values | update_JxW_values);
  const bool               lumped = settings_.lumped_mass;
  const QGaussLobatto<dim> mass_quadrature(fe_.degree + 1);
  FEValues<dim> fe_mass_values(mapping_, fe_, mass_quadrature, update_values | update_JxW_values);

  const unsigned      n_dofs = fe_.n_dofs_per_cell();
  const unsigned      n_q    = quadrature.size();
  const unsigned      n_qf   = face_quadrature.size();
  std::vector<double> tm_new(mass_quadrature.size()), tm_old(mass_quadrature.size());
  FullMatrix<double>  cell_matrix(n_dofs, n_dofs);
  Vector<double>      cell_rhs(n_dofs);
  std::vector<types::global_dof_index> dofs(n_dofs);
  std::vector<double>                  tf_new(n_qf), tf_old(n_qf);

  const double               dt = time_step_, theta = theta_;
  const impl::RelevantValues all_new(iterate_, locally_relevant_dofs_);
  const impl::RelevantValues all_old(old_solution_, locally_relevant_dofs_);
  impl::CellFields<dim>      f(n_dofs, n_q);
  const auto& [u_new, u_old, t_new, t_old, source_new, source_old, grad_new, grad_old] = f;
  const auto face_id = [this](const ActiveCell& c, unsigned n) { return natural_face_id(c, n); };
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() || !has_dofs(cell))
      continue;
    fe_values.reinit(cell);
    cell_matrix        = 0;
    cell_rhs           = 0;
    const double rho_c = heat_capacity_[cell->material_id()];
    const double k     = conductivity_[cell->material_id()];
    cell->get_dof_indices(dofs);
    f.evaluate(fe_values, dofs, all_new, all_old, source_.get(), time_, dt);
    const double mass = lumped ? 0.0 : 1.0; // consistent mass in the Gauss loop
    for (unsigned q = 0; q < n_q; ++q) {
      const double         jxw    = fe_values.JxW(q);
      const Tensor<1, dim> grad_t = theta * grad_new[q] + (1 - theta) * grad_old[q];
      const double         src    = theta * source_new[q] + (1 - theta) * source_old[q];
      for (unsigned i = 0; i < n_dofs; ++i) {
        const double phi_i = fe_values.shape_value(i, q);
        cell_rhs(i) -= (mass * rho_c * (t_new[q] - t_old[q]) * phi_i +
                        dt * k * (grad_t * fe_values.shape_grad(i, q)) - dt * src * phi_i) *
                       jxw;
        if (assemble_matrix)
          for (unsigned j = 0; j < n_dofs; ++j)
            cell_matrix(i, j) +=
                (mass * rho_c * phi_i * fe_values.shape_value(j, q) +
                 theta * dt * k * (fe_values.shape_grad(i, q) * fe_values.shape_grad(j, q))) *
                jxw;
      }
    }
    if (lumped) {
      // Gauss–Lobatto points are the support points: the mass matrix becomes diagonal with the
      // row sums of the consistent one (exact ∫φ_i for Q1 and Q2).
      fe_mass_values.reinit(cell);
      impl::values_at(fe_mass_values, u_new, tm_new);
      impl::values_at(fe_mass_values, u_old, tm_old);
      for (unsigned q = 0; q < mass_quadrature.size(); ++q)
        for (unsigned i = 0; i < n_dofs; ++i) {
          const double phi_i = fe_mass_values.shape_value(i, q) * fe_mass_values.JxW(q);
          cell_rhs(i) -= rho_c * (tm_new[q] - tm_old[q]) * phi_i;
          if (assemble_matrix)
            for (unsigned j = 0; j < n_dofs; ++j)
              cell_matrix(i, j) += rho_c * phi_i * fe_mass_values.shape_value(j, q);
        }
    }
    impl::for_each_natural_face<dim>(
        cell, natural_, face_id, fe_face_values, u_new, u_old, tf_new, tf_old,
        [&](const BoundaryCondition& bc) {
          for (unsigned q = 0; q < n_qf; ++q) {
            const double jxw     = fe_face_values.JxW(q);
            const double t_theta = theta * tf_new[q] + (1 - theta) * tf_old[q];
            const double flux    = bc.flux + bc.convection_h * (bc.gas_temperature - t_theta) +
                                theta * impl::radiation_flux(bc, tf_new[q]) +
                                (1 - theta) * impl::radiation_flux(bc, tf_old[q]);
            // d(flux)/dT_new: −θ h − θ 4 ε σ T*³.
            const double dflux = theta * (bc.convection_h + 4 * bc.emissivity * kStefanBoltzmann *
                                                                tf_new[q] * tf_new[q] * tf_new[q]);
            for (unsigned i = 0; i < n_dofs; ++i) {
              const double phi_i = fe_face_values.shape_value(i, q);
              cell_rhs(i) += dt * flux * phi_i * jxw;
              if (assemble_matrix)
                for (unsigned j = 0; j < n_dofs; ++j)
                  cell_matrix(i, j) += dt * dflux * phi_i * fe_face_values.shape_value(j, q) * jxw;
            }
          }
        });
    if (assemble_matrix)
      homogeneous_constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dofs,
                                                          system_matrix_, system_rhs_);
    else
      homogeneous_constraints_.distribute_local_to_global(cell_rhs, dofs, system_rhs_);
  }
  if (assemble_matrix)
    system_matrix_.compress(VectorOperation::add);
  system_rhs_.compress(VectorOperation::add);
  system_rhs_ += deposits_condensed_;
}

// ------------------------------------------------------------------------------------------------
// Time stepping.

template <int dim> unsigned HeatSolver<dim>::solve_time_step() {
  PETScWrappers::MPI::Vector current(locally_owned_dofs_, mpi_communicator_);
  PETScWrappers::MPI::Vector delta(locally_owned_dofs_, mpi_communicator_);
  current = solution_;
  constraints_.distribute(current); // Dirichlet values at tⁿ⁺¹, hanging nodes
  iterate_ = current;

  double first_norm = 0;
  for (unsigned it = 1; it <= settings_.max_newton_iterations; ++it) {
    // J (and its AMG setup, the costly part) is kept while Δt and θ are unchanged and, with
    // radiation, while the linearisation temperature has moved by less than 2 % anywhere: the
    // Newton loop then runs as a chord iteration on the exact residual (same converged answer).
    // After three such iterations J is refreshed every iteration.
    bool need_matrix =
        !preconditioner_ || time_step_ != matrix_dt_ || theta_ != matrix_theta_ || it > 3;
    if (has_radiation_ && !need_matrix) {
      double drift = 0;
      for (const auto i : locally_owned_dofs_)
        drift = std::max(drift, std::abs(current(i) - linearisation_(i)) /
                                    std::max(std::abs(linearisation_(i)), 1e-300));
      need_matrix = Utilities::MPI::max(drift, mpi_communicator_) > 0.02;
    }
    assemble_system(need_matrix);
    if (need_matrix) {
      linearisation_ = current;
      make_preconditioner();
      matrix_dt_    = time_step_;
      matrix_theta_ = theta_;
    }
    // The CG tolerance is relative to the first residual of the step, so that the later Newton
    // corrections cost few iterations and a residual already below it ends the loop.
    const double rhs_norm = system_rhs_.l2_norm();
    if (it == 1)
      first_norm = rhs_norm;
    delta = 0;
    if (rhs_norm > settings_.solver_tolerance * first_norm) {
      SolverControl control(std::max<unsigned>(1000, static_cast<unsigned>(dof_handler_.n_dofs())),
                            settings_.solver_tolerance * first_norm);
      try {
        PETScWrappers::SolverCG cg(control, mpi_communicator_);
        cg.solve(system_matrix_, delta, system_rhs_, *preconditioner_);
        ++stats_.linear_solves;
        stats_.cg_iterations += control.last_step();
        if (log_level() >= LogLevel::debug &&
            Utilities::MPI::this_mpi_process(mpi_communicator_) == 0)
          log_line(fmt::format("substrate: step {} Newton {}: CG {} iterations{}",
                               timestep_number_ + 1, it, control.last_step(),
                               need_matrix ? " (new J)" : ""));
      } catch (const std::exception& e) {
        throw RunError(fmt::format("substrate: CG did not converge at t = {} s (step {}): {}",
                                   time_ + time_step_, timestep_number_ + 1, e.what()));
      }
    }
    homogeneous_constraints_.distribute(delta);
    current += delta;
    iterate_ = current;
    if (!has_radiation_)
      return it;
    const double change = delta.linfty_norm();
    if (change <= settings_.newton_tolerance * current.linfty_norm())
      return it;
  }
  throw RunError(fmt::format("substrate: the Newton iteration for radiation did not converge in {} "
                             "iterations at t = {} s (step {})",
                             settings_.max_newton_iterations, time_ + time_step_,
                             timestep_number_ + 1));
}

template <int dim> void HeatSolver<dim>::rebuild_jacobian() {
  // J is a function of the linearisation point (4εσT*³ on radiating faces, read from the ghosted
  // iterate_ as solve_time_step() read it), of Δt and θ, and of the settings: assembled again
  // from the same numbers in the same order it is the same matrix, and the preconditioner's
  // setup (Jacobi, BoomerAMG) is deterministic for a given matrix. The right-hand side assembled
  // alongside is discarded (the next step assembles its own); the counters stay as they were.
  const double      dt = time_step_, theta = theta_;
  const SolverStats stats = stats_;
  time_step_              = matrix_dt_;
  theta_                  = matrix_theta_;
  iterate_                = linearisation_;
  old_solution_           = solution_;
  assemble_system(true);
  make_preconditioner();
  time_step_ = dt;
  theta_     = theta;
  stats_     = stats;
}

template <int dim> double HeatSolver<dim>::max_fourier_number() const {
  double fo = 0;
  for (const auto& cell : dof_handler_.active_cell_iterators())
    if (cell->is_locally_owned() && has_dofs(cell)) {
      const double h = cell->minimum_vertex_distance();
      fo             = std::max(fo, theta_ * time_step_ * conductivity_[cell->material_id()] /
                                        (heat_capacity_[cell->material_id()] * h * h));
    }
  return Utilities::MPI::max(fo, mpi_communicator_);
}

template <int dim> void HeatSolver<dim>::make_preconditioner() {
  using Choice       = SubstrateSettings::Preconditioner;
  stats_.max_fourier = max_fourier_number();
  const bool jacobi  = settings_.preconditioner == Choice::jacobi ||
                      (settings_.preconditioner == Choice::automatic &&
                       stats_.max_fourier <= SubstrateSettings::kJacobiFourierLimit);
  const std::string name = jacobi ? "jacobi" : "amg";
  if (name != stats_.preconditioner && log_level() >= LogLevel::info &&
      Utilities::MPI::this_mpi_process(mpi_communicator_) == 0)
    log_line(fmt::format("substrate: CG preconditioner {} (largest cell Fourier number {:.3g})",
                         jacobi ? "Jacobi" : "BoomerAMG", stats_.max_fourier));
  stats_.preconditioner = name;
  ++stats_.setups;
  preconditioner_.reset();
  if (jacobi) {
    preconditioner_ = std::make_unique<PETScWrappers::PreconditionJacobi>(system_matrix_);
  } else {
    PETScWrappers::PreconditionBoomerAMG::AdditionalData data;
    data.symmetric_operator = true;
    preconditioner_ = std::make_unique<PETScWrappers::PreconditionBoomerAMG>(system_matrix_, data);
  }
}

template <int dim> void HeatSolver<dim>::advance(double dt) {
  PULVIS_CHECK(dt > 0 && std::isfinite(dt), "substrate: time step {} s must be positive", dt);
  time_step_ = dt;
  make_constraints(time_ + dt);
  old_solution_      = solution_;
  newton_iterations_ = solve_time_step();
  solution_          = iterate_;
  compute_step_account();
  time_ += dt;
  ++timestep_number_;
  deposits_raw_       = 0;
  deposits_condensed_ = 0;
  deposited_joules_   = 0;
}

template <int dim> void HeatSolver<dim>::save_state() {
  if (!saved_.valid)
    saved_.solution.reinit(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  saved_.solution = solution_;
  saved_.time     = time_;
  saved_.step     = timestep_number_;
  saved_.account  = account_;
  saved_.valid    = true;
}

template <int dim> void HeatSolver<dim>::restore_state() {
  PULVIS_CHECK(saved_.valid, "substrate: restore_state() without save_state()");
  solution_           = saved_.solution;
  time_               = saved_.time;
  timestep_number_    = saved_.step;
  account_            = saved_.account;
  deposits_raw_       = 0;
  deposits_condensed_ = 0;
  deposited_joules_   = 0;
}

template <int dim>
void HeatSolver<dim>::run(double t_end, const std::filesystem::path& out_dir,
                          double output_interval) {
  PULVIS_CHECK(settings_.time_step > 0, "substrate: run() needs time.step > 0");
  double next_output = time_;
  while (time_ < t_end * (1 - 1e-12)) {
    if (!out_dir.empty() && time_ >= next_output * (1 - 1e-12)) {
      output_results(out_dir);
      next_output += output_interval;
    }
    advance(std::min(settings_.time_step, t_end - time_));
  }
  if (!out_dir.empty())
    output_results(out_dir);
}

// ------------------------------------------------------------------------------------------------
// Energy account of the last step (time_ still tⁿ, solution_ = Tⁿ⁺¹).

template <int dim> void HeatSolver<dim>::compute_step_account() {
  const QGauss<dim>                    quadrature(fe_.degree + 1);
  const QGauss<dim - 1>                face_quadrature(fe_.degree + 1);
  FEValues<dim>                        fe_values(mapping_, fe_, quadrature,
                                                 update_values | update_gradients | update_JxW_values |
                                                     update_quadrature_points);
  FEFaceValues<dim>                    fe_face_values(mapping_, fe_, face_quadrature,
                                                      update_values | update_JxW_values);
  const unsigned                       n_dofs = fe_.n_dofs_per_cell();
  const unsigned                       n_q    = quadrature.size();
  const unsigned                       n_qf   = face_quadrature.size();
  std::vector<types::global_dof_index> dofs(n_dofs);
  std::vector<double>                  cell_r(n_dofs);
  std::vector<double>                  tf_new(n_qf), tf_old(n_qf);
  PETScWrappers::MPI::Vector           residual(locally_owned_dofs_, mpi_communicator_);
  const bool                           lumped = settings_.lumped_mass;
  const QGaussLobatto<dim>             mass_quadrature(fe_.degree + 1);
  FEValues<dim> fe_mass_values(mapping_, fe_, mass_quadrature, update_values | update_JxW_values);
  std::vector<double> tm_new(mass_quadrature.size()), tm_old(mass_quadrature.size());

  const double dt = time_step_, theta = theta_;
  // [stored change, flux, convection, radiation, source]
  double                     sums[5] = {0, 0, 0, 0, 0};
  const impl::RelevantValues all_new(solution_, locally_relevant_dofs_);
  const impl::RelevantValues all_old(old_solution_, locally_relevant_dofs_);
  impl::CellFields<dim>      f(n_dofs, n_q);
  const auto& [u_new, u_old, t_new, t_old, source_new, source_old, grad_new, grad_old] = f;
  const auto face_id = [this](const ActiveCell& c, unsigned n) { return natural_face_id(c, n); };
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() || !has_dofs(cell))
      continue;
    fe_values.reinit(cell);
    std::fill(cell_r.begin(), cell_r.end(), 0.0);
    const double rho_c = heat_capacity_[cell->material_id()];
    const double k     = conductivity_[cell->material_id()];
    cell->get_dof_indices(dofs);
    f.evaluate(fe_values, dofs, all_new, all_old, source_.get(), time_, dt);
    for (unsigned q = 0; q < n_q; ++q) {
      const double         jxw    = fe_values.JxW(q);
      const Tensor<1, dim> grad_t = theta * grad_new[q] + (1 - theta) * grad_old[q];
      const double         src    = theta * source_new[q] + (1 - theta) * source_old[q];
      sums[0] += rho_c * (t_new[q] - t_old[q]) * jxw;
      sums[4] += dt * src * jxw;
      for (unsigned i = 0; i < n_dofs; ++i)
        cell_r[i] +=
            ((lumped ? 0.0 : 1.0) * rho_c * (t_new[q] - t_old[q]) * fe_values.shape_value(i, q) +
             dt * k * (grad_t * fe_values.shape_grad(i, q)) -
             dt * src * fe_values.shape_value(i, q)) *
            jxw;
    }
    if (lumped) {
      fe_mass_values.reinit(cell);
      impl::values_at(fe_mass_values, u_new, tm_new);
      impl::values_at(fe_mass_values, u_old, tm_old);
      for (unsigned q = 0; q < mass_quadrature.size(); ++q)
        for (unsigned i = 0; i < n_dofs; ++i)
          cell_r[i] += rho_c * (tm_new[q] - tm_old[q]) * fe_mass_values.shape_value(i, q) *
                       fe_mass_values.JxW(q);
    }
    impl::for_each_natural_face<dim>(
        cell, natural_, face_id, fe_face_values, u_new, u_old, tf_new, tf_old,
        [&](const BoundaryCondition& bc) {
          for (unsigned q = 0; q < n_qf; ++q) {
            const double jxw     = fe_face_values.JxW(q);
            const double t_theta = theta * tf_new[q] + (1 - theta) * tf_old[q];
            const double q_flux  = bc.flux;
            const double q_conv  = bc.convection_h * (bc.gas_temperature - t_theta);
            const double q_rad   = theta * impl::radiation_flux(bc, tf_new[q]) +
                                 (1 - theta) * impl::radiation_flux(bc, tf_old[q]);
            sums[1] += dt * q_flux * jxw;
            sums[2] += dt * q_conv * jxw;
            sums[3] += dt * q_rad * jxw;
            for (unsigned i = 0; i < n_dofs; ++i)
              cell_r[i] -= dt * (q_flux + q_conv + q_rad) * fe_face_values.shape_value(i, q) * jxw;
          }
        });
    residual.add(dofs, cell_r);
  }
  residual.compress(VectorOperation::add);
  residual -= deposits_raw_;

  // Dirichlet reaction Σ w_i R_i, w_i = 1 − Σ_j c_ij over the constraint line of dof i.
  double reaction = 0;
  for (const auto i : locally_owned_dofs_) {
    if (!constraints_.is_constrained(i))
      continue;
    double w = 1.0;
    if (const auto* entries = constraints_.get_constraint_entries(i))
      for (const auto& e : *entries)
        w -= e.second;
    reaction += w * residual(i);
  }

  double local[6] = {sums[0], sums[1], sums[2], sums[3], sums[4], reaction};
  double global[6];
  Utilities::MPI::sum(ArrayView<const double>(local, 6), mpi_communicator_,
                      ArrayView<double>(global, 6));

  EnergyTerms step;
  step.flux                   = global[1];
  step.convection             = global[2];
  step.radiation              = global[3];
  step.source                 = global[4];
  step.dirichlet              = global[5];
  step.deposited              = deposited_joules_;
  account_.step_stored_change = global[0];
  account_.step_heat_in       = step;
  account_.step_imbalance     = global[0] - step.total();
  account_.stored_change += global[0];
  account_.heat_in += step;
  account_.imbalance     = account_.stored_change - account_.heat_in.total();
  account_.stored_energy = stored_energy();
}

// ------------------------------------------------------------------------------------------------
// Point deposits and point temperatures.

template <int dim>
std::vector<typename HeatSolver<dim>::Location>
HeatSolver<dim>::locate(const std::vector<Point<dim>>& points) const {
  constexpr double                                  kTolerance = 1e-9; // in reference coordinates
  std::vector<Location>                             out(points.size());
  std::vector<int>                                  owners(points.size(), 0);
  typename Triangulation<dim>::active_cell_iterator hint;
  const Triangulation<dim>&                         tria = triangulation_;
  // A point in none of the locally owned cells' bounding boxes (the cache's R-tree) is owned by
  // another rank: skipped without a cell search. A search that fails visits every cell, and on
  // several ranks most points fail on each: the coupled plate's deposits were most of a 2-rank
  // run. The query box is locate_margin_ wider than the point, more than the tolerance of
  // the search; the owned cell found is the search's hint.
  if (locate_margin_ < 0)
    locate_margin_ = 1e-9 * GridTools::diameter(triangulation_);
  const auto& owned_cells = cache_->get_locally_owned_cell_bounding_boxes_rtree();
  std::vector<std::pair<BoundingBox<dim>, typename Triangulation<dim>::active_cell_iterator>> near;
  for (std::size_t k = 0; k < points.size(); ++k) {
    near.clear();
    Point<dim> lo = points[k], hi = points[k];
    for (unsigned d = 0; d < dim; ++d)
      lo[d] -= locate_margin_, hi[d] += locate_margin_;
    owned_cells.query(boost::geometry::index::intersects(BoundingBox<dim>(std::make_pair(lo, hi))),
                      std::back_inserter(near));
    if (near.empty())
      continue;
    hint = near.front().second;
    const auto first =
        GridTools::find_active_cell_around_point(*cache_, points[k], hint, {}, kTolerance);
    if (first.first == tria.end() || first.first.state() != IteratorState::valid)
      continue;
    hint = first.first;
    // With a part, only cells that carry dofs count (a point on the active body's top lies on
    // faces it shares with inactive cells: found among the cells around it, below).
    const auto usable = [&](const typename Triangulation<dim>::active_cell_iterator& c) {
      return !settings_.part || (!c->is_artificial() && has_dofs(dof_cell(c)));
    };
    // Among all cells containing the point, the one with the smallest CellId owns it; every
    // rank that owns one of them sees all of them (as owned or ghost cells). Only a point on a
    // face shared with another cell (within the tolerance of one in reference coordinates) can
    // be in several: a point inside the cell or on the mesh's boundary faces alone is in this
    // one only, and the search of all cells around it (a set of the cells at each nearby
    // vertex, the larger part of a deposit) is skipped. Edges and vertices lie on faces.
    std::array<unsigned, dim> shared{}; // the faces shared with another cell that it lies on
    unsigned                  n_shared = 0;
    for (unsigned d = 0; d < dim; ++d) {
      const double r = first.second[d];
      if (r < kTolerance && !first.first->at_boundary(2 * d))
        shared[n_shared++] = 2 * d;
      if (r > 1 - kTolerance && !first.first->at_boundary(2 * d + 1))
        shared[n_shared++] = 2 * d + 1;
    }
    auto best  = first;
    bool found = usable(first.first);
    // On shared faces, edges or vertices of a mesh without hanging nodes there, the cells that
    // contain the point are those reached from this one across each subset of those faces (2, 4
    // or 8): every deposit on a part's plate lies on the faces the inactive cells above the
    // active body's top share, those beside the part on its top's edges, and the search of all
    // cells around each point was a fifth of a coupled build's run time (cases/multilayer_build,
    // perf). Where a neighbour is refined further or coarser, the search of all cells decides.
    std::array<typename Triangulation<dim>::active_cell_iterator, 1u << dim> around{first.first};
    std::size_t                                                              n_around = 1;
    bool searched = n_shared > 0;
    for (unsigned f = 0; f < n_shared && searched; ++f)
      for (std::size_t c = 0, n = n_around; c < n && searched; ++c) {
        const auto& cell = around[c];
        searched = !cell->at_boundary(shared[f]) && !cell->neighbor(shared[f])->has_children() &&
                   cell->neighbor(shared[f])->level() == cell->level();
        if (searched)
          around[n_around++] = cell->neighbor(shared[f]);
      }
    if (searched) {
      for (std::size_t c = 1; c < n_around; ++c)
        if (usable(around[c]) && (!found || around[c]->id() < best.first->id())) {
          best.first = around[c];
          found      = true;
        }
      if (best.first != first.first)
        best.second = mapping_.transform_real_to_unit_cell(best.first, points[k]);
    }
    if (n_shared > 0 && !searched) {
      const auto all = GridTools::find_all_active_cells_around_point(mapping_, tria, points[k],
                                                                     kTolerance, first);
      for (const auto& c : all)
        if (usable(c.first) && (!found || c.first->id() < best.first->id())) {
          best  = c;
          found = true;
        }
    }
    if (!found || !best.first->is_locally_owned())
      continue;
    out[k].cell      = dof_cell(best.first);
    out[k].reference = GeometryInfo<dim>::project_to_unit_cell(best.second);
    out[k].owned     = true;
    owners[k]        = 1;
  }
  std::vector<int> total(points.size(), 0);
  Utilities::MPI::sum(owners, mpi_communicator_, total);
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (total[k] == 1)
      continue;
    std::string where;
    for (unsigned d = 0; d < dim; ++d)
      where += fmt::format("{}{:.9g}", d ? ", " : "", points[k][d]);
    throw RunError(fmt::format("substrate: point {} ({}) {}", k, where,
                               total[k] == 0 ? settings_.part
                                                   ? "lies outside the active body (the plate "
                                                     "and the part grown so far)"
                                                   : "lies outside the substrate mesh"
                                             : "was claimed by several cells (internal error)"));
  }
  return out;
}

template <int dim>
void HeatSolver<dim>::add_point_deposits(const std::vector<Point<dim>>& points,
                                         const std::vector<double>&     joules) {
  PULVIS_CHECK(points.size() == joules.size(), "substrate: {} points but {} energies",
               points.size(), joules.size());
  const auto                           where  = locate(points);
  const unsigned                       n_dofs = fe_.n_dofs_per_cell();
  std::vector<types::global_dof_index> dofs(n_dofs);
  Vector<double>                       local(n_dofs);
  for (std::size_t k = 0; k < points.size(); ++k) {
    deposited_joules_ += joules[k];
    if (!where[k].owned)
      continue;
    where[k].cell->get_dof_indices(dofs);
    for (unsigned i = 0; i < n_dofs; ++i)
      local(i) = joules[k] * fe_.shape_value(i, where[k].reference);
    homogeneous_constraints_.distribute_local_to_global(local, dofs, deposits_condensed_);
    deposits_raw_.add(dofs, local);
  }
  deposits_raw_.compress(VectorOperation::add);
  deposits_condensed_.compress(VectorOperation::add);
}

template <int dim>
std::vector<double>
HeatSolver<dim>::point_temperatures(const std::vector<Point<dim>>& points) const {
  return temperatures_at(locate(points));
}

template <int dim> unsigned HeatSolver<dim>::add_probe_set(const std::vector<Point<dim>>& points) {
  probe_sets_.push_back(locate(points));
  probe_points_.push_back(points);
  return unsigned(probe_sets_.size() - 1);
}

template <int dim> std::vector<double> HeatSolver<dim>::probe_temperatures(unsigned set) const {
  PULVIS_CHECK(set < probe_sets_.size(), "substrate: no probe set {}", set);
  return temperatures_at(probe_sets_[set]);
}

template <int dim>
std::vector<double> HeatSolver<dim>::temperatures_at(const std::vector<Location>& where) const {
  const unsigned      n_dofs = fe_.n_dofs_per_cell();
  Vector<double>      local(n_dofs);
  std::vector<double> values(where.size(), 0.0);
  for (std::size_t k = 0; k < where.size(); ++k) {
    if (!where[k].owned)
      continue;
    where[k].cell->get_dof_values(solution_, local);
    for (unsigned i = 0; i < n_dofs; ++i)
      values[k] += local(i) * fe_.shape_value(i, where[k].reference);
  }
  std::vector<double> sums(where.size(), 0.0);
  Utilities::MPI::sum(values, mpi_communicator_, sums);
  return sums;
}

template <int dim>
std::vector<double>
HeatSolver<dim>::point_conductivities(const std::vector<Point<dim>>& points) const {
  const auto          where = locate(points);
  std::vector<double> values(points.size(), 0.0), sums(points.size(), 0.0);
  for (std::size_t k = 0; k < points.size(); ++k)
    if (where[k].owned)
      values[k] = conductivity_[where[k].cell->material_id()];
  Utilities::MPI::sum(values, mpi_communicator_, sums);
  return sums;
}

// ------------------------------------------------------------------------------------------------
// Output and queries.

template <int dim>
void HeatSolver<dim>::output_results(const std::filesystem::path& out_dir, double time_stamp) {
  const double stamp = std::isnan(time_stamp) ? time_ : time_stamp;
  if (Utilities::MPI::this_mpi_process(mpi_communicator_) == 0)
    std::filesystem::create_directories(out_dir);
  MPI_Barrier(mpi_communicator_);
  const impl::HeatFlux<dim> heat_flux(conductivity_);
  DataOut<dim>              data_out;
  data_out.attach_dof_handler(dof_handler_);
  data_out.add_data_vector(solution_, "temperature");
  data_out.add_data_vector(solution_, heat_flux);
  Vector<float> material(triangulation_.n_active_cells());
  Vector<float> rank(triangulation_.n_active_cells());
  for (const auto& cell : triangulation_.active_cell_iterators()) {
    material(cell->active_cell_index()) = static_cast<float>(cell->material_id());
    rank(cell->active_cell_index())     = static_cast<float>(cell->subdomain_id());
  }
  data_out.add_data_vector(material, "material_id");
  data_out.add_data_vector(rank, "mpi_rank");
  if (settings_.part) // inactive cells (FE_Nothing) are not written
    data_out.set_cell_selection([this](const typename Triangulation<dim>::cell_iterator& c) {
      return c->is_active() && c->is_locally_owned() && has_dofs(dof_cell(c));
    });
  DataOutBase::VtkFlags flags(stamp, timestep_number_);
  data_out.set_flags(flags);
  data_out.build_patches(mapping_, fe_.degree);
  const std::string pvtu = data_out.write_vtu_with_pvtu_record(
      out_dir.string() + "/", "substrate", timestep_number_, mpi_communicator_, 5, 0);
  pvd_records_.emplace_back(stamp, pvtu);
  if (Utilities::MPI::this_mpi_process(mpi_communicator_) == 0) {
    std::ofstream pvd(out_dir / "substrate.pvd");
    DataOutBase::write_pvd_record(pvd, pvd_records_);
  }
}

template <int dim> unsigned long HeatSolver<dim>::n_dofs() const {
  return dof_handler_.n_dofs();
}

template <int dim> unsigned long HeatSolver<dim>::n_cells() const {
  return triangulation_.n_global_active_cells();
}

template <int dim> double HeatSolver<dim>::stored_energy() const {
  return stored_energy_above(-std::numeric_limits<double>::infinity());
}

template <int dim>
template <class F>
void HeatSolver<dim>::for_owned_cells(const unsigned order, const UpdateFlags more, F&& f) const {
  const QGauss<dim> quadrature(order);
  FEValues<dim>     fe_values(mapping_, fe_, quadrature, update_values | update_JxW_values | more);
  std::vector<double>                  t(quadrature.size()), u(fe_.n_dofs_per_cell());
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  const impl::RelevantValues           all(solution_, locally_relevant_dofs_);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() || !has_dofs(cell))
      continue;
    fe_values.reinit(cell);
    cell->get_dof_indices(dofs);
    all.gather(dofs, u);
    impl::values_at(fe_values, u, t);
    f(cell, fe_values, t);
  }
}

template <int dim> double HeatSolver<dim>::stored_energy_above(const double z_min) const {
  double energy = 0;
  for_owned_cells(
      fe_.degree + 1, update_default, [&](const auto& cell, const auto& fv, const auto& t) {
        if (z_min > -std::numeric_limits<double>::infinity() && !(cell->center()[dim - 1] > z_min))
          return;
        for (unsigned q = 0; q < t.size(); ++q)
          energy += heat_capacity_[cell->material_id()] * t[q] * fv.JxW(q);
      });
  return Utilities::MPI::sum(energy, mpi_communicator_);
}

template <int dim> TemperatureStats HeatSolver<dim>::temperature_stats() const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto i : locally_owned_dofs_) {
    lo = std::min(lo, solution_(i));
    hi = std::max(hi, solution_(i));
  }
  double sums[2] = {0, 0};
  for_owned_cells(fe_.degree + 1, update_default, [&](const auto&, const auto& fv, const auto& t) {
    for (unsigned q = 0; q < t.size(); ++q) {
      sums[0] += t[q] * fv.JxW(q);
      sums[1] += fv.JxW(q);
    }
  });
  double global[2];
  Utilities::MPI::sum(ArrayView<const double>(sums, 2), mpi_communicator_,
                      ArrayView<double>(global, 2));
  return {Utilities::MPI::min(lo, mpi_communicator_), global[0] / global[1],
          Utilities::MPI::max(hi, mpi_communicator_)};
}

template <int dim> double HeatSolver<dim>::l2_error(Function<dim>& exact) const {
  exact.set_time(time_);
  if (settings_.part) { // over the active cells only
    double              sum = 0;
    std::vector<double> g;
    for_owned_cells(fe_.degree + 2, update_quadrature_points,
                    [&](const auto&, const auto& fv, const auto& t) {
                      g.resize(t.size());
                      exact.value_list(fv.get_quadrature_points(), g);
                      for (unsigned q = 0; q < t.size(); ++q)
                        sum += (t[q] - g[q]) * (t[q] - g[q]) * fv.JxW(q);
                    });
    return std::sqrt(Utilities::MPI::sum(sum, mpi_communicator_));
  }
  Vector<float> cellwise(triangulation_.n_active_cells());
  VectorTools::integrate_difference(mapping_, dof_handler_, solution_, exact, cellwise,
                                    QGauss<dim>(fe_.degree + 2), VectorTools::L2_norm);
  return VectorTools::compute_global_error(triangulation_, cellwise, VectorTools::L2_norm);
}

template <int dim> std::vector<unsigned> HeatSolver<dim>::top_boundary_ids() const {
  std::vector<unsigned> ids;
  for (const auto& bc : settings_.boundaries) {
    if (!bc.coupled)
      continue;
    ids.insert(ids.end(), bc.ids.begin(), bc.ids.end());
    for (const auto& f : bc.faces)
      ids.push_back(impl::face_id<dim>(f));
  }
  if (ids.empty())
    ids.push_back(2 * dim - 1);
  return ids;
}

template <int dim>
std::optional<unsigned> HeatSolver<dim>::natural_face_id(const ActiveCell& cell,
                                                         const unsigned    f) const {
  const auto face = cell->face(f);
  if (!settings_.part)
    return face->at_boundary() ? std::optional<unsigned>(face->boundary_id()) : std::nullopt;
  // The axis-aligned box keeps deal.II's face numbering: face 2·dim−1 is the upper one.
  const bool upward = f == 2 * dim - 1;
  if (face->at_boundary()) {
    if (face->boundary_id() != kGrowthBoundaryId)
      return face->boundary_id();
    return upward ? std::optional<unsigned>(2 * dim - 1) : std::nullopt;
  }
  if (upward && !has_dofs(cell->neighbor(f)))
    return 2 * dim - 1;
  return std::nullopt; // inner faces, and the part's sides next to inactive cells
}

template <int dim> SubstrateInfo HeatSolver<dim>::info() const {
  SubstrateInfo out;
  out.n_dofs         = n_dofs();
  out.n_cells        = n_cells();
  out.n_ranks        = Utilities::MPI::n_mpi_processes(mpi_communicator_);
  const auto top_ids = top_boundary_ids();
  double     h       = 0;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() || !has_dofs(cell))
      continue;
    for (const auto f : cell->face_indices()) {
      const auto id = natural_face_id(cell, f);
      if (!id || std::find(top_ids.begin(), top_ids.end(), *id) == top_ids.end())
        continue;
      const auto face = cell->face(f);
      h               = std::max(h, dim == 2 ? face->measure() : std::sqrt(face->measure()));
    }
  }
  out.top_mesh_size = Utilities::MPI::max(h, mpi_communicator_);
  // The coarse mesh's vertices are on every rank: the bounding box needs no communication.
  constexpr double inf = std::numeric_limits<double>::infinity();
  out.lower            = {inf, inf, dim == 2 ? 0.0 : inf};
  out.upper            = {-inf, -inf, dim == 2 ? 0.0 : -inf};
  for (const auto& v : triangulation_.get_vertices())
    for (int a = 0; a < dim; ++a) {
      out.lower[a] = std::min(out.lower[a], v[a]);
      out.upper[a] = std::max(out.upper[a], v[a]);
    }
  out.plate_top = out.upper[dim - 1];
  if (settings_.part) {
    out.plate_top      = layer_levels_.front();
    out.upper[dim - 1] = part_top();
  }
  out.thickness         = out.upper[dim - 1] - out.lower[dim - 1];
  const MeshSettings& m = settings_.mesh;
  const std::string   plate =
      m.source == MeshSource::boxes ? m.material : m.gmsh_materials.begin()->second;
  const double alpha = settings_.materials[settings_.material_index(plate)].diffusivity();
  out.diffusion_time = out.thickness * out.thickness / alpha;
  return out;
}

template class HeatSolver<2>;
template class HeatSolver<3>;

} // namespace pulvis::fem
