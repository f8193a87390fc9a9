// Neighbour search and the structures that make it fast: the pair list equals a brute-force
// search (periodic images included) after every rebuild, for sizes alike and far apart, contact
// history follows its pair through the cell sort, PairStash finds what was stashed on both of its
// paths, and a moving wall's candidate list holds every particle the wall touches.
#include "dem/contact/models.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/engine/solver.hpp"
#include "dem/neighbors/neighbor_list.hpp"
#include "dem/neighbors/pair_stash.hpp"
#include "dem/particles/parcel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

struct Entry {
  std::uint64_t key;
  int           value;
};

void check_stash(std::uint32_t id_range, unsigned seed) {
  std::mt19937                                 rng(seed);
  std::uniform_int_distribution<std::uint32_t> id(0, id_range);
  PairStash<Entry>                             stash;
  std::map<std::uint64_t, int>                 truth;
  for (int round = 0; round < 3; ++round) { // reused across builds, as the list does
    stash.clear();
    truth.clear();
    for (int k = 0; k < 2000; ++k) {
      const std::uint32_t a = id(rng), b = id(rng);
      if (a == b || truth.count(pair_key(a, b)))
        continue;
      truth[pair_key(a, b)] = k;
      stash.add({pair_key(a, b), k});
    }
    stash.index();
    for (const auto& [key, value] : truth) {
      const Entry* e = stash.find(key);
      ASSERT_NE(e, nullptr);
      EXPECT_EQ(e->value, value);
    }
    int absent = 0;
    for (int k = 0; k < 2000; ++k) {
      const std::uint32_t a = id(rng), b = id(rng) + 1;
      const auto          key = pair_key(a, b);
      if (!truth.count(key)) {
        EXPECT_EQ(stash.find(key), nullptr);
        ++absent;
      }
    }
    EXPECT_GT(absent, 0);
  }
}

/// Pairs (lower id, higher id) within r_i + r_j + skin, by the minimum image on periodic axes;
/// pairs of two particles below rest_below (frozen for good) within r_i + r_j + rest_gap.
std::set<std::pair<std::uint32_t, std::uint32_t>>
brute_force(const std::vector<Vec3>& x, const std::vector<double>& r,
            const std::vector<std::uint32_t>& ids, const Domain& d, double skin,
            double rest_below = -INFINITY, double rest_gap = 0) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  const Vec3                                        len = d.length();
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      Vec3 dx = x[i] - x[j];
      for (int a = 0; a < 3; ++a)
        if (d.periodic[a])
          dx[a] -= len[a] * std::round(dx[a] / len[a]);
      const bool   rest = x[i].z < rest_below && x[j].z < rest_below;
      const double rc   = r[i] + r[j] + (rest ? rest_gap : skin);
      if (norm2(dx) < rc * rc)
        out.insert({std::min(ids[i], ids[j]), std::max(ids[i], ids[j])});
    }
  return out;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> listed(const NeighborList&  nl,
                                                         const ParticleStore& p) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < p.n_local; ++i)
    for (std::uint32_t k = nl.begin(i); k < nl.end(i); ++k) {
      const auto a = p.id[i], b = p.id[nl.partner(k)];
      EXPECT_TRUE(out.insert({std::min(a, b), std::max(a, b)}).second) << "listed twice";
    }
  return out;
}

/// A box [0, upper] periodic in x and y, with n spheres of radii uniform in [r_lo, r_hi] at
/// random positions in it (ids 0 .. n-1).
std::pair<Domain, ParticleStore> random_bed(Vec3 upper, std::uint32_t n, double r_lo, double r_hi,
                                            unsigned seed) {
  Domain d;
  d.lower    = {0, 0, 0};
  d.upper    = upper;
  d.periodic = {true, true, false};
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> u(0, 1), r(r_lo, r_hi);
  ParticleStore                          p;
  for (std::uint32_t k = 0; k < n; ++k)
    p.add({u(rng) * upper.x, u(rng) * upper.y, u(rng) * upper.z}, {}, r(rng), 1000, 0, k);
  return {d, std::move(p)};
}

} // namespace

TEST(PairStash, FindsEveryEntryWithDenseIds) {
  check_stash(500, 1);
}

TEST(PairStash, FindsEveryEntryWithSparseIds) {
  check_stash(4000000000u, 2);
}

