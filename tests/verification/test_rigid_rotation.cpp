// The rotation integrator of rigid bodies (dem/clumps/rigid_rotation.hpp): the splitting
// R_1(h/2) R_2(h/2) R_3(h) R_2(h/2) R_1(h/2) of the free rotation into exact rotations about the
// principal axes (Dullweber, Leimkuhler & McLachlan, J. Chem. Phys. 107 (1997) 5840).
//
// What the method promises, and what is checked against it:
// - each sub-rotation is an exact rotation, so |q| = 1, |pi| = |L| and the world momentum
//   R(q) pi = L are kept to round-off (checked over 10^6 steps, and against a plain matrix
//   implementation of the same splitting, whose body momentum is never re-derived from L);
// - the composition is symmetric: one step forward and one back return q to round-off;
// - it is second order: the energy error stays bounded and scales as h^2, the orientation error
//   at a fixed time too (observed orders from h, h/2, h/4: 2 +- 0.1; the triple jump
//   `free_rotation_order4` gives 4 +- 0.2);
// - the intermediate-axis (Dzhanibekov) flip recurs with the period of the analytic solution
//   (Landau & Lifshitz, Mechanics, sec. 37): T = 4 K(k) / w_p;
// - the symmetric top's body momentum precesses about axis 3 at Omega = pi_3 (1/I_3 - 1/I_1);
// - a sphere (equal moments) turns exactly as q <- exp(h w / 2) q;
// - under a constant torque about a principal axis (velocity Verlet kicks) w = T t / I and the
//   angle T t^2 / (2 I) hold exactly (to round-off);
// - E = w.L / 2.
#include "dem/clumps/rigid_rotation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

using namespace pulvis::dem;

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kEps = std::numeric_limits<double>::epsilon();

