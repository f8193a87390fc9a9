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
/// Viscoelastic A of a pair of materials. Given directly: the mean of the given constants.
/// Else from the pair's target restitution (mean of the two targets) at the mean reference speed,
/// for two spheres of the larger reference diameter made of the lighter material, colliding with
/// the pair's E*: A is then a property of the pair, and every other size and speed follows from
/// the physics (physics.md 1.3). A sphere hitting a wall of the same pair dissipates less (its
/// reduced radius and mass are larger): its restitution is ~ that of beta / 2^(1/5).
double pair_a(const Material& a, const Material& b) {
  const bool given_a = a.damping.constant_a >= 0, given_b = b.damping.constant_a >= 0;
  if (given_a && given_b) return 0.5 * (a.damping.constant_a + b.damping.constant_a);
  if (given_a || given_b) return given_a ? a.damping.constant_a : b.damping.constant_a;
  if (a.damping.restitution <= 0 && b.damping.restitution <= 0) return 0;
  const double e = 0.5 * ((a.damping.restitution > 0 ? a.damping.restitution : 1.0) +
                          (b.damping.restitution > 0 ? b.damping.restitution : 1.0));
  const double d = std::max(a.damping.reference_diameter, b.damping.reference_diameter);
  PULVIS_CHECK(d > 0, "materials '{}', '{}': a restitution target for hertz_viscoelastic needs a "
                      "reference diameter", a.name, b.name);
  const double v      = 0.5 * (a.damping.reference_speed + b.damping.reference_speed);
  const double rho    = std::min(a.density, b.density);
  const double mass   = rho * std::numbers::pi * d * d * d / 6;
  return viscoelastic_constant_for(e, v, effective_youngs(a, b), d / 4, mass / 2);
}
double restitution_of(const Material& m) {
  return m.damping.restitution > 0 ? m.damping.restitution : 1.0;
}
} // namespace

PairParams mix(const Material& a, const Material& b, NormalLaw law, const ConductionOptions& heat) {
  PairParams p;
  p.e_star      = effective_youngs(a, b);
  p.g_star      = effective_shear(a, b);
  p.mu          = 0.5 * (a.friction + b.friction);
  p.mu_roll     = 0.5 * (a.rolling_friction + b.rolling_friction);
  p.restitution = 0.5 * (restitution_of(a) + restitution_of(b));
  switch (law) {
  case NormalLaw::hertz_viscoelastic: p.a_visc = pair_a(a, b); break;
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
  if (a.thermal_conductivity > 0 && b.thermal_conductivity > 0) {
    // a_real/a_sim = (E*_real/E*_sim)^(-x), E*_real from the real moduli where given.
    Material ra = a, rb = b;
    if (a.real_youngs_modulus > 0) ra.youngs_modulus = a.real_youngs_modulus;
    if (b.real_youngs_modulus > 0) rb.youngs_modulus = b.real_youngs_modulus;
    const double factor =
        std::pow(effective_youngs(ra, rb) / p.e_star, -heat.radius_exponent);
    p.conduction = 4 * a.thermal_conductivity * b.thermal_conductivity /
                   (a.thermal_conductivity + b.thermal_conductivity) * factor;
  }
  return p;
}

PairTable::PairTable(const std::vector<Material>& materials, NormalLaw law,
                     const ConductionOptions& heat)
    : n_(materials.size()), table_(n_ * n_) {
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = i; j < n_; ++j)
      table_[i * n_ + j] = table_[j * n_ + i] = mix(materials[i], materials[j], law, heat);
}

} // namespace pulvis::dem
