#pragma once
/// @file heat_integrator.hpp
/// @brief Time integration of particle temperatures, and the energy ledger.
///
/// The force loop records every conducting contact of the step as a thermal link (two owned
/// particles, or a particle and a wall, with its conductance H). advance() then integrates
///   C_i dT_i/dt = sum_links H (T_other - T_i) + h A (T_gas - T_i) + eps sigma A (T_bg^4 - T_i^4)
/// explicitly over the step. Each link moves the same joules out of one body and into the other,
/// so particle-particle exchange conserves energy exactly (to round-off). Stability for any
/// mechanical step: the step is split into n sub-steps of at most half the shortest time constant
/// tau = min_i C_i / (sum H + h A + 4 eps sigma A T^3). Gershgorin bounds the eigenvalues of the
/// network by 2 / tau, so a sub-step <= tau / 2 keeps every forward-Euler factor in [0, 1]: each
/// mode decays monotonically, with no overshoot past the common temperature (<= tau would only
/// keep it bounded: two equal spheres would swap temperatures). In practice tau (ms to s) is
/// orders of magnitude above the mechanical step (ns to us), so n = 1.
///
/// A clump has one temperature: its sub-spheres' links, wall links and exposed surfaces all feed
/// the body's balance C_b dT_b/dt = sum over its sub-spheres: each sub-step adds the rates of a
/// body's sub-spheres into Q_b and raises all of them by ds Q_b / C_b (they start equal and stay
/// bitwise equal; sum C_i T_i changes by ds Q_b to round-off); tau is then the body's C_b over the
/// body's summed conductances.

#include "dem/heat/heat.hpp"
#include "dem/particles/particles.hpp"
#include "dem/walls/wall.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace pulvis::dem {

struct ThermalLink {
  /// Left unset: the pair kernel sizes its links ahead of a block of contacts and writes them in
  /// place (a value-initialising resize would write every slot twice).
  ThermalLink() {} // NOLINT(modernize-use-equals-default): `= default` would zero on resize
  ThermalLink(std::uint32_t i_, std::uint32_t j_, double h_) : i(i_), j(j_), h(h_) {}
  std::uint32_t i, j; ///< owned particle indices
  double        h;    ///< conductance [W/K]
};

struct WallThermalLink {
  std::uint32_t i;      ///< owned particle
  std::uint32_t wall;   ///< wall index
  double        h;      ///< conductance [W/K]
  double        t_wall; ///< wall temperature at the contact [K]
  Vec3          point;  ///< contact point, world frame
};

/// Where the particles' thermal energy came from and went. Energies in J, cumulative.
struct HeatLedger {
  double              reference_temperature = 0; ///< T_ref of the stored energy sum C (T - T_ref)
  double              stored_initial        = 0;
  std::vector<double> wall_in; ///< heat into the powder per wall
  double              convection_in = 0, radiation_in = 0;
  double              removed_out = 0; ///< carried away by particles leaving the run
  double              turnover    = 0; ///< sum of |every exchange|

  /// sum C_i (T_i - T_ref) over owned particles.
  [[nodiscard]] double stored(const ParticleStore& p) const;
  [[nodiscard]] double net_in() const;
  /// |stored change - net heat in| / turnover (0 before anything was exchanged).
  [[nodiscard]] double imbalance(const ParticleStore& p) const;
};

/// The per-particle sums the pair kernel adds its links into as it records them (one pass over
/// the links fewer; HeatIntegrator::begin_pair_sums).
struct PairHeatSums {
  double* rate        = nullptr; ///< sum of H (T_other - T_i) [W], per owned particle
  double* conductance = nullptr; ///< sum of H [W/K]
  double  turnover    = 0;       ///< sum of |H (T_j - T_i)| over the links [W]
  /// The halo copies' entries were sent to their owners already (with the forces: Halo::
  /// fold_forces), so advance() does not fold them again.
  bool folded = false;
};

