/// @file union_integration.cpp
/// @brief The numerical integrals over a union of spheres: volume and moments on a grid with the
/// longest axis integrated exactly, and the exposed area of each sub-sphere by quadrature over
/// rings of its surface (methods in clump_template.hpp).
#include "dem/clumps/clump_template.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <tuple>
#include <utility>

namespace pulvis::dem {

namespace {

constexpr double kPi = std::numbers::pi;

using Interval = std::pair<double, double>;
using Tensor   = std::array<std::array<double, 3>, 3>;

/// Length of the union of intervals (sorted in place).
double union_length(std::vector<Interval>& iv) {
  std::sort(iv.begin(), iv.end());
  double total = 0, lo = iv.front().first, hi = iv.front().second;
  for (const auto& [a, b] : iv) {
    if (a > hi) {
      total += hi - lo;
      lo = a;
    }
    hi = std::max(hi, b);
  }
  return total + (hi - lo);
}

// ---------------------------------------------------------------------------------------------
// Volume and moments on a grid
// ---------------------------------------------------------------------------------------------

struct GridLevel {
  double volume = 0;
  Vec3   centroid;
  Tensor inertia{};
};

/// One grid level: n cells of spacing h along the longest box edge, which is integrated exactly.
GridLevel integrate_grid(const ClumpTemplate& t, int n) {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi = -lo;
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], t.center[i][k] - t.radius[i]);
      hi[k] = std::max(hi[k], t.center[i][k] + t.radius[i]);
    }
  const Vec3   edge = hi - lo;
  const int    ax   = edge.x >= edge.y && edge.x >= edge.z ? 0 : (edge.y >= edge.z ? 1 : 2);
  const int    a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
  const double h  = edge[ax] / n;
  const int    n1 = std::max(1, static_cast<int>(std::ceil(edge[a1] / h)));
  const int    n2 = std::max(1, static_cast<int>(std::ceil(edge[a2] / h)));
  // Coordinates about the box centre keep the sums of x, x^2 free of cancellation.
  const Vec3 o = 0.5 * (lo + hi);

  const std::size_t   ns = t.size();
  std::vector<double> cx(ns), cy(ns), cz(ns), rr(ns), disc(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    const Vec3 c = t.center[i] - o;
    cx[i]        = c[ax];
    cy[i]        = c[a1];
    cz[i]        = c[a2];
    rr[i]        = t.radius[i] * t.radius[i];
  }
  std::vector<std::size_t> active;
  std::vector<Interval>    iv;
  double                   m0 = 0;
  std::array<double, 3>    m1{};
  Tensor                   m2{};
  for (int k2 = 0; k2 < n2; ++k2) {
    const double z = (k2 - 0.5 * (n2 - 1)) * h;
    active.clear();
    for (std::size_t i = 0; i < ns; ++i) {
      disc[i] = rr[i] - (z - cz[i]) * (z - cz[i]); // squared radius of the sphere's disc at z
      if (disc[i] > 0)
        active.push_back(i);
    }
    if (active.empty())
      continue;
    // Row sums of int dx, int x dx, int x^2 dx and their y-weighted forms.
    double s0 = 0, s1 = 0, s2 = 0, sy0 = 0, sy1 = 0, syy0 = 0;
    for (int k1 = 0; k1 < n1; ++k1) {
      const double y = (k1 - 0.5 * (n1 - 1)) * h;
      iv.clear();
      for (const std::size_t i : active) {
        const double q = disc[i] - (y - cy[i]) * (y - cy[i]);
        if (q > 0) {
          const double w = std::sqrt(q);
          iv.emplace_back(cx[i] - w, cx[i] + w);
        }
      }
      if (iv.empty())
        continue;
      std::sort(iv.begin(), iv.end());
      double l0 = 0, l1 = 0, l2 = 0;
      double a = iv.front().first, b = iv.front().second;
      auto   close = [&] {
        l0 += b - a;
        l1 += 0.5 * (b * b - a * a);
        l2 += (b * b * b - a * a * a) / 3;
      };
      for (const auto& [p, q] : iv) {
        if (p > b) {
          close();
          a = p;
        }
        b = std::max(b, q);
      }
      close();
      s0 += l0;
      s1 += l1;
      s2 += l2;
      sy0 += y * l0;
      sy1 += y * l1;
      syy0 += y * y * l0;
    }
    m0 += s0;
    m1[ax] += s1;
    m1[a1] += sy0;
    m1[a2] += z * s0;
    m2[ax][ax] += s2;
    m2[a1][a1] += syy0;
    m2[a2][a2] += z * z * s0;
    m2[ax][a1] += sy1;
    m2[ax][a2] += z * s1;
    m2[a1][a2] += z * sy0;
  }
  const double area = h * h;
  GridLevel    g;
  g.volume = m0 * area;
  Vec3 mean;
  for (int a = 0; a < 3; ++a)
    mean[a] = m1[a] / m0;
  g.centroid = o + mean;
  // Second moments about the centroid S = int x x^T - V mean mean^T; I = tr(S) 1 - S.
  Tensor s{};
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b)
      // Only one of m2[a][b], m2[b][a] was summed (the axes were permuted).
      s[a][b] = s[b][a] =
          (a == b ? m2[a][a] : m2[a][b] + m2[b][a]) * area - g.volume * mean[a] * mean[b];
  const double trace = s[0][0] + s[1][1] + s[2][2];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      g.inertia[a][b] = (a == b ? trace : 0) - s[a][b];
  return g;
}

