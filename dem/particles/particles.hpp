#pragma once
/// @file particles.hpp
/// @brief Particle state as structure of arrays.
///
/// Indices [0, n_local) are the particles this process owns; [n_local, size) are ghosts. The first
/// n_remote ghosts are halo copies of particles another rank owns (dem/parallel/halo.hpp: their
/// state arrives by message, their forces go back by message); the rest are periodic images of
/// owned particles or of halo copies. A ghost carries the id of its owner, so that a pair is
/// identified by ids and each pair is computed once (see NeighborList).
///
/// Physics adds fields without changing the layout: `temperature` (empty in a scene without heat)
/// and the clump fields `body`, `body_offset`, `share`, `area` (empty in a scene of spheres only;
/// dem/clumps/bodies.hpp). A clump's sub-sphere is a particle like a sphere for contacts and walls;
/// its `inv_mass` and `inv_inertia` are those of its body (the effective mass of a contact is the
/// bodies'), and it moves with its body instead of integrating itself.

#include "base/archive.hpp"
#include "base/vec3.hpp"
#include "dem/particles/parcel.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pulvis::dem {

struct ParticleStore {
  // Per-particle fields, one contiguous array each.
  std::vector<Vec3>          x;           ///< position [m]
  std::vector<Vec3>          v;           ///< velocity [m/s]
  std::vector<Vec3>          omega;       ///< angular velocity [rad/s]
  std::vector<Vec3>          force;       ///< force [N]
  std::vector<Vec3>          torque;      ///< torque [N m]
  std::vector<double>        radius;      ///< [m]
  std::vector<double>        inv_mass;    ///< 1/m [1/kg]
  std::vector<double>        inv_inertia; ///< 1/I, I = (2/5) m r^2 for a sphere [1/(kg m^2)]
  std::vector<std::uint32_t> id;          ///< global id, stable over the run
  std::vector<std::uint16_t> material;    ///< index into the material table
  std::vector<double>        temperature; ///< [K]; empty when the scene has no heat
  std::vector<double> heat_capacity;      ///< C = m c [J/K] of owned particles; empty without heat
  std::vector<double> inv_heat_capacity;  ///< 1/C [K/J], kept with heat_capacity

  // Clumps (empty while every particle is a free sphere).
  static constexpr std::uint32_t kFree = 0xffffffffu; ///< `body` of a free sphere
  /// `body` of a halo copy of another rank's sub-sphere (no body of this rank).
  static constexpr std::uint32_t kRemoteBody = 0xfffffffeu;
  std::vector<std::uint32_t>     body;        ///< index of the body in the BodyStore, or kFree
  std::vector<Vec3>              body_offset; ///< centre in the body's principal frame [m]
  /// Fraction of its body's mass and heat capacity the sub-sphere carries (sum 1 over a body;
  /// 1 for a free sphere). Any positive split gives the same body balance, since the body's
  /// sub-spheres share one temperature.
  std::vector<double> share;
  std::vector<double> area; ///< exposed surface [m^2]: the part outside the body's other spheres

  std::size_t n_local  = 0; ///< owned particles come first
  std::size_t n_remote = 0; ///< halo copies, the first ghosts (0 on one rank)

  /// Ghost bookkeeping: ghost g = n_local + k is an image of owner[k], shifted by shift[k]; a halo
  /// copy has the owner kRemote and no shift.
  static constexpr std::uint32_t kRemote = 0xffffffffu;
  std::vector<std::uint32_t>     ghost_owner;
  std::vector<Vec3>              ghost_shift;

  [[nodiscard]] std::size_t size() const { return x.size(); }
  [[nodiscard]] std::size_t n_ghost() const { return x.size() - n_local; }

  /// Appends an owned particle (only while there are no ghosts).
  void add(const Vec3& pos, const Vec3& vel, double r, double density, std::uint16_t mat,
           std::uint32_t pid);
  /// Appends an owned sub-sphere of body `b`: `body_mass` and `body_inv_inertia` are its body's
  /// (see the file comment), `offset` its centre in the body frame, `share` and `exposed` as the
  /// fields. The first call turns the clump fields on (free spheres get kFree).
  void add_member(const Vec3& pos, const Vec3& vel, double r, double body_mass,
                  double body_inv_inertia, std::uint16_t mat, std::uint32_t pid, std::uint32_t b,
                  const Vec3& offset, double share_of_body, double exposed);
  /// True once add_member() ran or with_clumps is set (a rank may hold no particle of a scene
  /// with clumps, and still receives them).
  [[nodiscard]] bool has_clumps() const { return with_clumps || !body.empty(); }
  bool               with_clumps = false;
  /// True if particle i (owned or ghost) moves with a body.
  [[nodiscard]] bool is_member(std::size_t i) const { return !body.empty() && body[i] != kFree; }
  /// Drops all ghosts.
  void clear_ghosts();
  /// Appends a ghost image of owned particle `owner`, shifted by `shift`.
  void add_ghost(std::uint32_t owner, const Vec3& shift);
  /// Copies owner state into the periodic images (positions shifted); halo copies are refreshed
  /// by their messages, before this.
  void update_ghosts();
  /// Adds the periodic images' forces and torques to their owners (owned particles or halo
  /// copies, whose forces then go back to their ranks).
  void fold_ghost_forces();
  /// A halo copy of owned particle i, shifted by `shift`, for another rank (ghost_from_parcel).
  void ghost_to_parcel(std::size_t i, const Vec3& shift, Parcel& out) const;
  /// Appends the halo copy read from `in` (before any periodic image).
  void ghost_from_parcel(ParcelReader& in);
  /// Owned particle i whole (every owned field but force and torque), for the rank it moves to.
  void owned_to_parcel(std::size_t i, Parcel& out) const;
  /// Appends the owned particle read from `in` (only while there are no ghosts).
  void owned_from_parcel(ParcelReader& in);
  /// Reorders owned particles: new index k holds old index order[k]. Requires no ghosts.
  void permute(const std::vector<std::uint32_t>& order);
  /// Removes owned particles flagged in `remove` (size n_local). Requires no ghosts.
  void remove_if(const std::vector<char>& remove);

  [[nodiscard]] double mass(std::size_t i) const { return 1.0 / inv_mass[i]; }
  /// True once enable_heat() ran (a rank may hold no particle of a scene with heat).
  [[nodiscard]] bool has_heat() const { return with_heat || !temperature.empty(); }
  bool               with_heat = false;
  /// Gives every owned particle a temperature and heat capacity m c (c from `specific_heat`,
  /// indexed by material); called once before the run for a scene with heat.
  void enable_heat(const std::vector<double>& initial_temperature,
                   const std::vector<double>& specific_heat);
  /// Index of the owned particle that b is (b itself if owned, else its image's owner); a halo
  /// copy (or an image of one) gives the halo copy's index, in [n_local, n_local + n_remote).
  [[nodiscard]] std::uint32_t owner(std::uint32_t b) const {
    if (b < n_local)
      return b;
    const std::uint32_t o = ghost_owner[b - n_local];
    return o == kRemote ? b : o;
  }
  /// Bytes held per owned particle (capacity included).
  [[nodiscard]] std::size_t bytes() const;
  /// Every field, ghosts included, bit for bit under `prefix` (particles_checkpoint.cpp); reading
  /// replaces the store and checks that the fields' lengths agree.
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix);

private:
  /// Appends the fields every owned particle has (add and add_member set the rest).
  void push_fields(const Vec3& pos, const Vec3& vel, double r, double inv_m, double inv_i,
                   std::uint16_t mat, std::uint32_t pid);
};

} // namespace pulvis::dem
