// The domain decomposition (dem/parallel/halo.hpp) against one rank, on 1 to 4 ranks (ctest runs
// this binary under mpirun -np 1, 2, 3 and 4). Every rank also runs the scene alone (no
// decomposition); the decomposed run gathered by id must match it.
//
// Theory. A decomposition changes what each rank computes, not the physics: every pair is
// listed once (on the rank of its lower id), gets the same force with opposite signs, and the
// same joules; particles carry their wall and pair histories when they change rank. What differs
// is the order of the floating-point sums of each particle's forces (contributions from another
// rank arrive after the local ones), a perturbation of ~1e-16 relative per step. Chaos amplifies
// it: in the periodic gas by ~e per 130 steps (tests/verification/test_periodic.cpp measured the
// same amplification for a change of memory order), so after 800 steps the runs differ by
// ~1e-10 R; we allow 1e-9 R on positions and the test_periodic bound on velocities. A physics
// error (a pair missed or counted twice across a rank boundary, a history lost in a migration)
// changes positions by ~dt^2 F/m per step, orders of magnitude more.
// - Momentum: no gravity, no walls: P is conserved to round-off, 1e-12 of sum |p_i|, as on one
//   rank.
// - Heat: the ledger of all ranks closes to round-off (1e-12 of the turnover), and the
//   temperatures follow the one-rank run to the same relative 1e-9 as positions.
// - The particle count is conserved, and particles leaving an open end are counted once.
// - The list's rebuild decision takes every rank's two largest displacements: two spheres flying
//   at each other from two ranks, each its rank's only moving one, rebuild at the steps of one
//   rank (a decision from each rank's own two rebuilt 73 steps late here, and fails the test).
// - A clump scene's ranks without a body take part in every collective (one body on 1-4 ranks).
// - Clumps: a body and all its sub-spheres live on the rank of its centre of mass; a heated bed
//   of five-sphere bodies (a large sphere with a chain of small ones) sliding along periodic x
//   (bodies straddle rank boundaries and the periodic face) follows the one-rank run within 10
//   times the spread a one-ulp nudge of the velocities gives (the test says why), with every body
//   on exactly one rank, every sub-sphere with its body, one temperature per body, and the ledger
//   of all ranks to 1e-12.
// - Checkpoints: the ranks' parts of an archive (ArchiveWriter::put_parts) are written by every
//   rank into one file through parallel HDF5 and read back byte for byte, beside what the writing
//   rank stored alone; no temporary file is left.
#include "../verification/heat_common.hpp"
#include "../verification/periodic_gas.hpp"

#include "base/archive.hpp"
#include "dem/clumps/clump_shape.hpp"
#include "dem/engine/solver.hpp"
#include "dem/io/clump_insertion.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <map>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

int n_ranks() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

/// Every rank's particles, by id, on every rank.
ParticleStore gathered(const Solver& s) {
  if (!s.decomposed())
    return s.particles();
  ParticleStore p = s.halo()->gather(s.particles(), 0);
  // Rank 0 holds them; the others receive rank 0's copy.
  Parcel bytes;
  for (std::size_t i = 0; i < p.n_local; ++i)
    p.owned_to_parcel(i, bytes);
  int size = int(bytes.bytes.size());
  MPI_Bcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD);
  bytes.bytes.resize(std::size_t(size));
  MPI_Bcast(bytes.bytes.data(), size, MPI_CHAR, 0, MPI_COMM_WORLD);
  ParticleStore all;
  all.with_heat = s.particles().has_heat();
  ParcelReader in(bytes.bytes);
  while (!in.done())
    all.owned_from_parcel(in);
  return all;
}

long long total(const Solver& s) {
  return s.decomposed() ? s.halo()->sum((long long)s.particles().n_local)
                        : (long long)s.particles().n_local;
}

} // namespace

