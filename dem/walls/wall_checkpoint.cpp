// Wall::write_checkpoint / read_checkpoint: what a wall carries from step to step. Its pose is
// stored although set_time() would give it again, since a restart must not depend on that.
#include "dem/walls/wall.hpp"

#include <fmt/format.h>

namespace pulvis::dem {

namespace {

void put_pose(ArchiveWriter& out, const std::string& at, const WallPose& p) {
  out.put(at + "/vectors", std::vector<Vec3>{p.translation, p.velocity, p.axis, p.center});
  out.put(at + "/angles", std::vector<double>{p.angle, p.angular_velocity, p.cos_a, p.sin_a});
}

WallPose get_pose(const ArchiveReader& in, const std::string& at) {
  const auto v = in.vec3s(at + "/vectors");
  const auto a = in.doubles(at + "/angles", 4);
  in.require(v.size() == 4, fmt::format("'{}/vectors' has {} entries, not 4", at, v.size()));
  WallPose p;
  p.translation      = v[0];
  p.velocity         = v[1];
  p.axis             = v[2];
  p.center           = v[3];
  p.angle            = a[0];
  p.angular_velocity = a[1];
  p.cos_a            = a[2];
  p.sin_a            = a[3];
  return p;
}

/// Histories as three arrays (spring, rolling, twist).
void put_histories(ArchiveWriter& out, const std::string& at,
                   const std::vector<ContactHistory>& h) {
  std::vector<Vec3>   spring(h.size()), rolling(h.size());
  std::vector<double> twist(h.size());
  for (std::size_t k = 0; k < h.size(); ++k)
    spring[k] = h[k].spring, rolling[k] = h[k].rolling, twist[k] = h[k].twist;
  out.put(at + "/spring", std::span<const Vec3>(spring));
  out.put(at + "/rolling", std::span<const Vec3>(rolling));
  out.put(at + "/twist", std::span<const double>(twist));
}

std::vector<ContactHistory> get_histories(const ArchiveReader& in, const std::string& at,
                                          std::size_t n) {
  const auto spring = in.vec3s(at + "/spring"), rolling = in.vec3s(at + "/rolling");
  const auto twist = in.doubles(at + "/twist", n);
  in.require(spring.size() == n && rolling.size() == n,
             fmt::format("'{}' holds {} histories for {}", at, spring.size(), n));
  std::vector<ContactHistory> h(n);
  for (std::size_t k = 0; k < n; ++k)
    h[k] = {spring[k], rolling[k], twist[k]};
  return h;
}

void put_deposits(ArchiveWriter& out, const std::string& at, const std::vector<HeatDeposit>& d) {
  std::vector<double> energy(d.size()), weight(d.size());
  std::vector<Vec3>   point(d.size());
  for (std::size_t k = 0; k < d.size(); ++k)
    energy[k] = d[k].energy, weight[k] = d[k].weight, point[k] = d[k].point;
  out.put(at + "/energy", std::span<const double>(energy));
  out.put(at + "/weight", std::span<const double>(weight));
  out.put(at + "/point", std::span<const Vec3>(point));
}

std::vector<HeatDeposit> get_deposits(const ArchiveReader& in, const std::string& at) {
  const auto energy = in.doubles(at + "/energy");
  const auto weight = in.doubles(at + "/weight", energy.size());
  const auto point  = in.vec3s(at + "/point");
  in.require(point.size() == energy.size(), fmt::format("'{}' sizes disagree", at));
  std::vector<HeatDeposit> d(energy.size());
  for (std::size_t k = 0; k < d.size(); ++k)
    d[k] = {energy[k], weight[k], point[k]};
  return d;
}

} // namespace

void Wall::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  out.put(prefix + "/name", name_);
  put_pose(out, prefix + "/pose", pose_);
  out.put(prefix + "/load", std::vector<Vec3>{force, torque});
  if (multi_) {
    std::vector<ContactHistory> h;
    std::vector<Vec3>           normal;
    std::vector<std::uint8_t>   count, bonded;
    for (const auto& s : slots_) {
      h.insert(h.end(), s.history.begin(), s.history.end());
      normal.insert(normal.end(), s.normal.begin(), s.normal.end());
      count.push_back(s.count);
      bonded.push_back(s.bonded);
    }
    put_histories(out, prefix + "/slots", h);
    out.put(prefix + "/slots/normal", std::span<const Vec3>(normal));
    out.put(prefix + "/slots/count", std::span<const std::uint8_t>(count));
    out.put(prefix + "/slots/bonded", std::span<const std::uint8_t>(bonded));
  } else {
    put_histories(out, prefix + "/single", single_);
    out.put(prefix + "/single/touching", std::span<const std::uint8_t>(touching_));
  }
  out.put(prefix + "/candidates", std::span<const std::uint32_t>(candidates_));
  out.put(prefix + "/candidates_valid",
          std::vector<std::uint8_t>{std::uint8_t(candidates_valid_ ? 1 : 0)});
  put_pose(out, prefix + "/candidates_pose", candidates_pose_);
  out.put(prefix + "/heat/into_powder", heat.into_powder);
  put_deposits(out, prefix + "/heat/deposits", heat.deposits);
  put_deposits(out, prefix + "/heat/orphans", heat.orphans);
}

