#include "dem/clumps/bodies.hpp"

#include "dem/clumps/rigid_rotation.hpp"

#include "dem/particles/reorder.hpp"

#include "base/error.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace pulvis::dem {

namespace {
Vec3 apply(const Eigen::Matrix3d& r, const Vec3& a) {
  return {r(0, 0) * a.x + r(0, 1) * a.y + r(0, 2) * a.z,
          r(1, 0) * a.x + r(1, 1) * a.y + r(1, 2) * a.z,
          r(2, 0) * a.x + r(2, 1) * a.y + r(2, 2) * a.z};
}
} // namespace

std::uint32_t BodyStore::add(const Vec3& com, const Vec3& vel,
                             const Eigen::Quaterniond& orientation, const Vec3& w, double mass,
                             const Vec3& principal_moments, std::uint32_t bid,
                             std::uint16_t shape_index, double shape_scale) {
  PULVIS_ASSERT(mass > 0 && principal_moments.x > 0 && principal_moments.y > 0 &&
                    principal_moments.z > 0,
                "body mass and moments must be positive");
  const Eigen::Quaterniond qn = orientation.normalized();
  const Eigen::Matrix3d    r  = qn.toRotationMatrix();
  const Vec3 inv{1 / principal_moments.x, 1 / principal_moments.y, 1 / principal_moments.z};
  // L = R I R^T w
  const Eigen::Vector3d wb = r.transpose() * to_eigen(w);
  const Eigen::Vector3d lb{wb.x() * principal_moments.x, wb.y() * principal_moments.y,
                           wb.z() * principal_moments.z};
  x.push_back(com);
  v.push_back(vel);
  q.push_back(qn);
  rot.push_back(r);
  l.push_back(to_vec3(r * lb));
  omega.push_back(w);
  inv_inertia.push_back(inv);
  inv_mass.push_back(1 / mass);
  force.push_back({});
  torque.push_back({});
  id.push_back(bid);
  shape.push_back(shape_index);
  scale.push_back(shape_scale);
  return std::uint32_t(x.size() - 1);
}

void BodyStore::erase_if(const std::vector<char>& remove) {
  PULVIS_ASSERT(remove.size() == size(), "BodyStore::erase_if sizes");
  apply_keep(x, remove), apply_keep(v, remove), apply_keep(q, remove), apply_keep(rot, remove);
  apply_keep(l, remove), apply_keep(omega, remove), apply_keep(inv_inertia, remove);
  apply_keep(inv_mass, remove), apply_keep(force, remove), apply_keep(torque, remove);
  apply_keep(id, remove), apply_keep(shape, remove), apply_keep(scale, remove);
}

void BodyStore::remove_if(const std::vector<char>& remove, ParticleStore& p) {
  std::vector<std::uint32_t> renumber(size(), ParticleStore::kFree);
  for (std::size_t b = 0, k = 0; b < size(); ++b)
    if (!remove[b])
      renumber[b] = std::uint32_t(k++);
  erase_if(remove);
  // Ghosts too (periodic images name their owner's body); halo copies of another rank's
  // sub-spheres name none (kRemoteBody) and keep that.
  for (std::size_t i = 0; i < p.body.size(); ++i)
    if (p.body[i] < renumber.size())
      p.body[i] = renumber[p.body[i]];
}

void BodyStore::to_parcel(std::size_t b, Parcel& out) const {
  // Eigen's types are not trivially copyable: their coefficients travel.
  std::array<double, 4> qc{q[b].x(), q[b].y(), q[b].z(), q[b].w()};
  std::array<double, 9> rc{};
  Eigen::Map<Eigen::Matrix3d>(rc.data()) = rot[b];
  out.put(x[b]), out.put(v[b]), out.put(qc), out.put(rc), out.put(l[b]), out.put(omega[b]);
  out.put(inv_inertia[b]), out.put(inv_mass[b]), out.put(force[b]), out.put(torque[b]);
  out.put(id[b]), out.put(shape[b]), out.put(scale[b]);
}

void BodyStore::from_parcel(ParcelReader& in) {
  x.push_back(in.take<Vec3>());
  v.push_back(in.take<Vec3>());
  const auto qc = in.take<std::array<double, 4>>();
  q.emplace_back(qc[3], qc[0], qc[1], qc[2]);
  const auto rc = in.take<std::array<double, 9>>();
  rot.push_back(Eigen::Map<const Eigen::Matrix3d>(rc.data()));
  l.push_back(in.take<Vec3>());
  omega.push_back(in.take<Vec3>());
  inv_inertia.push_back(in.take<Vec3>());
  inv_mass.push_back(in.take<double>());
  force.push_back(in.take<Vec3>());
  torque.push_back(in.take<Vec3>());
  id.push_back(in.take<std::uint32_t>());
  shape.push_back(in.take<std::uint16_t>());
  scale.push_back(in.take<double>());
}

