// Packing density of a layer (dem/analysis/packing.hpp) against exact geometry.
// - A sphere's volume clipped to a slab: whole (4/3 pi r^3), cut at its centre (half), a cap of
//   height h (pi h^2 (3r - h)/3), outside (0).
// - A simple cubic monolayer (spacing 2r, the slab of height 2r centred on the spheres) has the
//   solid fraction pi/6 in every bin; with the slab half as high and on the centres it is the
//   fraction of a half-sphere in a half-cell, pi/6 again; shifted to hold only caps of height r/2
//   the fraction is that cap's volume over the cell's. All to round-off (1e-12).
#include "dem/analysis/packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace pulvis::dem;

TEST(Packing, SphereSlabVolumeIsExact) {
  const double r = 2e-5, pi = std::numbers::pi, v = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(sphere_slab_volume(0, r, -1, 1), v, 1e-12 * v);
  EXPECT_NEAR(sphere_slab_volume(0, r, 0, 1), 0.5 * v, 1e-12 * v);
  const double h = 0.3 * r;
  EXPECT_NEAR(sphere_slab_volume(0, r, r - h, 1), pi * h * h * (3 * r - h) / 3, 1e-12 * v);
  EXPECT_EQ(sphere_slab_volume(0, r, 2 * r, 3 * r), 0.0);
}

TEST(Packing, SimpleCubicMonolayer) {
  const double  r = 25e-6, a = 2 * r, pi = std::numbers::pi;
  const int     nx = 40, ny = 6;
  ParticleStore p;
  std::uint32_t id = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      p.add({(i + 0.5) * a, (j + 0.5) * a, r}, {}, r, 1000, 0, id++);
  const double width = ny * a;
  const auto   full  = packing_profile(p, 0, nx * a, 8, 0, 2 * r, width);
  ASSERT_EQ(full.density.size(), 8u);
  for (double d : full.density)
    EXPECT_NEAR(d, pi / 6, 1e-12);
  EXPECT_NEAR(full.mean, pi / 6, 1e-12);
  EXPECT_NEAR(full.x.front(), 0.5 * nx * a / 8, 1e-15);
  const auto half = packing_profile(p, 0, nx * a, 4, r, r, width);
  for (double d : half.density)
    EXPECT_NEAR(d, pi / 6, 1e-12);
  const double h    = 0.5 * r; // slab [3r/2, 2r + ...]: the top caps of height r/2 only
  const auto   caps = packing_profile(p, 0, nx * a, 5, 2 * r - h, 4 * r, width);
  const double cap  = pi * h * h * (3 * r - h) / 3;
  for (double d : caps.density)
    EXPECT_NEAR(d, cap / (a * a * 4 * r), 1e-12);
  // Spheres outside [x0, x1) are not counted.
  const auto part = packing_profile(p, 0, 10 * a, 10, 0, 2 * r, width);
  for (double d : part.density)
    EXPECT_NEAR(d, pi / 6, 1e-12);
}

// A two-sphere clump (equal spheres r, centres d apart, in one bin of the slab): with the
// template's factor V_union / (2 V_sphere) it counts its union volume once, 2 V - V_lens with the
// lens pi (2r - d)^2 (d^2 + 4 d r) / (12 d); without, twice the lens.
TEST(Packing, ClumpCountsItsUnionVolume) {
  const double r = 2e-5, d = 2.4e-5, pi = std::numbers::pi;
  const double v    = 4.0 / 3.0 * pi * r * r * r,
               lens = pi * (2 * r - d) * (2 * r - d) * (d * d + 4 * d * r) / (12 * d);
  ParticleStore p;
  p.add({1e-4 - d / 2, 5e-5, 5e-5}, {}, r, 1000, 0, 0);
  p.add({1e-4 + d / 2, 5e-5, 5e-5}, {}, r, 1000, 0, 1);
  const double factor = (2 * v - lens) / (2 * v);
  const double cell   = 2e-4 * 1e-4 * 1e-4;
  const auto   naive  = packing_profile(p, 0, 2e-4, 1, 0, 1e-4, 1e-4);
  const auto   clump  = packing_profile(p, 0, 2e-4, 1, 0, 1e-4, 1e-4, {factor, factor});
  EXPECT_NEAR(naive.mean * cell, 2 * v, 1e-12 * v);
  EXPECT_NEAR(clump.mean * cell, 2 * v - lens, 1e-12 * v);
}