TEST(Decomposition, GasMatchesOneRank) {
  const GasScene s  = make_gas();
  SolverSettings st = gas_settings(s, {0, 0, 0});
  Solver         alone(st, store(s, identity(s.x.size()), {}), {});
  st.decomposition = MPI_COMM_WORLD;
  Solver split(st, store(s, identity(s.x.size()), {}), {});
  EXPECT_EQ(split.decomposed(), n_ranks() > 1);
  auto momentum = [](const ParticleStore& p, double& scale) {
    Vec3 tot;
    scale = 0;
    for (std::size_t i = 0; i < p.n_local; ++i)
      tot += p.v[i] * p.mass(i), scale += norm(p.v[i]) * p.mass(i);
    return tot;
  };
  double     scale0 = 0;
  const Vec3 p0     = momentum(gathered(split), scale0);
  for (long k = 1; k <= kSteps; ++k) {
    alone.step();
    split.step();
    ASSERT_EQ(total(split), (long long)s.x.size()) << "step " << k;
    if (k % 100 == 0) {
      double     scale = 0;
      const Vec3 pk    = momentum(gathered(split), scale);
      ASSERT_LT(norm(pk - p0), 1e-12 * scale) << "step " << k;
    }
  }
  const ById a = by_id(alone.particles()), b = by_id(gathered(split));
  EXPECT_LT(max_position_difference(a, b, s.box), 1e-9 * kR);
  EXPECT_LT(max_difference(a.v, b.v), dv_tolerance(s));
  EXPECT_LT(max_difference(a.w, b.w), 2.5 * dv_tolerance(s) / kR);
  // The gas crossed rank boundaries: with 800 steps of ~0.5 R travel and slabs a few R wide.
  if (split.decomposed()) {
    EXPECT_GT(split.neighbors().n_builds(), 10u);
  }
  const Energies ea = alone.energies(), eb = split.energies();
  EXPECT_NEAR(eb.kinetic(), ea.kinetic(), 1e-9 * ea.kinetic());
}

TEST(Decomposition, RebuildsWhenTwoRanksFastestApproach) {
  // The list holds while the two largest displacements since the build sum below the skin
  // (NeighborList::needs_rebuild). Two spheres A and B fly at each other from two slabs, each the
  // only moving sphere of its rank, among spheres at rest. Each rank alone would see
  // d_A + 0 and rebuild twice as late as the rule allows, after A and B could have closed in by
  // twice the skin unseen; over the ranks the decision takes every rank's two largest
  // (Solver::stale_over_ranks, the checks carried ahead), so it rebuilds at the steps one rank
  // does, and A and B collide as on one rank.
  GasScene s;
  s.box = 40 * kR;
  for (int k = 0; k < 16; ++k) { // at rest, off A and B's line
    s.x.push_back({(k + 0.5) * s.box / 16, 0.5 * s.box + 4 * kR, 0.5 * s.box});
    s.v.push_back({});
  }
  const double u = 1.0;
  s.x.push_back({0.5 * s.box - 3 * kR, 0.5 * s.box, 0.5 * s.box}); // A
  s.v.push_back({u, 0, 0});
  s.x.push_back({0.5 * s.box + 3 * kR, 0.5 * s.box, 0.5 * s.box}); // B
  s.v.push_back({-u, 0, 0});
  s.w.assign(s.x.size(), Vec3{});
  s.r.assign(s.x.size(), kR);
  s.dt               = make_gas().dt;
  SolverSettings st  = gas_settings(s, {0, 0, 0});
  const auto     ids = identity(s.x.size());
  Solver         alone(st, store(s, ids, {}), {});
  st.decomposition = MPI_COMM_WORLD;
  Solver split(st, store(s, ids, {}), {});
  if (n_ranks() == 2) { // the case the rule is for: A and B each on its own rank
    ASSERT_NE(split.halo()->owner(s.x[16].x), split.halo()->owner(s.x[17].x));
  }
  // Until A and B have met (a gap of 4 R closing at 2 u) and flown apart again.
  const long  steps        = long(std::ceil(4 * kR / (u * s.dt)));
  std::size_t builds_alone = 0, first_wrong = 0;
  for (long k = 1; k <= steps; ++k) {
    alone.step();
    split.step();
    builds_alone = alone.neighbors().n_builds();
    if (first_wrong == 0 && split.neighbors().n_builds() != builds_alone)
      first_wrong = std::size_t(k);
  }
  EXPECT_EQ(first_wrong, 0u) << "the build counts parted at step " << first_wrong;
  // With the skin of 0.1 R and 4 R to close, many builds (each after 0.05 R of travel).
  EXPECT_GT(builds_alone, 40u);
  const ById a = by_id(alone.particles()), b = by_id(gathered(split));
  EXPECT_LT(a.v[16].x, 0.0); // A bounced off B
  EXPECT_GT(a.v[17].x, 0.0);
  EXPECT_LT(max_position_difference(a, b, s.box), 1e-9 * kR);
  EXPECT_LT(max_difference(a.v, b.v), 1e-9 * u);
}