TEST(NeighborList, EqualsBruteForceAcrossRebuildsWithPeriodicImages) {
  auto [d, p] = random_bed({1e-3, 0.8e-3, 1e-3}, 600, 20e-6, 45e-6, 7);
  std::mt19937                           rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  const double                           skin = 8e-6;
  NeighborList                           nl;
  for (int build = 0; build < 4; ++build) {
    nl.build(p, d, skin);
    const std::vector<Vec3>          x(p.x.begin(), p.x.begin() + long(p.n_local));
    const std::vector<double>        r(p.radius.begin(), p.radius.begin() + long(p.n_local));
    const std::vector<std::uint32_t> ids(p.id.begin(), p.id.begin() + long(p.n_local));
    EXPECT_EQ(listed(nl, p), brute_force(x, r, ids, d, skin)) << "build " << build;
    p.clear_ghosts();
    for (std::size_t i = 0; i < p.n_local; ++i) // move everything, across the periodic faces
      p.x[i] += Vec3{0.3e-3 * u(rng), -0.2e-3 * u(rng), 0.1e-3 * (u(rng) - 0.5)};
  }
}

// Sizes twenty-fold apart, mostly small (as a clump's sub-spheres): the cells are then finer
// than the largest cut-off, and each particle searches only as far as its own largest pair
// reaches (rows beyond it skipped). A reach beyond contact adds to every pair's range.
TEST(NeighborList, EqualsBruteForceWithSizesTwentyfoldApart) {
  Domain d;
  d.lower    = {0, 0, 0};
  d.upper    = {1.2e-3, 0.6e-3, 0.8e-3};
  d.periodic = {true, true, false};
  std::mt19937                           rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  ParticleStore                          p;
  for (std::uint32_t k = 0; k < 3000; ++k) {
    const double r = k % 10 == 0 ? 40e-6 + 20e-6 * u(rng) : 3e-6 + 12e-6 * u(rng);
    p.add({u(rng) * d.upper.x, u(rng) * d.upper.y, u(rng) * d.upper.z}, {}, r, 1000, 0, k);
  }
  const double skin = 2e-6, reach = 1.5e-6;
  NeighborList nl;
  nl.set_reach(reach);
  nl.set_class_reference(60e-6); // classes 0 (40-60 um) and -2 to -4 (3-15 um)
  for (int build = 0; build < 3; ++build) {
    nl.build(p, d, skin);
    const std::vector<Vec3>          x(p.x.begin(), p.x.begin() + long(p.n_local));
    const std::vector<double>        r(p.radius.begin(), p.radius.begin() + long(p.n_local));
    const std::vector<std::uint32_t> ids(p.id.begin(), p.id.begin() + long(p.n_local));
    const auto                       truth = brute_force(x, r, ids, d, skin + reach);
    EXPECT_GT(truth.size(), 1000u);
    EXPECT_EQ(listed(nl, p), truth) << "build " << build;
    p.clear_ghosts();
    for (std::size_t i = 0; i < p.n_local; ++i)
      p.x[i] += Vec3{0.2e-3 * u(rng), 0.1e-3 * u(rng), 0.05e-3 * (u(rng) - 0.5)};
  }
}

// Frozen powder (Solver::freeze_below): a pair of two particles below the rest height keeps its
// distance for good, so it is listed only within contact (and the law's reach); a pair with a
// moving partner keeps the skin. Both searches: one size class, and several with a reach.
TEST(NeighborList, ListsFrozenPairsOnlyWithinContact) {
  for (const bool classes : {false, true}) {
    auto [d, p]       = random_bed({1e-3, 0.8e-3, 0.6e-3}, 1500, classes ? 8e-6 : 25e-6, 45e-6, 21);
    const double skin = 10e-6, reach = classes ? 2e-6 : 0.0, rest_below = 0.3e-3;
    NeighborList nl;
    nl.set_reach(reach);
    if (classes)
      nl.set_class_reference(45e-6);
    nl.set_rest_below(rest_below);
    nl.build(p, d, skin);
    const std::vector<Vec3>          x(p.x.begin(), p.x.begin() + long(p.n_local));
    const std::vector<double>        r(p.radius.begin(), p.radius.begin() + long(p.n_local));
    const std::vector<std::uint32_t> ids(p.id.begin(), p.id.begin() + long(p.n_local));
    const auto truth = brute_force(x, r, ids, d, skin + reach, rest_below, reach);
    const auto all   = brute_force(x, r, ids, d, skin + reach);
    EXPECT_LT(truth.size(), all.size()) << "frozen pairs beyond contact are left out";
    EXPECT_EQ(listed(nl, p), truth) << (classes ? "size classes" : "one class");
  }
}

