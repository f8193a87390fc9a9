// Clump-bed benchmark: Pulvis against LIGGGHTS 3.8 multisphere on the same bed of rigid clumps,
// the same machine, one core each (issue 10).
//
// Scene: a settled bed of identical ten-sphere clumps (the template `kTemplate` below: a
// potato-like PA12 grain, aspect about 1.8) on a floor, periodic in x and y, Hertz with restitution
// damping, tangential history with Coulomb friction, no rolling resistance, gravity: the material
// of bench_dense_bed. The bodies are placed by random sequential addition (fill_region_clumps),
// settled by Pulvis (boosted gravity, then 1 g with repeated velocity quenches) and cached as a
// body file (write_body_file / read_body_file, with a key line in front). Each measured run starts
// from that packing with a seeded random velocity kick of every body (no spin), one untimed step,
// then the timed steps.
//
// LIGGGHTS gets the same bodies: `fix particletemplate/multisphere` holds the template in Pulvis's
// principal frame with Pulvis's union mass and principal moments (`mass ... inertia_tensor ...
// use_density`, so LIGGGHTS runs no Monte Carlo on the mass properties and its body frame is the
// same), and every body is inserted by its own `fix insert/pack` into a block region of 2e-12 m
// about its centre, with `orientation constant` (its quaternion) and `vel constant` (its kick),
// `overlapcheck no`; a first `run 1` inserts them all (and takes the untimed step), the insertion
// fixes are then removed and the timed `run` follows. The sub-sphere positions agree with
// Pulvis's to about 1e-12 m, so both codes start from the same state.
//
// Usage: bench_clump_bed [--bodies N] [--steps S] [--repeats R] [--v0 V] [--seed K]
//                        [--packing FILE] [--workdir DIR] [--liggghts EXE|none] [--youngs E]
//                        [--skin-frac F] [--rayleigh-fraction F] [--settle-only] [--heat]
// The last line printed is `ratio: X` (Pulvis sub-sphere-steps/s over LIGGGHTS's, best runs).
// --heat also times Pulvis with heat transfer on (conduction only: bodies at 300 K, the floor held
// at 350 K, specific heat 840 J/(kg K), k = 1 W/(m K)), alternating with the runs without heat,
// and prints `heat cost: +X %`.
#include "dem/clumps/clump_shape.hpp"
#include "dem/contact/pair_params.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/engine/solver.hpp"
#include "dem/io/clump_insertion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

struct Options {
  long        bodies  = 3000;  ///< clumps (ten sub-spheres each)
  long        steps   = 2000;  ///< measured steps
  int         repeats = 3;     ///< measured runs per code (best is reported)
  double      v0      = 0.005; ///< body velocity kick, components uniform in [-v0, v0] [m/s]
  unsigned    seed    = 1;
  std::string packing; ///< packing cache file (default: in workdir)
  std::string workdir           = ".";
  std::string liggghts          = "liggghts";
  double      youngs            = 1e7;  ///< [Pa]
  double      skin_frac         = 0.25; ///< skin as a fraction of the smallest sub-sphere radius
  double      rayleigh_fraction = 0.15; ///< of the smallest sub-sphere
  bool        settle_only       = false;
  bool        heat              = false;
};

// The material of bench_dense_bed.
constexpr double kDensity     = 2500; // [kg/m^3]
constexpr double kPoisson     = 0.3;
constexpr double kRestitution = 0.5;
constexpr double kFriction    = 0.5;
constexpr double kG           = 9.81; // [m/s^2]
constexpr double kAspect      = 3;    // box side / settled bed height (about)
constexpr double kSettlePhi   = 0.55; // assumed packing fraction of the settled bed, for the box
constexpr double kFillPhi     = 0.2;  // solid fraction of the insertion region (RSA jams ~0.35)

/// The template: ten spheres in a connected, potato-like cluster, centres and radii in um (a
/// fixed set of numbers, not drawn at run time). Union: length about 86 um, width 52 um,
/// thickness 45 um; radii 14 to 20 um.
struct Sphere {
  double x, y, z, r;
};
constexpr Sphere kTemplate[] = {
    {-27, -2, 0, 14}, {-16, 5, -4, 17}, {-4, -3, 3, 20},  {9, 4, -2, 19},  {21, -3, 2, 17},
    {31, 3, -1, 14},  {-8, 10, 9, 15},  {4, -12, -6, 15}, {15, 10, 8, 14}, {-18, -10, 7, 14},
};

