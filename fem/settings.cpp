#include "fem/settings.hpp"

#include "base/error.hpp"
#include "base/resources.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::fem {

double Material::effusivity() const {
  return std::sqrt(conductivity * volumetric_heat_capacity());
}

double Schedule::at(double t) const {
  PULVIS_ASSERT(!values.empty() && times.size() == values.size(), "empty schedule");
  if (values.size() == 1 || t <= times.front())
    return values.front();
  if (t >= times.back())
    return values.back();
  const auto   it = std::upper_bound(times.begin(), times.end(), t);
  const auto   i  = static_cast<std::size_t>(it - times.begin());
  const double w  = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return (1.0 - w) * values[i - 1] + w * values[i];
}

unsigned SubstrateSettings::material_index(const std::string& name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name)
      return static_cast<unsigned>(i);
  std::string known;
  for (const auto& m : materials)
    known += (known.empty() ? "" : ", ") + m.name;
  throw InputError(fmt::format("substrate: unknown material '{}' (known: {})", name, known));
}

EnergyTerms& EnergyTerms::operator+=(const EnergyTerms& o) {
  dirichlet += o.dirichlet;
  flux += o.flux;
  convection += o.convection;
  radiation += o.radiation;
  source += o.source;
  deposited += o.deposited;
  activated += o.activated;
  return *this;
}

double estimated_cells(const MeshSettings& m, double base_cells, double thickness) {
  // Volume shares f_1 >= f_2 >= ... of the layers refined at each top level; the share between
  // f_l and f_{l+1} ends at density 8^l.
  const double n     = base_cells * std::pow(8.0, m.global_refinements);
  double       cells = 0, above = 1, density = 1;
  for (unsigned l = 1; l <= m.top_refinement_levels; ++l) {
    const double f =
        thickness > 0 ? std::min(above, m.top_refinement_depth * std::pow(2.0, 1.0 - l) / thickness)
                      : 0;
    cells += n * density * (above - f);
    above = f;
    density *= 8;
  }
  return cells + n * density * above;
}

double estimated_substrate_bytes(double cells, unsigned degree) {
  const double dofs_per_cell = std::pow(double(degree), 3);
  return 1.8e8 + 4.5e3 * (degree == 2 ? 4.6 : 1.0) * dofs_per_cell * cells;
}

void refuse_oversized_substrate(double cells, unsigned degree, const std::string& where) {
  const double need = estimated_substrate_bytes(cells, degree), have = physical_memory_bytes();
  if (have > 0 && need > kMemoryShare * have)
    throw InputError(fmt::format(
        "{}: about {:.3g} cells (Q{}) need about {:.3g} GB of memory; this machine has {:.3g} GB "
        "({:g} % may be planned): fewer cells or refinements",
        where, cells, degree, need / 1e9, have / 1e9, 100 * kMemoryShare));
}

} // namespace pulvis::fem
