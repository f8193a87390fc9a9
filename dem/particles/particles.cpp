#include "dem/particles/particles.hpp"

#include "dem/particles/reorder.hpp"

#include "base/error.hpp"

#include <numbers>

namespace pulvis::dem {

void ParticleStore::push_fields(const Vec3& pos, const Vec3& vel, double r, double inv_m,
                                double inv_i, std::uint16_t mat, std::uint32_t pid) {
  x.push_back(pos);
  v.push_back(vel);
  omega.push_back({});
  force.push_back({});
  torque.push_back({});
  radius.push_back(r);
  inv_mass.push_back(inv_m);
  inv_inertia.push_back(inv_i);
  id.push_back(pid);
  material.push_back(mat);
  ++n_local;
}

void ParticleStore::add(const Vec3& pos, const Vec3& vel, double r, double density,
                        std::uint16_t mat, std::uint32_t pid) {
  PULVIS_ASSERT(n_ghost() == 0, "add() with ghosts present");
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  push_fields(pos, vel, r, 1.0 / m, 1.0 / (0.4 * m * r * r), mat, pid);
  if (has_clumps()) {
    body.push_back(kFree);
    body_offset.push_back({});
    share.push_back(1.0);
    area.push_back(4 * std::numbers::pi * r * r);
  }
}

void ParticleStore::add_member(const Vec3& pos, const Vec3& vel, double r, double body_mass,
                               double body_inv_inertia, std::uint16_t mat, std::uint32_t pid,
                               std::uint32_t b, const Vec3& offset, double share_of_body,
                               double exposed) {
  PULVIS_ASSERT(n_ghost() == 0, "add_member() with ghosts present");
  PULVIS_ASSERT(temperature.empty(), "add_member() after enable_heat()");
  if (body.empty()) { // the free spheres added so far
    body.assign(n_local, kFree);
    body_offset.assign(n_local, Vec3{});
    share.assign(n_local, 1.0);
    area.resize(n_local);
    for (std::size_t i = 0; i < n_local; ++i)
      area[i] = 4 * std::numbers::pi * radius[i] * radius[i];
  }
  with_clumps = true;
  push_fields(pos, vel, r, 1.0 / body_mass, body_inv_inertia, mat, pid);
  body.push_back(b);
  body_offset.push_back(offset);
  share.push_back(share_of_body);
  area.push_back(exposed);
}

void ParticleStore::enable_heat(const std::vector<double>& initial_temperature,
                                const std::vector<double>& specific_heat) {
  PULVIS_ASSERT(n_ghost() == 0 && initial_temperature.size() == n_local, "enable_heat sizes");
  temperature = initial_temperature;
  with_heat   = true;
  heat_capacity.resize(n_local);
  inv_heat_capacity.resize(n_local);
  for (std::size_t i = 0; i < n_local; ++i) {
    heat_capacity[i]     = mass(i) * specific_heat[material[i]] * (share.empty() ? 1.0 : share[i]);
    inv_heat_capacity[i] = 1.0 / heat_capacity[i];
  }
}

void ParticleStore::clear_ghosts() {
  const std::size_t n = n_local;
  for (auto* a : {&x, &v, &omega, &force, &torque})
    a->resize(n);
  radius.resize(n);
  inv_mass.resize(n);
  inv_inertia.resize(n);
  id.resize(n);
  material.resize(n);
  if (!temperature.empty())
    temperature.resize(n);
  if (!body.empty())
    body.resize(n);
  ghost_owner.clear();
  ghost_shift.clear();
  n_remote = 0;
}

void ParticleStore::add_ghost(std::uint32_t owner, const Vec3& shift) {
  // `owner` may itself be an image (corner images): resolve to the owned particle or halo copy.
  Vec3 total = shift;
  while (owner >= n_local + n_remote) {
    total += ghost_shift[owner - n_local];
    owner = ghost_owner[owner - n_local];
  }
  x.push_back(x[owner] + total);
  v.push_back(v[owner]);
  omega.push_back(omega[owner]);
  force.push_back({});
  torque.push_back({});
  radius.push_back(radius[owner]);
  inv_mass.push_back(inv_mass[owner]);
  inv_inertia.push_back(inv_inertia[owner]);
  id.push_back(id[owner]);
  material.push_back(material[owner]);
  if (!temperature.empty())
    temperature.push_back(temperature[owner]);
  if (!body.empty()) // contacts inside a body are skipped, images included
    body.push_back(body[owner]);
  ghost_owner.push_back(owner);
  ghost_shift.push_back(total);
}

void ParticleStore::update_ghosts() {
  for (std::size_t k = n_remote; k < ghost_owner.size(); ++k) {
    const std::size_t g = n_local + k, o = ghost_owner[k];
    x[g]     = x[o] + ghost_shift[k];
    v[g]     = v[o];
    omega[g] = omega[o];
    if (!temperature.empty())
      temperature[g] = temperature[o];
  }
}

void ParticleStore::fold_ghost_forces() {
  // Images only (an image's owner is an owned particle or a halo copy, never another image).
  for (std::size_t k = n_remote; k < ghost_owner.size(); ++k) {
    const std::size_t g = n_local + k, o = ghost_owner[k];
    force[o] += force[g];
    torque[o] += torque[g];
    force[g]  = {};
    torque[g] = {};
  }
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  PULVIS_ASSERT(n_ghost() == 0 && order.size() == n_local, "permute() needs owned particles only");
  apply_order(x, order);
  apply_order(v, order);
  apply_order(omega, order);
  apply_order(force, order);
  apply_order(torque, order);
  apply_order(radius, order);
  apply_order(inv_mass, order);
  apply_order(inv_inertia, order);
  apply_order(id, order);
  apply_order(material, order);
  apply_order(temperature, order);
  apply_order(heat_capacity, order);
  apply_order(inv_heat_capacity, order);
  apply_order(body, order);
  apply_order(body_offset, order);
  apply_order(share, order);
  apply_order(area, order);
}

void ParticleStore::remove_if(const std::vector<char>& remove) {
  PULVIS_ASSERT(n_ghost() == 0 && remove.size() == n_local, "remove_if() needs owned only");
  apply_keep(x, remove);
  apply_keep(v, remove);
  apply_keep(omega, remove);
  apply_keep(force, remove);
  apply_keep(torque, remove);
  apply_keep(radius, remove);
  apply_keep(inv_mass, remove);
  apply_keep(inv_inertia, remove);
  apply_keep(id, remove);
  apply_keep(material, remove);
  apply_keep(temperature, remove);
  apply_keep(heat_capacity, remove);
  apply_keep(inv_heat_capacity, remove);
  apply_keep(body, remove);
  apply_keep(body_offset, remove);
  apply_keep(share, remove);
  apply_keep(area, remove);
  n_local = x.size();
}

void ParticleStore::ghost_to_parcel(std::size_t i, const Vec3& shift, Parcel& out) const {
  out.put(x[i] + shift);
  out.put(v[i]);
  out.put(omega[i]);
  out.put(radius[i]);
  out.put(inv_mass[i]);
  out.put(inv_inertia[i]);
  out.put(id[i]);
  out.put(material[i]);
  if (has_heat())
    out.put(temperature[i]);
  if (has_clumps())
    out.put(body[i]);
}

void ParticleStore::ghost_from_parcel(ParcelReader& in) {
  PULVIS_ASSERT(ghost_owner.size() == n_remote, "halo copies come before periodic images");
  x.push_back(in.take<Vec3>());
  v.push_back(in.take<Vec3>());
  omega.push_back(in.take<Vec3>());
  force.push_back({});
  torque.push_back({});
  radius.push_back(in.take<double>());
  inv_mass.push_back(in.take<double>());
  inv_inertia.push_back(in.take<double>());
  id.push_back(in.take<std::uint32_t>());
  material.push_back(in.take<std::uint16_t>());
  if (has_heat())
    temperature.push_back(in.take<double>());
  // A copy's body index is its owner rank's: here it must match no body (its sub-spheres still
  // meet every body of this rank, and none of this rank's are its body's).
  if (has_clumps())
    body.push_back(in.take<std::uint32_t>() == kFree ? kFree : kRemoteBody);
  ghost_owner.push_back(kRemote);
  ghost_shift.push_back({});
  ++n_remote;
}

namespace {
/// Calls f(field) for every field an owned particle carries from rank to rank (force and torque
/// are made again after the move), of the physics the scene has.
template <class Store, class F> void for_owned_fields(Store& p, F&& f) {
  f(p.x);
  f(p.v);
  f(p.omega);
  f(p.radius);
  f(p.inv_mass);
  f(p.inv_inertia);
  f(p.id);
  f(p.material);
  if (p.has_heat()) {
    f(p.temperature);
    f(p.heat_capacity);
    f(p.inv_heat_capacity);
  }
  if (p.has_clumps()) {
    f(p.body);
    f(p.body_offset);
    f(p.share);
    f(p.area);
  }
}
} // namespace

void ParticleStore::owned_to_parcel(std::size_t i, Parcel& out) const {
  for_owned_fields(*this, [&](const auto& field) { out.put(field[i]); });
}

void ParticleStore::owned_from_parcel(ParcelReader& in) {
  PULVIS_ASSERT(n_ghost() == 0, "owned_from_parcel() with ghosts present");
  for_owned_fields(*this, [&](auto& field) {
    field.push_back(in.take<typename std::decay_t<decltype(field)>::value_type>());
  });
  force.push_back({});
  torque.push_back({});
  ++n_local;
}

std::size_t ParticleStore::bytes() const {
  const std::size_t per =
      5 * sizeof(Vec3) + 3 * sizeof(double) + sizeof(std::uint32_t) + sizeof(std::uint16_t) +
      (has_heat() ? 3 * sizeof(double) : 0) +
      (has_clumps() ? sizeof(std::uint32_t) + sizeof(Vec3) + 2 * sizeof(double) : 0);
  return per;
}

} // namespace pulvis::dem
