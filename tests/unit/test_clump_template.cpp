// Multisphere templates (dem/clumps/clump_template.hpp, template_file.hpp): the mass properties of
// the union of the sub-spheres, exact for one and two spheres and on a grid otherwise, the exposed
// area of each sub-sphere, the principal frame, shape descriptors, scaling, validation and the
// `x y z r` files.
//
// Tolerances: the exact formulas are held to round-off (1e-12 relative). The grid's reported
// relative_error is the change between its last two levels; with its h^2 convergence the error of
// the finer level is about a third of that, so a result is held to 3 x relative_error of an
// independent value (plus round-off). The exposed areas by ring quadrature are held to round-off
// where a closed form exists, and to a Fibonacci-point count (error ~ N^-3/4) otherwise.
#include "dem/clumps/clump_template.hpp"
#include "dem/clumps/template_file.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

constexpr double kPi = std::numbers::pi;

ClumpTemplate make(std::vector<Vec3> c, std::vector<double> r, std::string name = "test") {
  return ClumpTemplate{std::move(name), std::move(c), std::move(r)};
}

/// Two spheres on an axis through `origin` along the unit vector `e`.
ClumpTemplate pair(double r1, double r2, double d, Vec3 origin = {}, Vec3 e = {1, 0, 0}) {
  return make({origin, origin + d * e}, {r1, r2});
}

/// The textbook lens V_lens = pi (r1 + r2 - d)^2 (d^2 + 2 d r2 - 3 r2^2 + 2 d r1 + 6 r1 r2 -
/// 3 r1^2) / (12 d).
double lens_volume(double r1, double r2, double d) {
  const double a = r1 + r2 - d;
  return kPi * a * a * (d * d + 2 * d * r2 - 3 * r2 * r2 + 2 * d * r1 + 6 * r1 * r2 - 3 * r1 * r1) /
         (12 * d);
}

double sphere_volume(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}

/// A uniform number in [0, 1) from the raw mt19937 stream (the standard fixes it; the
/// distributions it does not).
double uniform(std::mt19937& g) {
  return g() / 4294967296.0;
}

/// Ten spheres, radii in [0.5, 1], each overlapping a random earlier one (a connected body).
ClumpTemplate random_ten(unsigned seed) {
  std::mt19937  g(seed);
  ClumpTemplate t = make({{0, 0, 0}}, {0.75}, "random10");
  while (t.size() < 10) {
    const std::size_t k = static_cast<std::size_t>(uniform(g) * t.size());
    const double      r = 0.5 + 0.5 * uniform(g);
    const double      z = 2 * uniform(g) - 1, phi = 2 * kPi * uniform(g);
    const double      s = std::sqrt(1 - z * z);
    const double      d = (0.4 + 0.5 * uniform(g)) * (t.radius[k] + r);
    t.center.push_back(t.center[k] + d * Vec3{s * std::cos(phi), s * std::sin(phi), z});
    t.radius.push_back(r);
  }
  return t;
}

/// The exposed area of sphere i by a Fibonacci lattice of n points on its surface.
double fibonacci_exposed(const ClumpTemplate& t, std::size_t i, int n) {
  const double golden = kPi * (3 - std::sqrt(5.0));
  int          out    = 0;
  for (int k = 0; k < n; ++k) {
    const double z = 1 - (2 * k + 1.0) / n, s = std::sqrt(1 - z * z), phi = golden * k;
    const Vec3   p      = t.center[i] + t.radius[i] * Vec3{s * std::cos(phi), s * std::sin(phi), z};
    bool         inside = false;
    for (std::size_t j = 0; j < t.size() && !inside; ++j)
      inside = j != i && norm(p - t.center[j]) < t.radius[j];
    out += inside ? 0 : 1;
  }
  return 4 * kPi * t.radius[i] * t.radius[i] * out / n;
}

double max_principal(const UnionProperties& u) {
  return u.principal[2];
}

void expect_frame(const UnionProperties& u) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(dot(u.axes[a], u.axes[b]), a == b ? 1.0 : 0.0, 1e-12);
  EXPECT_NEAR(dot(cross(u.axes[0], u.axes[1]), u.axes[2]), 1.0, 1e-12); // right-handed
  EXPECT_LE(u.principal[0], u.principal[1]);
  EXPECT_LE(u.principal[1], u.principal[2]);
}

