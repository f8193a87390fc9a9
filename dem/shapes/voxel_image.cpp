/// @file voxel_image.cpp
/// @brief Voxel images of triangle surfaces (ray parity) and superquadrics; see voxel_image.hpp.

#include "dem/shapes/voxel_image.hpp"

#include "dem/walls/mesh_geometry.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace pulvis::dem {

VoxelImage::VoxelImage(int ax, int ay, int az, double edge, Vec3 lower)
    : nx(ax), ny(ay), nz(az), h(edge), origin(lower),
      inside(std::size_t(ax) * std::size_t(ay) * std::size_t(az), 0) {}

Vec3 VoxelImage::center(std::size_t n) const {
  const auto i = int(n % std::size_t(nx));
  const auto j = int((n / std::size_t(nx)) % std::size_t(ny));
  const auto k = int(n / (std::size_t(nx) * std::size_t(ny)));
  return center(i, j, k);
}

std::size_t VoxelImage::count() const {
  return std::size_t(std::count(inside.begin(), inside.end(), std::uint8_t(1)));
}

VoxelImage empty_image(const Vec3& lower, const Vec3& upper, int divisions, const std::string& what,
                       bool centre_voxel) {
  PULVIS_INPUT_CHECK(divisions >= kMinDivisions && divisions <= kMaxDivisions,
                     "{}: divisions must be in [{}, {}], got {}", what, kMinDivisions,
                     kMaxDivisions, divisions);
  const Vec3   extent   = upper - lower;
  const double shortest = std::min({extent.x, extent.y, extent.z});
  PULVIS_INPUT_CHECK(std::isfinite(shortest) && shortest > 0,
                     "{}: the bounding box is degenerate ({} x {} x {} m)", what, extent.x,
                     extent.y, extent.z);
  const double          h = shortest / divisions;
  std::array<double, 3> cells{};
  for (int d = 0; d < 3; ++d) { // one empty layer on each side; an edge of exactly m voxels is m
    double& c = cells[std::size_t(d)];
    c         = std::ceil(extent[d] / h * (1 - 1e-12)) + 2;
    if (centre_voxel && std::fmod(c, 2.0) == 0)
      c += 1;
  }
  const double voxels = cells[0] * cells[1] * cells[2];
  PULVIS_INPUT_CHECK(voxels <= double(kMaxVoxels),
                     "{}: {} divisions along the shortest edge need {:.3g} voxels, more than the "
                     "limit of {}; use fewer divisions",
                     what, divisions, voxels, kMaxVoxels);
  const std::array<int, 3> n{int(cells[0]), int(cells[1]), int(cells[2])};
  const Vec3               mid = (lower + upper) * 0.5;
  const Vec3               origin =
      mid - Vec3{n[0] * h, n[1] * h, n[2] * h} * 0.5; // the grid is centred on the box
  return VoxelImage(n[0], n[1], n[2], h, origin);
}

std::size_t open_edge_count(const MeshGeometry& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& t : mesh.triangles())
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t u = t[std::size_t(e)], v = t[std::size_t((e + 1) % 3)];
      ++uses[{std::min(u, v), std::max(u, v)}];
    }
  return std::size_t(
      std::count_if(uses.begin(), uses.end(), [](const auto& kv) { return kv.second != 2; }));
}

namespace {

struct Point2 {
  double x, y;
};

/// The edge function of the directed edge u -> v at q, 2 x the signed area of (u, v, q), always
/// evaluated from the lower-numbered vertex so that both triangles of an edge get exactly opposite
/// values (voxel_image.hpp).
double edge_function(std::uint32_t iu, std::uint32_t iv, const Point2& u, const Point2& v,
                     const Point2& q) {
  auto g = [&q](const Point2& from, const Point2& to) {
    return (to.x - from.x) * (q.y - from.y) - (to.y - from.y) * (q.x - from.x);
  };
  return iu < iv ? g(u, v) : -g(v, u);
}

/// Top-left fill rule for a counter-clockwise triangle: a point on the edge u -> v belongs to the
/// triangle when the edge is a left edge (going down) or a top edge (horizontal, going left).
bool top_left(const Point2& u, const Point2& v) {
  const double dx = v.x - u.x, dy = v.y - u.y;
  return dy < 0 || (dy == 0 && dx < 0);
}

bool covers(double w, bool tl) {
  return w > 0 || (w == 0 && tl);
}

} // namespace

