#pragma once
/// @file template_file.hpp
/// @brief Multisphere templates as plain text: one sub-sphere per line, `x y z r`.
///
/// The format is that of the sphere lists the CLUMP library writes (Angelidakis et al.,
/// SoftwareX 15 (2021) 100735): four numbers per line, separated by white space or commas, in
/// any length unit (`scale` converts to metres). `#` starts a comment that runs to the end of the
/// line; blank lines are ignored.

#include "dem/clumps/clump_template.hpp"

#include <string>

namespace pulvis::dem {

/// Reads a template; its name is the file's stem. Coordinates and radii are multiplied by
/// `scale`. Throws InputError naming the file and line of anything but four numbers, of a radius
/// that is not positive, of an unreadable file; then `validate_template` checks the body.
[[nodiscard]] ClumpTemplate read_template_file(const std::string& path, double scale = 1);

/// Writes a template that `read_template_file` reads back bit for bit (%.17g): the lines of
/// `header_comment` as `#` comments, a `# x y z r` line, then one line per sub-sphere. Throws
/// pulvis::Error if the file cannot be written.
void write_template_file(const std::string& path, const ClumpTemplate& t,
                         const std::string& header_comment);

} // namespace pulvis::dem
