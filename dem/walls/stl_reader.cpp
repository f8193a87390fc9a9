/// @file stl_reader.cpp
/// @brief MeshGeometry::from_stl: binary and ASCII STL into a merged, clean triangle mesh.
///
/// Binary STL: an 80-byte header (free text; many exporters start it with "solid"), a
/// little-endian uint32 triangle count n, then n records of 50 bytes: normal and three corners as
/// 12 little-endian float32, and a uint16 attribute. A file is taken as binary exactly when its
/// size is 84 + 50 n; otherwise it must be ASCII:
///   solid [name] / facet normal nx ny nz / outer loop / vertex x y z (three times) / endloop /
///   endfacet ... / endsolid [name]
/// (keywords case-insensitive, any whitespace between tokens, several solids allowed). Stored
/// normals are ignored: the contact model does not depend on the orientation of the triangles.
///
/// The corners are scaled and offset, then merged: corners within 1e-8 of the bounding-box
/// diagonal in every coordinate become one vertex (identical corners always do). Triangles left
/// with a repeated vertex or with an area below 1e-10 of their longest edge squared (collinear to
/// round-off) are dropped, and vertices no triangle uses are removed.

#include "dem/walls/mesh_geometry.hpp"

#include "base/error.hpp"
#include "base/number_text.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <unordered_map>

namespace pulvis::dem {

namespace {

/// Three corners per facet, as read (scaled and offset).
using Soup = std::vector<std::array<Vec3, 3>>;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(fmt::format("STL file '{}': {}", path, what));
}

std::string read_all(const std::string& path) {
  std::error_code ec;
  const auto      st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st))
    fail(path, "cannot be read: no such file");
  if (std::filesystem::is_directory(st))
    fail(path, "is a directory, not an STL file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    fail(path, fmt::format("cannot be opened: {}", std::strerror(errno)));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    fail(path, "read error");
  return data;
}

std::uint32_t load_u32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool is_space(char ch) {
  return std::isspace(static_cast<unsigned char>(ch)) != 0;
}

/// True if the text (after an optional UTF-8 byte-order mark and white space) starts with the
/// keyword "solid" and contains no NUL byte (binary data nearly always does).
bool looks_ascii(std::string_view data) {
  if (data.find('\0') != std::string_view::npos)
    return false;
  if (data.starts_with("\xEF\xBB\xBF"))
    data.remove_prefix(3);
  std::size_t p = 0;
  while (p < data.size() && is_space(data[p]))
    ++p;
  data.remove_prefix(p);
  return data.size() >= 5 && iequals(data.substr(0, 5), "solid") &&
         (data.size() == 5 || is_space(data[5]));
}

Soup read_binary(const std::string& path, std::string_view data, double scale, const Vec3& offset) {
  const auto*         bytes = reinterpret_cast<const unsigned char*>(data.data());
  const std::uint32_t n     = load_u32(bytes + 80);
  if (n == 0)
    fail(path, "binary STL declares no triangles");
  Soup soup(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const unsigned char* rec = bytes + 84 + 50 * std::size_t(t) + 12; // skip the normal
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) {
        const float x = std::bit_cast<float>(load_u32(rec + 12 * v + 4 * k));
        if (!std::isfinite(x))
          fail(path, fmt::format("binary STL triangle {} has a non-finite coordinate", t + 1));
        soup[t][v][k] = double(x) * scale + offset[k];
      }
  }
  return soup;
}

/// Whitespace-separated tokens of an ASCII STL, with the line each starts on.
class AsciiReader {
public:
  AsciiReader(const std::string& path, std::string_view text) : path_(path), text_(text) {
    if (text_.starts_with("\xEF\xBB\xBF"))
      pos_ = 3;
  }

  /// The next token; empty at the end of the file.
  std::string_view next() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n')
        ++line_;
      ++pos_;
    }
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_]))
      ++pos_;
    return text_.substr(begin, pos_ - begin);
  }
  /// Skips the rest of the current line (the free-text name after solid / endsolid).
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n')
      ++pos_;
  }
  [[noreturn]] void error(const std::string& what) const {
    fail(path_, fmt::format("line {}: {}", line_, what));
  }
  /// Quoted token for messages (cut short, since it may be anything).
  static std::string shown(std::string_view tok) {
    if (tok.empty())
      return "the end of the file";
    std::string s(tok.substr(0, 40));
    for (char& ch : s)
      if (!std::isprint(static_cast<unsigned char>(ch)))
        ch = '?';
    return fmt::format("'{}{}'", s, tok.size() > 40 ? "..." : "");
  }
  void expect(std::string_view keyword) {
    const std::string_view tok = next();
    if (!iequals(tok, keyword))
      error(fmt::format("expected '{}', found {}", keyword, shown(tok)));
  }
  double number() {
    std::string_view tok = next();
    if (tok.empty())
      error("expected a number, found the end of the file");
    const auto x = parse_number(tok);
    if (!x)
      error(fmt::format("expected a finite number, found {}", shown(tok)));
    return *x;
  }

private:
  const std::string& path_;
  std::string_view   text_;
  std::size_t        pos_  = 0;
  int                line_ = 1;
};

