/// @file clump_template.cpp
/// @brief Validation, the exact mass properties of one and two spheres, the principal frame,
/// shape descriptors and scaling of multisphere templates (the grid and the areas are in
/// union_integration.cpp).
#include "dem/clumps/clump_template.hpp"

#include "base/error.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <numeric>

namespace pulvis::dem {

namespace {

constexpr double kPi = std::numbers::pi;

std::string label(const ClumpTemplate& t) {
  return t.name.empty() ? std::string("(unnamed)") : t.name;
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// Union-find with path halving: the connected groups of overlapping sub-spheres.
struct Groups {
  std::vector<std::size_t> parent;
  explicit Groups(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i)
      i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::size_t i, std::size_t j) { parent[find(i)] = find(j); }
};

/// Sphere i adds nothing to the union: it lies in sphere j (of identical spheres the first
/// stays).
bool contained(const ClumpTemplate& t, std::size_t i, std::size_t j) {
  const double d = norm(t.center[i] - t.center[j]);
  if (d + t.radius[i] < t.radius[j])
    return true;
  if (d + t.radius[i] > t.radius[j])
    return false;
  // Equality: internally tangent (contained) unless the spheres are identical, where only the
  // later one is dropped.
  return !(d == 0 && t.radius[i] == t.radius[j]) || j < i;
}

/// Moments of the slab u0 < u < u1 of a ball of radius r about its centre, u along an axis:
/// v = int dV, z1 = int u dV, z2 = int u^2 dV, p = int rho^2 dV (rho from the axis).
struct AxialMoments {
  double v = 0, z1 = 0, z2 = 0, p = 0;
};

AxialMoments slab(double r, double u0, double u1) {
  // Antiderivatives of pi (r^2 - u^2) u^k (k = 0, 1, 2) and of pi/2 (r^2 - u^2)^2.
  const auto f = [r](double u) {
    const double r2 = r * r, u2 = u * u;
    return AxialMoments{kPi * (r2 * u - u * u2 / 3), kPi * (r2 * u2 / 2 - u2 * u2 / 4),
                        kPi * (r2 * u * u2 / 3 - u2 * u2 * u / 5),
                        kPi / 2 * (r2 * r2 * u - 2 * r2 * u * u2 / 3 + u2 * u2 * u / 5)};
  };
  const AxialMoments a = f(u0), b = f(u1);
  return {b.v - a.v, b.z1 - a.z1, b.z2 - a.z2, b.p - a.p};
}

/// Adds a slab whose ball centre sits at z = zc on the common axis (parallel-axis shift).
void add_shifted(AxialMoments& sum, const AxialMoments& s, double zc) {
  sum.v += s.v;
  sum.z1 += zc * s.v + s.z1;
  sum.z2 += zc * zc * s.v + 2 * zc * s.z1 + s.z2;
  sum.p += s.p;
}

/// The exact properties of one ball, or of two overlapping balls neither inside the other.
UnionProperties exact_properties(const ClumpTemplate& t, const std::vector<std::size_t>& kept) {
  UnionProperties                      u;
  std::array<std::array<double, 3>, 3> inertia{};
  if (kept.size() == 1) {
    const double r = t.radius[kept[0]];
    u.volume       = 4.0 / 3.0 * kPi * r * r * r;
    u.centroid     = t.center[kept[0]];
    for (int k = 0; k < 3; ++k)
      inertia[k][k] = 8.0 / 15.0 * kPi * std::pow(r, 5);
  } else {
    const Vec3   c1 = t.center[kept[0]], c2 = t.center[kept[1]];
    const double r1 = t.radius[kept[0]], r2 = t.radius[kept[1]];
    const double d = norm(c2 - c1);
    const Vec3   e = (c2 - c1) / d;
    const double h = (d * d + r1 * r1 - r2 * r2) / (2 * d); // the radical plane, from c1
    AxialMoments m;
    add_shifted(m, slab(r1, -r1, h), 0);
    add_shifted(m, slab(r2, h - d, r2), d);
    const double zc     = m.z1 / m.v;
    const double i_axis = m.p;
    const double i_perp = (m.z2 - m.v * zc * zc) + m.p / 2;
    u.volume            = m.v;
    u.centroid          = c1 + zc * e;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        inertia[a][b] = (a == b ? i_perp : 0) + (i_axis - i_perp) * e[a] * e[b];
  }
  set_principal_axes(u, inertia);
  u.exact          = true;
  u.relative_error = 0;
  return u;
}

} // namespace

double UnionProperties::equivalent_diameter() const {
  return std::cbrt(6 * volume / kPi);
}

void validate_template(const ClumpTemplate& t, const std::vector<int>* lines) {
  auto at = [&](std::size_t k) {
    return lines && k < lines->size() ? fmt::format("{} (line {})", k, (*lines)[k])
                                      : fmt::format("{}", k);
  };
  const std::string name = label(t);
  PULVIS_INPUT_CHECK(t.center.size() == t.radius.size(),
                     "clump template '{}': {} centres but {} radii", name, t.center.size(),
                     t.radius.size());
  PULVIS_INPUT_CHECK(t.size() > 0, "clump template '{}' has no sub-spheres", name);
  for (std::size_t i = 0; i < t.size(); ++i) {
    PULVIS_INPUT_CHECK(std::isfinite(t.radius[i]) && t.radius[i] > 0,
                       "clump template '{}': sub-sphere {} has radius {}; a radius must be "
                       "positive and finite",
                       name, i, t.radius[i]);
    PULVIS_INPUT_CHECK(finite(t.center[i]),
                       "clump template '{}': sub-sphere {} has a non-finite centre ({}, {}, {})",
                       name, i, t.center[i].x, t.center[i].y, t.center[i].z);
    // A template is in metres (a size distribution scales it afterwards): below a nanometre
    // its volume, r^3, heads for the underflow, and the body's size and reach come out 0 or inf.
    PULVIS_INPUT_CHECK(t.radius[i] >= 1e-9,
                       "clump template '{}': sub-sphere {} has radius {:g} m, below 1e-9 m (a "
                       "template is in metres; a size distribution scales it to its diameters)",
                       name, i, t.radius[i]);
  }
  // Open balls overlap iff |c_i - c_j| < r_i + r_j; their union is connected iff the overlap
  // graph is. Touching spheres (equality) share one point and would not hold together.
  Groups g(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t j = i + 1; j < t.size(); ++j)
      if (norm(t.center[i] - t.center[j]) < t.radius[i] + t.radius[j])
        g.join(i, j);
  const std::size_t body = g.find(0);
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (g.find(i) == body)
      continue;
    // The first sub-sphere outside the body of sub-sphere 0: its group, and the gap between the
    // surfaces of that group and of the rest.
    const std::size_t group   = g.find(i);
    std::size_t       members = 0, nearest = 0;
    double            gap = INFINITY;
    for (std::size_t a = 0; a < t.size(); ++a) {
      if (g.find(a) != group)
        continue;
      ++members;
      for (std::size_t b = 0; b < t.size(); ++b) {
        if (g.find(b) == group)
          continue;
        const double s = norm(t.center[a] - t.center[b]) - t.radius[a] - t.radius[b];
        if (s < gap) {
          gap     = s;
          nearest = b;
        }
      }
    }
    throw InputError(fmt::format(
        "clump template '{}' is not one connected body: sub-sphere {}{} overlaps none of the "
        "rest; its surface is {:.6g} m from that of sub-sphere {} (spheres must overlap, "
        "|c_i - c_j| < r_i + r_j; touching is not enough)",
        name, at(i), members > 1 ? fmt::format(" (with {} others in its group)", members - 1) : "",
        gap, at(nearest)));
  }
}