void kick_bodies(BodyStore& b, double h) {
  for (std::size_t k = 0; k < b.size(); ++k) {
    b.v[k] += b.force[k] * (h * b.inv_mass[k]);
    b.l[k] += b.torque[k] * h;
  }
}

void drift_bodies(BodyStore& b, double dt) {
  for (std::size_t k = 0; k < b.size(); ++k) {
    b.x[k] += b.v[k] * dt;
    const Eigen::Vector3d l   = to_eigen(b.l[k]);
    const Eigen::Vector3d inv = to_eigen(b.inv_inertia[k]);
    free_rotation(b.q[k], l, inv, dt);
    b.rot[k] = b.q[k].toRotationMatrix();
  }
  // w after the drift, for the sub-spheres' velocities
  for (std::size_t k = 0; k < b.size(); ++k) {
    const Eigen::Matrix3d& r  = b.rot[k];
    const Eigen::Vector3d  pi = r.transpose() * to_eigen(b.l[k]);
    b.omega[k]                = to_vec3(r * pi.cwiseProduct(to_eigen(b.inv_inertia[k])));
  }
}

void place_members(const BodyStore& b, ParticleStore& p, const std::vector<Vec3>& image,
                   std::vector<Vec3>& arm) {
  const bool images = !image.empty();
  arm.resize(p.n_local);
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const std::uint32_t k = p.body[i];
    if (k == ParticleStore::kFree)
      continue;
    const Vec3 a = apply(b.rot[k], p.body_offset[i]);
    arm[i]       = a;
    p.x[i]       = b.x[k] + a;
    if (images)
      p.x[i] += image[i];
    p.v[i]     = b.v[k] + cross(b.omega[k], a);
    p.omega[i] = b.omega[k];
  }
}

void update_member_velocities(const BodyStore& b, ParticleStore& p, const std::vector<Vec3>& arm) {
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const std::uint32_t k = p.body[i];
    if (k == ParticleStore::kFree)
      continue;
    p.v[i]     = b.v[k] + cross(b.omega[k], arm[i]);
    p.omega[i] = b.omega[k];
  }
}

void gather_loads(BodyStore& b, const ParticleStore& p, const Vec3& gravity,
                  const std::vector<Vec3>& arm) {
  for (std::size_t k = 0; k < b.size(); ++k) {
    b.force[k]  = gravity * b.mass(k);
    b.torque[k] = {};
  }
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const std::uint32_t k = p.body[i];
    if (k == ParticleStore::kFree)
      continue;
    b.force[k] += p.force[i];
    b.torque[k] += cross(arm[i], p.force[i]) + p.torque[i];
  }
}

void member_images(const BodyStore& b, const ParticleStore& p, const Vec3& periodic_length,
                   std::vector<Vec3>& image, std::vector<Vec3>& arm) {
  image.assign(p.n_local, Vec3{});
  arm.assign(p.n_local, Vec3{});
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const std::uint32_t k = p.body[i];
    if (k == ParticleStore::kFree)
      continue;
    arm[i]       = apply(b.rot[k], p.body_offset[i]);
    const Vec3 d = p.x[i] - (b.x[k] + arm[i]);
    for (int a = 0; a < 3; ++a)
      if (periodic_length[a] > 0)
        image[i][a] = periodic_length[a] * std::round(d[a] / periodic_length[a]);
  }
}

void size_radii(const ParticleStore& p, const std::vector<double>& density_of_material,
                std::vector<double>& size) {
  // Once per list build, owned and ghosts (about 0.3 % of the PA12 clump case).
  size.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    size[i] = p.is_member(i) ? std::cbrt(3 / (4 * std::numbers::pi * p.inv_mass[i] *
                                              density_of_material[p.material[i]]))
                             : p.radius[i];
}

BodyEnergies body_energies(const BodyStore& b, const Vec3& gravity) {
  BodyEnergies e;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double m = b.mass(k);
    e.translational += 0.5 * m * norm2(b.v[k]);
    e.rotational += rotational_energy(b.q[k], to_eigen(b.l[k]), to_eigen(b.inv_inertia[k]));
    e.gravitational -= m * dot(gravity, b.x[k]);
  }
  return e;
}

} // namespace pulvis::dem
