// Dense-bed benchmark: Pulvis against LIGGGHTS 3.8 on the same scene, the same machine, one core
// each.
//
// Scene: a settled bed of bidisperse spheres (50/50 by number) on a floor, periodic in x and y,
// Hertz with restitution damping, tangential history with Coulomb friction, no rolling
// resistance, gravity. The packing is made once by Pulvis itself (a jittered loose lattice that
// settles under boosted gravity, then relaxes under 1 g with repeated velocity quenches) and
// cached in a file. Each measured run starts from that packing with a small random velocity
// (seeded, identical for both codes), and the same state is written as a LIGGGHTS data file; the
// benchmark writes the equivalent LIGGGHTS deck, runs `liggghts`, parses its log and compares.
//
// Usage: bench_dense_bed [--regime dense|dilute|blade] [--n N] [--steps S] [--repeats R] [--v0 V]
//                        [--seed K] [--packing FILE] [--workdir DIR] [--liggghts EXE|none]
//                        [--youngs E] [--skin-frac F] [--rayleigh-fraction F] [--settle-only]
//                        [--heat] [--cohesion] [--cohesion-only hertz|jkr|vdw|weak]
// Regimes (the same spheres, material, step and skin in each):
//   dense  - the settled bed with a small kick (a bed at rest: many lasting contacts);
//   dilute - the same spheres on a loose lattice (solid fraction about 0.10) with a strong kick
//            (components uniform in [-0.2, 0.2] m/s unless --v0 is given): few contacts,
//            particles flying and colliding, frequent list builds, as while powder is thrown;
//   blade  - the settled bed with an STL blade (1008 triangles, 0.2 mm thick, spanning 96 % of
//            the width) moving at 0.5 m/s along x through the top 0.25 mm of the bed, as LIGGGHTS
//            users model a blade (fix mesh/surface + move/mesh); the blade's STL is written to the
//            work folder and read by both codes.
// The last line printed is `ratio: X` (Pulvis particle-steps/s over LIGGGHTS's).
// --heat also times Pulvis with heat transfer on (conduction only: particles at 300 K, the floor
// held at 350 K, specific heat 840 J/(kg K), k = 1 W/(m K)), alternating with the runs without
// heat, and prints `heat cost: +X %` (the extra time per step with heat, best run against best).
// --cohesion also times the same bed with viscoelastic damping without cohesion, with JKR, with
// JKR + van der Waals, and with a JKR so weak that the contacts stay those of the first, and
// prints the cost of each against the first. --cohesion-only times one of the four (to profile
// a law alone).
#include "dem/contact/pair_params.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/engine/solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

struct Options {
  std::string regime  = "dense"; ///< dense, dilute or blade (see the top of the file)
  long        n       = 20000;   ///< particles
  long        steps   = 4000;    ///< measured steps
  int         repeats = 2;       ///< measured runs per code (best is reported)
  double      v0      = -1; ///< velocity kick, components uniform in [-v0, v0] [m/s] (-1: regime's)
  unsigned    seed    = 1;
  std::string packing; ///< packing cache file (default: in workdir)
  std::string workdir           = ".";
  std::string liggghts          = "liggghts";
  double      youngs            = 1e7;  ///< [Pa]
  double      skin_frac         = 0.25; ///< skin as a fraction of the small radius
  double      rayleigh_fraction = 0.15;
  bool        settle_only       = false;
  bool        heat              = false; ///< also time Pulvis with heat on
  bool        cohesion          = false; ///< also time Pulvis with JKR (and van der Waals)
  int         cohesion_only     = -1;    ///< only this one of the four cohesion runs (-1: all)
};

// The scene's fixed physics.
constexpr double kRSmall      = 30e-6; // [m]
constexpr double kRLarge      = 45e-6; // [m]
constexpr double kDensity     = 2500;  // [kg/m^3]
constexpr double kPoisson     = 0.3;
constexpr double kRestitution = 0.5;
constexpr double kFriction    = 0.5;
constexpr double kG           = 9.81; // [m/s^2]
constexpr double kAspect      = 3;    // box side / settled bed height (about)
// --cohesion: surface energy (Bond number about 30 for r = 30 um), van der Waals cut-off and
// the viscoelastic damping constant of the three cohesion runs.
constexpr double kCohesionGamma     = 6e-4; // [J/m^2]
constexpr double kCohesionGammaWeak = 6e-7; // [J/m^2], Bond number 0.03
constexpr double kCohesionCutoff    = 1e-7; // [m]
constexpr double kCohesionA         = 1e-6; // [s]
constexpr double kSettlePhi         = 0.6;  // assumed packing fraction, for the box size only
// Regimes: the kick of each (unless --v0), the dilute lattice's spacing in large diameters, and
// the blade (speed, thickness, how deep it dips into the bed and how far it stands above).
constexpr double kDenseKick      = 0.005;   // [m/s]
constexpr double kDiluteKick     = 0.2;     // [m/s]
constexpr double kDiluteSpacing  = 1.5;     // lattice spacing / (2 r_large)
constexpr double kBladeSpeed     = 0.5;     // [m/s]
constexpr double kBladeThickness = 0.2e-3;  // [m]
constexpr double kBladeDip       = 0.25e-3; // [m]
constexpr double kBladeAbove     = 0.35e-3; // [m]

struct Grain {
  std::uint32_t id = 0;
  double        r  = 0;
  Vec3          x, v, w;
};

