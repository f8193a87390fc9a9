// Verification of the part grown above the plate (SubstrateSettings::part, HeatSolver::grow_part,
// heat_solver_growth.cc): cells activated layer by layer (deal.II hp with FE_Nothing, after
// adamantine).
//
// - GrowingSlab: a 1-D slab in a 3-D column (the footprint is the whole plate), its bottom held
//   at T_b, insulated elsewhere and on top; every τ a layer with a shrunk top (0.8 of the
//   nominal height) is grown at T_f. Compared with a fine 1-D reference (linear elements on a
//   mesh 16 times finer than the finest FE mesh, Crank–Nicolson with a step 16 times smaller)
//   of the same growing domain and the same activation rule. The rule matters: a new layer's
//   nodal field ramps from the old top's temperature T_top to T_f over the first cell above the
//   old top, which holds ρc A (T_top − T_f) h/2 of heat more than a layer at T_f would, h the
//   cell height: a first-order difference from a layer laid down at T_f that no refinement of
//   the method removes. The reference therefore lays down each layer with the FE's rule at the
//   FE's resolution (the ramp over the FE's cell height), so that the comparison measures the
//   discretisation alone, and measures it long after the last activation (4τ) when the
//   nonsmooth data have been smoothed out (the error of a layer's initial kink decays like
//   h²/(t − t_k), Thomée, Galerkin FEM for parabolic problems, ch. 3). Time: Crank–Nicolson
//   with Δt ∝ h, each activation followed by four backward-Euler quarter steps (Rannacher,
//   Numer. Math. 43 (1984) 309) that damp the undamped high modes of CN at the kink. Q1 and CN
//   are both second order: the error is C h² (1 + O(h)), so the observed L2 rates must be ≥ 1.8.
//   The first-order effect of the rule is shown as well (against the reference whose layers
//   start at T_f exactly: rate about 1).
// - The energy of each activation is exact (ρc V T_f for a uniform field, the ramp formula
//   above otherwise) and the account stays balanced (imbalance / turnover ≤ 1e-10).
// - PartOnPlate: a footprint inside the plate; the top condition on the plate's top beside the
//   part and on the part's top (a flux: the heat in is q·A_plate·Δt exactly), the part's sides
//   insulated, its top where asked, points on it found, points in inactive cells refused, probe
//   sets located again, conductivities by material, the output without inactive cells, the
//   refusals of settings and arguments.
// - Checkpoint: written after two growths and read into a fresh substrate, the run continues
//   bit for bit; a checkpoint of another part is refused.
// Registered as verification_fem_growth (1 rank) and ..._np2.

#include "base/archive.hpp"
#include "fem/heat_solver.hpp"
#include "fem/substrate.hpp"
#include "fem_test_plate.hpp"

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

