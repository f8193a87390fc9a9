// Particles added and taken out between steps (Solver::insert, Solver::take_out): a dose of
// powder and a fused layer in a layer-by-layer build.
#include "dem/engine/solver.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <array>

namespace pulvis::dem {

void Solver::insert(const ParticleStore& batch, const BodyStore& batch_bodies) {
  PULVIS_CHECK(record_ == nullptr, "particles inserted while a thermal record is open");
  PULVIS_CHECK(batch.has_clumps() == !batch_bodies.empty() || batch.n_local == 0,
               "an inserted batch's sub-spheres and bodies do not match");
  auto& p = particles_;
  // The pair histories are kept by pair id while the ghosts go (the list build takes them back).
  neighbors_.stash_histories(p);
  p.clear_ghosts();
  const auto mine = [&](const Vec3& x) { return !halo_ || halo_->owner(x.x) == halo_->rank(); };
  // Bodies first, so that their sub-spheres can name them by this rank's indices.
  std::vector<std::uint32_t> body_index(batch_bodies.size(), ParticleStore::kFree);
  for (std::size_t b = 0; b < batch_bodies.size(); ++b)
    if (mine(settings_.domain.wrap(batch_bodies.x[b]))) {
      Parcel parcel;
      batch_bodies.to_parcel(b, parcel);
      ParcelReader in(parcel.bytes);
      bodies_.from_parcel(in);
      body_index[b] = std::uint32_t(bodies_.size() - 1);
      // Its first half kick: gravity on its whole mass.
      bodies_.force.back()  = settings_.gravity * bodies_.mass(bodies_.size() - 1);
      bodies_.torque.back() = {};
    }
  for (std::size_t i = 0; i < batch.n_local; ++i) {
    const bool member = batch.is_member(i);
    if (member ? body_index[batch.body[i]] == ParticleStore::kFree : !mine(batch.x[i]))
      continue;
    Parcel parcel;
    batch.owned_to_parcel(i, parcel);
    ParcelReader in(parcel.bytes);
    p.owned_from_parcel(in);
    const std::size_t k = p.n_local - 1;
    if (member)
      p.body[k] = body_index[batch.body[i]];
    p.force[k]  = member ? Vec3{} : settings_.gravity * p.mass(k);
    p.torque[k] = {};
    if (settings_.heat.enabled)
      ledger_.stored_initial +=
          p.heat_capacity[k] * (p.temperature[k] - ledger_.reference_temperature);
  }
  // The batch is every rank's: its clumps widen the frozen pairs' margin alike on every rank.
  for (std::size_t i = 0; i < batch.n_local; ++i)
    if (batch.is_member(i))
      rest_margin_ = std::max(rest_margin_, norm(batch.body_offset[i]));
  for (auto& w : walls_)
    w.resize(p.n_local);
  rebuild();
  decided_ahead_ = false; // the list is new: the next step decides again
}

std::size_t Solver::take_out(std::vector<char> flags) {
  PULVIS_CHECK(record_ == nullptr, "particles taken out while a thermal record is open");
  auto& p = particles_;
  PULVIS_CHECK(flags.size() == p.n_local, "take_out: {} flags for {} owned particles", flags.size(),
               p.n_local);
  if (!bodies_.empty()) { // a body goes whole
    std::vector<char> gone(bodies_.size(), 0);
    for (std::size_t i = 0; i < p.n_local; ++i)
      if (flags[i] && p.body[i] != ParticleStore::kFree)
        gone[p.body[i]] = 1;
    for (std::size_t i = 0; i < p.n_local; ++i)
      if (p.body[i] != ParticleStore::kFree && gone[p.body[i]])
        flags[i] = 1;
  }
  for (char& f : flags)
    f = f != 0 ? 1 : 0;
  const auto n = std::size_t(std::count(flags.begin(), flags.end(), char(1)));
  taken_       = std::move(flags);
  rebuild();
  decided_ahead_ = false; // the list is new: the next step decides again
  return n;
}

std::pair<std::uint32_t, std::uint32_t> Solver::largest_ids() const {
  std::array<double, 2> largest{0, 0}; // ids fit a double exactly
  for (std::size_t i = 0; i < particles_.n_local; ++i)
    largest[0] = std::max(largest[0], double(particles_.id[i]));
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    largest[1] = std::max(largest[1], double(bodies_.id[b]));
  if (halo_)
    halo_->max(largest);
  return {std::uint32_t(largest[0]), std::uint32_t(largest[1])};
}

} // namespace pulvis::dem
