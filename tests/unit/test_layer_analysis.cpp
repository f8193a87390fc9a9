// The layer analysis (dem/analysis/) against exact geometry.
// - A sphere clipped by a box: whole, halves, quarters and eighths cut through its centre, a cap
//   cut by an x face (pi h^2 (3r - h)/3), and additivity over a box split at generic planes, all
//   to round-off: the quadrature is exact up to rounding on each smooth piece (box_packing.hpp).
// - A simple cubic lattice (spacing 2r): any box of whole cells, at any offset, has phi = pi/6.
// - Roughness of a square monolayer of equal spheres (spacing 2R, centres at z = R, substrate at
//   0): the unit cell gives <z> = 5 pi R / 12, <z^2> = 17 pi R^2 / 24, and S_a from
//   2 pi int_0^R |R + s - <z>| s ds (the disk's area element is 2 pi s ds in s = sqrt(R^2 - rho^2))
//   plus the uncovered (4 - pi) R^2 at height 0. The digitisation error comes from nodes within
//   h / sqrt(2) of a rim, where z jumps by at most 2R: a fraction of at most 2 pi R sqrt(2) h /
//   (4 R^2) of the nodes, so |error of <z>| <= 2.3 h and of S_a, S_q within the same order.
// - Q_k: exact for a linear field (Q_k = A_k tr(G) / <A>), sum Q_k = 0 to round-off on a periodic
//   random layer; the dual triangles tile the periodic rectangle (their areas sum to its area).
// - Local packing of a periodic simple cubic lattice: every radical cell is the cube a^3, phi =
//   pi/6.
#include "dem/analysis/anisotropy.hpp"
#include "dem/analysis/box_packing.hpp"
#include "dem/analysis/surface.hpp"
#include "dem/analysis/tessellation.hpp"
#include "dem/clumps/clump_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

using namespace pulvis;
using namespace pulvis::dem;

namespace {
constexpr double kPi = std::numbers::pi;
double           ball(double r) {
            return 4.0 / 3.0 * kPi * r * r * r;
}
} // namespace

TEST(BoxPacking, SphereCutThroughItsCentre) {
  const double r = 3e-5, v = ball(r), big = 1;
  const Vec3   c{1e-4, -2e-4, 5e-5};
  auto         box = [&](double x0, double x1, double y0, double y1, double z0, double z1) {
    return sphere_box_volume(c, r, c + Vec3{x0, y0, z0}, c + Vec3{x1, y1, z1});
  };
  EXPECT_NEAR(box(-big, big, -big, big, -big, big), v, 1e-13 * v);
  EXPECT_NEAR(box(0, big, -big, big, -big, big), v / 2, 1e-13 * v);
  EXPECT_NEAR(box(0, big, 0, big, -big, big), v / 4, 1e-13 * v);
  EXPECT_NEAR(box(-big, 0, 0, big, 0, big), v / 8, 1e-13 * v);
  EXPECT_NEAR(box(0, big, -big, 0, -big, 0), v / 8, 1e-13 * v);
  EXPECT_EQ(box(r, big, -big, big, -big, big), 0.0);
  for (double h : {0.05 * r, 0.4 * r, 1.3 * r}) { // a cap cut by an x face
    const double cap = kPi * h * h * (3 * r - h) / 3;
    EXPECT_NEAR(box(r - h, big, -big, big, -big, big), cap, 1e-13 * v) << h / r;
    EXPECT_NEAR(box(-big, big, -big, h - r, -big, big), cap, 1e-13 * v) << h / r;
  }
}

TEST(BoxPacking, VolumeIsAdditiveOverGenericCuts) {
  const double r = 1.0;
  const Vec3   c{0.1, -0.2, 0.05}, lo{-0.7, -0.9, -0.6}, hi{0.8, 0.5, 0.9};
  const double whole = sphere_box_volume(c, r, lo, hi);
  for (int d = 0; d < 3; ++d)
    for (double cut : {-0.37, 0.11, 0.43}) {
      Vec3 mid_hi = hi, mid_lo = lo;
      mid_hi[d] = cut;
      mid_lo[d] = cut;
      EXPECT_NEAR(sphere_box_volume(c, r, lo, mid_hi) + sphere_box_volume(c, r, mid_lo, hi), whole,
                  1e-13)
          << d << ' ' << cut;
    }
  EXPECT_GT(whole, 0.0);
  EXPECT_LT(whole, ball(r));
}

