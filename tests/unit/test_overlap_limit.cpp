// The depth limit (contact.max_overlap_fraction) and what a failure names.
//
// (1) The pair kernel measures a contact's depth against the smaller particle's size, at most
//     r_i + r_j (where the two centres would pass each other): for spheres the smaller radius.
//     Exact: overlap / min(s_i, s_j, r_i + r_j) of the placed overlaps.
// (2) A clump is one particle: its small sub-sphere pressed into the plate to 60 % of its own
//     radius is 12 % of the body's volume-equivalent radius, and the run goes on under a 50 %
//     limit; a sphere of the sub-sphere's radius at the same depth stops it. Exact to round-off:
//     the volume-equivalent radius is (3 V / 4 pi)^(1/3) of the union's volume.
//     Bodies read from a file are refused by the same measure (check_file_bodies).
// (3) A kinematic squeeze through a particle: a press moving down onto a large sphere drives it
//     into a small one below it, whose plate contact is the deepest; the press touches only the
//     large one, and the failure names the press and that particle.
#include "../verification/verification_common.hpp"

#include "dem/clumps/clump_shape.hpp"
#include "dem/contact/contact_laws.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/engine/pair_kernel.hpp"
#include "dem/engine/solver.hpp"
#include "dem/io/clump_insertion.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

using namespace pulvis;
using namespace pulvis::dem;
using pulvis::dem::verification::floor_wall;

namespace {

constexpr double kR = 1e-3, kRho = 2500;

Material material() {
  return verification::make_material(1e8, kRho, 0.3, 0.5, 0, 0.5);
}

SolverSettings settings(double r_min) {
  SolverSettings s;
  s.domain.lower         = {-0.01, -0.01, -0.01};
  s.domain.upper         = {0.01, 0.01, 0.01};
  s.contact              = choose<Hertz, RestitutionDamping>();
  s.materials            = {material()};
  s.skin                 = 0.1 * r_min;
  s.dt                   = 0.05 * rayleigh_time(r_min, kRho, 1e8, 0.3);
  s.max_overlap_fraction = 0.5;
  return s;
}

} // namespace

TEST(OverlapLimit, PairDepthCountsAgainstTheSizesAtMostTheSumOfRadii) {
  const auto      models = choose<Hertz, RestitutionDamping>();
  const PairTable pairs({material()}, models);
  Domain          dom;
  dom.lower      = {-0.01, -0.01, -0.01};
  dom.upper      = {0.01, 0.01, 0.01};
  const double r = 0.1 * kR;
  // Pair A-B: two small spheres 6/10 of r_i + r_j into each other; pair C-D: a small one 0.4 r
  // into a large one, far from the first pair.
  ParticleStore p;
  p.add({0, 0, 0}, {}, r, kRho, 0, 0);
  p.add({0.8 * r, 0, 0}, {}, r, kRho, 0, 1);
  p.add({5 * kR, 0, 0}, {}, r, kRho, 0, 2);
  p.add({5 * kR + 4.6 * r, 0, 0}, {}, 4 * r, kRho, 0, 3);
  NeighborList list;
  list.build(p, dom, 0.1 * r);
  const double dt = 0.05 * rayleigh_time(r, kRho, 1e8, 0.3);

  // Spheres: the smaller radius, 1.2 for the first pair.
  const PairStats spheres = pair_forces(make_contact_law(models), p, list, pairs, dt);
  EXPECT_NEAR(spheres.max_overlap, 1.2, 1e-12);
  // Sizes of clumps much larger than the spheres: the first pair counts against r_i + r_j (0.6),
  // the second against the smaller size (0.4 r / 2 r = 0.2 < 0.6).
  std::vector<double> size(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    size[i] = p.id[i] == 2 ? 2 * r : 20 * r;
  ParticleStore   q = p;
  const PairStats clumps =
      pair_forces(make_contact_law(models), q, list, pairs, dt, nullptr, 0, size.data());
  EXPECT_NEAR(clumps.max_overlap, 0.6, 1e-12);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] < 2)
      size[i] = 0.5 * r; // sizes below the radii: the smaller size counts, 1.2 r / 0.5 r
  const PairStats small =
      pair_forces(make_contact_law(models), q, list, pairs, dt, nullptr, 0, size.data());
  EXPECT_NEAR(small.max_overlap, 2.4, 1e-12);
}