struct Bed {
  double             side = 0; ///< periodic length in x and y [m]
  double             ztop = 0; ///< top of the box [m]
  std::vector<Grain> grains;
};

Material material(double youngs, double restitution) {
  Material m;
  m.name                = "glass-like";
  m.density             = kDensity;
  m.youngs_modulus      = youngs;
  m.poisson_ratio       = kPoisson;
  m.friction            = kFriction;
  m.rolling_friction    = 0;
  m.damping.restitution = restitution;
  return m;
}

double time_step(const Options& o) {
  return o.rayleigh_fraction * rayleigh_time(kRSmall, kDensity, o.youngs, kPoisson);
}
double skin(const Options& o) {
  return o.skin_frac * kRSmall;
}

SolverSettings settings(const Options& o, const Bed& bed, double g, double restitution) {
  SolverSettings s;
  s.domain.lower               = {0, 0, -4 * kRLarge};
  s.domain.upper               = {bed.side, bed.side, bed.ztop};
  s.domain.periodic            = {true, true, false};
  s.gravity                    = {0, 0, -g};
  s.dt                         = time_step(o);
  s.skin                       = skin(o);
  s.contact                    = choose<Hertz, RestitutionDamping>();
  s.contact.get<RollingRole>() = RollingChoice::of<NoRolling>();
  s.materials                  = {material(o.youngs, restitution)};
  return s;
}

/// The blade of the blade regime: an axis-aligned solid box at its start (world frame).
struct Blade {
  Vec3        lower, upper;
  std::string stl; ///< its triangulation, read by both codes
};

/// Writes the blade box as an ASCII STL of 1008 triangles with outward normals: each face a grid
/// of 30 cells along y, 6 along z and 2 along x, so that neighbouring faces share their edges
/// (a closed surface, merged by the readers).
void write_blade_stl(const Blade& b) {
  std::ofstream f(b.stl);
  f << "solid blade\n";
  char       buf[512];
  const Vec3 d    = b.upper - b.lower;
  auto       grid = [&](Vec3 origin, Vec3 eu, Vec3 ev, int nu, int nv) { // outward: eu x ev
    const Vec3 n = cross(eu, ev) / norm(cross(eu, ev));
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
              const Vec3 p00 = origin + eu * (double(i) / nu) + ev * (double(j) / nv);
              const Vec3 p10 = p00 + eu / nu, p01 = p00 + ev / nv, p11 = p10 + ev / nv;
              for (const auto& t :
             {std::array<Vec3, 3>{p00, p10, p11}, std::array<Vec3, 3>{p00, p11, p01}}) {
                std::snprintf(buf, sizeof buf, "facet normal %.17g %.17g %.17g\n outer loop\n", n.x, n.y,
                              n.z);
                f << buf;
                for (const auto& v : t) {
                  std::snprintf(buf, sizeof buf, "  vertex %.17g %.17g %.17g\n", v.x, v.y, v.z);
                  f << buf;
          }
                f << " endloop\nendfacet\n";
        }
      }
  };
  const Vec3 ex{d.x, 0, 0}, ey{0, d.y, 0}, ez{0, 0, d.z};
  const Vec3 l = b.lower;
  grid(l, ez, ey, 6, 30);      // x-
  grid(l + ex, ey, ez, 30, 6); // x+
  grid(l, ex, ez, 2, 6);       // y-
  grid(l + ey, ez, ex, 6, 2);  // y+
  grid(l, ey, ex, 30, 2);      // z-
  grid(l + ez, ex, ey, 2, 30); // z+
  f << "endsolid blade\n";
  if (!f)
    throw std::runtime_error("cannot write " + b.stl);
}

/// The floor, and in the blade regime the blade (moving from the first step).
std::vector<Wall> walls_of(const Blade* blade, double temperature = 0) {
  PlaneGeometry g;
  g.point  = {0, 0, 0};
  g.normal = {0, 0, 1};
  std::vector<Wall> w;
  w.emplace_back("floor", g, std::uint16_t(0));
  if (temperature > 0) {
    w.back().thermal.mode        = WallThermal::Mode::fixed;
    w.back().thermal.temperature = temperature;
  }
  if (blade)
    w.emplace_back("blade", MeshGeometry::from_stl(blade->stl), std::uint16_t(0),
                   WallMotion({LinearMotion{{kBladeSpeed, 0, 0}}}));
  return w;
}

// Heat for --heat: conduction only (no gas, no radiation, no softening).
constexpr double kHeatCapacity   = 840;                          // [J/(kg K)]
constexpr double kConductivity   = 1;                            // [W/(m K)]
constexpr double kBedTemperature = 300, kFloorTemperature = 350; // [K]

SolverSettings with_heat(SolverSettings s) {
  s.heat.enabled = true;
  for (auto& m : s.materials) {
    m.heat_capacity        = kHeatCapacity;
    m.thermal_conductivity = kConductivity;
  }
  s.heat.emissivity_by_material.assign(s.materials.size(), 0.0);
  return s;
}

ParticleStore store_of(const Bed& bed, bool heat = false) {
  ParticleStore p;
  for (const auto& q : bed.grains) {
    p.add(q.x, q.v, q.r, kDensity, 0, q.id);
    p.omega.back() = q.w;
  }
  if (heat)
    p.enable_heat(std::vector<double>(p.n_local, kBedTemperature), {kHeatCapacity});
  return p;
}

