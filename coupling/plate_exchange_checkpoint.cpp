// PlateExchange::write_checkpoint / read_checkpoint: what one window hands to the next.
#include "coupling/plate_exchange.hpp"

#include <fmt/format.h>

namespace pulvis::coupling {

void PlateExchange::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  out.put(prefix + "/lattice_start", std::span<const double>(start_));
  out.put(prefix + "/lattice_end", std::span<const double>(end_));
  out.put(prefix + "/window", std::vector<double>{t_start_, t_length_, deposited_, deposited_start_,
                                                  acceleration_.last_omega()});
  out.put(prefix + "/counters",
          std::vector<std::int64_t>{windows_, solves_, unconverged_, max_used_,
                                    interpolate_in_time_ ? 1 : 0, nx_, ny_});
}

void PlateExchange::read_checkpoint(const ArchiveReader& in, const std::string& prefix) {
  const auto counters = in.int64s(prefix + "/counters");
  in.require(counters.size() == 7 && counters[5] == nx_ && counters[6] == ny_,
             fmt::format("the coupling lattice is not the scene's {} x {}", nx_, ny_));
  const auto n     = std::size_t(nx_) * std::size_t(ny_);
  start_           = in.doubles(prefix + "/lattice_start", n);
  end_             = in.doubles(prefix + "/lattice_end", n);
  const auto w     = in.doubles(prefix + "/window", 5);
  t_start_         = w[0];
  t_length_        = w[1];
  deposited_       = w[2];
  deposited_start_ = w[3];
  acceleration_.set_last_omega(w[4]);
  windows_             = long(counters[0]);
  solves_              = long(counters[1]);
  unconverged_         = long(counters[2]);
  max_used_            = int(counters[3]);
  interpolate_in_time_ = counters[4] != 0;
}

} // namespace pulvis::coupling