TEST(OverlapLimit, AClumpsDepthCountsAgainstItsVolumeEquivalentRadius) {
  // A sphere of radius R with a bump of radius 0.2 R whose centre is 1.1 R from the sphere's.
  ClumpTemplate t;
  t.name                 = "bump";
  t.center               = {{0, 0, 0}, {1.1 * kR, 0, 0}};
  t.radius               = {kR, 0.2 * kR};
  const ClumpShape shape = make_clump_shape(t);
  const double     r_eq  = std::cbrt(3 * shape.properties.volume / (4 * std::numbers::pi));
  ASSERT_GT(r_eq, kR);
  // The bump's offset from the centre of mass, turned to point down.
  Vec3 bump, big;
  for (std::size_t k = 0; k < 2; ++k)
    (shape.spheres.radius[k] < kR ? bump : big) = shape.spheres.center[k];
  ClumpPlacement where;
  where.orientation =
      Eigen::Quaterniond::FromTwoVectors(to_eigen(bump / norm(bump)), Eigen::Vector3d(0, 0, -1));
  const double depth = 0.12 * kR; // 60 % of the bump's radius
  where.centre       = {0, 0, norm(bump) + 0.2 * kR - depth};
  ASSERT_GT(where.centre.z + norm(big) - kR, 0.1 * kR); // only the bump touches the floor
  ParticleStore p;
  BodyStore     bodies;
  std::uint32_t next = 0;
  add_clump(p, bodies, shape, 0, where, kRho, 0, next, 0);
  Solver clump(settings(0.2 * kR), std::move(p), {floor_wall()}, std::move(bodies));
  EXPECT_NEAR(clump.max_overlap_fraction(), depth / r_eq, 1e-9 * depth / r_eq);
  EXPECT_NO_THROW(clump.run_steps(20));

  // The same body as read from a file passes the check of file bodies; sunk to 0.6 of its
  // volume-equivalent radius, it is refused.
  {
    ParticleStore  q;
    BodyStore      qb;
    std::uint32_t  id   = 0;
    const Wall     fw   = floor_wall();
    const Domain   dom  = settings(kR).domain;
    ClumpPlacement deep = where;
    deep.centre.z -= 0.6 * r_eq - depth;
    add_clump(q, qb, shape, 0, where, kRho, 0, id, 0);
    EXPECT_NO_THROW(check_file_bodies(q, {7}, "bodies.csv", {fw}, dom, 0.5, kRho));
    ParticleStore d;
    BodyStore     db;
    id = 0;
    add_clump(d, db, shape, 0, deep, kRho, 0, id, 0);
    EXPECT_THROW(check_file_bodies(d, {7}, "bodies.csv", {fw}, dom, 0.5, kRho), InputError);
  }

  ParticleStore s;
  s.add({0, 0, 0.2 * kR - depth}, {}, 0.2 * kR, kRho, 0, 0);
  Solver sphere(settings(0.2 * kR), std::move(s), {floor_wall()});
  EXPECT_NEAR(sphere.max_overlap_fraction(), 0.6, 1e-12);
  EXPECT_THROW(sphere.step(), RunError);
}

TEST(OverlapLimit, ASqueezeThroughAParticleNamesTheWallThatDrivesIt) {
  // Small sphere (id 0, r = R/2) 70 % of its radius into the floor; large sphere (id 1, r = R)
  // on it; a press moving down at 1 m/s touching the large one only.
  const double  rs = 0.5 * kR, depth = 0.35 * kR;
  const double  z_small = rs - depth, z_large = z_small + rs + kR - 0.01 * kR;
  ParticleStore p;
  p.add({0, 0, z_small}, {}, rs, kRho, 0, 0);
  p.add({0, 0, z_large}, {}, kR, kRho, 0, 1);
  BoxGeometry press;
  press.lower = {-2 * kR, -2 * kR, z_large + kR - 0.01 * kR};
  press.upper = {2 * kR, 2 * kR, z_large + 3 * kR};
  Wall   moving("press", press, 0, WallMotion({LinearMotion{{0, 0, -1}}}));
  Solver solver(settings(rs), std::move(p), {floor_wall(), moving});
  solver.start_motion();
  try {
    solver.step();
    FAIL() << "a contact at 70 % of the smaller radius did not stop the run";
  } catch (const RunError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("kinematic squeeze: wall 'press'"), std::string::npos) << what;
    EXPECT_NE(what.find("through particle 1"), std::string::npos) << what;
    EXPECT_NE(what.find("wall 'floor'"), std::string::npos) << what; // the deepest contact
    std::printf("%s\n", what.c_str());
  }
}
