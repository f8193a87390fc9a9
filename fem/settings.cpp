#include "fem/settings.hpp"

#include "base/error.hpp"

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
  return *this;
}

} // namespace pulvis::fem
