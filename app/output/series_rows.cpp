#include "app/output/series_rows.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::app {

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
  // Over every rank of a decomposition (collective), so that the rows do not depend on it.
  const auto          e = s.energies();
  const auto          t = s.totals();
  const double        n = double(t.particles);
  std::vector<double> r{s.time(),
                        double(s.steps()),
                        phase == Phase::settle ? 0.0 : 1.0,
                        n,
                        double(t.contacts),
                        e.translational,
                        e.rotational,
                        n > 0 ? e.kinetic() / n : 0.0,
                        t.max_overlap_fraction,
                        double(t.removed),
                        e.gravitational,
                        e.elastic};
  for (const auto& f : t.wall_force) {
    r.push_back(f.x);
    r.push_back(f.y);
    r.push_back(f.z);
  }
  if (s.has_heat()) {
    r.push_back(t.temperature_mean);
    r.push_back(t.temperature_min);
    r.push_back(t.temperature_max);
    for (std::size_t k = 0; k < s.walls().size(); ++k)
      r.push_back(k < t.ledger.wall_in.size() ? t.ledger.wall_in[k] : 0.0);
    r.push_back(t.ledger.convection_in);
    r.push_back(t.ledger.radiation_in);
    r.push_back(t.ledger.removed_out);
    r.push_back(t.stored - t.ledger.stored_initial);
    r.push_back(t.imbalance);
  }
  return r;
}

double kinetic_per_particle(const dem::SolverTotals& t) {
  return t.n_free ? t.kinetic_free / double(t.n_free) : 0.0;
}

} // namespace pulvis::app
