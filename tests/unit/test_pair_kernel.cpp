// The blocked, vectorised pair kernel (dem/engine/pair_kernel.*) against the plain scalar loop it
// replaced: forces, torques, histories, touching flags and statistics must agree bit for bit, for
// every contact law, with one material (uniform blocks) and two (mixed blocks), while contacts
// open and close; for the laws that act beyond contact (adhesion, van der Waals) also with
// cohesion on: contacts holding past touching to their break, pairs within reach apart. (The
// reference calls the same ContactLaw::evaluate, one contact at a time, where the kernel may
// compute the contact radius of a block first (ContactLaw::radius_first); that the branch-free laws
// match the branched ones of 108f0c8 was checked against that build, bit for bit, see
// docs/performance.md.)
#include "dem/contact/time_step.hpp"
#include "dem/engine/pair_kernel.hpp"
#include "dem/engine/solver.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <variant>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

/// The scalar loop of Solver::pair_forces before the kernel (commit 108f0c8), as the reference.
/// A law that acts beyond contact sees every pair within rsum + reach, in contact (touching, or
/// bonded and not yet at its break) or not; its flags are the contacts after the step.
template <class Law>
PairStats reference_pair_forces(ParticleStore& p, NeighborList& list, const PairTable& pairs,
                                double dt, double reach = 0) {
  PairStats st;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const Vec3   xi = p.x[i], vi = p.v[i], wi = p.omega[i];
    const double ri = p.radius[i], mi = p.inv_mass[i], ii = p.inv_inertia[i];
    Vec3         fi, ti;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j     = list.partner(k);
      const Vec3          d     = xi - p.x[j];
      const double        rj    = p.radius[j];
      const double        rsum  = ri + rj;
      const double        d2    = norm2(d);
      std::uint8_t&       touch = list.touching(k);
      const double        rcut  = rsum + (Law::reaches ? reach : 0.0);
      if (d2 >= rcut * rcut) {
        if (touch) {
          list.history(k) = PairHistory{};
          if constexpr (Law::twisting_type::active)
            list.twist(k) = 0;
          touch = 0;
        }
        continue;
      }
      const bool bonded     = touch != 0;
      touch                 = 1;
      const double dist     = std::sqrt(d2);
      const double inv_rsum = 1.0 / rsum;
      ContactState c;
      c.n               = dist > 0 ? d * (1.0 / dist) : Vec3{0, 0, 1};
      c.overlap         = rsum - dist;
      c.r_star          = ri * rj * inv_rsum;
      c.m_star          = 1.0 / (mi + p.inv_mass[j]);
      c.arm_i           = ri * (1 - c.overlap * inv_rsum);
      c.arm_j           = rj * (1 - c.overlap * inv_rsum);
      c.v_rel           = vi - p.v[j] - cross(wi * c.arm_i + p.omega[j] * c.arm_j, c.n);
      c.omega_rel       = wi - p.omega[j];
      c.inv_inertia_sum = ii + p.inv_inertia[j];
      c.bonded          = bonded;
      // The law's view of the history: the list's pair part, and its twist for a law with one.
      constexpr bool kTwist = Law::twisting_type::active;
      ContactHistory h{list.history(k).spring, list.history(k).rolling, kTwist ? list.twist(k) : 0};
      const ContactResult r = Law::evaluate(pairs(p.material[i], p.material[j]), c, h, dt);
      list.history(k)       = {h.spring, h.rolling};
      if constexpr (kTwist)
        list.twist(k) = h.twist;
      fi += r.force;
      ti += r.torque_i;
      p.force[j] -= r.force;
      p.torque[j] += r.torque_j;
      st.max_overlap = std::max(st.max_overlap, c.overlap / std::min(ri, rj));
      touch          = r.contact;
      st.n_contacts += r.contact;
    }
    p.force[i] += fi;
    p.torque[i] += ti;
  }
  return st;
}

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// n_materials materials (1 or 2); with `cohesion`, surface energies and Hamaker constants strong
/// enough that contacts hold past touching and pairs attract across gaps.
template <class Law> void check_law(int n_materials, bool cohesion = false) {
  std::vector<Material> mats;
  for (int m = 0; m < n_materials; ++m) {
    Material a;
    a.name                       = "m";
    a.density                    = 2500 + 500 * m;
    a.youngs_modulus             = 1e7 * (1 + m);
    a.friction                   = 0.5 - 0.2 * m;
    a.rolling_friction           = 0.1 + 0.05 * m;
    a.normal_stiffness           = 50 + 20 * m;
    a.damping.restitution        = 0.5 + 0.2 * m;
    a.damping.reference_diameter = 60e-6;
    if (cohesion) {
      a.properties["surface_energy"]   = 0.02 * (1 + m);
      a.properties["hamaker_constant"] = 6.5e-20;
      a.properties["vdw_cutoff"]       = 0.4e-6;
    }
    mats.push_back(a);
  }
  const PairTable pairs(mats, models_of<Law>());
  // The largest reach of the scene's pairs, at the largest reduced radius (two 47 um spheres).
  double reach = 0;
  if constexpr (Law::reaches)
    for (std::size_t a = 0; a < mats.size(); ++a)
      for (std::size_t b = 0; b < mats.size(); ++b)
        reach = std::max(reach, Law::reach(pairs(std::uint16_t(a), std::uint16_t(b)), 0.5 * 47e-6));
  Domain       dom;
  const double side = 0.6e-3;
  dom.upper         = {side, side, side};
  dom.periodic      = {true, true, true};
  const double dt   = 0.1 * rayleigh_time(30e-6, 2500, 1e7, 0.3);

  // A jittered lattice, slightly denser than touching, with random velocities and spins.
  ParticleStore                          p;
  std::mt19937_64                        rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const int                              nc = 7;
  const double                           a  = side / nc;
  std::uint32_t                          id = 0;
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nc; ++j)
      for (int k = 0; k < nc; ++k, ++id) {
        const double r = id % 2 ? 47e-6 : 40e-6;
        p.add({(i + 0.5) * a + 8e-6 * u(rng), (j + 0.5) * a + 8e-6 * u(rng),
               (k + 0.5) * a + 8e-6 * u(rng)},
              {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)}, r, mats[id % n_materials].density,
              std::uint16_t(id % n_materials), id);
      }
  for (std::size_t i = 0; i < p.n_local; ++i)
    p.omega[i] = {4000 * u(rng), 4000 * u(rng), 4000 * u(rng)};
  NeighborList list;
  list.keep_twist(Law::twisting_type::active);
  list.set_reach(reach);
  list.build(p, dom, 10e-6);

  std::size_t opened = 0, closed = 0, sliding_or_rolling = 0, held_apart = 0, within_reach = 0;
  for (int it = 0; it < 60; ++it) {
    ParticleStore q  = p;
    NeighborList  lq = list;
    for (auto* s : {&p, &q}) {
      std::fill(s->force.begin(), s->force.end(), Vec3{});
      std::fill(s->torque.begin(), s->torque.end(), Vec3{});
    }
    const std::vector<std::uint8_t> before = list.touching_flags();
    const PairStats got  = pair_forces(AnyContactLaw{Law{}}, p, list, pairs, dt, nullptr, reach);
    const PairStats want = reference_pair_forces<Law>(q, lq, pairs, dt, reach);
    ASSERT_EQ(got.n_contacts, want.n_contacts);
    ASSERT_EQ(std::memcmp(&got.max_overlap, &want.max_overlap, sizeof(double)), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_TRUE(same_bits(p.force[i], q.force[i])) << "force " << i << " at " << it;
      ASSERT_TRUE(same_bits(p.torque[i], q.torque[i])) << "torque " << i << " at " << it;
    }
    for (std::size_t k = 0; k < list.n_pairs(); ++k) {
      ASSERT_EQ(list.touching(k), lq.touching(k));
      ASSERT_TRUE(same_bits(list.history(k).spring, lq.history(k).spring)) << "pair " << k;
      ASSERT_TRUE(same_bits(list.history(k).rolling, lq.history(k).rolling)) << "pair " << k;
      if constexpr (Law::twisting_type::active) {
        ASSERT_EQ(std::memcmp(&list.twist(k), &lq.twist(k), sizeof(double)), 0) << "pair " << k;
      }
      opened += !before[k] && list.touching(k);
      closed += before[k] && !list.touching(k);
      sliding_or_rolling += list.touching(k) && norm2(list.history(k).spring) > 0;
    }
    if (cohesion)
      for (std::size_t i = 0; i < p.n_local; ++i)
        for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
          const std::uint32_t j   = list.partner(k);
          const double        gap = norm(p.x[i] - p.x[j]) - p.radius[i] - p.radius[j];
          held_apart += list.touching(k) && gap > 0;
          within_reach += !list.touching(k) && gap > 0 && gap < reach;
        }
    // Move on: a drift of 0.1 um per call (contacts open and close), spins and velocities
    // perturbed (sliding, rolling).
    for (std::size_t i = 0; i < p.n_local; ++i) {
      p.x[i] += p.v[i] * (1e-7 / 0.5);
      p.v[i] += Vec3{0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)};
      p.omega[i] += Vec3{400 * u(rng), 400 * u(rng), 400 * u(rng)};
    }
    if (list.needs_rebuild(p))
      list.build(p, dom, 10e-6);
    else
      p.update_ghosts();
  }
  EXPECT_GT(opened, 0u);
  EXPECT_GT(closed, 0u);
  EXPECT_GT(sliding_or_rolling, 0u);
  // Contacts past touching, before their break (not DMT: it breaks on separation); pairs within
  // reach and not in contact (attracted by van der Waals, or evaluated and left out).
  double holds_to = 0;
  if constexpr (Law::adhesive)
    holds_to = -Law::normal_type::break_overlap(pairs(0, 0), 20e-6);
  if (cohesion && holds_to > 0) {
    EXPECT_GT(held_apart, 0u);
  }
  if (cohesion && reach > 0) {
    EXPECT_GT(within_reach, 0u);
  }
}

template <class Law> struct PairKernel : testing::Test {};
template <class V> struct AsTypes;
template <class... L> struct AsTypes<std::variant<L...>> { using type = testing::Types<L...>; };
TYPED_TEST_SUITE(PairKernel, AsTypes<AnyContactLaw>::type);

TYPED_TEST(PairKernel, MatchesScalarLoopOneMaterial) {
  check_law<TypeParam>(1);
}
TYPED_TEST(PairKernel, MatchesScalarLoopTwoMaterials) {
  check_law<TypeParam>(2);
}
TYPED_TEST(PairKernel, MatchesScalarLoopWithCohesion) {
  if constexpr (!TypeParam::reaches)
    GTEST_SKIP() << "no adhesion or van der Waals in this law";
  else
    check_law<TypeParam>(2, true);
}

} // namespace