TEST(Decomposition, SlidingHeatedBedMatchesOneRank) {
  // A bed of 12 x 12 x 6 spheres, periodic in x and y, on a floor at 600 K, the whole bed
  // sliding along x at 0.3 m/s: contacts persist while the particles change rank, so pair and
  // wall histories must travel with them; heat flows from the floor and between particles
  // across rank boundaries.
  auto make = [](bool split) {
    Bed b = make_bed(true, 12, 6, 0.05);
    for (std::size_t i = 0; i < b.particles.n_local; ++i)
      b.particles.v[i].x += 0.3;
    b.walls[0].thermal.mode        = WallThermal::Mode::fixed;
    b.walls[0].thermal.temperature = 600;
    if (split)
      b.settings.decomposition = MPI_COMM_WORLD;
    return Solver(b.settings, std::move(b.particles), std::move(b.walls));
  };
  Solver       alone = make(false), split = make(true);
  const auto   n               = total(alone);
  const double r               = 30e-6;
  double       worst_imbalance = 0;
  for (long k = 1; k <= 3000; ++k) {
    alone.step();
    split.step();
    if (k % 500 == 0) {
      ASSERT_EQ(total(split), n) << "step " << k;
      // The global ledger: every rank's entries summed (one reference temperature).
      const auto& l    = split.heat_ledger();
      double      e[4] = {l.stored(split.particles()) - l.stored_initial, l.net_in(), l.turnover,
                          split.walls()[0].heat.into_powder};
      if (split.decomposed())
        split.halo()->sum(e);
      if (e[2] > 0)
        worst_imbalance = std::max(worst_imbalance, std::abs(e[0] - e[1]) / e[2]);
      EXPECT_NEAR(e[3], alone.walls()[0].heat.into_powder,
                  1e-9 * std::abs(alone.walls()[0].heat.into_powder));
    }
  }
  EXPECT_LT(worst_imbalance, 1e-12);
  const ParticleStore a = alone.particles(), b = gathered(split);
  const ById          xa = by_id(a), xb = by_id(b);
  const double        side = 12 * 2 * 45e-6 * 1.02;
  double              dx   = 0;
  for (std::size_t q = 0; q < xa.x.size(); ++q)
    for (int d = 0; d < 3; ++d) {
      double diff = xa.x[q][d] - xb.x[q][d];
      if (d < 2)
        diff -= side * std::round(diff / side);
      dx = std::max(dx, std::abs(diff));
    }
  EXPECT_LT(dx, 1e-9 * r);
  double dt_max = 0;
  for (std::size_t i = 0; i < a.n_local; ++i)
    dt_max = std::max(dt_max, std::abs(a.temperature[index_of(a, std::uint32_t(i))] -
                                       b.temperature[index_of(b, std::uint32_t(i))]));
  EXPECT_LT(dt_max, 1e-9 * 600);
  // The floor, hotter than every particle, heated the bed.
  EXPECT_GT(alone.walls()[0].heat.into_powder, 0.0);
}

TEST(Decomposition, SlabsFollowTheParticlesAndOpenEndsRemove) {
  // A cloud in the first quarter of a long open box, thrown along +x: the slabs move with it
  // (rebalancing), and the particles that pass the far end leave the run, each counted once.
  auto make = [](bool split) {
    const GasScene gas = make_gas();
    SolverSettings st  = gas_settings(gas, {0, 0, 0});
    st.domain.upper.x  = 4 * gas.box;
    st.domain.periodic = {false, true, true};
    ParticleStore p    = store(gas, identity(gas.x.size()), {});
    for (std::size_t i = 0; i < p.n_local; ++i)
      p.v[i].x += 30.0;
    if (split)
      st.decomposition = MPI_COMM_WORLD;
    return Solver(st, std::move(p), {});
  };
  Solver alone = make(false), split = make(true);
  // Until the cloud has travelled 3.5 boxes: its rear half has not yet passed the end at 4.
  const GasScene gas   = make_gas();
  const long     steps = long(std::ceil(3.5 * gas.box / (30.0 * gas.dt)));
  for (long k = 0; k < steps; ++k) {
    alone.step();
    split.step();
  }
  const long long removed = split.decomposed() ? split.halo()->sum((long long)split.n_removed())
                                               : (long long)split.n_removed();
  EXPECT_GT(alone.n_removed(), 0u);
  EXPECT_EQ(removed, (long long)alone.n_removed());
  EXPECT_EQ(total(split), total(alone));
  if (split.decomposed()) {
    EXPECT_GT(split.halo()->n_rebalanced(), 1u);
    std::vector<long long> n(static_cast<std::size_t>(n_ranks()), 0);
    long long              mine = (long long)split.particles().n_local;
    MPI_Allgather(&mine, 1, MPI_LONG_LONG, n.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD);
    const double mean = double(total(split)) / n_ranks();
    for (auto c : n)
      EXPECT_LT(double(c), 1.25 * mean + 8) << "ranks hold unequal shares";
  }
}