Quaterniond rotation(double angle, const Vector3d& axis) {
  return Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

/// Angle of the rotation taking a to b [rad].
double angle_between(const Quaterniond& a, const Quaterniond& b) {
  const Quaterniond d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

Vector3d body_momentum(const Quaterniond& q, const Vector3d& l) {
  return q.conjugate() * l;
}

/// The same splitting written plainly with rotation matrices: R (body to world) and the body
/// momentum pi are carried separately; each sub-rotation Q = exp(theta e_k) gives
/// pi <- Q^T pi, R <- R Q.
void naive_step(Eigen::Matrix3d& r, Vector3d& pi, const Vector3d& inv_inertia, double h) {
  constexpr int    axes[5]  = {0, 1, 2, 1, 0};
  constexpr double parts[5] = {0.5, 0.5, 1.0, 0.5, 0.5};
  for (int n = 0; n < 5; ++n) {
    const int             k     = axes[n];
    const double          theta = parts[n] * h * pi[k] * inv_inertia[k];
    const Eigen::Matrix3d q     = Eigen::AngleAxisd(theta, Vector3d::Unit(k)).toRotationMatrix();
    pi                          = q.transpose() * pi;
    r                           = r * q;
  }
}

/// Observed order from errors at h and h/2.
double order(double e_h, double e_half) {
  return std::log2(e_h / e_half);
}

/// Complete elliptic integral of the first kind K(k) = pi / (2 AGM(1, sqrt(1 - k^2)))
/// (Abramowitz & Stegun 17.6).
double elliptic_k(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int n = 0; n < 40 && a - b > 4 * kEps * a; ++n) { // quadratic: ~6 passes
    const double m = 0.5 * (a + b);
    b              = std::sqrt(a * b);
    a              = m;
  }
  return std::numbers::pi / (a + b);
}

/// Torque-free motion with I_1 < I_2 < I_3 (Landau & Lifshitz, Mechanics, sec. 37), for
/// M^2 = |L|^2 and 2E: for M^2 > 2 E I_2
///   w_p^2 = (I_3 - I_2)(M^2 - 2E I_1) / (I_1 I_2 I_3),
///   k^2   = (I_2 - I_1)(2E I_3 - M^2) / ((I_3 - I_2)(M^2 - 2E I_1)),
///   w_2   = sqrt((2E I_3 - M^2) / (I_2 (I_3 - I_2))) sn(w_p t, k),
/// and for M^2 < 2 E I_2 the same with I_1 and I_3 exchanged. w_2 has the period
/// T = 4 K(k) / w_p and changes sign twice per period.
struct EulerPoinsot {
  double period    = 0; ///< T [s]
  double amplitude = 0; ///< max |w_2| [1/s]
};

EulerPoinsot euler_poinsot(const Vector3d& inertia, double m2, double two_e) {
  double       i1 = inertia[0], i3 = inertia[2];
  const double i2 = inertia[1];
  if (m2 < two_e * i2) {
    std::swap(i1, i3);
  }
  const double wp2 = (i3 - i2) * (m2 - two_e * i1) / (i1 * i2 * i3);
  const double k2  = (i2 - i1) * (two_e * i3 - m2) / ((i3 - i2) * (m2 - two_e * i1));
  return {4.0 * elliptic_k(std::sqrt(k2)) / std::sqrt(wp2),
          std::sqrt((two_e * i3 - m2) / (i2 * (i3 - i2)))};
}

using Stepper = void (*)(Quaterniond&, const Vector3d&, const Vector3d&, double);

struct FreeRun {
  Quaterniond q;
  double      max_energy_error = 0; ///< max |E - E_0| / E_0 over the run
};

FreeRun run_free(Stepper step, const Quaterniond& q0, const Vector3d& l,
                 const Vector3d& inv_inertia, double h, int steps) {
  FreeRun      r{q0};
  const double e0 = rotational_energy(q0, l, inv_inertia);
  for (int n = 0; n < steps; ++n) {
    step(r.q, l, inv_inertia, h);
    r.max_energy_error =
        std::max(r.max_energy_error, std::abs(rotational_energy(r.q, l, inv_inertia) - e0) / e0);
  }
  return r;
}

// A generic asymmetric body, I = 1, 2, 3, tumbling with all three body components of pi sizeable.
const Vector3d    kInertia(1.0, 2.0, 3.0);
const Vector3d    kInvInertia = kInertia.cwiseInverse();
const Quaterniond kQ0         = rotation(0.7, Vector3d(1.0, 2.0, 3.0));
const Vector3d    kL          = kQ0 * Vector3d(0.6, 0.9, -0.8);

} // namespace

// Orders of the energy and orientation errors over t = 10 (about 2 turns) at h = 0.02, 0.01,
// 0.005 (h w <= 0.02), against the fourth-order composition at h = 0.005 / 8.
TEST(RigidRotation, SecondOrderEnergyAndOrientation) {
  const double t_end = 10.0;
  const auto   reference =
      run_free(free_rotation_order4, kQ0, kL, kInvInertia, 0.005 / 8, 8 * 2000).q;
  for (const auto& [name, stepper, expected, h0] :
       {std::tuple{"free_rotation", Stepper{free_rotation}, 2.0, 0.02},
        std::tuple{"free_rotation_order4", Stepper{free_rotation_order4}, 4.0, 0.04}}) {
    double energy[3], orientation[3];
    for (int m = 0; m < 3; ++m) {
      const double  h     = h0 / (1 << m);
      const int     steps = static_cast<int>(std::lround(t_end / h));
      const FreeRun r     = run_free(stepper, kQ0, kL, kInvInertia, h, steps);
      energy[m]           = r.max_energy_error;
      orientation[m]      = angle_between(r.q, reference);
      std::printf("%s h=%.5f: max |dE|/E = %.3e, orientation error at t=10 = %.3e rad\n", name, h,
                  energy[m], orientation[m]);
    }
    const double tol = expected / 20; // 2 +- 0.1, 4 +- 0.2
    for (int m = 0; m < 2; ++m) {
      const double oe = order(energy[m], energy[m + 1]);
      const double oq = order(orientation[m], orientation[m + 1]);
      std::printf("%s observed order (h/%d -> h/%d): energy %.3f, orientation %.3f\n", name, 1 << m,
                  2 << m, oe, oq);
      EXPECT_NEAR(oe, expected, tol) << name;
      EXPECT_NEAR(oq, expected, tol) << name;
    }
  }
}