TEST(BoxPacking, SimpleCubicLatticeAtAnyOffset) {
  const double r = 2e-5, a = 2 * r;
  Grains       g;
  for (int i = -2; i < 12; ++i)
    for (int j = -2; j < 12; ++j)
      for (int k = -2; k < 12; ++k)
        g.add_sphere({i * a, j * a, k * a}, r, std::uint32_t(g.n_grains()));
  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> u(0, 3 * a);
  for (int t = 0; t < 5; ++t) {
    const Vec3 lo{u(rng), u(rng), u(rng)};
    const Vec3 hi = lo + Vec3{3 * a, 4 * a, 2 * a};
    EXPECT_NEAR(box_packing_density(g, lo, hi), kPi / 6, 1e-12) << t;
  }
}

TEST(Surface, SquareMonolayerRoughnessAgainstTheUnitCell) {
  const double R = 1e-5, a = 2 * R;
  const int    n = 8; // periodic in y (the domain's width), an integer number of cells in x
  Grains       g;
  g.period = {0, n * a, 0};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      g.add_sphere({(i + 0.5) * a, (j + 0.5) * a, R}, R, std::uint32_t(i * n + j));
  const double mean = 5 * kPi * R / 12, z2 = 17 * kPi * R * R / 24;
  const double s_q = std::sqrt(z2 - mean * mean);
  const double u   = mean - R; // the disk is below the mean where s < u
  const double s_a =
      ((4 - kPi) * R * R * mean + 2 * kPi * (u * u * u / 3 + R * R * R / 3 - u * R * R / 2)) /
      (4 * R * R);
  double last = 1;
  for (int per : {8, 16, 32, 64}) {
    const double h     = a / per;
    const auto   m     = height_map(g, 0, n * a, 0, n * a, h, 0.0);
    const auto   rough = roughness(m);
    EXPECT_NEAR(rough.mean_height, mean, 2.3 * h) << per;
    EXPECT_NEAR(rough.s_q, s_q, 2.3 * h) << per;
    EXPECT_NEAR(rough.s_a, s_a, 2.3 * h) << per;
    EXPECT_NEAR(rough.covered, kPi / 4, 2.3 * h / R) << per;
    const double err = std::abs(rough.s_q - s_q) / s_q;
    std::printf("h = d/%d: S_q %.4g (exact %.4g), S_a %.4g (exact %.4g)\n", per, rough.s_q, s_q,
                rough.s_a, s_a);
    EXPECT_LT(err, 1.05 * last) << per; // no worse as the grid is refined
    last = err;
  }
  // Along y, a column at distance dx from the centres is covered where |dy| < c = sqrt(R^2 -
  // dx^2), at height R + sqrt(c^2 - dy^2): its mean is (2 c R + pi c^2 / 2) / (2 R).
  const double h    = a / 16;
  const auto   prof = height_profile_x(height_map(g, 0, n * a, 0, n * a, h, 0.0));
  ASSERT_EQ(prof.size(), std::size_t(16 * n));
  for (int i : {0, 3, 8, 12}) {
    const double dx = (i + 0.5) * h - R, c = std::sqrt(R * R - dx * dx);
    EXPECT_NEAR(prof[std::size_t(i)], (2 * c * R + kPi * c * c / 2) / (2 * R), h) << i;
  }
}

namespace {
using P2 = std::array<double, 2>;
struct Layer {
  std::vector<P2>     xy;
  std::vector<double> radius;
};
Layer random_layer(std::size_t n, double lx, double ly, unsigned seed) {
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> ux(0, lx), uy(0, ly), ur(0.8, 1.2);
  Layer                                  l;
  for (std::size_t i = 0; i < n; ++i) {
    l.xy.push_back({ux(rng), uy(rng)});
    l.radius.push_back(0.02 * ur(rng));
  }
  return l;
}
} // namespace

TEST(Anisotropy, PeriodicTrianglesTileTheRectangleAndQSumsToZero) {
  const double lx = 2.0, ly = 1.0;
  const auto   l    = random_layer(800, lx, ly, 5);
  const auto   t    = planar_tessellation(l.xy, l.radius, 0, lx, 0, ly, true, true);
  const auto   tg   = triangle_geometry(l.xy, t.triangles, {lx, ly});
  double       area = 0, cells = 0;
  for (double a : tg.area)
    area += a;
  for (double a : t.area)
    cells += a;
  EXPECT_NEAR(cells, lx * ly, 1e-9);
  EXPECT_NEAR(area, lx * ly, 1e-9);
  const auto q = q_values(l.xy, t.offset, t.triangles, {lx, ly});
  const auto m = moments(q);
  EXPECT_NEAR(m.sum, 0.0, 1e-10 * double(q.size()));
  EXPECT_GT(m.std, 0.0);
}

