#include "app/plots/plot_script.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <cstdlib>
#include <fstream>

namespace pulvis::app {

bool run_plot_script(const char* text, const std::filesystem::path& script,
                     const std::filesystem::path& dir, const std::string& what) {
  {
    std::ofstream out(script);
    out << text;
    out.close();
    if (!out)
      throw RunError(fmt::format("{}: cannot write the plot script (disk full?)", script.string()));
  }
  const auto        log = std::filesystem::path(script).replace_extension(".log");
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = fmt::format("'{}' '{}' '{}' > '{}' 2>&1", python, script.string(),
                                      dir.string(), log.string());
  if (std::system(cmd.c_str()) == 0)
    return true;
  log_warn("{} not drawn ({} has the reason; they need Python 3 with matplotlib, e.g. Debian's "
           "python3-matplotlib): rerun `python3 {} {}`",
           what, log.string(), script.string(), dir.string());
  return false;
}

} // namespace pulvis::app
