// Twisting friction (dem/contact/models/twisting_friction.hpp): a sphere resting on a plane and
// spinning about the vertical.
//
// The contact carries F_n = m g over a Hertz circle of radius a = sqrt(R xi), xi the static
// overlap m g = (4/3) E* sqrt(R) xi^(3/2). While the contact slips in torsion the torque is
// M = (3 pi / 16) mu_tw a m g (Lubkin 1951), constant, so the spin falls linearly,
//   I dw/dt = -M,  I = (2/5) m R^2,  and stops at t_stop = I w_0 / M.
// Two effects move the measured stop from t_stop: the torsional spring first loads to M over
// theta_max/w_0 (delay theta_max/(2 w_0), theta_max = M/K), and the dashpot adds c_tw w while
// slipping; both are below 0.3 % here (printed), so the tolerance is 1 %.
// Energy: I w^2/2 + K theta^2/2 never grows (slip and the dashpot dissipate; the explicit
// integration's bounded O(dt^2) wobble of the spring energy stays below 1e-6 of the start).
// Without the model (twisting: none, the default) the spin is not resisted at all.
#include "verification_common.hpp"

#include "dem/contact/time_step.hpp"
#include "dem/io/scene.hpp"
#include "dem/neighbors/neighbor_list.hpp"

#include "base/error.hpp"
#include "base/scene_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR = 1e-3, kRho = 2500, kE = 1e8, kNu = 0.3, kG = 9.81, kW0 = 8.0;

struct Spin {
  double t_stop          = -1; ///< first time w_z <= 0 [s]
  double w_end           = 0;  ///< w_z at the end [rad/s]
  double max_energy_rise = 0;  ///< largest step-to-step rise of I w^2/2 + K theta^2/2, / E_0
  double predicted       = 0;  ///< I w_0 / M [s]
  double load_delay      = 0;  ///< theta_max / (2 w_0) [s]
};

Spin spin(bool twisting, double mu_tw) {
  Material m                        = make_material(kE, kRho, kNu, 0.5, 0, /*restitution*/ 0.5);
  m.properties["twisting_friction"] = mu_tw;
  SolverSettings s;
  s.domain.lower = {-1, -1, -1};
  s.domain.upper = {1, 1, 1};
  s.gravity      = {0, 0, -kG};
  s.contact      = choose<Hertz, RestitutionDamping>();
  if (twisting)
    s.contact.set<TwistingFriction>();
  s.materials          = {m};
  s.skin               = 0.1 * kR;
  s.dt                 = 0.1 * rayleigh_time(kR, kRho, kE, kNu);
  const double mass    = sphere_mass(kR, kRho);
  const double es      = effective_youngs(m, m);
  const double xi      = std::pow(mass * kG / (4.0 / 3.0 * es * std::sqrt(kR)), 2.0 / 3.0);
  const double a       = std::sqrt(kR * xi);
  const double inertia = 0.4 * mass * kR * kR;
  const double torque  = 3 * kPi / 16 * mu_tw * a * mass * kG;
  const double g_tw    = 0.5 * kE / (2 * (1 + kNu));
  const double k_tw    = 16.0 / 3.0 * g_tw * a * a * a;

  ParticleStore p;
  p.add({0, 0, kR - xi}, {}, kR, kRho, 0, 0);
  p.omega[0] = {0, 0, kW0};
  PlaneGeometry floor;
  floor.normal = {0, 0, 1};
  Solver solver(s, std::move(p), {Wall("floor", floor, 0)});

  Spin out;
  out.predicted     = inertia * kW0 / torque;
  out.load_delay    = torque / k_tw / (2 * kW0);
  const auto energy = [&] {
    const double w  = solver.particles().omega[0].z;
    const double th = solver.walls_mutable()[0].single(0).twist;
    return 0.5 * inertia * w * w + 0.5 * k_tw * th * th;
  };
  const double e0   = energy();
  double       prev = e0;
  const long   n    = long(1.5 * out.predicted / s.dt);
  for (long k = 0; k < n; ++k) {
    solver.step();
    const double e      = energy();
    out.max_energy_rise = std::max(out.max_energy_rise, (e - prev) / e0);
    prev                = e;
    if (out.t_stop < 0 && solver.particles().omega[0].z <= 0)
      out.t_stop = solver.time();
  }
  out.w_end = solver.particles().omega[0].z;
  EXPECT_EQ(solver.n_contacts(), 1u);
  return out;
}

} // namespace

