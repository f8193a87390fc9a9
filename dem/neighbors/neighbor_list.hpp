#pragma once
/// @file neighbor_list.hpp
/// @brief Linked cells plus a Verlet list with a skin, periodic ghost images, spatial sorting,
/// and the contact history that lives with the pairs.
///
/// build() does, in order: wrap owned particles into the periodic box; sort them by size class
/// and cell (a counting sort, for cache locality); create ghost images of the particles within
/// the cut-off of each periodic face (corner images included); bin owned and ghost particles into
/// the cells of their size class (size_class: halvings below the scene's largest radius), of
/// edge >= the largest pair cut-off within the class; list each pair (i, b), i owned, with
/// |x_i - x_b| < r_i + r_b +
/// reach + skin (reach: how far beyond contact the contact law acts, 0 without cohesion), once:
/// by the particle of the smaller class, which searches the larger class's cells; of one class,
/// b owned with b > i, or b a ghost whose owner id is larger than id_i. The image pair (j, ghost
/// of i) is then never listed twice. Two sub-spheres of one clump (ParticleStore::body) are never
/// listed. The same rule serves MPI halos, whose ghosts also carry ids (listed_pair_key).
///
/// The list stays valid while the two largest displacements since the build sum below the skin
/// (a pair not listed has closed in by at most the sum of its two displacements); no particle
/// then has moved a full skin. History of pairs that were in
/// contact is carried to the new list by pair id.

#include "dem/contact/contact_state.hpp"
#include "dem/neighbors/pair_stash.hpp"
#include "dem/particles/domain.hpp"
#include "dem/particles/particles.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace pulvis::dem {

/// A pair's contact history on its way to another rank (with the pair's lower-id particle, on
/// whose rank the pair is listed).
struct CarriedHistory {
  std::uint64_t key = 0;
  PairHistory   history;
  double        twist      = 0;
  std::uint8_t  has_spring = 0, has_twist = 0;
};

class NeighborList {
public:
  /// Rebuilds the list. Owned particles flagged in `remove` (empty: none) are dropped and the rest
  /// reordered; returns the order applied (new index k held old index order[k] before the build)
  /// so that per-particle data held elsewhere can follow. `add_halo`, if given, appends the halo
  /// copies (ParticleStore::n_remote) once the owned particles are in their final order, before
  /// the periodic images are made (of owned particles and halo copies alike).
  std::vector<std::uint32_t> build(ParticleStore& p, const Domain& domain, double skin,
                                   const std::vector<char>&                   remove   = {},
                                   const std::function<void(ParticleStore&)>& add_halo = {});

  /// Keeps the histories of the pairs in contact by pair id now, for the next build(), so that
  /// particles can move between ranks before it (carried_histories, add_carried_histories); a
  /// no-op while a stash waits for its build.
  void stash_histories(const ParticleStore& p);
  /// The stashed histories of the pairs whose lower id is `id`, for its particle's new rank.
  void carried_histories(std::uint32_t id, std::vector<CarriedHistory>& out) const;
  /// Adds histories that arrived with particles to the stash.
  void add_carried_histories(std::span<const CarriedHistory> in);
  /// Replaces the stash by `in` (a state read back on another rank count), for the next build.
  void restash(std::span<const CarriedHistory> in);
  /// A lower bound for the largest radius of the particles the list sees (on one of several
  /// ranks, the largest of all ranks: halo copies may be larger than any owned particle).
  void set_radius_bound(double r) { radius_bound_ = r; }
  /// The radius the size classes count down from (size_class): the scene's largest, the same on
  /// every rank and for the whole run (the classes decide which particle lists a pair, and so the
  /// keys its history is kept under). 0, the default: one class.
  void set_class_reference(double r) { class_reference_ = r; }
  /// Key of the pair of particles a and b, symmetric, with the id of the particle that lists the
  /// pair across ranks in the high 32 bits: of two size classes the smaller's, of one class the
  /// lower id. A particle that moves to another rank takes the histories of the pairs it lists
  /// (PairStash::for_lower_id of its id), and lists them there.
  [[nodiscard]] std::uint64_t listed_pair_key(const ParticleStore& p, std::size_t a,
                                              std::size_t b) const;
  /// How far beyond the owned particles the halo copies reach (0 without halos), so that the
  /// cells cover them.
  void set_halo_width(double w) { halo_width_ = w; }

