#include "dem/io/text_escape.hpp"

#include "base/error.hpp"

#include <fmt/format.h>

namespace pulvis::dem {

/// Escapes the five XML special characters for use in an attribute value.
std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

/// A Python 3 string literal (single-quoted) holding `s`; bytes >= 0x80 pass through, so UTF-8
/// names stay readable in the (UTF-8) script.
std::string python_literal(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\' || c == '\'')
      out += {'\\', c};
    else if (c == '\n')
      out += "\\n";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  return out + "'";
}

void check_series_name(const std::string& name) {
  bool ok = !name.empty() && name != "." && name != "..";
  for (const char c : name)
    if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      ok = false;
  if (!ok)
    throw InputError(fmt::format("'{}' cannot name an output series: it must be a plain file name "
                                 "(no '/', '\\', control characters; not '.' or '..')",
                                 name));
}

} // namespace pulvis::dem