ClumpShape the_shape() {
  ClumpTemplate t;
  t.name = "pa12_potato10";
  for (const auto& s : kTemplate) {
    t.center.push_back(Vec3{s.x, s.y, s.z} * 1e-6);
    t.radius.push_back(s.r * 1e-6);
  }
  return make_clump_shape(t);
}

double r_min(const ClumpShape& s) {
  return *std::min_element(s.spheres.radius.begin(), s.spheres.radius.end());
}

struct BodyState {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3               x, v, w;
};

struct Bed {
  double                 side = 0; ///< periodic length in x and y [m]
  double                 ztop = 0; ///< top of the box [m]
  double                 zlow = 0; ///< bottom of the box (below the floor z = 0) [m]
  std::vector<BodyState> bodies;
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

double time_step(const Options& o, const ClumpShape& s) {
  return o.rayleigh_fraction * rayleigh_time(r_min(s), kDensity, o.youngs, kPoisson);
}
double skin(const Options& o, const ClumpShape& s) {
  return o.skin_frac * r_min(s);
}

Domain domain_of(const Bed& bed) {
  Domain d;
  d.lower    = {0, 0, bed.zlow};
  d.upper    = {bed.side, bed.side, bed.ztop};
  d.periodic = {true, true, false};
  return d;
}

SolverSettings settings(const Options& o, const ClumpShape& shape, const Bed& bed, double g,
                        double restitution) {
  SolverSettings s;
  s.domain                     = domain_of(bed);
  s.gravity                    = {0, 0, -g};
  s.dt                         = time_step(o, shape);
  s.skin                       = skin(o, shape);
  s.contact                    = choose<Hertz, RestitutionDamping>();
  s.contact.get<RollingRole>() = RollingChoice::of<NoRolling>();
  s.materials                  = {material(o.youngs, restitution)};
  return s;
}

std::vector<Wall> floor_wall(double temperature = 0) {
  PlaneGeometry g;
  g.point  = {0, 0, 0};
  g.normal = {0, 0, 1};
  std::vector<Wall> w;
  w.emplace_back("floor", g, std::uint16_t(0));
  if (temperature > 0) {
    w.back().thermal.mode        = WallThermal::Mode::fixed;
    w.back().thermal.temperature = temperature;
  }
  return w;
}

// Heat for --heat: conduction only (no gas, no radiation, no softening), as bench_dense_bed.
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

/// The bed's bodies with their sub-spheres (add_clump).
void stores_of(const Bed& bed, const ClumpShape& shape, ParticleStore& p, BodyStore& b) {
  std::uint32_t next_id = 0, body_id = 0;
  for (const auto& s : bed.bodies) {
    ClumpPlacement where;
    where.centre           = s.x;
    where.orientation      = s.q;
    where.velocity         = s.v;
    where.angular_velocity = s.w;
    add_clump(p, b, shape, 0, where, kDensity, 0, next_id, body_id++);
  }
}

/// A solver on the bed.
Solver solver_of(const SolverSettings& ss, const Bed& bed, const ClumpShape& shape, bool heat,
                 double floor_temperature = 0) {
  ParticleStore p;
  BodyStore     b;
  stores_of(bed, shape, p, b);
  if (heat)
    p.enable_heat(std::vector<double>(p.n_local, kBedTemperature), {kHeatCapacity});
  return Solver(ss, std::move(p), floor_wall(floor_temperature), std::move(b));
}

Bed bed_of(const Solver& s, const Bed& like) {
  Bed         b  = like;
  const auto& d  = s.bodies();
  const auto  dm = s.settings().domain;
  b.bodies.assign(d.size(), {});
  for (std::size_t k = 0; k < d.size(); ++k)
    b.bodies[k] = {d.q[k].normalized(), dm.wrap(d.x[k]), d.v[k], d.omega[k]};
  return b;
}

double v_rms(const Solver& s) {
  const auto& b = s.bodies();
  double      m = 0;
  for (std::size_t k = 0; k < b.size(); ++k)
    m += b.mass(k);
  return std::sqrt(2 * s.energies().translational / m);
}

std::string cache_key(const Options& o) {
  char buf[256];
  std::snprintf(
      buf, sizeof buf, "bodies=%ld seed=%u E=%.6g rho=%.6g dt_frac=%.6g skin=%.6g template=%s v1",
      o.bodies, o.seed, o.youngs, kDensity, o.rayleigh_fraction, o.skin_frac, "pa12_potato10");
  return buf;
}

/// Random sequential addition in a tall region, settled by Pulvis: boosted gravity first, then
/// 1 g with quenches.
Bed settle(const Options& o, const ClumpShape& shape) {
  const auto   t0     = std::chrono::steady_clock::now();
  const double v_body = shape.properties.volume;
  const double volume = double(o.bodies) * v_body / kSettlePhi; // settled bed, about
  double       reach  = 0;
  for (std::size_t k = 0; k < shape.spheres.size(); ++k)
    reach = std::max(reach, norm(shape.spheres.center[k]) + shape.spheres.radius[k]);
  Bed bed;
  bed.side               = std::cbrt(volume * kAspect);
  const double fill_high = double(o.bodies) * v_body / (kFillPhi * bed.side * bed.side);
  bed.zlow               = -4 * reach;
  bed.ztop               = fill_high + 4 * reach;

  ParticleStore p;
  BodyStore     bodies;
  ClumpFill     fill;
  fill.region.name      = "clump_bed";
  fill.region.lower     = {0, 0, 0};
  fill.region.upper     = {bed.side, bed.side, fill_high};
  fill.region.density   = kDensity;
  fill.region.count     = o.bodies;
  fill.region.seed      = o.seed;
  fill.shapes           = {0};
  fill.fractions        = {1.0};
  std::uint32_t next_id = 0, next_body = 0;
  const auto    fr = fill_region_clumps(p, bodies, fill, {shape}, nullptr, next_id, next_body,
                                        floor_wall(), domain_of(bed));
  std::fprintf(stderr,
               "settle: %zu bodies (%zu sub-spheres) in %.4g x %.4g x %.4g mm, solid fraction "
               "%.3f\n",
               fr.placed, p.n_local, bed.side * 1e3, bed.side * 1e3, fill_high * 1e3,
               fr.solid_fraction);
  for (std::size_t k = 0; k < bodies.size(); ++k)
    bed.bodies.push_back({bodies.q[k], bodies.x[k], Vec3{}, Vec3{}});

  // Phase 1: boosted gravity, stronger damping.
  constexpr double kBoost = 25, kSettleRestitution = 0.3;
  {
    Solver s =
        solver_of(settings(o, shape, bed, kBoost * kG, kSettleRestitution), bed, shape, false);
    for (int chunk = 0; chunk < 80; ++chunk) {
      s.run_steps(1000);
      const double v = v_rms(s);
      std::fprintf(stderr, "settle: %5ld steps at %g g, v_rms %.3e m/s\n", s.steps(), kBoost, v);
      if (s.steps() >= 8000 && v < 2e-3)
        break;
    }
    bed = bed_of(s, bed);
  }
  // Phase 2: 1 g, quench velocities at the start of every chunk.
  for (int chunk = 0; chunk < 30; ++chunk) {
    for (auto& b : bed.bodies)
      b.v = b.w = Vec3{};
    Solver s = solver_of(settings(o, shape, bed, kG, kSettleRestitution), bed, shape, false);
    s.run_steps(1000);
    const double v = v_rms(s);
    std::fprintf(stderr, "settle: chunk %d at 1 g, v_rms %.3e m/s\n", chunk, v);
    bed = bed_of(s, bed);
    if (chunk >= 2 && v < 2e-4)
      break;
  }
  for (auto& b : bed.bodies)
    b.v = b.w = Vec3{};
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "settle: done in %.1f s\n", secs);
  return bed;
}

