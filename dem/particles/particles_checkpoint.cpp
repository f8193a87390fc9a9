// ParticleStore::write_checkpoint / read_checkpoint: every field at its own length (owned
// particles, ghosts, or empty when the physics is off), so that a restart holds the same numbers.
#include "dem/particles/particles.hpp"

#include <fmt/format.h>

namespace pulvis::dem {

namespace {

/// Calls f(name, field) for every field of the store.
template <class Store, class F> void for_fields(Store& p, F&& f) {
  f("x", p.x);
  f("v", p.v);
  f("omega", p.omega);
  f("force", p.force);
  f("torque", p.torque);
  f("radius", p.radius);
  f("inv_mass", p.inv_mass);
  f("inv_inertia", p.inv_inertia);
  f("id", p.id);
  f("material", p.material);
  f("temperature", p.temperature);
  f("heat_capacity", p.heat_capacity);
  f("inv_heat_capacity", p.inv_heat_capacity);
  f("body", p.body);
  f("body_offset", p.body_offset);
  f("share", p.share);
  f("area", p.area);
  f("ghost_owner", p.ghost_owner);
  f("ghost_shift", p.ghost_shift);
}

} // namespace

void ParticleStore::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  out.put_int(prefix + "/n_local", std::int64_t(n_local));
  out.put(prefix + "/n_remote_heat",
          std::vector<std::int64_t>{std::int64_t(n_remote), with_heat ? 1 : 0});
  for_fields(*this, [&](const char* name, const auto& field) {
    out.put(prefix + "/" + name, std::span(field));
  });
}

void ParticleStore::read_checkpoint(const ArchiveReader& in, const std::string& prefix) {
  const auto local = in.integer(prefix + "/n_local");
  for_fields(*this, [&](const char* name, auto& field) { in.get(prefix + "/" + name, field); });
  const std::size_t n = x.size();
  in.require(local >= 0 && std::size_t(local) <= n,
             fmt::format("{} owned particles of {}", local, n));
  n_local = std::size_t(local);
  if (in.has(prefix + "/n_remote_heat")) {
    const auto extra = in.int64s(prefix + "/n_remote_heat");
    in.require(extra.size() == 2 && extra[0] >= 0 && std::size_t(extra[0]) <= n - n_local,
               "the halo copies' count");
    n_remote  = std::size_t(extra[0]);
    with_heat = extra[1] != 0;
  }
  auto sized = [&](const char* name, std::size_t have, std::size_t want, bool may_be_empty) {
    in.require(have == want || (may_be_empty && have == 0),
               fmt::format("'{}/{}' has {} entries for {} particles", prefix, name, have, want));
  };
  sized("v", v.size(), n, false);
  sized("omega", omega.size(), n, false);
  sized("force", force.size(), n, false);
  sized("torque", torque.size(), n, false);
  sized("radius", radius.size(), n, false);
  sized("inv_mass", inv_mass.size(), n, false);
  sized("inv_inertia", inv_inertia.size(), n, false);
  sized("id", id.size(), n, false);
  sized("material", material.size(), n, false);
  sized("temperature", temperature.size(), n, true);
  sized("heat_capacity", heat_capacity.size(), n_local, true);
  sized("inv_heat_capacity", inv_heat_capacity.size(), n_local, true);
  sized("body", body.size(), n, true);
  sized("body_offset", body_offset.size(), n_local, true);
  sized("share", share.size(), n_local, true);
  sized("area", area.size(), n_local, true);
  sized("ghost_owner", ghost_owner.size(), n - n_local, false);
  sized("ghost_shift", ghost_shift.size(), n - n_local, false);
  for (std::size_t k = 0; k < ghost_owner.size(); ++k)
    in.require(k < n_remote ? ghost_owner[k] == kRemote : ghost_owner[k] < n_local + n_remote,
               fmt::format("a ghost of particle {} of {}", ghost_owner[k], n_local));
}

} // namespace pulvis::dem
