#pragma once
/// @file text_escape.hpp
/// @brief Names written into the text files of the ParaView output (.pvd, .pvsm, .py).

#include <string>

namespace pulvis::dem {

/// `s` with the five XML special characters escaped, for an attribute value.
[[nodiscard]] std::string xml_escape(const std::string& s);

/// A Python 3 string literal (single-quoted) holding `s`; bytes >= 0x80 pass through, so UTF-8
/// names stay readable in the (UTF-8) script.
[[nodiscard]] std::string python_literal(const std::string& s);

/// Throws InputError unless `name` can be a plain file name of an output series: non-empty, not
/// "." or "..", no '/', '\\' or control characters.
void check_series_name(const std::string& name);

} // namespace pulvis::dem