// The cache: a body file (write_body_file) behind two comment lines, the key and the box.
void write_packing(const std::string& path, const Options& o, const Bed& bed,
                   const ClumpShape& shape) {
  ParticleStore p;
  BodyStore     b;
  stores_of(bed, shape, p, b);
  const std::string tmp = path + ".bodies";
  write_body_file(b, {shape}, tmp);
  std::ifstream in(tmp);
  std::ofstream f(path);
  char          buf[256];
  std::snprintf(buf, sizeof buf, "# box %.17g %.17g %.17g\n", bed.side, bed.zlow, bed.ztop);
  f << "# pulvis clump_bed packing: " << cache_key(o) << "\n" << buf << in.rdbuf();
  if (!f)
    throw std::runtime_error("cannot write " + path);
  in.close();
  std::filesystem::remove(tmp);
}

bool read_packing(const std::string& path, const Options& o, const ClumpShape& shape, Bed& bed) {
  std::ifstream f(path);
  if (!f)
    return false;
  std::string header, box;
  std::getline(f, header);
  std::getline(f, box);
  if (header != "# pulvis clump_bed packing: " + cache_key(o))
    return false;
  std::istringstream is(box.substr(std::min<std::size_t>(box.size(), 5)));
  if (!(is >> bed.side >> bed.zlow >> bed.ztop))
    return false;
  ParticleStore p;
  BodyStore     b;
  std::uint32_t next_id = 0, next_body = 0;
  const auto    n = read_body_file(p, b, {shape}, path, kDensity, 0, next_id, next_body);
  bed.bodies.clear();
  for (std::size_t k = 0; k < b.size(); ++k)
    bed.bodies.push_back({b.q[k], b.x[k], b.v[k], b.omega[k]});
  return n == std::size_t(o.bodies);
}