namespace {

using namespace pulvis;
using namespace pulvis::fem;
using dealii::Point;
using fixtures::material;

bool root() {
  return ParallelSession::this_rank() == 0;
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::current_path() / "fem_test_output" /
                   fmt::format("growth_{}_np{}", name, ParallelSession::n_ranks());
  if (root()) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return dir;
}

// ------------------------------------------------------------------------------------------------
// The growing slab.

/// The slab: plate z in [-L, 0] of steel, layers of a fused polymer-like solid (α 8 times
/// smaller), nominal height h, each grown to 0.8 h.
struct Slab {
  double               width = 1e-4, plate = 4e-4, layer = 1e-4, shrink = 0.8;
  unsigned             plate_cells = 4, layers = 4;
  double               t_bottom = 300, t_layer = 500, tau = 0.01, wait = 0.04;
  double               dt0   = 2.5e-3; ///< Δt on the coarsest mesh
  Material             steel = material("steel", 16, 8000, 500);
  Material             fused = material("fused", 1, 2000, 1000);
  [[nodiscard]] double top(unsigned k) const { return shrink * layer * (k + 1); } ///< layer k
  [[nodiscard]] double t_end() const { return (layers - 1) * tau + wait; }
};

SubstrateSettings slab_settings(const Slab& s, unsigned refinements) {
  SubstrateSettings out;
  out.materials               = {s.steel, s.fused};
  out.mesh.lower              = {0, 0, -s.plate};
  out.mesh.upper              = {s.width, s.width, 0};
  out.mesh.cells              = {1, 1, s.plate_cells};
  out.mesh.material           = "steel";
  out.mesh.global_refinements = refinements;
  out.initial_temperature     = s.t_bottom;
  out.theta                   = 0.5;
  out.boundaries              = {fixtures::dirichlet({"bottom"}, s.t_bottom)};
  out.part                    = PartGrowth{0, s.width, 0, s.width, s.layers, s.layer, "fused"};
  return out;
}

/// The reference: linear elements in 1-D with consistent mass on `per_cell` cells per coarse FE
/// cell (the FE's nodes among its nodes), Crank–Nicolson with the same startup after each
/// activation. A new layer starts at T_top + (T_f − T_top) min(1, (z − z_k)/ramp) (z_k the old
/// top): ramp = the FE's cell height for the FE's rule, 0 for a layer at T_f.
class SlabReference {
public:
  SlabReference(const Slab& s, unsigned per_cell) : s_(s), per_cell_(per_cell) {
    const unsigned n = s.plate_cells * per_cell;
    for (unsigned i = 0; i <= n; ++i)
      z_.push_back(-s.plate + s.plate * i / n);
    t_.assign(z_.size(), s.t_bottom);
    k_.assign(n, s.steel.conductivity);
    rc_.assign(n, s.steel.volumetric_heat_capacity());
  }
  void grow(unsigned k, double ramp) {
    const double below = z_.back(), top = s_.top(k), t_top = t_.back();
    for (unsigned i = 1; i <= per_cell_; ++i) {
      const double z = below + (top - below) * i / per_cell_;
      z_.push_back(z);
      t_.push_back(ramp > 0 ? t_top + (s_.t_layer - t_top) * std::min(1.0, (z - below) / ramp)
                            : s_.t_layer);
      k_.push_back(s_.fused.conductivity);
      rc_.push_back(s_.fused.volumetric_heat_capacity());
    }
  }
  /// One θ-step (Dirichlet node 0, insulated top): (M + θΔtK) Tⁿ⁺¹ = (M − (1−θ)ΔtK) Tⁿ.
  void step(double dt, double theta) {
    const std::size_t   n = z_.size();
    std::vector<double> lo(n, 0), di(n, 0), up(n, 0), rhs(n, 0);
    for (std::size_t e = 0; e + 1 < n; ++e) {
      const double h = z_[e + 1] - z_[e], m = rc_[e] * h / 6, a = k_[e] / h;
      const double mii = 2 * m, mij = m;
      di[e] += mii + theta * dt * a;
      di[e + 1] += mii + theta * dt * a;
      up[e] += mij - theta * dt * a;
      lo[e + 1] += mij - theta * dt * a;
      const double w = (1 - theta) * dt * a;
      rhs[e] += (mii - w) * t_[e] + (mij + w) * t_[e + 1];
      rhs[e + 1] += (mij + w) * t_[e] + (mii - w) * t_[e + 1];
    }
    di[0] = 1, up[0] = 0, rhs[0] = s_.t_bottom; // Dirichlet
    for (std::size_t i = 1; i < n; ++i) {       // Thomas
      const double f = lo[i] / di[i - 1];
      di[i] -= f * up[i - 1];
      rhs[i] -= f * rhs[i - 1];
    }
    t_[n - 1] = rhs[n - 1] / di[n - 1];
    for (std::size_t i = n - 1; i-- > 0;)
      t_[i] = (rhs[i] - up[i] * t_[i + 1]) / di[i];
  }
  [[nodiscard]] const std::vector<double>& z() const { return z_; }
  [[nodiscard]] const std::vector<double>& t() const { return t_; }

private:
  Slab                s_;
  unsigned            per_cell_;
  std::vector<double> z_, t_, k_, rc_;
};

/// Runs the activation schedule: grow(k) at t = kτ, then `steps_per_tau` steps of τ each
/// (the first Δt as four backward-Euler quarter steps), ending at t_end. `advance(dt, θ)`.
template <class Grow, class Advance>
void run_schedule(const Slab& s, unsigned steps_per_tau, Grow&& grow, Advance&& advance) {
  const double dt    = s.tau / steps_per_tau;
  const auto   total = static_cast<unsigned>(std::lround(s.t_end() / dt));
  for (unsigned n = 0; n < total; ++n) {
    const bool activation = n % steps_per_tau == 0 && n / steps_per_tau < s.layers;
    if (activation)
      grow(n / steps_per_tau);
    if (activation)
      for (int q = 0; q < 4; ++q)
        advance(dt / 4, 1.0);
    else
      advance(dt, 0.5);
  }
}

/// ‖a − b‖_L2 over the slab (per unit area) of two nodal fields on the same 1-D mesh: exact for
/// piecewise linear fields.
double l2_1d(const std::vector<double>& z, const std::vector<double>& a,
             const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t i = 0; i + 1 < z.size(); ++i) {
    const double e0 = a[i] - b[i], e1 = a[i + 1] - b[i + 1];
    sum += (z[i + 1] - z[i]) * (e0 * e0 + e0 * e1 + e1 * e1) / 3;
  }
  return std::sqrt(sum);
}