// Classes count halvings down from the reference radius, so a distribution narrower than a
// factor 2 below it is one class, whatever powers of 2 it straddles.
TEST(SizeClass, CountsHalvingsBelowTheReference) {
  EXPECT_EQ(size_class(45e-6, 45e-6), 0);
  EXPECT_EQ(size_class(30e-6, 45e-6), 0); // binary exponents -14 and -15
  EXPECT_EQ(size_class(22.6e-6, 45e-6), 0);
  EXPECT_EQ(size_class(22.5e-6, 45e-6), -1); // exactly half: the next class
  EXPECT_EQ(size_class(3e-6, 48e-6), -4);
  EXPECT_EQ(size_class(50e-6, 45e-6), 0); // above the reference, and without one
  EXPECT_EQ(size_class(1e-6, 0), 0);
}

// Two ranks' lists, simulated in one process: each holds one half of the particles along x and
// the other half as halo copies. Together they must list every pair within range exactly once,
// whatever search each takes: here the left half is all of one class (30-45 um: the plain
// search), the right half one class or with 10 um spheres too, which puts smaller halo copies
// into the left list (the general search, where the smaller class lists the pair).
TEST(NeighborList, TwoRanksListEveryPairOnce) {
  for (const bool small_right : {false, true}) {
    Domain d;
    d.lower    = {0, 0, 0};
    d.upper    = {1.2e-3, 0.6e-3, 0.6e-3};
    d.periodic = {false, false, false};
    std::mt19937                           rng(small_right ? 5 : 4);
    std::uniform_real_distribution<double> u(0, 1), r_big(30e-6, 45e-6);
    std::vector<Vec3>                      x;
    std::vector<double>                    r;
    std::vector<std::uint32_t>             ids;
    ParticleStore                          half[2];
    for (std::uint32_t k = 0; k < 1500; ++k) {
      const Vec3   xk{u(rng) * d.upper.x, u(rng) * d.upper.y, u(rng) * d.upper.z};
      const int    side = xk.x < 0.5 * d.upper.x ? 0 : 1;
      const double rk   = side == 1 && small_right && k % 3 == 0 ? 10e-6 : r_big(rng);
      half[side].add(xk, {}, rk, 1000, 0, k);
      x.push_back(xk), r.push_back(rk), ids.push_back(k);
    }
    const double                                      skin  = 4e-6;
    const auto                                        truth = brute_force(x, r, ids, d, skin);
    std::set<std::pair<std::uint32_t, std::uint32_t>> both;
    std::size_t                                       n_listed = 0;
    for (int side = 0; side < 2; ++side) {
      ParticleStore& other = half[1 - side];
      NeighborList   nl;
      nl.set_class_reference(45e-6);
      nl.set_radius_bound(45e-6);
      nl.build(half[side], d, skin, {}, [&](ParticleStore& q) {
        Parcel out;
        for (std::uint32_t i = 0; i < other.n_local; ++i)
          other.ghost_to_parcel(i, {}, out);
        ParcelReader in(std::span<const char>(out.bytes));
        while (!in.done())
          q.ghost_from_parcel(in);
      });
      const auto mine = listed(nl, half[side]);
      n_listed += mine.size();
      both.insert(mine.begin(), mine.end());
    }
    EXPECT_GT(truth.size(), 1000u);
    EXPECT_EQ(both, truth) << (small_right ? "with" : "without") << " small spheres on the right";
    EXPECT_EQ(n_listed, truth.size()) << "a pair listed on both sides";
  }
}

