#pragma once
/// @file series.hpp
/// @brief series.csv: one row per output time, one named column per quantity, flushed per row so
/// that a run that stops leaves everything written so far; a row that cannot be written (a full
/// disk) throws RunError.

#include <fstream>
#include <string>
#include <vector>

namespace pulvis::app {

class SeriesWriter {
public:
  SeriesWriter(const std::string& path, std::vector<std::string> columns);
  /// Continues the file of a run restarted from a checkpoint: its first `keep_rows` rows (those
  /// written before the checkpoint) are kept, later ones (written by the run after it, before it
  /// died) are dropped. A missing file, or one with other columns, starts anew (logged).
  SeriesWriter(const std::string& path, std::vector<std::string> columns, std::size_t keep_rows);
  /// Appends a row; values in column order.
  void row(const std::vector<double>& values);
  /// Rows written to the file so far (kept ones included).
  [[nodiscard]] std::size_t                     rows() const { return rows_; }
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }

private:
  std::string              path_;
  std::ofstream            out_;
  std::vector<std::string> columns_;
  std::size_t              rows_ = 0;
};

} // namespace pulvis::app
