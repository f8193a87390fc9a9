#include "dem/heat_integrator.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::dem {

double HeatLedger::stored(const ParticleStore& p) const {
  double e = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    e += p.heat_capacity[i] * (p.temperature[i] - reference_temperature);
  return e;
}

double HeatLedger::net_in() const {
  double in = convection_in + radiation_in - removed_out;
  for (double w : wall_in) in += w;
  return in;
}

double HeatLedger::imbalance(const ParticleStore& p) const {
  if (turnover <= 0) return 0;
  return std::abs(stored(p) - stored_initial - net_in()) / turnover;
}

void HeatIntegrator::advance(ParticleStore& p, std::vector<Wall>& walls, const HeatSettings& s,
                             double dt, HeatLedger& ledger) {
  const std::size_t n = p.n_local;
  q_.assign(n, 0.0);
  g_.assign(n, 0.0);
  if (ledger.wall_in.size() != walls.size()) ledger.wall_in.assign(walls.size(), 0.0);

  // Conductance sums (linearised convection and radiation included) -> stable sub-step.
  for (const auto& l : links) {
    g_[l.i] += l.h;
    g_[l.j] += l.h;
  }
  for (const auto& l : wall_links) g_[l.i] += l.h;
  auto h_conv = [&](std::size_t i) {
    return s.ranz_marshall ? ranz_marshall_h(2 * p.radius[i], s.gas_conductivity, s.gas_density,
                                             s.gas_viscosity, s.gas_heat_capacity,
                                             norm(s.gas_velocity - p.v[i]))
                           : s.h;
  };
  auto emissivity = [&](std::size_t i) { return s.emissivity_by_material[p.material[i]]; };
  tau_min_ = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    double g = g_[i];
    if (s.convection || s.radiation) {
      const double area = exposed_area(p, i);
      if (s.convection) g += h_conv(i) * area;
      if (s.radiation) {
        // Linearised: d/dT of eps sigma A T^4 at the larger of the two temperatures.
        const double t = std::max(p.temperature[i], s.background_temperature);
        g += 4 * emissivity(i) * kStefanBoltzmann * area * t * t * t;
      }
    }
    if (g > 0) tau_min_ = std::min(tau_min_, p.heat_capacity[i] / g);
  }
  substeps_       = std::isfinite(tau_min_) ? std::max(1, int(std::ceil(dt / tau_min_))) : 1;
  const double ds = dt / substeps_;

  for (int sub = 0; sub < substeps_; ++sub) {
    std::fill(q_.begin(), q_.end(), 0.0);
    for (const auto& l : links) {
      const double q = l.h * (p.temperature[l.j] - p.temperature[l.i]) * ds;
      q_[l.i] += q;
      q_[l.j] -= q;
      ledger.turnover += std::abs(q);
    }
    for (const auto& l : wall_links) {
      const double q = l.h * (l.t_wall - p.temperature[l.i]) * ds;
      q_[l.i] += q;
      walls[l.wall].deposit(l.i, l.point, q);
      ledger.wall_in[l.wall] += q;
      ledger.turnover += std::abs(q);
    }
    if (s.convection || s.radiation)
      for (std::size_t i = 0; i < n; ++i) {
        const double area = exposed_area(p, i);
        if (s.convection) {
          const double q = h_conv(i) * area * (s.gas_temperature - p.temperature[i]) * ds;
          q_[i] += q;
          ledger.convection_in += q;
          ledger.turnover += std::abs(q);
        }
        if (s.radiation) {
          const double q = radiation_power(emissivity(i), area,
                                           p.temperature[i], s.background_temperature) * ds;
          q_[i] += q;
          ledger.radiation_in += q;
          ledger.turnover += std::abs(q);
        }
      }
    for (std::size_t i = 0; i < n; ++i) p.temperature[i] += q_[i] / p.heat_capacity[i];
  }
}

} // namespace pulvis::dem
