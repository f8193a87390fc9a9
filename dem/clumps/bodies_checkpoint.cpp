// BodyStore::write_checkpoint / read_checkpoint: every field, the orientation as (w, x, y, z)
// and its rotation matrix row by row (kept, not recomputed: R(q) again is not bit for bit the R
// the run had).
#include "dem/clumps/bodies.hpp"

#include <fmt/format.h>

#include <string_view>

namespace pulvis::dem {

namespace {

/// Calls f(name, field) for every field stored as it is (q and rot are flattened apart).
template <class Store, class F> void for_fields(Store& b, F&& f) {
  f("x", b.x);
  f("v", b.v);
  f("l", b.l);
  f("omega", b.omega);
  f("inv_inertia", b.inv_inertia);
  f("inv_mass", b.inv_mass);
  f("force", b.force);
  f("torque", b.torque);
  f("id", b.id);
  f("shape", b.shape);
  f("scale", b.scale);
}

} // namespace

void BodyStore::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  std::vector<double> quaternion, matrix;
  for (std::size_t b = 0; b < size(); ++b) {
    quaternion.insert(quaternion.end(), {q[b].w(), q[b].x(), q[b].y(), q[b].z()});
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        matrix.push_back(rot[b](r, c));
  }
  out.put(prefix + "/q", std::span<const double>(quaternion));
  out.put(prefix + "/rot", std::span<const double>(matrix));
  for_fields(*this, [&](const char* name, const auto& field) {
    out.put(prefix + "/" + name, std::span(field));
  });
}

void BodyStore::read_checkpoint(const ArchiveReader& in, const std::string& prefix) {
  std::size_t n = 0;
  for_fields(*this, [&](const char* name, auto& field) {
    in.get(prefix + "/" + name, field);
    if (std::string_view(name) == "x")
      n = field.size();
    in.require(field.size() == n,
               fmt::format("'{}/{}' has {} entries for {} bodies", prefix, name, field.size(), n));
  });
  const auto quaternion = in.doubles(prefix + "/q", 4 * n);
  const auto matrix     = in.doubles(prefix + "/rot", 9 * n);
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