struct SlabRun {
  double              h = 0, dt = 0, error = 0, error_step_data = 0, seconds = 0;
  double              worst_activation = 0, worst_imbalance = 0;
  std::vector<double> z, t; ///< the FE at the reference's nodes
};

SlabRun run_slab(const Slab& s, unsigned refinements, unsigned reference_per_cell) {
  const auto     start  = std::chrono::steady_clock::now();
  const unsigned splits = 1u << refinements;
  const unsigned steps  = static_cast<unsigned>(std::lround(s.tau / s.dt0)) * splits;
  HeatSolver<3>  fe(slab_settings(s, refinements), MPI_COMM_WORLD);
  SlabRun        out;
  const double   x        = 0.37 * s.width; // inside a lateral cell on every mesh
  double         turnover = 0;
  run_schedule(
      s, steps,
      [&](unsigned k) {
        const double below = fe.part_top(), z_top = s.top(k);
        const double t_top = fe.point_temperatures({Point<3>(x, x, below)})[0];
        const double got   = fe.grow_part(z_top, s.t_layer);
        // ∫ρcT over the new layer of the FE's rule: Q1 ramps over the first cell height h_1.
        const double h1 = (z_top - below) / splits, area = s.width * s.width;
        const double want = s.fused.volumetric_heat_capacity() * area *
                            (s.t_layer * (z_top - below - h1) + 0.5 * (t_top + s.t_layer) * h1);
        out.worst_activation = std::max(out.worst_activation, std::abs(got - want) / want);
        turnover += got;
        EXPECT_EQ(fe.info().upper.z, z_top);
        EXPECT_EQ(fe.part_top(), z_top);
      },
      [&](double dt, double theta) {
        fe.set_theta(theta);
        fe.advance(dt);
        const auto&  a      = fe.account();
        const double on     = turnover + std::abs(a.heat_in.dirichlet);
        out.worst_imbalance = std::max(out.worst_imbalance, std::abs(a.imbalance) / on);
      });
  EXPECT_EQ(fe.part_layers_grown(), s.layers);

  // The references: the FE's rule at the FE's cell height, and layers started at T_f.
  constexpr unsigned  kReferenceStepsPerStep = 16;
  std::vector<double> errors;
  for (const bool same_rule : {true, false}) {
    SlabReference ref(s, reference_per_cell);
    run_schedule(
        s, steps * kReferenceStepsPerStep,
        [&](unsigned k) {
          const double below = k ? s.top(k - 1) : 0;
          ref.grow(k, same_rule ? (s.top(k) - below) / splits : 0);
        },
        [&](double dt, double theta) { ref.step(dt, theta); });
    std::vector<Point<3>> points;
    for (const double z : ref.z())
      points.emplace_back(x, x, z);
    out.z = ref.z();
    out.t = fe.point_temperatures(points);
    errors.push_back(l2_1d(ref.z(), out.t, ref.t()));
  }
  out.h               = s.layer / splits;
  out.dt              = s.tau / steps;
  out.error           = errors[0];
  out.error_step_data = errors[1];
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

TEST(PartGrowth, GrowingSlabConvergesAtSecondOrder) {
  const Slab           s;
  constexpr unsigned   kFinest = 3, kReferencePerCell = 16 << kFinest;
  std::vector<SlabRun> runs;
  for (unsigned r = 0; r <= kFinest; ++r)
    runs.push_back(run_slab(s, r, kReferencePerCell));
  if (root())
    std::cout
        << "  h [m]      dt [s]     L2 error (same rule)  rate   L2 error (layers at T_f)  rate"
           "   activation err  imbalance  time [s]\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto&  r    = runs[i];
    const double rate = i ? std::log2(runs[i - 1].error / r.error) : 0;
    const double step = i ? std::log2(runs[i - 1].error_step_data / r.error_step_data) : 0;
    if (root())
      std::cout << fmt::format(
          "  {:.3e}  {:.3e}  {:.4e}            {:5.2f}  {:.4e}                {:5.2f}"
          "   {:.1e}         {:.1e}    {:.1f}\n",
          r.h, r.dt, r.error, rate, r.error_step_data, step, r.worst_activation, r.worst_imbalance,
          r.seconds);
    EXPECT_LE(r.worst_activation, 1e-12) << "refinement " << i;
    EXPECT_LE(r.worst_imbalance, 1e-10) << "refinement " << i;
    if (i >= 2) {
      EXPECT_GE(rate, 1.8) << "refinement " << i;
    }
  }
}

