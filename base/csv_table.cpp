/// @file csv_table.cpp
/// @brief Reading and checking a comma-separated data file with a header.
#include "base/csv_table.hpp"

#include "base/error.hpp"
#include "base/number_text.hpp"

#include <algorithm>
#include <fstream>

namespace pulvis {

namespace {
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t              start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string       cell = line.substr(start, comma == std::string::npos ? comma : comma - start);
    cell.erase(0, cell.find_first_not_of(" \t"));
    cell.erase(cell.find_last_not_of(" \t\r") + 1);
    out.push_back(std::move(cell));
    if (comma == std::string::npos)
      return out;
    start = comma + 1;
  }
}

bool skipped(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}
} // namespace

CsvTable CsvTable::read(const std::string& path, std::string_view what) {
  std::ifstream in(path);
  if (!in)
    throw InputError(fmt::format("{}: cannot open the {}", path, what));
  CsvTable t;
  t.path_ = path;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (skipped(line))
      continue;
    auto cells = split_fields(line);
    if (t.columns_.empty()) {
      t.header_line_ = line_no;
      for (std::size_t k = 0; k < cells.size(); ++k) {
        PULVIS_INPUT_CHECK(!cells[k].empty(), "{}:{}: column {} of the header has no name", path,
                           line_no, k + 1);
        PULVIS_INPUT_CHECK(std::find(cells.begin(), cells.begin() + long(k), cells[k]) ==
                               cells.begin() + long(k),
                           "{}:{}: the header names column '{}' twice", path, line_no, cells[k]);
      }
      t.columns_ = std::move(cells);
      continue;
    }
    PULVIS_INPUT_CHECK(cells.size() == t.columns_.size(),
                       "{}:{}: expected {} fields as in the header (line {}), got {}", path,
                       line_no, t.columns_.size(), t.header_line_, cells.size());
    t.rows_.push_back({line_no, std::move(cells)});
  }
  PULVIS_INPUT_CHECK(!in.bad(), "{}: read error", path);
  PULVIS_INPUT_CHECK(!t.columns_.empty(), "{}: the {} is empty (it needs a header row)", path,
                     what);
  return t;
}

int CsvTable::column(std::string_view name) const {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  return it == columns_.end() ? -1 : int(it - columns_.begin());
}

double CsvTable::number(const Row& row, int col) const {
  const auto v = parse_number(row.cells.at(std::size_t(col)));
  if (!v)
    fail(row, fmt::format("column '{}' = '{}' is not a finite number", columns_[std::size_t(col)],
                          row.cells[std::size_t(col)]));
  return *v;
}

void CsvTable::fail(const Row& row, const std::string& message) const {
  throw InputError(fmt::format("{}:{}: {}", path_, row.line, message));
}

} // namespace pulvis