std::string message_of(const ClumpTemplate& t) {
  try {
    validate_template(t);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string temp_path(const std::string& stem) {
  return (std::filesystem::temp_directory_path() /
          (stem + "_" + std::to_string(::getpid()) + ".txt"))
      .string();
}

} // namespace

TEST(ClumpTemplate, OneSphereIsExact) {
  const double          r = 0.37;
  const ClumpTemplate   t = make({{1, -2, 3}}, {r});
  const UnionProperties u = union_properties(t);
  EXPECT_TRUE(u.exact);
  EXPECT_EQ(u.relative_error, 0);
  EXPECT_NEAR(u.volume, sphere_volume(r), 1e-15);
  EXPECT_EQ(u.centroid, (Vec3{1, -2, 3}));
  for (double p : u.principal) // 2/5 m r^2 with m = V: 8/15 pi r^5
    EXPECT_NEAR(p, 8.0 / 15.0 * kPi * std::pow(r, 5), 1e-15);
  EXPECT_NEAR(u.surface_area, 4 * kPi * r * r, 1e-14);
  ASSERT_EQ(u.exposed_area.size(), 1u);
  EXPECT_NEAR(u.equivalent_diameter(), 2 * r, 1e-14);
  expect_frame(u);
  const ShapeDescriptors s = shape_descriptors(t, u);
  EXPECT_NEAR(s.length, 2 * r, 1e-14);
  EXPECT_NEAR(s.thickness, 2 * r, 1e-14);
  EXPECT_NEAR(s.elongation, 1, 1e-14);
  EXPECT_NEAR(s.sphericity, 1, 1e-14);
}

// Two overlapping spheres, equal and unequal, shallow to deep overlaps (including a centre inside
// the other sphere), on an oblique axis: the exact formulas against the textbook lens and against
// the grid, which is independent of them.
TEST(ClumpTemplate, TwoSpheresExactAgainstLensAndGrid) {
  struct Case {
    double r1, r2, d;
  };
  const Case cases[] = {{1, 1, 0.2},   {1, 1, 1.0},    {1, 1, 1.9},   {1, 0.5, 0.7},
                        {1, 0.5, 1.0}, {1, 0.5, 1.45}, {1, 0.3, 0.8}, {0.4, 1.1, 1.2}};
  const Vec3 e       = normalized(Vec3{1, 2, -0.5});
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "r1 " << c.r1 << " r2 " << c.r2 << " d " << c.d);
    const ClumpTemplate   t = pair(c.r1, c.r2, c.d, {0.3, -0.2, 0.1}, e);
    const UnionProperties u = union_properties(t);
    EXPECT_TRUE(u.exact);
    const double v = sphere_volume(c.r1) + sphere_volume(c.r2) - lens_volume(c.r1, c.r2, c.d);
    EXPECT_NEAR(u.volume, v, 1e-12 * v);
    expect_frame(u);
    // The symmetry axis is the principal axis of the distinct moment (the smallest: the body is
    // elongated along it).
    EXPECT_NEAR(std::abs(dot(u.axes[0], e)), 1, 1e-12);

    UnionIntegration fine;
    fine.tolerance          = 1e-6;
    fine.max_cells          = 2048;
    const UnionProperties g = union_properties_grid(t, fine);
    EXPECT_FALSE(g.exact);
    EXPECT_LT(g.relative_error, 1e-4);
    const double bound = 3 * g.relative_error + 1e-12;
    EXPECT_NEAR(g.volume, u.volume, bound * u.volume);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(g.principal[k], u.principal[k], bound * u.principal[k]);
    EXPECT_NEAR(norm(g.centroid - u.centroid), 0, bound * (c.r1 + c.r2 + c.d));

    // Each sphere less its cap beyond the radical plane: 2 pi r1 (r1 + h), 2 pi r2 (r2 + d - h).
    const double h = (c.d * c.d + c.r1 * c.r1 - c.r2 * c.r2) / (2 * c.d);
    ASSERT_EQ(u.exposed_area.size(), 2u);
    EXPECT_NEAR(u.exposed_area[0], 2 * kPi * c.r1 * (c.r1 + h), 1e-12);
    EXPECT_NEAR(u.exposed_area[1], 2 * kPi * c.r2 * (c.r2 + c.d - h), 1e-12);
    EXPECT_NEAR(u.surface_area, u.exposed_area[0] + u.exposed_area[1], 1e-13);
  }
}

