#pragma once
/// @file settings.hpp
/// @brief Plain parameter structs of the substrate heat model (no deal.II in here).
///
/// The substrate is the build plate plus the previously fused part embedded below the powder.
/// Its temperature T(x, t) [K] obeys the transient heat equation
/// @f[ \rho c \,\partial_t T = \nabla\cdot(k \nabla T) + q \quad\text{in } \Omega, @f]
/// with piecewise constant material properties (conductivity k [W/(m K)], density ρ [kg/m³],
/// specific heat c [J/(kg K)]) chosen per cell by material id, perfect thermal contact between
/// materials (T and k ∂T/∂n continuous), and per boundary part one of
/// - Dirichlet: T = T_D(t), T_D constant or piecewise linear in time (a heater);
/// - natural: -k ∂T/∂n (outward) = -q_in - h (T_gas - T) - ε σ (T_bg⁴ - T⁴), i.e. any sum of a
///   prescribed inflowing flux q_in [W/m²], convection (h [W/(m² K)], T_gas [K]) and grey-body
///   radiation (emissivity ε, background temperature T_bg [K], σ the Stefan–Boltzmann constant);
///   with none of them the boundary is insulated;
/// - coupled: a natural boundary that also receives point heat deposits (joules at points) from
///   the particle model and reports its temperature there.
///
/// These structs are filled by read_substrate() (scene_reader.hpp) or directly by tests and
/// callers; Substrate (substrate.hpp) and HeatSolver (heat_solver.hpp) take them as const&.
/// All values are SI.

#include "base/vec3.hpp"

#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pulvis::fem {

/// Stefan–Boltzmann constant σ [W/(m² K⁴)] (CODATA 2018, exact).
inline constexpr double kStefanBoltzmann = 5.670374419e-8;

/// A homogeneous isotropic solid.
struct Material {
  std::string name;
  double      conductivity  = 0; ///< k [W/(m K)]
  double      density       = 0; ///< ρ [kg/m³]
  double      heat_capacity = 0; ///< c [J/(kg K)]
  /// Initial temperature of this material [K]; NaN: SubstrateSettings::initial_temperature.
  double initial_temperature = std::numeric_limits<double>::quiet_NaN();

  [[nodiscard]] double volumetric_heat_capacity() const { return density * heat_capacity; }
  /// Thermal diffusivity α = k/(ρc) [m²/s].
  [[nodiscard]] double diffusivity() const { return conductivity / volumetric_heat_capacity(); }
  /// Thermal effusivity e = √(kρc) [W s^½/(m² K)].
  [[nodiscard]] double effusivity() const;
};

/// An axis-aligned box whose cells (by cell centre) get `material` (e.g. the fused part).
struct MaterialBlock {
  std::string material;
  Vec3        lower, upper; ///< m; in 2D only x and y are used
};

/// Where the mesh comes from.
enum class MeshSource { boxes, gmsh };

/// The substrate mesh. Boxes: a subdivided rectangle/box [lower, upper] with `cells` cells per
/// axis, material `material` everywhere except in `blocks` (later blocks win), boundary ids
/// 0..2·dim−1 for x_min, x_max, y_min, y_max, z_min, z_max. Gmsh: a .msh file whose physical
/// volume (surface in 2D) tags map to materials through `gmsh_materials` and whose physical
/// surface (line) tags are the boundary ids.
struct MeshSettings {
  MeshSource                 source = MeshSource::boxes;
  Vec3                       lower, upper;
  std::array<unsigned, 3>    cells{1, 1, 1};
  std::string                material;
  std::vector<MaterialBlock> blocks;
  std::filesystem::path      gmsh_file;
  std::map<int, std::string> gmsh_materials; ///< physical tag → material name
  unsigned                   global_refinements = 0;
  /// Refinement towards the top surface (largest last coordinate): at level l = 1..levels the
  /// cells whose centre lies within top_refinement_depth · 2^{1−l} of the top are halved.
  unsigned top_refinement_levels = 0;
  double   top_refinement_depth  = 0; ///< m
};