VoxelImage voxelize_mesh(const MeshGeometry& mesh, int divisions) {
  VoxelImage                       img = empty_image(mesh.lower(), mesh.upper(), divisions, "mesh");
  const auto&                      vx  = mesh.vertices();
  std::vector<std::vector<double>> crossings(std::size_t(img.nx) * std::size_t(img.ny));
  for (auto tri : mesh.triangles()) {
    auto         p     = [&vx](std::uint32_t i) { return Point2{vx[i].x, vx[i].y}; };
    const double area2 = edge_function(tri[0], tri[1], p(tri[0]), p(tri[1]), p(tri[2]));
    if (area2 == 0)
      continue; // vertical face: no column crosses it
    if (area2 < 0)
      std::swap(tri[1], tri[2]); // counter-clockwise in the x-y plane
    const std::array<Point2, 3> q{p(tri[0]), p(tri[1]), p(tri[2])};
    const std::array<bool, 3> tl{top_left(q[1], q[2]), top_left(q[2], q[0]), top_left(q[0], q[1])};
    const double              xmin = std::min({q[0].x, q[1].x, q[2].x}),
                 xmax              = std::max({q[0].x, q[1].x, q[2].x});
    const double ymin              = std::min({q[0].y, q[1].y, q[2].y}),
                 ymax              = std::max({q[0].y, q[1].y, q[2].y});
    const int i0 = std::max(0, int(std::ceil((xmin - img.origin.x) / img.h - 0.5)));
    const int i1 = std::min(img.nx - 1, int(std::floor((xmax - img.origin.x) / img.h - 0.5)));
    const int j0 = std::max(0, int(std::ceil((ymin - img.origin.y) / img.h - 0.5)));
    const int j1 = std::min(img.ny - 1, int(std::floor((ymax - img.origin.y) / img.h - 0.5)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec3   c = img.center(i, j, 0);
        const Point2 at{c.x, c.y};
        const double w0 = edge_function(tri[1], tri[2], q[1], q[2], at);
        const double w1 = edge_function(tri[2], tri[0], q[2], q[0], at);
        const double w2 = edge_function(tri[0], tri[1], q[0], q[1], at);
        if (!(covers(w0, tl[0]) && covers(w1, tl[1]) && covers(w2, tl[2])))
          continue;
        const double z =
            (w0 * vx[tri[0]].z + w1 * vx[tri[1]].z + w2 * vx[tri[2]].z) / (w0 + w1 + w2);
        crossings[std::size_t(i) + std::size_t(img.nx) * std::size_t(j)].push_back(z);
      }
  }
  for (int j = 0; j < img.ny; ++j)
    for (int i = 0; i < img.nx; ++i) {
      auto& zs = crossings[std::size_t(i) + std::size_t(img.nx) * std::size_t(j)];
      std::sort(zs.begin(), zs.end());
      std::size_t below = 0;
      for (int k = 0; k < img.nz; ++k) {
        const double zc = img.center(i, j, k).z;
        while (below < zs.size() && zs[below] < zc)
          ++below;
        img.inside[img.index(i, j, k)] = std::uint8_t(below % 2);
      }
    }
  return img;
}

void require_closed(const MeshGeometry& mesh, const std::string& path) {
  const std::size_t open = open_edge_count(mesh);
  PULVIS_INPUT_CHECK(open == 0,
                     "STL file '{}': the surface is not closed: {} of its edges are not shared by "
                     "exactly two triangles (a closed surface is needed to tell inside from "
                     "outside)",
                     path, open);
}

VoxelImage voxelize_stl(const std::string& path, double scale, int divisions) {
  const MeshGeometry mesh = MeshGeometry::from_stl(path, scale);
  require_closed(mesh, path);
  return voxelize_mesh(mesh, divisions);
}

namespace {

double beta(double x, double y) {
  return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y));
}

} // namespace

