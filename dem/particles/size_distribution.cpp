#include "dem/particles/size_distribution.hpp"

#include "base/error.hpp"
#include "base/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

namespace pulvis::dem {

/// The rules of a size table, each complaint at `what` and the row's place `at(k)`.
template <class At>
void check_size_table(const std::vector<double>& d, const std::vector<double>& q,
                      const std::string& what, At&& at) {
  PULVIS_INPUT_CHECK(d.size() >= 2 && d.size() == q.size(),
                     "{}: a size table needs at least two rows 'diameter, cumulative fraction', "
                     "got {}",
                     what, d.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    PULVIS_INPUT_CHECK(d[k] > 0, "{}:{}: diameter {:g} must be > 0", what, at(k), d[k]);
    PULVIS_INPUT_CHECK(k == 0 || d[k] > d[k - 1],
                       "{}:{}: diameters must increase ({:g} after {:g})", what, at(k), d[k],
                       d[k - 1]);
    PULVIS_INPUT_CHECK(q[k] >= 0 && q[k] <= 1 + 1e-9 && (k == 0 || q[k] >= q[k - 1]),
                       "{}:{}: cumulative fraction {:g} must be non-decreasing in [0, 1] (or in "
                       "percent, [0, 100])",
                       what, at(k), q[k]);
  }
  PULVIS_INPUT_CHECK(std::abs(q.back() - 1) < 1e-6,
                     "{}:{}: the table must end at cumulative fraction 1 (or 100 %), ends at {:g}",
                     what, at(d.size() - 1), q.back());
}

void read_size_table(const std::string& path, SizeDistribution& dist, bool micrometres) {
  std::ifstream in(path);
  if (!in)
    throw InputError(fmt::format("{}: cannot open the size distribution table", path));
  dist.table_diameter.clear();
  dist.table_cumulative.clear();
  std::string      line;
  std::vector<int> lines;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const std::string written = line;
    if (const auto hash = line.find('#'); hash != std::string::npos)
      line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::replace(line.begin(), line.end(), ';', ' ');
    std::istringstream       ss(line);
    std::vector<std::string> fields;
    for (std::string f; ss >> f;)
      fields.push_back(f);
    if (fields.empty())
      continue;
    const auto d = parse_number(fields[0]);
    if (!d && dist.table_diameter.empty())
      continue; // a header line
    PULVIS_INPUT_CHECK(fields.size() == 2 && d && parse_number(fields[1]),
                       "{}:{}: expected two numbers 'diameter, cumulative fraction', got '{}'",
                       path, line_no, written);
    dist.table_diameter.push_back(micrometres ? *d * 1e-6 : *d);
    dist.table_cumulative.push_back(*parse_number(fields[1]));
    lines.push_back(line_no);
  }
  // Accept percentages.
  if (!dist.table_cumulative.empty() && dist.table_cumulative.back() > 1.0 + 1e-9 &&
      dist.table_cumulative.back() <= 100.0 + 1e-9)
    for (auto& q : dist.table_cumulative)
      q /= 100.0;
  check_size_table(dist.table_diameter, dist.table_cumulative, path,
                   [&](std::size_t k) { return fmt::format("{}", lines[k]); });
}

