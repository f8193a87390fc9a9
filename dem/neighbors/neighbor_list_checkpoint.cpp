// NeighborList::write_checkpoint / read_checkpoint: the list itself, not a rebuild. A list built
// again at the restart would hold the pairs within a skin of the positions then, and its next
// rebuild would come at another step: the same physics, other round-off. The cell scratch is
// not state (a build fills it anew).
#include "dem/neighbors/neighbor_list.hpp"

#include <fmt/format.h>

namespace pulvis::dem {

void NeighborList::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  out.put(prefix + "/offsets", std::span<const std::uint32_t>(offsets_));
  out.put(prefix + "/partners", std::span<const std::uint32_t>(partner_));
  std::vector<Vec3> spring(history_.size()), rolling(history_.size());
  for (std::size_t k = 0; k < history_.size(); ++k)
    spring[k] = history_[k].spring, rolling[k] = history_[k].rolling;
  out.put(prefix + "/spring", std::span<const Vec3>(spring));
  out.put(prefix + "/rolling", std::span<const Vec3>(rolling));
  out.put(prefix + "/twist", std::span<const double>(twist_));
  out.put(prefix + "/touching", std::span<const std::uint8_t>(touching_));
  out.put(prefix + "/positions_at_build", std::span<const Vec3>(x_at_build_));
  out.put(prefix + "/skin_reach", std::vector<double>{skin_, reach_});
  out.put_int(prefix + "/builds", std::int64_t(n_builds_));
}

void NeighborList::read_checkpoint(const ArchiveReader& in, const std::string& prefix,
                                   const ParticleStore& p) {
  in.get(prefix + "/offsets", offsets_);
  in.get(prefix + "/partners", partner_);
  const auto spring = in.vec3s(prefix + "/spring"), rolling = in.vec3s(prefix + "/rolling");
  in.get(prefix + "/twist", twist_);
  in.get(prefix + "/touching", touching_);
  in.get(prefix + "/positions_at_build", x_at_build_);
  const auto sr = in.doubles(prefix + "/skin_reach", 2);
  skin_         = sr[0];
  reach_        = sr[1];
  n_builds_     = std::size_t(in.integer(prefix + "/builds"));

  const std::size_t n = partner_.size();
  in.require(
      offsets_.size() == p.n_local + 1 && offsets_.front() == 0 && offsets_.back() == n,
      fmt::format("'{}/offsets' does not fit {} particles and {} pairs", prefix, p.n_local, n));
  for (std::size_t i = 0; i < p.n_local; ++i)
    in.require(offsets_[i] <= offsets_[i + 1], fmt::format("'{}/offsets' decreases", prefix));
  for (const auto b : partner_)
    in.require(b < p.size(),
               fmt::format("'{}/partners' names particle {} of {}", prefix, b, p.size()));
  in.require(spring.size() == n && rolling.size() == n && touching_.size() == n &&
                 (twist_.empty() ? !keep_twist_ : twist_.size() == n),
             fmt::format("'{}' holds histories of another number of pairs than {}", prefix, n));
  in.require(x_at_build_.size() == p.n_local,
             fmt::format("'{}/positions_at_build' is not for {} particles", prefix, p.n_local));
  history_.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    history_[k] = {spring[k], rolling[k]};
  saved_.clear();
  saved_twist_.clear();
}

} // namespace pulvis::dem
