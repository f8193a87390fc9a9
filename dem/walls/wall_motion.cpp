#include "dem/walls/wall_motion.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pulvis::dem {

namespace {
template <class... F> struct Overloaded : F... { using F::operator()...; };
template <class... F> Overloaded(F...) -> Overloaded<F...>;

/// Elapsed active time in [start, stop] and whether the motion is active now.
double active(double t, double start, double stop) {
  return std::clamp(t - start, 0.0, std::max(0.0, stop - start));
}
bool is_on(double t, double start, double stop) {
  return t >= start && t < stop;
}
} // namespace

WallMotion::WallMotion(std::vector<MotionComponent> parts) : parts_(std::move(parts)) {
  int n_rot = 0;
  for (const auto& p : parts_)
    n_rot += std::holds_alternative<RotationMotion>(p);
  PULVIS_CHECK(n_rot <= 1, "a wall can have at most one rotation, got {}", n_rot);
}

WallPose WallMotion::pose(double t) const {
  WallPose w;
  for (const auto& part : parts_)
    std::visit(Overloaded{
                   [&](const LinearMotion& m) {
                     w.translation += m.velocity * active(t, m.start, m.stop);
                     if (is_on(t, m.start, m.stop))
                       w.velocity += m.velocity;
                   },
                   [&](const RotationMotion& m) {
                     w.axis   = m.axis;
                     w.center = m.center;
                     w.angle  = m.angular_velocity * active(t, m.start, m.stop);
                     if (is_on(t, m.start, m.stop))
                       w.angular_velocity = m.angular_velocity;
                   },
                   [&](const VibrationMotion& m) {
                     if (t < m.start || t > m.stop)
                       return;
                     const double ph = 2 * std::numbers::pi * m.frequency * (t - m.start);
                     w.translation += m.direction * (m.amplitude * std::sin(ph));
                     w.velocity += m.direction * (m.amplitude * 2 * std::numbers::pi * m.frequency *
                                                  std::cos(ph));
                   },
                   [&](const LoweringMotion& m) {
                     const double s = std::clamp((t - m.start) / m.duration, 0.0, 1.0);
                     w.translation += Vec3{0, 0, -m.depth * s};
                     if (t >= m.start && t < m.start + m.duration)
                       w.velocity += Vec3{0, 0, -m.depth / m.duration};
                   },
               },
               part);
  w.cos_a = std::cos(w.angle);
  w.sin_a = std::sin(w.angle);
  return w;
}

double WallMotion::max_speed(double reach) const {
  double v = 0;
  for (const auto& part : parts_)
    std::visit(Overloaded{
                   [&](const LinearMotion& m) { v += norm(m.velocity); },
                   [&](const RotationMotion& m) { v += std::abs(m.angular_velocity) * reach; },
                   [&](const VibrationMotion& m) {
                     v += m.amplitude * 2 * std::numbers::pi * m.frequency;
                   },
                   [&](const LoweringMotion& m) { v += m.depth / m.duration; },
               },
               part);
  return v;
}

double WallMotion::end_time() const {
  double t = 0;
  for (const auto& part : parts_)
    std::visit(Overloaded{
                   [&](const LinearMotion& m) { t = std::max(t, m.stop); },
                   [&](const RotationMotion& m) { t = std::max(t, m.stop); },
                   [&](const VibrationMotion& m) { t = std::max(t, m.stop); },
                   [&](const LoweringMotion& m) { t = std::max(t, m.start + m.duration); },
               },
               part);
  return t;
}

} // namespace pulvis::dem
