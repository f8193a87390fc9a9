#include "dem/walls/mesh_geometry.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace pulvis::dem {

namespace {
/// Which part of a triangle its closest point lies on.
enum class Feature : std::uint8_t { vertex, edge, face };

struct Closest {
  Vec3    q;
  Feature feature;
};

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5), and
/// whether it is a vertex, on an edge, or in the interior. Ties between regions go to the lower-
/// dimensional one, so a point exactly above an edge gets the edge.
Closest closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3   ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return {a, Feature::vertex};
  const Vec3   bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return {b, Feature::vertex};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return {a + ab * (d1 / (d1 - d3)), Feature::edge};
  const Vec3   cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return {c, Feature::vertex};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return {a + ac * (d2 / (d2 - d6)), Feature::edge};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::edge};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), Feature::face};
}

/// A triangle within reach of the sphere: its closest point q at squared distance dist2, and
/// the bookkeeping of the cluster of coincident points it belongs to (see contacts()).
struct Candidate {
  std::uint32_t tri;
  Vec3          q;
  double        dist2;
  Feature       feature;
  int           anchor = -1;    ///< first candidate of its cluster
  int           rep    = -1;    ///< on an anchor: the member that makes the contact
  bool          live   = false; ///< on an anchor: the cluster is a contact
};

/// The candidates of one query: a local array, moved to the heap only when a query finds more
/// touching triangles than it holds (a large sphere on a finely meshed region).
class CandidateList {
public:
  void push(const Candidate& c) {
    if (!heap_.empty() || size_ == local_.size()) {
      if (heap_.empty())
        heap_.assign(local_.begin(), local_.end());
      heap_.push_back(c);
    } else {
      local_[size_] = c;
    }
    ++size_;
  }
  [[nodiscard]] std::span<Candidate> items() {
    return heap_.empty() ? std::span<Candidate>(local_.data(), size_) : std::span<Candidate>(heap_);
  }

private:
  std::array<Candidate, 32> local_;
  std::vector<Candidate>    heap_;
  std::size_t               size_ = 0;
};
} // namespace

MeshGeometry::MeshGeometry(std::vector<Vec3>                         vertices,
                           std::vector<std::array<std::uint32_t, 3>> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  PULVIS_CHECK(!triangles_.empty(), "a mesh wall needs at least one triangle");
  lower_ = upper_ = vertices_.at(0);
  for (const auto& v : vertices_)
    for (int k = 0; k < 3; ++k) {
      lower_[k] = std::min(lower_[k], v[k]);
      upper_[k] = std::max(upper_[k], v[k]);
    }
  for (const auto& t : triangles_)
    for (auto idx : t)
      PULVIS_CHECK(idx < vertices_.size(), "mesh triangle refers to vertex {} of {}", idx,
                   vertices_.size());
  build_grid();
}

std::array<int, 3> MeshGeometry::cell_of(const Vec3& p) const {
  std::array<int, 3> cell{};
  for (int k = 0; k < 3; ++k) {
    const double s = std::floor((p[k] - lower_[k]) / grid_h_[k]);
    cell[k]        = int(std::clamp(s, 0.0, double(grid_n_[k] - 1)));
  }
  return cell;
}

void MeshGeometry::build_grid() {
  // Cell size: the mean of the triangles' largest bounding-box extents, enlarged until the grid
  // has at most max(64, 4 n) cells (a few huge triangles among many tiny ones, or a flat mesh).
  const std::size_t n_tri = triangles_.size();
  double            size  = 0;
  for (const auto& t : triangles_) {
    double ext = 0;
    for (int k = 0; k < 3; ++k) {
      const double a = vertices_[t[0]][k], b = vertices_[t[1]][k], c = vertices_[t[2]][k];
      ext = std::max(ext, std::max({a, b, c}) - std::min({a, b, c}));
    }
    size += ext;
  }
  const Vec3   extent = upper_ - lower_;
  const double span   = std::max({extent.x, extent.y, extent.z});
  double       h      = size / double(n_tri);
  if (!(h > 0))
    h = span > 0 ? span : 1.0;
  const double          max_cells = std::max(64.0, 4.0 * double(n_tri));
  std::array<double, 3> n{1, 1, 1};
  for (;;) {
    double cells = 1;
    for (int k = 0; k < 3; ++k) {
      n[k] = extent[k] > 0 ? std::max(1.0, std::ceil(extent[k] / h)) : 1.0;
      cells *= n[k];
    }
    if (cells <= max_cells)
      break;
    h *= 1.25;
  }
  for (int k = 0; k < 3; ++k) {
    grid_n_[k] = int(n[k]);
    grid_h_[k] = extent[k] > 0 ? extent[k] / n[k] : 1.0;
  }
  const std::size_t n_cells = std::size_t(grid_n_[0]) * grid_n_[1] * grid_n_[2];

  // Counting sort of (cell, triangle) pairs: count, prefix sum, fill.
  auto for_cells = [&](const std::array<std::uint32_t, 3>& t, auto&& f) {
    Vec3 lo = vertices_[t[0]], hi = lo;
    for (int v = 1; v < 3; ++v)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], vertices_[t[v]][k]);
        hi[k] = std::max(hi[k], vertices_[t[v]][k]);
      }
    const auto a = cell_of(lo), b = cell_of(hi);
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x)
          f((std::size_t(z) * grid_n_[1] + y) * grid_n_[0] + x);
  };
  cell_start_.assign(n_cells + 1, 0);
  for (const auto& t : triangles_)
    for_cells(t, [&](std::size_t cell) { ++cell_start_[cell + 1]; });
  for (std::size_t k = 0; k < n_cells; ++k)
    cell_start_[k + 1] += cell_start_[k];
  cell_tris_.assign(cell_start_[n_cells], 0);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t t = 0; t < n_tri; ++t)
    for_cells(triangles_[t], [&](std::size_t cell) { cell_tris_[fill[cell]++] = t; });
}