void Superquadric::validate() const {
  for (double s : {a, b, c})
    PULVIS_INPUT_CHECK(std::isfinite(s) && s > 0,
                       "superquadric: the semi-axes must be positive and finite, got {}, {}, {}", a,
                       b, c);
  for (double e : {e1, e2})
    PULVIS_INPUT_CHECK(e >= 0.1 && e <= 2,
                       "superquadric: the exponents e1, e2 must be in [0.1, 2], got {}, {}", e1,
                       e2);
}

bool Superquadric::inside(const Vec3& p) const {
  const double fxy = std::pow(std::abs(p.x / a), 2 / e2) + std::pow(std::abs(p.y / b), 2 / e2);
  return std::pow(fxy, e2 / e1) + std::pow(std::abs(p.z / c), 2 / e1) <= 1;
}

double Superquadric::volume() const {
  return 2 * a * b * c * e1 * e2 * beta(e1 / 2 + 1, e1) * beta(e2 / 2, e2 / 2);
}

std::array<double, 3> Superquadric::second_moments() const {
  const double k =
      0.5 * a * b * c * e1 * e2 * beta(1.5 * e2, 0.5 * e2) * beta(0.5 * e1, 2 * e1 + 1);
  const double zz =
      2 * a * b * c * c * c * e1 * e2 * beta(0.5 * e2, 0.5 * e2 + 1) * beta(1.5 * e1, e1 + 1);
  return {a * a * k, b * b * k, zz};
}

double Superquadric::surface_area(int n) const {
  const double step  = std::numbers::pi / 2 / n;
  auto         point = [&](int i, int j) {
    const double eta = i * step, w = j * step;
    // The first octant: every cosine and sine is non-negative (clamped against round-off).
    const double ce = std::pow(std::max(0.0, std::cos(eta)), e1);
    const double se = std::pow(std::max(0.0, std::sin(eta)), e1);
    return Vec3{a * ce * std::pow(std::max(0.0, std::cos(w)), e2),
                b * ce * std::pow(std::max(0.0, std::sin(w)), e2), c * se};
  };
  std::vector<Vec3> row0(std::size_t(n) + 1), row1(std::size_t(n) + 1);
  for (int j = 0; j <= n; ++j)
    row0[std::size_t(j)] = point(0, j);
  double area = 0;
  for (int i = 1; i <= n; ++i) {
    for (int j = 0; j <= n; ++j)
      row1[std::size_t(j)] = point(i, j);
    for (std::size_t j = 0; j < std::size_t(n); ++j) {
      area += norm(cross(row0[j + 1] - row0[j], row1[j] - row0[j]));
      area += norm(cross(row1[j] - row1[j + 1], row0[j + 1] - row1[j + 1]));
    }
    std::swap(row0, row1);
  }
  return 8 * 0.5 * area;
}

Superquadric Superquadric::scaled(double factor) const {
  return {a * factor, b * factor, c * factor, e1, e2};
}

VoxelImage voxelize_superquadric(const Superquadric& s, int divisions) {
  s.validate();
  VoxelImage img =
      empty_image({-s.a, -s.b, -s.c}, {s.a, s.b, s.c}, divisions, "superquadric", true);
  for (int k = 0; k < img.nz; ++k)
    for (int j = 0; j < img.ny; ++j)
      for (int i = 0; i < img.nx; ++i)
        img.inside[img.index(i, j, k)] = s.inside(img.center(i, j, k)) ? 1 : 0;
  return img;
}

} // namespace pulvis::dem
