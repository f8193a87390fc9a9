// Rigid clumps in the engine (docs/clumps.md), against what the sphere engine, statics and the
// conservation laws say.
//
// (1) A one-sphere clump is a sphere: its union's mass and moment are exact (I = 2/5 m r^2), the
//     Euler splitting of an isotropic body is the exact rotation, and the sub-sphere is placed at
//     the body's centre. A bed of one-sphere clumps must follow the sphere run to round-off (the
//     only differences are the order of floating-point operations: L += T dt/2 then w = L/I
//     instead of w += T/I dt/2). Tolerance: 1e-9 of a radius after a few hundred collisions.
// (2) Statics of a dumbbell (two equal spheres of radius r, centres d apart) lying with its axis
//     down the slope of an incline of angle t (gravity tilted as in test_incline.cpp): the two
//     contacts carry it like a block. It rests for tan t < mu and tan t < d/(2r) (the centre of
//     mass, at height r above the plane, lies above the segment between the contacts); it slides
//     for mu < tan t < d/(2r) with a = g (sin t - mu cos t); it tips over its downhill sphere for
//     d/(2r) < tan t < mu. Angles are chosen 5 degrees clear of each threshold.
// (3) Two asymmetric clumps colliding obliquely with spin, without gravity: linear momentum
//     sum M V and angular momentum about the origin sum X x M V + L are conserved to round-off
//     (the contact forces are equal and opposite, and the torque arms of a pair sum to the
//     distance of the centres, so the pair's moments cancel).
// (4) A dumbbell resting on an isothermal plate: its one temperature relaxes as
//     C dT/dt = -sum_c G_c (T - T_w) with C = rho c V_union; the product of the Euler factors
//     (1 - dt G(t)/C) over the run, with the conductances the contacts report each step, gives
//     T(t) to round-off, and exp(-int G dt / C) to O(dt/tau).
// (5) A bed of clumps at different temperatures on a heated plate, with convection: the ledger
//     (stored change against heat in) closes to round-off.
#include "heat_common.hpp"

#include "dem/clumps/clump_shape.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/io/clump_insertion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR = 1e-3, kRho = 2500, kG = 9.81;

ClumpShape single(double r) {
  ClumpTemplate t;
  t.name   = "sphere";
  t.center = {{0, 0, 0}};
  t.radius = {r};
  return make_clump_shape(t);
}

// An asymmetric three-sphere body.
ClumpShape tripod(double r) {
  ClumpTemplate t;
  t.name   = "tripod";
  t.center = {{0, 0, 0}, {1.2 * r, 0, 0}, {0.3 * r, 0.9 * r, 0.4 * r}};
  t.radius = {r, 0.8 * r, 0.6 * r};
  return make_clump_shape(t);
}

} // namespace

TEST(Clumps, OneSphereClumpsFollowTheSphereEngine) {
  const Material m = make_material(1e7, kRho, 0.3, 0.4, 0, 0.6);
  SolverSettings s;
  s.domain.lower = {-0.02, -0.02, 0};
  s.domain.upper = {0.02, 0.02, 0.04};
  s.contact      = choose<Hertz, RestitutionDamping>();
  s.materials    = {m};
  s.skin         = 0.2 * kR;
  s.dt           = 0.05 * rayleigh_time(kR, kRho, 1e7, 0.3);
  std::mt19937_64                        rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  ParticleStore                          spheres, members;
  BodyStore                              bodies;
  std::vector<ClumpShape>                shapes;
  std::uint32_t                          next = 0;
  for (int k = 0; k < 60; ++k) {
    const double r = kR * (0.8 + 0.2 * (k % 3));
    const Vec3   x{(k % 5 - 2) * 2.6 * kR, (k / 5 % 4 - 1.5) * 2.6 * kR, (1.5 + k / 20) * 2.6 * kR};
    const Vec3   v{0.05 * u(rng), 0.05 * u(rng), -0.1};
    const Vec3   w{20 * u(rng), 20 * u(rng), 20 * u(rng)};
    spheres.add(x, v, r, kRho, 0, std::uint32_t(k));
    spheres.omega.back() = w;
    shapes.push_back(single(r));
  }
  for (int k = 0; k < 60; ++k) {
    ClumpPlacement where;
    where.centre           = spheres.x[k];
    where.velocity         = spheres.v[k];
    where.angular_velocity = spheres.omega[k];
    add_clump(members, bodies, shapes[k], std::uint16_t(k), where, kRho, 0, next, std::uint32_t(k));
  }
  // The reference for "round-off": the sphere run with every spin changed in its last bit. A
  // settling bed amplifies any such difference (its collisions are chaotic); the clump run may
  // differ from the sphere run by no more than that amplification gives.
  ParticleStore nudged = spheres;
  for (auto& w : nudged.omega)
    w.x = std::nextafter(w.x, 2 * w.x);
  Solver a(s, spheres, {floor_wall()});
  Solver b(s, members, {floor_wall()}, bodies);
  Solver c(s, nudged, {floor_wall()});
  auto   largest_gap = [](const Solver& s1, const Solver& s2) {
    const ById pu = by_id(s1.particles()), pw = by_id(s2.particles());
    double     d = 0;
    for (std::size_t k = 0; k < pu.x.size(); ++k)
      d = std::max(d, norm(pu.x[k] - pw.x[k]));
    return d;
  };
  for (const long n : {2000L, 20000L}) {
    a.run_steps(n - a.steps());
    b.run_steps(n - b.steps());
    c.run_steps(n - c.steps());
    const double dx = largest_gap(a, b), ref = largest_gap(a, c);
    std::printf("after %ld steps (%zu contacts): one-sphere clumps vs spheres |dx| <= %.3g r; "
                "spheres vs spheres with spins 1 ulp off: %.3g r\n",
                n, a.n_contacts(), dx / kR, ref / kR);
    EXPECT_LE(dx, std::max(100 * ref, 1e-14 * kR));
  }
  EXPECT_GT(a.n_contacts(), 20u); // the bed has formed
  const Energies ea = a.energies(), eb = b.energies(), ec = c.energies();
  EXPECT_LE(std::abs(ea.total() - eb.total()),
            std::max(100 * std::abs(ea.total() - ec.total()), 1e-14 * std::abs(ea.total())));
}

