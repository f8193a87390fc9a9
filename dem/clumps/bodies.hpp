#pragma once
/// @file bodies.hpp
/// @brief Rigid clumps: the bodies' state (structure of arrays) and the steps that move them with
/// their sub-spheres.
///
/// A body b has mass M, centre of mass X, velocity V, orientation q (body to world, the body
/// frame being the principal frame of its union), world angular momentum L and principal moments
/// I_k. Its sub-spheres are particles of the ParticleStore (`body[i] = b`, `body_offset[i]` = the
/// centre s_i in the body frame). They take part in contacts and walls like spheres; the forces
/// on them are summed about the centre of mass,
///     F_b = M g + sum_i F_i,     T_b = sum_i (R s_i) x F_i + T_i,
/// and the body moves by velocity Verlet (translation) and the splitting integrator of the full
/// Euler equations (rotation, rigid_rotation.hpp), after which every sub-sphere is placed back
///     x_i = X + R s_i + p_i,   v_i = V + w x (R s_i),   w_i = w,   w = R I^-1 R^T L,
/// p_i being the periodic image the neighbour list put the sub-sphere in (a lattice vector, zero
/// without periodic directions). No contact is computed between sub-spheres of one body.
///
/// The multi-contact convention is LIGGGHTS multisphere's (Kloss et al., Prog. Comput. Fluid Dyn.
/// 12 (2012) 140): each touching pair of sub-spheres of two bodies is one contact with its own
/// history; docs/clumps.md states what that implies (the stiffening where flat faces meet).

#include "dem/particles/parcel.hpp"
#include "dem/particles/particles.hpp"

#include "base/archive.hpp"
#include "base/vec3.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace pulvis::dem {

struct BodyStore {
  std::vector<Vec3>               x;           ///< centre of mass [m]
  std::vector<Vec3>               v;           ///< velocity [m/s]
  std::vector<Eigen::Quaterniond> q;           ///< orientation, body to world
  std::vector<Eigen::Matrix3d>    rot;         ///< R(q), kept with q
  std::vector<Vec3>               l;           ///< angular momentum, world frame [kg m^2/s]
  std::vector<Vec3>               omega;       ///< angular velocity, world frame [rad/s]
  std::vector<Vec3>               inv_inertia; ///< 1/I_k of the principal moments [1/(kg m^2)]
  std::vector<double>             inv_mass;    ///< 1/M [1/kg]
  std::vector<Vec3>               force;       ///< F_b [N]
  std::vector<Vec3>               torque;      ///< T_b about the centre of mass [N m]
  std::vector<std::uint32_t>      id;          ///< body id, stable over the run
  std::vector<std::uint16_t>      shape;       ///< index of its template
  std::vector<double>             scale;       ///< its template's lengths times scale

  [[nodiscard]] std::size_t size() const { return x.size(); }
  [[nodiscard]] bool        empty() const { return x.empty(); }
  [[nodiscard]] double      mass(std::size_t b) const { return 1.0 / inv_mass[b]; }

  /// Appends a body at rest in translation with angular velocity `w` (world frame).
  std::uint32_t add(const Vec3& com, const Vec3& vel, const Eigen::Quaterniond& orientation,
                    const Vec3& w, double mass, const Vec3& principal_moments, std::uint32_t bid,
                    std::uint16_t shape_index, double shape_scale = 1);
  /// Removes the bodies flagged in `remove` and renumbers `p.body` to match.
  void remove_if(const std::vector<char>& remove, ParticleStore& p);
  /// Removes the bodies flagged in `remove`, leaving every particle's `body` as it is (for a
  /// caller that holds body ids there meanwhile).
  void erase_if(const std::vector<char>& remove);
  /// Body b's whole state, bit for bit (moving it to another rank); from_parcel appends it.
  void to_parcel(std::size_t b, Parcel& out) const;
  void from_parcel(ParcelReader& in);
  /// Every field under `prefix` (bodies_checkpoint.cpp), bit for bit.
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix);
  /// Bytes per body (capacity not counted).
  [[nodiscard]] static constexpr std::size_t bytes_per_body() {
    return 7 * sizeof(Vec3) + sizeof(Eigen::Quaterniond) + sizeof(Eigen::Matrix3d) +
           2 * sizeof(double) + sizeof(std::uint32_t) + sizeof(std::uint16_t) + sizeof(double);
  }
};

/// v += h F/M and L += h T for every body (a half kick with h = dt/2).
void kick_bodies(BodyStore& b, double h);
/// X += dt V and the free rotation over dt; R and w follow.
void drift_bodies(BodyStore& b, double dt);
/// Places the sub-spheres (positions from `image`, velocities, angular velocities) from their
/// bodies. `image` holds p_i per owned particle (empty: none). `arm` receives R s_i per owned
/// particle (free spheres: 0), which the two functions below reuse until the bodies turn again.
void place_members(const BodyStore& b, ParticleStore& p, const std::vector<Vec3>& image,
                   std::vector<Vec3>& arm);
/// Sets only the sub-spheres' velocities and angular velocities from their bodies.
void update_member_velocities(const BodyStore& b, ParticleStore& p, const std::vector<Vec3>& arm);
/// F_b = M g + sum F_i and T_b = sum (R s_i) x F_i + T_i over the owned sub-spheres.
void gather_loads(BodyStore& b, const ParticleStore& p, const Vec3& gravity,
                  const std::vector<Vec3>& arm);
/// The periodic image p_i = x_i - (X + R s_i) of every owned sub-sphere, rounded to the
/// lattice of the periodic lengths (after the neighbour list wrapped and sorted the positions),
/// and `arm` in the new order.
void member_images(const BodyStore& b, const ParticleStore& p, const Vec3& periodic_length,
                   std::vector<Vec3>& image, std::vector<Vec3>& arm);

/// The size of each particle (owned, halo copy and image) that contact depths are measured
/// against (contact.max_overlap_fraction): a sphere's radius, a sub-sphere's body's
/// volume-equivalent radius (3 M / (4 pi rho))^(1/3), from the body's mass M = rho V that the
/// sub-sphere carries (ParticleStore), so that halo copies need no body. A clump is one particle:
/// it passes through a wall or another particle when its depth nears its own size, not that of
/// its smallest sub-sphere, which may sit deep in the body's union.
void size_radii(const ParticleStore& p, const std::vector<double>& density_of_material,
                std::vector<double>& size);
/// The length a pair's depth is measured against: the smaller of the two sizes (size_radii), at
/// most r_i + r_j, the depth at which the two centres would pass (for spheres: the smaller radius).
[[nodiscard]] inline double pair_depth_scale(double size_i, double size_j, double r_i, double r_j) {
  return std::min(std::min(size_i, size_j), r_i + r_j);
}

/// Energies of the bodies.
struct BodyEnergies {
  double translational = 0, rotational = 0, gravitational = 0;
};
[[nodiscard]] BodyEnergies body_energies(const BodyStore& b, const Vec3& gravity);

[[nodiscard]] inline Eigen::Vector3d to_eigen(const Vec3& a) {
  return {a.x, a.y, a.z};
}
[[nodiscard]] inline Vec3 to_vec3(const Eigen::Vector3d& a) {
  return {a.x(), a.y(), a.z()};
}

} // namespace pulvis::dem