namespace {
/// How far two gathered clump runs are apart: bodies' centres (periodic in x and y of length
/// `side`) [m], orientations [rad], temperatures [K].
struct ClumpDistance {
  double x = 0, q = 0, t = 0;
};
ClumpDistance distance(const Solver::Gathered& a, const Solver::Gathered& g, double side) {
  ClumpDistance d;
  for (std::size_t b = 0; b < a.bodies.size(); ++b) {
    for (int k = 0; k < 3; ++k) {
      double diff = a.bodies.x[b][k] - g.bodies.x[b][k];
      if (k < 2)
        diff -= side * std::round(diff / side);
      d.x = std::max(d.x, std::abs(diff));
    }
    d.q = std::max(d.q, a.bodies.q[b].angularDistance(g.bodies.q[b]));
  }
  for (std::size_t i = 0; i < g.particles.n_local; ++i)
    d.t = std::max(d.t, std::abs(a.particles.temperature[i] - g.particles.temperature[i]));
  return d;
}
} // namespace

namespace {
constexpr double kRs = 30e-6;

/// A heated bed of bodies of a large sphere with a chain of small ones (a "lollipop": a small
/// sub-sphere reaches 2.6 R beyond its body's centre) sliding along x while it falls on the
/// floor; x periodic, or open at both ends (`open_x`), where the bodies leave at the far end.
Solver lollipop_bed(bool split, bool nudge, bool open_x = false,
                    const std::function<double(const Vec3&, double)>& floor = {},
                    std::size_t                                       count = 200) {
  constexpr double kRho         = 2500;
  Bed              b            = make_bed(true, 8, 1, 0.05); // its settings, floor and material
  b.settings.domain.periodic[0] = !open_x;
  ClumpTemplate t;
  t.name   = "lollipop";
  t.center = {
      {0, 0, 0}, {1.1 * kRs, 0, 0}, {1.5 * kRs, 0, 0}, {1.9 * kRs, 0, 0}, {2.3 * kRs, 0, 0}};
  t.radius = {kRs, 0.3 * kRs, 0.3 * kRs, 0.3 * kRs, 0.3 * kRs};
  const std::vector<ClumpShape> shapes{make_clump_shape(t)};
  ParticleStore                 p;
  BodyStore                     bodies;
  std::uint32_t                 next = 0, next_body = 0;
  ClumpFill                     fill;
  fill.region.name               = "bed";
  fill.region.lower              = {0, 0, 0.2 * kRs};
  fill.region.upper              = {b.settings.domain.upper.x, b.settings.domain.upper.y, 16 * kRs};
  fill.region.density            = kRho;
  fill.region.count              = count;
  fill.region.velocity           = {0.3, 0, -0.4}; // sliding along x while it falls on the floor
  fill.region.seed               = 5;
  fill.shapes                    = {0};
  fill.fractions                 = {1.0};
  b.walls[0].thermal.mode        = WallThermal::Mode::fixed;
  b.walls[0].thermal.temperature = 600;
  if (floor) {
    b.walls[0].thermal.mode     = WallThermal::Mode::callback;
    b.walls[0].thermal.at_point = floor;
  }
  fill_region_clumps(p, bodies, fill, shapes, nullptr, next, next_body, b.walls, b.settings.domain);
  if (nudge)
    for (auto& v : bodies.v)
      v.z = std::nextafter(v.z, 0.0);
  std::vector<double> t0(p.n_local);
  for (std::size_t i = 0; i < p.n_local; ++i)
    t0[i] = 300 + 20.0 * (p.body[i] % 9); // one temperature per body
  enable_heat(p, t0, b.settings.materials);
  if (split)
    b.settings.decomposition = MPI_COMM_WORLD;
  return Solver(b.settings, std::move(p), std::move(b.walls), std::move(bodies));
}
} // namespace

