#pragma once
/// @file halo.hpp
/// @brief Domain decomposition of the particles over MPI ranks: migration, halo copies, and the
/// messages of every step.
///
/// Each rank owns the particles of its slab along x (slabs.hpp) and computes their motion and
/// heat. At each neighbour-list build (all ranks build together):
///   1. migrate(): owned particles outside the slab go to their rank with everything they carry
///      (state, heat, their contact histories with every wall, and the histories of the pairs
///      they list: a pair is listed on the rank of its particle of the smaller size class, of one
///      class the lower id: listed_pair_key);
///   2. exchange_ghosts(): every owned particle within the interaction cut-off
///      (2 r_max + reach + skin) of another rank's slab is sent there as a halo copy, with the
///      shift of the periodic box when the slabs meet across a periodic x face (also to its own
///      rank when its slab spans almost the whole box). Periodic y and z stay images on each
///      rank (NeighborList), made of owned particles and halo copies alike.
/// Between builds the set of copies is fixed: refresh() sends the owners' positions, velocities
/// and temperatures to their copies each step, fold_forces() sends the copies' forces and
/// torques back with the heat rates and conductances of their thermal links (one message), and
/// fold_heat() the rates alone between heat sub-steps. A pair
/// across ranks is computed once, on the rank of the particle that lists it: both particles
/// get the same force and the same joules with opposite signs, so momentum and energy balance
/// exactly as on one rank.
///
/// Rebalancing (rebalance()): when the largest rank's load is more than 2 % above the mean, the
/// slab bounds move to the quantiles of the particles' loads along x at the next build (recursive
/// bisection on one axis): the powder travels with the blade, and the bounds follow it. A
/// particle's load counts its contacts (Solver::particle_loads): a heap costs more per particle
/// than a layer on the plate or a particle in flight.

#include "base/archive.hpp"
#include "dem/heat/heat_integrator.hpp"
#include "dem/heat/thermal_replay.hpp"
#include "dem/neighbors/neighbor_list.hpp"
#include "dem/parallel/slabs.hpp"
#include "dem/particles/domain.hpp"
#include "dem/particles/particles.hpp"
#include "dem/walls/wall.hpp"

#include <mpi.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace pulvis::dem {

class Halo final : public ReplayExchange {
public:
  /// Particles of `domain` over the ranks of `comm` (duplicated: the halo's messages never meet
  /// the caller's).
  Halo(MPI_Comm comm, const Domain& domain);
  ~Halo() override;
  Halo(const Halo&)            = delete;
  Halo& operator=(const Halo&) = delete;

  [[nodiscard]] int          rank() const { return rank_; }
  [[nodiscard]] int          size() const { return size_; }
  [[nodiscard]] MPI_Comm     communicator() const { return comm_; }
  [[nodiscard]] const Slabs& slabs() const { return slabs_; }
  /// The domain a rank's neighbour list sees: periodic x (across ranks) is the halo's.
  [[nodiscard]] Domain local_domain() const;

  // Where a particle belongs: by its x, or by `owner_x` where given (one value per owned
  // particle, inside the box: a clump's sub-spheres go with their body's centre of mass).

  /// Every rank holds every particle (a scene as read): balances the slabs over them and keeps
  /// this rank's.
  void distribute(ParticleStore& p);
  /// Balances the slabs over `p`, which every rank holds whole; returns the flags of the
  /// particles that are another rank's (for the caller to drop, with what it keeps beside them).
  [[nodiscard]] std::vector<char> others_of_all(ParticleStore&          p,
                                                std::span<const double> owner_x = {});
  /// Moves the slab bounds to the quantiles of the particles' loads if the largest rank's load
  /// is more than 2 % above the mean (collective; call before migrate()). `load`: each owned
  /// particle's cost in integer units (Solver::particle_loads; empty: one per particle).
  void rebalance(const ParticleStore& p, std::span<const double> owner_x = {},
                 std::span<const std::uint32_t> load = {});
  /// Sends the owned particles outside this rank's slab to their ranks and takes in the ones that
  /// arrive (appended), with their wall states and pair histories. Particles flagged in `remove`
  /// (size n_local) leave the run. `list` must have stashed its histories
  /// (NeighborList::stash_histories). Walls' per-particle data follow: kept particles keep
  /// theirs, heat deposits of departed ones become orphans (no joule lost).
  void migrate(ParticleStore& p, std::vector<Wall>& walls, NeighborList& list,
               const std::vector<char>& remove, std::span<const double> owner_x = {});
  /// The rank whose slab holds x (x inside the box).
  [[nodiscard]] int owner(double x) const { return slabs_.owner(x); }
  /// Sends out[r] to rank r (every rank calls); returns what arrived, rank by rank (rcount bytes
  /// from rank r at rdisp[r]).
  [[nodiscard]] std::vector<char> all_to_all(const std::vector<Parcel>& out,
                                             std::vector<int>&          rcount,
                                             std::vector<int>&          rdisp) const;
  /// Makes this build's halo copies (the neighbour list's add_halo hook); `cut`: the list's
  /// interaction cut-off.
  void exchange_ghosts(ParticleStore& p, double cut);

