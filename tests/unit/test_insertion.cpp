// Size distributions and insertion: sampled sizes follow the distribution (statistical tolerances
// from the sample size), cuts hold, region fills place the requested amount without overlaps
// (periodic images and walls included).
#include "dem/io/insertion.hpp"
#include "dem/particles/size_distribution.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

using namespace pulvis;
using namespace pulvis::dem;

namespace {
std::vector<double> draw(const DiameterSampler& s, int n, std::uint64_t seed = 3) {
  std::mt19937_64     rng(seed);
  std::vector<double> d(n);
  for (auto& x : d)
    x = s.sample(rng);
  return d;
}
double quantile(std::vector<double> d, double q) {
  std::sort(d.begin(), d.end());
  return d[std::size_t(q * (d.size() - 1))];
}
} // namespace

TEST(SizeDistribution, LognormalMedianAndSpread) {
  SizeDistribution s;
  s.kind       = SizeDistribution::Kind::lognormal;
  s.median     = 50e-6;
  s.sigma      = 0.3;
  const auto d = draw(DiameterSampler(s), 40000);
  // Standard error of a sample median of ln d: 1.2533 sigma / sqrt(n) = 0.0019; allow 4 of them.
  EXPECT_NEAR(std::log(quantile(d, 0.5) / 50e-6), 0.0, 0.008);
  // 84th percentile at median * exp(sigma).
  EXPECT_NEAR(std::log(quantile(d, 0.8413) / 50e-6), 0.3, 0.012);
}

TEST(SizeDistribution, CutsHold) {
  SizeDistribution s;
  s.kind    = SizeDistribution::Kind::normal;
  s.mean    = 50e-6;
  s.std_dev = 10e-6;
  s.min     = 45e-6;
  s.max     = 60e-6;
  for (double x : draw(DiameterSampler(s), 5000)) {
    EXPECT_GE(x, 45e-6);
    EXPECT_LE(x, 60e-6);
  }
  s.min = 200e-6;
  s.max = 300e-6;
  EXPECT_THROW(DiameterSampler{s}, InputError);
}

TEST(SizeDistribution, VolumeTableReproducesItsVolumeFractions) {
  // Q3: 0 at 20 um, 0.5 at 40 um, 1 at 80 um. Sampled by number, the volume-weighted fraction of
  // particles below 40 um must come back as 0.5.
  const auto path = std::filesystem::temp_directory_path() / "pulvis_psd.csv";
  std::ofstream(path) << "diameter_um,Q3\n20,0\n40,0.5\n80,1\n";
  SizeDistribution s;
  s.kind = SizeDistribution::Kind::table;
  read_size_table(path.string(), s, true);
  const auto d     = draw(DiameterSampler(s), 200000);
  double     below = 0, total = 0;
  for (double x : d) {
    const double v = x * x * x;
    total += v;
    if (x < 40e-6)
      below += v;
  }
  EXPECT_NEAR(below / total, 0.5, 0.01);
  // By number most particles are small: the number fraction below 40 um is far above 0.5.
  const double n_below =
      double(std::count_if(d.begin(), d.end(), [](double x) { return x < 40e-6; }));
  EXPECT_GT(n_below / double(d.size()), 0.8);
}

TEST(SizeDistribution, MalformedTable) {
  const auto path = std::filesystem::temp_directory_path() / "pulvis_bad_psd.csv";
  std::ofstream(path) << "d,Q\n20,0\n10,0.5\n40,1\n";
  SizeDistribution s;
  s.kind = SizeDistribution::Kind::table;
  // Refused when read, at the file's line (line 3: 10 um after 20 um).
  try {
    read_size_table(path.string(), s, true);
    ADD_FAILURE() << "a decreasing diameter was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pulvis_bad_psd.csv:3: diameters must increase"),
              std::string::npos)
        << e.what();
  }
  // A table built in code is checked by the sampler too.
  s.table_diameter   = {20e-6, 10e-6, 40e-6};
  s.table_cumulative = {0, 0.5, 1};
  EXPECT_THROW(DiameterSampler{s}, InputError);
}