/// About how many cells the mesh will have once refined, from `base_cells` before refinement
/// (nx·ny·nz for boxes, the file's cells for Gmsh): ×8 per global refinement, and at top level l
/// the share of the thickness within depth·2^{1−l} of the top ×8 again. An estimate (the real
/// count rounds to whole cell layers), made before anything is built.
[[nodiscard]] double estimated_cells(const MeshSettings& m, double base_cells, double thickness);

/// About how many bytes the substrate needs for `cells` cells of degree `degree` (matrices,
/// AMG hierarchy, vectors): 4.5 kB per Q1 unknown, measured on cases/plate_heatup (refinements
/// 1 and 2: 235 and 592 MB for 12 921 and 93 697 unknowns), Q2 rows ~4.6x as full.
[[nodiscard]] double estimated_substrate_bytes(double cells, unsigned degree);

/// Throws InputError (through `fail(what)`) when the estimate exceeds the machine's memory.
void refuse_oversized_substrate(double cells, unsigned degree, const std::string& where);

/// Temperature as a function of time: piecewise linear through (times[i], values[i]), constant
/// before the first and after the last point. One point: a constant.
struct Schedule {
  std::vector<double>  times;
  std::vector<double>  values;
  [[nodiscard]] double at(double t) const;
};

/// The condition on a set of boundary parts, named by face (boxes) or by id (Gmsh).
struct BoundaryCondition {
  std::vector<std::string> faces; ///< x_min x_max y_min y_max z_min z_max (bottom, top)
  std::vector<unsigned>    ids;   ///< explicit boundary ids
  bool                     dirichlet = false;
  Schedule                 temperature;                ///< T_D(t) [K] when dirichlet
  double                   flux                   = 0; ///< q_in [W/m²], positive into the body
  double                   convection_h           = 0; ///< h [W/(m² K)]
  double                   gas_temperature        = 0; ///< T_gas [K]
  double                   emissivity             = 0; ///< ε in [0, 1]
  double                   background_temperature = 0; ///< T_bg [K]
  bool                     coupled = false; ///< receives deposits from the particles (top surface)
};

/// A part grown above the plate's top, layer by layer (a build): the box mesh is extended upward
/// over the whole plate by `layers` cell layers of height `layer_height`; these cells start
/// inactive (FE_Nothing: no dofs) and the cells over the footprint [x0,x1]x[y0,y1] become active,
/// one cell layer per grow_part() call, with material `material`.
///
/// Boxes in 3D only. The lateral mesh lines include the footprint's edges: the plate's cells per
/// axis are shared out over [lower, x0], [x0, x1], [x1, upper] in proportion to their lengths,
/// at least one to each non-empty interval (so a short interval may add one to the count).
/// global_refinements refine the plate and the extension alike (a grown layer is then 2^r cell
/// layers); top_refinement_levels is refused with a part: it would refine the mesh's top (the
/// inactive extension), and refining the plate's top instead makes hanging nodes on the faces
/// between active and inactive cells, which deal.II's FE_Nothing supports only partly. The
/// plate's faces keep their boundary ids (x_min .. z_min, and z_max's condition for the active
/// top, see HeatSolver); the extension's outer faces get id 2·dim (kGrowthBoundaryId), which no
/// condition may name: the part's sides are insulated.
struct PartGrowth {
  double      x0 = 0, x1 = 0, y0 = 0, y1 = 0; ///< footprint [m]
  unsigned    layers       = 0;               ///< cell layers above the plate
  double      layer_height = 0;               ///< nominal height of each [m]
  std::string material;                       ///< a name in SubstrateSettings::materials
};

