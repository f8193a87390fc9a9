#include "coupling/series_rows.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::coupling {

TemperatureStats temperature_stats(const dem::ParticleStore& p) {
  if (p.n_local == 0)
    return {};
  TemperatureStats t{0, INFINITY, -INFINITY};
  for (std::size_t i = 0; i < p.n_local; ++i) {
    t.min = std::min(t.min, p.temperature[i]);
    t.max = std::max(t.max, p.temperature[i]);
    t.mean += p.temperature[i];
  }
  t.mean /= double(p.n_local);
  return t;
}

std::vector<std::string> series_columns(const dem::Solver& s) {
  std::vector<std::string> c{"time",
                             "step",
                             "phase",
                             "particles",
                             "contacts",
                             "ke_translational",
                             "ke_rotational",
                             "ke_per_particle",
                             "max_overlap_fraction",
                             "removed",
                             "pe_gravitational",
                             "pe_elastic"};
  for (const auto& w : s.walls())
    for (const char* k : {"fx", "fy", "fz"})
      c.push_back(w.name() + "_" + k);
  if (s.has_heat()) {
    for (const char* k : {"temperature_mean", "temperature_min", "temperature_max"})
      c.push_back(k);
    for (const auto& w : s.walls())
      c.push_back("heat_from_" + w.name());
    for (const char* k : {"heat_convection", "heat_radiation", "heat_removed", "thermal_energy",
                          "energy_imbalance"})
      c.push_back(k);
  }
  return c;
}

std::vector<double> series_row(const dem::Solver& s, Phase phase) {
  const auto          e = s.energies();
  const double        n = double(s.particles().n_local);
  std::vector<double> r{s.time(),
                        double(s.steps()),
                        phase == Phase::settle ? 0.0 : 1.0,
                        n,
                        double(s.n_contacts()),
                        e.translational,
                        e.rotational,
                        n > 0 ? e.kinetic() / n : 0.0,
                        s.max_overlap_fraction(),
                        double(s.n_removed()),
                        e.gravitational,
                        e.elastic};
  for (const auto& w : s.walls()) {
    r.push_back(w.force.x);
    r.push_back(w.force.y);
    r.push_back(w.force.z);
  }
  if (s.has_heat()) {
    const auto& p = s.particles();
    const auto  t = temperature_stats(p);
    r.push_back(t.mean);
    r.push_back(t.min);
    r.push_back(t.max);
    const auto& ledger = s.heat_ledger();
    for (std::size_t k = 0; k < s.walls().size(); ++k)
      r.push_back(k < ledger.wall_in.size() ? ledger.wall_in[k] : 0.0);
    r.push_back(ledger.convection_in);
    r.push_back(ledger.radiation_in);
    r.push_back(ledger.removed_out);
    r.push_back(ledger.stored(p) - ledger.stored_initial);
    r.push_back(ledger.imbalance(p));
  }
  return r;
}

double kinetic_per_particle(const dem::Solver& s) {
  // A clump is one particle: its translational energy counts once, its sub-spheres' not at all.
  const auto& p = s.particles();
  const auto& b = s.bodies();
  double      k = 0;
  std::size_t n = b.size();
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (!p.is_member(i)) {
      k += 0.5 * p.mass(i) * norm2(p.v[i]);
      ++n;
    }
  for (std::size_t j = 0; j < b.size(); ++j)
    k += 0.5 * b.mass(j) * norm2(b.v[j]);
  return n ? k / double(n) : 0.0;
}

} // namespace pulvis::coupling
