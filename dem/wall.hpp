#pragma once
/// @file wall.hpp
/// @brief A wall: shape, material, prescribed motion, the force and torque it takes, and the
/// contact history of the particles touching it.

#include "dem/contact_law.hpp"
#include "dem/wall_geometry.hpp"
#include "dem/wall_motion.hpp"

#include <string>
#include <vector>

namespace pulvis::dem {

/// History of a particle's contacts with a multi-contact wall, matched between steps by normal.
struct WallSlots {
  std::array<Vec3, kMaxWallContacts>           normal{};
  std::array<ContactHistory, kMaxWallContacts> history{};
  std::uint8_t                                 count = 0;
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
  [[nodiscard]] std::uint8_t&   touching(std::size_t i) { return touching_[i]; }
  [[nodiscard]] WallSlots&      slots(std::size_t i) { return slots_[i]; }
  void resize(std::size_t n);
  /// New index k holds old index order[k].
  void reorder(const std::vector<std::uint32_t>& order);
  [[nodiscard]] std::size_t bytes() const;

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
};

} // namespace pulvis::dem