// ------------------------------------------------------------------------------------------------
// A part on a plate.

constexpr double kFlux = 2e4, kLayer = 1e-4; // W/m², m

/// A 4 x 4 x 1 mm steel plate at 300 K, its bottom held at 300 K, its top coupled with an inflowing
/// flux; a part over [1, 2.5] x [1.5, 3] mm, 3 layers of 0.1 mm (2 x 2 cells each).
SubstrateSettings part_on_plate() {
  SubstrateSettings s;
  s.materials           = {material("steel", 16, 8000, 500), material("fused", 0.25, 1010, 1700)};
  s.mesh.lower          = {0, 0, -1e-3};
  s.mesh.upper          = {4e-3, 4e-3, 0};
  s.mesh.cells          = {4, 4, 2};
  s.mesh.material       = "steel";
  s.initial_temperature = 300;
  s.time_step           = 1e-3;
  BoundaryCondition top;
  top.faces    = {"top"};
  top.coupled  = true;
  top.flux     = kFlux;
  s.boundaries = {fixtures::dirichlet({"bottom"}, 300), top};
  s.part       = PartGrowth{1e-3, 2.5e-3, 1.5e-3, 3e-3, 3, kLayer, "fused"};
  return s;
}

constexpr double kPlateArea = 16e-6, kFootprintArea = 1.5e-3 * 1.5e-3;

/// Points on a horizontal plane z over the footprint: inside, on an edge, on a corner.
std::vector<Vec3> footprint_points(double z) {
  return {{1.7e-3, 2.2e-3, z}, {2.5e-3, 2.0e-3, z}, {1e-3, 1.5e-3, z}, {1.25e-3, 2.99e-3, z}};
}

template <class F> void expect_run_error(F&& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << what << ": no RunError";
  } catch (const RunError&) {
  }
}

TEST(PartGrowth, ActivationOfAUniformFieldIsExact) {
  // Everything at T_f before the growth: the new layer holds ρc V T_f.
  SubstrateSettings s   = part_on_plate();
  s.initial_temperature = 450;
  s.boundaries.clear();
  Substrate    model(s, MPI_COMM_WORLD);
  const double before = model.account().stored_energy;
  const double z_top  = 0.8 * kLayer;
  const double got    = model.grow_part(z_top, 450);
  const double want   = 1010.0 * 1700 * kFootprintArea * z_top * 450;
  EXPECT_NEAR(got, want, 1e-12 * want);
  EXPECT_NEAR(model.account().stored_energy - before, want, 1e-12 * want);
  EXPECT_EQ(model.account().heat_in.activated, got);
  EXPECT_NEAR(model.account().imbalance, 0.0, 1e-14 * want);
  EXPECT_NEAR(model.min_temperature(), 450, 1e-10);
  EXPECT_NEAR(model.max_temperature(), 450, 1e-10);
}

