// The Euclidean multisphere generator (dem/shapes/): the distance transform against brute force
// (exact), a sphere image gives back one sphere of its radius, an ellipsoid's union volume
// grows towards 4/3 pi a b c with N, stays inside it, and its template is a connected body, the
// superquadric formulas against fine voxel images, the voxelisation of closed STL surfaces (a cube
// exact, a tilted cube to a voxel layer), an open surface and out-of-range options refused.
#include "dem/shapes/euclidean_clump.hpp"
#include "dem/shapes/shape_target.hpp"
#include "dem/shapes/voxel_image.hpp"
#include "dem/walls/mesh_geometry.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

constexpr double kPi = std::numbers::pi;

/// The 12 outward-wound triangles of the cube [0, side]^3, rotated by `angle` about `axis`.
std::vector<std::array<Vec3, 3>> cube_facets(double side, Vec3 axis = {0, 0, 1}, double angle = 0) {
  const Vec3 unit = normalized(axis);
  auto       p    = [&](int i, int j, int k) {
    return rotate(Vec3{i * side, j * side, k * side}, unit, angle);
  };
  // Each face as a quad (a, b, c, d) counter-clockwise seen from outside.
  const int quads[6][4][3] = {
      {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
      {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}};
  std::vector<std::array<Vec3, 3>> out;
  for (const auto& q : quads) {
    const Vec3 a = p(q[0][0], q[0][1], q[0][2]), b = p(q[1][0], q[1][1], q[1][2]),
               c = p(q[2][0], q[2][1], q[2][2]), d = p(q[3][0], q[3][1], q[3][2]);
    out.push_back({a, b, c});
    out.push_back({a, c, d});
  }
  return out;
}

std::string write_stl(const std::string& name, const std::vector<std::array<Vec3, 3>>& facets) {
  const auto path =
      (std::filesystem::temp_directory_path() / fmt::format("pulvis_gen_{}_{}", ::getpid(), name))
          .string();
  std::ofstream out(path);
  out << "solid test\n";
  for (const auto& f : facets) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (const auto& v : f)
      out << fmt::format("vertex {:.17g} {:.17g} {:.17g}\n", v.x, v.y, v.z);
    out << "endloop\nendfacet\n";
  }
  out << "endsolid test\n";
  return path;
}

double relative(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

} // namespace

TEST(DistanceTransform, EqualsBruteForceExactly) {
  std::mt19937                rng(12345);
  std::bernoulli_distribution fg(0.75);
  const int                   nx = 11, ny = 8, nz = 7;
  std::vector<std::uint8_t>   img(std::size_t(nx * ny * nz));
  for (auto& v : img)
    v = fg(rng) ? 1 : 0;
  const auto d   = squared_distance_transform(img, nx, ny, nz);
  auto       idx = [&](int i, int j, int k) { return std::size_t(i + nx * (j + ny * k)); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (int c = 0; c < nz; ++c)
          for (int b = 0; b < ny; ++b)
            for (int a = 0; a < nx; ++a)
              if (!img[idx(a, b, c)])
                best = std::min(best,
                                double((a - i) * (a - i) + (b - j) * (b - j) + (c - k) * (c - k)));
        EXPECT_EQ(d[idx(i, j, k)], best) << i << ' ' << j << ' ' << k;
      }
  // A single background voxel in a corner: D is the squared distance to it everywhere.
  std::vector<std::uint8_t> one(std::size_t(nx * ny * nz), 1);
  one[idx(nx - 1, 0, nz - 1)] = 0;
  const auto d1               = squared_distance_transform(one, nx, ny, nz);
  EXPECT_EQ(d1[idx(0, ny - 1, 0)],
            double((nx - 1) * (nx - 1) + (ny - 1) * (ny - 1) + (nz - 1) * (nz - 1)));
  // No background at all: infinitely far.
  const std::vector<std::uint8_t> full(27, 1);
  EXPECT_EQ(squared_distance_transform(full, 3, 3, 3)[13], std::numeric_limits<double>::infinity());
}