// ---------------------------------------------------------------------------------------------
// Figures of a state, computed the same way from either code's output.

struct Figures {
  long   atoms        = 0;
  double ke_trans     = 0; ///< of the bodies [J]
  double ke_rot       = 0; ///< of the bodies [J]
  double mean_z       = 0; ///< of the sub-spheres [m]
  double coordination = 0; ///< sub-sphere contacts per sub-sphere, each counted twice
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

/// The coefficient of restitution that gives LIGGGHTS's Hertz damping Pulvis's eta (see
/// bench_dense_bed and docs/performance.md, "The scene").
double liggghts_restitution(double eta) {
  const double beta = eta / (2 * std::sqrt(5.0 / 6.0));
  return std::exp(-std::numbers::pi * beta / std::sqrt(1 - beta * beta));
}

bool is_prime(long n) {
  if (n < 2)
    return false;
  for (long d = 2; d * d <= n; ++d)
    if (n % d == 0)
      return false;
  return true;
}

/// The deck: the template, one insertion per body in body order sorted by cell (LIGGGHTS keeps
/// the insertion order of its atoms, so the bodies go in spatially ordered), `run 1`, the
/// insertions removed, the timed run.
void write_liggghts(const std::string& dir, const Options& o, const Bed& bed,
                    const ClumpShape& shape, double e_liggghts) {
  std::ofstream f(dir + "/clump_bed.in");
  char          buf[4096];
  const auto&   u  = shape.properties;
  const double  dt = time_step(o, shape);
  std::snprintf(
      buf, sizeof buf,
      R"(# Clump-bed benchmark, written by bench_clump_bed: the LIGGGHTS twin of the Pulvis run.
units           si
atom_style      granular
atom_modify     map array sort 0 0
boundary        p p f
newton          off
communicate     single vel yes
processors      1 1 1
region          box block 0 %.17g 0 %.17g %.17g %.17g units box
create_box      1 box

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
fix grav all gravity %.17g vector 0.0 0.0 -1.0
)",
      bed.side, bed.side, bed.zlow, bed.ztop, skin(o, shape), o.youngs, kPoisson, e_liggghts,
      kFriction, dt, kG);
  f << buf;
  // The template in Pulvis's principal frame with Pulvis's mass and moments.
  f << "fix pts1 all particletemplate/multisphere 15485863 atom_type 1 density constant "
    << kDensity << " volume_limit 1e-20 nspheres " << shape.spheres.size()
    << " ntry 1000000 spheres";
  for (std::size_t k = 0; k < shape.spheres.size(); ++k) {
    const Vec3& c = shape.spheres.center[k];
    std::snprintf(buf, sizeof buf, " %.17g %.17g %.17g %.17g", c.x, c.y, c.z,
                  shape.spheres.radius[k]);
    f << buf;
  }
  std::snprintf(buf, sizeof buf,
                " type 1 mass %.17g inertia_tensor %.17g 0 0 %.17g 0 %.17g use_density\n",
                kDensity * u.volume, kDensity * u.principal[0], kDensity * u.principal[1],
                kDensity * u.principal[2]);
  f << buf;
  f << "fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0\n\n";

