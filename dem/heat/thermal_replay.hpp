#pragma once
/// @file thermal_replay.hpp
/// @brief Recording a window of DEM steps so that the particles' heat balance can be integrated
/// again with other wall temperatures, without re-running the mechanics ("thermal replay").
///
/// Over a window the particles' thermal ODE
///   C_i dT_i/dt = sum_links H (T_other - T_i) + sum_wall_links H (T_w(x_c, t) - T_i) + Q_gas +
///   Q_rad
/// depends on the mechanics only through the links of each step (who touches whom, with which
/// conductance H and contact point), the particles each neighbour-list build keeps, drops and
/// orders (and, decomposed over ranks, which rank owns which particle and which copies go where),
/// and, for Ranz-Marshall convection, the velocities. The record keeps exactly these, step by
/// step: at every build the owned particles' ids and thermal constants (C, 1/C, r, material, and
/// for clumps the body and the exposed area) in the build's order, the ids that left the run, and
/// the halo's copy lists. A replay restores the particles' temperatures, the heat ledger and the
/// walls' heat records of the window's start and calls the same integrator with the recorded
/// inputs, the temperatures of one wall coming from a callback; at each recorded build it moves
/// the temperatures by id (those of particles that changed rank go to their new rank in one
/// all-gather), and each step it sends the owners' temperatures to their copies along that
/// build's lists. Replaying with the recorded wall temperatures reproduces the first pass bit for
/// bit, on any rank count.
///
/// Approximation: the mechanics of the window used the first pass's temperatures (E*(T) with
/// softening); a replay changes temperatures, not the contacts. Within one coupling window the
/// temperature changes are small, and the next window's mechanics see the replayed state.
///
/// Memory: one link is 16 bytes, so a window costs about steps x contacts x 16 bytes, and each
/// build about 40 bytes per owned particle; bytes() lets the caller refuse a window that would
/// not fit (decomposed: the sum over the ranks, checked every 16 steps, a collective).

#include "dem/heat/heat_integrator.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace pulvis::dem {

/// What a replay needs from a decomposition over ranks (dem/parallel/halo.hpp): the halo copies
/// of each build of the window, kept where they were made, and collectives.
class ReplayExchange : public HeatExchange {
public:
  /// Keeps the present build's copy lists (the owned particles sent to each rank as copies, the
  /// ghosts received); returns their handle, valid until forget_kept_lists().
  virtual std::size_t keep_lists() = 0;
  /// Kept lists `handle` take the place of the present ones: the messages of
  /// refresh_temperatures() and fold_heat() follow them.
  virtual void use_kept_lists(std::size_t handle) = 0;
  virtual void forget_kept_lists()                = 0;
  /// Bytes the kept lists hold.
  [[nodiscard]] virtual std::size_t kept_bytes() const = 0;
  /// Every rank's `values`, concatenated in rank order, on every rank.
  [[nodiscard]] virtual std::vector<double> all_gather(std::span<const double> values) const = 0;
  [[nodiscard]] virtual double              sum(double local) const                          = 0;
};

class ThermalRecord {
public:
  /// Temperature [K] of the replayed wall at a contact point at time t.
  using WallTemperature = std::function<double(const Vec3& point, double t)>;

  /// Starts a window: keeps the thermal state (of owned particles, the ledger, the walls' heat);
  /// `ranks`: the decomposition the particles are spread over (nullptr: one rank).
  void begin(const ParticleStore& p, const HeatLedger& ledger, const std::vector<Wall>& walls,
             bool velocities, ReplayExchange* ranks = nullptr);
  /// The most bytes the record may hold (over all ranks); on_step throws RunError beyond it
  /// (default: no limit).
  void set_limit(double bytes) { limit_ = bytes; }
  /// A neighbour-list build, after it: `p` in the build's order; `removed`: the ids of the
  /// particles that left the run at it, in their order before the build.
  void on_rebuild(const ParticleStore& p, std::vector<std::uint32_t> removed);
  /// One step's links, taken when its heat is integrated (time t at the step's end).
  void on_step(const HeatIntegrator& heat, const ParticleStore& p, double t);

  /// Restores the window's start and integrates its steps again; the wall links of the walls in
  /// `replayed` (indices) take their temperature from `wall_temperature`, all others the
  /// recorded one. Decomposed:
  /// every rank calls it (collective).
  void replay(ParticleStore& p, std::vector<Wall>& walls, HeatLedger& ledger, HeatIntegrator& heat,
              const HeatSettings& s, double dt, const std::vector<std::uint32_t>& replayed,
              const WallTemperature& wall_temperature);

  [[nodiscard]] std::size_t steps() const { return steps_.size(); }
  /// Bytes this rank's record holds.
  [[nodiscard]] std::size_t bytes() const;

private:
  /// The owned particles of one build, in its order: what a replay needs beside the
  /// temperatures it integrates.
  struct Build {
    std::vector<std::uint32_t> id;
    std::vector<double>        heat_capacity, inv_heat_capacity, radius;
    std::vector<std::uint16_t> material;
    std::vector<std::uint32_t> body; ///< clumps only
    std::vector<double>        area; ///< clumps only
    std::vector<std::uint32_t> removed;
    std::size_t                n_remote = 0;
    std::size_t                lists    = 0; ///< decomposed: the build's copy lists (keep_lists)
    [[nodiscard]] std::size_t  bytes() const;
  };
  struct Step {
    std::size_t links_end = 0, wall_links_end = 0;
    long        build = -1; ///< index into builds_, or -1
    double      time  = 0;
  };
  [[nodiscard]] Build take_build(const ParticleStore& p) const;
  /// The replay's particles from the start state or a build (temperatures moved by id).
  void enter_build(const Build& b, std::vector<Wall>& walls, HeatLedger& ledger);
  /// The replay's particles: build `b`'s constants with these owned temperatures.
  void load(const Build& b, std::vector<double> temperature);
  void check_limit();

  ReplayExchange* ranks_ = nullptr; ///< its messages carry the replay's temperatures
  // The window's start.
  Build                 start_;
  std::vector<double>   temperature_;
  HeatLedger            ledger_;
  std::vector<WallHeat> wall_heat_;
  bool                  velocities_ = false;
  // The steps.
  std::vector<Step>            steps_;
  std::vector<ThermalLink>     links_;
  std::vector<WallThermalLink> wall_links_;
  std::vector<Vec3>            v_; ///< per step, n_local each (Ranz-Marshall)
  std::vector<std::size_t>     v_end_;
  std::vector<Build>           builds_;
  long                         pending_build_ = -1;
  double                       limit_         = INFINITY;
  /// Index by particle id (a table: ids are dense), filled and cleared for each build.
  class IdIndex {
  public:
    static constexpr std::uint32_t kNone = 0xffffffffu;
    void                           index(std::span<const std::uint32_t> ids);
    void                           clear(std::span<const std::uint32_t> ids);
    [[nodiscard]] std::uint32_t    find(std::uint32_t id) const {
         return id < slot_.size() ? slot_[id] : kNone;
    }

  private:
    std::vector<std::uint32_t> slot_;
  };
  // Scratch of the replay.
  ParticleStore scratch_;
  IdIndex       before_, after_;
};

} // namespace pulvis::dem
