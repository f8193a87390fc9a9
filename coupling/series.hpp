#pragma once
/// @file series.hpp
/// @brief series.csv: one row per output time, one named column per quantity, flushed per row so
/// that a run that stops leaves everything written so far; a row that cannot be written (a full
/// disk) throws RunError.

#include <fstream>
#include <string>
#include <vector>

namespace pulvis::coupling {

class SeriesWriter {
public:
  SeriesWriter(const std::string& path, std::vector<std::string> columns);
  /// Appends a row; values in column order.
  void                                          row(const std::vector<double>& values);
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }

private:
  std::string              path_;
  std::ofstream            out_;
  std::vector<std::string> columns_;
};

} // namespace pulvis::coupling
