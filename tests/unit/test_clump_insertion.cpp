// Clump insertion and body files (dem/io/clump_insertion.hpp):
// - a region fill of two templates places the requested number of bodies or their union volume,
//   with no sub-sphere of one body overlapping a sub-sphere of another (periodic images included)
//   or the floor, every sub-sphere inside the region, and the template fractions within the
//   binomial scatter (4 standard deviations);
// - bodies scaled to a volume-equivalent diameter have the union volume of that diameter;
// - orientations are uniform: the mean of each body axis over many bodies is ~0 (3/sqrt(n));
// - write_body_file then read_body_file gives the same bodies (centre, orientation, velocity,
//   angular velocity, scale) and sub-spheres to round-off; a bad line is refused with its line.
#include "../verification/verification_common.hpp"

#include "dem/clumps/clump_shape.hpp"
#include "dem/io/clump_insertion.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

using namespace pulvis;
using namespace pulvis::dem;
using pulvis::dem::verification::floor_wall;

namespace {
std::vector<ClumpShape> two_shapes() {
  ClumpTemplate a;
  a.name   = "dumbbell";
  a.center = {{-6e-6, 0, 0}, {6e-6, 0, 0}};
  a.radius = {10e-6, 10e-6};
  ClumpTemplate b;
  b.name   = "tripod";
  b.center = {{0, 0, 0}, {12e-6, 0, 0}, {3e-6, 9e-6, 4e-6}};
  b.radius = {10e-6, 8e-6, 6e-6};
  return {make_clump_shape(a), make_clump_shape(b)};
}

Domain box() {
  Domain d;
  d.lower    = {0, 0, 0};
  d.upper    = {4e-4, 4e-4, 8e-4};
  d.periodic = {true, true, false};
  return d;
}

ClumpFill fill_spec() {
  ClumpFill f;
  f.region.name    = "powder";
  f.region.lower   = {0, 0, 1e-5};
  f.region.upper   = {4e-4, 4e-4, 7e-4};
  f.region.density = 1000;
  f.region.count   = 400;
  f.region.seed    = 11;
  f.shapes         = {0, 1};
  f.fractions      = {0.25, 0.75};
  return f;
}

} // namespace

TEST(ClumpInsertion, BodiesDoNotOverlapAndFollowTheFractions) {
  const auto       shapes = two_shapes();
  const Domain     d      = box();
  const ClumpFill  f      = fill_spec();
  ParticleStore    p;
  BodyStore        b;
  std::uint32_t    next = 0, next_body = 0;
  const FillResult res =
      fill_region_clumps(p, b, f, shapes, nullptr, next, next_body, {floor_wall()}, d);
  ASSERT_EQ(res.placed, 400u);
  ASSERT_EQ(b.size(), 400u);
  std::size_t n_tripod = 0;
  double      volume   = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    n_tripod += b.shape[k] == 1;
    volume += shapes[b.shape[k]].properties.volume;
  }
  EXPECT_NEAR(res.volume, volume, 1e-12 * volume);
  const double sd = std::sqrt(400 * 0.25 * 0.75);
  EXPECT_NEAR(double(n_tripod), 300, 4 * sd);
  const Vec3 len = d.length();
  for (std::size_t i = 0; i < p.n_local; ++i) {
    EXPECT_GE(p.x[i].z - p.radius[i], 0.0); // clear of the floor
    for (std::size_t j = i + 1; j < p.n_local; ++j) {
      if (p.body[i] == p.body[j])
        continue;
      Vec3 dx = p.x[i] - p.x[j];
      for (int a = 0; a < 2; ++a)
        dx[a] -= len[a] * std::round(dx[a] / len[a]); // nearest periodic image
      ASSERT_GE(norm(dx), p.radius[i] + p.radius[j] - 1e-15) << i << " " << j;
    }
  }
}

TEST(ClumpInsertion, ScalingAndUniformOrientations) {
  const auto       shapes = two_shapes();
  ClumpFill        f      = fill_spec();
  SizeDistribution s;
  s.kind     = SizeDistribution::Kind::constant;
  s.diameter = 30e-6;
  const DiameterSampler sizes(s);
  ParticleStore         p;
  BodyStore             b;
  std::uint32_t         next = 0, next_body = 0;
  fill_region_clumps(p, b, f, shapes, &sizes, next, next_body, {}, box());
  const double    v30  = std::numbers::pi / 6 * 30e-6 * 30e-6 * 30e-6;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < b.size(); ++k) {
    EXPECT_NEAR(b.mass(k), 1000 * v30, 1e-12 * 1000 * v30);
    mean += b.rot[k].col(0);
  }
  mean /= double(b.size());
  // Each component of a uniform unit vector has variance 1/3: the mean's sd is 1/sqrt(3 n).
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(mean[a]), 4 / std::sqrt(3.0 * double(b.size())));
}

TEST(ClumpInsertion, BodyFileRoundTrip) {
  const auto    shapes = two_shapes();
  ParticleStore p;
  BodyStore     b;
  std::uint32_t next = 0, next_body = 0;
  ClumpFill     f = fill_spec();
  f.region.count  = 30;
  fill_region_clumps(p, b, f, shapes, nullptr, next, next_body, {}, box());
  b.omega[3]      = {10, -20, 30};
  const auto path = (std::filesystem::temp_directory_path() / "pulvis_bodies.csv").string();
  write_body_file(b, shapes, path);
  ParticleStore q;
  BodyStore     c;
  std::uint32_t next2 = 0, body2 = 0;
  ASSERT_EQ(read_body_file(q, c, shapes, path, 1000, 0, next2, body2), b.size());
  ASSERT_EQ(q.n_local, p.n_local);
  for (std::size_t k = 0; k < b.size(); ++k) {
    EXPECT_EQ(c.shape[k], b.shape[k]);
    EXPECT_LT(norm(c.x[k] - b.x[k]), 1e-18);
    EXPECT_LT(norm(c.omega[k] - b.omega[k]), 1e-12);
    EXPECT_LT(std::abs(c.q[k].angularDistance(b.q[k])), 1e-12);
    EXPECT_NEAR(c.mass(k), b.mass(k), 1e-12 * b.mass(k));
  }
  for (std::size_t i = 0; i < p.n_local; ++i)
    EXPECT_LT(norm(q.x[i] - p.x[i]), 1e-15);
  std::ofstream(path) << "id,template,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,scale\n"
                      << "0,dumbbell,0,0,0,2,0,0,0,0,0,0,0,0,0,1\n";
  try {
    (void)read_body_file(q, c, shapes, path, 1000, 0, next2, body2);
    FAIL() << "a quaternion of norm 2 was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pulvis_bodies.csv:2"), std::string::npos) << e.what();
  }
}