TEST(EuclideanClump, SphereGivesOneSphereOfItsRadius) {
  const double          radius = 3e-5;
  const VoxelImage      img    = voxelize_superquadric({radius, radius, radius, 1, 1}, 40);
  EuclideanClumpOptions opt;
  opt.spheres    = 1;
  const auto gen = euclidean_clump(img, opt, "sphere");
  ASSERT_EQ(gen.clump.size(), 1u);
  EXPECT_LE(std::abs(gen.clump.radius[0] - radius), img.h) << gen.clump.radius[0] / img.h;
  EXPECT_LE(norm(gen.clump.center[0]), img.h);
  validate_template(gen.clump);
}

TEST(EuclideanClump, EllipsoidVolumeImprovesWithSpheres) {
  // The spheres are inscribed: their union fills the ellipsoid only partly (about 59 %, 74 % and
  // 84 % here, see euclidean_clump.hpp), more with more spheres, and never reaches outside it.
  const Superquadric e{2e-5, 1.4e-5, 1e-5, 1, 1};
  const VoxelImage   img    = voxelize_superquadric(e, 50);
  const ShapeTarget  target = target_of_superquadric(e);
  EXPECT_NEAR(target.volume, 4.0 / 3.0 * kPi * e.a * e.b * e.c, 1e-12 * target.volume);
  const Superquadric grown{e.a + img.h, e.b + img.h, e.c + img.h, 1, 1};
  double             previous = 0;
  for (const auto& [n, least] : {std::pair{3, 0.55}, std::pair{10, 0.70}, std::pair{40, 0.80}}) {
    EuclideanClumpOptions opt;
    opt.spheres    = n;
    const auto gen = euclidean_clump(img, opt, "ellipsoid");
    EXPECT_EQ(int(gen.clump.size()), n);
    validate_template(gen.clump); // one connected body, valid radii
    const ClumpMatch m        = match_target(gen.clump, target);
    const double     fraction = m.clump.volume / target.volume;
    EXPECT_GT(fraction, previous) << "N = " << n;
    EXPECT_GT(fraction, least) << "N = " << n;
    EXPECT_LT(fraction, 1.0) << "N = " << n;
    previous = fraction;
    for (std::size_t k = 0; k < gen.clump.size(); ++k) {
      if (k > 0) { // largest first
        EXPECT_LE(gen.clump.radius[k], gen.clump.radius[k - 1]);
      }
      // Inscribed to a voxel: points of the sphere lie inside the ellipsoid grown by h.
      for (int q = 0; q < 200; ++q) {
        const double z = 1 - (2 * q + 1) / 200.0, rho = std::sqrt(1 - z * z),
                     phi = q * kPi * (3 - std::sqrt(5.0));
        const Vec3 p     = gen.clump.center[k] +
                       gen.clump.radius[k] * Vec3{rho * std::cos(phi), rho * std::sin(phi), z};
        EXPECT_TRUE(grown.inside(p)) << "sphere " << k << " of " << n;
      }
    }
  }
}

TEST(EuclideanClump, RadiusCapAndMinimumRadius) {
  const Superquadric    e{2e-5, 1e-5, 1e-5, 1, 1};
  const VoxelImage      img = voxelize_superquadric(e, 30);
  EuclideanClumpOptions opt;
  opt.spheres       = 20;
  const auto all    = euclidean_clump(img, opt);
  opt.r_max_ratio   = 0.5;
  const auto capped = euclidean_clump(img, opt);
  for (double r : capped.clump.radius)
    EXPECT_LE(r, 0.5 * all.clump.radius[0] * (1 + 1e-12));
  opt.r_max_ratio = 1;
  opt.min_radius  = 0.6 * all.clump.radius[0];
  const auto big  = euclidean_clump(img, opt);
  EXPECT_LT(big.clump.size(), 20u);
  EXPECT_EQ(big.stop_reason, "r_min reached");
  for (double r : big.clump.radius)
    EXPECT_GE(r, opt.min_radius);
}