  // Bodies in cell order (cells of one body length), x fastest.
  const double        cell = 2 * std::cbrt(u.volume);
  const long          nc   = std::max(1L, long(bed.side / cell));
  std::vector<size_t> order(bed.bodies.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  auto key = [&](const BodyState& b) {
    const auto c = [&](double x) { return std::clamp(long(x / cell), 0L, nc - 1); };
    return (long(std::max(0.0, b.x.z) / cell) * nc + c(b.x.y)) * nc + c(b.x.x);
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return key(bed.bodies[a]) < key(bed.bodies[b]);
  });
  const Domain     dm    = domain_of(bed);
  long             prime = 100003;
  constexpr double kEps  = 1e-12; // half the insertion block [m]
  for (std::size_t n = 0; n < order.size(); ++n) {
    const BodyState& b = bed.bodies[order[n]];
    const Vec3       x = dm.wrap(b.x);
    while (!is_prime(prime))
      ++prime;
    std::snprintf(buf, sizeof buf,
                  "region r%zu block %.17g %.17g %.17g %.17g %.17g %.17g units box volume_limit "
                  "1e-60\n"
                  "fix i%zu all insert/pack seed %ld distributiontemplate pdd1 vel constant %.17g "
                  "%.17g %.17g omega constant %.17g %.17g %.17g orientation constant %.17g %.17g "
                  "%.17g %.17g insert_every once overlapcheck no all_in no region r%zu ntry_mc "
                  "1000 particles_in_region 1 warn_region no\n",
                  n, x.x - kEps, x.x + kEps, x.y - kEps, x.y + kEps, x.z - kEps, x.z + kEps, n,
                  prime, b.v.x, b.v.y, b.v.z, b.w.x, b.w.y, b.w.z, b.q.w(), b.q.x(), b.q.y(),
                  b.q.z(), n);
    f << buf;
    ++prime;
  }
  f << R"(
fix integr all multisphere

compute tke all ke/multisphere
compute rke all erotate/multisphere
compute zm all reduce ave z
compute cn all contact/atom
compute cns all reduce sum c_cn
thermo_style    custom step atoms c_tke c_rke c_zm c_cns
thermo_modify   lost error norm no format float %.10g
thermo          1
run             1
)";
  for (std::size_t n = 0; n < order.size(); ++n)
    f << "unfix i" << n << "\n";
  std::snprintf(buf, sizeof buf, "thermo          %ld\nrun             %ld\n", o.steps, o.steps);
  f << buf;
}

struct LiggghtsRun {
  double      loop_time = -1;
  long        steps = 0, atoms = 0;
  double      memory_mb = -1;
  long        builds = -1, dangerous = -1;
  double      neighs_per_atom = -1;
  Figures     first, end; ///< after the first step (insertion) and at the end
  std::string problems;
};

LiggghtsRun run_liggghts(const Options& o, const std::string& dir, int k) {
  const std::string log = dir + "/log.clump_bed." + std::to_string(k);
  // -screen /dev/null, not none: some LIGGGHTS code writes to the screen without checking it.
  const std::string cmd = "cd '" + dir + "' && '" + o.liggghts +
                          "' -in clump_bed.in -echo none -screen /dev/null -nocite -log '" + log +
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
  int                 runs   = 0;
  std::vector<double> last;
  const std::regex    loop(
         R"(Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms)");
  const std::regex mem(R"(Memory usage per processor = ([0-9.eE+-]+) Mbytes)");
  const std::regex builds(R"(Neighbor list builds = (\d+))");
  const std::regex danger(R"(Dangerous builds = (\d+))");
  const std::regex neighs(R"(Ave neighs/atom = ([0-9.eE+-]+))");
  std::smatch      m;
  auto             figures_of = [](const std::vector<double>& v) {
    Figures g;
    g.atoms        = long(v[1]);
    g.ke_trans     = v[2];
    g.ke_rot       = v[3];
    g.mean_z       = v[4];
    g.coordination = v[5] / double(std::max(1L, g.atoms));
    return g;
  };
  while (std::getline(f, line)) {
    // fix multisphere's dof() always warns that the thermo temperature of bodies is not
    // correct; the benchmark does not use it.
    if ((line.find("ERROR") != std::string::npos || line.find("WARNING") != std::string::npos) &&
        line.find("Energy calculated for multisphere particles is currently not correct") ==
            std::string::npos)
      r.problems += line + "; ";
    if (std::regex_search(line, m, loop)) {
      r.loop_time = std::stod(m[1]);
      r.steps     = std::stol(m[3]);
      r.atoms     = std::stol(m[4]);
      thermo      = false;
      if (++runs == 1 && last.size() == 6)
        r.first = figures_of(last);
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
  if (last.size() == 6 && runs == 2)
    r.end = figures_of(last);
  else
    r.problems += "no thermo output of the timed run; ";
  if (r.loop_time < 0)
    r.problems += "no loop time; ";
  if (r.dangerous > 0)
    r.problems += std::to_string(r.dangerous) + " dangerous builds; ";
  return r;
}

/// Wall and process cpu time of f() [s]. The benchmark is single-threaded, so the cpu time is the
/// time the run was on a core: a load beside it slows the wall time much more.
template <class F> std::pair<double, double> timed(F&& f) {
  const auto    t0 = std::chrono::steady_clock::now();
  const clock_t c0 = std::clock();
  f();
  const clock_t c1 = std::clock();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
          double(c1 - c0) / CLOCKS_PER_SEC};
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
    if (a == "--bodies")
      o.bodies = std::stol(next());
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
    else if (a == "--help" || a == "-h") {
      std::puts("bench_clump_bed [--bodies N] [--steps S] [--repeats R] [--v0 V] [--seed K] "
                "[--packing FILE] [--workdir DIR] [--liggghts EXE|none] [--youngs E] "
                "[--skin-frac F] [--rayleigh-fraction F] [--settle-only] [--heat]");
      std::exit(0);
    } else
      throw std::runtime_error("unknown option " + a);
  }
  if (o.bodies < 10 || o.steps < 1 || o.repeats < 1)
    throw std::runtime_error("bad sizes");
  if (o.packing.empty())
    o.packing = o.workdir + "/clump_bed_packing_b" + std::to_string(o.bodies) + "_s" +
                std::to_string(o.seed) + ".csv";
  return o;
}

