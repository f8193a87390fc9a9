/// @file shape_target.cpp
/// @brief Mass properties of superquadrics, closed triangle surfaces and voxel images; see
/// shape_target.hpp.

#include "dem/shapes/shape_target.hpp"

#include "dem/shapes/voxel_image.hpp"
#include "dem/walls/mesh_geometry.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace pulvis::dem {

namespace {

/// Volume, first moment and second-moment tensor about the origin (per unit density).
struct Moments {
  double          volume = 0;
  Vec3            first;
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
};

/// Centroid, principal moments (ascending) and right-handed axes of the moments; extents unset.
ShapeTarget principal_of(const Moments& m, std::string method) {
  ShapeTarget t;
  t.method   = std::move(method);
  t.volume   = m.volume;
  t.centroid = m.first / m.volume;
  const Eigen::Vector3d c{t.centroid.x, t.centroid.y, t.centroid.z};
  const Eigen::Matrix3d s       = m.second - m.volume * c * c.transpose(); // about the centroid
  const Eigen::Matrix3d inertia = s.trace() * Eigen::Matrix3d::Identity() - s;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  for (int k = 0; k < 3; ++k) {
    t.principal[std::size_t(k)] = eig.eigenvalues()[k];
    const Eigen::Vector3d v     = eig.eigenvectors().col(k);
    t.axes[std::size_t(k)]      = {v.x(), v.y(), v.z()};
  }
  t.axes[2] = cross(t.axes[0], t.axes[1]);
  return t;
}

/// Extents along the principal axes from the points' projections (plus `pad` on each side),
/// sorted into L >= I >= S.
template <class Points> void set_extents(ShapeTarget& t, const Points& points, double pad) {
  for (std::size_t k = 0; k < 3; ++k) {
    double lo = 1e300, hi = -1e300;
    for (const Vec3& p : points) {
      const double s = dot(p - t.centroid, t.axes[k]);
      lo             = std::min(lo, s);
      hi             = std::max(hi, s);
    }
    t.extents[k] = hi - lo + 2 * pad;
  }
  std::sort(t.extents.begin(), t.extents.end(), std::greater<>());
}

} // namespace

ShapeDescriptors ShapeTarget::descriptors() const {
  return shape_descriptors(extents, volume, surface_area); // sphericity NaN where A is unknown
}

double ShapeTarget::equivalent_diameter() const {
  return std::cbrt(6 * volume / std::numbers::pi);
}

ShapeTarget scaled(const ShapeTarget& t, double factor) {
  ShapeTarget s = t;
  s.volume *= factor * factor * factor;
  s.surface_area *= factor * factor;
  s.centroid *= factor;
  for (double& p : s.principal)
    p *= std::pow(factor, 5);
  for (double& e : s.extents)
    e *= factor;
  return s;
}

ShapeTarget target_of_superquadric(const Superquadric& s) {
  s.validate();
  Moments m;
  m.volume            = s.volume();
  const auto sm       = s.second_moments();
  m.second.diagonal() = Eigen::Vector3d{sm[0], sm[1], sm[2]};
  ShapeTarget t       = principal_of(m, "exact (superquadric formulas)");
  t.surface_area      = s.surface_area();
  std::array<double, 3> e{2 * s.a, 2 * s.b, 2 * s.c};
  std::sort(e.begin(), e.end(), std::greater<>());
  t.extents = e;
  return t;
}

std::optional<ShapeTarget> target_of_mesh(const MeshGeometry& mesh) {
  // Consistent winding: every directed edge used once (its reverse by the neighbour).
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& tri : mesh.triangles())
    for (std::size_t e = 0; e < 3; ++e)
      if (++directed[{tri[e], tri[(e + 1) % 3]}] > 1)
        return std::nullopt;
  Moments     m;
  double      area = 0;
  const auto& v    = mesh.vertices();
  for (const auto& tri : mesh.triangles()) {
    const Vec3 & p0 = v[tri[0]], &p1 = v[tri[1]], &p2 = v[tri[2]];
    const double d = dot(p0, cross(p1, p2));
    m.volume += d / 6;
    const Vec3 s = p0 + p1 + p2;
    m.first += s * (d / 24);
    Eigen::Matrix3d pp = Eigen::Matrix3d::Zero();
    for (const Vec3* p : {&p0, &p1, &p2, &s}) {
      const Eigen::Vector3d e{p->x, p->y, p->z};
      pp += e * e.transpose();
    }
    m.second += pp * (d / 120);
    area += 0.5 * norm(cross(p1 - p0, p2 - p0));
  }
  if (m.volume < 0) { // wound inwards throughout
    m.volume = -m.volume;
    m.first  = -m.first;
    m.second = -m.second;
  }
  ShapeTarget t  = principal_of(m, "exact (closed triangle surface)");
  t.surface_area = area;
  set_extents(t, v, 0);
  return t;
}

ShapeTarget target_of_image(const VoxelImage& img) {
  Moments           m;
  const double      cell = img.h * img.h * img.h;
  std::vector<Vec3> centres;
  for (std::size_t n = 0; n < img.size(); ++n) {
    if (!img.inside[n])
      continue;
    const Vec3 c = img.center(n);
    centres.push_back(c);
    m.volume += cell;
    m.first += c * cell;
    const Eigen::Vector3d e{c.x, c.y, c.z};
    m.second += cell * (e * e.transpose() + Eigen::Matrix3d::Identity() * (img.h * img.h / 12));
  }
  ShapeTarget t = principal_of(m, "voxel image");
  set_extents(t, centres, 0.5 * img.h);
  return t;
}

} // namespace pulvis::dem