TEST(Anisotropy, DivergenceOfALinearFieldIsExact) {
  const double lx = 1.0, ly = 1.0;
  const auto   l = random_layer(300, lx, ly, 9);
  const auto   t = planar_tessellation(l.xy, l.radius, 0, lx, 0, ly, false, false);
  ASSERT_GT(t.triangles.size(), 300u);
  // C = G r + c0 with tr G = 0.7.
  const double    gxx = 0.3, gxy = -0.8, gyx = 0.25, gyy = 0.4;
  std::vector<P2> field;
  for (const auto& p : l.xy)
    field.push_back({gxx * p[0] + gxy * p[1] + 0.1, gyx * p[0] + gyy * p[1] - 0.2});
  const auto q         = q_values(l.xy, field, t.triangles, {0, 0});
  const auto tg        = triangle_geometry(l.xy, t.triangles, {0, 0});
  double     mean_area = 0;
  for (double a : tg.area)
    mean_area += a / double(tg.area.size());
  for (std::size_t k = 0; k < q.size(); ++k)
    EXPECT_NEAR(q[k], tg.area[k] * (gxx + gyy) / mean_area, 1e-12) << k;
}

TEST(LocalPacking, PeriodicSimpleCubicLattice) {
  const double r = 1e-5, a = 2.2 * r;
  const int    n = 6;
  Grains       g;
  g.period = {n * a, n * a, n * a};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        g.add_sphere({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, r, std::uint32_t(g.n_grains()));
  const auto lp = local_packing(g, {0, 0, 0}, {n * a, n * a, n * a}, {true, true, true});
  for (std::size_t k = 0; k < g.n_grains(); ++k) {
    EXPECT_NEAR(lp.density[k], ball(r) / (a * a * a), 1e-9) << k;
    EXPECT_TRUE(lp.interior[k]);
  }
}

// Clumps count by their union: a dumbbell of two spheres (radius r, centres 2a apart, a < r)
// has V = 2 (4/3 pi r^3) - V_lens, V_lens = pi (r - a)^2 (2r + a) (2/3) (two caps of height
// r - a); a box that holds the body counts exactly that, one box cut through the neck half of it.
TEST(Grains, ClumpCountsItsUnionVolume) {
  const double   r = 1e-5, a = 0.5e-5;
  ClumpTemplate  t{"dumbbell", {{-a, 0, 0}, {a, 0, 0}}, {r, r}};
  const auto     shape = make_clump_shape(t);
  ParticleStore  p;
  BodyStore      bodies;
  std::uint32_t  next = 0;
  ClumpPlacement where;
  where.scale  = 2.0;
  where.centre = {1e-4, 1e-4, 1e-4};
  (void)add_clump(p, bodies, shape, 0, where, 1000, 0, next, 7);
  p.add({3e-4, 1e-4, 1e-4}, {}, r, 1000, 0, next++); // and a free sphere
  const auto g = grains_of(p, bodies, {shape}, {0, 0, 0});
  ASSERT_EQ(g.n_grains(), 2u);
  ASSERT_EQ(g.n_spheres(), 3u);
  const double s = 2.0, rs = s * r, as = s * a;
  const double lens    = kPi * (rs - as) * (rs - as) * (2 * rs + as) * 2.0 / 3.0;
  const double union_v = 2 * ball(rs) - lens;
  // Free spheres first, then the bodies.
  EXPECT_NEAR(g.volume[1], union_v, 1e-12 * union_v);
  EXPECT_EQ(g.id[1], 7u);
  const Vec3 lo{0.5e-4, 0.5e-4, 0.5e-4}, hi{1.5e-4, 1.5e-4, 1.5e-4};
  EXPECT_NEAR(box_packing_density(g, lo, hi) * 1e-12, union_v, 1e-12 * union_v);
  // Cut through the neck (the body lies along x, its centre on the plane): half of it.
  const Vec3   mid{1e-4, 1.5e-4, 1.5e-4};
  const double half = box_packing_density(g, lo, mid) * (0.5e-4 * 1e-4 * 1e-4);
  EXPECT_NEAR(half, union_v / 2, 1e-12 * union_v);
  EXPECT_NEAR(g.equivalent_radius(0), r, 1e-15);
}
