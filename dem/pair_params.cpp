#include "dem/pair_params.hpp"

#include "dem/restitution.hpp"

#include "base/error.hpp"

#include <cmath>
#include <numbers>

namespace pulvis::dem {

double effective_youngs(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

double effective_shear(const Material& a, const Material& b) {
  return 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
}

namespace {
/// A of one material from its own damping spec (reference pair: two equal spheres).
double material_a(const Material& m) {
  if (m.damping.constant_a >= 0) return m.damping.constant_a;
  if (m.damping.restitution <= 0) return 0;
  const double d = m.damping.reference_diameter;
  PULVIS_CHECK(d > 0, "material '{}': a restitution target for hertz_viscoelastic needs a "
                      "reference diameter", m.name);
  const double r_star = d / 4;  // two spheres of radius d/2
  const double mass   = m.density * std::numbers::pi * d * d * d / 6;
  return viscoelastic_constant_for(m.damping.restitution, m.damping.reference_speed,
                                   effective_youngs(m, m), r_star, mass / 2);
}
double restitution_of(const Material& m) {
  return m.damping.restitution > 0 ? m.damping.restitution : 1.0;
}
} // namespace

PairParams mix(const Material& a, const Material& b, NormalLaw law) {
  PairParams p;
  p.e_star      = effective_youngs(a, b);
  p.g_star      = effective_shear(a, b);
  p.mu          = 0.5 * (a.friction + b.friction);
  p.mu_roll     = 0.5 * (a.rolling_friction + b.rolling_friction);
  p.restitution = 0.5 * (restitution_of(a) + restitution_of(b));
  switch (law) {
  case NormalLaw::hertz_viscoelastic: p.a_visc = 0.5 * (material_a(a) + material_a(b)); break;
  case NormalLaw::hertz_restitution:
    // F_d = eta_T sqrt(m* k_eff) xi_dot with k_eff = (3/2) k xi^(1/2); the dimensionless damping of
    // restitution.hpp is eta_T sqrt(3/2).
    p.eta = damping_ratio_for(ElasticExponent::hertz, p.restitution) / std::sqrt(1.5);
    break;
  case NormalLaw::linear:
    PULVIS_CHECK(a.normal_stiffness > 0 && b.normal_stiffness > 0,
                 "the linear contact law needs normal_stiffness for materials '{}' and '{}'",
                 a.name, b.name);
    p.k_n = 1.0 / (1.0 / a.normal_stiffness + 1.0 / b.normal_stiffness);
    p.k_t = p.k_n * 0.5 * (a.tangential_stiffness_ratio + b.tangential_stiffness_ratio);
    p.eta = damping_ratio_for(ElasticExponent::linear, p.restitution);
    break;
  }
  return p;
}

PairTable::PairTable(const std::vector<Material>& materials, NormalLaw law)
    : n_(materials.size()), table_(n_ * n_) {
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = i; j < n_; ++j)
      table_[i * n_ + j] = table_[j * n_ + i] = mix(materials[i], materials[j], law);
}

} // namespace pulvis::dem
