/// @file euclidean_clump.cpp
/// @brief The exact distance transform and the Euclidean multisphere generator; see
/// euclidean_clump.hpp.

#include "dem/shapes/euclidean_clump.hpp"

#include "dem/shapes/voxel_image.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pulvis::dem {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The 1-D transform d(p) = min_q ((p - q)^2 + g(q)) over the finite samples of g (lower envelope
/// of parabolas, Felzenszwalb & Huttenlocher 2012, algorithm DT); v and z are scratch of n and
/// n + 1 entries.
void transform_line(const std::vector<double>& g, int n, std::vector<double>& d,
                    std::vector<int>& v, std::vector<double>& z) {
  int k = -1; // index of the rightmost parabola of the envelope
  for (int q = 0; q < n; ++q) {
    if (g[std::size_t(q)] == kInf)
      continue;
    if (k < 0) {
      k    = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    const double fq = g[std::size_t(q)] + double(q) * q;
    double       s  = 0;
    for (;;) {
      const int p = v[std::size_t(k)];
      s           = (fq - (g[std::size_t(p)] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[std::size_t(k)])
        break;
      --k; // z[0] = -inf ends this
    }
    ++k;
    v[std::size_t(k)]     = q;
    z[std::size_t(k)]     = s;
    z[std::size_t(k) + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d.begin(), d.begin() + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[std::size_t(j) + 1] < q)
      ++j;
    const double dq   = q - v[std::size_t(j)];
    d[std::size_t(q)] = dq * dq + g[std::size_t(v[std::size_t(j)])];
  }
}

} // namespace

std::vector<double> squared_distance_transform(const std::vector<std::uint8_t>& inside, int nx,
                                               int ny, int nz) {
  const std::array<int, 3> n{nx, ny, nz};
  std::vector<double>      f(inside.size());
  for (std::size_t i = 0; i < inside.size(); ++i)
    f[i] = inside[i] ? kInf : 0.0;
  const auto                       longest = std::size_t(std::max({nx, ny, nz}));
  std::vector<double>              g(longest), d(longest), z(longest + 1);
  std::vector<int>                 v(longest);
  const std::array<std::size_t, 3> stride{1, std::size_t(nx), std::size_t(nx) * std::size_t(ny)};
  for (int axis = 0; axis < 3; ++axis) {
    // The lines along `axis` start at every voxel whose coordinate along it is 0.
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int u2 = 0; u2 < n[std::size_t(a2)]; ++u2)
      for (int u1 = 0; u1 < n[std::size_t(a1)]; ++u1) {
        const std::size_t start =
            std::size_t(u1) * stride[std::size_t(a1)] + std::size_t(u2) * stride[std::size_t(a2)];
        const int         len  = n[std::size_t(axis)];
        const std::size_t step = stride[std::size_t(axis)];
        for (int q = 0; q < len; ++q)
          g[std::size_t(q)] = f[start + std::size_t(q) * step];
        transform_line(g, len, d, v, z);
        for (int q = 0; q < len; ++q)
          f[start + std::size_t(q) * step] = d[std::size_t(q)];
      }
  }
  return f;
}

void EuclideanClumpOptions::validate() const {
  PULVIS_INPUT_CHECK(spheres >= 1,
                     "clump generator: the number of spheres must be at least 1, "
                     "got {}",
                     spheres);
  PULVIS_INPUT_CHECK(std::isfinite(min_radius) && min_radius >= 0,
                     "clump generator: the minimum radius must be >= 0 and finite, got {}",
                     min_radius);
  PULVIS_INPUT_CHECK(overlap >= 0 && overlap < 1,
                     "clump generator: the overlap must be in [0, 1), got {}", overlap);
  PULVIS_INPUT_CHECK(r_max_ratio > 0 && r_max_ratio <= 1,
                     "clump generator: the maximum radius ratio must be in (0, 1], got {}",
                     r_max_ratio);
}

EuclideanClump euclidean_clump(const VoxelImage& img, const EuclideanClumpOptions& options,
                               const std::string& name) {
  options.validate();
  const std::size_t inside = img.count();
  PULVIS_INPUT_CHECK(inside > 0, "clump generator: the image of '{}' has no inside voxel", name);

  Vec3 centroid; // of the whole image
  for (std::size_t n = 0; n < img.size(); ++n)
    if (img.inside[n])
      centroid += img.center(n);
  centroid /= double(inside);

  EuclideanClump out;
  out.clump.name                      = name;
  std::vector<std::uint8_t> remaining = img.inside;
  double                    rho_max   = kInf;
  out.stop_reason                     = "N spheres";
  for (int k = 0; k < options.spheres; ++k) {
    const std::vector<double> d2  = squared_distance_transform(remaining, img.nx, img.ny, img.nz);
    const double              top = *std::max_element(d2.begin(), d2.end());
    if (top == 0) {
      out.stop_reason = "shape fully covered";
      break;
    }
    const double r_inscribed = std::sqrt(top) * img.h;
    if (k == 0)
      rho_max = options.r_max_ratio * r_inscribed;
    const double rho = std::min(rho_max, r_inscribed);
    if (rho < options.min_radius) {
      out.stop_reason = "r_min reached";
      break;
    }
    std::size_t best = 0;
    double      far  = -1;
    for (std::size_t n = 0; n < d2.size(); ++n)
      if (d2[n] == top) {
        const double dc = norm2(img.center(n) - centroid);
        if (dc > far) {
          far  = dc;
          best = n;
        }
      }
    const Vec3 c = img.center(best);
    out.clump.center.push_back(c);
    out.clump.radius.push_back(rho);

    // Remove the voxels within (1 - overlap) rho of the centre (a box of voxels around it).
    const double cut  = (1 - options.overlap) * rho;
    const double cut2 = cut * cut;
    auto         span = [&](double lo, double hi, int n, double o) {
      return std::pair{std::max(0, int(std::floor((lo - o) / img.h))),
                       std::min(n - 1, int(std::floor((hi - o) / img.h)))};
    };
    const auto [i0, i1] = span(c.x - cut, c.x + cut, img.nx, img.origin.x);
    const auto [j0, j1] = span(c.y - cut, c.y + cut, img.ny, img.origin.y);
    const auto [l0, l1] = span(c.z - cut, c.z + cut, img.nz, img.origin.z);
    for (int l = l0; l <= l1; ++l)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          if (norm2(img.center(i, j, l) - c) <= cut2)
            remaining[img.index(i, j, l)] = 0;
  }
  return out;
}

ClumpMatch match_target(const ClumpTemplate& t, const ShapeTarget& target,
                        const UnionIntegration& how) {
  ClumpMatch m;
  m.clump             = union_properties(t, how);
  m.clump_shape       = shape_descriptors(t, m.clump);
  m.target            = target;
  m.target_shape      = target.descriptors();
  auto rel            = [](double a, double b) { return (a - b) / b; };
  m.volume_difference = rel(m.clump.volume, target.volume);
  m.area_difference   = rel(m.clump.surface_area, target.surface_area); // NaN stays NaN
  for (std::size_t k = 0; k < 3; ++k)
    m.moment_difference[k] = rel(m.clump.principal[k], target.principal[k]);
  return m;
}

void scale_match(ClumpTemplate& t, ClumpMatch& m, double factor) {
  t              = scaled(t, factor);
  m.clump        = scaled(m.clump, factor);
  m.clump_shape  = shape_descriptors(t, m.clump);
  m.target       = scaled(m.target, factor);
  m.target_shape = m.target.descriptors();
}

} // namespace pulvis::dem