/// What the heat balance needs from a decomposition over ranks (dem/parallel/halo.hpp): links to
/// halo copies put their rates into entries past n_local, which fold() sends to the owners.
class HeatExchange {
public:
  virtual ~HeatExchange() = default;
  /// Adds the halo copies' entries of `rate` (and `conductance` if not null) to their owners'.
  virtual void fold_heat(const ParticleStore& p, double* rate, double* conductance) = 0;
  /// The owners' temperatures into their halo copies.
  virtual void refresh_temperatures(ParticleStore& p) = 0;
  /// The largest of the ranks' values.
  [[nodiscard]] virtual double max(double local) const = 0;
};

class HeatIntegrator {
public:
  /// The decomposition the links cross (nullptr: every link's particles are here).
  void set_exchange(HeatExchange* exchange) { exchange_ = exchange; }
  /// Links of the current step, filled by the solver's force loops when the step records them
  /// (wants_links, a thermal record, Solver::keep_links); empty otherwise.
  std::vector<ThermalLink>     links;
  std::vector<WallThermalLink> wall_links;

  /// Zeroed sums for the n owned particles of this step, for the pair kernel to add its links
  /// into; advance(p, walls, ...) of the same step starts from them instead of a pass over
  /// `links` (the solver calls both each step). The replay's advance does not use them.
  PairHeatSums& begin_pair_sums(std::size_t n);
  /// This step's sums (after begin_pair_sums).
  [[nodiscard]] PairHeatSums& pair_sums() { return pair_sums_; }
  /// Advances temperatures over dt with the links of the step; walls receive their heat
  /// (Wall::heat) and the ledger its entries. `make_links`: given when the step's pair pass did
  /// not record its links (`links` is empty); called to make them if the step needs sub-steps.
  void advance(ParticleStore& p, std::vector<Wall>& walls, const HeatSettings& s, double dt,
               HeatLedger& ledger, const std::function<void()>& make_links = {});
  /// Whether a step of dt should record its links ahead: sub-steps begin where 2 dt exceeds the
  /// shortest time constant, and the links are recorded from a factor 2 before (the last step's
  /// constant; a step that needs them all the same makes them afterwards, see advance()).
  [[nodiscard]] bool wants_links(double dt) const { return substeps_ > 1 || tau_min_ < 4 * dt; }
  /// The same with given links and wall heat records (indexed by wall): for a thermal replay.
  void advance(ParticleStore& p, std::span<const ThermalLink> links,
               std::span<const WallThermalLink> wall_links, std::span<WallHeat* const> wall_heat,
               const HeatSettings& s, double dt, HeatLedger& ledger);
  /// Shortest thermal time constant seen in the last advance() [s], and its sub-steps.
  [[nodiscard]] double shortest_time_constant() const { return tau_min_; }
  [[nodiscard]] int    substeps() const { return substeps_; }
  /// Sets what the last advance() reports (a restart: the checkpoint's values).
  void set_last_step(double shortest_time_constant, int substeps) {
    tau_min_  = shortest_time_constant;
    substeps_ = substeps;
  }

private:
  /// Both advance()s; `summed`: q_ and g_ hold the links' sums of begin_pair_sums already.
  void integrate(ParticleStore& p, std::span<const ThermalLink> links,
                 std::span<const WallThermalLink> wall_links, std::span<WallHeat* const> wall_heat,
                 const HeatSettings& s, double dt, HeatLedger& ledger, bool summed,
                 const std::function<void()>& make_links = {});

  std::vector<double>    q_, g_;
  PairHeatSums           pair_sums_;                 // filled by the pair kernel this step
  std::vector<double>    body_ct_, body_c_, body_g_; // clumps: per-body rate, 1/C, conductance
  std::vector<WallHeat*> wall_heat_;                 // &walls[k].heat of the solver's walls
  double                 tau_min_  = 0;
  int                    substeps_ = 1;
  HeatExchange*          exchange_ = nullptr;
};

/// Exposed surface of particle i [m^2]: a sphere's 4 pi r^2, or the part of a clump's sub-sphere
/// outside the body's other sub-spheres (the parts sum to the union's surface).
[[nodiscard]] inline double exposed_area(const ParticleStore& p, std::size_t i) {
  return p.area.empty() ? 4 * std::numbers::pi * p.radius[i] * p.radius[i] : p.area[i];
}

} // namespace pulvis::dem