TEST(PartGrowth, InterpolationAndErrorsOnTheActiveBodyOnly) {
  HeatSolver<3> solver(part_on_plate(), MPI_COMM_WORLD);
  const double  z_top = 0.8 * kLayer;
  (void)solver.grow_part(z_top, 450);
  solver.set_initial_temperature(dealii::Functions::ConstantFunction<3>(350));
  EXPECT_NEAR(solver.temperature_stats().min, 350, 1e-12);
  EXPECT_NEAR(solver.temperature_stats().max, 350, 1e-12);
  EXPECT_NEAR(solver.temperature_stats().mean, 350, 1e-10); // a sum over the volume
  dealii::Functions::ConstantFunction<3> same(350), off(351);
  EXPECT_NEAR(solver.l2_error(same), 0.0, 1e-12);
  // ‖1 K‖ over the plate and the grown layer (not over the inactive cells).
  EXPECT_NEAR(solver.l2_error(off), std::sqrt(kPlateArea * 1e-3 + kFootprintArea * z_top), 1e-15);
  const double rho_c_v = 8000.0 * 500 * kPlateArea * 1e-3 + 1010.0 * 1700 * kFootprintArea * z_top;
  EXPECT_NEAR(solver.stored_energy(), 350 * rho_c_v, 1e-12 * 350 * rho_c_v);
}

TEST(PartGrowth, PartOnPlate) {
  Substrate  model(part_on_plate(), MPI_COMM_WORLD);
  const auto info0 = model.info();
  EXPECT_NEAR(info0.plate_top, 0.0, 1e-18);
  EXPECT_EQ(info0.upper.z, info0.plate_top);
  EXPECT_EQ(model.part_top(), info0.plate_top);
  EXPECT_EQ(model.part_layers_grown(), 0u);
  EXPECT_EQ(info0.n_cells, 4u * 4u * 5u); // 2 plate layers, 3 part layers (all cells)
  EXPECT_EQ(info0.n_dofs, 5u * 5u * 3u);  // the plate's only
  const auto     on_plate = footprint_points(0);
  const unsigned probes   = model.add_probe_set(on_plate);
  expect_run_error(
      [&] {
        (void)model.temperature_at({{1.7e-3, 2.2e-3, 0.5 * kLayer}});
      },
      "a point above the plate, in an inactive cell");

  // The flux enters through the plate's top: q A Δt.
  model.advance(1e-3);
  EXPECT_NEAR(model.account().step_heat_in.flux, kFlux * kPlateArea * 1e-3, 1e-12 * 0.32e-3);

  const double z_top  = 0.8 * kLayer;
  const double before = model.account().stored_energy;
  const double joules = model.grow_part(z_top, 450);
  EXPECT_NEAR(model.account().stored_energy - before, joules, 1e-12 * joules);
  EXPECT_EQ(model.part_top(), z_top);
  EXPECT_EQ(model.info().upper.z, z_top);
  EXPECT_EQ(model.info().plate_top, info0.plate_top);
  EXPECT_EQ(model.part_layers_grown(), 1u);
  EXPECT_EQ(model.info().n_dofs, 5u * 5u * 3u + 3u * 3u);
  // The new top is at the layer's temperature; the probes were located again.
  for (const double t : model.temperature_at(footprint_points(z_top)))
    EXPECT_NEAR(t, 450, 1e-9);
  EXPECT_EQ(model.probe_temperatures(probes), model.temperature_at(on_plate));
  expect_run_error(
      [&] {
        (void)model.temperature_at({{1.7e-3, 2.2e-3, z_top + 0.3 * kLayer}});
      },
      "a point in the next layer");
  expect_run_error(
      [&] {
        (void)model.temperature_at({{0.5e-3, 0.5e-3, 0.5 * kLayer}});
      },
      "a point beside the part");
  EXPECT_NO_THROW((void)model.temperature_at({{0.5e-3, 0.5e-3, 0}, {1.7e-3, 2.2e-3, z_top}}));
  EXPECT_EQ(model.conductivity_at({{1.7e-3, 2.2e-3, 0.5 * z_top}, {1.7e-3, 2.2e-3, -0.5e-3}}),
            (std::vector<double>{0.25, 16}));

  // The top condition on the plate beside the part and on the part's top (the projected area is
  // the plate's), the sides insulated; a deposit on the part's top.
  model.deposit({{1.7e-3, 2.2e-3, z_top}}, {1e-4});
  model.advance(1e-3);
  EXPECT_NEAR(model.account().step_heat_in.flux, kFlux * kPlateArea * 1e-3, 1e-12 * 0.32e-3);
  EXPECT_EQ(model.account().step_heat_in.deposited, 1e-4);

  // Arguments out of range change nothing.
  EXPECT_THROW((void)model.grow_part(z_top + 0.01 * kLayer, 450), InputError);
  EXPECT_THROW((void)model.grow_part(z_top + 3.5 * kLayer, 450), InputError);
  EXPECT_EQ(model.part_layers_grown(), 1u);
  const double z_top2 = z_top + 0.9 * kLayer;
  (void)model.grow_part(z_top2, 440);
  model.advance(1e-3);
  EXPECT_NEAR(model.account().step_heat_in.flux, kFlux * kPlateArea * 1e-3, 1e-12 * 0.32e-3);
  EXPECT_EQ(model.info().upper.z, z_top2);

  // The output holds the active cells only: 32 of the plate, 4 of each layer.
  const auto dir = scratch("output");
  model.write_output(dir, model.time());
  MPI_Barrier(MPI_COMM_WORLD);
  if (root()) {
    ASSERT_TRUE(std::filesystem::exists(dir / "substrate.pvd"));
    ASSERT_TRUE(std::filesystem::exists(dir / "substrate_00003.pvtu"));
    long cells = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".vtu")
        continue;
      std::ifstream     in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      const std::string all = text.str();
      const std::regex  pattern("NumberOfCells=\"([0-9]+)\"");
      for (auto it = std::sregex_iterator(all.begin(), all.end(), pattern);
           it != std::sregex_iterator(); ++it)
        cells += std::stol((*it)[1]);
    }
    EXPECT_EQ(cells, 32 + 2 * 4);
  }

  (void)model.grow_part(z_top2 + kLayer, 430);
  EXPECT_THROW((void)model.grow_part(z_top2 + 2 * kLayer, 430), RunError); // all grown
  model.advance(1e-3);
  const auto&  a = model.account();
  const double turnover =
      a.heat_in.activated + a.heat_in.flux + a.heat_in.deposited + std::abs(a.heat_in.dirichlet);
  EXPECT_LE(std::abs(a.imbalance), 1e-10 * turnover);
  EXPECT_GT(a.heat_in.activated, 0.0);
}