  /// Owners' positions (shifted), velocities, spins and temperatures into their copies.
  void refresh(ParticleStore& p);
  /// The copies' forces and torques added to their owners (and zeroed); with `rate` (and
  /// `conductance`), their heat sums too, in the same message (HeatExchange::fold_heat).
  void fold_forces(ParticleStore& p, double* rate = nullptr, double* conductance = nullptr);
  /// Per-particle heat sums of the copies (entries [n_local, n_local + n_remote) of `rate` and,
  /// if not null, `conductance`) added to their owners' and zeroed.
  void fold_heat(const ParticleStore& p, double* rate, double* conductance) override;
  /// Owners' temperatures into their copies (between heat sub-steps).
  void refresh_temperatures(ParticleStore& p) override;

  /// Every rank's owned particles, by ascending id, on rank `root` (an empty store elsewhere):
  /// for output, which is the same whatever the rank count. Collective.
  [[nodiscard]] ParticleStore gather(const ParticleStore& p, int root = 0) const;

  /// Every rank's `bytes` on rank `root` (empty elsewhere), in rank order.
  [[nodiscard]] std::vector<std::vector<std::uint8_t>>
  gather_bytes(const std::vector<std::uint8_t>& bytes, int root) const;
  // A thermal replay's view of the builds of its window (ReplayExchange).
  std::size_t               keep_lists() override;
  void                      use_kept_lists(std::size_t handle) override;
  void                      forget_kept_lists() override { kept_.clear(); }
  [[nodiscard]] std::size_t kept_bytes() const override;

  /// The slabs and this build's message lists (the steps until the next build use them).
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix);

  // Collectives over the ranks.
  /// Every rank's `values`, concatenated in rank order, on every rank.
  [[nodiscard]] std::vector<double> all_gather(std::span<const double> values) const override;
  /// The same when every rank gives as many values: one collective instead of two (the counts
  /// need no message of their own). For the per-step checks.
  [[nodiscard]] std::vector<double> all_gather_equal(std::span<const double> values) const;
  [[nodiscard]] bool                any(bool local) const;
  [[nodiscard]] double              max(double local) const override;
  /// Values the next max(double) carries (one collective for both: the heat's sub-step count and
  /// the step's own checks); after it, carried() holds every rank's, in rank order.
  void                                     carry(std::span<const double> values);
  [[nodiscard]] const std::vector<double>& carried() const { return carried_; }
  /// Element-wise maxima over the ranks, in place (one collective for several values).
  void                    max(std::span<double> values) const;
  [[nodiscard]] double    sum(double local) const override;
  [[nodiscard]] long long sum(long long local) const;
  void                    sum(std::span<double> values) const;
  /// Throws RunError on every rank if `error` is not empty on any: the lowest such rank's message.
  void check(const std::string& error) const;

  /// Wall time this rank spent in the halo's messages and collectives, waiting included [s].
  [[nodiscard]] double      comm_seconds() const { return comm_seconds_; }
  [[nodiscard]] std::size_t n_rebalanced() const { return rebalanced_; }

private:
  /// Doubles per copy: forward (owner to copy) or reverse.
  template <class Pack, class Unpack> void forward(int width, Pack&& pack, Unpack&& unpack);
  template <class Pack, class Unpack> void reverse(int width, Pack&& pack, Unpack&& unpack);
  void balance(const ParticleStore& p, bool every_rank_has_all, std::span<const double> owner_x,
               std::span<const std::uint32_t> load = {});
  [[nodiscard]] std::size_t usize() const { return std::size_t(size_); }

  MPI_Comm comm_ = MPI_COMM_NULL;
  int      rank_ = 0;
  int      size_ = 1;
  Domain   domain_;
  Slabs    slabs_;
  /// The halo copies of one build: copies sent to rank r are owned particles send_index[r] with
  /// the shifts send_shift[r]; copies received from rank r are the ghosts [recv_first[r],
  /// recv_first[r] + recv_count[r]) after n_local. The steps until the next build use them.
  struct CopyLists {
    std::vector<std::vector<std::uint32_t>> send_index;
    std::vector<std::vector<Vec3>>          send_shift;
    std::vector<int>                        recv_first, recv_count;
    [[nodiscard]] std::size_t               bytes() const;
  };
  CopyLists                        lists_;
  std::vector<CopyLists>           kept_; // a thermal replay's window (keep_lists)
  std::vector<std::vector<double>> send_buf_, recv_buf_;
  std::vector<MPI_Request>         requests_;
  mutable std::vector<double>      carry_, carried_; // max()'s: spent by the call
  std::size_t                      rebalanced_   = 0;
  mutable double                   comm_seconds_ = 0;
};

} // namespace pulvis::dem