TEST(Superquadric, FormulasMatchFineImages) {
  for (const Superquadric s : {Superquadric{1, 0.8, 0.6, 1, 1}, Superquadric{1, 0.7, 0.5, 0.5, 1.5},
                               Superquadric{1, 0.9, 0.8, 1.8, 0.3}}) {
    const ShapeTarget exact = target_of_superquadric(s);
    const ShapeTarget voxel = target_of_image(voxelize_superquadric(s, 120));
    EXPECT_LT(relative(voxel.volume, exact.volume), 5e-3) << s.e1 << ' ' << s.e2;
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_LT(relative(voxel.principal[k], exact.principal[k]), 1e-2) << k;
  }
  // Areas: the sphere, and the box limit (e -> 0.1 is nearly a box of area 8(ab + bc + ca)).
  EXPECT_LT(relative(Superquadric{1, 1, 1, 1, 1}.surface_area(), 4 * kPi), 1e-5);
  EXPECT_LT(relative(Superquadric{1, 0.5, 0.25, 0.1, 0.1}.surface_area(), 8 * (0.5 + 0.125 + 0.25)),
            0.05);
  EXPECT_THROW(Superquadric({1, 1, 1, 0.05, 1}).validate(), InputError);
  EXPECT_THROW(Superquadric({1, -1, 1, 1, 1}).validate(), InputError);
}

TEST(Voxelize, ClosedCubeExactTiltedCubeToALayer) {
  const double side = 1e-4;
  const auto   path = write_stl("cube.stl", cube_facets(side));
  const auto   img  = voxelize_stl(path, 1, 20);
  EXPECT_DOUBLE_EQ(img.h, side / 20);
  EXPECT_EQ(img.count(), 20u * 20u * 20u); // the column centres lie on the face diagonals
  EXPECT_NEAR(img.volume(), side * side * side, 1e-9 * side * side * side);
  const auto target = target_of_mesh(MeshGeometry::from_stl(path));
  ASSERT_TRUE(target.has_value());
  EXPECT_NEAR(target->volume, side * side * side, 1e-12 * side * side * side);
  EXPECT_NEAR(target->surface_area, 6 * side * side, 1e-12 * side * side);
  for (double p : target->principal)
    EXPECT_NEAR(p, std::pow(side, 5) / 6, 1e-9 * std::pow(side, 5));
  std::filesystem::remove(path);

  // Tilted about a skew axis: the voxel volume is within one voxel layer of the cube's.
  const auto tilted = write_stl("tilted.stl", cube_facets(side, {1, 2, 3}, 0.7));
  const auto timg   = voxelize_stl(tilted, 1, 30);
  EXPECT_LT(std::abs(timg.volume() - side * side * side), 6 * side * side * timg.h);
  std::filesystem::remove(tilted);
}

TEST(Voxelize, OpenSurfaceRefused) {
  auto facets = cube_facets(1e-4);
  facets.pop_back(); // one face half open: three edges lose a triangle
  const auto path = write_stl("open.stl", facets);
  try {
    (void)voxelize_stl(path);
    ADD_FAILURE() << "an open surface was voxelised";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("not closed: 3 of its edges"), std::string::npos) << msg;
  }
  std::filesystem::remove(path);
}

TEST(EuclideanClump, OptionsOutOfRangeRefused) {
  const VoxelImage img     = voxelize_superquadric({1, 1, 1, 1, 1}, 10);
  auto             refused = [&](auto change) {
    EuclideanClumpOptions opt;
    change(opt);
    EXPECT_THROW((void)euclidean_clump(img, opt), InputError);
  };
  refused([](auto& o) { o.spheres = 0; });
  refused([](auto& o) { o.min_radius = -1; });
  refused([](auto& o) { o.min_radius = std::numeric_limits<double>::quiet_NaN(); });
  refused([](auto& o) { o.overlap = 1; });
  refused([](auto& o) { o.overlap = -0.1; });
  refused([](auto& o) { o.r_max_ratio = 0; });
  refused([](auto& o) { o.r_max_ratio = 1.5; });
  EXPECT_THROW((void)voxelize_superquadric({1, 1, 1, 1, 1}, 4), InputError);
  EXPECT_THROW((void)voxelize_superquadric({1, 1, 1, 1, 1}, 100000), InputError);
  EXPECT_THROW((void)euclidean_clump(VoxelImage(3, 3, 3, 1, {}), {}), InputError); // empty
}
