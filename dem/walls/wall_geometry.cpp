#include "dem/walls/wall_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pulvis::dem {

namespace {
template <class... F> struct Overloaded : F... { using F::operator()...; };
template <class... F> Overloaded(F...) -> Overloaded<F...>;

} // namespace

int contacts(const MeshGeometry& g, const Vec3& c, double r, WallContact* out) {
  return g.contacts(c, r, out, kMaxWallContacts);
}

namespace {
/// Two unit vectors completing `a` to an orthonormal frame.
void frame(const Vec3& a, Vec3& u, Vec3& v) {
  const Vec3 t = std::abs(a.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  u            = normalized(cross(a, t));
  v            = cross(a, u);
}
} // namespace

int wall_contacts(const WallGeometry& g, const Vec3& c, double r, WallContact* out) {
  return std::visit([&](const auto& w) { return contacts(w, c, r, out); }, g);
}

bool multi_contact(const WallGeometry& g) {
  return std::holds_alternative<MeshGeometry>(g);
}

void wall_surface(const WallGeometry& g, std::vector<Vec3>& points,
                  std::vector<std::array<std::uint32_t, 3>>& triangles) {
  points.clear();
  triangles.clear();
  std::visit(Overloaded{
                 [&](const PlaneGeometry& w) {
                   const Vec3 c = w.display_center, u = w.display_u, v = w.display_v;
                   points    = {c - u - v, c + u - v, c + u + v, c - u + v};
                   triangles = {{0, 1, 2}, {0, 2, 3}};
                 },
                 [&](const BoxGeometry& w) {
                   for (int k = 0; k < 8; ++k)
                     points.push_back({k & 1 ? w.upper.x : w.lower.x, k & 2 ? w.upper.y : w.lower.y,
                                       k & 4 ? w.upper.z : w.lower.z});
                   triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
                 },
                 [&](const CylinderGeometry& w) {
                   constexpr int kSeg = 48;
                   Vec3          u, v;
                   frame(w.axis, u, v);
                   for (int e = 0; e < 2; ++e)
                     for (int k = 0; k < kSeg; ++k) {
                       const double a = 2 * std::numbers::pi * k / kSeg;
                       points.push_back(w.base + w.axis * (e * w.length) +
                                        (u * std::cos(a) + v * std::sin(a)) * w.radius);
                     }
                   points.push_back(w.base);
                   points.push_back(w.base + w.axis * w.length);
                   const std::uint32_t c0 = 2 * kSeg, c1 = 2 * kSeg + 1;
                   for (std::uint32_t k = 0; k < kSeg; ++k) {
                     const std::uint32_t k1 = (k + 1) % kSeg;
                     triangles.push_back({k, k1, kSeg + k});
                     triangles.push_back({k1, kSeg + k1, kSeg + k});
                     triangles.push_back({c0, k1, k});
                     triangles.push_back({c1, kSeg + k, kSeg + k1});
                   }
                 },
                 [&](const MeshGeometry& w) {
                   points    = w.vertices();
                   triangles = w.triangles();
                 },
             },
             g);
}

double wall_reach(const WallGeometry& g, const Vec3& from) {
  std::vector<Vec3>                         pts;
  std::vector<std::array<std::uint32_t, 3>> tris;
  wall_surface(g, pts, tris);
  double reach = 0;
  for (const auto& p : pts)
    reach = std::max(reach, norm(p - from));
  return reach;
}

} // namespace pulvis::dem