Bed bed_of(const Solver& s, const Bed& like) {
  Bed b;
  b.side        = like.side;
  b.ztop        = like.ztop;
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.n_local; ++i)
    b.grains.push_back({p.id[i], p.radius[i], p.x[i], p.v[i], p.omega[i]});
  return b;
}

double v_rms(const Solver& s) {
  const auto& p = s.particles();
  double      m = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    m += p.mass(i);
  return std::sqrt(2 * s.energies().translational / m);
}

std::string cache_key(const Options& o) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "n=%ld seed=%u E=%.6g rs=%.6g rl=%.6g rho=%.6g dt_frac=%.6g skin=%.6g v2", o.n,
                o.seed, o.youngs, kRSmall, kRLarge, kDensity, o.rayleigh_fraction, o.skin_frac);
  return buf;
}

/// The spheres on a jittered cubic lattice of spacing at least `spacing` x 2 r_large filling the
/// periodic side of a settled bed (radii 50/50, shuffled, seeded).
Bed lattice(const Options& o, double spacing, std::mt19937_64& rng) {
  const double v_mean =
      4.0 / 3.0 * std::numbers::pi * 0.5 * (std::pow(kRSmall, 3) + std::pow(kRLarge, 3));
  const double volume = double(o.n) * v_mean / kSettlePhi; // settled bed, about
  Bed          bed;
  bed.side            = std::cbrt(volume * kAspect);
  const int    nx     = std::max(1, int(bed.side / (2 * kRLarge * spacing)));
  const double a      = bed.side / nx;
  const double jitter = 0.45 * (a - 2 * kRLarge);
  const long   layers = (o.n + long(nx) * nx - 1) / (long(nx) * nx);
  bed.ztop            = 2 * kRLarge + layers * a + 40 * kRLarge;

  std::vector<double> radii(std::size_t(o.n), kRLarge);
  std::fill(radii.begin(), radii.begin() + o.n / 2, kRSmall);
  std::shuffle(radii.begin(), radii.end(), rng);
  std::uniform_real_distribution<double> u(-1, 1);
  for (long k = 0; k < o.n; ++k) {
    const long ix = k % nx, iy = (k / nx) % nx, iz = k / (long(nx) * nx);
    Grain      g;
    g.id = std::uint32_t(k);
    g.r  = radii[std::size_t(k)];
    g.x  = {(ix + 0.5) * a + jitter * u(rng), (iy + 0.5) * a + jitter * u(rng),
            1.2 * kRLarge + iz * a + jitter * u(rng)};
    bed.grains.push_back(g);
  }
  std::fprintf(stderr, "lattice: %ld spheres, %d x %d x %ld, spacing %.3g m, box side %.4g m\n",
               o.n, nx, nx, layers, a, bed.side);
  return bed;
}

/// Jittered loose lattice, settled by Pulvis: boosted gravity first, then 1 g with quenches.
Bed settle(const Options& o) {
  const auto      t0 = std::chrono::steady_clock::now();
  std::mt19937_64 rng(o.seed);
  Bed             bed = lattice(o, 1.04, rng);

  // Phase 1: boosted gravity, stronger damping.
  constexpr double kBoost = 25, kSettleRestitution = 0.3;
  {
    Solver s(settings(o, bed, kBoost * kG, kSettleRestitution), store_of(bed), walls_of(nullptr));
    for (int chunk = 0; chunk < 60; ++chunk) {
      s.run_steps(1000);
      const double v = v_rms(s);
      std::fprintf(stderr, "settle: %5ld steps at %g g, v_rms %.3e m/s\n", s.steps(), kBoost, v);
      if (s.steps() >= 6000 && v < 2e-3)
        break;
    }
    bed = bed_of(s, bed);
  }
  // Phase 2: 1 g, quench velocities at the start of every chunk.
  for (int chunk = 0; chunk < 30; ++chunk) {
    for (auto& g : bed.grains)
      g.v = g.w = Vec3{};
    Solver s(settings(o, bed, kG, kSettleRestitution), store_of(bed), walls_of(nullptr));
    s.run_steps(1000);
    const double v = v_rms(s);
    std::fprintf(stderr, "settle: chunk %d at 1 g, v_rms %.3e m/s\n", chunk, v);
    bed = bed_of(s, bed);
    if (chunk >= 2 && v < 2e-4)
      break;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "settle: done in %.1f s\n", secs);
  return bed;
}

void write_packing(const std::string& path, const Options& o, const Bed& bed) {
  std::ofstream f(path);
  f << "# pulvis dense_bed packing: " << cache_key(o) << "\n";
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %zu\n", bed.side, bed.ztop, bed.grains.size());
  f << buf;
  for (const auto& g : bed.grains) {
    std::snprintf(buf, sizeof buf,
                  "%u %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", g.id, g.r,
                  g.x.x, g.x.y, g.x.z, g.v.x, g.v.y, g.v.z, g.w.x, g.w.y, g.w.z);
    f << buf;
  }
  if (!f)
    throw std::runtime_error("cannot write " + path);
}