UnionProperties union_properties(const ClumpTemplate& t, const UnionIntegration& how) {
  validate_template(t);
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < t.size(); ++i) {
    bool inside = false;
    for (std::size_t j = 0; j < t.size() && !inside; ++j)
      inside = j != i && contained(t, i, j);
    if (!inside)
      kept.push_back(i);
  }
  if (kept.size() > 2)
    return union_properties_grid(t, how);
  UnionProperties u = exact_properties(t, kept);
  u.exposed_area    = exposed_areas(t);
  u.surface_area    = std::accumulate(u.exposed_area.begin(), u.exposed_area.end(), 0.0);
  return u;
}

void set_principal_axes(UnionProperties& u, const std::array<std::array<double, 3>, 3>& inertia) {
  Eigen::Matrix3d m;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      m(a, b) = 0.5 * (inertia[a][b] + inertia[b][a]);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m); // eigenvalues ascending
  PULVIS_CHECK(es.info() == Eigen::Success, "clump inertia: the eigen-decomposition failed");
  for (int k = 0; k < 2; ++k) {
    Vec3 a{es.eigenvectors()(0, k), es.eigenvectors()(1, k), es.eigenvectors()(2, k)};
    int  big = 0;
    for (int c = 1; c < 3; ++c)
      if (std::abs(a[c]) > std::abs(a[big]))
        big = c;
    u.axes[k] = normalized(a[big] < 0 ? -a : a);
  }
  // The third axis from the first two makes the frame right-handed whatever Eigen returns.
  u.axes[2] = normalized(cross(u.axes[0], u.axes[1]));
  for (int k = 0; k < 3; ++k)
    u.principal[k] = es.eigenvalues()(k);
}

