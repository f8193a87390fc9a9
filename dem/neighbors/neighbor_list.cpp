#include "dem/neighbors/neighbor_list.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::dem {

namespace {
/// Uniform grid of cells of edge >= cut over a box; coarsened when the box is so large (a few
/// particles far apart) that cells would outnumber particles a lot.
struct Grid {
  Vec3                  lo;
  std::array<int, 3>    n{};
  std::array<double, 3> inv_h{};

  /// Over the box [lo, hi], for m points.
  Grid(Vec3 box_lo, Vec3 hi, std::size_t m, double cut) : lo(box_lo) {
    const double limit = 8.0 * double(m) + 64.0;
    double       h     = cut;
    for (;;) {
      double cells = 1;
      for (int k = 0; k < 3; ++k)
        cells *= std::floor((hi[k] - lo[k]) / h) + 1;
      if (cells <= limit)
        break;
      h *= std::max(1.01, std::cbrt(cells / limit));
    }
    for (int k = 0; k < 3; ++k) {
      n[k]     = int(std::floor((hi[k] - lo[k]) / h)) + 1;
      inv_h[k] = 1.0 / h;
    }
  }
  [[nodiscard]] int coord(double a, int k) const {
    return std::clamp(int((a - lo[k]) * inv_h[k]), 0, n[k] - 1);
  }
  [[nodiscard]] int           coord(const Vec3& x, int k) const { return coord(x[k], k); }
  [[nodiscard]] std::uint32_t index(int cx, int cy, int cz) const {
    return std::uint32_t((cz * n[1] + cy) * n[0] + cx);
  }
  [[nodiscard]] std::uint32_t index(const Vec3& x) const {
    return index(coord(x, 0), coord(x, 1), coord(x, 2));
  }
  [[nodiscard]] std::size_t size() const { return std::size_t(n[0]) * n[1] * n[2]; }
  /// The distance along axis k from coordinate a (in cell `own`) to cell c's slab; 0 in its own.
  /// A point clamped into an edge cell lies beyond that cell, farther than the gap says.
  [[nodiscard]] double gap(double a, int c, int own, int k) const {
    if (c > own)
      return lo[k] + c / inv_h[k] - a;
    if (c < own)
      return a - (lo[k] + (c + 1) / inv_h[k]);
    return 0;
  }
};

/// Counting sort of the items [first, last) by cell_of: the items of cell c are
/// items[start[c] .. start[c + 1]), in ascending order; start has size cells + 1.
void bin(const std::vector<std::uint32_t>& cell_of, std::size_t first, std::size_t last,
         std::size_t cells, std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& items,
         std::vector<std::uint32_t>& fill) {
  start.assign(cells + 1, 0);
  for (std::size_t b = first; b < last; ++b)
    ++start[cell_of[b] + 1];
  for (std::size_t c = 0; c < cells; ++c)
    start[c + 1] += start[c];
  items.resize(last - first);
  fill.assign(start.begin(), start.end() - 1);
  for (std::size_t b = first; b < last; ++b)
    items[fill[cell_of[b]]++] = std::uint32_t(b);
}

bool is_zero(const PairHistory& h) {
  return norm2(h.spring) == 0 && norm2(h.rolling) == 0;
}

/// Fix (verification, tests/verification/test_periodic.cpp): a pair's history is stored as seen
/// from the pair's first particle i (spring = displacement of i relative to j, rolling = torque on
/// i); seen from j both change sign. A pair is listed as (lower index, higher index) for owned
/// partners but as (lower id, ghost of higher id) across a periodic face, and the cell sort
/// reorders particles at every build, so the same pair can be listed the other way round after a
/// rebuild. The saved history is therefore kept in a canonical orientation (that of the lower id)
/// and turned back to the orientation of the new list on restore. The twist angle, the integral
/// of (w_i - w_j).n, is the same seen from either side (both factors change sign): it is carried
/// as it is.
PairHistory oriented(const PairHistory& h, std::uint32_t id_first, std::uint32_t id_second) {
  return id_first < id_second ? h : PairHistory{-h.spring, -h.rolling};
}

/// listed_pair_key from the two particles' ids and size classes.
std::uint64_t lister_key(std::uint32_t id_a, int class_a, std::uint32_t id_b, int class_b) {
  const bool a_lists = class_a != class_b ? class_a < class_b : id_a < id_b;
  return a_lists ? (std::uint64_t(id_a) << 32) | id_b : (std::uint64_t(id_b) << 32) | id_a;
}

} // namespace