TEST(Decomposition, SlidingHeatedClumpBedMatchesOneRank) {
  // A small sub-sphere reaches 2.6 R beyond its body's centre, far more than the contact distance
  // of two small ones (0.6 R) falls short of the halo's 2 R, so a halo without the bodies' reach
  // misses contacts (measured: an overlap of 148 % on 2 ranks, centres 2 R apart on 3).
  // Tolerance from the run's own sensitivity: the one-rank run again with every body's velocity
  // one ulp off; the decomposition (another order of the same sums) may differ from one rank by
  // at most 10 times that (measured: 0.05 to 0.08 times it), and by 1e-9 R (the gas's bound) where
  // the nudge does less.
  Solver alone = lollipop_bed(false, false), nudged = lollipop_bed(false, true),
         split     = lollipop_bed(true, false);
  const auto n     = total(alone);
  const auto side  = alone.settings().domain.length().x;
  double     worst = 0;
  for (long k = 1; k <= 3000; ++k) {
    alone.step();
    nudged.step();
    split.step();
    if (k % 500 == 0) {
      ASSERT_EQ(total(split), n) << "step " << k;
      worst = std::max(worst, split.totals().imbalance); // all ranks' ledger (collective)
    }
  }
  EXPECT_LT(worst, 1e-12);
  const auto a = alone.gather(), g = split.gather();
  if (split.decomposed() && split.halo()->rank() != 0)
    return; // rank 0 holds the gathered run
  ASSERT_EQ(a.bodies.size(), g.bodies.size());
  ASSERT_EQ(g.particles.n_local, a.particles.n_local);
  for (std::size_t b = 0; b < a.bodies.size(); ++b)
    ASSERT_EQ(a.bodies.id[b], g.bodies.id[b]);
  // Every sub-sphere with its body (the same body id), one temperature per body.
  std::vector<double> tb(g.bodies.size(), -1);
  for (std::size_t i = 0; i < g.particles.n_local; ++i) {
    ASSERT_EQ(a.particles.id[i], g.particles.id[i]);
    ASSERT_EQ(a.bodies.id[a.particles.body[i]], g.bodies.id[g.particles.body[i]]);
    auto& t = tb[g.particles.body[i]];
    if (t < 0)
      t = g.particles.temperature[i];
    EXPECT_EQ(g.particles.temperature[i], t);
  }
  const ClumpDistance d = distance(a, g, side), ulp = distance(a, nudged.gather(), side);
  std::printf("clump bed on %d ranks (%zu bodies, %zu contacts at the end): centres within %.3g R, "
              "orientations %.3g rad, temperatures %.3g K of one rank; one ulp of velocity: "
              "%.3g R, %.3g rad, %.3g K\n",
              n_ranks(), g.bodies.size(), alone.n_contacts(), d.x / kRs, d.q, d.t, ulp.x / kRs,
              ulp.q, ulp.t);
  EXPECT_GT(ulp.x, 0.0); // the nudge was felt
  EXPECT_LT(d.x, std::max(10 * ulp.x, 1e-9 * kRs));
  EXPECT_LT(d.q, std::max(10 * ulp.q, 1e-9));
  EXPECT_LT(d.t, std::max(10 * ulp.t, 1e-9 * 600));
  EXPECT_GT(alone.walls()[0].heat.into_powder, 0.0);
}

TEST(Decomposition, RanksWithoutBodiesTakePartInEveryCollective) {
  // One body on every rank count: all ranks but one hold no body, and must still take part in
  // the clump scene's collectives (its migration of bodies, its rebuild decision at the drift);
  // a choice by the rank's own bodies left the empty ranks in other collectives (a hang on 2
  // ranks, before). The body slides along the periodic x over the floor, heated from it.
  Solver alone = lollipop_bed(false, false, false, {}, 1),
         split = lollipop_bed(true, false, false, {}, 1);
  ASSERT_EQ(total(alone), 5u);
  for (long k = 1; k <= 3000; ++k) {
    alone.step();
    split.step();
  }
  EXPECT_EQ(total(split), 5u);
  const auto a = alone.gather(), g = split.gather();
  if (split.decomposed() && split.halo()->rank() != 0)
    return;
  ASSERT_EQ(g.bodies.size(), 1u);
  // One body against the floor: the same sums in the same order on any rank count.
  EXPECT_EQ(g.bodies.x[0].x, a.bodies.x[0].x);
  EXPECT_EQ(g.bodies.x[0].z, a.bodies.x[0].z);
  EXPECT_EQ(g.particles.temperature[0], a.particles.temperature[0]);
  EXPECT_GT(alone.neighbors().n_builds(), 3u);
  std::printf("one body on %d ranks: at x = %.3g m of the box's %.3g m at the end, %zu builds\n",
              n_ranks(), a.bodies.x[0].x, alone.settings().domain.length().x,
              alone.neighbors().n_builds());
}