bool read_packing(const std::string& path, const Options& o, Bed& bed) {
  std::ifstream f(path);
  if (!f)
    return false;
  std::string header;
  std::getline(f, header);
  if (header != "# pulvis dense_bed packing: " + cache_key(o))
    return false;
  std::size_t n = 0;
  f >> bed.side >> bed.ztop >> n;
  bed.grains.resize(n);
  for (auto& g : bed.grains)
    f >> g.id >> g.r >> g.x.x >> g.x.y >> g.x.z >> g.v.x >> g.v.y >> g.v.z >> g.w.x >> g.w.y >>
        g.w.z;
  return bool(f) && n == std::size_t(o.n);
}

// ---------------------------------------------------------------------------------------------
// Figures of a state, computed the same way from either code's output.

struct Figures {
  long   atoms        = 0;
  double ke_trans     = 0; ///< [J]
  double ke_rot       = 0; ///< [J]
  double mean_z       = 0; ///< [m]
  double coordination = 0; ///< particle-particle contacts per particle, each counted twice
};

Figures figures(const Solver& s) {
  const auto& p = s.particles();
  Figures     f;
  f.atoms      = long(p.n_local);
  const auto e = s.energies();
  f.ke_trans   = e.translational;
  f.ke_rot     = e.rotational;
  for (std::size_t i = 0; i < p.n_local; ++i)
    f.mean_z += p.x[i].z;
  f.mean_z /= double(p.n_local);
  const auto& nl    = s.neighbors();
  long        pairs = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    for (std::uint32_t k = nl.begin(i); k < nl.end(i); ++k) {
      const auto   j    = nl.partner(k);
      const double rsum = p.radius[i] + p.radius[j];
      if (norm2(p.x[i] - p.x[j]) < rsum * rsum)
        ++pairs;
    }
  f.coordination = 2.0 * double(pairs) / double(p.n_local);
  return f;
}

// ---------------------------------------------------------------------------------------------
// LIGGGHTS.

/// Coefficient of restitution to give LIGGGHTS so that its Hertz damping coefficient,
/// gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*), beta = -ln e / sqrt(ln^2 e + pi^2), S_n = 2 E* a,
/// equals Pulvis's eta sqrt(m* k), k = 2 E* a: then the two force laws are the same function.
double liggghts_restitution(double eta) {
  const double beta = eta / (2 * std::sqrt(5.0 / 6.0));
  return std::exp(-std::numbers::pi * beta / std::sqrt(1 - beta * beta));
}

void write_liggghts(const std::string& dir, const Options& o, const Bed& bed, double e_liggghts,
                    const Blade* blade) {
  {
    std::ofstream f(dir + "/" + o.regime + ".data");
    char          buf[512];
    f << "LIGGGHTS data file written by bench_dense_bed\n\n";
    f << bed.grains.size() << " atoms\n1 atom types\n\n";
    std::snprintf(buf, sizeof buf, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n",
                  bed.side, bed.side, -4 * kRLarge, bed.ztop);
    f << buf << "Atoms\n\n";
    for (const auto& g : bed.grains) {
      std::snprintf(buf, sizeof buf, "%u 1 %.17g %.17g %.17g %.17g %.17g\n", g.id + 1, 2 * g.r,
                    kDensity, g.x.x, g.x.y, g.x.z);
      f << buf;
    }
    f << "\nVelocities\n\n";
    for (const auto& g : bed.grains) {
      std::snprintf(buf, sizeof buf, "%u %.17g %.17g %.17g %.17g %.17g %.17g\n", g.id + 1, g.v.x,
                    g.v.y, g.v.z, g.w.x, g.w.y, g.w.z);
      f << buf;
    }
    if (!f)
      throw std::runtime_error("cannot write the LIGGGHTS data file");
  }
  std::string blade_lines;
  if (blade) {
    char b[1024];
    std::snprintf(b, sizeof b,
                  "fix blade all mesh/surface file %s type 1\n"
                  "fix blade_wall all wall/gran model hertz tangential history mesh n_meshes 1 "
                  "meshes blade limitForce on\n"
                  "fix blade_move all move/mesh mesh blade linear %.17g 0 0\n",
                  std::filesystem::path(blade->stl).filename().c_str(), kBladeSpeed);
    blade_lines = b;
  }
  std::ofstream f(dir + "/" + o.regime + ".in");
  char          buf[4096];
  std::snprintf(
      buf, sizeof buf,
      R"(# Dense-bed benchmark, written by bench_dense_bed: the LIGGGHTS twin of the Pulvis run.
units           si
atom_style      granular
atom_modify     map array
boundary        p p f
newton          off
communicate     single vel yes
processors      1 1 1
read_data       %s.data

neighbor        %.17g bin
neigh_modify    delay 0 every 1 check yes

fix m1 all property/global youngsModulus peratomtype %.17g
fix m2 all property/global poissonsRatio peratomtype %.17g
fix m3 all property/global coefficientRestitution peratomtypepair 1 %.17g
fix m4 all property/global coefficientFriction peratomtypepair 1 %.17g

pair_style      gran model hertz tangential history limitForce on
pair_coeff      * *
timestep        %.17g

fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0 limitForce on
%sfix grav all gravity %.17g vector 0.0 0.0 -1.0
fix integr all nve/sphere

compute tke all ke
compute rke all erotate/sphere
compute zm all reduce ave z
compute cn all contact/atom
compute cns all reduce sum c_cn
thermo_style    custom step atoms c_tke c_rke c_zm c_cns
thermo_modify   lost error norm no format float %%.10g
thermo          %ld
run             %ld
)",
      o.regime.c_str(), skin(o), o.youngs, kPoisson, e_liggghts, kFriction, time_step(o),
      blade_lines.c_str(), kG, o.steps, o.steps);
  f << buf;
}