  /// True once the two largest displacements since the last build sum to the skin or more.
  /// Positions at the last build (owned particles, in the list's order): every particle is
  /// within a skin of its entry while the list holds.
  [[nodiscard]] bool needs_rebuild(const ParticleStore& p) const;
  /// The same rule for the two largest squared displacements d1 >= d2 found elsewhere (over a
  /// decomposition's ranks: every particle the list sees moves with its own rank's).
  [[nodiscard]] bool stale_after(double d1, double d2) const {
    return d1 >= skin_ * skin_ || std::sqrt(d1) + std::sqrt(d2) >= skin_;
  }
  [[nodiscard]] const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }

  [[nodiscard]] std::size_t n_pairs() const { return partner_.size(); }
  [[nodiscard]] std::size_t n_builds() const { return n_builds_; }
  [[nodiscard]] double      skin() const { return skin_; }

  /// Pairs of owned particle i: partner(k) for k in [begin(i), end(i)).
  [[nodiscard]] std::uint32_t begin(std::size_t i) const { return offsets_[i]; }
  [[nodiscard]] std::uint32_t end(std::size_t i) const { return offsets_[i + 1]; }
  [[nodiscard]] std::uint32_t partner(std::size_t k) const { return partner_[k]; }
  [[nodiscard]] PairHistory&  history(std::size_t k) { return history_[k]; }
  /// 1 while pair k is in contact (its history is live), 0 otherwise; the force loop keeps it.
  [[nodiscard]] std::uint8_t&      touching(std::size_t k) { return touching_[k]; }
  [[nodiscard]] const PairHistory& history(std::size_t k) const { return history_[k]; }
  /// List pairs to a gap of `reach` + skin instead of the skin alone: a law that acts beyond
  /// contact (adhesion holding to a negative overlap, van der Waals; ContactLaw::reach) sees every
  /// pair within its reach until the next build. Call before build(); the rebuild criterion
  /// is unchanged.
  void                 set_reach(double reach) { reach_ = reach; }
  [[nodiscard]] double reach() const { return reach_; }
  /// Particles whose centres lie below `z` are frozen for good (Solver::freeze_below: held at
  /// rest from now on, and `z` only rises): a pair of two of them keeps its distance, so one that
  /// is not within contact (plus the reach) now never will be, and it is not listed; the
  /// skin is for pairs that move. Call before build(); -inf (the default): none.
  void                 set_rest_below(double z) { rest_below_ = z; }
  [[nodiscard]] double rest_below() const { return rest_below_; }
  /// Keep each pair's twist angle too (a contact law with twisting); call before build().
  void               keep_twist(bool keep) { keep_twist_ = keep; }
  [[nodiscard]] bool keeps_twist() const { return keep_twist_; }
  /// Twist angle of pair k [rad] (only with keep_twist).
  [[nodiscard]] double&              twist(std::size_t k) { return twist_[k]; }
  [[nodiscard]] double               twist(std::size_t k) const { return twist_[k]; }
  [[nodiscard]] std::vector<double>& twists() { return twist_; }

  [[nodiscard]] const std::vector<std::uint32_t>& partners() const { return partner_; }
  [[nodiscard]] std::vector<PairHistory>&         histories() { return history_; }
  [[nodiscard]] std::vector<std::uint8_t>&        touching_flags() { return touching_; }
  [[nodiscard]] const std::vector<std::uint8_t>&  touching_flags() const { return touching_; }
  [[nodiscard]] const std::vector<std::uint32_t>& offsets() const { return offsets_; }

  /// Bytes held (capacity), for memory reports.
  [[nodiscard]] std::size_t bytes() const;
  /// The list as it stands (pairs, histories, contact flags, build positions) under `prefix`, so
  /// that a restart continues with the very same list instead of one built at other positions;
  /// reading checks it against `p` (read first: the partners index its ghosts).
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix, const ParticleStore& p);

private:
  struct Saved {
    std::uint64_t key;
    PairHistory   h;
  };
  struct SavedTwist {
    std::uint64_t key;
    double        twist;
  };
  void save_history(const ParticleStore& p);

  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> partner_;
  std::vector<PairHistory>   history_;
  std::vector<double>        twist_; // with keep_twist_
  bool                       keep_twist_ = false;
  std::vector<std::uint8_t>  touching_;
  std::vector<Vec3>          x_at_build_;
  PairStash<Saved>           saved_;
  PairStash<SavedTwist>      saved_twist_; // with keep_twist_
  // Cell scratch, kept between builds to avoid reallocations.
  std::vector<std::uint32_t> owned_start_, ghost_start_, ghost_items_, cell_of_, cell_fill_;
  std::vector<int>           exponent_; // each particle's size class (size_class)
  double                     skin_            = 0;
  double                     reach_           = 0;
  double                     rest_below_      = -INFINITY;
  double                     radius_bound_    = 0;
  double                     class_reference_ = 0;
  double                     halo_width_      = 0;
  bool                       stashed_         = false;
  std::size_t                n_builds_        = 0;
};

/// Key of a pair of ids, symmetric.
[[nodiscard]] inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

/// The size class of a radius against the scene's largest, r_ref: 0 for r in (r_ref / 2, r_ref],
/// -k for r in (r_ref / 2^(k+1), r_ref / 2^k]. Counted from the largest radius, a distribution
/// narrower than a factor 2 is one class wherever it lies (binary exponents of the radius put 30
/// and 45 um spheres into two, and the two grids cost the dilute bed 30 %, docs/performance.md).
/// r >= r_ref, and every r with r_ref = 0, is class 0.
[[nodiscard]] inline int size_class(double radius, double reference) {
  return radius < reference ? -std::ilogb(reference / radius) : 0;
}

} // namespace pulvis::dem
