/// @file output_file.cpp
/// @brief Atomic, checked writing of result files (output_file.hpp).
#include "base/output_file.hpp"

#include "base/error.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace pulvis {

namespace fs = std::filesystem;

void write_text_atomically(const fs::path& path, const std::string& text) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw RunError(
          fmt::format("cannot open '{}' for writing: {}", tmp.string(), std::strerror(errno)));
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw RunError(fmt::format("cannot write '{}' (disk full?)", path.string()));
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RunError(fmt::format("cannot replace '{}': {}", path.string(), ec.message()));
  }
}

void make_directories(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw RunError(fmt::format("cannot create output directory '{}': {}", dir.string(),
                               ec ? ec.message() : "a file of that name is in the way"));
}

} // namespace pulvis
