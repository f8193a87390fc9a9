// STL input: ASCII and binary files written at test time and read back (triangle and vertex
// counts after merging, scale and offset, bounding box, degenerate triangles dropped), and the
// errors on malformed, truncated, empty or missing files.
#include "dem/walls/mesh_geometry.hpp"
#include "dem/walls/wall_geometry.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

using Facet = std::array<Vec3, 3>;

/// The unit cube [0, 1]^3 as 12 outward-wound facets (the box triangulation of the walls).
std::vector<Facet> unit_cube() {
  std::vector<Vec3>                         pts;
  std::vector<std::array<std::uint32_t, 3>> tris;
  wall_surface(BoxGeometry{{0, 0, 0}, {1, 1, 1}}, pts, tris);
  std::vector<Facet> out;
  for (const auto& t : tris)
    out.push_back({pts[t[0]], pts[t[1]], pts[t[2]]});
  return out;
}

Vec3 facet_normal(const Facet& f) {
  return normalized(cross(f[1] - f[0], f[2] - f[0]));
}

std::string ascii_stl(const std::vector<Facet>& facets, const std::string& name = "cube") {
  std::string s = "solid " + name + "\n";
  for (const auto& f : facets) {
    const Vec3 n = facet_normal(f);
    s += fmt::format("  facet normal {:e} {:e} {:e}\n    outer loop\n", n.x, n.y, n.z);
    for (const auto& p : f)
      s += fmt::format("      vertex {:.17g} {:.17g} {:.17g}\n", p.x, p.y, p.z);
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid " + name + "\n";
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k)
    s.push_back(char((v >> (8 * k)) & 0xFF));
}
void put_f32(std::string& s, double v) {
  put_u32(s, std::bit_cast<std::uint32_t>(float(v)));
}

std::string binary_stl(const std::vector<Facet>& facets, const std::string& header) {
  std::string s = header.substr(0, 80);
  s.resize(80, ' ');
  put_u32(s, std::uint32_t(facets.size()));
  for (const auto& f : facets) {
    const Vec3 n = facet_normal(f);
    for (int k = 0; k < 3; ++k)
      put_f32(s, n[k]);
    for (const auto& p : f)
      for (int k = 0; k < 3; ++k)
        put_f32(s, p[k]);
    s.push_back('\0');
    s.push_back('\0');
  }
  return s;
}

class StlReader : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_             = std::filesystem::temp_directory_path() /
           fmt::format("pulvis_stl_{}_{}", ::getpid(), info->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& content) const {
    const auto    path = (dir_ / name).string();
    std::ofstream out(path, std::ios::binary);
    out << content;
    return path;
  }

  /// Reading `path` must throw InputError whose message names the file and contains `what`.
  static void expect_input_error(const std::string& path, const std::string& what) {
    try {
      (void)MeshGeometry::from_stl(path);
      ADD_FAILURE() << "no error reading " << path;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
    }
  }

  std::filesystem::path dir_;
};

void expect_unit_cube(const MeshGeometry& m, double scale = 1, Vec3 offset = {}) {
  EXPECT_EQ(m.triangles().size(), 12u);
  EXPECT_EQ(m.vertices().size(), 8u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(m.lower()[k], offset[k]);
    EXPECT_DOUBLE_EQ(m.upper()[k], offset[k] + scale);
  }
  // Every vertex is a corner of the scaled cube, each corner once.
  std::array<int, 8> seen{};
  for (const auto& v : m.vertices()) {
    int code = 0;
    for (int k = 0; k < 3; ++k) {
      const double u = (v[k] - offset[k]) / scale;
      EXPECT_TRUE(std::abs(u) < 1e-12 || std::abs(u - 1) < 1e-12) << u;
      code |= (u > 0.5) << k;
    }
    ++seen[code];
  }
  for (int s : seen)
    EXPECT_EQ(s, 1);
  // Each vertex is used by 4 to 6 triangles of a closed cube (12 x 3 = 36 corners).
  std::vector<int> use(m.vertices().size(), 0);
  for (const auto& t : m.triangles())
    for (auto i : t)
      ++use.at(i);
  int total = 0;
  for (int u : use) {
    EXPECT_GE(u, 3);
    total += u;
  }
  EXPECT_EQ(total, 36);
}

} // namespace

