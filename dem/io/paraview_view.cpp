#include "dem/io/paraview_view.hpp"

#include "dem/io/text_escape.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::dem {

void ColourRange::include(double lo_value, double hi_value) {
  if (!std::isfinite(lo_value) || !std::isfinite(hi_value))
    return;
  lo   = seen ? std::min(lo, lo_value) : lo_value;
  hi   = seen ? std::max(hi, hi_value) : hi_value;
  seen = true;
}

namespace {
/// Half the width a range of equal values is widened to.
double half_width(const ColourRange& r) {
  return r.hi > r.lo ? 0.0 : std::max(1e-6 * std::max(std::abs(r.lo), std::abs(r.hi)), 1e-12);
}
} // namespace

double ColourRange::shown_lo() const {
  return lo - half_width(*this);
}
double ColourRange::shown_hi() const {
  return hi + half_width(*this);
}

ParaviewCamera frame_camera(const Vec3& lower, const Vec3& upper) {
  const Vec3   centre   = 0.5 * (lower + upper);
  const double diagonal = std::max(norm(upper - lower), 1e-9);
  const Vec3   look     = Vec3(0.45, -0.75, 0.50) / norm(Vec3(0.45, -0.75, 0.50));
  // A bounding sphere of radius R fits a 30 degree view angle from R / sin(15 deg) = 3.86 R;
  // R / tan(15 deg) + 10 % = 4.1 R leaves a margin.
  const double distance = 0.5 * diagonal / std::tan(15.0 * M_PI / 180.0) * 1.1;
  return {centre + distance * look, centre, {0, 0, 1}};
}

void ParaviewView::include_particles(double t, const ParticleStore& p) {
  start_time   = has_frames ? std::min(start_time, t) : t;
  time         = has_frames ? std::max(time, t) : t;
  has_frames   = true;
  const auto n = p.n_local;
  if (n == 0)
    return;
  std::vector<double> speeds(n);
  Vec3                lo = p.x[0], hi = p.x[0];
  for (std::size_t i = 0; i < n; ++i) {
    speeds[i] = norm(p.v[i]);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p.x[i][a] - p.radius[i]);
      hi[a] = std::max(hi[a], p.x[i][a] + p.radius[i]);
    }
  }
  // The 99th percentile: one particle flung off must not set the scale of all the others.
  const auto k = static_cast<std::ptrdiff_t>(std::floor(0.99 * double(n - 1)));
  std::nth_element(speeds.begin(), speeds.begin() + k, speeds.end());
  speed.include(0.0, speeds[static_cast<std::size_t>(k)]);
  if (p.has_heat()) {
    const auto [tmin, tmax] =
        std::minmax_element(p.temperature.begin(), p.temperature.begin() + std::ptrdiff_t(n));
    temperature.include(*tmin, *tmax);
    particles_have_temperature = true;
  }
  // The camera follows the particles' last frame (the deposited layer), not their first.
  frame_lower = lo;
  frame_upper = hi;
  framed      = true;
}

void ParaviewView::include_box(const Vec3& lower, const Vec3& upper) {
  for (int a = 0; a < 3; ++a) {
    frame_lower[a] = framed ? std::min(frame_lower[a], lower[a]) : lower[a];
    frame_upper[a] = framed ? std::max(frame_upper[a], upper[a]) : upper[a];
  }
  framed = true;
}

void write_paraview_files(const std::filesystem::path& dir, const ParaviewView& view) {
  if (!view.particles.empty())
    check_series_name(view.particles);
  for (const auto& w : view.walls)
    check_series_name(w.file);
  for (const auto& f : view.fields) // folder/name below dir: each part a plain name
    for (const auto& part : std::filesystem::path(f.file))
      check_series_name(part.string());
  write_paraview_state(dir, view);
  write_paraview_script(dir, view);
}

} // namespace pulvis::dem
