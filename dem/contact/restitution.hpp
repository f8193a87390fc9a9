#pragma once
/// @file restitution.hpp
/// @brief Coefficients of normal restitution of the damped contact laws, and their inverses.
///
/// Viscoelastic Hertz (Brilliantov et al., PRE 53, 5382 (1996)): the restitution depends on the
/// impact speed. Müller & Pöschel (PRE 84, 021302 (2011)) give the compact [1/4] Padé form
///   eps(x) = (1 + c1 x) / (1 + c1 x + c2 x^2 + c3 x^3 + c4 x^4),  x = sqrt(beta) v^(1/10),
///   beta = (3/2) A (rho/m*)^(2/5),  rho = (4/3) E* sqrt(R*),
/// with c1 = 0.501086, c2 = 1.15345, c3 = 0.577977, c4 = 0.532178 (error < 0.1 % for eps > 0.8).
///
/// Restitution-based damping (Tsuji et al. 1992 form, F_d = -eta sqrt(m* k) xi_dot with
/// k = dF_el/dxi) and the linear spring-dashpot give a speed-independent restitution that depends
/// on the dimensionless damping eta only. With the physically required rule that the normal force
/// never pulls (F_n >= 0; contact ends when the force reaches zero), the closed forms used by other
/// codes are not exact; Pulvis integrates the dimensionless contact once and inverts it by
/// bisection, so the prescribed restitution is what a collision returns.

namespace pulvis::dem {

/// Padé restitution of viscoelastic Hertz for dimensionless x = sqrt(beta) v^(1/10).
[[nodiscard]] double pade_restitution(double x);
/// Padé restitution for a damping constant A [s] at impact speed v [m/s].
[[nodiscard]] double viscoelastic_restitution(double a_const, double e_star, double r_star,
                                              double m_star, double v);
/// Damping constant A [s] that gives restitution `eps` at speed v for the pair (E*, R*, m*).
[[nodiscard]] double viscoelastic_constant_for(double eps, double v, double e_star, double r_star,
                                               double m_star);

/// Family of force laws with speed-independent restitution: F = xi^p + eta xi^q xi_dot
/// (dimensionless); Hertz with Tsuji damping p = 3/2, q = 1/4; linear p = 1, q = 0.
enum class ElasticExponent { hertz, linear };

/// Restitution of the dimensionless damped contact, force clipped at zero.
[[nodiscard]] double damped_restitution(ElasticExponent law, double eta);
/// Dimensionless damping eta that returns restitution `eps` in (0, 1].
[[nodiscard]] double damping_ratio_for(ElasticExponent law, double eps);

} // namespace pulvis::dem