Soup read_ascii(const std::string& path, std::string_view text, double scale, const Vec3& offset) {
  AsciiReader in(path, text);
  Soup        soup;
  for (std::string_view tok = in.next(); !tok.empty(); tok = in.next()) {
    if (!iequals(tok, "solid"))
      in.error(fmt::format("expected 'solid', found {}", AsciiReader::shown(tok)));
    in.skip_line();
    for (;;) {
      tok = in.next();
      if (iequals(tok, "endsolid")) {
        in.skip_line();
        break;
      }
      if (tok.empty())
        in.error("the file ends before 'endsolid' (truncated?)");
      if (!iequals(tok, "facet"))
        in.error(fmt::format("expected 'facet' or 'endsolid', found {}", AsciiReader::shown(tok)));
      in.expect("normal");
      for (int k = 0; k < 3; ++k)
        in.number();
      in.expect("outer");
      in.expect("loop");
      std::array<Vec3, 3> corners;
      for (auto& p : corners) {
        in.expect("vertex");
        for (int k = 0; k < 3; ++k)
          p[k] = in.number() * scale + offset[k];
      }
      in.expect("endloop");
      in.expect("endfacet");
      soup.push_back(corners);
    }
  }
  if (soup.empty())
    fail(path, "ASCII STL contains no triangles");
  return soup;
}

struct CellKey {
  std::int64_t x, y, z;
  bool         operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = std::uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= std::uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= std::uint64_t(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return std::size_t(h);
  }
};

/// Merges the corners into vertices and drops degenerate triangles (see the file comment).
MeshGeometry build_mesh(const std::string& path, const Soup& soup) {
  Vec3 lo = soup[0][0], hi = lo;
  for (const auto& t : soup)
    for (const auto& p : t)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
  const double tol = 1e-8 * norm(hi - lo);
  if (!(tol > 0))
    fail(path, "all corners coincide: the mesh has no area");

  // Corners within tol per coordinate of a vertex merge into it. Cells of size tol hold at most
  // one vertex each (two points in one cell are closer than tol), so a corner is compared with
  // the vertices of its own and the 26 neighbouring cells.
  std::unordered_map<CellKey, std::uint32_t, CellHash> cells;
  std::vector<Vec3>                                    vertices;
  auto                                                 key_of = [&](const Vec3& p) {
    return CellKey{std::int64_t(std::floor((p.x - lo.x) / tol)),
                   std::int64_t(std::floor((p.y - lo.y) / tol)),
                   std::int64_t(std::floor((p.z - lo.z) / tol))};
  };
  auto vertex_of = [&](const Vec3& p) -> std::uint32_t {
    const CellKey k = key_of(p);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == cells.end())
            continue;
          const Vec3& v = vertices[it->second];
          if (std::abs(v.x - p.x) <= tol && std::abs(v.y - p.y) <= tol &&
              std::abs(v.z - p.z) <= tol)
            return it->second;
        }
    const auto idx = std::uint32_t(vertices.size());
    vertices.push_back(p);
    cells.emplace(k, idx);
    return idx;
  };

  std::vector<std::array<std::uint32_t, 3>> triangles;
  triangles.reserve(soup.size());
  for (const auto& t : soup) {
    const std::array<std::uint32_t, 3> idx{vertex_of(t[0]), vertex_of(t[1]), vertex_of(t[2])};
    if (idx[0] == idx[1] || idx[1] == idx[2] || idx[0] == idx[2])
      continue;
    const Vec3 & a = vertices[idx[0]], &b = vertices[idx[1]], &c = vertices[idx[2]];
    const double longest2 = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
    if (norm(cross(b - a, c - a)) <= 2e-10 * longest2)
      continue;
    triangles.push_back(idx);
  }
  if (triangles.empty())
    fail(path, fmt::format("none of its {} triangles has a non-zero area", soup.size()));

  // Keep only the vertices in use, numbered in order of first use.
  constexpr auto             kUnused = std::uint32_t(-1);
  std::vector<std::uint32_t> renumber(vertices.size(), kUnused);
  std::vector<Vec3>          used;
  for (auto& t : triangles)
    for (auto& v : t) {
      if (renumber[v] == kUnused) {
        renumber[v] = std::uint32_t(used.size());
        used.push_back(vertices[v]);
      }
      v = renumber[v];
    }
  return MeshGeometry(std::move(used), std::move(triangles));
}

} // namespace

MeshGeometry MeshGeometry::from_stl(const std::string& path, double scale, Vec3 offset) {
  if (!(std::isfinite(scale) && scale > 0))
    fail(path, fmt::format("the scale must be positive and finite, got {}", scale));
  if (!std::isfinite(offset.x + offset.y + offset.z))
    fail(path, "the offset is not finite");
  const std::string data = read_all(path);
  if (data.empty())
    fail(path, "is empty");
  if (data.size() >= 84) {
    const std::uint64_t n = load_u32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
    if (data.size() == 84 + 50 * n)
      return build_mesh(path, read_binary(path, data, scale, offset));
    if (!looks_ascii(data))
      fail(path, fmt::format("is not ASCII STL (no leading 'solid' keyword, or binary bytes) and "
                             "not a valid binary STL: its header declares {} triangles, which "
                             "take {} bytes, but the file has {} bytes (truncated or corrupt)",
                             n, 84 + 50 * n, data.size()));
  } else if (!looks_ascii(data)) {
    fail(path, fmt::format("is not ASCII STL (no leading 'solid' keyword, or binary bytes) and "
                           "too short for binary STL ({} bytes, the header alone takes 84)",
                           data.size()));
  }
  return build_mesh(path, read_ascii(path, data, scale, offset));
}

} // namespace pulvis::dem