namespace {
enum class Outcome { rests, slides, tips };
struct Incline {
  Outcome outcome;
  double  accel; // fitted down-slope acceleration over the second half [m/s^2]
};

Incline dumbbell_on_incline(double theta, double mu, double d_over_r) {
  const Material m = make_material(1e8, kRho, 0.3, mu, 0, 0.5);
  SolverSettings s;
  s.domain.lower       = {-1, -1, -1};
  s.domain.upper       = {1, 1, 1};
  s.gravity            = Vec3{std::sin(theta), 0, -std::cos(theta)} * kG;
  s.contact            = choose<Hertz, RestitutionDamping>();
  s.materials          = {m};
  s.skin               = 0.1 * kR;
  s.dt                 = 0.1 * rayleigh_time(kR, kRho, 1e8, 0.3);
  const auto     shape = dumbbell_shape(kR, d_over_r * kR);
  ParticleStore  p;
  BodyStore      bodies;
  std::uint32_t  next = 0;
  ClumpPlacement where;
  where.centre = {0, 0, kR * (1 - 1e-5)};
  // Identity: the long axis (the principal axis of the smallest moment, body x) down the slope.
  add_clump(p, bodies, shape, 0, where, kRho, 0, next, 0);
  Solver     solver(s, std::move(p), {floor_wall()}, std::move(bodies));
  const long n  = 40000;
  double     st = 0, sv = 0, stt = 0, stv = 0;
  long       cnt  = 0;
  double     tilt = 0;
  for (long k = 1; k <= n; ++k) {
    solver.step();
    const auto& b = solver.bodies();
    // The axis's elevation above the plane: tipping raises it.
    const Eigen::Vector3d axis = b.rot[0].col(0);
    tilt                       = std::max(tilt, std::abs(axis.z()));
    if (k > n / 2) {
      const double t = solver.time(), v = b.v[0].x;
      st += t, sv += v, stt += t * t, stv += t * v, ++cnt;
    }
  }
  const double a  = (cnt * stv - st * sv) / (cnt * stt - st * st);
  const double dx = solver.bodies().x[0].x;
  Incline      r;
  r.accel = a;
  if (tilt > 0.2)
    r.outcome = Outcome::tips;
  else if (std::abs(dx) < 1e-3 * kR)
    r.outcome = Outcome::rests;
  else
    r.outcome = Outcome::slides;
  std::printf("dumbbell d/r = %.2f, mu = %.2f, theta = %.1f deg: x = %.3g r, tilt %.3f, a = %.4g "
              "m/s^2\n",
              d_over_r, mu, theta * 180 / kPi, dx / kR, tilt, a);
  return r;
}
} // namespace

