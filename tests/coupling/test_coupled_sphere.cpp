// A sphere resting on the FEM substrate, steady heat flow through the coupled exchange
// (docs/coupling.md, "The interface": the sub-grid closure; docs/verification.md, "Coupled
// exchange").
//
// Set-up: one sphere (R = 1 mm) at a held overlap xi on the centre of the top face of a plate
// [0, W]^2 x [-L, 0], W = 8 mm, L = 4 mm, k = 16 W/(m K) for sphere, wall material and plate, the
// plate's bottom held at T_0 = 300 K (Dirichlet), its sides insulated, its top the coupled face;
// the sphere at T_p = 400 K with a heat capacity so large (1e20 J/K) that it does not change.
// Explicit exchange with macro steps (1000 s) far above the plate's diffusion time L^2/alpha = 4 s:
// every backward-Euler step of the substrate is a steady solve (the slowest mode keeps
// 1/(1 + 1000 s * 0.62/s) = 1.6e-3 of itself per window), and the staggered iteration
// T_w <- T_0 + R_fe H (T_p - T_w) is a fixed-point iteration of factor H R_fe <= 0.12: after
// 10-12 windows the flow has converged to < 2e-9 (checked: the last two windows agree to 1e-8).
//
// The model's answer, continuum: the contact's constriction on both sides, 1/(4 a k_p) +
// 1/(4 a k_w) = 1/H (the conductance law of dem/heat/heat.hpp, a = sqrt(R xi)), in series with what
// the finite plate adds to a half-space, R_box (box_resistance(), a lattice sum; -0.96 K/W here
// against 1/H = 988 K/W):
//     Q_ref = (T_p - T_0) / (1/H + R_box).
// The FE plate cannot resolve the contact (h >> a): the exchange deposits the heat at a node and
// reads the node temperature, so the plate adds its discrete point resistance R_fe = c/(k h) +
// R_box + O(h^2) instead of R_box; c is the Q1 self-term of a surface node (the discrete Green's
// function at its source scales exactly as 1/h on uniform meshes). So the relative excess
//     x = Q_ref/Q - 1 = (R_fe - R_box) / (1/H + R_box) = c/(k h (1/H + R_box)) ~ 2 c a/h
// (k_p = k_w = k) is the closure error O(a/h) of docs/coupling.md, "The interface". Checked:
//  (0) H = 4 a k_p k_w/(k_p + k_w) with a from the sphere's actual overlap (1e-9);
//  (1) the coupled steady flow equals (T_p - T_0)/(1/H + R_fe) with R_fe measured on the plate
//      alone (a unit deposit, steady), to 1e-7: the exchange adds no error of its own beyond the
//      closure (what remains is the 1e-9 iteration residue and the CG tolerance 1e-12);
//  (2) x h/a is the same on three meshes (h = W/4, W/8, W/16, a/h = 0.016 ... 0.063) within 2 %,
//      i.e. the fitted log-log slope of x against h is -1 within 0.02: the remaining terms are the
//      far field's O(h^2) error against the 1/h self-term, relative O((h/W)^3) = 1.6 % at the
//      coarsest mesh with an O(0.1) constant (the measured drift of x h/a is 0.3 %);
//  (3) at fixed h, doubling a doubles x (within 1 %: R_box/R_c = 1e-3 is the only other term);
//  (4) the error is small when a/h is: 1 - Q/Q_ref < 3 % at a/h = 0.016, and the constant
//      x h / a = 2 c lies between 1 and 3 (c is O(1) for a Q1 surface node: measured 0.875);
//  (5) a substrate 1e4 times more conductive than the sphere: the flow is the isothermal-wall
//      value H (T_p - T_0) within 1 % (the plate's share 4 a k_p (c/h + L/W^2)/k_s ~ 1e-5).
#include "coupling_common.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pulvis;
using namespace pulvis::coupling;
using namespace pulvis::coupling::verification;