std::uint64_t NeighborList::listed_pair_key(const ParticleStore& p, std::size_t a,
                                            std::size_t b) const {
  return lister_key(p.id[a], size_class(p.radius[a], class_reference_), p.id[b],
                    size_class(p.radius[b], class_reference_));
}

void NeighborList::save_history(const ParticleStore& p) {
  saved_.clear();
  saved_twist_.clear();
  if (offsets_.size() != p.n_local + 1)
    return;
  const bool twist = keep_twist_ && twist_.size() == history_.size();
  for (std::size_t i = 0; i < p.n_local; ++i)
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      if (!touching_[k])
        continue;
      const std::uint64_t key = listed_pair_key(p, i, partner_[k]);
      if (!is_zero(history_[k]))
        saved_.add({key, oriented(history_[k], p.id[i], p.id[partner_[k]])});
      if (twist && twist_[k] != 0)
        saved_twist_.add({key, twist_[k]});
    }
  saved_.index();
  saved_twist_.index();
}

void NeighborList::stash_histories(const ParticleStore& p) {
  if (stashed_)
    return;
  save_history(p);
  stashed_ = true;
}

void NeighborList::restash(std::span<const CarriedHistory> in) {
  saved_.clear();
  saved_twist_.clear();
  stashed_ = true;
  add_carried_histories(in);
}

void NeighborList::carried_histories(std::uint32_t id, std::vector<CarriedHistory>& out) const {
  // A stashed entry of lower id `id` may sit in either stash (spring and twist are kept apart).
  const std::size_t first = out.size();
  saved_.for_lower_id(id, [&](const Saved& s) { out.push_back({s.key, s.h, 0.0, 1, 0}); });
  saved_twist_.for_lower_id(id, [&](const SavedTwist& s) {
    for (std::size_t k = first; k < out.size(); ++k)
      if (out[k].key == s.key) {
        out[k].twist     = s.twist;
        out[k].has_twist = 1;
        return;
      }
    out.push_back({s.key, PairHistory{}, s.twist, 0, 1});
  });
}

void NeighborList::add_carried_histories(std::span<const CarriedHistory> in) {
  if (in.empty())
    return;
  for (const auto& c : in) {
    if (c.has_spring)
      saved_.add({c.key, c.history});
    if (c.has_twist)
      saved_twist_.add({c.key, c.twist});
  }
  saved_.index();
  saved_twist_.index();
}

