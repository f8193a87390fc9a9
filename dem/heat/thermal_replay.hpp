#pragma once
/// @file thermal_replay.hpp
/// @brief Recording a window of DEM steps so that the particles' heat balance can be integrated
/// again with other wall temperatures, without re-running the mechanics ("thermal replay").
///
/// Over a window the particles' thermal ODE
///   C_i dT_i/dt = sum_links H (T_other - T_i) + sum_wall_links H (T_w(x_c, t) - T_i) + Q_gas +
///   Q_rad
/// depends on the mechanics only through the links of each step (who touches whom, with which
/// conductance H and contact point), the reorderings of the particle arrays at neighbour-list
/// rebuilds (and the particles dropped there), and, for Ranz-Marshall convection, the velocities.
/// The record keeps exactly these, step by step; a replay restores the particles' temperatures,
/// the heat ledger and the walls' heat records of the window's start and calls the same
/// integrator with the recorded inputs, the temperatures of one wall coming from a callback.
/// Replaying with the recorded wall temperatures reproduces the first pass bit for bit.
///
/// Approximation: the mechanics of the window used the first pass's temperatures (E*(T) with
/// softening); a replay changes temperatures, not the contacts. Within one coupling window the
/// temperature changes are small, and the next window's mechanics see the replayed state.
///
/// Memory: one link is 16 bytes, so a window costs about steps x contacts x 16 bytes; bytes()
/// lets the caller refuse a window that would not fit.

#include "dem/heat/heat_integrator.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace pulvis::dem {

class ThermalRecord {
public:
  /// Temperature [K] of the replayed wall at a contact point at time t.
  using WallTemperature = std::function<double(const Vec3& point, double t)>;

  /// Starts a window: keeps the thermal state (of owned particles, the ledger, the walls' heat).
  void begin(const ParticleStore& p, const HeatLedger& ledger, const std::vector<Wall>& walls,
             bool velocities);
  /// The most bytes the record may hold; on_step throws RunError beyond it (default: no limit).
  void set_limit(double bytes) { limit_ = bytes; }
  /// A neighbour-list rebuild: new index k holds old index order[k] (dropped ones are absent).
  void on_rebuild(const std::vector<std::uint32_t>& order);
  /// One step's links, taken when its heat is integrated (time t at the step's end).
  void on_step(const HeatIntegrator& heat, const ParticleStore& p, double t);

  /// Restores the window's start and integrates its steps again; the wall links of wall `wall`
  /// take their temperature from `wall_temperature`, all others the recorded one.
  void replay(ParticleStore& p, std::vector<Wall>& walls, HeatLedger& ledger, HeatIntegrator& heat,
              const HeatSettings& s, double dt, std::uint32_t wall,
              const WallTemperature& wall_temperature);

  [[nodiscard]] std::size_t steps() const { return steps_.size(); }
  [[nodiscard]] std::size_t bytes() const;

private:
  struct Step {
    std::size_t links_end = 0, wall_links_end = 0;
    long        rebuild = -1; ///< index into orders_, or -1
    double      time    = 0;
  };
  // The window's start.
  std::vector<double>        temperature_, heat_capacity_, radius_;
  std::vector<std::uint16_t> material_;
  HeatLedger                 ledger_;
  std::vector<WallHeat>      wall_heat_;
  bool                       velocities_ = false;
  // The steps.
  std::vector<Step>                       steps_;
  std::vector<ThermalLink>                links_;
  std::vector<WallThermalLink>            wall_links_;
  std::vector<Vec3>                       v_; ///< per step, n_local each (Ranz-Marshall)
  std::vector<std::size_t>                v_end_;
  std::vector<std::vector<std::uint32_t>> orders_;
  long                                    pending_rebuild_ = -1;
  double                                  limit_           = INFINITY;
  // Scratch of the replay.
  ParticleStore scratch_;
};

} // namespace pulvis::dem