TEST_F(StlReader, AsciiCube) {
  expect_unit_cube(MeshGeometry::from_stl(write("cube.stl", ascii_stl(unit_cube()))));
}

TEST_F(StlReader, BinaryCube) {
  const auto m = MeshGeometry::from_stl(write("cube.stl", binary_stl(unit_cube(), "binary cube")));
  expect_unit_cube(m);
}

TEST_F(StlReader, BinaryWhoseHeaderStartsWithSolid) {
  // Many exporters write "solid <name>" into the binary header; the size decides.
  const std::string data = binary_stl(unit_cube(), "solid cube exported as binary");
  ASSERT_EQ(data.size(), 84u + 50u * 12u);
  expect_unit_cube(MeshGeometry::from_stl(write("cube.stl", data)));
}

TEST_F(StlReader, ScaleAndOffset) {
  const Vec3 offset{1.5, -2.0, 0.25};
  for (const std::string& content :
       {ascii_stl(unit_cube()), binary_stl(unit_cube(), "solid scaled")}) {
    // Millimetres to metres, moved.
    const auto m = MeshGeometry::from_stl(write("mm.stl", content), 1e-3, offset);
    expect_unit_cube(m, 1e-3, offset);
  }
}

TEST_F(StlReader, AsciiFormattingVariants) {
  // Upper-case keywords, CRLF line ends, tabs, blank lines, '+' signs, exponents, a name with
  // spaces, no name after endsolid, and two solids in one file.
  const auto  cube = unit_cube();
  std::string s    = "SOLID my part, rev 2\r\n\r\n";
  for (std::size_t t = 0; t < 6; ++t) {
    s += "FACET NORMAL 0 0 0\r\n\tOUTER LOOP\r\n";
    for (const auto& p : cube[t])
      s += fmt::format("\tVERTEX\t+{:e}  {:E} {}\r\n", p.x, p.y, p.z == 0 ? "0" : "1.0e+00");
    s += "\tENDLOOP\r\nENDFACET\r\n";
  }
  s += "ENDSOLID\r\nsolid second\n";
  for (std::size_t t = 6; t < 12; ++t) {
    s += "facet normal 0 0 1 outer loop";
    for (const auto& p : cube[t])
      s += fmt::format(" vertex {} {} {}", p.x, p.y, p.z);
    s += " endloop endfacet\n";
  }
  s += "endsolid second";
  expect_unit_cube(MeshGeometry::from_stl(write("variants.stl", s)));
}

TEST_F(StlReader, NearlyCoincidentCornersMerge) {
  // The same corner written with a relative difference of 1e-13 is one vertex.
  auto cube = unit_cube();
  for (std::size_t t = 0; t < cube.size(); t += 2)
    for (auto& p : cube[t])
      if (p == Vec3(1, 1, 1))
        p = Vec3(1 + 1e-13, 1 - 1e-13, 1);
  cube[0][0].x += 1e-14; // corner (0,0,0) of the first facet
  const auto m = MeshGeometry::from_stl(write("near.stl", ascii_stl(cube)));
  EXPECT_EQ(m.vertices().size(), 8u);
  EXPECT_EQ(m.triangles().size(), 12u);
}

TEST_F(StlReader, DistinctCloseVerticesStayApart) {
  // A vertex 1e-6 of the size away from another is a different vertex.
  auto cube = unit_cube();
  cube.push_back({Vec3(0.5, 0.5, 1), Vec3(0.5 + 1e-6, 0.5, 1), Vec3(0.5, 0.6, 1.1)});
  const auto m = MeshGeometry::from_stl(write("close.stl", ascii_stl(cube)));
  EXPECT_EQ(m.vertices().size(), 11u);
  EXPECT_EQ(m.triangles().size(), 13u);
}

TEST_F(StlReader, DegenerateTrianglesDropped) {
  auto cube = unit_cube();
  cube.push_back({Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 1, 1)});       // repeated corner
  cube.push_back({Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5), Vec3(1, 1, 1)}); // collinear
  cube.push_back({Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0)});       // a point
  for (const std::string& content : {ascii_stl(cube), binary_stl(cube, "solid degenerate")}) {
    const auto m = MeshGeometry::from_stl(write("degenerate.stl", content));
    // The collinear facet's middle point is no cube corner: unused vertices are removed too.
    expect_unit_cube(m);
  }
}

