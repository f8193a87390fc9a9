#include "coupling/series.hpp"

#include "base/error.hpp"

namespace pulvis::coupling {

SeriesWriter::SeriesWriter(const std::string& path, std::vector<std::string> columns)
    : path_(path), out_(path), columns_(std::move(columns)) {
  if (!out_)
    throw RunError(fmt::format("{}: cannot write", path));
  for (std::size_t k = 0; k < columns_.size(); ++k)
    out_ << (k ? "," : "") << columns_[k];
  out_ << '\n';
  out_.flush();
  if (!out_)
    throw RunError(fmt::format("{}: writing a row failed (disk full?)", path_));
}

void SeriesWriter::row(const std::vector<double>& values) {
  PULVIS_ASSERT(values.size() == columns_.size(), "series row has {} values for {} columns",
                values.size(), columns_.size());
  for (std::size_t k = 0; k < values.size(); ++k)
    out_ << (k ? "," : "") << fmt::format("{:.10g}", values[k]);
  out_ << '\n';
  out_.flush();
  if (!out_)
    throw RunError(fmt::format("{}: writing a row failed (disk full?)", path_));
}

} // namespace pulvis::coupling