// |q| = 1, |pi| = |L| and R(q) pi_n = L over 10^6 steps, and the world momentum is an input the
// free rotation never changes.
TEST(RigidRotation, InvariantsToRoundOff) {
  Quaterniond    q        = kQ0;
  const Vector3d l        = kL;
  double         max_unit = 0, max_pi = 0;
  for (int n = 0; n < 1000000; ++n) {
    free_rotation(q, l, kInvInertia, 0.01);
    if (n % 1000 == 999) {
      max_unit = std::max(max_unit, std::abs(q.norm() - 1.0));
      max_pi   = std::max(max_pi, std::abs(body_momentum(q, l).norm() - l.norm()) / l.norm());
    }
  }
  std::printf("over 1e6 steps: max ||q| - 1| = %.2e, max ||pi| - |L||/|L| = %.2e\n", max_unit,
              max_pi);
  EXPECT_LE(max_unit, 4 * kEps);
  EXPECT_LE(max_pi, 8 * kEps);
  EXPECT_EQ(l, kL);

  // The plain matrix splitting carries pi by the sub-rotations alone: R pi = L is then the
  // statement that the world momentum is conserved, and the fast q must follow the same R.
  Eigen::Matrix3d r  = kQ0.toRotationMatrix();
  Vector3d        pi = body_momentum(kQ0, kL);
  q                  = kQ0;
  double max_l = 0, max_q = 0;
  for (int n = 0; n < 10000; ++n) {
    naive_step(r, pi, kInvInertia, 0.01);
    free_rotation(q, kL, kInvInertia, 0.01);
    max_l = std::max(max_l, (r * pi - kL).norm() / kL.norm());
    max_q = std::max(max_q, angle_between(q, Quaterniond(r)));
  }
  std::printf("over 1e4 steps: max |R pi - L|/|L| = %.2e, fast vs matrix splitting = %.2e rad\n",
              max_l, max_q);
  EXPECT_LE(max_l, 1e-13);
  EXPECT_LE(max_q, 1e-12); // round-off grows linearly in n (the motion is integrable)

  // One step at half angles h pi_k / (2 I_k) on either side of 1/8, where free_rotation goes from
  // its polynomial sine and cosine to libm's (at h = 0.42, 0.56, 0.94 for the three axes here),
  // and at large ones.
  for (const double h : {0.1, 0.3, 0.4, 0.45, 0.55, 0.6, 1.0, 3.0}) {
    Eigen::Matrix3d r1  = kQ0.toRotationMatrix();
    Vector3d        pi1 = body_momentum(kQ0, kL);
    Quaterniond     q1  = kQ0;
    naive_step(r1, pi1, kInvInertia, h);
    free_rotation(q1, kL, kInvInertia, h);
    EXPECT_LE(angle_between(q1, Quaterniond(r1)), 4e-15) << "h = " << h;
    EXPECT_LE((body_momentum(q1, kL) - pi1).norm(), 4e-15 * kL.norm()) << "h = " << h;
  }
}

// Symmetric composition: S(-h) S(h) = identity.
TEST(RigidRotation, TimeReversible) {
  Quaterniond q = kQ0;
  for (int n = 0; n < 1000; ++n) {
    free_rotation(q, kL, kInvInertia, 0.05);
  }
  for (int n = 0; n < 1000; ++n) {
    free_rotation(q, kL, kInvInertia, -0.05);
  }
  const double back = angle_between(q, kQ0);
  std::printf("1000 steps forward and back: %.2e rad\n", back);
  EXPECT_LE(back, 1e-12);
}

