#pragma once
/// @file size_distribution.hpp
/// @brief Particle diameter distributions and sampling.
///
/// - constant: every particle has diameter d.
/// - normal: d ~ N(mean, std).
/// - lognormal: ln d ~ N(ln median, sigma) (sigma is the standard deviation of ln d).
/// - table: a cumulative distribution Q(d) read from a CSV file of (diameter [m], cumulative
///   fraction) rows, by number (Q0) or by volume (Q3). The density is taken uniform in d inside
///   each table interval. A volume-based table is sampled by number: inside an interval the number
///   density is q3(d)/d^3, whose integral over the interval gives its number weight, and d is drawn
///   by inverting that integral exactly.
/// Optional cuts keep only min <= d <= max (e.g. remove d < 60 um); the distribution is then the
/// original one conditioned on the cut (rejection sampling).

#include <limits>
#include <random>
#include <string>
#include <vector>

namespace pulvis::dem {

struct SizeDistribution {
  enum class Kind { constant, normal, lognormal, table };
  Kind                kind     = Kind::constant;
  double              diameter = 0;     ///< constant [m]
  double              mean     = 0;     ///< normal [m]
  double              std_dev  = 0;     ///< normal [m]
  double              median   = 0;     ///< lognormal [m]
  double              sigma    = 0;     ///< lognormal, of ln d [-]
  std::vector<double> table_diameter;   ///< ascending [m]
  std::vector<double> table_cumulative; ///< non-decreasing, from 0 to 1
  bool                table_by_volume = true;
  double              min             = 0;
  double              max             = std::numeric_limits<double>::infinity();
};

/// Reads a table distribution from CSV (two columns: diameter, cumulative fraction; a header line
/// and '#' comments allowed; diameters in metres, or micrometres when `micrometres` is true).
/// Throws InputError with the file and line on malformed content.
void read_size_table(const std::string& path, SizeDistribution& dist, bool micrometres);

class DiameterSampler {
public:
  /// Validates the distribution (throws InputError with what is wrong).
  explicit DiameterSampler(SizeDistribution dist);
  /// One diameter [m], by number.
  double sample(std::mt19937_64& rng) const;
  /// Smallest and largest diameters that can be drawn.
  [[nodiscard]] double smallest() const { return d_lo_; }
  [[nodiscard]] double largest() const { return d_hi_; }
  /// Mean particle volume [m^3] and mean diameter by number, from `n` samples of a fixed seed.
  [[nodiscard]] double mean_volume(std::size_t n = 20000) const;

private:
  double              draw(std::mt19937_64& rng) const;
  SizeDistribution    dist_;
  std::vector<double> bin_cdf_; ///< number-weight CDF over table intervals
  double              d_lo_ = 0, d_hi_ = 0;
};

} // namespace pulvis::dem