// ---------------------------------------------------------------------------------------------
// Exposed areas
// ---------------------------------------------------------------------------------------------

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from the Chebyshev guess).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0);
  w.assign(n, 0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0              = p1;
        p1              = p2;
      }
      dp              = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16)
        break;
    }
    x[i]         = -z;
    x[n - 1 - i] = z;
    w[i] = w[n - 1 - i] = 2 / ((1 - z * z) * dp * dp);
  }
}

/// A cap u . n > c of the unit sphere, in the polar frame of the integration axis.
struct Cap {
  Vec3   n;
  double c = 0;                  // cosine of the cap's half angle
  double t = 0, st = 0, phi = 0; // cos, sin of the polar angle of n; its azimuth
};

/// Azimuthal length of the ring t = cos(theta) outside every cap.
double ring_exposed(double t, const std::vector<Cap>& caps, std::vector<Interval>& arcs) {
  const double st = std::sqrt(std::max(0.0, 1 - t * t));
  arcs.clear();
  for (const Cap& k : caps) {
    // u . n = t t_j + st st_j cos(phi - phi_j) > c  <=>  cos(phi - phi_j) > q.
    const double den = st * k.st;
    if (den == 0) {
      if (t * k.t > k.c)
        return 0;
      continue;
    }
    const double q = (k.c - t * k.t) / den;
    if (q <= -1)
      return 0;
    if (q >= 1)
      continue;
    const double beta = std::acos(q);
    double       s    = std::fmod(k.phi - beta, 2 * kPi);
    if (s < 0)
      s += 2 * kPi;
    const double e = s + 2 * beta;
    if (e > 2 * kPi) {
      arcs.emplace_back(s, 2 * kPi);
      arcs.emplace_back(0, e - 2 * kPi);
    } else {
      arcs.emplace_back(s, e);
    }
  }
  if (arcs.empty())
    return 2 * kPi;
  return std::max(0.0, 2 * kPi - union_length(arcs));
}