// Start near the intermediate axis, pi = (a, 1, b): pi_2 flips sign every T/2. The measured
// period (interpolated sign changes of pi_2 over 3 periods) against T = 4K(k)/w_p: the method's
// error is O(h^2) (it follows a modified flow O(h^2) from the exact one): below 1e-4 at
// h = T/2000 (measured 9e-6 and 6e-6), falling by 4 when h halves (order 2 +- 0.1). Linear
// interpolation of the crossings adds O(h^3) only: sn is odd about its zeros. The amplitude of
// w_2 is checked to 1e-6 against sqrt((2E I_3 - M^2) / (I_2 (I_3 - I_2))). Both sides of the
// separatrix are run.
TEST(RigidRotation, IntermediateAxisFlipPeriod) {
  for (const Vector3d& pi0 : {Vector3d(0.01, 1.0, 0.05), Vector3d(0.05, 1.0, 0.01)}) {
    const double m2    = pi0.squaredNorm();
    const double two_e = pi0.dot(pi0.cwiseProduct(kInvInertia));
    const auto   exact = euler_poinsot(kInertia, m2, two_e);
    double       errors[2];
    for (int m = 0; m < 2; ++m) {
      const double        h  = exact.period / (2000 << m);
      const Quaterniond   q0 = Quaterniond::Identity();
      const Vector3d      l  = q0 * pi0;
      Quaterniond         q  = q0;
      std::vector<double> crossings;
      double              prev = pi0[1], max_w2 = 0;
      const int           steps = static_cast<int>(3.2 * exact.period / h);
      for (int n = 1; n <= steps; ++n) {
        free_rotation(q, l, kInvInertia, h);
        const double p2 = body_momentum(q, l)[1];
        max_w2          = std::max(max_w2, std::abs(p2) * kInvInertia[1]);
        if ((prev > 0) != (p2 > 0)) {
          crossings.push_back(h * (n - 1 + prev / (prev - p2)));
        }
        prev = p2;
      }
      ASSERT_GE(crossings.size(), 6U);
      const double measured =
          2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
      errors[m] = std::abs(measured - exact.period) / exact.period;
      std::printf("flip pi0=(%.2f, %.2f, %.2f) h=T/%d: T = %.6f analytic, %.6f measured, "
                  "rel. error %.2e; max |w_2| %.6f, analytic %.6f\n",
                  pi0[0], pi0[1], pi0[2], 2000 << m, exact.period, measured, errors[m], max_w2,
                  exact.amplitude);
      EXPECT_LE(errors[m], 1e-4 / (1 << (2 * m)));
      EXPECT_NEAR(max_w2, exact.amplitude, 1e-6 * exact.amplitude);
    }
    std::printf("flip period error order: %.3f\n", order(errors[0], errors[1]));
    EXPECT_NEAR(order(errors[0], errors[1]), 2.0, 0.1);
  }
}