TEST(Decomposition, ClumpsLeavingAnOpenEndGoWithAllTheirSubSpheres) {
  // The lollipop bed open along x: bodies that pass the far end leave the run with all their
  // sub-spheres (a body goes as soon as one of its sub-spheres is out), on whichever rank, while
  // halo copies of other ranks' sub-spheres are present there; the same bodies as on one rank.
  Solver alone = lollipop_bed(false, false, true), split = lollipop_bed(true, false, true);
  for (long k = 1; k <= 3000; ++k) {
    alone.step();
    split.step();
  }
  const long long removed = split.decomposed() ? split.halo()->sum((long long)split.n_removed())
                                               : (long long)split.n_removed();
  std::printf("%zu of 1000 sub-spheres left the run on one rank, %lld on %d ranks\n",
              alone.n_removed(), removed, n_ranks());
  EXPECT_GT(alone.n_removed(), 100u); // 20 bodies
  EXPECT_EQ(removed, (long long)alone.n_removed());
  EXPECT_EQ(total(split), total(alone));
  const auto a = alone.gather(), g = split.gather();
  if (split.decomposed() && split.halo()->rank() != 0)
    return;
  ASSERT_EQ(a.bodies.size(), g.bodies.size());
  EXPECT_EQ(a.particles.n_local, 5 * a.bodies.size());
  for (std::size_t b = 0; b < a.bodies.size(); ++b)
    ASSERT_EQ(a.bodies.id[b], g.bodies.id[b]);
  for (std::size_t i = 0; i < g.particles.n_local; ++i)
    ASSERT_EQ(a.bodies.id[a.particles.body[i]], g.bodies.id[g.particles.body[i]]);
}

TEST(Decomposition, ArchivePartsAreWrittenByEveryRankInParallel) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const auto path = std::filesystem::temp_directory_path() /
                    ("pulvis_test_parts_np" + std::to_string(size) + ".h5");
  // Parts of different sizes (one empty), each byte naming its rank and place.
  auto part_of = [](int r) {
    std::vector<std::uint8_t> bytes(r == 1 ? 0 : std::size_t(1000 * (r + 1) + 7));
    for (std::size_t k = 0; k < bytes.size(); ++k)
      bytes[k] = std::uint8_t((31 * r + 7 * k) % 251);
    return bytes;
  };
  {
    ArchiveWriter out(path, rank == 0);
    out.put("before", 2.5);
    out.put_parts("dem", MPI_COMM_WORLD, part_of(rank));
    out.put_int("after", 42);
    out.commit();
  }
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  const ArchiveReader in(path);
  EXPECT_EQ(in.scalar("before"), 2.5);
  EXPECT_EQ(in.integer("after"), 42);
  for (int r = 0; r < size; ++r)
    EXPECT_EQ(in.uint8s("dem/rank_" + std::to_string(r)), part_of(r)) << "part of rank " << r;
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0)
    std::filesystem::remove(path);
}

