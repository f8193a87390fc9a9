#include "dem/io/placement.hpp"

#include "dem/clumps/bodies.hpp"

#include <cmath>

namespace pulvis::dem {

Placement::Placement(const ParticleStore& p, const std::vector<Wall>& walls, const Domain& domain,
                     double d_max)
    : p_(p), walls_(walls), domain_(domain), d_max_(d_max) {
  for (std::size_t i = 0; i < p.n_local; ++i)
    d_max_ = std::max(d_max_, 2 * p.radius[i]);
  inv_h_ = 1.0 / d_max_;
  for (std::uint32_t i = 0; i < p.n_local; ++i)
    add(i);
}

long Placement::coord(double v) const {
  return long(std::floor(v * inv_h_));
}

std::uint64_t Placement::key(long x, long y, long z) const {
  return (std::uint64_t(x & 0x1FFFFF) << 42) | (std::uint64_t(y & 0x1FFFFF) << 21) |
         std::uint64_t(z & 0x1FFFFF);
}

void Placement::add(std::uint32_t i) {
  const Vec3& x = p_.x[i];
  cells_[key(coord(x.x), coord(x.y), coord(x.z))].push_back(i);
}

// Periodic images of a candidate that may reach across a periodic face.
int Placement::images(const Vec3& x, double r, Vec3* out) const {
  int n    = 0;
  out[n++] = x;
  for (int d = 0; d < 3; ++d) {
    if (!domain_.periodic[d])
      continue;
    const double l = domain_.upper[d] - domain_.lower[d];
    const int    m = n;
    for (int k = 0; k < m; ++k) {
      if (out[k][d] - domain_.lower[d] < d_max_ + r) {
        out[n] = out[k];
        out[n++][d] += l;
      }
      if (domain_.upper[d] - out[k][d] < d_max_ + r) {
        out[n] = out[k];
        out[n++][d] -= l;
      }
    }
  }
  return n;
}

template <class Visit>
bool Placement::visit(const Vec3& x, double r, std::uint32_t skip_body, Visit&& f) const {
  Vec3      img[27];
  const int n_img = images(x, r, img);
  for (int k = 0; k < n_img; ++k) {
    const Vec3& y  = img[k];
    const long  cx = coord(y.x), cy = coord(y.y), cz = coord(y.z);
    for (long z = cz - 1; z <= cz + 1; ++z)
      for (long yy = cy - 1; yy <= cy + 1; ++yy)
        for (long xx = cx - 1; xx <= cx + 1; ++xx) {
          auto it = cells_.find(key(xx, yy, z));
          if (it == cells_.end())
            continue;
          for (auto j : it->second) {
            if (skip_body != ParticleStore::kFree && p_.body[j] == skip_body)
              continue;
            const double rs = r + p_.radius[j];
            const double d2 = norm2(y - p_.x[j]);
            if (d2 < rs * rs && f(long(j), rs - std::sqrt(d2)))
              return true;
          }
        }
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    WallContact c[kMaxWallContacts];
    const int   n = wall_contacts(walls_[w].geometry(), walls_[w].pose().to_body(x), r, c);
    for (int k = 0; k < n; ++k)
      if (f(-1 - long(w), c[k].overlap))
        return true;
  }
  return false;
}

bool Placement::overlaps(const Vec3& x, double r) const {
  return visit(x, r, ParticleStore::kFree, [](long, double) { return true; });
}

Placement::Clash Placement::deepest(const Vec3& x, double r, std::uint32_t skip_body,
                                    double own_size, const double* size) const {
  Clash worst;
  if (!size)
    size = p_.radius.data();
  if (!(own_size > 0))
    own_size = r;
  (void)visit(x, r, skip_body, [&](long other, double overlap) {
    // As contact.max_overlap_fraction measures a contact (for spheres: the smaller radius).
    const double smaller =
        other >= 0 ? pair_depth_scale(own_size, size[other], r, p_.radius[std::size_t(other)])
                   : own_size;
    const double fraction = overlap / smaller;
    if (fraction > worst.fraction) {
      worst.fraction = fraction;
      worst.particle = other >= 0 ? other : -1;
      worst.wall     = other < 0 ? std::size_t(-1 - other) : 0;
    }
    return false;
  });
  return worst;
}

} // namespace pulvis::dem