TEST(ClumpTemplate, SphereInsideAnotherAddsNothing) {
  const ClumpTemplate   t = make({{0, 0, 0}, {0.3, 0.2, 0}, {0.1, 0, 0}}, {1, 0.5, 0.2});
  const UnionProperties u = union_properties(t);
  EXPECT_TRUE(u.exact); // only the big sphere remains
  EXPECT_NEAR(u.volume, sphere_volume(1), 1e-14);
  EXPECT_NEAR(u.principal[0], 8.0 / 15.0 * kPi, 1e-14);
  EXPECT_EQ(u.exposed_area[1], 0);
  EXPECT_EQ(u.exposed_area[2], 0);
  EXPECT_NEAR(u.surface_area, 4 * kPi, 1e-13);
  // Identical spheres: the first keeps the surface, the union is one sphere.
  const UnionProperties twin = union_properties(make({{1, 1, 1}, {1, 1, 1}}, {0.5, 0.5}));
  EXPECT_TRUE(twin.exact);
  EXPECT_NEAR(twin.volume, sphere_volume(0.5), 1e-15);
  EXPECT_NEAR(twin.exposed_area[0], kPi, 1e-14);
  EXPECT_EQ(twin.exposed_area[1], 0);
  // A small sphere inside a pair: the pair's exact lens.
  const ClumpTemplate   p = make({{0, 0, 0}, {1.2, 0, 0}, {0.6, 0, 0}}, {1, 1, 0.3});
  const UnionProperties q = union_properties(p);
  EXPECT_TRUE(q.exact);
  EXPECT_NEAR(q.volume, 2 * sphere_volume(1) - lens_volume(1, 1, 1.2), 1e-12);
}

// Several caps on one sphere: the ring quadrature against closed forms (caps apart: the sphere
// less each cap; one cap inside another: less the larger) and against a Fibonacci count where
// caps overlap.
TEST(ClumpTemplate, ExposedAreasOfSeveralCaps) {
  // Middle sphere with two disjoint caps, one on each side.
  const ClumpTemplate chain = make({{-1.5, 0, 0}, {0, 0, 0}, {1.2, 0, 0}}, {0.8, 1, 0.6});
  const auto          a     = exposed_areas(chain);
  const auto          cap = [](double ri, double rj, double d) { // area of sphere i inside sphere j
    return 2 * kPi * ri * ri * (1 - (ri * ri + d * d - rj * rj) / (2 * ri * d));
  };
  EXPECT_NEAR(a[1], 4 * kPi - cap(1, 0.8, 1.5) - cap(1, 0.6, 1.2), 1e-11);
  EXPECT_NEAR(a[0], 4 * kPi * 0.64 - cap(0.8, 1, 1.5), 1e-12);
  // Nested caps on sphere 0: sphere 2 cuts inside the cap of sphere 1.
  const ClumpTemplate nest = make({{0, 0, 0}, {1.3, 0, 0}, {1.0, 0.05, 0}}, {1, 1, 0.2});
  EXPECT_NEAR(exposed_areas(nest)[0], 4 * kPi - cap(1, 1, 1.3), 1e-11);
  // Overlapping caps: a random body, every sphere.
  const ClumpTemplate t = random_ten(7);
  const auto          e = exposed_areas(t);
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(e[i], fibonacci_exposed(t, i, 400000), 2e-4 * 4 * kPi * t.radius[i] * t.radius[i])
        << "sphere " << i;
}

// The default integration of a ten-sphere body against a much finer grid: the reported
// relative_error bounds the actual error.
TEST(ClumpTemplate, TenSpheresAgainstFineGrid) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const ClumpTemplate   t     = random_ten(seed);
    const auto            start = std::chrono::steady_clock::now();
    const UnionProperties u     = union_properties(t);
    const double          s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("seed %u: default %.3f s, relative_error %.2e, volume %.8f\n", seed, s,
                u.relative_error, u.volume);
    EXPECT_FALSE(u.exact);
    EXPECT_LE(u.relative_error, UnionIntegration{}.tolerance);
    EXPECT_LT(s, 1.0);
    expect_frame(u);

    UnionIntegration fine;
    fine.tolerance          = 1e-9;
    fine.max_cells          = 4096;
    const UnionProperties f = union_properties_grid(t, fine);
    std::printf("seed %u: fine relative_error %.2e, volume %.8f, |dV|/V %.2e\n", seed,
                f.relative_error, f.volume, std::abs(u.volume - f.volume) / f.volume);
    EXPECT_LT(f.relative_error, 0.05 * u.relative_error);
    const double bound = 3 * u.relative_error;
    EXPECT_NEAR(u.volume, f.volume, bound * f.volume);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(u.principal[k], f.principal[k], bound * f.principal[k]);
    EXPECT_NEAR(norm(u.centroid - f.centroid), 0, bound * std::cbrt(f.volume));
    // The union is smaller than the sum of its spheres and larger than the largest.
    double sum = 0, largest = 0;
    for (double r : t.radius) {
      sum += sphere_volume(r);
      largest = std::max(largest, sphere_volume(r));
    }
    EXPECT_LT(u.volume, sum);
    EXPECT_GT(u.volume, largest);
    double total = 0;
    for (double a : u.exposed_area)
      total += a;
    EXPECT_NEAR(total, u.surface_area, 1e-12 * u.surface_area);
  }
}