std::array<std::array<double, 3>, 3> inertia_tensor(const UnionProperties& u) {
  std::array<std::array<double, 3>, 3> m{};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        m[a][b] += u.principal[k] * u.axes[k][a] * u.axes[k][b];
  return m;
}

ShapeDescriptors shape_descriptors(const ClumpTemplate& t, const UnionProperties& u) {
  std::array<double, 3> extent{};
  for (int k = 0; k < 3; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double s = dot(t.center[i], u.axes[k]);
      lo             = std::min(lo, s - t.radius[i]);
      hi             = std::max(hi, s + t.radius[i]);
    }
    extent[k] = hi - lo;
  }
  return shape_descriptors(extent, u.volume, u.surface_area);
}

ShapeDescriptors shape_descriptors(std::array<double, 3> extents, double volume,
                                   double surface_area) {
  std::sort(extents.begin(), extents.end(), std::greater<>());
  ShapeDescriptors s;
  s.length     = extents[0];
  s.width      = extents[1];
  s.thickness  = extents[2];
  s.elongation = s.width / s.length;
  s.flatness   = s.thickness / s.width;
  s.aspect     = s.thickness / s.length;
  s.sphericity = std::cbrt(kPi) * std::pow(6 * volume, 2.0 / 3.0) / surface_area;
  return s;
}

ClumpTemplate to_principal_frame(const ClumpTemplate& t, const UnionProperties& u) {
  ClumpTemplate p = t;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Vec3 r = t.center[i] - u.centroid;
    p.center[i]  = {dot(r, u.axes[0]), dot(r, u.axes[1]), dot(r, u.axes[2])};
  }
  return p;
}

ClumpTemplate scaled(const ClumpTemplate& t, double factor) {
  PULVIS_INPUT_CHECK(std::isfinite(factor) && factor > 0,
                     "clump template '{}': scale factor {} must be positive and finite", label(t),
                     factor);
  ClumpTemplate s = t;
  for (auto& c : s.center)
    c *= factor;
  for (auto& r : s.radius)
    r *= factor;
  return s;
}

UnionProperties scaled(const UnionProperties& u, double factor) {
  PULVIS_INPUT_CHECK(std::isfinite(factor) && factor > 0,
                     "clump properties: scale factor {} must be positive and finite", factor);
  const double    f2 = factor * factor;
  UnionProperties s  = u;
  s.volume *= f2 * factor;
  s.centroid *= factor;
  for (auto& p : s.principal)
    p *= f2 * f2 * factor;
  s.surface_area *= f2;
  for (auto& a : s.exposed_area)
    a *= f2;
  return s;
}

} // namespace pulvis::dem