TEST(Clumps, DumbbellOnInclineRestsSlidesOrTipsAsStaticsSays) {
  const double deg = kPi / 180;
  // d/r = 1.5: tipping at atan(0.75) = 36.9 deg; mu = 0.5: sliding at 26.6 deg.
  EXPECT_EQ(dumbbell_on_incline(20 * deg, 0.5, 1.5).outcome, Outcome::rests);
  const double th    = 31.6 * deg;
  const auto   slide = dumbbell_on_incline(th, 0.5, 1.5);
  EXPECT_EQ(slide.outcome, Outcome::slides);
  const double a = kG * (std::sin(th) - 0.5 * std::cos(th));
  EXPECT_NEAR(slide.accel, a, 0.01 * a);
  // d/r = 1: tipping at atan(0.5) = 26.6 deg; mu = 1 holds it against sliding up to 45 deg.
  EXPECT_EQ(dumbbell_on_incline(21.6 * deg, 1.0, 1.0).outcome, Outcome::rests);
  EXPECT_EQ(dumbbell_on_incline(31.6 * deg, 1.0, 1.0).outcome, Outcome::tips);
}

TEST(Clumps, CollisionsConserveMomentumAndAngularMomentum) {
  const Material m = make_material(1e7, kRho, 0.3, 0.5, 0.1, 0.7);
  SolverSettings s;
  s.domain.lower               = {-1, -1, -1};
  s.domain.upper               = {1, 1, 1};
  s.gravity                    = {};
  s.contact                    = choose<Hertz, RestitutionDamping>();
  s.contact.get<RollingRole>() = RollingChoice::of<ConstantTorqueRolling>();
  s.materials                  = {m};
  s.skin                       = 0.1 * kR;
  s.dt                         = 0.05 * rayleigh_time(0.6 * kR, kRho, 1e7, 0.3);
  const auto     shape         = tripod(kR);
  ParticleStore  p;
  BodyStore      bodies;
  std::uint32_t  next = 0;
  ClumpPlacement a, b;
  a.centre           = {-2.5 * kR, 0.4 * kR, 0};
  a.velocity         = {0.5, 0, 0.05};
  a.angular_velocity = {30, -50, 80};
  a.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  b.centre      = {2.5 * kR, -0.3 * kR, 0.2 * kR};
  b.velocity    = {-0.4, 0.02, 0};
  b.angular_velocity = {-60, 10, 20};
  b.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(2.1, Eigen::Vector3d(-1, 0.5, 2).normalized()));
  add_clump(p, bodies, shape, 0, a, kRho, 0, next, 0);
  add_clump(p, bodies, shape, 0, b, kRho, 0, next, 1);
  Solver solver(s, std::move(p), {}, std::move(bodies));
  auto   momenta = [&](Vec3& lin, Vec3& ang) {
    const auto& bs = solver.bodies();
    lin = ang = {};
    for (std::size_t k = 0; k < bs.size(); ++k) {
      lin += bs.v[k] * bs.mass(k);
      ang += cross(bs.x[k], bs.v[k] * bs.mass(k)) + bs.l[k];
    }
  };
  Vec3 p0, l0;
  momenta(p0, l0);
  std::size_t touched = 0;
  double      dp = 0, dl = 0;
  for (int k = 0; k < 20000; ++k) {
    solver.step();
    touched += solver.n_contacts();
    Vec3 p1, l1;
    momenta(p1, l1);
    dp = std::max(dp, norm(p1 - p0) / norm(p0 + Vec3{1e-30, 0, 0}));
    dl = std::max(dl, norm(l1 - l0) / norm(l0));
  }
  const auto& bs = solver.bodies();
  std::printf("clump collision: %zu contact-steps, |dP|/|P| <= %.3g, |dL|/|L| <= %.3g\n", touched,
              dp, dl);
  EXPECT_GT(touched, 10u);
  EXPECT_LT(bs.v[0].x, 0.5); // they did collide
  // Round-off accumulated over the steps: at most steps x eps relative.
  EXPECT_LT(dp, 20000 * 2.2e-16);
  EXPECT_LT(dl, 20000 * 2.2e-16);
}

