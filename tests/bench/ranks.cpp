// Ranks benchmark: the same bed on P ranks (the domain decomposition, dem/parallel/halo.hpp)
// against one rank, in one run: `mpirun -np P bench_ranks [options]`.
//
// Scene: N spheres (50/50 by number of radii 30 and 45 um, glass-like, Hertz with restitution
// damping and Coulomb friction) on a face-centred cubic lattice whose nearest neighbours are
// 0.999 large diameters apart, so that pairs of large spheres touch from the first step (about
// three contacts per sphere, as in a settled bed), over a floor, periodic in x and y, under
// gravity, with a small random kick. The box is three times wider than high, as the dense-bed
// benchmark's.
//
// Measured: rank 0 runs the scene alone (the other ranks wait), then all ranks run it decomposed;
// both take the same steps after the same warm-up. Printed: particle-steps per second of each,
// the speed-up, the share of the decomposed run's time spent in the halo's messages (waiting
// included) on each rank, the halo copies per owned particle, and the largest rank's share.
// The last line is `speedup: X`.
//
// Usage: mpirun -np P bench_ranks [--n N] [--steps S] [--warmup W] [--heat] [--seed K]
#include "dem/contact/time_step.hpp"
#include "dem/engine/solver.hpp"
#include "dem/parallel/message_transport.hpp"

#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

constexpr double kRSmall = 30e-6, kRLarge = 45e-6; // [m]
constexpr double kDensity = 2500, kYoungs = 1e7, kPoisson = 0.3;

struct Options {
  long     n      = 200000;
  long     steps  = 1000;
  long     warmup = 100;
  bool     heat   = false;
  unsigned seed   = 1;
};

struct Scene {
  SolverSettings    settings;
  ParticleStore     particles;
  std::vector<Wall> walls;
};

Scene make_scene(const Options& o) {
  // FCC: four sites per cubic cell of edge a = sqrt(2) x nearest-neighbour distance.
  const double nn = 0.999 * 2 * kRLarge, a = std::sqrt(2.0) * nn;
  // Cells: nx x nx in the plane, nz high, nx = 3 nz (about).
  const long cells = (o.n + 3) / 4;
  const long nz    = std::max(1L, long(std::cbrt(double(cells) / 9.0)));
  const long nx    = std::max(1L, long(std::ceil(std::sqrt(double(cells) / double(nz)))));
  Scene      s;
  auto&      st                 = s.settings;
  st.domain.lower               = {0, 0, -4 * kRLarge};
  st.domain.upper               = {double(nx) * a, double(nx) * a, double(nz) * a + 40 * kRLarge};
  st.domain.periodic            = {true, true, false};
  st.gravity                    = {0, 0, -9.81};
  st.dt                         = 0.15 * rayleigh_time(kRSmall, kDensity, kYoungs, kPoisson);
  st.skin                       = 0.25 * kRSmall;
  st.contact                    = choose<Hertz, RestitutionDamping>();
  st.contact.get<RollingRole>() = RollingChoice::of<NoRolling>();
  Material m;
  m.name                = "glass-like";
  m.density             = kDensity;
  m.youngs_modulus      = kYoungs;
  m.poisson_ratio       = kPoisson;
  m.friction            = 0.5;
  m.damping.restitution = 0.5;
  if (o.heat) {
    m.heat_capacity        = 840;
    m.thermal_conductivity = 1;
    st.heat.enabled        = true;
    st.heat.emissivity_by_material.assign(1, 0.0);
  }
  st.materials = {m};
  std::mt19937_64                        rng(o.seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3    basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::uint32_t id       = 0;
  for (long iz = 0; iz < nz && long(id) < o.n; ++iz)
    for (long iy = 0; iy < nx && long(id) < o.n; ++iy)
      for (long ix = 0; ix < nx && long(id) < o.n; ++ix)
        for (const auto& b : basis) {
          if (long(id) >= o.n)
            break;
          const Vec3   x{(double(ix) + b.x + 0.25) * a, (double(iy) + b.y + 0.25) * a,
                       kRLarge + (double(iz) + b.z) * a};
          const double r = (rng() & 1u) ? kRLarge : kRSmall;
          s.particles.add(x, {0.005 * u(rng), 0.005 * u(rng), 0.005 * u(rng)}, r, kDensity, 0,
                          id++);
        }
  if (o.heat)
    s.particles.enable_heat(std::vector<double>(s.particles.n_local, 300.0), {840.0});
  PlaneGeometry floor;
  floor.normal = {0, 0, 1};
  s.walls.emplace_back("floor", floor, std::uint16_t(0));
  if (o.heat) {
    s.walls.back().thermal.mode        = WallThermal::Mode::fixed;
    s.walls.back().thermal.temperature = 350;
  }
  return s;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

} // namespace

int main(int argc, char** argv) {
  pulvis::dem::prefer_copied_messages(); // as `pulvis run` does
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a    = argv[k];
    auto              next = [&]() -> const char* {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "bench_ranks: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--n")
      o.n = std::atol(next());
    else if (a == "--steps")
      o.steps = std::atol(next());
    else if (a == "--warmup")
      o.warmup = std::atol(next());
    else if (a == "--seed")
      o.seed = unsigned(std::atol(next()));
    else if (a == "--heat")
      o.heat = true;
    else {
      std::fprintf(stderr, "bench_ranks: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  Scene scene = make_scene(o);
  if (rank == 0)
    std::printf("machine: %d ranks; %ld spheres, %ld steps after %ld, heat %s\n", ranks, o.n,
                o.steps, o.warmup, o.heat ? "on" : "off");

  double alone = 0;
  if (rank == 0) {
    Solver s(scene.settings, scene.particles, scene.walls);
    s.run_steps(o.warmup);
    const double t0 = now();
    s.run_steps(o.steps);
    alone = now() - t0;
    std::printf("1 rank : %.3f s, %.3e particle-steps/s, %zu list builds\n", alone,
                double(o.n) * double(o.steps) / alone, s.neighbors().n_builds());
  }
  MPI_Barrier(MPI_COMM_WORLD);

  SolverSettings st = scene.settings;
  st.decomposition  = MPI_COMM_WORLD;
  Solver s(st, scene.particles, scene.walls);
  s.run_steps(o.warmup);
  const double comm0 = s.decomposed() ? s.halo()->comm_seconds() : 0.0;
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = now();
  s.run_steps(o.steps);
  MPI_Barrier(MPI_COMM_WORLD);
  const double        split   = now() - t0;
  const double        comm    = (s.decomposed() ? s.halo()->comm_seconds() : 0.0) - comm0;
  const double        mine[3] = {comm / split, double(s.particles().n_remote),
                                 double(s.particles().n_local)};
  std::vector<double> all(std::size_t(3 * ranks));
  MPI_Gather(mine, 3, MPI_DOUBLE, all.data(), 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (rank == 0) {
    std::printf("%d ranks: %.3f s, %.3e particle-steps/s, %zu list builds\n", ranks, split,
                double(o.n) * double(o.steps) / split, s.neighbors().n_builds());
    double most = 0;
    for (int r = 0; r < ranks; ++r) {
      const double* a = &all[std::size_t(3 * r)];
      std::printf("  rank %d: %.0f particles, %.3f halo copies per particle, %.1f %% of the "
                  "time in messages and waiting\n",
                  r, a[2], a[1] / std::max(1.0, a[2]), 100 * a[0]);
      most = std::max(most, a[2]);
    }
    std::printf("largest rank: %.3f of the mean\n", most * ranks / double(o.n));
    std::printf("speedup: %.3f\n", alone / split);
  }
  MPI_Finalize();
  return 0;
}
