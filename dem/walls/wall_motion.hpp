#pragma once
/// @file wall_motion.hpp
/// @brief Prescribed wall motion: superposed translations and one rotation.
///
/// A wall's pose at time t (measured from the start of the spreading phase) is a rotation by
/// angle theta(t) about an axis through the body-frame point `center`, then a translation T(t):
///   x_world = R(theta) (x_body - center) + center + T(t).
/// Motions of the same wall add up: e.g. a blade translating while it vibrates, or a roller
/// translating while it counter-rotates.
///
/// - Linear:    T += v clamp(t - start, 0, stop - start)
/// - Rotation:  theta += w clamp(t - start, 0, stop - start)       (about `axis` through `center`)
/// - Vibration: T += A sin(2 pi f (t - start)) e    for start <= t <= stop
/// - Lowering:  T -= depth clamp((t - start)/duration, 0, 1) e_z   (a platform that lowers by a
///              layer thickness at constant speed)

#include "base/vec3.hpp"

#include <limits>
#include <variant>
#include <vector>

namespace pulvis::dem {

inline constexpr double kForever = std::numeric_limits<double>::infinity();

struct LinearMotion {
  Vec3   velocity;  ///< [m/s]
  double start = 0; ///< [s]
  double stop  = kForever;
};
struct RotationMotion {
  Vec3   axis{0, 1, 0};        ///< unit axis
  Vec3   center;               ///< point on the axis, body frame [m]
  double angular_velocity = 0; ///< [rad/s], right-handed about axis
  double start            = 0;
  double stop             = kForever;
};
struct VibrationMotion {
  Vec3   direction{0, 0, 1}; ///< unit
  double amplitude = 0;      ///< [m]
  double frequency = 0;      ///< [Hz]
  double start     = 0;
  double stop      = kForever;
};
struct LoweringMotion {
  double depth    = 0; ///< layer thickness [m]
  double start    = 0;
  double duration = 0; ///< [s] > 0
};

using MotionComponent = std::variant<LinearMotion, RotationMotion, VibrationMotion, LoweringMotion>;

/// Pose and rates of a wall at one time.
struct WallPose {
  Vec3   translation;          ///< T [m]
  Vec3   velocity;             ///< dT/dt [m/s]
  Vec3   axis{0, 0, 1};        ///< rotation axis (unit)
  Vec3   center;               ///< rotation centre, body frame
  double angle            = 0; ///< theta [rad]
  double angular_velocity = 0; ///< d theta/dt [rad/s]
  double cos_a = 1, sin_a = 0; ///< cos(theta), sin(theta), cached

  [[nodiscard]] bool rotated() const { return angle != 0; }
  [[nodiscard]] Vec3 turn(const Vec3& v, double s) const { // rotation by +-theta (s = sin)
    return v * cos_a + cross(axis, v) * s + axis * (dot(axis, v) * (1 - cos_a));
  }
  [[nodiscard]] Vec3 to_world(const Vec3& body) const {
    return turn(body - center, sin_a) + center + translation;
  }
  [[nodiscard]] Vec3 to_body(const Vec3& world) const {
    return turn(world - translation - center, -sin_a) + center;
  }
  [[nodiscard]] Vec3 direction_to_world(const Vec3& d) const { return turn(d, sin_a); }
  [[nodiscard]] Vec3 direction_to_body(const Vec3& d) const { return turn(d, -sin_a); }
  /// Velocity of the wall material at world point p.
  [[nodiscard]] Vec3 velocity_at(const Vec3& p) const {
    return velocity + cross(axis * angular_velocity, p - (center + translation));
  }
};

class WallMotion {
public:
  WallMotion() = default;
  explicit WallMotion(std::vector<MotionComponent> parts);
  [[nodiscard]] WallPose pose(double t) const;
  [[nodiscard]] bool     moves() const { return !parts_.empty(); }
  /// Largest speed of any wall point within `reach` of the rotation centre, for time-step checks.
  [[nodiscard]] double max_speed(double reach) const;
  /// Time after which the wall no longer moves (infinity if never).
  [[nodiscard]] double                              end_time() const;
  [[nodiscard]] const std::vector<MotionComponent>& parts() const { return parts_; }

private:
  std::vector<MotionComponent> parts_;
};

} // namespace pulvis::dem
