#pragma once
/// @file output_file.hpp
/// @brief Writing result files so that a failure is reported and never leaves half a file.
///
/// A full disk or a vanished folder must stop a run with its cause (RunError), not let it end
/// with exit code 0 and the data gone. Whole files (summary.json, .pvd series, scripts) go to
/// `name.tmp` first and are renamed over the old one, so a reader sees the old or the new file,
/// never a partial one.

#include <filesystem>
#include <string>

namespace pulvis {

/// Writes `text` to `path` via `path.tmp` and a rename. Throws RunError naming the file and the
/// cause (cannot open, disk full, cannot rename).
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

/// Creates `dir` and its parents if needed; throws RunError if it cannot, or if a file of that
/// name is in the way.
void make_directories(const std::filesystem::path& dir);

} // namespace pulvis
