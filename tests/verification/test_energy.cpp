// Energy conservation of the velocity-Verlet DEM integrator with the damping switched off.
//
// Theory. With restitution 1 (A = 0: no normal or tangential damping) and friction 0 (no
// tangential force at all, so no tangential spring energy, which Solver::energies() does not
// count), the only forces are the conservative Hertz normal forces, derived from the pair
// potential U(xi) = (8/15) E* sqrt(R*) xi^(5/2). The total energy
//   E = sum m v^2/2 + sum I w^2/2 + U_contacts   (+ gravity, zero here)
// is then an exact invariant of the ODE. Velocity Verlet is symplectic and second order: it
// conserves a "shadow" energy E~ = E + O(dt^2) exactly (up to the terms its backward error analysis
// needs smooth forces for; the Hertz force is C^1 at first touch, xi^(3/2), which only adds an
// O(dt^(5/2)) random net error per collision, which vanishes faster than the O(dt^2) bounded
// fluctuation and adds up as a random walk, not a drift). Hence:
//   (a) |E(t) - E(0)| / E(0) stays bounded by C (dt / t_c)^2. For one contact, the harmonic
//       analysis of Verlet gives a relative deviation (w dt)^2/4 of the contact energy, w^2 the
//       local stiffness over m*. For Hertz the stiffest point (maximum overlap) has
//       w_max = sqrt(15/8) v/xi_max = 4.03 / t_c with t_c = 2.94 xi_max / v the contact duration,
//       so the deviation is at most 4.06 (dt/t_c)^2 of the pair's energy; the shadow value itself
//       differs from E(0) by as much again. Summing over pairs, whose energies add up to at most
//       E, gives the bound |dE|/E <= 8 (dt/t_c,min)^2, t_c,min the contact duration at the largest
//       relative speed.
//   (b) the error is O(dt^2): halving dt divides it by ~4. The fitted order p must lie in
//       [1.7, 2.3]. It is measured pointwise over an early window, where the trajectories at the
//       different steps still coincide (chaos later amplifies their O(dt^2) differences, after
//       which only the statistics of the error scale, and a maximum over a long run is noisy).
//       The band allows for the O(dt^(5/2)) terms from the non-smooth Hertz onset, which lower
//       the apparent order at coarse steps.
//   (c) no secular drift: a non-symplectic or first-order scheme makes the error grow with t
//       (for a linear drift err = c t the mean over the last quarter exceeds the mean over the
//       first by 3/4 of the final error, i.e. by more than the first quarter's maximum error).
//       For Verlet, E~ is conserved: the quarter means differ only by the bounded fluctuation
//       E - E~ and by the random walk of the O(dt^(5/2)) per-collision errors (sqrt(N_coll) of
//       them, each a fraction ~(dt/t_c)^(5/2) of a collision energy ~E/N), which is below the
//       O(dt^2) fluctuation here. We require |mean(last quarter) - mean(first quarter)| to stay
//       below half the largest error of the first quarter, at each of the three steps.
#include "verification_common.hpp"

#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR       = 1e-3; // radius [m]
constexpr double kRho     = 2500; // [kg/m^3]
constexpr double kYoungs  = 2e8;  // [Pa]
constexpr double kPoisson = 0.3;
constexpr double kVrms    = 1.0; // [m/s], per component

struct Gas {
  ParticleStore p;
  double        box   = 0;
  double        v_max = 0; ///< largest particle speed
};

/// n equal spheres on a jittered cubic lattice in a periodic cube at packing fraction phi, with
/// Gaussian velocities (zero total momentum) and random spins.
Gas make_gas(int per_side, double phi, unsigned seed) {
  Gas          g;
  const int    n                           = per_side * per_side * per_side;
  const double vol                         = n * 4.0 / 3.0 * kPi * kR * kR * kR / phi;
  g.box                                    = std::cbrt(vol);
  const double                           a = g.box / per_side;
  std::mt19937_64                        rng(seed);
  std::normal_distribution<double>       gauss(0, kVrms);
  std::uniform_real_distribution<double> jitter(-0.5 * (a - 2.02 * kR), 0.5 * (a - 2.02 * kR));
  std::vector<Vec3>                      x, v;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k) {
        x.push_back({(i + 0.5) * a + jitter(rng), (j + 0.5) * a + jitter(rng),
                     (k + 0.5) * a + jitter(rng)});
        v.push_back({gauss(rng), gauss(rng), gauss(rng)});
      }
  Vec3 mean;
  for (const auto& u : v)
    mean += u / double(n);
  for (std::size_t q = 0; q < x.size(); ++q) {
    v[q] -= mean;
    g.v_max = std::max(g.v_max, norm(v[q]));
    g.p.add(x[q], v[q], kR, kRho, 0, std::uint32_t(q));
    g.p.omega.back() = Vec3{gauss(rng), gauss(rng), gauss(rng)} * (1.0 / kR);
  }
  return g;
}

