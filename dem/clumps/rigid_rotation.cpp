/// @file rigid_rotation.cpp
/// @brief The splitting R_1(h/2) R_2(h/2) R_3(h) R_2(h/2) R_1(h/2) of the free rotation
/// (dem/clumps/rigid_rotation.hpp): body momentum rotated in planes, axis quaternions multiplied
/// onto q directly, no rotation matrix.
#include "dem/clumps/rigid_rotation.hpp"

#include <cmath>

namespace pulvis::dem {

namespace {

/// sin x and cos x. For |x| <= 1/8 (every DEM step: the half angle h w / 2 is far below) the
/// Taylor polynomials through x^9 and x^10, evaluated in Estrin's form (short dependency chains);
/// their remainders x^11/11! and x^12/12! are below 3e-17 of the values, i.e. exact to round-off.
/// This is about a fifth faster per free_rotation than libm's sin and cos, which serve above 1/8.
struct SinCos {
  double s, c;
};

inline SinCos sin_cos(double x) {
  if (std::abs(x) > 0.125) {
    return {std::sin(x), std::cos(x)};
  }
  const double y = x * x, y2 = y * y, y4 = y2 * y2;
  const double s = x * ((1.0 - y / 6) + y2 * (1.0 / 120 - y / 5040) + y4 * (1.0 / 362880));
  const double c = (1.0 - 0.5 * y) + y2 * (1.0 / 24 - y / 720) + y4 * (1.0 / 40320 - y / 3628800);
  return {s, c};
}

/// The exact flow of T_k = pi_k^2 / (2 I_k) over h, k a body axis (0, 1, 2) and (k, i, j)
/// cyclic. With theta = h pi_k / I_k, c = cos theta, s = sin theta:
///   pi <- Q_k(theta)^T pi:  pi_i' = c pi_i + s pi_j,  pi_j' = -s pi_i + c pi_j;
///   q  <- q (cos theta/2, sin theta/2 e_k), written out with the half angle (ch, sh):
///   w' = ch w - sh v_k,  v_k' = ch v_k + sh w,  v_i' = ch v_i + sh v_j,  v_j' = ch v_j - sh v_i.
/// c and s come from the half angle (c = 1 - 2 sh^2, s = 2 sh ch): one sin_cos per sub-rotation.
template <int k>
inline void sub_rotation(double& w, double (&v)[3], double (&pi)[3], double inv_i, double h) {
  constexpr int i = (k + 1) % 3, j = (k + 2) % 3;
  const double  half  = 0.5 * h * pi[k] * inv_i;
  const auto [sh, ch] = sin_cos(half);
  const double c = 1.0 - 2.0 * sh * sh, s = 2.0 * sh * ch;
  const double pi_i = pi[i], pi_j = pi[j];
  pi[i]           = c * pi_i + s * pi_j;
  pi[j]           = c * pi_j - s * pi_i;
  const double w0 = w, vk = v[k], vi = v[i], vj = v[j];
  w    = ch * w0 - sh * vk;
  v[k] = ch * vk + sh * w0;
  v[i] = ch * vi + sh * vj;
  v[j] = ch * vj - sh * vi;
}

} // namespace

void free_rotation(Eigen::Quaterniond& q, const Eigen::Vector3d& l_world,
                   const Eigen::Vector3d& inv_inertia, double h) {
  if (inv_inertia[0] == inv_inertia[1] && inv_inertia[1] == inv_inertia[2]) {
    // Sphere: w = L / I is constant in the world frame; q <- (cos a/2, sin a/2 w/|w|) q, a = h|w|.
    const Eigen::Vector3d omega = l_world * inv_inertia[0];
    const double          n     = omega.norm();
    if (n > 0) {
      const double half    = 0.5 * h * n;
      const auto [sh, ch]  = sin_cos(half);
      Eigen::Vector3d axis = omega * (sh / n);
      q                    = Eigen::Quaterniond(ch, axis.x(), axis.y(), axis.z()) * q;
    }
    q.normalize();
    return;
  }
  const Eigen::Vector3d p     = q.conjugate() * l_world; // body frame pi = R^T L
  double                pi[3] = {p.x(), p.y(), p.z()};
  double                w = q.w(), v[3] = {q.x(), q.y(), q.z()};
  const double          h2 = 0.5 * h;
  sub_rotation<0>(w, v, pi, inv_inertia[0], h2);
  sub_rotation<1>(w, v, pi, inv_inertia[1], h2);
  sub_rotation<2>(w, v, pi, inv_inertia[2], h);
  sub_rotation<1>(w, v, pi, inv_inertia[1], h2);
  sub_rotation<0>(w, v, pi, inv_inertia[0], h2);
  const double inv_norm = 1.0 / std::sqrt(w * w + v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  q = Eigen::Quaterniond(w * inv_norm, v[0] * inv_norm, v[1] * inv_norm, v[2] * inv_norm);
}

void free_rotation_order4(Eigen::Quaterniond& q, const Eigen::Vector3d& l_world,
                          const Eigen::Vector3d& inv_inertia, double h) {
  const double cbrt2 = std::cbrt(2.0);
  const double w1    = 1.0 / (2.0 - cbrt2);
  const double w0    = 1.0 - 2.0 * w1;
  free_rotation(q, l_world, inv_inertia, w1 * h);
  free_rotation(q, l_world, inv_inertia, w0 * h);
  free_rotation(q, l_world, inv_inertia, w1 * h);
}

Eigen::Vector3d angular_velocity(const Eigen::Quaterniond& q, const Eigen::Vector3d& l_world,
                                 const Eigen::Vector3d& inv_inertia) {
  const Eigen::Vector3d pi = q.conjugate() * l_world;
  return q * pi.cwiseProduct(inv_inertia);
}

double rotational_energy(const Eigen::Quaterniond& q, const Eigen::Vector3d& l_world,
                         const Eigen::Vector3d& inv_inertia) {
  const Eigen::Vector3d pi = q.conjugate() * l_world;
  return 0.5 * pi.dot(pi.cwiseProduct(inv_inertia));
}

} // namespace pulvis::dem
