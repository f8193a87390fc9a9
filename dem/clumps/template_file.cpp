/// @file template_file.cpp
/// @brief Reading and writing `x y z r` multisphere template files.
#include "dem/clumps/template_file.hpp"

#include "base/error.hpp"
#include "base/number_text.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace pulvis::dem {

namespace {

/// The numbers of a line split at white space and commas; false if a field is not a number.
bool parse_numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    const char ch = line[i];
    if (ch == ',' || ch == ' ' || ch == '\t' || ch == '\r') {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < line.size() && line[j] != ',' && line[j] != ' ' && line[j] != '\t' &&
           line[j] != '\r')
      ++j;
    const auto v = parse_number(std::string_view(line).substr(i, j - i));
    if (!v)
      return false;
    out.push_back(*v);
    i = j;
  }
  return true;
}

} // namespace

ClumpTemplate read_template_file(const std::string& path, double scale) {
  PULVIS_INPUT_CHECK(std::isfinite(scale) && scale > 0,
                     "{}: clump template scale {} must be positive and finite", path, scale);
  std::ifstream in(path);
  PULVIS_INPUT_CHECK(in.good(), "cannot open clump template file '{}'", path);
  ClumpTemplate t;
  t.name = std::filesystem::path(path).stem().string();
  std::string         line;
  std::vector<double> v;
  std::vector<int>    lines; // of each sub-sphere
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string body = line.substr(0, line.find('#'));
    const bool        ok   = parse_numbers(body, v);
    if (ok && v.empty())
      continue; // blank or comment
    PULVIS_INPUT_CHECK(ok && v.size() == 4,
                       "{}:{}: expected one sub-sphere as four numbers 'x y z r' (separated by "
                       "spaces or commas), got '{}'",
                       path, number, line);
    PULVIS_INPUT_CHECK(v[3] > 0, "{}:{}: the radius {} must be positive", path, number, v[3]);
    t.center.push_back(Vec3{v[0], v[1], v[2]} * scale);
    t.radius.push_back(v[3] * scale);
    lines.push_back(number);
  }
  PULVIS_INPUT_CHECK(!in.bad(), "{}: read error", path);
  PULVIS_INPUT_CHECK(t.size() > 0, "{}: no sub-spheres (expected lines 'x y z r')", path);
  try {
    validate_template(t, &lines);
  } catch (const InputError& e) { // name the file; sub-spheres count from 0 in file order
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  return t;
}

void write_template_file(const std::string& path, const ClumpTemplate& t,
                         const std::string& header_comment) {
  std::ofstream out(path);
  PULVIS_CHECK(out.good(), "cannot write clump template file '{}'", path);
  std::istringstream header(header_comment);
  std::string        line;
  while (std::getline(header, line))
    out << "# " << line << '\n';
  out << "# x y z r\n";
  char buf[128];
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g\n", t.center[i].x, t.center[i].y,
                  t.center[i].z, t.radius[i]);
    out << buf;
  }
  out.close();
  PULVIS_CHECK(!out.fail(), "cannot write clump template file '{}'", path);
}

} // namespace pulvis::dem