struct LiggghtsRun {
  double      loop_time = -1;
  long        steps = 0, atoms = 0;
  double      memory_mb = -1;
  long        builds = -1, dangerous = -1;
  double      neighs_per_atom = -1;
  Figures     end;
  std::string problems;
};

LiggghtsRun run_liggghts(const Options& o, const std::string& dir, int k) {
  const std::string log = dir + "/log." + o.regime + "." + std::to_string(k);
  const std::string cmd = "cd '" + dir + "' && '" + o.liggghts + "' -in " + o.regime +
                          ".in -echo none -screen /dev/null -nocite -log '" + log +
                          "' > /dev/null 2>&1";
  const int   rc = std::system(cmd.c_str());
  LiggghtsRun r;
  if (rc != 0)
    r.problems += "liggghts exited with status " + std::to_string(rc) + "; ";
  std::ifstream f(log);
  if (!f) {
    r.problems += "no log " + log + "; ";
    return r;
  }
  std::string         line;
  bool                thermo = false;
  std::vector<double> last;
  const std::regex    loop(
         R"(Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms)");
  const std::regex mem(R"(Memory usage per processor = ([0-9.eE+-]+) Mbytes)");
  const std::regex builds(R"(Neighbor list builds = (\d+))");
  const std::regex danger(R"(Dangerous builds = (\d+))");
  const std::regex neighs(R"(Ave neighs/atom = ([0-9.eE+-]+))");
  std::smatch      m;
  while (std::getline(f, line)) {
    if (line.find("ERROR") != std::string::npos || line.find("WARNING") != std::string::npos)
      r.problems += line + "; ";
    if (std::regex_search(line, m, loop)) {
      r.loop_time = std::stod(m[1]);
      r.steps     = std::stol(m[3]);
      r.atoms     = std::stol(m[4]);
      thermo      = false;
    } else if (std::regex_search(line, m, mem)) {
      r.memory_mb = std::stod(m[1]);
    } else if (std::regex_search(line, m, builds)) {
      r.builds = std::stol(m[1]);
    } else if (std::regex_search(line, m, neighs)) {
      r.neighs_per_atom = std::stod(m[1]);
    } else if (std::regex_search(line, m, danger)) {
      r.dangerous = std::stol(m[1]);
    } else if (line.find("Step") != std::string::npos && line.find("Atoms") != std::string::npos) {
      thermo = true;
    } else if (thermo) {
      std::istringstream  is(line);
      std::vector<double> vals;
      double              v;
      while (is >> v)
        vals.push_back(v);
      if (vals.size() == 6)
        last = vals;
    }
  }
  if (last.size() == 6) {
    r.end.atoms        = long(last[1]);
    r.end.ke_trans     = last[2];
    r.end.ke_rot       = last[3];
    r.end.mean_z       = last[4];
    r.end.coordination = last[5] / double(std::max(1L, r.end.atoms));
  } else {
    r.problems += "no thermo output; ";
  }
  if (r.loop_time < 0)
    r.problems += "no loop time; ";
  if (r.dangerous > 0)
    r.problems += std::to_string(r.dangerous) + " dangerous builds; ";
  return r;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a    = argv[k];
    auto              next = [&]() -> std::string {
      if (k + 1 >= argc)
        throw std::runtime_error("missing value after " + a);
      return argv[++k];
    };
    if (a == "--regime")
      o.regime = next();
    else if (a == "--n")
      o.n = std::stol(next());
    else if (a == "--steps")
      o.steps = std::stol(next());
    else if (a == "--repeats")
      o.repeats = std::stoi(next());
    else if (a == "--v0")
      o.v0 = std::stod(next());
    else if (a == "--seed")
      o.seed = unsigned(std::stoul(next()));
    else if (a == "--packing")
      o.packing = next();
    else if (a == "--workdir")
      o.workdir = next();
    else if (a == "--liggghts")
      o.liggghts = next();
    else if (a == "--youngs")
      o.youngs = std::stod(next());
    else if (a == "--skin-frac")
      o.skin_frac = std::stod(next());
    else if (a == "--rayleigh-fraction")
      o.rayleigh_fraction = std::stod(next());
    else if (a == "--settle-only")
      o.settle_only = true;
    else if (a == "--heat")
      o.heat = true;
    else if (a == "--cohesion")
      o.cohesion = true;
    else if (a == "--cohesion-only") {
      const std::string law     = next();
      const char*       names[] = {"hertz", "jkr", "vdw", "weak"};
      for (int c = 0; c < 4; ++c)
        if (law == names[c])
          o.cohesion_only = c;
      if (o.cohesion_only < 0)
        throw std::runtime_error("--cohesion-only: hertz, jkr, vdw or weak, not " + law);
      o.cohesion = true;
    } else if (a == "--help" || a == "-h") {
      std::puts("bench_dense_bed [--regime dense|dilute|blade] [--n N] [--steps S] [--repeats R] "
                "[--v0 V] [--seed K] "
                "[--packing FILE] [--workdir DIR] [--liggghts EXE|none] [--youngs E] "
                "[--skin-frac F] [--rayleigh-fraction F] [--settle-only] [--heat] [--cohesion] "
                "[--cohesion-only hertz|jkr|vdw|weak]");
      std::exit(0);
    } else
      throw std::runtime_error("unknown option " + a);
  }
  if (o.n < 100 || o.steps < 1 || o.repeats < 1)
    throw std::runtime_error("bad sizes");
  if (o.regime != "dense" && o.regime != "dilute" && o.regime != "blade")
    throw std::runtime_error("--regime must be dense, dilute or blade, got " + o.regime);
  if (o.v0 < 0)
    o.v0 = o.regime == "dilute" ? kDiluteKick : kDenseKick;
  if (o.packing.empty())
    o.packing = o.workdir + "/dense_bed_packing_n" + std::to_string(o.n) + "_s" +
                std::to_string(o.seed) + ".txt";
  return o;
}

} // namespace