std::vector<std::uint32_t>
NeighborList::build(ParticleStore& p, const Domain& domain, double skin,
                    const std::vector<char>&                   remove,
                    const std::function<void(ParticleStore&)>& add_halo) {
  if (!stashed_)
    save_history(p);
  stashed_ = false;
  p.clear_ghosts();
  std::vector<std::uint32_t> kept;
  if (!remove.empty()) {
    for (std::uint32_t i = 0; i < p.n_local; ++i)
      if (!remove[i])
        kept.push_back(i);
    p.remove_if(remove);
  }
  skin_               = skin;
  const std::size_t n = p.n_local;
  for (std::size_t i = 0; i < n; ++i)
    p.x[i] = domain.wrap(p.x[i]);

  double r_max = radius_bound_;
  for (std::size_t i = 0; i < n; ++i)
    r_max = std::max(r_max, p.radius[i]);
  const double cut = 2 * r_max + reach_ + skin;
  for (int d = 0; d < 3; ++d)
    PULVIS_CHECK(!domain.periodic[d] || domain.upper[d] - domain.lower[d] >= 2 * cut,
                 "periodic length {} along axis {} is below twice the interaction range {}",
                 domain.upper[d] - domain.lower[d], d, 2 * cut);

  // 1. Size classes, one grid each. Class e <= 0 holds the radii in (r_ref 2^(e-1), r_ref 2^e]
  // (size_class), each class's cells are as wide as the largest cut-off of a pair within it,
  // 2 min(r_ref 2^e, r_max) + reach + skin, and a pair of two classes is listed by the particle of
  // the smaller: it searches the larger class's 3 x 3 x 3 cells. Of one class, as of equal spheres,
  // the owned pair is listed by its lower index and the ghost pair by the lower id. Without
  // classes, the most numerous small spheres (a clump's sub-spheres, a wide distribution) would
  // each test the partners of a 27-cell block of the largest size. The rule reads only the two
  // radii and ids, so both sides of a periodic face or a rank boundary agree on it (and
  // listed_pair_key names the lister). The grids span the owned particles' box, widened by the
  // halo's width (its copies then fall in cells of their own instead of crowding the edge
  // cells) and on periodic axes to hold the ghost images (within cut of the opposite face).
  Vec3      lo = n ? p.x[0] : Vec3{}, hi = lo;
  double    r_min = r_max;
  const int e_hi  = size_class(r_max, class_reference_);
  for (std::size_t i = 0; i < n; ++i) {
    r_min = std::min(r_min, p.radius[i]);
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p.x[i][k]);
      hi[k] = std::max(hi[k], p.x[i][k]);
    }
  }
  for (int d = 0; d < 3; ++d) {
    lo[d] -= halo_width_;
    hi[d] += halo_width_;
    if (domain.periodic[d]) {
      lo[d] = std::min(lo[d], domain.lower[d] - cut);
      hi[d] = std::max(hi[d], domain.upper[d] + cut);
    }
  }
  const int  e_lo      = std::min(size_class(r_min, class_reference_), e_hi);
  const int  n_classes = e_hi - e_lo + 1;
  const bool one_class = n_classes == 1; // of the owned particles
  // A particle's class slot (a ghost smaller than every owned particle goes to the first).
  auto slot = [&](int e) { return std::clamp(e - e_lo, 0, n_classes - 1); };
  exponent_.resize(one_class ? 0 : n);
  for (std::size_t i = 0; i < exponent_.size(); ++i)
    exponent_[i] = size_class(p.radius[i], class_reference_);
  std::vector<std::size_t> in_class(n_classes, one_class ? n : 0);
  for (std::size_t i = 0; i < exponent_.size(); ++i)
    ++in_class[slot(exponent_[i])];
  std::vector<Grid>          grids;
  std::vector<double>        class_radius(n_classes);
  std::vector<std::uint32_t> first_cell(n_classes + 1, 0);
  for (int c = 0; c < n_classes; ++c) {
    // (the largest class reaches r_max, also where no reference is set)
    class_radius[c] =
        e_lo + c >= e_hi ? r_max : std::min(std::ldexp(class_reference_, e_lo + c), r_max);
    grids.emplace_back(lo, hi, in_class[c], 2 * class_radius[c] + reach_ + skin);
    first_cell[c + 1] = first_cell[c] + std::uint32_t(grids.back().size());
  }
  auto cell = [&](const Vec3& xb, double radius) {
    if (one_class)
      return grids[0].index(xb);
    const int c = slot(size_class(radius, class_reference_));
    return first_cell[c] + grids[c].index(xb);
  };

  // 2. Sort owned particles by class and cell: owned index order is then cell order.
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    cell_of_[i] = cell(p.x[i], p.radius[i]);
  std::vector<std::uint32_t> order;
  bin(cell_of_, 0, n, first_cell[n_classes], owned_start_, order, cell_fill_);
  p.permute(order);
  if (!remove.empty())
    for (auto& o : order)
      o = kept[o];

  // 3. Halo copies from other ranks, then images near periodic faces; later axes also image
  // earlier ghosts (corners).
  if (add_halo)
    add_halo(p);
  for (int d = 0; d < 3; ++d) {
    if (!domain.periodic[d])
      continue;
    const double len = domain.upper[d] - domain.lower[d];
    Vec3         shift;
    shift[d]            = len;
    const std::size_t m = p.size();
    for (std::uint32_t b = 0; b < m; ++b) {
      if (p.x[b][d] < domain.lower[d] + cut)
        p.add_ghost(b, shift);
      if (p.x[b][d] >= domain.upper[d] - cut)
        p.add_ghost(b, -shift);
    }
  }

  // 4. Bin, then list pairs. Owned particles are in cell order, so the owned ones of the three
  // cells of a stencil row along x are one index range [start of the first, end of the last),
  // and the partners b > i of i in its own class are its part above i: no test, and no visit of
  // the owned pairs listed from the other side. In a larger class every owned particle is a
  // partner. Ghosts are binned apart and taken by class, then id.
  const std::size_t m = p.size();
  cell_of_.resize(m);
  // The plain search needs every particle in one class, halo copies too: another rank may hold
  // smaller ones, and there the smaller class lists the pair (the rule both sides must agree on).
  bool single = one_class;
  for (std::size_t b = n; b < m; ++b) {
    cell_of_[b] = cell(p.x[b], p.radius[b]);
    single      = single && size_class(p.radius[b], class_reference_) == e_hi;
  }
  exponent_.resize(single ? 0 : m);
  for (std::size_t b = 0; b < exponent_.size(); ++b) // the owned ones in the sorted order
    exponent_[b] = size_class(p.radius[b], class_reference_);
  // owned_start_ is the sort's: the owned particles are now in its order.
  bin(cell_of_, n, m, first_cell[n_classes], ghost_start_, ghost_items_, cell_fill_);

  offsets_.assign(n + 1, 0);
  partner_.clear();
  // Raw pointers: the loop appends to partner_, and through the vectors the compiler would
  // reload every array's address after each append.
  const Vec3*          x           = p.x.data();
  const double*        radius      = p.radius.data();
  const std::uint32_t* id          = p.id.data();
  const std::uint32_t* body        = p.has_clumps() ? p.body.data() : nullptr;
  const std::uint32_t *owned_start = owned_start_.data(), *ghost_start = ghost_start_.data(),
                      *ghost_items = ghost_items_.data();
  const int*   expo                = exponent_.data();
  const double rest_below          = rest_below_;
  // All in one class (a distribution narrower than a factor 2, the usual powder): cells of the
  // full cut-off, i's 3 x 3 x 3 block, ghosts by id; the general search (the range and row tests
  // of every cell row) cost the dilute bed a tenth more (docs/performance.md). Its grid is a
  // copy: in the vector its cell counts could alias partner_'s entries for the compiler (int and
  // uint32_t), and every append would reload them.
  const Grid plain_grid = grids[0];
  for (std::size_t i = 0; i < n; ++i) {
    offsets_[i]       = std::uint32_t(partner_.size());
    const Vec3   xi   = x[i];
    const double ri   = radius[i] + reach_ + skin;
    const auto   id_i = id[i];
    // Sub-spheres of one clump never touch each other (a ghost carries its owner's body).
    const std::uint32_t body_i = body ? body[i] : ParticleStore::kFree;
    // A pair of two frozen particles (set_rest_below) is listed only within contact and reach:
    // it keeps that distance for good.
    const bool   rest_i   = xi.z < rest_below;
    const double r_rest   = radius[i] + reach_;
    auto         consider = [&](std::uint32_t b) {
      const double rc = (rest_i && x[b].z < rest_below ? r_rest : ri) + radius[b];
      if (norm2(xi - x[b]) < rc * rc && (body_i == ParticleStore::kFree || body[b] != body_i))
        partner_.push_back(b);
    };
    if (single) {
      const Grid& g  = plain_grid;
      const int   cx = g.coord(xi, 0), cy = g.coord(xi, 1), cz = g.coord(xi, 2);
      const int   x0 = std::max(0, cx - 1), x1 = std::min(g.n[0] - 1, cx + 1);
      for (int z = std::max(0, cz - 1); z <= std::min(g.n[2] - 1, cz + 1); ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(g.n[1] - 1, cy + 1); ++y) {
          const std::uint32_t c0 = g.index(x0, y, z), c1 = g.index(x1, y, z) + 1;
          for (std::uint32_t b = std::max(owned_start[c0], std::uint32_t(i + 1));
               b < owned_start[c1]; ++b)
            consider(b);
          for (std::uint32_t s = ghost_start[c0]; s < ghost_start[c1]; ++s)
            if (id[ghost_items[s]] > id_i)
              consider(ghost_items[s]);
        }
    } else {
      const int e_i = expo[i];
      for (int c = slot(e_i); c < n_classes; ++c) {
        // The cells within i's largest pair range in class c; rows farther in y and z skipped.
        const Grid&  g       = grids[c];
        const double reach_c = ri + class_radius[c], reach2 = reach_c * reach_c * (1 + 1e-12);
        const bool   own  = c == slot(e_i);
        const int    x_lo = g.coord(xi.x - reach_c, 0), x_hi = g.coord(xi.x + reach_c, 0);
        const int    y_lo = g.coord(xi.y - reach_c, 1), y_hi = g.coord(xi.y + reach_c, 1);
        const int    z_lo = g.coord(xi.z - reach_c, 2), z_hi = g.coord(xi.z + reach_c, 2);
        const int    cy = g.coord(xi, 1), cz = g.coord(xi, 2);
        for (int z = z_lo; z <= z_hi; ++z) {
          const double gz = g.gap(xi.z, z, cz, 2);
          for (int y = y_lo; y <= y_hi; ++y) {
            const double gy = g.gap(xi.y, y, cy, 1);
            if (gy * gy + gz * gz > reach2) // (gaps rounded: a margin)
              continue;
            const std::uint32_t c0 = first_cell[c] + g.index(x_lo, y, z),
                                c1 = first_cell[c] + g.index(x_hi, y, z) + 1;
            for (std::uint32_t b = own ? std::max(owned_start[c0], std::uint32_t(i + 1))
                                       : owned_start[c0];
                 b < owned_start[c1]; ++b)
              consider(b);
            for (std::uint32_t s = ghost_start[c0]; s < ghost_start[c1]; ++s) {
              const std::uint32_t b = ghost_items[s];
              if (expo[b] > e_i || (expo[b] == e_i && id[b] > id_i))
                consider(b);
            }
          }
        }
      }
    }
    // Ascending partner order: neighbours close in memory are visited in order.
    std::sort(partner_.begin() + offsets_[i], partner_.end());
  }
  offsets_[n] = std::uint32_t(partner_.size());

  // 5. Carry contact history over by pair id.
  history_.assign(partner_.size(), PairHistory{});
  touching_.assign(partner_.size(), 0);
  if (keep_twist_)
    twist_.assign(partner_.size(), 0.0);
  else
    twist_.clear();
  if (!saved_.empty() || !saved_twist_.empty())
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
        // listed_pair_key, from the classes at hand (one class: all the same)
        const std::uint32_t b   = partner_[k];
        const std::uint64_t key = single ? lister_key(p.id[i], 0, p.id[b], 0)
                                         : lister_key(p.id[i], exponent_[i], p.id[b], exponent_[b]);
        if (const Saved* s = saved_.find(key)) {
          history_[k]  = oriented(s->h, p.id[i], p.id[partner_[k]]);
          touching_[k] = 1;
        }
        if (const SavedTwist* s = keep_twist_ ? saved_twist_.find(key) : nullptr) {
          twist_[k]    = s->twist;
          touching_[k] = 1;
        }
      }

  x_at_build_.assign(p.x.begin(), p.x.begin() + long(n));
  ++n_builds_;
  return order;
}