/// Contact duration of two equal spheres at relative speed v (Hertz, elastic).
double contact_time(double v) {
  const Material m  = make_material(kYoungs, kRho, kPoisson, 0);
  const double   ms = 0.5 * sphere_mass(kR, kRho), rs = 0.5 * kR;
  return hertz_contact_time(ms, rs, effective_youngs(m, m), v);
}

/// Relative energy error (E(t) - E(0)) / E(0) after every `stride` steps of n_steps steps of dt.
std::vector<double> run(const Gas& g, double dt, long n_steps, int stride) {
  SolverSettings s;
  s.domain.lower    = {0, 0, 0};
  s.domain.upper    = {g.box, g.box, g.box};
  s.domain.periodic = {true, true, true};
  s.gravity         = {};
  s.dt              = dt;
  s.skin            = 0.2 * kR;
  s.contact         = choose<Hertz, ViscoelasticDamping>();
  s.materials       = {make_material(kYoungs, kRho, kPoisson, /*friction*/ 0)};
  Solver solver(s, g.p, {});
  EXPECT_EQ(solver.pairs()(0, 0).a_visc, 0.0);
  EXPECT_EQ(solver.pairs()(0, 0).mu, 0.0);
  const double        e0 = solver.energies().total();
  std::vector<double> err;
  for (long k = 1; k <= n_steps; ++k) {
    solver.step();
    if (k % stride == 0)
      err.push_back((solver.energies().total() - e0) / e0);
  }
  return err;
}

double max_abs(const std::vector<double>& a, std::size_t from, std::size_t to) {
  double m = 0;
  for (std::size_t k = from; k < to; ++k)
    m = std::max(m, std::abs(a[k]));
  return m;
}
double mean(const std::vector<double>& a, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t k = from; k < to; ++k)
    s += a[k];
  return s / double(to - from);
}

} // namespace

TEST(Energy, ElasticHertzGasConservesEnergyAtSecondOrderWithoutDrift) {
  // 512 spheres at packing fraction 0.2 (about 25 collisions under way at any time), each sphere
  // colliding ~10 times over the run.
  const Gas g = make_gas(8, 0.2, 2024);
  // Largest relative speed <= 2 v_max: the shortest contact, the one the bound is based on.
  const double tc_min = contact_time(2 * g.v_max);
  const double t_end  = 8e-3;
  // Three steps, tc/50 (a usual DEM step), tc/100, tc/200; errors compared at the common times.
  const double                     dt0 = tc_min / 50;
  const long                       n0  = std::lround(t_end / dt0);
  std::vector<std::vector<double>> err;
  for (int lvl = 0; lvl < 3; ++lvl) {
    const int sub = 1 << lvl;
    err.push_back(run(g, dt0 / sub, n0 * sub, sub));
  }
  const std::size_t n = err[0].size();
  for (const auto& e : err)
    ASSERT_EQ(e.size(), n);
  for (int lvl = 0; lvl < 3; ++lvl) {
    const auto&  e     = err[lvl];
    const double ratio = dt0 / (1 << lvl) / tc_min;
    const double early = max_abs(e, 0, n / 4);
    const double drift = mean(e, 3 * n / 4, n) - mean(e, 0, n / 4);
    // (a) bounded by the harmonic estimate 8 (dt/t_c)^2.
    EXPECT_LT(max_abs(e, 0, n), 8 * ratio * ratio) << "dt = tc/" << 50 * (1 << lvl);
    // (c) no secular drift beyond the bounded fluctuation.
    EXPECT_LT(std::abs(drift), 0.5 * early) << "dt = tc/" << 50 * (1 << lvl);
    std::printf("dt = tc/%d: max |dE|/E %.3e (bound %.3e), first-quarter max %.3e, drift %.3e\n",
                50 * (1 << lvl), max_abs(e, 0, n), 8 * ratio * ratio, early, drift);
  }
  // (b) order 2. E(t) - E(0) = dt^2 g(state(t)) + ..., so over a window short enough that the
  // trajectories of the two steps still coincide (the first 1/32 of the run, ~0.3 collisions per
  // sphere; later, chaos decorrelates them and only the statistics scale), the error at dt is
  // 2^p times that at dt/2 at every instant: fit 2^p by least squares over that window.
  for (int lvl = 0; lvl < 2; ++lvl) {
    double a = 0, b = 0;
    for (std::size_t k = 0; k < n / 32; ++k) {
      a += err[lvl][k] * err[lvl + 1][k];
      b += err[lvl + 1][k] * err[lvl + 1][k];
    }
    const double order = std::log2(a / b);
    EXPECT_GT(order, 1.7) << "tc/" << 50 * (1 << lvl) << " -> tc/" << 100 * (1 << lvl);
    EXPECT_LT(order, 2.3) << "tc/" << 50 * (1 << lvl) << " -> tc/" << 100 * (1 << lvl);
    std::printf("order tc/%d -> tc/%d: %.3f\n", 50 * (1 << lvl), 100 * (1 << lvl), order);
  }
}
