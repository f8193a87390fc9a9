#include "app/output/series.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <fstream>

namespace pulvis::app {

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

SeriesWriter::SeriesWriter(const std::string& path, std::vector<std::string> columns,
                           std::size_t keep_rows)
    : path_(path), columns_(std::move(columns)) {
  std::string header;
  for (std::size_t k = 0; k < columns_.size(); ++k)
    header += (k ? "," : "") + columns_[k];
  std::vector<std::string> kept;
  std::ifstream            in(path);
  std::string              line;
  if (in && std::getline(in, line) && line == header) {
    while (kept.size() < keep_rows && std::getline(in, line))
      kept.push_back(line);
    if (kept.size() < keep_rows)
      log_warn("{}: {} of the {} rows before the checkpoint are there; continuing after them", path,
               kept.size(), keep_rows);
  } else {
    log_warn("{}: {}; the continued run's rows start a new file", path,
             in ? "written with other columns" : "not there");
  }
  in.close();
  out_.open(path, std::ios::trunc);
  out_ << header << '\n';
  for (const auto& k : kept)
    out_ << k << '\n';
  rows_ = kept.size();
  out_.flush();
  if (!out_)
    throw RunError(fmt::format("{}: cannot write", path));
}

void SeriesWriter::row(const std::vector<double>& values) {
  PULVIS_ASSERT(values.size() == columns_.size(), "series row has {} values for {} columns",
                values.size(), columns_.size());
  for (std::size_t k = 0; k < values.size(); ++k)
    out_ << (k ? "," : "") << fmt::format("{:.10g}", values[k]);
  out_ << '\n';
  out_.flush();
  ++rows_;
  if (!out_)
    throw RunError(fmt::format("{}: writing a row failed (disk full?)", path_));
}

} // namespace pulvis::app