bool NeighborList::needs_rebuild(const ParticleStore& p) const {
  if (x_at_build_.size() != p.n_local)
    return true;
  // A pair not listed was farther apart than r_i + r_j + skin at the build and has closed in by
  // at most |d_i| + |d_j|: the list holds while the two largest displacements sum below the
  // skin. (The usual test, max |d| < skin/2, is the same bound with both taken as the largest:
  // it rebuilds up to twice as often when a few particles move fast, as in a thrown powder.)
  const double skin2 = skin_ * skin_;
  double       d1 = 0, d2 = 0; // the largest and second-largest |d|^2
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const double d = norm2(p.x[i] - x_at_build_[i]);
    if (d > d2) {
      if (d >= skin2)
        return true;
      d2 = d > d1 ? d1 : d;
      d1 = std::max(d1, d);
    }
  }
  return std::sqrt(d1) + std::sqrt(d2) >= skin_;
}

std::size_t NeighborList::bytes() const {
  return touching_.capacity() + offsets_.capacity() * sizeof(std::uint32_t) +
         partner_.capacity() * sizeof(std::uint32_t) + history_.capacity() * sizeof(PairHistory) +
         twist_.capacity() * sizeof(double) + saved_twist_.bytes() +
         x_at_build_.capacity() * sizeof(Vec3) + saved_.bytes() +
         (owned_start_.capacity() + ghost_start_.capacity() + ghost_items_.capacity() +
          cell_of_.capacity() + cell_fill_.capacity() + exponent_.capacity()) *
             sizeof(std::uint32_t);
}

} // namespace pulvis::dem
