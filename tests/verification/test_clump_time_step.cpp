// The automatic time step of a clump scene (dem/io/scene.cpp, choose_time_step): a contact on a
// sub-sphere moves the body, with the effective mass of contact_mass_fraction
// (dem/clumps/clump_shape.hpp), not the sub-sphere's own mass.
// - contact_mass_fraction: 1 for a one-sphere clump (to round-off); for a dumbbell the closed form
//   from its union's exact moments (normal: 1/(1 + V (d/2)^2 / I_perp); any direction at any
//   surface point: 7/2 over 1 + V times the largest lever term, a parabola's top, below).
// - A one-sphere clump scene gets the step of the same sphere scene (to round-off): the rule
//   reduces to the sphere rule it generalises.
// - Collisions of elongated rods of four sub-spheres at the scene's design closing speed, at the
//   automatic step, in the orientation of the largest lever (tip on tip, the normal across both
//   rods) and head on: every contact lasts at least kMinStepsPerContact steps (the rule's
//   promise), without damping and friction the energy after the collision is the energy before to
//   within the error velocity Verlet makes at that resolution for spheres (measured in the same
//   test on the sphere scene's own step, times 2), and with friction, damping and spins the
//   bodies leave with the velocities of a run at an eighth of the step within 1 % of the impact
//   speed.
#include "verification_common.hpp"

#include "dem/clumps/clump_shape.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/engine/solver.hpp"
#include "dem/io/scene.hpp"

#include "base/scene_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

constexpr double kD = 40e-6; // volume-equivalent diameter of every body [m]

/// x as YAML reads it back exactly.
std::string num(double x) {
  std::ostringstream out;
  out << std::setprecision(17) << x;
  return out.str();
}

/// A scene of two particles of diameter d: bodies of the template `spheres` ("[x, y, z, r]" rows,
/// scaled to the volume-equivalent d), or spheres if `spheres` is empty.
DemScene two_particles(const std::string& spheres, double d, double friction, double restitution) {
  const bool  clumps = !spheres.empty();
  std::string text   = R"(pulvis: 1
domain: {lower: [-1e-3, -1e-3, -1e-3], upper: [1e-3, 1e-3, 1e-3]}
gravity: [0, 0, 0]
contact: {normal: hertz, damping: restitution}
materials:
  powder: {density: 1000, youngs_modulus: 1.0e6, poisson_ratio: 0.3, friction: )" +
                     num(friction) + ", restitution: " + num(restitution) + "}\n";
  if (clumps)
    text += "templates:\n  - name: body\n    spheres: " + spheres + "\n";
  text += R"(particles:
  - material: powder
    region: {lower: [-0.5e-3, -0.5e-3, -0.5e-3], upper: [0.5e-3, 0.5e-3, 0.5e-3]}
    count: 2
)";
  if (clumps)
    text += "    templates: {body: 1}\n";
  text += "    diameter: {distribution: constant, value: " + num(d) +
          "}\ntime: {end: 0.01, max_speed: 0.5}\n";
  return read_dem_scene(SceneNode::load_string(text, "clump_time_step.yaml"), false);
}

DemScene scene(const std::string& spheres, double friction, double restitution) {
  return two_particles(spheres, kD, friction, restitution);
}

DemScene sphere_scene(double d, double friction, double restitution) {
  return two_particles("", d, friction, restitution);
}

const std::string kSphere = "[[0, 0, 0, 10e-6]]";
const std::string kRod    = "[[-18e-6, 0, 0, 10e-6], [-6e-6, 0, 0, 10e-6], [6e-6, 0, 0, 10e-6], "
                            "[18e-6, 0, 0, 10e-6]]";

struct Collision {
  double      energy_change = 0; ///< |E_after - E_before| / E_before
  std::size_t longest       = 0; ///< steps of the longest uninterrupted contact
  std::size_t shortest      = 0; ///< steps of the shortest one
  Vec3        v0, v1, w0;        ///< the first body's velocity, the second's, the first's spin
};