namespace {

constexpr double kTp = 400, kT0 = 300;

PlateCase sphere_case(unsigned n, double overlap = 1e-6, double k_plate = 16) {
  PlateCase c;
  c.density    = 1e28; // Hertz spring period ~ 5e8 s: the overlap stays put over 1e4 s
  c.dem_dt     = 1e3;  // one DEM step per window
  c.overlap    = overlap;
  c.k_particle = 16;
  c.k_plate    = k_plate;
  c.cells_xy   = n;
  c.cells_z    = n / 2; // cubic cells, h = W/n
  c.t_particle = {kTp};
  c.t_plate    = kT0;
  return c;
}

struct Steady {
  double q = 0, q_prev = 0; ///< flow into the substrate over the last two windows [W]
  double h = 0, a = 0;      ///< conductance [W/K] and contact radius [m] of the last step
};

Steady run_steady(const PlateCase& c, int windows) {
  Coupled run(c, {});
  Steady  s;
  double  before = 0;
  for (int k = 0; k < windows; ++k) {
    run.window(1);
    s.q_prev = s.q;
    s.q      = (run.exchange->deposited() - before) / c.dem_dt;
    before   = run.exchange->deposited();
  }
  EXPECT_EQ(run.solver.heat().wall_links.size(), 1u);
  s.h = run.solver.heat().wall_links.at(0).h;
  s.a = std::sqrt(c.radius * (c.radius - run.solver.particles().x[0].z));
  // The conductance law with the actual contact radius.
  EXPECT_NEAR(s.h, 4 * s.a * c.k_particle * c.k_plate / (c.k_particle + c.k_plate), 1e-9 * s.h);
  // Converged: the last two windows agree (the iteration error is then below
  // rho/(1 - rho) 1e-8 < 2e-9 for the factor rho = H R_fe < 0.12).
  EXPECT_NEAR(s.q, s.q_prev, 1e-8 * s.q);
  return s;
}

/// The plate alone: steady temperature rise at the top centre per watt deposited there [K/W].
double plate_point_resistance(const PlateCase& c) {
  const auto     settings = substrate_settings(c);
  fem::Substrate plate(settings, MPI_COMM_WORLD);
  const Vec3     centre{0.5 * c.width, 0.5 * c.width, 0};
  const double   dt = 1e3;
  for (int k = 0; k < 6; ++k) { // 1 W; backward Euler steps of 250 diffusion times
    plate.deposit({centre}, {dt});
    plate.advance(dt);
  }
  return (plate.temperature_at({centre})[0] - c.t_plate) / 1.0;
}

struct Closure {
  double h = 0, a = 0, x = 0, err = 0;
};

Closure closure(unsigned n, double overlap, int windows) {
  const PlateCase c     = sphere_case(n, overlap);
  const Steady    s     = run_steady(c, windows);
  const double    r_box = box_resistance(c.k_plate, c.width, c.thickness);
  const double    q_ref = (kTp - kT0) / (1 / s.h + r_box);
  // (1) The exchange is the series of the contact and the FE plate's own point resistance.
  const double r_fe = plate_point_resistance(c);
  EXPECT_NEAR(s.q, (kTp - kT0) / (1 / s.h + r_fe), 1e-7 * s.q) << "n = " << n;
  Closure out;
  out.h   = c.width / n;
  out.a   = s.a;
  out.x   = q_ref / s.q - 1;
  out.err = 1 - s.q / q_ref;
  std::printf("  n = %2u: h = %.3g mm, a/h = %.4f, Q = %.6e W, Q_ref = %.6e W, 1 - Q/Q_ref = %.4f, "
              "x h/a = %.4f, c = k h (R_fe - R_box) = %.5f\n",
              n, 1e3 * out.h, s.a / out.h, s.q, q_ref, out.err, out.x * out.h / s.a,
              c.k_plate * out.h * (r_fe - r_box));
  return out;
}

TEST(CoupledSphere, SteadyFlowApproachesSeriesResistanceAsAOverH) {
  const Closure c4  = closure(4, 1e-6, 12);
  const Closure c8  = closure(8, 1e-6, 12);
  const Closure c16 = closure(16, 1e-6, 10);
  // (2) x = C a/h: x h/a constant, slope -1.
  const double k4 = c4.x * c4.h / c4.a, k8 = c8.x * c8.h / c8.a, k16 = c16.x * c16.h / c16.a;
  EXPECT_NEAR(k8 / k4, 1.0, 0.02);
  EXPECT_NEAR(k16 / k8, 1.0, 0.02);
  const double slope_coarse = std::log(c8.x / c4.x) / std::log(c8.h / c4.h);
  const double slope_fine   = std::log(c16.x / c8.x) / std::log(c16.h / c8.h);
  std::printf(
      "  log-log slope of the excess against h: %.4f (h = W/4 -> W/8), %.4f (W/8 -> W/16)\n",
      slope_coarse, slope_fine);
  EXPECT_NEAR(slope_coarse, -1.0, 0.02);
  EXPECT_NEAR(slope_fine, -1.0, 0.02);
  // (4) Small when a/h is small; the constant is O(1).
  EXPECT_GT(c4.err, 0.0) << "the FE patch average adds resistance";
  EXPECT_LT(c4.err, 0.03);
  EXPECT_GT(k16, 1.0);
  EXPECT_LT(k16, 3.0);
  // (3) At fixed h the excess is proportional to a: overlap x4 = a x2.
  const Closure c8a = closure(8, 4e-6, 12);
  std::printf("  a doubled at h = W/8: excess ratio %.5f (a ratio %.5f)\n", c8a.x / c8.x,
              c8a.a / c8.a);
  EXPECT_NEAR(c8a.a / c8.a, 2.0, 1e-6);
  EXPECT_NEAR(c8a.x / c8.x, 2.0, 0.02);
}

TEST(CoupledSphere, VeryConductiveSubstrateIsAnIsothermalWall) {
  // k_s = 1e4 k_p: the plate is a heat sink at T_0 up to 1e-5 of the contact resistance.
  const PlateCase c     = sphere_case(4, 1e-6, 1.6e5);
  const Steady    s     = run_steady(c, 12);
  const double    h_iso = 4 * s.a * c.k_particle * c.k_plate / (c.k_particle + c.k_plate);
  std::printf("  k_s/k_p = 1e4: Q / (H (T_p - T_0)) = %.8f\n", s.q / (h_iso * (kTp - kT0)));
  EXPECT_NEAR(s.q / (h_iso * (kTp - kT0)), 1.0, 0.01);
  // And H there is the particle-side constriction alone, 4 a k_p, to 1e-4.
  EXPECT_NEAR(h_iso / (4 * s.a * c.k_particle), 1.0, 1.1e-4);
}

} // namespace

int main(int argc, char** argv) {
  pulvis::fem::ParallelSession parallel(argc, argv); // MPI and PETSc for the substrate
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
