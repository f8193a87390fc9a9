#include "dem/heat/heat_integrator.hpp"

#include "base/error.hpp"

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
  for (double w : wall_in)
    in += w;
  return in;
}

double HeatLedger::imbalance(const ParticleStore& p) const {
  if (turnover <= 0)
    return 0;
  return std::abs(stored(p) - stored_initial - net_in()) / turnover;
}

PairHeatSums& HeatIntegrator::begin_pair_sums(std::size_t n) {
  q_.assign(n, 0.0);
  g_.assign(n, 0.0);
  pair_sums_ = {q_.data(), g_.data(), 0.0};
  return pair_sums_;
}

void HeatIntegrator::advance(ParticleStore& p, std::vector<Wall>& walls, const HeatSettings& s,
                             double dt, HeatLedger& ledger,
                             const std::function<void()>& make_links) {
  wall_heat_.clear(); // rebuilt each step: a copied solver must not point at another's walls
  for (auto& w : walls)
    wall_heat_.push_back(&w.heat);
  // The solver's force loop summed this step's links (begin_pair_sums, from compute_forces).
  integrate(p, links, wall_links, wall_heat_, s, dt, ledger, true, make_links);
}

void HeatIntegrator::advance(ParticleStore& p, std::span<const ThermalLink> step_links,
                             std::span<const WallThermalLink> step_wall_links,
                             std::span<WallHeat* const> wall_heat, const HeatSettings& s, double dt,
                             HeatLedger& ledger) {
  integrate(p, step_links, step_wall_links, wall_heat, s, dt, ledger, false);
}

