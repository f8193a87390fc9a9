// Clumps over ranks (Solver's part; the halo moves particles, this moves bodies with them).
//
// A body belongs to the rank whose slab holds its centre of mass, and all its sub-spheres are
// owned there: the body's sums of forces and heat, its integration and its one temperature stay
// on one rank. Sub-spheres reach at most body_reach_ beyond their body's slab, so the halo
// widens its cut-off by that much (a pair of a sub-sphere and another rank's particle is then
// seen by both ranks, and computed once, on the rank of the particle that lists it, as for
// spheres: listed_pair_key). Halo
// copies of sub-spheres carry kRemoteBody, which matches no body of the receiving rank.
#include "dem/engine/solver.hpp"

#include "dem/clumps/bodies.hpp"
#include "dem/particles/reorder.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <utility>

namespace pulvis::dem {

std::vector<double> Solver::owner_keys() const {
  const auto&         p = particles_;
  std::vector<double> key(p.n_local);
  for (std::size_t i = 0; i < p.n_local; ++i)
    key[i] = p.is_member(i) ? bodies_.x[p.body[i]].x : settings_.domain.wrap(p.x[i]).x;
  return key;
}

std::vector<char> Solver::keep_own_bodies() {
  auto& p = particles_;
  for (auto& x : bodies_.x)
    x = settings_.domain.wrap(x);
  std::vector<char> other = halo_->others_of_all(p, owner_keys());
  std::vector<char> gone(bodies_.size(), 0);
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    gone[b] = halo_->owner(bodies_.x[b].x) != halo_->rank();
  bodies_.remove_if(gone, p);
  return other;
}

void Solver::migrate_with_bodies(const std::vector<char>& remove) {
  auto& p = particles_;
  // The slabs first (they decide where a body goes), from the bodies' centres.
  std::vector<double> key = owner_keys();
  halo_->rebalance(p, key);
  // Meanwhile a sub-sphere names its body by id: indices change on both ranks.
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (p.is_member(i))
      p.body[i] = bodies_.id[p.body[i]];
  std::vector<Parcel> out(std::size_t(halo_->size()));
  std::vector<char>   gone(bodies_.size(), 0);
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    if (const int r = halo_->owner(bodies_.x[b].x); r != halo_->rank()) {
      bodies_.to_parcel(b, out[std::size_t(r)]);
      gone[b] = 1;
    }
  bodies_.erase_if(gone);
  std::vector<int>        rcount, rdisp;
  const std::vector<char> rbuf = halo_->all_to_all(out, rcount, rdisp);
  ParcelReader            in(rbuf);
  while (!in.done())
    bodies_.from_parcel(in);
  halo_->migrate(p, walls_, neighbors_, remove, key);
  // Ids back to this rank's indices.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> index(bodies_.size());
  for (std::uint32_t b = 0; b < bodies_.size(); ++b)
    index[b] = {bodies_.id[b], b};
  std::sort(index.begin(), index.end());
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (p.is_member(i)) {
      const auto it = std::lower_bound(index.begin(), index.end(),
                                       std::pair<std::uint32_t, std::uint32_t>{p.body[i], 0});
      // Always on: in a release build a missing body would be read past the end.
      PULVIS_CHECK(
          it != index.end() && it->first == p.body[i],
          "internal error: sub-sphere {} arrived on a rank without its body {} (t = {:.6e} "
          "s, step {})",
          p.id[i], p.body[i], t_, steps_);
      p.body[i] = it->second;
    }
  // Sub-spheres where their bodies put them (migration wrapped them into the box; x is periodic
  // across ranks through the halo's shifts, so a body straddling that face keeps its shape).
  place_members(bodies_, p, {}, arms_);
}

Solver::Gathered Solver::gather(int root) const {
  Gathered out;
  if (halo_ && !particles_.has_clumps()) {
    out.particles = halo_->gather(particles_, root);
    return out;
  }
  // Sub-spheres name their bodies by id on the way, and by index in the gathered bodies after.
  ParticleStore mine = particles_;
  mine.clear_ghosts();
  for (std::size_t i = 0; i < mine.n_local; ++i)
    if (mine.is_member(i))
      mine.body[i] = bodies_.id[mine.body[i]];
  if (halo_) {
    out.particles = halo_->gather(mine, root);
  } else {
    mine.permute(ascending_order(mine.id, mine.n_local));
    out.particles = std::move(mine);
  }
  Parcel parcel;
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    bodies_.to_parcel(b, parcel);
  std::vector<std::vector<std::uint8_t>> parts;
  if (halo_)
    parts = halo_->gather_bytes(std::vector<std::uint8_t>(parcel.bytes.begin(), parcel.bytes.end()),
                                root);
  else
    parts.emplace_back(parcel.bytes.begin(), parcel.bytes.end());
  if (halo_ && halo_->rank() != root)
    return out;
  BodyStore all;
  for (const auto& part : parts) {
    ParcelReader in(std::span<const char>(reinterpret_cast<const char*>(part.data()), part.size()));
    while (!in.done())
      all.from_parcel(in);
  }
  // By ascending id, as the particles (through parcels: the bodies' one field list).
  Parcel sorted;
  for (const auto b : ascending_order(all.id, all.size()))
    all.to_parcel(b, sorted);
  ParcelReader in(sorted.bytes);
  while (!in.done())
    out.bodies.from_parcel(in);
  auto& q = out.particles;
  for (std::size_t i = 0; i < q.n_local; ++i)
    if (q.is_member(i)) {
      const auto it = std::lower_bound(out.bodies.id.begin(), out.bodies.id.end(), q.body[i]);
      PULVIS_ASSERT(it != out.bodies.id.end() && *it == q.body[i], "a sub-sphere without body");
      q.body[i] = std::uint32_t(it - out.bodies.id.begin());
    }
  return out;
}

} // namespace pulvis::dem
