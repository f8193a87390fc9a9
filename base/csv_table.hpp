#pragma once
/// @file csv_table.hpp
/// @brief A comma-separated data file with a header row (particle and body files).
///
/// Read once and checked as a whole before any value is used: the header names each column
/// once; every row has exactly the header's number of fields; lines that are blank or start
/// with '#' are skipped. Values are read strictly (base/number_text.hpp) when asked for, and
/// every complaint names the file, the line and the column.

#include <string>
#include <string_view>
#include <vector>

namespace pulvis {

class CsvTable {
public:
  struct Row {
    int                      line = 0; ///< 1-based line in the file
    std::vector<std::string> cells;    ///< trimmed fields, one per column
  };

  /// Reads and checks `path`; `what` names the kind of file in messages ("particle file").
  /// Throws InputError if the file cannot be read, has no header, names a column twice, or has
  /// a row whose field count differs from the header's.
  static CsvTable read(const std::string& path, std::string_view what);

  [[nodiscard]] const std::string&              path() const { return path_; }
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  [[nodiscard]] const std::vector<Row>&         rows() const { return rows_; }
  [[nodiscard]] int                             header_line() const { return header_line_; }

  /// Index of a column, or -1 when the header lacks it.
  [[nodiscard]] int column(std::string_view name) const;
  /// The value of column `col` of `row` as a finite number; throws InputError
  /// "path:line: column 'x' = '1.9e-3mm' is not a finite number" otherwise.
  [[nodiscard]] double number(const Row& row, int col) const;
  /// Throws InputError "path:line: message" for a row whose values are wrong together.
  [[noreturn]] void fail(const Row& row, const std::string& message) const;

private:
  std::string              path_;
  std::vector<std::string> columns_;
  std::vector<Row>         rows_;
  int                      header_line_ = 0;
};

} // namespace pulvis
