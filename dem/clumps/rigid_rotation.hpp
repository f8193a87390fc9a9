#pragma once
/// @file rigid_rotation.hpp
/// @brief Rotation of a rigid body with three different principal moments: the full Euler
/// equations, integrated by splitting the free rotation into exact rotations about the principal
/// axes.
///
/// State: orientation q (unit quaternion, body frame to world frame) and angular momentum L in
/// the world frame. The torque-free motion conserves L (world) and changes the body-frame
/// momentum pi = R(q)^T L by the Euler equations  I dw/dt + w x (I w) = 0.  The free rotation over
/// a step h is split into the flows of the three parts of the kinetic energy
/// T = sum_k pi_k^2 / (2 I_k); each part is an exact rotation about one principal axis by the
/// angle h pi_k / I_k, and the symmetric composition
///     R_1(h/2) R_2(h/2) R_3(h) R_2(h/2) R_1(h/2)
/// is second order, time reversible and symplectic; it keeps |pi| and det R = 1 to round-off
/// (Dullweber, Leimkuhler & McLachlan, J. Chem. Phys. 107 (1997) 5840, "NO_SQUISH" form; Omelyan,
/// Comput. Phys. 12 (1998) 97). With torques, velocity Verlet kicks L by h/2 T before and after.
/// Energy and the body-frame momentum are conserved to O(h^2) (measured in
/// tests/verification/test_rigid_rotation.cpp).
///
/// The sub-rotation about body axis k by theta = h pi_k / I_k maps pi <- Q_k(theta)^T pi (pi_k
/// unchanged) and q <- q Q_k(theta), so R(q) pi = L stays the same. The five angles are taken
/// from the body momentum as it is at each sub-rotation; pi is rotated in the plane normal to
/// axis k with the sine and cosine of theta, q is multiplied by the axis quaternion
/// (cos theta/2, sin theta/2 e_k), and q is renormalised once per call.
///
/// Equal moments (a sphere, I_1 = I_2 = I_3 = I): the three parts of T do not commute (their
/// Lie-Poisson brackets are proportional to pi_1 pi_2 pi_3), so the splitting would not be exact;
/// this case is instead the exact rotation q <- exp(h w / 2) q, w = L / I constant (world frame).

#include <Eigen/Geometry>

namespace pulvis::dem {

/// Advances the free rotation of a body by h. q: body-to-world orientation (kept unit);
/// l_world: angular momentum in the world frame (unchanged by free motion); inv_inertia: the
/// inverse principal moments 1/I_k in the body frame.
void free_rotation(Eigen::Quaterniond& q, const Eigen::Vector3d& l_world,
                   const Eigen::Vector3d& inv_inertia, double h);

/// Fourth-order free rotation: the symmetric triple jump of `free_rotation` (Yoshida,
/// Phys. Lett. A 150 (1990) 262; Suzuki, Phys. Lett. A 146 (1990) 319),
///     S(w_1 h) S(w_0 h) S(w_1 h),  w_1 = 1 / (2 - 2^(1/3)),  w_0 = 1 - 2 w_1,
/// three times the cost of `free_rotation`; same arguments and invariants.
void free_rotation_order4(Eigen::Quaterniond& q, const Eigen::Vector3d& l_world,
                          const Eigen::Vector3d& inv_inertia, double h);

/// Angular velocity in the world frame: w = R diag(1/I) R^T L.
[[nodiscard]] Eigen::Vector3d angular_velocity(const Eigen::Quaterniond& q,
                                               const Eigen::Vector3d&    l_world,
                                               const Eigen::Vector3d&    inv_inertia);

/// Rotational kinetic energy sum_k pi_k^2 / (2 I_k).
[[nodiscard]] double rotational_energy(const Eigen::Quaterniond& q, const Eigen::Vector3d& l_world,
                                       const Eigen::Vector3d& inv_inertia);

} // namespace pulvis::dem