/// The area of the unit sphere outside the caps, int_{-1}^{1} g(t) dt, split at the break points
/// of g; each piece by Gauss-Legendre in s with t = m - hw cos(s), bisected until orders 16 and 32
/// agree.
double exposed_fraction(std::vector<Cap>& caps) {
  // The axis: of a few directions, the one farthest (in u . n - c) from lying on a cap circle, so
  // that the poles of the rings are regular points of g.
  const double s3           = 1 / std::sqrt(3.0);
  const Vec3   candidates[] = {{1, 0, 0},     {0, 1, 0},     {0, 0, 1},    {s3, s3, s3},
                               {s3, s3, -s3}, {s3, -s3, s3}, {-s3, s3, s3}};
  Vec3         e            = candidates[0];
  double       best         = -1;
  for (const Vec3& cand : candidates) {
    double score = INFINITY;
    for (const Cap& k : caps)
      score = std::min({score, std::abs(dot(cand, k.n) - k.c), std::abs(dot(cand, k.n) + k.c)});
    if (score > best) {
      best = score;
      e    = cand;
    }
  }
  const Vec3 f1 =
      normalized(std::abs(e.x) < 0.9 ? cross(e, Vec3{1, 0, 0}) : cross(e, Vec3{0, 1, 0}));
  const Vec3          f2 = cross(e, f1);
  std::vector<double> breaks{-1, 1};
  for (Cap& k : caps) {
    k.t                = std::clamp(dot(k.n, e), -1.0, 1.0);
    k.st               = std::sqrt(std::max(0.0, 1 - k.t * k.t));
    k.phi              = std::atan2(dot(k.n, f2), dot(k.n, f1));
    const double theta = std::acos(k.t), alpha = std::acos(std::clamp(k.c, -1.0, 1.0));
    breaks.push_back(std::cos(theta - alpha));
    breaks.push_back(std::cos(theta + alpha));
  }
  // Where two cap circles cross: u = a n1 + b n2 + s n1 x n2 with u . n_i = c_i, |u| = 1.
  for (std::size_t i = 0; i < caps.size(); ++i)
    for (std::size_t j = i + 1; j < caps.size(); ++j) {
      const double g   = dot(caps[i].n, caps[j].n);
      const double det = 1 - g * g;
      if (det < 1e-14)
        continue;
      const double a  = (caps[i].c - caps[j].c * g) / det;
      const double b  = (caps[j].c - caps[i].c * g) / det;
      const double s2 = (1 - (a * caps[i].c + b * caps[j].c)) / det;
      if (s2 < 0)
        continue;
      const Vec3 base = a * caps[i].n + b * caps[j].n;
      const Vec3 perp = std::sqrt(s2) * cross(caps[i].n, caps[j].n);
      breaks.push_back(dot(base + perp, e));
      breaks.push_back(dot(base - perp, e));
    }
  for (double& b : breaks)
    b = std::clamp(b, -1.0, 1.0);
  std::sort(breaks.begin(), breaks.end());

  std::vector<double> x16, w16, x32, w32;
  gauss_legendre(16, x16, w16);
  gauss_legendre(32, x32, w32);
  std::vector<Interval> arcs;
  const auto            rule = [&](double lo, double hi, const std::vector<double>& x,
                        const std::vector<double>& w) {
    const double m = 0.5 * (lo + hi), hw = 0.5 * (hi - lo);
    double       sum = 0;
    for (std::size_t q = 0; q < x.size(); ++q) {
      const double s = 0.5 * kPi * (1 + x[q]);
      sum += w[q] * std::sin(s) * ring_exposed(m - hw * std::cos(s), caps, arcs);
    }
    return 0.5 * kPi * hw * sum;
  };
  double total = 0;
  // Each piece: an explicit stack of (lo, hi, depth) instead of recursion.
  std::vector<std::tuple<double, double, int>> todo;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i)
    if (breaks[i + 1] > breaks[i])
      todo.emplace_back(breaks[i], breaks[i + 1], 0);
  while (!todo.empty()) {
    const auto [lo, hi, depth] = todo.back();
    todo.pop_back();
    const double coarse = rule(lo, hi, x16, w16), fine = rule(lo, hi, x32, w32);
    if (std::abs(fine - coarse) <= 1e-13 * 2 * kPi * (hi - lo) || depth >= 40) {
      total += fine;
    } else {
      const double mid = 0.5 * (lo + hi);
      todo.emplace_back(lo, mid, depth + 1);
      todo.emplace_back(mid, hi, depth + 1);
    }
  }
  return total;
}

