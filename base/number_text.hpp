#pragma once
/// @file number_text.hpp
/// @brief Strict reading of a number from text, for the data files users write (particle,
/// body, size-distribution and template files, STL).
///
/// The whole field must be one number, with an optional leading '+', and it must be finite:
/// "1.9e-3mm", "1,5", "nan" and "inf" are refused rather than read as their leading part, so a
/// unit typed after a value or a spreadsheet's locale never becomes a silently wrong number.

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

namespace pulvis {

/// The number `text` holds (surrounding blanks ignored), or nothing if it is not exactly one
/// finite number.
[[nodiscard]] inline std::optional<double> parse_number(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && blank(text.front()))
    text.remove_prefix(1);
  while (!text.empty() && blank(text.back()))
    text.remove_suffix(1);
  // from_chars takes no leading '+', which some writers emit; a sign after it stays an error.
  if (text.starts_with('+') && text.size() > 1 && text[1] != '-' && text[1] != '+')
    text.remove_prefix(1);
  double     v      = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || result.ec != std::errc{} || result.ptr != text.data() + text.size() ||
      !std::isfinite(v))
    return std::nullopt;
  return v;
}

} // namespace pulvis