namespace {
/// The floor's temperature in the replay tests: varying in space and time, as a coupled plate's.
double floor_at(const Vec3& p, double t, double offset) {
  return 400 + 2e5 * p.x - 3e5 * p.y + 50 * t + offset;
}

/// This rank's thermal state after a window.
struct ThermalState {
  std::vector<double>      temperature; ///< owned, in this rank's order
  HeatLedger               ledger;
  std::vector<HeatDeposit> deposits; ///< the floor's, per owned particle, then its orphans
  double                   into_floor = 0;
};
ThermalState thermal_state(const Solver& s) {
  const auto&  p = s.particles();
  ThermalState w;
  w.temperature.assign(p.temperature.begin(), p.temperature.begin() + long(p.n_local));
  w.ledger      = s.heat_ledger();
  w.deposits    = s.walls()[0].heat.deposits;
  const auto& o = s.walls()[0].heat.orphans;
  w.deposits.insert(w.deposits.end(), o.begin(), o.end());
  w.into_floor = s.walls()[0].heat.into_powder;
  return w;
}

/// The first pass again, bit for bit: every temperature, ledger entry and deposit of this rank.
void expect_identical(const ThermalState& a, const ThermalState& b) {
  ASSERT_EQ(a.temperature.size(), b.temperature.size());
  for (std::size_t i = 0; i < a.temperature.size(); ++i)
    ASSERT_EQ(a.temperature[i], b.temperature[i]) << "particle " << i;
  EXPECT_EQ(a.ledger.turnover, b.ledger.turnover);
  EXPECT_EQ(a.ledger.removed_out, b.ledger.removed_out);
  EXPECT_EQ(a.ledger.wall_in, b.ledger.wall_in);
  EXPECT_EQ(a.into_floor, b.into_floor);
  ASSERT_EQ(a.deposits.size(), b.deposits.size());
  for (std::size_t k = 0; k < a.deposits.size(); ++k) {
    EXPECT_EQ(a.deposits[k].energy, b.deposits[k].energy) << "deposit " << k;
    EXPECT_EQ(a.deposits[k].weight, b.deposits[k].weight) << "deposit " << k;
  }
}

/// Replays `record` with the floor `offset` kelvin warmer; returns the state.
ThermalState replayed(Solver& s, ThermalRecord& record, double offset) {
  s.replay_thermal(record, {0},
                   [offset](const Vec3& p, double t) { return floor_at(p, t, offset); });
  return thermal_state(s);
}

/// All ranks' heat through the floor and the ledger's |stored change - net in| / turnover.
std::pair<double, double> floor_heat_and_imbalance(const Solver& s) {
  const auto& l = s.heat_ledger();
  double e[4] = {l.stored(s.particles()) - l.stored_initial, l.net_in(), l.turnover, l.wall_in[0]};
  if (s.decomposed())
    s.halo()->sum(e);
  return {e[3], std::abs(e[0] - e[1]) / e[2]};
}

/// The changes of two replays (floor +1 K and +2 K) against the first pass: linear in the
/// offset (no radiation, constant convection), to the round-off of the window's steps (each
/// rounds every ~500 K temperature once, 1.1e-16 relative: 2500 steps, 1.4e-10 K).
void expect_linear(const ThermalState& first, const ThermalState& one, const ThermalState& two) {
  constexpr double kRoundOff = 2e-10;
  for (std::size_t i = 0; i < first.temperature.size(); ++i) {
    const double d1 = one.temperature[i] - first.temperature[i];
    const double d2 = two.temperature[i] - first.temperature[i];
    EXPECT_NEAR(d2, 2 * d1, 1e-9 * std::abs(d1) + kRoundOff) << "particle " << i;
    EXPECT_GE(d1, -kRoundOff) << "a warmer floor cooled particle " << i;
  }
}

/// Whether this rank's owned ids changed between two id lists (any rank: collective).
bool ids_changed(const Solver& s, std::vector<std::uint32_t> before) {
  const auto&                p = s.particles();
  std::vector<std::uint32_t> now(p.id.begin(), p.id.begin() + long(p.n_local));
  std::sort(before.begin(), before.end());
  std::sort(now.begin(), now.end());
  return s.halo()->any(before != now);
}
std::vector<std::uint32_t> owned_ids(const Solver& s) {
  return {s.particles().id.begin(), s.particles().id.begin() + long(s.particles().n_local)};
}
} // namespace