TEST_F(StlReader, ReadMeshTouchesLikeTheBox) {
  // The cube read from binary STL, scaled, acts as the box it is.
  const auto m = MeshGeometry::from_stl(write("cube.stl", binary_stl(unit_cube(), "solid")), 2.0,
                                        {-1, -1, -1});
  const BoxGeometry box{{-1, -1, -1}, {1, 1, 1}};
  for (const Vec3 c : {Vec3(0.2, 0.3, 1.05), Vec3(1.03, 1.04, 0.1), Vec3(-1.02, -1.03, -1.04)}) {
    WallContact a[kMaxWallContacts], b[kMaxWallContacts];
    ASSERT_EQ(contacts(m, c, 0.1, a), 1);
    ASSERT_EQ(contacts(box, c, 0.1, b), 1);
    EXPECT_NEAR(a[0].overlap, b[0].overlap, 1e-14);
    EXPECT_NEAR(norm(a[0].normal - b[0].normal), 0, 1e-12);
  }
}

TEST_F(StlReader, TruncatedBinaryThrows) {
  for (const std::string header : {"solid cube", "binary cube"}) {
    std::string data = binary_stl(unit_cube(), header);
    data.resize(data.size() - 17);
    expect_input_error(write("truncated.stl", data), "truncated");
  }
  // Cut inside the header.
  expect_input_error(write("header_only.stl", binary_stl(unit_cube(), "binary").substr(0, 60)),
                     "too short");
  // Cut right after the header: 12 triangles declared, none present.
  expect_input_error(write("header.stl", binary_stl(unit_cube(), "solid x").substr(0, 84)),
                     "declares 12 triangles");
}

TEST_F(StlReader, BinaryWithoutTrianglesThrows) {
  expect_input_error(write("none.stl", binary_stl({}, "solid nothing")), "no triangles");
}

TEST_F(StlReader, BadAsciiKeywordThrowsWithLine) {
  std::string s = ascii_stl(unit_cube());
  // Line 3 is the first "outer loop".
  const auto at = s.find("outer loop");
  s.replace(at, 10, "outer lop");
  expect_input_error(write("keyword.stl", s), "line 3: expected 'loop', found 'lop'");
}

TEST_F(StlReader, BadAsciiNumberThrowsWithLine) {
  std::string s  = ascii_stl(unit_cube());
  std::size_t at = 0;
  for (int k = 0; k < 4; ++k)
    at = s.find("vertex", at + 1); // lines 4, 5, 6, 11
  s.replace(at, 6, "vertex 1.0.0");
  expect_input_error(write("number.stl", s), "line 11: expected a finite number, found '1.0.0'");
}

TEST_F(StlReader, TruncatedAsciiThrows) {
  const std::string s = ascii_stl(unit_cube());
  expect_input_error(write("cut.stl", s.substr(0, s.size() / 2)), "line ");
  expect_input_error(write("noend.stl", s.substr(0, s.find("endsolid"))), "before 'endsolid'");
}

TEST_F(StlReader, OtherMalformedInputsThrow) {
  expect_input_error(write("empty.stl", ""), "is empty");
  expect_input_error(write("blank.stl", "   \n \n"), "not ASCII STL");
  expect_input_error(write("solid_only.stl", "solid nothing\nendsolid nothing\n"), "no triangles");
  expect_input_error(write("text.stl", "hello world, this is not an STL file\n"), "not ASCII STL");
  std::string junk = ascii_stl(unit_cube()) + "garbage\n";
  expect_input_error(write("junk.stl", junk), "expected 'solid', found 'garbage'");
  expect_input_error(write("flat.stl", ascii_stl({{Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)}})),
                     "non-zero area");
  expect_input_error(write("nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\n"
                                      "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n"),
                     "line 4: expected a finite number, found 'nan'");
}

TEST_F(StlReader, MissingOrUnreadableFileThrows) {
  expect_input_error((dir_ / "does_not_exist.stl").string(), "no such file");
  expect_input_error(dir_.string(), "is a directory");
}

TEST_F(StlReader, BadScaleThrows) {
  const auto path = write("cube.stl", ascii_stl(unit_cube()));
  EXPECT_THROW((void)MeshGeometry::from_stl(path, 0.0), InputError);
  EXPECT_THROW((void)MeshGeometry::from_stl(path, -1.0), InputError);
}
