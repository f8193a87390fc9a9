// Wall motion: the reported velocities are the time derivatives of the poses (checked by central
// differences), superposition adds up, and start/stop and lowering depth hold.
#include "dem/walls/wall_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace pulvis;
using namespace pulvis::dem;

TEST(WallMotion, VelocityIsTheDerivativeOfThePose) {
  WallMotion m({LinearMotion{{0.05, 0, 0}, 0.0, 0.1},
                RotationMotion{{0, 1, 0}, {0, 0, 1e-3}, -30.0, 0.0, 1.0},
                VibrationMotion{{0, 0, 1}, 10e-6, 1000.0, 0.0, 1.0}});
  const Vec3 body{0.5e-3, 0, 0.2e-3};
  for (double t : {0.013, 0.05, 0.0777}) {
    const double h  = 1e-7;
    const Vec3   x1 = m.pose(t + h).to_world(body), x0 = m.pose(t - h).to_world(body);
    const Vec3   fd   = (x1 - x0) / (2 * h);
    const auto   pose = m.pose(t);
    const Vec3   v    = pose.velocity_at(pose.to_world(body));
    EXPECT_NEAR(norm(fd - v), 0.0, 1e-6 * norm(v)) << t;
  }
}

TEST(WallMotion, StartStopAndLowering) {
  WallMotion lin({LinearMotion{{0.1, 0, 0}, 0.2, 0.5}});
  EXPECT_EQ(lin.pose(0.1).translation.x, 0.0);
  EXPECT_EQ(lin.pose(0.1).velocity.x, 0.0);
  EXPECT_NEAR(lin.pose(0.3).translation.x, 0.01, 1e-15);
  EXPECT_NEAR(lin.pose(0.9).translation.x, 0.03, 1e-15);
  EXPECT_EQ(lin.pose(0.9).velocity.x, 0.0);
  EXPECT_EQ(lin.end_time(), 0.5);
  WallMotion low({LoweringMotion{100e-6, 0.1, 0.05}});
  EXPECT_NEAR(low.pose(1.0).translation.z, -100e-6, 1e-18);
  EXPECT_NEAR(low.pose(0.125).velocity.z, -100e-6 / 0.05, 1e-12);
}

TEST(WallMotion, CounterRotatingRollerSurfaceSpeed) {
  // A roller of radius R translating at v along +x, rotating at w about +y: the bottom point moves
  // at v - w R (w = v/R is rolling without slip). Counter-rotation, w < 0, drags the powder
  // forward at v + |w| R.
  const double R = 1e-3, v = 0.05, w = -100;
  WallMotion   m({LinearMotion{{v, 0, 0}}, RotationMotion{{0, 1, 0}, {0, 0, 0}, w}});
  const auto   pose   = m.pose(0.01);
  const Vec3   bottom = pose.translation + Vec3{0, 0, -R};
  EXPECT_NEAR(pose.velocity_at(bottom).x, v + std::abs(w) * R, 1e-12);
  const Vec3 top = pose.translation + Vec3{0, 0, R};
  EXPECT_NEAR(pose.velocity_at(top).x, v - std::abs(w) * R, 1e-12);
}

TEST(WallMotion, TwoRotationsAreRefused) {
  EXPECT_ANY_THROW(WallMotion({RotationMotion{}, RotationMotion{}}));
}