/// Everything the substrate model needs.
struct SubstrateSettings {
  MeshSettings                   mesh;
  std::vector<Material>          materials;
  std::vector<BoundaryCondition> boundaries;                   ///< parts not named are insulated
  double                         initial_temperature = 293.15; ///< K
  unsigned                       degree              = 1;      ///< 1: Q1, 2: Q2
  double                         theta     = 1.0; ///< 1 backward Euler, 0.5 Crank–Nicolson
  double                         time_step = 0;   ///< s; 0: the caller gives each step
  /// Row-sum (Gauss–Lobatto) lumped heat-capacity matrix: no over/undershoots next to steep
  /// fronts and point deposits at small steps (consistent mass violates the discrete maximum
  /// principle for Δt ≲ ρc h²/k); the stored energy and its account are unchanged.
  bool   lumped_mass      = false;
  double output_interval  = 0;     ///< s between .vtu snapshots of the runner; 0: end/20
  double solver_tolerance = 1e-12; ///< CG, relative to the first residual of a step
  /// CG's preconditioner. Jacobi suits a mass-dominated system (every cell's Fourier number
  /// θΔt k/(ρc h²) small: CG then converges in a few tens of iterations, and costs a fraction of
  /// one AMG V-cycle each); algebraic multigrid (BoomerAMG) suits large steps on fine meshes.
  /// automatic: Jacobi while the largest cell Fourier number is at most kJacobiFourierLimit.
  enum class Preconditioner { automatic, amg, jacobi };
  Preconditioner          preconditioner      = Preconditioner::automatic;
  static constexpr double kJacobiFourierLimit = 1.0;
  double                  newton_tolerance    = 1e-10; ///< max |δT| / max |T| ends the Newton loop
  unsigned                max_newton_iterations = 25;
  /// A part grown above the plate by HeatSolver::grow_part (none: the plate alone).
  std::optional<PartGrowth> part;

  /// Index of a material by name, or throws InputError.
  [[nodiscard]] unsigned material_index(const std::string& name) const;
};

/// Heat into the body over some interval, by route [J]. Positive: into the substrate.
struct EnergyTerms {
  double dirichlet  = 0; ///< reaction heat through Dirichlet parts (variationally consistent)
  double flux       = 0; ///< prescribed flux
  double convection = 0;
  double radiation  = 0;
  double source     = 0; ///< volumetric source q
  double deposited  = 0; ///< point deposits
  double activated  = 0; ///< ∫ρcT of the cells activated by grow_part (the new layers' heat)
  [[nodiscard]] double total() const {
    return dirichlet + flux + convection + radiation + source + deposited + activated;
  }
  EnergyTerms& operator+=(const EnergyTerms& o);
};

/// The energy account: ΔE = ∫ρc (T − T_start) dx against the heat that came in.
struct EnergyAccount {
  double      stored_energy = 0;      ///< ∫ρc T dx now [J] (relative to 0 K)
  double      stored_change = 0;      ///< since the start [J]
  EnergyTerms heat_in;                ///< since the start [J]
  double      imbalance          = 0; ///< stored_change − heat_in.total() [J]
  double      step_stored_change = 0; ///< over the last step [J]
  EnergyTerms step_heat_in;           ///< over the last step [J]
  double      step_imbalance = 0;     ///< [J]
};

/// How the substrate's linear systems were solved, over the run so far.
struct SolverStats {
  std::string   preconditioner;    ///< "jacobi" or "amg" (the last one chosen)
  double        max_fourier   = 0; ///< largest cell θΔt k/(ρc h²) of the last matrix
  unsigned long setups        = 0; ///< matrices assembled and preconditioned
  unsigned long linear_solves = 0; ///< CG solves
  unsigned long cg_iterations = 0; ///< summed over the solves
};

/// Facts about a set-up substrate (for `pulvis check` and the coupling).
struct SubstrateInfo {
  unsigned long n_dofs         = 0;
  unsigned long n_cells        = 0;
  double        top_mesh_size  = 0; ///< largest edge length of a top-surface face [m]
  double        thickness      = 0; ///< extent of the active body along the last axis [m]
  double        diffusion_time = 0; ///< L²/α of the plate material (L the thickness) [s]
  unsigned      n_ranks        = 1;
  Vec3          lower; ///< the active body's bounding box [m] (z = 0 in 2D): the mesh's, but
  Vec3          upper; ///< upper.z the grown part's top (PartGrowth)
  double        plate_top = 0; ///< the plate's top (largest last coordinate), unchanged by growth
};

} // namespace pulvis::fem