/// Refuses (InputError) a template whose exposed areas would take more than seconds: a sphere cut
/// by k caps costs O(k^2) pieces (the crossings of the cap circles) of rings that each cost O(k),
/// about 0.45 us per unit of sum k_i^3 on the 2-core machine of docs/performance.md (measured:
/// random-walk blobs of 100, 200 and 300 sub-spheres with sum k^3 = 2.6e7, 5.2e7, 6.1e7 took 12.9,
/// 23 and 26 s). Real templates (ten sub-spheres, k <= 9) cost microseconds.
void refuse_costly_union(const ClumpTemplate& t) {
  constexpr std::size_t kMaxSpheres   = 10000; // the counting below is O(N^2)
  constexpr double      kSecondsPerK3 = 0.45e-6, kMaxSeconds = 10;
  PULVIS_INPUT_CHECK(t.size() <= kMaxSpheres,
                     "clump template '{}': {} sub-spheres, more than the {} a template may have",
                     t.name, t.size(), kMaxSpheres);
  double      work = 0;
  std::size_t most = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::size_t k = 0;
    for (std::size_t j = 0; j < t.size(); ++j)
      if (j != i && norm(t.center[j] - t.center[i]) < t.radius[i] + t.radius[j])
        ++k;
    work += double(k) * double(k) * double(k);
    most = std::max(most, k);
  }
  const double seconds = kSecondsPerK3 * work;
  PULVIS_INPUT_CHECK(seconds <= kMaxSeconds,
                     "clump template '{}': its {} sub-spheres overlap so much (up to {} others cut "
                     "one) that their exposed areas would take about {:.0f} s to integrate, more "
                     "than the {:g} s allowed: use fewer or less overlapping sub-spheres (pulvis "
                     "clump --spheres, --overlap)",
                     t.name, t.size(), most, seconds, kMaxSeconds);
}

} // namespace

std::vector<double> exposed_areas(const ClumpTemplate& t) {
  validate_template(t);
  refuse_costly_union(t);
  std::vector<double> area(t.size(), 0);
  std::vector<Cap>    caps;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ri      = t.radius[i];
    bool         covered = false;
    caps.clear();
    for (std::size_t j = 0; j < t.size() && !covered; ++j) {
      if (j == i)
        continue;
      const Vec3   dc = t.center[j] - t.center[i];
      const double d = norm(dc), rj = t.radius[j];
      if (d == 0) {
        // Concentric: the larger sphere hides the smaller; of identical ones the first stays.
        covered = rj > ri || (rj == ri && j < i);
        continue;
      }
      const double c = (ri * ri + d * d - rj * rj) / (2 * ri * d);
      if (c <= -1)
        covered = true;
      else if (c < 1)
        caps.push_back({dc / d, c});
    }
    if (covered)
      area[i] = 0;
    else if (caps.empty())
      area[i] = 4 * kPi * ri * ri;
    else if (caps.size() == 1)
      area[i] = 2 * kPi * ri * ri * (1 + caps[0].c); // the sphere less one cap, exact
    else
      area[i] = ri * ri * exposed_fraction(caps);
  }
  return area;
}

UnionProperties union_properties_grid(const ClumpTemplate& t, const UnionIntegration& how) {
  validate_template(t);
  PULVIS_INPUT_CHECK(how.tolerance > 0 && how.max_cells >= 2,
                     "clump template '{}': integration tolerance {} must be positive and "
                     "max_cells {} at least 2",
                     t.name, how.tolerance, how.max_cells);
  const double rmin = *std::min_element(t.radius.begin(), t.radius.end());
  double       edge = 0;
  for (int k = 0; k < 3; ++k) {
    double a = INFINITY, b = -INFINITY;
    for (std::size_t i = 0; i < t.size(); ++i) {
      a = std::min(a, t.center[i][k] - t.radius[i]);
      b = std::max(b, t.center[i][k] + t.radius[i]);
    }
    edge = std::max(edge, b - a);
  }
  // Start where the smallest sphere spans 8 samples (a coarser grid can agree with its
  // refinement by chance), but leave room for at least one refinement.
  int n = std::max(16, static_cast<int>(std::ceil(4 * edge / rmin)));
  n     = std::max(1, std::min(n, how.max_cells / 2));

  UnionProperties u, previous;
  GridLevel       level;
  bool            first = true;
  for (;;) {
    level      = integrate_grid(t, n);
    u.volume   = level.volume;
    u.centroid = level.centroid;
    set_principal_axes(u, level.inertia);
    if (!first) {
      double change = std::abs(u.volume - previous.volume) / u.volume;
      for (int k = 0; k < 3; ++k)
        change =
            std::max(change, std::abs(u.principal[k] - previous.principal[k]) / u.principal[k]);
      u.relative_error = change;
      if (change <= how.tolerance || n >= how.max_cells)
        break;
    }
    first    = false;
    previous = u;
    n        = std::min(2 * n, how.max_cells);
  }
  u.exact        = false;
  u.exposed_area = exposed_areas(t);
  u.surface_area = std::accumulate(u.exposed_area.begin(), u.exposed_area.end(), 0.0);
  return u;
}

} // namespace pulvis::dem