TEST(Twisting, SpinningSphereStopsAtTheAnalyticTime) {
  for (double mu_tw : {0.3, 0.6}) {
    const Spin r = spin(true, mu_tw);
    std::printf("mu_tw %.1f: stop at %.5f s, I w0 / M = %.5f s (%+.3f %%), spring-loading delay "
                "%.2e s, largest energy rise %.2e E0\n",
                mu_tw, r.t_stop, r.predicted, 100 * (r.t_stop / r.predicted - 1), r.load_delay,
                r.max_energy_rise);
    ASSERT_GT(r.t_stop, 0) << "the spin never stopped";
    EXPECT_NEAR(r.t_stop, r.predicted, 0.01 * r.predicted);
    EXPECT_LT(r.load_delay, 0.003 * r.predicted);
    // After the stop only the damped torsional oscillation of the loaded spring is left.
    EXPECT_LT(std::abs(r.w_end), 0.05 * kW0);
    EXPECT_LT(r.max_energy_rise, 1e-6);
  }
}

TEST(Twisting, WithoutTheModelSpinIsUnresisted) {
  const Spin r = spin(false, 0.6);
  EXPECT_LT(r.t_stop, 0);
  EXPECT_NEAR(r.w_end, kW0, 1e-9 * kW0);
}

TEST(Twisting, SceneKeys) {
  const char* scene = R"(pulvis: 1
domain: {lower: [0, 0, 0], upper: [1.0e-3, 1.0e-3, 2.0e-3]}
contact: {normal: hertz, damping: restitution, twisting: friction}
materials:
  powder: {density: 1000, youngs_modulus: 1.0e6, restitution: 0.5, twisting_friction: 0.25}
particles:
  - material: powder
    region: {lower: [0, 0, 0.1e-3], upper: [1.0e-3, 1.0e-3, 1.9e-3]}
    count: 10
    diameter: {distribution: constant, value: 50e-6}
time: {end: 0.01}
)";
  const auto  root  = SceneNode::load_string(scene, "twist.yaml");
  const auto  dem   = read_dem_scene(root, false);
  EXPECT_TRUE(dem.settings.contact.uses<TwistingFriction>());
  EXPECT_EQ(dem.settings.materials[0].property("twisting_friction", -1), 0.25);
  // The key of a model the scene does not use is refused, naming the model.
  std::string without = scene;
  without.replace(without.find(", twisting: friction"), 20, "");
  try {
    (void)read_dem_scene(SceneNode::load_string(without, "twist.yaml"), false);
    ADD_FAILURE() << "twisting_friction accepted without the twisting model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("twisting: friction"), std::string::npos) << e.what();
  }
}

TEST(Twisting, TwistHistorySurvivesListRebuildsInEitherOrientation) {
  // The list keeps a pair's history as seen from its first particle and turns it round when a
  // rebuild lists the pair the other way (the spring and rolling torque change sign); the twist
  // angle, the integral of (w_i - w_j).n, is the same from either side and must survive as it is.
  for (bool reversed : {false, true}) {
    ParticleStore p;
    const double  r = 1e-3;
    p.add({0, 0, 0}, {}, r, 2500, 0, reversed ? 1 : 0);
    p.add({1.9 * r, 0, 0}, {}, r, 2500, 0, reversed ? 0 : 1);
    Domain dom;
    dom.lower = {-1, -1, -1};
    dom.upper = {1, 1, 1};
    NeighborList list;
    list.keep_twist(true);
    list.build(p, dom, 0.1 * r);
    ASSERT_EQ(list.n_pairs(), 1u);
    list.touching(0)       = 1;
    list.history(0).spring = {0, 1e-9, 0};
    list.twist(0)          = 0.123;
    list.build(p, dom, 0.1 * r);
    ASSERT_EQ(list.n_pairs(), 1u);
    EXPECT_EQ(list.touching(0), 1);
    EXPECT_EQ(list.twist(0), 0.123) << (reversed ? "ids against memory order" : "");
    EXPECT_EQ(std::abs(list.history(0).spring.y), 1e-9);
    // A history with nothing but a twist is still live.
    list.history(0) = PairHistory{};
    list.twist(0)   = -0.5;
    list.build(p, dom, 0.1 * r);
    EXPECT_EQ(list.twist(0), -0.5);
  }
}
