#pragma once
/// @file vec3.hpp
/// @brief A small 3-vector of doubles with the arithmetic DEM kernels need.
///
/// Particle state is stored as one contiguous array per field (structure of arrays); each
/// vector-valued field is an array of Vec3, the layout LAMMPS uses for x, v and f.

#include <cmath>

namespace pulvis {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  constexpr Vec3() = default;
  constexpr Vec3(double ax, double ay, double az) : x(ax), y(ay), z(az) {}

  [[nodiscard]] constexpr double  operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  [[nodiscard]] constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  /// Division by a scalar multiplies by its reciprocal: one division instead of three.
  constexpr Vec3& operator/=(double s) { return *this *= 1.0 / s; }
  constexpr bool  operator==(const Vec3&) const = default;
};

[[nodiscard]] constexpr Vec3 operator+(Vec3 a, const Vec3& b) {
  return a += b;
}
[[nodiscard]] constexpr Vec3 operator-(Vec3 a, const Vec3& b) {
  return a -= b;
}
[[nodiscard]] constexpr Vec3 operator-(const Vec3& a) {
  return {-a.x, -a.y, -a.z};
}
[[nodiscard]] constexpr Vec3 operator*(Vec3 a, double s) {
  return a *= s;
}
[[nodiscard]] constexpr Vec3 operator*(double s, Vec3 a) {
  return a *= s;
}
[[nodiscard]] constexpr Vec3 operator/(Vec3 a, double s) {
  return a /= s;
}

[[nodiscard]] constexpr double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[nodiscard]] constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[nodiscard]] constexpr double norm2(const Vec3& a) {
  return dot(a, a);
}
[[nodiscard]] inline double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
/// Unit vector along a; the zero vector stays zero.
[[nodiscard]] inline Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return n > 0 ? a / n : Vec3{};
}

/// Componentwise c ? a : b (a select, not a branch: both are evaluated).
[[nodiscard]] constexpr Vec3 select(bool c, Vec3 a, Vec3 b) {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

/// Rotation of v about the unit axis by angle [rad] (Rodrigues' formula).
[[nodiscard]] inline Vec3 rotate(const Vec3& v, const Vec3& unit_axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(unit_axis, v) * s + unit_axis * (dot(unit_axis, v) * (1 - c));
}

} // namespace pulvis