// Symmetric top I_1 = I_2 = 1, I_3 = 2: pi_perp = (pi_1, pi_2) turns by -Omega t, Omega =
// pi_3 (1/I_3 - 1/I_1) = -0.4 here, with |pi_perp| and pi_3 constant (Euler's equations). The
// splitting is not exact for the top (R_1 and R_2 move pi_3): the errors at t = 10 are O(h^2).
TEST(RigidRotation, SymmetricTopPrecession) {
  const Vector3d    inertia(1.0, 1.0, 2.0), inv = inertia.cwiseInverse();
  const Vector3d    pi0(0.6, 0.0, 0.8);
  const Quaterniond q0    = rotation(1.1, Vector3d(-1.0, 0.5, 2.0));
  const Vector3d    l     = q0 * pi0;
  const double      omega = pi0[2] * (inv[2] - inv[0]);
  const double      t_end = 10.0;
  double            phase_error[3];
  for (int m = 0; m < 3; ++m) {
    const double h       = 0.01 / (1 << m);
    const int    steps   = static_cast<int>(std::lround(t_end / h));
    Quaterniond  q       = q0;
    double       max_pi3 = 0;
    for (int n = 0; n < steps; ++n) {
      free_rotation(q, l, inv, h);
      max_pi3 = std::max(max_pi3, std::abs(body_momentum(q, l)[2] - pi0[2]));
    }
    const Vector3d pi       = body_momentum(q, l);
    const double   phase    = std::atan2(pi[1], pi[0]);
    const double   analytic = std::remainder(-omega * t_end, 2 * std::numbers::pi);
    phase_error[m]          = std::abs(std::remainder(phase - analytic, 2 * std::numbers::pi));
    std::printf("symmetric top h=%.4f: phase of pi_perp at t=10 %.9f, analytic %.9f (error "
                "%.2e), max |pi_3 - pi_3(0)| %.2e\n",
                h, phase, analytic, phase_error[m], max_pi3);
    // measured 2.4e-6 and 3.4e-7 at h = 0.01, scaling as h^2
    EXPECT_LE(phase_error[m], 1e-5 / (1 << (2 * m)));
    EXPECT_LE(max_pi3, 1e-6 / (1 << (2 * m)));
    EXPECT_NEAR(pi.head<2>().norm(), pi0.head<2>().norm(), 1e-6 / (1 << (2 * m)));
  }
  for (int m = 0; m < 2; ++m) {
    std::printf("symmetric top phase error order: %.3f\n",
                order(phase_error[m], phase_error[m + 1]));
    EXPECT_NEAR(order(phase_error[m], phase_error[m + 1]), 2.0, 0.1);
  }
}

// A sphere: q(t) = exp(t w / 2) q_0 with w = L / I constant, to round-off.
TEST(RigidRotation, SphereIsExact) {
  const Vector3d    inv(2.5, 2.5, 2.5);
  const Quaterniond q0 = rotation(2.0, Vector3d(0.3, -1.0, 0.2));
  const Vector3d    l(0.3, -0.5, 0.9);
  const Vector3d    omega    = l * inv[0];
  const double      h        = 0.01;
  Quaterniond       q        = q0;
  double            max_step = 0, max_w = 0;
  for (int n = 1; n <= 1000; ++n) {
    const Quaterniond before = q;
    free_rotation(q, l, inv, h);
    max_step = std::max(max_step, angle_between(q, rotation(h * omega.norm(), omega) * before));
    max_w    = std::max(max_w, (angular_velocity(q, l, inv) - omega).norm() / omega.norm());
  }
  const double total = angle_between(q, rotation(1000 * h * omega.norm(), omega) * q0);
  std::printf("sphere: per step %.2e rad, after 1000 steps %.2e rad, |w - L/I|/|w| %.2e\n",
              max_step, total, max_w);
  EXPECT_LE(max_step, 4 * kEps);
  EXPECT_LE(total, 1e-13);
  EXPECT_LE(max_w, 8 * kEps);
}

// Constant torque T = tau R(q_0) e_k about each principal axis of a body at rest, as velocity
// Verlet kicks. L stays along the axis, only R_k turns q, and with L_{n+1/2} = (n + 1/2) h T the
// angle is sum h L_{n+1/2} / I_k = tau t^2 / (2 I_k) exactly; w = tau t / I_k. Round-off off the
// axis is 1e-16; about the intermediate axis it grows as exp(lambda) per radian turned,
// lambda^2 = (I_2 - I_1)(I_3 - I_2) / (I_1 I_3) (Euler's equations linearised), so the
// tolerance there is multiplied by exp(lambda tau t^2 / (2 I_2)) (76 here).
TEST(RigidRotation, ConstantTorqueAboutPrincipalAxis) {
  const double tau = 0.3, h = 0.01;
  const int    steps = 1000;
  const double t     = steps * h;
  for (int k = 0; k < 3; ++k) {
    const Vector3d torque = tau * (kQ0 * Vector3d::Unit(k));
    Quaterniond    q      = kQ0;
    Vector3d       l      = Vector3d::Zero();
    for (int n = 0; n < steps; ++n) {
      l += 0.5 * h * torque;
      free_rotation(q, l, kInvInertia, h);
      l += 0.5 * h * torque;
    }
    const Vector3d w_expected = torque * (t / kInertia[k]);
    const double   w_error =
        (angular_velocity(q, l, kInvInertia) - w_expected).norm() / w_expected.norm();
    const Quaterniond q_expected =
        kQ0 * rotation(tau * t * t / (2 * kInertia[k]), Vector3d::Unit(k));
    const double angle_error = angle_between(q, q_expected);
    const double i1 = kInertia[0], i2 = kInertia[1], i3 = kInertia[2];
    const double lambda = k == 1 ? std::sqrt((i2 - i1) * (i3 - i2) / (i1 * i3)) : 0.0;
    const double growth = std::exp(lambda * tau * t * t / (2 * kInertia[k]));
    std::printf("torque about axis %d: |w - T t/I|/|w| %.2e, orientation error %.2e rad "
                "(round-off growth %.0f)\n",
                k + 1, w_error, angle_error, growth);
    EXPECT_LE(w_error, 1e-13 * growth);
    EXPECT_LE(angle_error, 1e-12 * growth);
  }
}