int MeshGeometry::contacts(const Vec3& c, double r, WallContact* out, int max_out) const {
  if (triangles_.empty() || max_out <= 0)
    return 0;
  for (int k = 0; k < 3; ++k)
    if (c[k] + r < lower_[k] || c[k] - r > upper_[k])
      return 0;
  const Vec3    reach{r, r, r};
  const auto    lo = cell_of(c - reach), hi = cell_of(c + reach);
  CandidateList list;
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const std::size_t cell = (std::size_t(z) * grid_n_[1] + y) * grid_n_[0] + x;
        for (std::uint32_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
          const std::uint32_t t  = cell_tris_[s];
          const auto&         tr = triangles_[t];
          const Vec3 &        a = vertices_[tr[0]], &b = vertices_[tr[1]], &d = vertices_[tr[2]];
          const Vec3          t_lo{std::min({a.x, b.x, d.x}), std::min({a.y, b.y, d.y}),
                          std::min({a.z, b.z, d.z})};
          const Vec3          t_hi{std::max({a.x, b.x, d.x}), std::max({a.y, b.y, d.y}),
                          std::max({a.z, b.z, d.z})};
          bool                away = false;
          for (int k = 0; k < 3 && !away; ++k)
            away = c[k] + r < t_lo[k] || c[k] - r > t_hi[k];
          if (away)
            continue;
          // A triangle listed in several visited cells is handled in the first of them only.
          const auto first = cell_of(t_lo);
          if (x != std::max(lo[0], first[0]) || y != std::max(lo[1], first[1]) ||
              z != std::max(lo[2], first[2]))
            continue;
          const Closest cl = closest_on_triangle(c, a, b, d);
          const double  d2 = norm2(c - cl.q);
          if (d2 < r * r)
            list.push({t, cl.q, d2, cl.feature});
        }
      }
  const std::span<Candidate> cand = list.items();
  const int                  n    = int(cand.size());
  std::sort(cand.begin(), cand.end(),
            [](const Candidate& p, const Candidate& q) { return p.dist2 < q.dist2; });

  // Nearest first. A point within `same` of a cluster's first point joins that cluster; a face
  // point becomes its representative (exact normal). A new cluster is shadowed, and is no
  // contact, if its point lies on another touching triangle whose own closest point is elsewhere
  // (and hence nearer: not a local minimum). With `same` = 1e-5 r the distance difference of a
  // shadow, at least same^2 / (2 r), is far above round-off even for triangles 1e5 r large.
  const double same   = 1e-5 * r;
  const double same2  = same * same;
  int          n_live = 0;
  for (int k = 0; k < n; ++k) {
    Candidate& ck = cand[k];
    for (int j = 0; j < k && ck.anchor < 0; ++j)
      if (cand[j].anchor == j && norm2(cand[j].q - ck.q) < same2)
        ck.anchor = j;
    if (ck.anchor >= 0) {
      Candidate& head = cand[ck.anchor];
      if (head.live && ck.feature > cand[head.rep].feature)
        head.rep = k;
      continue;
    }
    ck.anchor = ck.rep = k;
    bool shadowed      = false;
    for (int o = 0; o < n && !shadowed; ++o) {
      if (o == k || cand[o].dist2 >= ck.dist2 || norm2(cand[o].q - ck.q) < same2)
        continue;
      const auto& tr = triangles_[cand[o].tri];
      const Vec3  on =
          closest_on_triangle(ck.q, vertices_[tr[0]], vertices_[tr[1]], vertices_[tr[2]]).q;
      shadowed = norm2(on - ck.q) < same2;
    }
    ck.live = !shadowed && n_live < max_out;
    n_live += ck.live;
  }

  int n_out = 0;
  for (int k = 0; k < n; ++k) {
    if (cand[k].anchor != k || !cand[k].live)
      continue;
    const Candidate& rep = cand[cand[k].rep];
    const auto&      tr  = triangles_[rep.tri];
    const Vec3&      a   = vertices_[tr[0]];
    if (rep.feature == Feature::face) {
      // Interior point: the face's plane is the contact plane (as for PlaneGeometry).
      Vec3   nf = normalized(cross(vertices_[tr[1]] - a, vertices_[tr[2]] - a));
      double s  = dot(c - a, nf);
      if (s < 0)
        nf = -nf, s = -s;
      if (s >= r)
        continue;
      out[n_out++] = {c - nf * s, nf, r - s};
    } else {
      // Edge or vertex: the normal points from it to the centre (the face normal, as oriented
      // by the winding, when the centre lies exactly on it).
      const double dist = std::sqrt(rep.dist2);
      const Vec3   nv   = dist > 0 ? (c - rep.q) / dist
                                   : normalized(cross(vertices_[tr[1]] - a, vertices_[tr[2]] - a));
      out[n_out++]      = {rep.q, nv, r - dist};
    }
  }
  return n_out;
}

} // namespace pulvis::dem
