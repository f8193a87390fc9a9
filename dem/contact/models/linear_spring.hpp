#pragma once
/// @file linear_spring.hpp
/// @brief Normal role: the linear spring of Cundall & Strack, Geotechnique 29, 47 (1979).
///
///   F_el = k_n xi,  tangential stiffness k_t (both given per material),
///   k_n = (1/k_n,1 + 1/k_n,2)^-1 (springs in series), k_t = k_n (r_1 + r_2)/2 with r the
///   materials' tangential_stiffness_ratio. The contact radius, for conduction, is the geometric
///   Hertz value a = sqrt(R* xi). Elastic energy: k_n xi^2 / 2.

#include "dem/contact/contact_state.hpp"
#include "dem/contact/material_key.hpp"
#include "dem/contact/restitution.hpp"
#include "dem/contact/time_step.hpp"

#include "base/error.hpp"

#include <cmath>
#include <string_view>

namespace pulvis::dem {

struct LinearSpring {
  static constexpr std::string_view name             = "linear";
  static constexpr std::string_view description      = "linear spring k_n, tangential k_t";
  static constexpr ElasticExponent  exponent         = ElasticExponent::linear;
  static constexpr bool             rayleigh_limited = false;

  struct Params {
    double k_n = 0; ///< normal stiffness [N/m]
    double k_t = 0; ///< tangential stiffness [N/m]
  };

  static constexpr MaterialKey material_keys[] = {
      {"normal_stiffness", Range::positive(), "k_n [N/m]",
       [](Material& m) -> double& { return m.normal_stiffness; }},
      {"tangential_stiffness_ratio", Range::positive(), "k_t/k_n [-] (default 2/7)",
       [](Material& m) -> double& { return m.tangential_stiffness_ratio; }},
  };

  /// Mixing: springs in series, the mean ratio.
  template <class Law, class P> static void mix(const Material& a, const Material& b, P& p) {
    PULVIS_CHECK(a.normal_stiffness > 0 && b.normal_stiffness > 0,
                 "the linear contact law needs normal_stiffness for materials '{}' and '{}'",
                 a.name, b.name);
    p.k_n = 1.0 / (1.0 / a.normal_stiffness + 1.0 / b.normal_stiffness);
    p.k_t = p.k_n * 0.5 * (a.tangential_stiffness_ratio + b.tangential_stiffness_ratio);
  }
  template <class P> static void report(const P& p, double, double, PairReport& out) {
    out.push_back({"normal_stiffness_N_per_m", "k_n", p.k_n});
    out.push_back({"tangential_stiffness_N_per_m", "k_t", p.k_t});
  }
  static void check_material(const SceneNode& n, const Material& m) {
    if (m.normal_stiffness <= 0)
      n.fail("normal_stiffness", "the linear law needs normal_stiffness [N/m] > 0");
  }
  /// E*(T) softening scales the springs with the moduli.
  template <class P> static void soften(P& p, double f) {
    p.k_n *= f;
    p.k_t *= f;
  }

  template <class P>
  [[nodiscard]] static ElasticForce elastic(const P& p, double xi, double r_star) {
    return {p.k_n * xi, p.k_n, p.k_t, std::sqrt(r_star * xi)};
  }
  template <class P> [[nodiscard]] static double energy(const P& p, double xi, double /*r*/) {
    return 0.5 * p.k_n * xi * xi;
  }
  [[nodiscard]] static double restitution_damping_ratio(double e) {
    return damping_ratio_for(exponent, e);
  }
  [[nodiscard]] static double contact_time(const Material& a, const Material& b, double m_star,
                                           double /*r_star*/, double /*speed*/, double stiffening) {
    return linear_contact_time(m_star,
                               stiffening / (1.0 / a.normal_stiffness + 1.0 / b.normal_stiffness));
  }
};

} // namespace pulvis::dem