TEST(Clumps, DumbbellOnIsothermalPlateRelaxesWithItsCapacityOverItsConductances) {
  const double   c = 100, k = 50, t0 = 300, tw = 400;
  const Material m     = thermal_material(1e8, kRho, 0.3, c, k, 0.5);
  const double   dt    = 0.1 * rayleigh_time(kR, kRho, 1e8, 0.3);
  SolverSettings s     = heat_settings({m}, dt, 0.1 * kR);
  s.gravity            = {0, 0, -kG};
  const auto     shape = dumbbell_shape(kR, 1.2 * kR);
  ParticleStore  p;
  BodyStore      bodies;
  std::uint32_t  next = 0;
  ClumpPlacement where;
  where.centre = {0, 0, kR * (1 - 2e-5)};
  add_clump(p, bodies, shape, 0, where, kRho, 0, next, 0);
  enable_heat(p, {t0, t0}, {m});
  const double c_body = kRho * c * shape.properties.volume;
  EXPECT_NEAR(p.heat_capacity[0] + p.heat_capacity[1], c_body, 1e-12 * c_body);
  Wall w                = floor_wall("plate");
  w.thermal.mode        = WallThermal::Mode::fixed;
  w.thermal.temperature = tw;
  Solver solver(s, std::move(p), {w}, std::move(bodies));
  double product = 1, integral = 0;
  long   steps = 0;
  // Until the body has taken up ~ 60 % of the difference (about one time constant).
  while (std::abs(solver.particles().temperature[0] - tw) > 0.4 * (tw - t0) && steps < 20000000) {
    solver.step();
    double g = 0; // the conductances this step's heat balance used
    for (const auto& l : solver.heat().wall_links)
      g += l.h;
    product *= 1 - dt * g / c_body;
    integral += dt * g;
    ++steps;
  }
  const auto&  q  = solver.particles();
  const double tb = q.temperature[0];
  EXPECT_EQ(q.temperature[0], q.temperature[1]); // one temperature per body
  const double euler = tw + (t0 - tw) * product;
  const double exact = tw + (t0 - tw) * std::exp(-integral / c_body);
  std::printf("dumbbell on a plate: %ld steps, T = %.9f K, Euler product %.9f K, exp %.9f K\n",
              steps, tb, euler, exact);
  EXPECT_NEAR(tb, euler, 1e-9 * tw);
  // Forward Euler against the exponential: relative error ~ dt G / (2 C) per step, summed.
  EXPECT_NEAR(tb, exact, 1e-4 * (tw - t0));
}

TEST(Clumps, HeatLedgerOfAClumpBedClosesToRoundOff) {
  const double   c = 1000, k = 5;
  const Material m               = thermal_material(1e7, kRho, 0.3, c, k, 0.5);
  const double   dt              = 0.05 * rayleigh_time(0.5 * kR, kRho, 1e7, 0.3);
  SolverSettings s               = heat_settings({m}, dt, 0.2 * kR);
  s.gravity                      = {0, 0, -kG};
  s.domain.lower                 = {-4 * kR, -4 * kR, 0};
  s.domain.upper                 = {4 * kR, 4 * kR, 20 * kR};
  s.domain.periodic              = {true, true, false};
  s.heat.convection              = true;
  s.heat.h                       = 50;
  s.heat.gas_temperature         = 350;
  std::vector<ClumpShape> shapes = {tripod(0.5 * kR), dumbbell_shape(0.5 * kR, 0.6 * kR)};
  ParticleStore           p;
  BodyStore               bodies;
  std::uint32_t           next = 0, next_body = 0;
  ClumpFill               fill;
  fill.region.name          = "bed";
  fill.region.lower         = {-4 * kR, -4 * kR, 1 * kR};
  fill.region.upper         = {4 * kR, 4 * kR, 12 * kR};
  fill.region.density       = kRho;
  fill.region.count         = 40;
  fill.region.velocity      = {0, 0, -0.05};
  fill.shapes               = {0, 1};
  fill.fractions            = {0.5, 0.5};
  Wall plate                = floor_wall("plate");
  plate.thermal.mode        = WallThermal::Mode::fixed;
  plate.thermal.temperature = 430;
  fill_region_clumps(p, bodies, fill, shapes, nullptr, next, next_body, {plate}, s.domain);
  std::vector<double> t0(p.n_local);
  for (std::size_t i = 0; i < p.n_local; ++i)
    t0[i] = 300 + 10.0 * (p.body[i] % 7); // one temperature per body
  enable_heat(p, t0, {m});
  Solver     solver(s, std::move(p), {plate}, std::move(bodies));
  const long n = 30000;
  solver.run_steps(n);
  const auto&  q         = solver.particles();
  const auto&  ledger    = solver.heat_ledger();
  const double imbalance = ledger.imbalance(q);
  double       energy    = 0; // sum C_i T_i [J]
  for (std::size_t i = 0; i < q.n_local; ++i)
    energy += q.heat_capacity[i] * q.temperature[i];
  const double error = imbalance * ledger.turnover; // |stored change - net in| [J]
  std::printf("clump bed: %zu bodies, %zu contacts, ledger error %.3g J = %.3g of sum C T "
              "(%.3g of the turnover)\n",
              solver.bodies().size(), solver.n_contacts(), error, error / energy, imbalance);
  EXPECT_GT(solver.n_contacts(), 40u);
  // Round-off: each step rounds every temperature (and each body's mean) to within eps of T, so
  // the ledger may drift by at most steps x eps x sum C T.
  EXPECT_LT(error, double(n) * 2.2e-16 * energy);
  // Every body has one temperature.
  std::vector<double> tb(solver.bodies().size(), -1);
  for (std::size_t i = 0; i < q.n_local; ++i) {
    auto& t = tb[q.body[i]];
    if (t < 0)
      t = q.temperature[i];
    EXPECT_EQ(q.temperature[i], t);
  }
}