int main(int argc, char** argv) try {
  Options o = parse(argc, argv);
  std::filesystem::create_directories(o.workdir);

  Bed bed;
  if (o.regime == "dilute" && !o.settle_only) {
    std::mt19937_64 rng(o.seed);
    bed = lattice(o, kDiluteSpacing, rng);
    std::printf("packing: loose lattice, spacing %g large diameters (not settled)\n",
                kDiluteSpacing);
  } else if (read_packing(o.packing, o, bed)) {
    std::printf("packing: %s (cached)\n", o.packing.c_str());
  } else {
    bed = settle(o);
    write_packing(o.packing, o, bed);
    std::printf("packing: %s (settled now)\n", o.packing.c_str());
  }
  if (o.settle_only)
    return 0;

  // The measured run's start: the packing plus a seeded random kick, the same for both codes.
  {
    std::mt19937_64                        rng(o.seed + 1000);
    std::uniform_real_distribution<double> u(-o.v0, o.v0);
    for (auto& g : bed.grains)
      g.v = {u(rng), u(rng), u(rng)};
  }
  double z_bed = 0;
  for (const auto& g : bed.grains)
    z_bed = std::max(z_bed, g.x.z + g.r);
  const std::string dir = std::filesystem::absolute(o.workdir).string();
  Blade             blade_box;
  const Blade*      blade = nullptr;
  if (o.regime == "blade") {
    blade_box.lower = {0.1 * bed.side, 0.02 * bed.side, z_bed - kBladeDip};
    blade_box.upper = {0.1 * bed.side + kBladeThickness, 0.98 * bed.side, z_bed + kBladeAbove};
    blade_box.stl   = dir + "/blade.stl";
    write_blade_stl(blade_box);
    blade = &blade_box;
    // The spheres the blade's start position overlaps are left out (of both codes' beds).
    const std::size_t n_before = bed.grains.size();
    std::erase_if(bed.grains, [&](const Grain& g) {
      return g.x.x > blade_box.lower.x - g.r && g.x.x < blade_box.upper.x + g.r &&
             g.x.y > blade_box.lower.y - g.r && g.x.y < blade_box.upper.y + g.r &&
             g.x.z > blade_box.lower.z - g.r;
    });
    for (std::size_t k = 0; k < bed.grains.size(); ++k)
      bed.grains[k].id = std::uint32_t(k);
    o.n = long(bed.grains.size());
    std::printf("blade: %zu spheres at its start position left out\n",
                n_before - bed.grains.size());
  }
  // Every Pulvis run of the benchmark: its walls, the blade moving from the first step.
  auto solver = [&](const SolverSettings& s, ParticleStore p, double floor_temperature = 0) {
    auto made = std::make_unique<Solver>(s, std::move(p), walls_of(blade, floor_temperature));
    if (blade)
      made->start_motion();
    return made;
  };
  const SolverSettings ss  = settings(o, bed, kG, kRestitution);
  const PairParams     pp  = PairTable(ss.materials, ss.contact)(0, 0);
  const double         e_l = liggghts_restitution(pp.eta);

  std::printf("scene: %zu spheres, r = %g / %g um (50/50 by number), box %.4g x %.4g mm periodic "
              "x y, floor z = 0, bed top %.4g mm\n",
              bed.grains.size(), kRSmall * 1e6, kRLarge * 1e6, bed.side * 1e3, bed.side * 1e3,
              z_bed * 1e3);
  std::printf("regime: %s%s\n", o.regime.c_str(),
              o.regime == "dense"    ? " (settled bed, small kick)"
              : o.regime == "dilute" ? " (loose lattice, strong kick: particles flying)"
                                     : " (settled bed, STL blade through its top)");
  if (blade)
    std::printf("blade: %s, x %.4g..%.4g mm, y %.4g..%.4g mm, z %.4g..%.4g mm, moving at %g m/s "
                "along x\n",
                blade->stl.c_str(), blade->lower.x * 1e3, blade->upper.x * 1e3,
                blade->lower.y * 1e3, blade->upper.y * 1e3, blade->lower.z * 1e3,
                blade->upper.z * 1e3, kBladeSpeed);
  std::printf("physics: Hertz + restitution damping (eta = %.6g; LIGGGHTS e = %.6g gives the "
              "same eta), tangential history, Coulomb mu = %g, no rolling resistance, g = %g\n",
              pp.eta, e_l, kFriction, kG);
  std::printf("material: E = %g Pa, nu = %g, rho = %g kg/m^3, e = %g\n", o.youngs, kPoisson,
              kDensity, kRestitution);
  std::printf("run: dt = %.6g s (%.3g Rayleigh of r = %g um), %ld steps, skin %.4g um, kick "
              "|v_i| <= %g m/s per component, best of %d\n",
              ss.dt, o.rayleigh_fraction, kRSmall * 1e6, o.steps, ss.skin * 1e6, o.v0, o.repeats);

  // Runs alternate, Pulvis then LIGGGHTS, so that a change of machine load hits both alike.
  const bool with_liggghts = o.liggghts != "none";
  if (with_liggghts)
    write_liggghts(dir, o, bed, e_l, blade);
  double               best_pulvis = 1e300, best_lig = 1e300, best_heat = 1e300;
  double               best_cohesion[4] = {1e300, 1e300, 1e300, 1e300};
  const SolverSettings ss_heat          = with_heat(ss);
  long                 heat_links       = 0;
  Figures              pf;
  double               pulvis_bytes = 0, pulvis_contacts = 0;
  long                 pulvis_builds = 0;
  double               pulvis_pairs  = 0;
  std::string          pulvis_mem_split;
  LiggghtsRun          lr;
  bool                 ok = true;
  for (int k = 0; k < o.repeats; ++k) {
    {
      auto       sp      = solver(ss, store_of(bed));
      Solver&    s       = *sp;
      const auto builds0 = s.neighbors().n_builds();
      const auto t0      = std::chrono::steady_clock::now();
      s.run_steps(o.steps);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best_pulvis = std::min(best_pulvis, secs);
      std::printf("pulvis run %d: %.3f s, %.4g particle-steps/s\n", k + 1, secs,
                  double(o.n) * double(o.steps) / secs);
      std::fflush(stdout);
      pf              = figures(s);
      pulvis_bytes    = double(s.bytes()) / double(s.particles().n_local);
      pulvis_contacts = double(s.n_contacts()) / double(s.particles().n_local);
      pulvis_builds   = long(s.neighbors().n_builds() - builds0);
      pulvis_pairs    = double(s.neighbors().n_pairs()) / double(s.particles().n_local);
      {
        const double n_l  = double(s.particles().n_local);
        const double part = double(s.particles().bytes() * s.particles().x.capacity()) / n_l;
        const double nl   = double(s.neighbors().bytes()) / n_l;
        const double hist = double(s.neighbors().n_pairs() * sizeof(PairHistory)) / n_l;
        char         b[256];
        std::snprintf(b, sizeof b,
                      "particle arrays (ghosts, capacity) %.0f, neighbour list %.0f (of which "
                      "pair histories in use %.0f), walls %.0f",
                      part, nl, hist, double(s.bytes()) / n_l - part - nl);
        pulvis_mem_split = b;
      }
    }
    if (o.heat) {
      auto       sp = solver(ss_heat, store_of(bed, true), kFloorTemperature);
      Solver&    s  = *sp;
      const auto t0 = std::chrono::steady_clock::now();
      s.run_steps(o.steps);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best_heat  = std::min(best_heat, secs);
      heat_links = long(s.n_contacts()); // every contact conducts here
      std::printf("pulvis+heat run %d: %.3f s, %.4g particle-steps/s (%ld thermal links, "
                  "%d sub-step)\n",
                  k + 1, secs, double(o.n) * double(o.steps) / secs, heat_links,
                  s.heat().substeps());
      std::fflush(stdout);
    }
    if (o.cohesion)
      for (int c = 0; c < 4; ++c) {
        if (o.cohesion_only >= 0 && c != o.cohesion_only)
          continue;
        // The same bed with viscoelastic damping (the damping of the adhesive laws), without
        // cohesion, with JKR, with JKR + van der Waals, and with JKR of a surface energy so
        // small (Bond number 0.03) that the bed keeps the contacts of the first: what cohesion
        // costs, and what the law alone costs on the same contacts.
        SolverSettings sc              = ss;
        auto&          m               = sc.materials[0];
        m.damping.restitution          = -1;
        m.damping.constant_a           = kCohesionA;
        m.properties["surface_energy"] = c == 0   ? 0.0
                                         : c == 3 ? kCohesionGammaWeak
                                                  : kCohesionGamma;
        if (c == 2) {
          m.properties["hamaker_constant"] = 6.5e-20;
          m.properties["vdw_cutoff"]       = kCohesionCutoff;
        }
        sc.contact    = c == 0   ? choose<Hertz, ViscoelasticDamping>()
                        : c == 2 ? choose<Jkr, ViscoelasticDamping, HamakerVanDerWaals>()
                                 : choose<Jkr, ViscoelasticDamping>();
        auto       sp = solver(sc, store_of(bed));
        Solver&    s  = *sp;
        const auto t0 = std::chrono::steady_clock::now();
        s.run_steps(o.steps);
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best_cohesion[c] = std::min(best_cohesion[c], secs);
        std::printf("pulvis %s run %d: %.3f s, %.4g particle-steps/s, %.3f contacts and %.2f "
                    "listed pairs per particle\n",
                    c == 0   ? "hertz+viscoelastic"
                    : c == 1 ? "jkr"
                    : c == 2 ? "jkr+van der waals"
                             : "jkr (weak: Bo 0.03)",
                    k + 1, secs, double(o.n) * double(o.steps) / secs,
                    double(s.n_contacts()) / double(s.particles().n_local),
                    double(s.neighbors().n_pairs()) / double(s.particles().n_local));
        std::fflush(stdout);
      }
    if (!with_liggghts)
      continue;
    lr = run_liggghts(o, dir, k + 1);
    if (!lr.problems.empty()) {
      std::printf("liggghts run %d: PROBLEMS: %s\n", k + 1, lr.problems.c_str());
      ok = false;
    }
    if (lr.loop_time <= 0) {
      std::printf("LIGGGHTS did not run; see %s/log.%s.*\n", dir.c_str(), o.regime.c_str());
      return 1;
    }
    best_lig = std::min(best_lig, lr.loop_time);
    std::printf("liggghts run %d: %.3f s, %.4g particle-steps/s\n", k + 1, lr.loop_time,
                double(lr.atoms) * double(lr.steps) / lr.loop_time);
    std::fflush(stdout);
  }
  const double pulvis_rate = double(o.n) * double(o.steps) / best_pulvis;
  auto         report_heat = [&] {
    if (!o.heat)
      return;
    std::printf("pulvis particle-steps/s with heat: %.4g (without: %.4g)\n",
                        double(o.n) * double(o.steps) / best_heat, pulvis_rate);
    std::printf("heat cost: %+.1f %%\n", 100 * (best_heat / best_pulvis - 1));
  };
  if (o.cohesion && o.cohesion_only < 0) {
    std::printf("cohesion (gamma = %g J/m^2, A = 6.5e-20 J, s_max = %g m; viscoelastic A = %g s)"
                ": jkr cost %+.1f %%, jkr + van der waals cost %+.1f %%, jkr law on the same "
                "contacts (gamma = %g) %+.1f %% (against hertz + viscoelastic, best against "
                "best)\n",
                kCohesionGamma, kCohesionCutoff, kCohesionA,
                100 * (best_cohesion[1] / best_cohesion[0] - 1),
                100 * (best_cohesion[2] / best_cohesion[0] - 1), kCohesionGammaWeak,
                100 * (best_cohesion[3] / best_cohesion[0] - 1));
  }

  if (!with_liggghts) {
    // Full digits, to compare two builds of Pulvis on the same start state.
    std::printf("pulvis end state: mean height %.17g m, translational KE %.17g J, rotational KE "
                "%.17g J\n",
                pf.mean_z, pf.ke_trans, pf.ke_rot);
    std::printf("pulvis particle-steps/s: %.4g\n", pulvis_rate);
    std::printf("pulvis memory per particle: %.0f B\n", pulvis_bytes);
    std::printf("  pulvis memory split [B/particle]: %s\n", pulvis_mem_split.c_str());
    std::printf("pulvis contacts per particle: %.3f (pair contacts once + floor), coordination "
                "%.3f, %ld list builds\n",
                pulvis_contacts, pf.coordination, pulvis_builds);
    report_heat();
    return 0;
  }
  if (lr.steps != o.steps || lr.atoms != o.n || lr.end.atoms != pf.atoms) {
    std::printf("MISMATCH: LIGGGHTS %ld steps with %ld atoms (end %ld), Pulvis %ld steps with "
                "%ld particles\n",
                lr.steps, lr.atoms, lr.end.atoms, o.steps, pf.atoms);
    ok = false;
  }
  const double lig_rate = double(lr.atoms) * double(lr.steps) / best_lig;

  std::printf("\nsanity after %ld steps (Pulvis | LIGGGHTS):\n", o.steps);
  std::printf("  particles          %ld | %ld\n", pf.atoms, lr.end.atoms);
  std::printf("  mean height        %.6g | %.6g um\n", pf.mean_z * 1e6, lr.end.mean_z * 1e6);
  std::printf("  translational KE   %.4g | %.4g J\n", pf.ke_trans, lr.end.ke_trans);
  std::printf("  rotational KE      %.4g | %.4g J\n", pf.ke_rot, lr.end.ke_rot);
  std::printf("  coordination       %.4f | %.4f (particle-particle contacts per particle)\n",
              pf.coordination, lr.end.coordination);
  std::printf("  list builds        %ld | %ld\n", pulvis_builds, lr.builds);
  std::printf(
      "  listed pairs       %.4f | %.4f per particle (LIGGGHTS lists a pair across a periodic "
      "face twice)\n",
      pulvis_pairs, lr.neighs_per_atom);
  std::printf("\n");
  std::printf("pulvis particle-steps/s: %.4g\n", pulvis_rate);
  std::printf("liggghts particle-steps/s: %.4g\n", lig_rate);
  std::printf(
      "pulvis memory per particle: %.0f B (Solver::bytes() / n, contact history included)\n",
      pulvis_bytes);
  std::printf("  pulvis memory split [B/particle]: %s\n", pulvis_mem_split.c_str());
  if (lr.memory_mb > 0)
    std::printf("liggghts memory per particle: %.0f B (\"Memory usage per processor\" / n, at "
                "setup)\n",
                lr.memory_mb * 1024 * 1024 / double(lr.atoms));
  std::printf("contacts per particle: %.3f (Pulvis, pair contacts counted once + floor "
              "contacts); coordination %.3f\n",
              pulvis_contacts, pf.coordination);
  report_heat();
  if (!ok)
    std::printf("WARNING: the LIGGGHTS run had problems (see above)\n");
  std::printf("ratio: %.3f\n", pulvis_rate / lig_rate);
  return ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_dense_bed: %s\n", e.what());
  return 2;
}
