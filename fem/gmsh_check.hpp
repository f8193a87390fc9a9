#pragma once
/// @file gmsh_check.hpp
/// @brief Checking a Gmsh .msh file line by line before deal.II reads it.
///
/// deal.II's GridIn::read_msh trusts its input: a node list shorter than announced, a number
/// with a unit typed after it or an element naming a node that does not exist give a message
/// without a line, a stack trace, or a crash. This pass reads the ASCII formats deal.II reads
/// (MSH 2.x and 4.1) and refuses, with "file:line: what", everything that is not a well-formed
/// mesh: binary files (save as ASCII), unknown versions, sections left open, counts that do not
/// match, numbers that are not finite, unknown element types, elements naming missing nodes,
/// degenerate elements (all nodes on one plane or point), and, with MSH 2, volume cells whose
/// physical tag names no material.

#include <filesystem>
#include <set>

namespace pulvis::fem {

/// Throws InputError at the first fault of `file`. `physical_tags`: the tags the scene maps to
/// materials (checked on the volume cells of MSH 2 files, whose elements carry them).
void check_gmsh_file(const std::filesystem::path& file, const std::set<int>& physical_tags);

} // namespace pulvis::fem