void print_figures(const char* what, const Figures& p, const Figures& l) {
  std::printf("%s (Pulvis | LIGGGHTS):\n", what);
  std::printf("  sub-spheres        %ld | %ld\n", p.atoms, l.atoms);
  std::printf("  mean height        %.9g | %.9g um\n", p.mean_z * 1e6, l.mean_z * 1e6);
  std::printf("  translational KE   %.4g | %.4g J (bodies)\n", p.ke_trans, l.ke_trans);
  std::printf("  rotational KE      %.4g | %.4g J (bodies)\n", p.ke_rot, l.ke_rot);
  std::printf("  coordination       %.4f | %.4f (sub-sphere contacts per sub-sphere)\n",
              p.coordination, l.coordination);
}

} // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  std::filesystem::create_directories(o.workdir);
  const ClumpShape shape = the_shape();

  Bed bed;
  if (read_packing(o.packing, o, shape, bed)) {
    std::printf("packing: %s (cached)\n", o.packing.c_str());
  } else {
    bed = settle(o, shape);
    write_packing(o.packing, o, bed, shape);
    std::printf("packing: %s (settled now)\n", o.packing.c_str());
  }
  if (o.settle_only)
    return 0;

  // The measured run's start: the packing plus a seeded random kick of each body, no spin.
  {
    std::mt19937_64                        rng(o.seed + 1000);
    std::uniform_real_distribution<double> u(-o.v0, o.v0);
    for (auto& b : bed.bodies) {
      b.v = {u(rng), u(rng), u(rng)};
      b.w = {};
    }
  }
  const SolverSettings ss    = settings(o, shape, bed, kG, kRestitution);
  const PairParams     pp    = PairTable(ss.materials, ss.contact)(0, 0);
  const double         e_l   = liggghts_restitution(pp.eta);
  const long           n_sub = o.bodies * long(shape.spheres.size());
  double               z_top = 0;
  {
    ParticleStore p;
    BodyStore     b;
    stores_of(bed, shape, p, b);
    for (std::size_t i = 0; i < p.n_local; ++i)
      z_top = std::max(z_top, p.x[i].z + p.radius[i]);
  }
  const auto& d = shape.descriptors;
  std::printf("template: %s, %zu spheres, r = %.3g to %.3g um, volume-equivalent d = %.4g um, "
              "L x I x S = %.4g x %.4g x %.4g um (union volume %.4g um^3, error %.1e)\n",
              shape.name().c_str(), shape.spheres.size(), r_min(shape) * 1e6,
              *std::max_element(shape.spheres.radius.begin(), shape.spheres.radius.end()) * 1e6,
              shape.equivalent_diameter() * 1e6, d.length * 1e6, d.width * 1e6, d.thickness * 1e6,
              shape.properties.volume * 1e18, shape.properties.relative_error);
  std::printf("scene: %zu bodies, %ld sub-spheres, box %.4g x %.4g mm periodic x y, floor z = 0, "
              "bed top %.4g mm\n",
              bed.bodies.size(), n_sub, bed.side * 1e3, bed.side * 1e3, z_top * 1e3);
  std::printf("physics: Hertz + restitution damping (eta = %.6g; LIGGGHTS e = %.6g gives the "
              "same eta), tangential history, Coulomb mu = %g, no rolling resistance, g = %g\n",
              pp.eta, e_l, kFriction, kG);
  std::printf("material: E = %g Pa, nu = %g, rho = %g kg/m^3, e = %g\n", o.youngs, kPoisson,
              kDensity, kRestitution);
  std::printf("run: dt = %.6g s (%.3g Rayleigh of r = %.3g um), 1 untimed + %ld timed steps, skin "
              "%.4g um, kick |v_i| <= %g m/s per component, best of %d\n",
              ss.dt, o.rayleigh_fraction, r_min(shape) * 1e6, o.steps, ss.skin * 1e6, o.v0,
              o.repeats);

  // Runs alternate, Pulvis (and Pulvis with heat) then LIGGGHTS, so that a change of machine load
  // hits both alike.
  const bool        with_liggghts = o.liggghts != "none";
  const std::string dir           = std::filesystem::absolute(o.workdir).string();
  if (with_liggghts)
    write_liggghts(dir, o, bed, shape, e_l);
  double               best_pulvis = 1e300, best_lig = 1e300, best_heat = 1e300;
  double               best_pulvis_cpu = 1e300, best_heat_cpu = 1e300;
  double               last_pulvis = 0;
  std::vector<double>  round_ratios; ///< LIGGGHTS time over Pulvis time, per round
  const SolverSettings ss_heat    = with_heat(ss);
  long                 heat_links = 0;
  Figures              pf, pf_first;
  double               pulvis_bytes = 0, pulvis_contacts = 0, pulvis_pairs = 0;
  long                 pulvis_builds = 0;
  std::string          pulvis_mem_split;
  LiggghtsRun          lr;
  bool                 ok = true;
  for (int k = 0; k < o.repeats; ++k) {
    {
      Solver s = solver_of(ss, bed, shape, false);
      s.step();
      pf_first               = figures(s);
      const auto builds0     = s.neighbors().n_builds();
      const auto [secs, cpu] = timed([&] { s.run_steps(o.steps); });
      best_pulvis            = std::min(best_pulvis, secs);
      last_pulvis            = secs;
      best_pulvis_cpu        = std::min(best_pulvis_cpu, cpu);
      std::printf("pulvis run %d: %.3f s (cpu %.3f s), %.4g sub-sphere-steps/s\n", k + 1, secs, cpu,
                  double(n_sub) * double(o.steps) / secs);
      std::fflush(stdout);
      pf                = figures(s);
      const double nb   = double(s.bodies().size());
      const double n_l  = double(s.particles().n_local);
      pulvis_bytes      = double(s.bytes()) / nb;
      pulvis_contacts   = double(s.n_contacts()) / n_l;
      pulvis_builds     = long(s.neighbors().n_builds() - builds0);
      pulvis_pairs      = double(s.neighbors().n_pairs()) / n_l;
      const double part = double(s.particles().bytes() * s.particles().x.capacity()) / nb;
      const double nl   = double(s.neighbors().bytes()) / nb;
      const double body = double(BodyStore::bytes_per_body());
      char         b[256];
      std::snprintf(b, sizeof b,
                    "sub-sphere arrays (ghosts, capacity) %.0f, neighbour list and histories "
                    "%.0f, body state %.0f, walls and images %.0f",
                    part, nl, body, double(s.bytes()) / nb - part - nl - body);
      pulvis_mem_split = b;
    }
    if (o.heat) {
      Solver s = solver_of(ss_heat, bed, shape, true, kFloorTemperature);
      s.step();
      const auto [secs, cpu] = timed([&] { s.run_steps(o.steps); });
      best_heat              = std::min(best_heat, secs);
      best_heat_cpu          = std::min(best_heat_cpu, cpu);
      heat_links             = long(s.heat().links.size() + s.heat().wall_links.size());
      std::printf("pulvis+heat run %d: %.3f s (cpu %.3f s), %.4g sub-sphere-steps/s (%ld thermal "
                  "links, %d sub-step)\n",
                  k + 1, secs, cpu, double(n_sub) * double(o.steps) / secs, heat_links,
                  s.heat().substeps());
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
      std::printf("LIGGGHTS did not run; see %s/log.clump_bed.*\n", dir.c_str());
      return 1;
    }
    best_lig = std::min(best_lig, lr.loop_time);
    round_ratios.push_back(lr.loop_time / last_pulvis);
    std::printf("liggghts run %d: %.3f s, %.4g sub-sphere-steps/s (this round's ratio %.3f)\n",
                k + 1, lr.loop_time, double(lr.atoms) * double(lr.steps) / lr.loop_time,
                round_ratios.back());
    std::fflush(stdout);
  }
  const double pulvis_rate = double(n_sub) * double(o.steps) / best_pulvis;
  auto         report      = [&] {
    std::printf("pulvis sub-sphere-steps/s: %.4g (%.4g body-steps/s)\n", pulvis_rate,
                             pulvis_rate / double(shape.spheres.size()));
    std::printf("pulvis memory per body: %.0f B (Solver::bytes() / bodies; %.0f B per "
                                          "sub-sphere)\n",
                             pulvis_bytes, pulvis_bytes / double(shape.spheres.size()));
    std::printf("  pulvis memory split [B/body]: %s\n", pulvis_mem_split.c_str());
    std::printf("pulvis contacts per sub-sphere: %.3f (pair contacts once + floor), listed pairs "
                                          "%.3f, coordination %.3f, %ld list builds\n",
                             pulvis_contacts, pulvis_pairs, pf.coordination, pulvis_builds);
    if (o.heat) {
      std::printf("pulvis sub-sphere-steps/s with heat: %.4g (without: %.4g)\n",
                               double(n_sub) * double(o.steps) / best_heat, pulvis_rate);
      std::printf("heat cost by cpu time: %+.1f %% (best cpu times, less sensitive to the load)\n",
                               100 * (best_heat_cpu / best_pulvis_cpu - 1));
      std::printf("heat cost: %+.1f %%\n", 100 * (best_heat / best_pulvis - 1));
    }
  };

  if (!with_liggghts) {
    report();
    return 0;
  }
  if (lr.steps != o.steps || lr.atoms != n_sub || lr.end.atoms != pf.atoms) {
    std::printf("MISMATCH: LIGGGHTS %ld steps with %ld sub-spheres (end %ld), Pulvis %ld steps "
                "with %ld sub-spheres\n",
                lr.steps, lr.atoms, lr.end.atoms, o.steps, pf.atoms);
    ok = false;
  }
  const double lig_rate = double(lr.atoms) * double(lr.steps) / best_lig;

  std::printf("\n");
  print_figures("after the first (untimed) step", pf_first, lr.first);
  char what[64];
  std::snprintf(what, sizeof what, "after %ld steps", o.steps + 1);
  print_figures(what, pf, lr.end);
  std::printf("  list builds        %ld | %ld\n", pulvis_builds, lr.builds);
  std::printf("  listed pairs       %.4f | %.4f per sub-sphere (LIGGGHTS lists a pair across a "
              "periodic face twice)\n",
              pulvis_pairs, lr.neighs_per_atom);
  std::printf("\n");
  report();
  std::printf("liggghts sub-sphere-steps/s: %.4g\n", lig_rate);
  if (lr.memory_mb > 0)
    std::printf("liggghts memory per body: %.0f B (\"Memory usage per processor\" / bodies, at "
                "setup of the timed run)\n",
                lr.memory_mb * 1024 * 1024 / double(o.bodies));
  if (!ok)
    std::printf("WARNING: the LIGGGHTS run had problems (see above)\n");
  std::sort(round_ratios.begin(), round_ratios.end());
  const std::size_t h = round_ratios.size() / 2;
  std::printf("median of the rounds' ratios: %.3f\n",
              round_ratios.size() % 2 ? round_ratios[h]
                                      : 0.5 * (round_ratios[h - 1] + round_ratios[h]));
  std::printf("ratio: %.3f\n", pulvis_rate / lig_rate);
  return ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_clump_bed: %s\n", e.what());
  return 2;
}
