// BodyStore::write_checkpoint / read_checkpoint: every field, the orientation as (w, x, y, z)
// and its rotation matrix row by row (kept, not recomputed: R(q) again is not bit for bit the R
// the run had).
#include "dem/clumps/bodies.hpp"

#include <fmt/format.h>

namespace pulvis::dem {

void BodyStore::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  std::vector<double> quaternion, matrix;
  for (std::size_t b = 0; b < size(); ++b) {
    quaternion.insert(quaternion.end(), {q[b].w(), q[b].x(), q[b].y(), q[b].z()});
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        matrix.push_back(rot[b](r, c));
  }
  out.put(prefix + "/x", std::span<const Vec3>(x));
  out.put(prefix + "/v", std::span<const Vec3>(v));
  out.put(prefix + "/q", std::span<const double>(quaternion));
  out.put(prefix + "/rot", std::span<const double>(matrix));
  out.put(prefix + "/l", std::span<const Vec3>(l));
  out.put(prefix + "/omega", std::span<const Vec3>(omega));
  out.put(prefix + "/inv_inertia", std::span<const Vec3>(inv_inertia));
  out.put(prefix + "/inv_mass", std::span<const double>(inv_mass));
  out.put(prefix + "/force", std::span<const Vec3>(force));
  out.put(prefix + "/torque", std::span<const Vec3>(torque));
  out.put(prefix + "/id", std::span<const std::uint32_t>(id));
  out.put(prefix + "/shape", std::span<const std::uint16_t>(shape));
  out.put(prefix + "/scale", std::span<const double>(scale));
}

void BodyStore::read_checkpoint(const ArchiveReader& in, const std::string& prefix) {
  in.get(prefix + "/x", x);
  const std::size_t n          = x.size();
  const auto        quaternion = in.doubles(prefix + "/q", 4 * n);
  const auto        matrix     = in.doubles(prefix + "/rot", 9 * n);
  in.get(prefix + "/v", v);
  in.get(prefix + "/l", l);
  in.get(prefix + "/omega", omega);
  in.get(prefix + "/inv_inertia", inv_inertia);
  in.get(prefix + "/inv_mass", inv_mass);
  in.get(prefix + "/force", force);
  in.get(prefix + "/torque", torque);
  in.get(prefix + "/id", id);
  in.get(prefix + "/shape", shape);
  in.get(prefix + "/scale", scale);
  for (const std::size_t m : {v.size(), l.size(), omega.size(), inv_inertia.size(), inv_mass.size(),
                              force.size(), torque.size(), id.size(), shape.size(), scale.size()})
    in.require(m == n, fmt::format("the fields of '{}' are not all for {} bodies", prefix, n));
  q.resize(n);
  rot.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    q[b] = Eigen::Quaterniond(quaternion[4 * b], quaternion[4 * b + 1], quaternion[4 * b + 2],
                              quaternion[4 * b + 3]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        rot[b](r, c) = matrix[9 * b + 3 * r + c];
  }
}

} // namespace pulvis::dem
