#include "dem/clumps/clump_shape.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pulvis::dem {

ClumpShape make_clump_shape(const ClumpTemplate& t, const UnionIntegration& how) {
  validate_template(t);
  const UnionProperties u = union_properties(t, how);
  ClumpShape            s;
  s.descriptors         = shape_descriptors(t, u);
  s.spheres             = to_principal_frame(t, u);
  s.properties          = u;
  s.properties.centroid = {};
  s.properties.axes     = {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  return s;
}

double contact_mass_fraction(const ClumpShape& shape, std::size_t k) {
  // Per unit density: M = V, I = diag(principal) in the principal frame of `shape.spheres`.
  const auto&           u = shape.properties;
  const Vec3            c = shape.spheres.center[k];
  const double          r = shape.spheres.radius[k];
  const Eigen::Vector3d inv_i(1 / u.principal[0], 1 / u.principal[1], 1 / u.principal[2]);
  // max over unit u of (p x u)^T I^-1 (p x u): the largest eigenvalue of [p]x^T I^-1 [p]x.
  auto lever = [&](const Vec3& p) {
    Eigen::Matrix3d skew;
    skew << 0, -p.z, p.y, p.z, 0, -p.x, -p.y, p.x, 0;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.compute(skew.transpose() * inv_i.asDiagonal() * skew, Eigen::EigenvaluesOnly);
    return eig.eigenvalues().maxCoeff();
  };
  const double normal = 1 / (1 + u.volume * lever(c));
  // Any direction at any point p = c + r v of the sub-sphere's surface: v on a Fibonacci lattice
  // of 2000 directions (spacing 0.08 rad; the maximum of this smooth function is then found to
  // well within 1 %, far inside the margin of the steps per contact).
  constexpr int kDirections = 2000;
  double        worst       = 0;
  for (int q = 0; q < kDirections; ++q) {
    const double z   = 1 - (2 * q + 1.0) / kDirections;
    const double rho = std::sqrt(1 - z * z);
    const double phi = q * std::numbers::pi * (3 - std::sqrt(5.0));
    worst = std::max(worst, lever(c + Vec3{rho * std::cos(phi), rho * std::sin(phi), z} * r));
  }
  const double any_dir = 1 / (1 + u.volume * worst);
  return std::min(normal, 3.5 * any_dir);
}

std::uint32_t add_clump(ParticleStore& p, BodyStore& bodies, const ClumpShape& shape,
                        std::uint16_t shape_index, const ClumpPlacement& where, double density,
                        std::uint16_t mat, std::uint32_t& next_id, std::uint32_t body_id) {
  const double        s  = where.scale;
  const double        s2 = s * s, s3 = s2 * s, s5 = s3 * s2;
  const auto&         u = shape.properties;
  const double        m = density * u.volume * s3;
  const Vec3          moments{density * u.principal[0] * s5, density * u.principal[1] * s5,
                     density * u.principal[2] * s5};
  const std::uint32_t b = bodies.add(where.centre, where.velocity, where.orientation,
                                     where.angular_velocity, m, moments, body_id, shape_index, s);
  // A sub-sphere's own 1/I enters only the damping of rolling and twisting resistance, where the
  // body's mean moment stands for it.
  const double inv_i = 3.0 / (moments.x + moments.y + moments.z);
  double       r3    = 0;
  for (double r : shape.spheres.radius)
    r3 += r * r * r;
  const Eigen::Matrix3d& rot = bodies.rot[b];
  for (std::size_t k = 0; k < shape.spheres.size(); ++k) {
    const Vec3   offset = shape.spheres.center[k] * s;
    const double r      = shape.spheres.radius[k] * s;
    const Vec3   arm    = to_vec3(rot * to_eigen(offset));
    const Vec3   x      = where.centre + arm;
    const Vec3   v      = where.velocity + cross(where.angular_velocity, arm);
    p.add_member(x, v, r, m, inv_i, mat, next_id++, b, offset,
                 std::pow(shape.spheres.radius[k], 3) / r3, u.exposed_area[k] * s2);
    p.omega.back() = where.angular_velocity;
  }
  return b;
}

} // namespace pulvis::dem