// E = sum pi_k^2 / (2 I_k) = w.L / 2, and w = R diag(1/I) R^T L as matrices.
TEST(RigidRotation, AngularVelocityAndEnergyConsistent) {
  std::mt19937                           gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 100; ++n) {
    const Quaterniond     q = rotation(3.0 * u(gen), Vector3d(u(gen), u(gen), u(gen)));
    const Vector3d        l(u(gen), u(gen), u(gen));
    const Vector3d        w        = angular_velocity(q, l, kInvInertia);
    const double          e        = rotational_energy(q, l, kInvInertia);
    const Eigen::Matrix3d r        = q.toRotationMatrix();
    const Vector3d        w_matrix = r * kInvInertia.asDiagonal() * r.transpose() * l;
    EXPECT_NEAR(e, 0.5 * w.dot(l), 8 * kEps * e);
    EXPECT_LE((w - w_matrix).norm(), 8 * kEps * w.norm());
  }
}

// Not asserted: the cost of one call over 4096 bodies in random states (prints ns per call).
TEST(RigidRotation, Timing) {
  constexpr int                          bodies = 4096, steps = 200;
  std::mt19937                           gen(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Quaterniond>               q(bodies);
  std::vector<Vector3d>                  l(bodies), inv(bodies);
  for (int b = 0; b < bodies; ++b) {
    q[b]   = rotation(3.0 * u(gen), Vector3d(u(gen), u(gen), u(gen)));
    l[b]   = Vector3d(u(gen), u(gen), u(gen));
    inv[b] = Vector3d(1.0 + 0.5 * u(gen), 1.0 + 0.5 * u(gen), 1.0 + 0.5 * u(gen));
  }
  const auto time = [&](const char* name, auto&& call) {
    const auto start = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; ++s) {
      for (int b = 0; b < bodies; ++b) {
        call(b);
      }
    }
    const std::chrono::duration<double, std::nano> d     = std::chrono::steady_clock::now() - start;
    double                                         check = 0;
    for (const auto& x : q) {
      check += x.w();
    }
    std::printf("%-34s %.1f ns per call (checksum %.3f)\n", name, d.count() / (bodies * steps),
                check);
  };
  time("free_rotation (asymmetric)", [&](int b) { free_rotation(q[b], l[b], inv[b], 1e-3); });
  const Vector3d sphere(1.0, 1.0, 1.0);
  time("free_rotation (sphere)", [&](int b) { free_rotation(q[b], l[b], sphere, 1e-3); });
  time("free_rotation_order4", [&](int b) { free_rotation_order4(q[b], l[b], inv[b], 1e-3); });
  time("matrix splitting (for comparison)", [&](int b) {
    Eigen::Matrix3d r  = q[b].toRotationMatrix();
    Vector3d        pi = r.transpose() * l[b];
    naive_step(r, pi, inv[b], 1e-3);
    q[b] = Quaterniond(r).normalized();
  });
}