DiameterSampler::DiameterSampler(SizeDistribution dist) : dist_(std::move(dist)) {
  using K = SizeDistribution::Kind;
  PULVIS_INPUT_CHECK(dist_.min >= 0 && dist_.min < dist_.max,
                     "diameter cut: need 0 <= min < max, got min = {:g}, max = {:g}", dist_.min,
                     dist_.max);
  switch (dist_.kind) {
  case K::constant:
    PULVIS_INPUT_CHECK(dist_.diameter > 0, "constant diameter must be > 0, got {:g}",
                       dist_.diameter);
    PULVIS_INPUT_CHECK(dist_.diameter >= dist_.min && dist_.diameter <= dist_.max,
                       "constant diameter {:g} lies outside the cut [{:g}, {:g}]", dist_.diameter,
                       dist_.min, dist_.max);
    d_lo_ = d_hi_ = dist_.diameter;
    break;
  case K::normal:
    PULVIS_INPUT_CHECK(dist_.mean > 0 && dist_.std_dev >= 0,
                       "normal distribution needs mean > 0 and std >= 0, got {:g}, {:g}",
                       dist_.mean, dist_.std_dev);
    d_lo_ = std::max({dist_.min, dist_.mean - 6 * dist_.std_dev, 1e-3 * dist_.mean});
    d_hi_ = std::min(dist_.max, dist_.mean + 6 * dist_.std_dev);
    break;
  case K::lognormal:
    PULVIS_INPUT_CHECK(dist_.median > 0 && dist_.sigma >= 0,
                       "lognormal distribution needs median > 0 and sigma >= 0, got {:g}, {:g}",
                       dist_.median, dist_.sigma);
    d_lo_ = std::max(dist_.min, dist_.median * std::exp(-6 * dist_.sigma));
    d_hi_ = std::min(dist_.max, dist_.median * std::exp(6 * dist_.sigma));
    break;
  case K::table: {
    const auto& d = dist_.table_diameter;
    const auto& q = dist_.table_cumulative;
    check_size_table(d, q, "size table",
                     [](std::size_t k) { return fmt::format("row {}", k + 1); });
    bin_cdf_.assign(d.size(), 0.0);
    for (std::size_t k = 1; k < d.size(); ++k) {
      const double dq = q[k] - q[k - 1];
      double       w  = dq;
      if (dist_.table_by_volume) // integral of d^-3 over the interval, per unit d
        w = dq * 0.5 * (1 / (d[k - 1] * d[k - 1]) - 1 / (d[k] * d[k])) / (d[k] - d[k - 1]);
      bin_cdf_[k] = bin_cdf_[k - 1] + w;
    }
    PULVIS_INPUT_CHECK(bin_cdf_.back() > 0, "size table has no weight");
    for (auto& c : bin_cdf_)
      c /= bin_cdf_.back();
    std::size_t first = 1;
    while (first < d.size() && q[first] == q[first - 1])
      ++first;
    std::size_t last = d.size() - 1;
    while (last > 1 && q[last] == q[last - 1])
      --last;
    d_lo_ = std::max(dist_.min, d[first - 1]);
    d_hi_ = std::min(dist_.max, d[last]);
    break;
  }
  }
  PULVIS_INPUT_CHECK(d_lo_ <= d_hi_, "the diameter cut [{:g}, {:g}] removes every particle",
                     dist_.min, dist_.max);
  // The cut must keep a usable fraction of the distribution.
  std::mt19937_64 rng(12345);
  int             kept = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = draw(rng);
    kept += x >= dist_.min && x <= dist_.max;
  }
  PULVIS_INPUT_CHECK(kept >= 20, "the diameter cut [{:g}, {:g}] keeps only {} of 20000 samples",
                     dist_.min, dist_.max, kept);
}

double DiameterSampler::draw(std::mt19937_64& rng) const {
  using K = SizeDistribution::Kind;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  switch (dist_.kind) {
  case K::constant:
    return dist_.diameter;
  case K::normal:
    return std::normal_distribution<double>(dist_.mean, dist_.std_dev)(rng);
  case K::lognormal:
    return std::exp(std::normal_distribution<double>(std::log(dist_.median), dist_.sigma)(rng));
  case K::table: {
    const double u = u01(rng);
    std::size_t  k =
        std::size_t(std::upper_bound(bin_cdf_.begin(), bin_cdf_.end(), u) - bin_cdf_.begin());
    k = std::clamp<std::size_t>(k, 1, bin_cdf_.size() - 1);
    while (bin_cdf_[k] == bin_cdf_[k - 1] && k + 1 < bin_cdf_.size())
      ++k;
    const double a = dist_.table_diameter[k - 1], b = dist_.table_diameter[k];
    const double s = u01(rng);
    if (!dist_.table_by_volume)
      return a + s * (b - a);
    // Inverse of the integral of d^-3 from a: d = (a^-2 - s (a^-2 - b^-2))^(-1/2).
    return 1.0 / std::sqrt(1 / (a * a) - s * (1 / (a * a) - 1 / (b * b)));
  }
  }
  return dist_.diameter;
}

double DiameterSampler::sample(std::mt19937_64& rng) const {
  for (;;) {
    const double d = draw(rng);
    if (d >= dist_.min && d <= dist_.max && d > 0)
      return d;
  }
}

double DiameterSampler::mean_volume(std::size_t n) const {
  std::mt19937_64 rng(2024);
  double          sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = sample(rng);
    sum += std::numbers::pi / 6 * d * d * d;
  }
  return sum / double(n);
}

} // namespace pulvis::dem