// Particle files: every field one finite number, as many fields as the header, each column
// known and named once; the message names the file and the line.
TEST(Insertion, MalformedParticleFilesNameTheLine) {
  const auto path    = std::filesystem::temp_directory_path() / "pulvis_bad_particles.csv";
  auto       message = [&](const std::string& text) {
    std::ofstream(path) << text;
    ParticleStore p;
    std::uint32_t next = 0;
    try {
      (void)read_particle_file(p, path.string(), 0, 1000, next);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("x,y,z,r\n0,0,0,1e-5\nnan,0,0,1e-5\n").find(":3: column 'x' = 'nan'"),
            std::string::npos);
  EXPECT_NE(message("x,y,z,r\n1.9e-3mm,0,0,1e-5\n").find(":2: column 'x' = '1.9e-3mm'"),
            std::string::npos);
  EXPECT_NE(message("x,y,z,r\n0,0,0,1e-5,7\n").find(":2: expected 4 fields"), std::string::npos);
  EXPECT_NE(message("x,y,z,r,x\n0,0,0,1e-5,0\n").find(":1: the header names column 'x' twice"),
            std::string::npos);
  EXPECT_NE(message("x,y,z,r,vw\n0,0,0,1e-5,0\n").find(":1: unknown column 'vw'"),
            std::string::npos);
  EXPECT_NE(message("").find("is empty"), std::string::npos);
}

// Particles from a file are checked against the domain, the walls and each other.
TEST(Insertion, FileParticlesOutsideOrOverlappingAreRefused) {
  Domain dom;
  dom.lower = {0, 0, 0};
  dom.upper = {1e-3, 1e-3, 1e-3};
  std::vector<Wall> walls;
  walls.emplace_back("floor", PlaneGeometry{{0, 0, 0}, {0, 0, 1}, {}, {}, {}}, 0);
  auto message = [&](std::vector<Vec3> xs) {
    ParticleStore p;
    for (std::size_t i = 0; i < xs.size(); ++i)
      p.add(xs[i], {}, 20e-6, 1000, 0, std::uint32_t(i));
    std::vector<int> lines(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i)
      lines[i] = int(i) + 2;
    try {
      check_file_particles(p, lines, "f.csv", walls, dom, 0.5);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // Touching, and overlapping by 10 % of the radius: within max_overlap_fraction 0.5.
  EXPECT_EQ(message({{1e-4, 1e-4, 1e-4}, {1.4e-4, 1e-4, 1e-4}, {1.76e-4, 1e-4, 1e-4}}), "accepted");
  EXPECT_NE(message({{1e-4, 1e-4, 1e-4}, {1.1e-4, 1e-4, 1e-4}}).find("f.csv:3:"),
            std::string::npos);
  EXPECT_NE(message({{1e-4, 1e-4, 1e-4}, {1.1e-4, 1e-4, 1e-4}}).find("the particle of line 2"),
            std::string::npos);
  EXPECT_NE(message({{1e-4, 1e-4, -1e-5}}).find("outside the domain along z"), std::string::npos);
  EXPECT_NE(message({{1e-4, 1e-4, 5e-6}}).find("wall 'floor'"), std::string::npos);
}

TEST(Insertion, BulkVolumeWithoutOverlapsAcrossPeriodicFaces) {
  Domain dom;
  dom.lower    = {0, 0, 0};
  dom.upper    = {0.5e-3, 0.5e-3, 2e-3};
  dom.periodic = {true, true, false};
  SizeDistribution s;
  s.kind   = SizeDistribution::Kind::lognormal;
  s.median = 40e-6;
  s.sigma  = 0.25;
  s.min    = 20e-6;
  s.max    = 80e-6;
  const DiameterSampler sizes(s);
  RegionFill            fill;
  fill.name        = "test";
  fill.lower       = {0, 0, 0};
  fill.upper       = {0.5e-3, 0.5e-3, 1.5e-3};
  fill.density     = 1000;
  fill.bulk_volume = 0.08e-9; // solid fraction ~0.21
  std::vector<Wall> walls;
  walls.emplace_back("floor", PlaneGeometry{{0, 0, 0}, {0, 0, 1}, {}, {}, {}}, 0);
  ParticleStore p;
  std::uint32_t next = 0;
  const auto    res  = fill_region(p, fill, sizes, next, walls, dom);
  EXPECT_EQ(res.placed, p.n_local);
  // The target is reached with less than one largest particle of excess.
  EXPECT_GE(res.volume, fill.bulk_volume);
  EXPECT_LT(res.volume - fill.bulk_volume, std::numbers::pi / 6 * std::pow(80e-6, 3));
  const double L = 0.5e-3;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    EXPECT_GE(p.x[i].z - p.radius[i], 0.0);
    for (std::size_t j = i + 1; j < p.n_local; ++j) {
      Vec3 d = p.x[i] - p.x[j];
      d.x -= L * std::round(d.x / L); // nearest periodic image
      d.y -= L * std::round(d.y / L);
      EXPECT_GE(norm(d), p.radius[i] + p.radius[j]) << i << " " << j;
    }
  }
}

TEST(Insertion, TooMuchForTheRegionIsAnInputError) {
  Domain dom;
  dom.lower = {0, 0, 0};
  dom.upper = {1e-3, 1e-3, 1e-3};
  SizeDistribution s;
  s.diameter = 100e-6;
  RegionFill fill;
  fill.lower    = {0, 0, 0};
  fill.upper    = {1e-3, 1e-3, 1e-3};
  fill.density  = 1000;
  fill.count    = 1000; // solid fraction 0.52: beyond random insertion
  fill.attempts = 200;
  ParticleStore p;
  std::uint32_t next = 0;
  EXPECT_THROW(fill_region(p, fill, DiameterSampler(s), next, {}, dom), InputError);
}

TEST(Insertion, ParticleFileRoundTrip) {
  ParticleStore p;
  p.add({1e-4, 2e-4, 3e-4}, {0.1, 0, -0.2}, 25e-6, 1000, 0, 0);
  p.add({4e-4, 5e-4, 6e-4}, {}, 30e-6, 1000, 0, 1);
  const auto path = (std::filesystem::temp_directory_path() / "pulvis_particles.csv").string();
  write_particle_file(p, path);
  ParticleStore q;
  std::uint32_t next = 0;
  EXPECT_EQ(read_particle_file(q, path, 0, 1000, next), 2u);
  EXPECT_EQ(q.x[1], p.x[1]);
  EXPECT_EQ(q.v[0], p.v[0]);
  EXPECT_EQ(q.radius[1], p.radius[1]);
}