TEST(Decomposition, ThermalReplayReproducesTheWindowAndMatchesOneRank) {
  // The implicit coupling's replay (dem/heat/thermal_replay.hpp) over ranks. The sliding heated
  // bed with its floor's temperature from a callback (as a coupled plate's), its top layer thrown
  // up out of a lowered domain: the window holds builds at which particles change rank (the bed
  // slides 0.3 mm, a slab is 0.28 mm on 4 ranks) and leave the run.
  // 1. A replay with the recorded floor repeats the first pass bit for bit on every rank: the
  //    replay moves the temperatures as the migrations did and sends them to the halo copies
  //    along each build's lists; any mistake there changes a temperature by ~H dt dT / C.
  // 2. Replays with the floor 1 K and 2 K warmer are linear in the offset and keep the ledger of
  //    all ranks closed (1e-12 of the turnover); they follow the same replays on one rank to the
  //    bound of the first pass (1e-9 of 600 K: the runs differ by the order of sums).
  double offset = 0;
  auto   make   = [&offset](bool split) {
    Bed          b            = make_bed(true, 12, 6, 0.05);
    auto&        p            = b.particles;
    const double top          = p.x[p.n_local - 1].z;
    b.settings.domain.upper.z = top + 1.7e-3; // the thrown layer leaves during the window
    for (std::size_t i = 0; i < p.n_local; ++i) {
      p.v[i].x += 0.3;
      if (p.x[i].z > top - 4e-5)
        p.v[i].z = 1.0;
    }
    b.walls[0].thermal.mode     = WallThermal::Mode::callback;
    b.walls[0].thermal.at_point = [&offset](const Vec3& x, double t) {
      return floor_at(x, t, offset);
    };
    if (split)
      b.settings.decomposition = MPI_COMM_WORLD;
    return Solver(b.settings, std::move(b.particles), std::move(b.walls));
  };
  Solver alone = make(false), split = make(true);
  alone.run_steps(3000);
  split.run_steps(3000);
  const auto    n0      = total(alone);
  const auto    builds0 = alone.neighbors().n_builds();
  const auto    ids0    = owned_ids(split);
  ThermalRecord ra, rs;
  alone.record_thermal(&ra);
  split.record_thermal(&rs);
  alone.run_steps(2500);
  split.run_steps(2500);
  alone.record_thermal(nullptr);
  split.record_thermal(nullptr);
  ASSERT_GT(alone.neighbors().n_builds(), builds0 + 1) << "the window must contain builds";
  ASSERT_LT(total(split), n0) << "the window must drop particles";
  ASSERT_EQ(total(split), total(alone));
  if (split.decomposed()) {
    ASSERT_TRUE(ids_changed(split, ids0)) << "particles must change rank in the window";
  }
  const ThermalState first = thermal_state(split), first_alone = thermal_state(alone);

  expect_identical(replayed(split, rs, 0), first);
  expect_identical(replayed(alone, ra, 0), first_alone);

  const ThermalState one                  = replayed(split, rs, 1);
  const auto [q1, imbalance1]             = floor_heat_and_imbalance(split);
  const ThermalState one_alone            = replayed(alone, ra, 1);
  const auto [q1_alone, imbalance1_alone] = floor_heat_and_imbalance(alone);
  const auto         a = gathered(alone), g = gathered(split);
  const ThermalState two      = replayed(split, rs, 2);
  const auto [q2, imbalance2] = floor_heat_and_imbalance(split);
  EXPECT_LE(imbalance1, 1e-12);
  EXPECT_LE(imbalance2, 1e-12);
  EXPECT_LE(imbalance1_alone, 1e-12);
  expect_linear(first, one, two);
  ASSERT_EQ(a.n_local, g.n_local);
  double dt_max = 0, largest = 0;
  for (std::uint32_t k = 0; k < a.n_local; ++k) {
    const auto ia = index_of(a, a.id[k]), ig = index_of(g, a.id[k]);
    dt_max = std::max(dt_max, std::abs(a.temperature[ia] - g.temperature[ig]));
  }
  for (std::size_t i = 0; i < first.temperature.size(); ++i)
    largest = std::max(largest, one.temperature[i] - first.temperature[i]);
  EXPECT_LT(dt_max, 1e-9 * 600) << "the replays on one rank and on " << n_ranks() << " differ";
  EXPECT_GT(split.decomposed() ? split.halo()->max(largest) : largest, 1e-6)
      << "the warmer floor must have reached some particles";
  EXPECT_GT(q2 - q1, 0.0);
  EXPECT_NEAR(q1, q1_alone, 1e-9 * std::abs(q1_alone));
}

TEST(Decomposition, ThermalReplayOfClumpsKeepsOneTemperaturePerBody) {
  // The lollipop bed (bodies straddling ranks and the periodic face) on a floor whose
  // temperature comes from a callback: a replay with the recorded floor repeats the first pass
  // bit for bit; one 1 K warmer and one 2 K warmer are linear in the offset, keep every body's
  // sub-spheres at one temperature and the ledger of all ranks closed. (A replay that treated a
  // body's sub-spheres as free spheres would split their temperatures at once.)
  const auto floor = [](const Vec3& x, double t) { return floor_at(x, t, 0); };
  for (const bool split : {false, true}) {
    Solver s = lollipop_bed(split, false, false, floor);
    s.run_steps(1500);
    ThermalRecord record;
    s.record_thermal(&record);
    s.run_steps(1500);
    s.record_thermal(nullptr);
    const ThermalState first = thermal_state(s);
    expect_identical(replayed(s, record, 0), first);
    const ThermalState one = replayed(s, record, 1);
    EXPECT_LE(floor_heat_and_imbalance(s).second, 1e-12);
    const auto&                     p = s.particles();
    std::map<std::uint32_t, double> body_t;
    for (std::size_t i = 0; i < p.n_local; ++i) {
      ASSERT_TRUE(p.is_member(i));
      const auto [it, fresh] = body_t.emplace(p.body[i], p.temperature[i]);
      EXPECT_EQ(p.temperature[i], it->second) << "a body's sub-spheres differ, particle " << i;
    }
    const ThermalState two = replayed(s, record, 2);
    EXPECT_LE(floor_heat_and_imbalance(s).second, 1e-12);
    expect_linear(first, one, two);
  }
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) // one report
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
        ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  const int result = RUN_ALL_TESTS();
  MPI_Finalize();
  return result;
}