void Wall::read_checkpoint(const ArchiveReader& in, const std::string& prefix,
                           std::size_t n_local) {
  const auto name = in.text(prefix + "/name");
  in.require(name == name_,
             fmt::format("'{}' is the wall '{}', the scene's is '{}'", prefix, name, name_));
  pose_           = get_pose(in, prefix + "/pose");
  const auto load = in.vec3s(prefix + "/load");
  in.require(load.size() == 2, fmt::format("'{}/load' is not a force and a torque", prefix));
  force  = load[0];
  torque = load[1];
  if (multi_) {
    const auto count  = in.uint8s(prefix + "/slots/count");
    const auto bonded = in.uint8s(prefix + "/slots/bonded");
    const auto normal = in.vec3s(prefix + "/slots/normal");
    const auto h      = get_histories(in, prefix + "/slots", count.size() * kMaxWallContacts);
    in.require(count.size() == n_local && bonded.size() == n_local &&
                   normal.size() == n_local * kMaxWallContacts,
               fmt::format("'{}/slots' is not for {} particles", prefix, n_local));
    slots_.assign(n_local, {});
    for (std::size_t i = 0; i < n_local; ++i) {
      auto& s = slots_[i];
      for (int q = 0; q < kMaxWallContacts; ++q) {
        s.history[q] = h[i * kMaxWallContacts + q];
        s.normal[q]  = normal[i * kMaxWallContacts + q];
      }
      in.require(count[i] <= kMaxWallContacts,
                 fmt::format("'{}/slots/count' out of range", prefix));
      s.count  = count[i];
      s.bonded = bonded[i];
    }
  } else {
    single_ = get_histories(in, prefix + "/single", n_local);
    in.get(prefix + "/single/touching", touching_);
    in.require(touching_.size() == n_local,
               fmt::format("'{}/single/touching' is not for {} particles", prefix, n_local));
  }
  in.get(prefix + "/candidates", candidates_);
  for (const auto i : candidates_)
    in.require(i < n_local,
               fmt::format("'{}/candidates' names particle {} of {}", prefix, i, n_local));
  candidates_valid_ = in.uint8s(prefix + "/candidates_valid") == std::vector<std::uint8_t>{1};
  candidates_pose_  = get_pose(in, prefix + "/candidates_pose");
  heat.into_powder  = in.scalar(prefix + "/heat/into_powder");
  heat.deposits     = get_deposits(in, prefix + "/heat/deposits");
  heat.orphans      = get_deposits(in, prefix + "/heat/orphans");
  in.require(heat.deposits.empty() || heat.deposits.size() == n_local,
             fmt::format("'{}/heat/deposits' is not for {} particles", prefix, n_local));
}

} // namespace pulvis::dem
