#pragma once
/// @file wall.hpp
/// @brief A wall: shape, material, prescribed motion, the force and torque it takes, and the
/// contact history of the particles touching it.

#include "dem/contact/contact_state.hpp"
#include "dem/walls/wall_geometry.hpp"
#include "dem/walls/wall_motion.hpp"

#include "base/archive.hpp"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace pulvis::dem {

/// History of a particle's contacts with a multi-contact wall, matched between steps by normal.
struct WallSlots {
  std::array<Vec3, kMaxWallContacts>           normal{};
  std::array<ContactHistory, kMaxWallContacts> history{};
  std::uint8_t                                 count = 0;
  std::uint8_t bonded = 0; ///< bit q: contact q was in contact (a law acting beyond contact)
};

/// What a wall keeps of one particle's contacts, for the particle's move to another rank.
struct WallParticleState {
  ContactHistory single;
  WallSlots      slots;
  std::uint8_t   touching = 0;
};

/// Thermal side of a wall. Adiabatic walls exchange no heat; the others conduct through each
/// contact with the wall-side spreading resistance of the wall material's conductivity.
struct WallThermal {
  enum class Mode { adiabatic, fixed, schedule, callback };
  Mode   mode        = Mode::adiabatic;
  double temperature = 0; ///< fixed [K]
  /// (time [s], temperature [K]) pairs, piecewise linear, held constant outside; absolute time.
  std::vector<std::pair<double, double>> schedule;
  /// Temperature at a contact point (world frame) and time; supplied by the coupling.
  std::function<double(const Vec3&, double)> at_point;
  /// Optional: the wall's conductivity at a contact point (a substrate of several materials);
  /// when set it replaces the wall material's in the contact conductance.
  std::function<double(const Vec3&)> conductivity_at;

  /// Wall temperature at time t and world point p.
  [[nodiscard]] double temperature_at(double t, const Vec3& p) const;
  [[nodiscard]] bool   conducts() const { return mode != Mode::adiabatic; }
};

/// Heat that crossed a callback wall at one particle's contact, accumulated since the last drain.
struct HeatDeposit {
  double energy = 0; ///< [J], > 0 into the powder
  double weight = 0; ///< sum of |Q dt|, for the mean point
  Vec3   point;      ///< sum of |Q dt| x contact point
};

/// The heat a wall exchanged with the particles: the cumulative total and, for callback walls
/// (a coupled substrate), per owned particle since the last drain. Kept apart from the wall's
/// mechanical state so that a thermal replay can restore and redo it alone.
struct WallHeat {
  double                   into_powder = 0; ///< cumulative [J]
  std::vector<HeatDeposit> deposits;        ///< per owned particle (callback walls only)
  std::vector<HeatDeposit> orphans;         ///< of particles removed since the last drain

  /// Records heat q [J] that crossed at world point p into owned particle i.
  void add(std::size_t i, const Vec3& p, double q);
  /// New index k holds old index order[k]; deposits of dropped particles become orphans.
  void reorder(const std::vector<std::uint32_t>& order);
};

class Wall {
public:
  Wall(std::string name, WallGeometry geometry, std::uint16_t material, WallMotion motion = {});

  [[nodiscard]] const std::string&  name() const { return name_; }
  [[nodiscard]] const WallGeometry& geometry() const { return geometry_; }
  [[nodiscard]] const WallMotion&   motion() const { return motion_; }
  [[nodiscard]] std::uint16_t       material() const { return material_; }
  [[nodiscard]] const WallPose&     pose() const { return pose_; }
  [[nodiscard]] bool                multi() const { return multi_; }

  /// Replaces the shape between steps (a build's part, whose top rises as layers fuse); the
  /// contact histories are kept, the candidate list is made again at the next force evaluation.
  /// Not for a rotating wall.
  void reshape(WallGeometry geometry);

  /// Sets the pose for motion time t (time since the spreading started); frozen (at rest, at the
  /// pose of t = 0) while `started` is false.
  void set_time(double t, bool started);

  /// Force and torque (about the wall's reference point: the rotation centre, else the body
  /// origin, moved with the wall) the particles exerted on the wall in the last force evaluation.
  Vec3 force, torque;
  /// Reference point for torques, world frame.
  [[nodiscard]] Vec3 reference() const { return pose_.to_world(pose_.center); }

  // Contact history of owned particle i (resized/permuted with the particles).
  [[nodiscard]] ContactHistory& single(std::size_t i) { return single_[i]; }
  /// 1 while owned particle i touches this (single-contact) wall.
  [[nodiscard]] std::uint8_t& touching(std::size_t i) { return touching_[i]; }
  [[nodiscard]] WallSlots&    slots(std::size_t i) { return slots_[i]; }
  /// Contacts of owned particle i with this wall at the last force evaluation.
  [[nodiscard]] int n_contacts(std::size_t i) const {
    return multi_ ? slots_[i].count : touching_[i];
  }
  /// Owned particles the wall keeps contact data for (the particles' count between builds).
  [[nodiscard]] std::size_t n_particles() const {
    return multi_ ? slots_.size() : touching_.size();
  }
  void                            resize(std::size_t n);
  [[nodiscard]] WallParticleState particle_state(std::size_t i) const;
  void                            set_particle_state(std::size_t i, const WallParticleState& s);
  /// New index k holds old index order[k].
  void reorder(const std::vector<std::uint32_t>& order);

  /// Owned particles that may touch the wall (ascending indices), so that the contact loop
  /// skips the rest: those whose position at the last list build was within r_i + reach +
  /// 1.5 skins of the wall when the list was made. It holds while the neighbour list holds (every
  /// particle within a skin of its build position) and the wall has moved less than half a skin
  /// since (Solver::wall_forces makes it again after every list build and after such a move).
  [[nodiscard]] const std::vector<std::uint32_t>& candidates() const { return candidates_; }
  /// True when the list must be made again: never made, particles reordered or resized since,
  /// or some point of the wall moved by `allowed` or more since it was made
  /// (|T - T_0| + |theta - theta_0| rho_max, rho_max the wall's reach from its rotation centre).
  [[nodiscard]] bool candidates_stale(double allowed) const;
  /// Sets the list (ascending) at the current pose.
  void                      set_candidates(std::vector<std::uint32_t> list);
  [[nodiscard]] std::size_t bytes() const;
  /// The wall's state (pose, load, contact histories, candidate list, heat records) under
  /// `prefix`; the shape, material and motion come from the scene. Reading checks the sizes
  /// against the n_local owned particles.
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix, std::size_t n_local);

  // Heat.
  WallThermal thermal;
  WallHeat    heat; ///< permuted with the particles

private:
  std::string                 name_;
  WallGeometry                geometry_;
  std::uint16_t               material_;
  WallMotion                  motion_;
  WallPose                    pose_;
  bool                        multi_;
  std::vector<ContactHistory> single_;
  std::vector<std::uint8_t>   touching_;
  std::vector<WallSlots>      slots_;
  std::vector<std::uint32_t>  candidates_;
  bool                        candidates_valid_ = false;
  WallPose                    candidates_pose_;
  double                      rotation_reach_ = 0; ///< rho_max [m]; infinite for a plane
};

} // namespace pulvis::dem