/// Two bodies of `sc` approaching at the scene's pair closing speed; `tip`: side by side along y,
/// offset along x so that only their end sub-spheres meet, the normal across both rods;
/// otherwise head on along x. `spin`: with spins and a tilt. `refine` divides the step. The run
/// ends when the bodies have parted and recede, or after `window` seconds if positive.
Collision collide(const DemScene& sc, bool tip, bool spin, int refine = 1, double window = 0) {
  SolverSettings s = sc.settings;
  s.dt             = sc.settings.dt / refine;
  const auto&  sh  = sc.shapes[0];
  const double v   = 0.5 * sc.time_step.pair_closing_speed;
  const double half =
      0.5 * (sh.spheres.center.back().x - sh.spheres.center.front().x) + sh.spheres.radius.back();
  ClumpPlacement a, b;
  a.scale = b.scale = kD / sh.equivalent_diameter();
  const double len  = a.scale * half; // half length of a body
  const double r    = a.scale * sh.spheres.radius.back();
  if (tip) {
    a.centre   = {-len + r, -r - 0.2 * r, 0};
    b.centre   = {len - r, r + 0.2 * r, 0};
    a.velocity = {0, v, 0};
    b.velocity = {0, -v, 0};
  } else {
    a.centre   = {-len - 0.2 * r, 0, 0};
    b.centre   = {len + 0.2 * r, 0, 0};
    a.velocity = {v, 0, 0};
    b.velocity = {-v, 0, 0};
  }
  if (spin) {
    a.angular_velocity = {0.2 * v / r, -0.1 * v / r, 0.3 * v / r};
    b.angular_velocity = {-0.1 * v / r, 0.2 * v / r, 0.1 * v / r};
    a.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized()));
  }
  ParticleStore p;
  BodyStore     bodies;
  std::uint32_t next = 0;
  add_clump(p, bodies, sh, 0, a, 1000, 0, next, 0);
  add_clump(p, bodies, sh, 0, b, 1000, 0, next, 1);
  Solver       solver(s, std::move(p), {}, std::move(bodies));
  const double e0 = solver.energies().total();
  Collision    c;
  c.shortest        = SIZE_MAX;
  std::size_t run   = 0;
  bool        done  = false;
  const long  steps = window > 0 ? std::lround(window / s.dt) : 200000L * refine;
  for (long k = 0; k < steps && !done; ++k) {
    solver.step();
    if (solver.n_contacts() > 0) {
      ++run;
    } else if (run > 0) {
      c.longest  = std::max(c.longest, run);
      c.shortest = std::min(c.shortest, run);
      run        = 0;
      // Apart for good: the bodies recede.
      const auto& bs = solver.bodies();
      done           = window <= 0 && dot(bs.v[1] - bs.v[0], bs.x[1] - bs.x[0]) > 0;
    }
  }
  EXPECT_TRUE(done || window > 0) << "the bodies did not separate";
  c.energy_change = std::abs(solver.energies().total() - e0) / e0;
  c.v0            = solver.bodies().v[0];
  c.v1            = solver.bodies().v[1];
  c.w0            = solver.bodies().omega[0];
  return c;
}

} // namespace

TEST(ClumpTimeStep, MassFractionOfOneSphereIsOneAndOfADumbbellItsClosedForm) {
  ClumpTemplate one;
  one.name   = "one";
  one.center = {{3e-6, -1e-6, 2e-6}};
  one.radius = {10e-6};
  EXPECT_NEAR(contact_mass_fraction(make_clump_shape(one), 0), 1.0, 1e-12);

  const double  r = 10e-6, d = 12e-6;
  ClumpTemplate two;
  two.name          = "dumbbell";
  two.center        = {{-d / 2, 0, 0}, {d / 2, 0, 0}};
  two.radius        = {r, r};
  const auto   sh   = make_clump_shape(two);
  const auto&  u    = sh.properties; // exact for two spheres; principal axis x is the rod's
  const double axis = u.principal[0], perp = u.principal[1];
  // At p = c + r v (c = d/2 along the axis): the largest (p x u)^T I^-1 (p x u) over u is
  // (p_y^2 + p_z^2)/I_axis + p_x^2/I_perp, i.e. f(v_x) = r^2 (1 - v_x^2)/I_axis + (d/2 + r v_x)^2/
  // I_perp, a concave parabola with its top at v_x = d I_axis / (2 r (I_perp - I_axis)) (or the
  // end v_x = 1).
  const double vx       = std::min(1.0, d * axis / (2 * r * (perp - axis)));
  const double f        = r * r * (1 - vx * vx) / axis + (d / 2 + r * vx) * (d / 2 + r * vx) / perp;
  const double expected = std::min(1 / (1 + u.volume * d * d / 4 / perp), 3.5 / (1 + u.volume * f));
  // The surface maximum is sampled (2000 directions): within 1e-4 relative here.
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_NEAR(contact_mass_fraction(sh, k), expected, 1e-4 * expected);
  EXPECT_LT(expected, 1.0);
}

