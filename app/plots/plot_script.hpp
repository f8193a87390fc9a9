#pragma once
/// @file plot_script.hpp
/// @brief Pictures drawn by an embedded Python script (matplotlib from Debian): the script is
/// written beside the output so that a user can rerun it, then run with the system's Python.

#include <filesystem>
#include <string>

namespace pulvis::app {

/// Writes `text` to `script` and runs `python3 script dir`, its messages into `<script>.log`.
/// Returns false, with a warning naming `what`, the log and how to rerun it, if it fails (no
/// Python, no matplotlib); throws RunError if the script cannot be written.
bool run_plot_script(const char* text, const std::filesystem::path& script,
                     const std::filesystem::path& dir, const std::string& what);

} // namespace pulvis::app