void HeatIntegrator::integrate(ParticleStore& p, std::span<const ThermalLink> step_links,
                               std::span<const WallThermalLink> step_wall_links,
                               std::span<WallHeat* const> wall_heat, const HeatSettings& s,
                               double dt, HeatLedger& ledger, bool summed,
                               const std::function<void()>& make_links) {
  const std::size_t n = p.n_local;
  PULVIS_ASSERT(!summed || (q_.size() == n + p.n_remote && g_.size() == n + p.n_remote),
                "heat: the pair sums are for {} particles, the step has {}", q_.size(), n);
  if (ledger.wall_in.size() != wall_heat.size())
    ledger.wall_in.assign(wall_heat.size(), 0.0);
  auto h_conv = [&](std::size_t i) {
    return s.ranz_marshall ? ranz_marshall_h(2 * p.radius[i], s.gas_conductivity, s.gas_density,
                                             s.gas_viscosity, s.gas_heat_capacity,
                                             norm(s.gas_velocity - p.v[i]))
                           : s.h;
  };
  auto emissivity = [&](std::size_t i) { return s.emissivity_by_material[p.material[i]]; };

  // Heat rates [W] into every particle from the current temperatures, and (first pass only) the
  // conductance sums g_i that bound the stable step. Ledger entries are rates too, applied with
  // the step that uses them.
  struct Rates {
    double convection = 0, radiation = 0, turnover = 0;
  };
  // summed: the first pass finds the links' sums made by the pair kernel (begin_pair_sums): the
  // same sums of the same links at the same temperatures, in another order (round-off apart).
  auto fluxes = [&](bool conductances) {
    Rates r;
    if (conductances && summed) {
      r.turnover = pair_sums_.turnover;
    } else {
      std::fill(q_.begin(), q_.end(), 0.0);
      if (conductances)
        std::fill(g_.begin(), g_.end(), 0.0);
      for (const auto& l : step_links) {
        const double q = l.h * (p.temperature[l.j] - p.temperature[l.i]);
        q_[l.i] += q;
        q_[l.j] -= q;
        if (conductances) {
          g_[l.i] += l.h;
          g_[l.j] += l.h;
        }
        r.turnover += std::abs(q);
      }
    }
    for (const auto& l : step_wall_links) {
      q_[l.i] += l.h * (l.t_wall - p.temperature[l.i]);
      if (conductances)
        g_[l.i] += l.h;
    }
    if (s.convection || s.radiation)
      for (std::size_t i = 0; i < n; ++i) {
        // i's sums in locals, stored once: q_ could alias the particle arrays for the compiler,
        // and two read-modify-writes of q_[i] per particle were a chain through memory (half
        // of this function's time in the heated-plate case).
        const double area = exposed_area(p, i), t_i = p.temperature[i];
        double       qi = 0, gi = 0;
        if (s.convection) {
          const double h = h_conv(i) * area;
          const double q = h * (s.gas_temperature - t_i);
          qi += q;
          r.convection += q;
          r.turnover += std::abs(q);
          gi += h;
        }
        if (s.radiation) {
          const double eps = emissivity(i);
          const double q   = radiation_power(eps, area, t_i, s.background_temperature);
          qi += q;
          r.radiation += q;
          r.turnover += std::abs(q);
          // Linearised: d/dT of eps sigma A T^4 at the larger of the two temperatures.
          const double t = std::max(t_i, s.background_temperature);
          gi += 4 * eps * kStefanBoltzmann * area * t * t * t;
        }
        q_[i] += qi;
        if (conductances)
          g_[i] += gi;
      }
    return r;
  };
  // Clumps: one temperature per body, the capacity-weighted mean of its sub-spheres'.
  std::size_t n_bodies = 0;
  if (p.has_clumps())
    for (std::size_t i = 0; i < n; ++i)
      if (p.body[i] != ParticleStore::kFree)
        n_bodies = std::max<std::size_t>(n_bodies, p.body[i] + 1);
  // A body's sub-spheres share T_b; their rates add into the body's, T_b += ds Q_b / C_b, the
  // same increment for each (so they stay bitwise equal). body_c_ holds 1/C_b (set below with the
  // time constants; capacities do not change here), body_ct_ the rate Q_b.
  auto update_temperatures = [&](double ds) {
    if (n_bodies == 0) {
      for (std::size_t i = 0; i < n; ++i)
        p.temperature[i] += q_[i] * ds * p.inv_heat_capacity[i];
      return;
    }
    body_ct_.assign(n_bodies, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto b = p.body[i];
      if (b == ParticleStore::kFree)
        p.temperature[i] += q_[i] * ds * p.inv_heat_capacity[i];
      else
        body_ct_[b] += q_[i];
    }
    for (std::size_t i = 0; i < n; ++i)
      if (const auto b = p.body[i]; b != ParticleStore::kFree)
        p.temperature[i] += body_ct_[b] * ds * body_c_[b];
  };
  // Applies the rates over ds: temperatures, wall deposits and the ledger.
  auto apply = [&](const Rates& r, double ds) {
    for (const auto& l : step_wall_links) {
      const double q = l.h * (l.t_wall - p.temperature[l.i]) * ds;
      wall_heat[l.wall]->add(l.i, l.point, q);
      ledger.wall_in[l.wall] += q;
      ledger.turnover += std::abs(q);
    }
    ledger.convection_in += r.convection * ds;
    ledger.radiation_in += r.radiation * ds;
    ledger.turnover += r.turnover * ds;
    update_temperatures(ds);
  };

  if (!summed) { // links to halo copies sum into their entries past n_local (fold_heat)
    q_.resize(n + p.n_remote);
    g_.resize(n + p.n_remote);
  }
  const Rates first = fluxes(true);
  // Links to halo copies: their rates and conductances to the owners' ranks (unless the pair
  // sums went with the forces).
  if (exchange_ && !(summed && pair_sums_.folded))
    exchange_->fold_heat(p, q_.data(), g_.data());
  // Sub-steps of at most tau_min / 2, tau_i = C_i / g_i: Gershgorin bounds the eigenvalues of
  // C^-1 L by 2 / tau_min, so ds <= tau_min / 2 keeps every Euler factor 1 - ds lambda in [0, 1]
  // (monotone decay, no overshoot). ds <= tau_min would only keep it in [-1, 1]: two equal spheres
  // would swap temperatures. The usual case, dt far below, costs one comparison per particle.
  double c_min = 1, g_min = 0; // tau_min = c_min / g_min, compared without dividing
  if (n_bodies == 0) {
    // The largest rate 1/tau_i = g_i / C_i (so c_min stays 1), in four partial maxima: one
    // running select would be a chain through every particle (it was half of this function).
    double      rate[4] = {0, 0, 0, 0};
    std::size_t i       = 0;
    for (; i + 4 <= n; i += 4)
      for (int k = 0; k < 4; ++k)
        rate[k] = std::max(rate[k], g_[i + k] * p.inv_heat_capacity[i + k]);
    for (; i < n; ++i)
      rate[0] = std::max(rate[0], g_[i] * p.inv_heat_capacity[i]);
    g_min = std::max({rate[0], rate[1], rate[2], rate[3]});
  } else { // a clump's time constant is its body's: C_b over the sum of its conductances
    body_c_.assign(n_bodies, 0.0);
    body_g_.assign(n_bodies, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto b = p.body[i];
      if (b == ParticleStore::kFree) {
        if (g_[i] * c_min > g_min * p.heat_capacity[i])
          c_min = p.heat_capacity[i], g_min = g_[i];
        continue;
      }
      body_c_[b] += p.heat_capacity[i];
      body_g_[b] += g_[i];
    }
    for (std::size_t b = 0; b < n_bodies; ++b) {
      if (body_g_[b] * c_min > g_min * body_c_[b])
        c_min = body_c_[b], g_min = body_g_[b];
      body_c_[b] = 1.0 / body_c_[b];
    }
  }
  if (exchange_) { // one sub-step count on every rank: the links across ranks step together
    g_min = exchange_->max(g_min / c_min);
    c_min = 1;
  }
  tau_min_        = g_min > 0 ? c_min / g_min : INFINITY;
  substeps_       = std::isfinite(tau_min_) ? std::max(1, int(std::ceil(2 * dt / tau_min_))) : 1;
  const double ds = dt / substeps_;
  if (substeps_ > 1 && make_links) { // the sub-steps need the links the pair pass left out
    make_links();
    step_links = links;
  }
  apply(first, ds);
  for (int sub = 1; sub < substeps_; ++sub) {
    if (exchange_)
      exchange_->refresh_temperatures(p);
    const Rates r = fluxes(false);
    if (exchange_)
      exchange_->fold_heat(p, q_.data(), nullptr);
    apply(r, ds);
  }
}

} // namespace pulvis::dem