TEST(ClumpTimeStep, OneSphereClumpsGetTheSphereStep) {
  // A one-sphere body of d = 40 um against the same scene with a 40 um sphere.
  const DemScene clump   = scene(kSphere, 0.5, 0.5);
  const DemScene spheres = sphere_scene(kD, 0.5, 0.5);
  EXPECT_NEAR(clump.settings.dt / spheres.settings.dt, 1.0, 1e-9);
  EXPECT_NEAR(clump.time_step.rayleigh / spheres.time_step.rayleigh, 1.0, 1e-9);
  EXPECT_NEAR(clump.time_step.contact_time / spheres.time_step.contact_time, 1.0, 1e-9);
}

TEST(ClumpTimeStep, RodCollisionsAtTheAutomaticStepAreResolvedAndConserveEnergy) {
  const DemScene rods = scene(kRod, 0.0, 1.0);
  const DemScene ball = scene(kSphere, 0.0, 1.0);
  // The rule before this one: the step of a scene of the sub-spheres as spheres.
  const double scale  = kD / rods.shapes[0].equivalent_diameter();
  const double old_dt = sphere_scene(2 * 10e-6 * scale, 0.0, 1.0).settings.dt;
  std::printf("rod of four: automatic step %.4g s (the sub-spheres' own step %.4g s: %.2fx), "
              "sphere of the same volume %.4g s\n",
              rods.settings.dt, old_dt, rods.settings.dt / old_dt, ball.settings.dt);
  EXPECT_GT(rods.settings.dt, old_dt);

  const Collision sphere = collide(ball, false, false);
  std::printf("spheres head on: %zu steps in contact, energy change %.3g\n", sphere.longest,
              sphere.energy_change);
  for (const bool tip : {true, false}) {
    const Collision c = collide(rods, tip, false);
    std::printf("rods %s: contacts of %zu to %zu steps, energy change %.3g\n",
                tip ? "tip on tip" : "head on", c.shortest, c.longest, c.energy_change);
    EXPECT_GE(double(c.shortest), kMinStepsPerContact);
    EXPECT_LT(c.energy_change, 2 * sphere.energy_change + 1e-12);
  }
}

TEST(ClumpTimeStep, RodCollisionWithFrictionAndSpinConvergesAtTheAutomaticStep) {
  const DemScene rods = scene(kRod, 0.5, 0.5);
  const double   v    = rods.time_step.pair_closing_speed;
  // Over three contact times from first touch (the state while they still touch or roll on).
  const double    window    = 3 * rods.time_step.contact_time + 0.4 * 10e-6 / v;
  const Collision auto_step = collide(rods, true, true, 1, window);
  const Collision fine      = collide(rods, true, true, 8, window);
  const double    dv = std::max(norm(auto_step.v0 - fine.v0), norm(auto_step.v1 - fine.v1)) / v;
  const double    r  = 10e-6 * kD / rods.shapes[0].equivalent_diameter();
  const double    dw = norm(auto_step.w0 - fine.w0) * r / v;
  std::printf("rods with friction and spin: step vs step/8, velocities differ by %.3g, spin by "
              "%.3g of the closing speed\n",
              dv, dw);
  EXPECT_LT(dv, 0.01);
  EXPECT_LT(dw, 0.01);
}