TEST(ClumpTemplate, PrincipalFrameDiagonalisesTheTensor) {
  // Exact: an unequal pair on an oblique axis.
  const ClumpTemplate   t  = pair(1, 0.6, 1.1, {0.5, 0.7, -0.3}, normalized(Vec3{-1, 0.4, 2}));
  const UnionProperties u  = union_properties(t);
  const UnionProperties up = union_properties(to_principal_frame(t, u));
  EXPECT_NEAR(norm(up.centroid), 0, 1e-12);
  const auto m = inertia_tensor(up);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) {
        EXPECT_NEAR(m[a][b], 0, 1e-12 * max_principal(up));
      }
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(up.principal[k], u.principal[k], 1e-12 * max_principal(u));

  // Grid: the ten-sphere body, diagonal to its accuracy.
  const ClumpTemplate   r     = random_ten(4);
  const UnionProperties v     = union_properties(r);
  const ClumpTemplate   rp    = to_principal_frame(r, v);
  const UnionProperties vp    = union_properties(rp);
  const double          bound = 3 * std::max(v.relative_error, vp.relative_error);
  EXPECT_NEAR(norm(vp.centroid), 0, bound * std::cbrt(v.volume));
  const auto n = inertia_tensor(vp);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) {
        EXPECT_NEAR(n[a][b], 0, bound * max_principal(vp));
      }
  EXPECT_NEAR(vp.volume, v.volume, bound * v.volume);
  // The moved body keeps its shape: the descriptors do not change.
  // In the principal frame the principal axes are x, y, z: the same extents.
  UnionProperties frame    = v;
  frame.axes               = {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  const ShapeDescriptors s = shape_descriptors(r, v), sp = shape_descriptors(rp, frame);
  EXPECT_GE(s.length, s.width);
  EXPECT_GE(s.width, s.thickness);
  EXPECT_NEAR(sp.length, s.length, 1e-12 * s.length);
  EXPECT_NEAR(sp.thickness, s.thickness, 1e-12 * s.length);
  EXPECT_GT(s.sphericity, 0.5);
  EXPECT_LT(s.sphericity, 1);
}

TEST(ClumpTemplate, ShapeDescriptorsOfAPair) {
  // Two unit spheres 1 apart along z: L = 3, I = S = 2.
  const ClumpTemplate    t = pair(1, 1, 1, {}, {0, 0, 1});
  const UnionProperties  u = union_properties(t);
  const ShapeDescriptors s = shape_descriptors(t, u);
  EXPECT_NEAR(s.length, 3, 1e-12);
  EXPECT_NEAR(s.width, 2, 1e-12);
  EXPECT_NEAR(s.thickness, 2, 1e-12);
  EXPECT_NEAR(s.elongation, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.flatness, 1, 1e-12);
  EXPECT_NEAR(s.aspect, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.sphericity, std::cbrt(kPi) * std::pow(6 * u.volume, 2.0 / 3.0) / u.surface_area,
              1e-14);
  const ShapeDescriptors b = shape_descriptors({2, 3, 2}, u.volume, u.surface_area);
  EXPECT_EQ(b.length, 3);
  EXPECT_EQ(b.thickness, 2);
  EXPECT_NEAR(b.sphericity, s.sphericity, 1e-15);
}