TEST(NeighborList, HistoryFollowsItsPairThroughTheSort) {
  auto [d, p] = random_bed({1e-3, 1e-3, 1e-3}, 400, 40e-6, 40e-6, 3);
  NeighborList nl;
  nl.build(p, d, 10e-6);
  // Mark every listed pair as touching with a history that names it (seen from the lower id).
  std::map<std::uint64_t, Vec3> given;
  for (std::size_t i = 0; i < p.n_local; ++i)
    for (std::uint32_t k = nl.begin(i); k < nl.end(i); ++k) {
      const auto a = p.id[i], b = p.id[nl.partner(k)];
      const Vec3 h{double(std::min(a, b)), double(std::max(a, b)), 1};
      nl.touching(k)        = 1;
      nl.history(k).spring  = a < b ? h : -h;
      given[pair_key(a, b)] = h;
    }
  ASSERT_GT(given.size(), 100u);
  // Shift every particle by a third of the periodic length along x: the pairs stay the same,
  // but the wrap and the cell sort give a new order, and pairs across the periodic face become
  // direct ones and the other way round (their orientation then changes).
  for (std::size_t i = 0; i < p.n_local; ++i)
    p.x[i].x += 0.337e-3;
  std::size_t found = 0;
  nl.build(p, d, 10e-6);
  for (std::size_t i = 0; i < p.n_local; ++i)
    for (std::uint32_t k = nl.begin(i); k < nl.end(i); ++k) {
      const auto a = p.id[i], b = p.id[nl.partner(k)];
      const auto it = given.find(pair_key(a, b));
      if (it == given.end() || !nl.touching(k))
        continue;
      const Vec3 expect = a < b ? it->second : -it->second;
      EXPECT_EQ(nl.history(k).spring.x, expect.x);
      EXPECT_EQ(nl.history(k).spring.y, expect.y);
      ++found;
    }
  EXPECT_EQ(found, given.size());
}

TEST(WallCandidates, HoldEveryParticleAMovingBoxTouches) {
  SolverSettings s;
  s.domain.lower    = {0, 0, -0.1e-3};
  s.domain.upper    = {2e-3, 1e-3, 2e-3};
  s.domain.periodic = {false, true, false};
  s.gravity         = {0, 0, -9.81};
  s.skin            = 6e-6;
  s.contact         = choose<Hertz, RestitutionDamping>();
  Material m;
  m.youngs_modulus      = 1e7;
  m.poisson_ratio       = 0.3;
  m.density             = 2500;
  m.friction            = 0.5;
  m.damping.restitution = 0.5;
  s.materials           = {m};
  s.dt                  = 0.1 * rayleigh_time(30e-6, 2500, 1e7, 0.3);
  ParticleStore                          p;
  std::mt19937                           rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::uint32_t                          id = 0;
  for (int ix = 0; ix < 20; ++ix)
    for (int iy = 0; iy < 10; ++iy)
      for (int iz = 0; iz < 4; ++iz)
        p.add({0.6e-3 + ix * 70e-6, 0.05e-3 + iy * 95e-6, 35e-6 + iz * 70e-6},
              {0.01 * (u(rng) - 0.5), 0, 0}, 30e-6, 2500, 0, id++);
  PlaneGeometry     floor;
  BoxGeometry       blade{{0.3e-3, -1, 0.12e-3}, {0.4e-3, 2, 0.6e-3}};
  std::vector<Wall> walls;
  walls.emplace_back("floor", floor, std::uint16_t(0));
  walls.emplace_back("blade", blade, std::uint16_t(0), WallMotion({LinearMotion{{0.5, 0, 0}}}));
  Solver solver(s, std::move(p), std::move(walls));
  solver.start_motion();
  long touched = 0;
  for (int k = 0; k < 3000; ++k) {
    solver.step();
    const Wall& w    = solver.walls()[1];
    const auto& q    = solver.particles();
    const Vec3  t    = w.pose().translation;
    const auto& list = w.candidates();
    for (std::size_t i = 0; i < q.n_local; ++i) {
      Vec3 c = q.x[i] - t, nearest;
      for (int a = 0; a < 3; ++a)
        nearest[a] = std::clamp(c[a], blade.lower[a], blade.upper[a]);
      if (norm(c - nearest) < q.radius[i]) {
        ++touched;
        EXPECT_TRUE(std::binary_search(list.begin(), list.end(), std::uint32_t(i)))
            << "step " << k << " particle " << i;
      }
    }
  }
  EXPECT_GT(touched, 1000); // the blade did push through the particles
}