TEST(PartGrowth, RefusesWhatItCannotGrow) {
  const auto refused = [](SubstrateSettings s, const std::string& needle) {
    try {
      Substrate model(s, MPI_COMM_WORLD);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  SubstrateSettings s          = part_on_plate();
  s.mesh.top_refinement_levels = 1;
  s.mesh.top_refinement_depth  = 1e-4;
  refused(s, "top_refinement_levels");
  s          = part_on_plate();
  s.part->x1 = 5e-3;
  refused(s, "not inside the plate");
  s = part_on_plate();
  s.boundaries.push_back(fixtures::dirichlet({"top"}, 300));
  s.boundaries.erase(s.boundaries.begin() + 1);
  refused(s, "Dirichlet");
  s              = part_on_plate();
  s.part->layers = 0;
  refused(s, "layers");
  s                = part_on_plate();
  s.part->material = "unobtainium";
  refused(s, "unobtainium");
  s             = part_on_plate();
  s.mesh.source = MeshSource::gmsh;
  refused(s, "box mesh");
  // A section (2D) cannot grow a part.
  SubstrateSettings flat = part_on_plate();
  flat.boundaries.clear();
  EXPECT_THROW(HeatSolver<2>(flat, MPI_COMM_WORLD), InputError);
}

// ------------------------------------------------------------------------------------------------
// Checkpoint and restart with a grown part.

/// The plate with convection and radiation on its coupled top as well (Newton, a Jacobian that
/// is reused), deposits on the part's top.
SubstrateSettings radiating_part() {
  SubstrateSettings s                    = part_on_plate();
  s.boundaries[1].convection_h           = 10;
  s.boundaries[1].gas_temperature        = 393;
  s.boundaries[1].emissivity             = 0.8;
  s.boundaries[1].background_temperature = 393;
  return s;
}

/// Step `n` of the test sequence: growths after steps 1, 3 and 6, deposits on the active top.
void growth_step(Substrate& model, int n) {
  if (n == 1 || n == 3 || n == 6)
    (void)model.grow_part(model.part_top() + (n == 3 ? 1.1 : 0.8) * kLayer, 420 + n);
  model.deposit(footprint_points(model.part_top()), {2e-5, 1e-5, 3e-5, 1e-5});
  model.advance(n < 5 ? 1e-3 : 5e-4);
}

TEST(PartGrowth, CheckpointAfterGrowthContinuesBitForBit) {
  const auto     dir    = scratch("checkpoint");
  const auto     file   = dir / "grown.h5";
  const auto     points = footprint_points(0);
  const int      steps = 8, at = 5; // after two growths, before the third
  Substrate      run(radiating_part(), MPI_COMM_WORLD);
  const unsigned run_probes = run.add_probe_set(points);
  for (int n = 0; n < steps; ++n) {
    if (n == at) {
      ArchiveWriter out(file, root());
      run.write_checkpoint(out, "fem");
      out.commit();
    }
    growth_step(run, n);
  }
  MPI_Barrier(MPI_COMM_WORLD);

  Substrate      again(radiating_part(), MPI_COMM_WORLD);
  const unsigned again_probes = again.add_probe_set(points);
  {
    const ArchiveReader in(file);
    again.read_checkpoint(in, "fem");
  }
  EXPECT_EQ(again.part_layers_grown(), 2u);
  for (int n = at; n < steps; ++n)
    growth_step(again, n);
  EXPECT_EQ(again.part_layers_grown(), run.part_layers_grown());
  EXPECT_EQ(again.part_top(), run.part_top());
  std::vector<Vec3> everywhere = footprint_points(run.part_top());
  for (int i = 0; i <= 8; ++i)
    for (int k = 0; k <= 4; ++k)
      everywhere.push_back({0.5e-3 * i, 0.45e-3 * i, -1e-3 + 0.25e-3 * k});
  EXPECT_EQ(again.temperature_at(everywhere), run.temperature_at(everywhere));
  EXPECT_EQ(again.probe_temperatures(again_probes), run.probe_temperatures(run_probes));
  EXPECT_EQ(again.min_temperature(), run.min_temperature());
  EXPECT_EQ(again.mean_temperature(), run.mean_temperature());
  EXPECT_EQ(again.max_temperature(), run.max_temperature());
  const EnergyAccount &x = run.account(), &y = again.account();
  EXPECT_EQ(x.stored_energy, y.stored_energy);
  EXPECT_EQ(x.stored_change, y.stored_change);
  EXPECT_EQ(x.imbalance, y.imbalance);
  EXPECT_EQ(x.heat_in.activated, y.heat_in.activated);
  EXPECT_EQ(x.heat_in.radiation, y.heat_in.radiation);
  EXPECT_EQ(x.heat_in.dirichlet, y.heat_in.dirichlet);
  EXPECT_EQ(run.solver_stats().setups, again.solver_stats().setups);
  EXPECT_EQ(run.solver_stats().cg_iterations, again.solver_stats().cg_iterations);
  EXPECT_LE(std::abs(x.imbalance), 1e-10 * (x.heat_in.activated + x.heat_in.flux));

  // On another partition (a 1-rank substrate on every rank) the same growths and steps give the
  // same field to solver tolerance: the partition does not change the physics.
  Substrate alone(radiating_part(), MPI_COMM_SELF);
  {
    const ArchiveReader in(file);
    alone.read_checkpoint(in, "fem");
  }
  for (int n = at; n < steps; ++n)
    growth_step(alone, n);
  const auto a = alone.temperature_at(everywhere), b = run.temperature_at(everywhere);
  for (std::size_t k = 0; k < a.size(); ++k)
    ASSERT_NEAR(a[k], b[k], 1e-7) << "point " << k;
  EXPECT_NEAR(alone.account().heat_in.activated, x.heat_in.activated, 1e-12 * x.heat_in.activated);

  // Another part, or none, is refused.
  const auto refused = [&](const SubstrateSettings& s, const std::string& needle) {
    Substrate other(s, MPI_COMM_WORLD);
    try {
      const ArchiveReader in(file);
      other.read_checkpoint(in, "fem");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(other.part_layers_grown(), 0u);
  };
  SubstrateSettings shifted = radiating_part();
  shifted.part->x0          = 0.5e-3;
  refused(shifted, "footprint");
  SubstrateSettings taller = radiating_part(); // another mesh: found by its cells
  taller.part->layers      = 4;
  refused(taller, "n_cells");
  SubstrateSettings none = radiating_part();
  none.part.reset();
  refused(none, "n_cells");
  SubstrateSettings softer = radiating_part(); // the same mesh, another material
  softer.materials.push_back(material("other", 1, 1000, 1000));
  softer.part->material = "other";
  refused(softer, "growth/material");
}

} // namespace

int main(int argc, char** argv) {
  pulvis::fem::ParallelSession session(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