TEST(ClumpTemplate, ScalingLaws) {
  const double f = 2.5e-4; // millimetre-sized template to a 0.25 mm particle
  for (const ClumpTemplate& t : {pair(1, 0.7, 1.2, {0.1, 0.2, 0.3}), random_ten(5)}) {
    const UnionProperties u  = union_properties(t);
    const UnionProperties us = union_properties(scaled(t, f));
    const UnionProperties su = scaled(u, f);
    // The grid scales with the body, so even the grid result scales to round-off.
    EXPECT_NEAR(us.volume, su.volume, 1e-10 * su.volume);
    EXPECT_NEAR(us.volume, u.volume * f * f * f, 1e-10 * su.volume);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(us.principal[k], u.principal[k] * std::pow(f, 5), 1e-10 * su.principal[k]);
    EXPECT_NEAR(norm(us.centroid - u.centroid * f), 0, 1e-10 * f);
    EXPECT_NEAR(us.surface_area, su.surface_area, 1e-10 * su.surface_area);
    EXPECT_NEAR(su.surface_area, u.surface_area * f * f, 1e-10 * su.surface_area);
    EXPECT_NEAR(us.equivalent_diameter(), u.equivalent_diameter() * f, 1e-10 * f);
    EXPECT_EQ(us.relative_error == 0, u.relative_error == 0);
    EXPECT_NEAR(us.relative_error, u.relative_error, 1e-6 * u.relative_error + 1e-300);
  }
  EXPECT_THROW((void)scaled(pair(1, 1, 1), -1), InputError);
}

TEST(ClumpTemplate, InvalidTemplatesAreRefused) {
  EXPECT_NE(message_of(make({}, {}, "empty")).find("'empty' has no sub-spheres"),
            std::string::npos);
  const std::string negative = message_of(make({{0, 0, 0}, {1, 0, 0}}, {1, -0.5}, "neg"));
  EXPECT_NE(negative.find("sub-sphere 1 has radius -0.5"), std::string::npos) << negative;
  EXPECT_NE(message_of(make({{0, 0, 0}}, {0}, "zero")).find("positive"), std::string::npos);
  EXPECT_NE(message_of(make({{NAN, 0, 0}}, {1})).find("non-finite centre"), std::string::npos);
  // Touching is not overlapping: d = r1 + r2.
  const std::string touch = message_of(make({{0, 0, 0}, {1.5, 0, 0}}, {1, 0.5}, "touch"));
  EXPECT_NE(touch.find("'touch' is not one connected body: sub-sphere 1"), std::string::npos)
      << touch;
  // A group of two apart from the rest, 0.5 from sub-sphere 1.
  const std::string apart =
      message_of(make({{0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {3.5, 0, 0}}, {1, 0.5, 1, 1}, "apart"));
  EXPECT_NE(apart.find("sub-sphere 2 (with 1 others in its group)"), std::string::npos) << apart;
  EXPECT_NE(apart.find("0.5 m from that of sub-sphere 1"), std::string::npos) << apart;
  EXPECT_THROW((void)union_properties(make({{0, 0, 0}, {3, 0, 0}}, {1, 1})), InputError);
  EXPECT_NO_THROW(validate_template(pair(1, 1, 1.999)));
}

TEST(TemplateFile, RoundTripAndErrors) {
  const ClumpTemplate t    = random_ten(9);
  const std::string   path = temp_path("clump_roundtrip");
  write_template_file(path, t, "ten spheres\nseed 9");
  const ClumpTemplate back = read_template_file(path);
  EXPECT_EQ(back.name, std::filesystem::path(path).stem().string());
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) { // %.17g: bit for bit
    EXPECT_EQ(back.center[i], t.center[i]);
    EXPECT_EQ(back.radius[i], t.radius[i]);
  }
  const ClumpTemplate mm = read_template_file(path, 1e-3);
  EXPECT_DOUBLE_EQ(mm.radius[3], t.radius[3] * 1e-3);
  std::filesystem::remove(path);

  // Commas, comments, blank lines and a trailing comment, as CLUMP and people write.
  const std::string csv = temp_path("clump_csv");
  {
    std::ofstream out(csv);
    out << "# from CLUMP\n\n0,0,0,1\n  1.2, 0 ,0, 0.8  # second\n";
  }
  const ClumpTemplate c = read_template_file(csv);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.center[1], (Vec3{1.2, 0, 0}));
  EXPECT_EQ(c.radius[1], 0.8);
  std::filesystem::remove(csv);

  const std::string bad = temp_path("clump_bad");
  for (const std::string line : {"1 2 3", "1 2 3 4 5", "1 2 x 4", "x,y,z,r", "0 0 0 -1"}) {
    {
      std::ofstream out(bad);
      out << "# header\n0 0 0 1\n" << line << "\n";
    }
    try {
      (void)read_template_file(bad);
      ADD_FAILURE() << "accepted '" << line << "'";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(bad + ":3:"), std::string::npos) << m;
      EXPECT_TRUE(m.find("x y z r") != std::string::npos || m.find("radius") != std::string::npos)
          << m;
    }
  }
  std::filesystem::remove(bad);
  EXPECT_THROW((void)read_template_file(bad), InputError); // missing
}
