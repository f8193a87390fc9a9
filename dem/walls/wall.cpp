#include "dem/walls/wall.hpp"

#include "dem/particles/reorder.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

namespace pulvis::dem {

Wall::Wall(std::string name, WallGeometry geometry, std::uint16_t material, WallMotion motion)
    : name_(std::move(name)), geometry_(std::move(geometry)), material_(material),
      motion_(std::move(motion)), multi_(multi_contact(geometry_)) {
  set_time(0, false);
  bool turns = false;
  for (const auto& m : motion_.parts())
    turns = turns || std::holds_alternative<RotationMotion>(m);
  if (turns)
    rotation_reach_ = std::holds_alternative<PlaneGeometry>(geometry_)
                          ? INFINITY
                          : wall_reach(geometry_, pose_.center);
}

void Wall::reshape(WallGeometry geometry) {
  PULVIS_CHECK(rotation_reach_ == 0, "wall '{}' turns and cannot change its shape", name_);
  PULVIS_CHECK(multi_contact(geometry) == multi_, "wall '{}' changes its kind of contact", name_);
  geometry_         = std::move(geometry);
  candidates_valid_ = false;
}

bool Wall::candidates_stale(double allowed) const {
  if (!candidates_valid_)
    return true;
  if (!motion_.moves())
    return false;
  double moved = norm(pose_.translation - candidates_pose_.translation);
  if (pose_.angle != candidates_pose_.angle)
    moved += std::abs(pose_.angle - candidates_pose_.angle) * rotation_reach_;
  return !(moved < allowed);
}

void Wall::set_candidates(std::vector<std::uint32_t> list) {
  candidates_       = std::move(list);
  candidates_pose_  = pose_;
  candidates_valid_ = true;
}

void Wall::set_time(double t, bool started) {
  pose_ = motion_.pose(started ? t : 0.0);
  if (!started) {
    pose_.velocity         = {};
    pose_.angular_velocity = 0;
  }
}

double WallThermal::temperature_at(double t, const Vec3& p) const {
  switch (mode) {
  case Mode::adiabatic:
    return 0;
  case Mode::fixed:
    return temperature;
  case Mode::callback:
    return at_point(p, t);
  case Mode::schedule: {
    if (t <= schedule.front().first)
      return schedule.front().second;
    if (t >= schedule.back().first)
      return schedule.back().second;
    auto it              = std::upper_bound(schedule.begin(), schedule.end(), t,
                                            [](double v, const auto& e) { return v < e.first; });
    const auto& [t1, v1] = *it;
    const auto& [t0, v0] = *(it - 1);
    return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
  }
  }
  return 0;
}

void WallHeat::add(std::size_t i, const Vec3& p, double q) {
  into_powder += q;
  if (deposits.empty())
    return;
  HeatDeposit& d = deposits[i];
  d.energy += q;
  d.weight += std::abs(q);
  d.point += p * std::abs(q);
}

void Wall::resize(std::size_t n) {
  candidates_valid_ = false;
  if (thermal.mode == WallThermal::Mode::callback)
    heat.deposits.resize(n);
  if (multi_)
    slots_.resize(n);
  else {
    single_.resize(n);
    touching_.resize(n);
  }
}

WallParticleState Wall::particle_state(std::size_t i) const {
  WallParticleState s;
  if (multi_)
    s.slots = slots_[i];
  else
    s.single = single_[i], s.touching = touching_[i];
  return s;
}

void Wall::set_particle_state(std::size_t i, const WallParticleState& s) {
  candidates_valid_ = false;
  if (multi_)
    slots_[i] = s.slots;
  else
    single_[i] = s.single, touching_[i] = s.touching;
}

void WallHeat::reorder(const std::vector<std::uint32_t>& order) {
  if (deposits.empty())
    return;
  // Deposits of particles that left the run are kept, so that no joule is lost.
  std::vector<char> kept(deposits.size(), 0);
  for (auto o : order)
    kept[o] = 1;
  for (std::size_t k = 0; k < deposits.size(); ++k)
    if (!kept[k] && deposits[k].weight > 0)
      orphans.push_back(deposits[k]);
  apply_order(deposits, order);
}

void Wall::reorder(const std::vector<std::uint32_t>& order) {
  candidates_valid_ = false;
  heat.reorder(order);
  if (multi_) {
    apply_order(slots_, order);
  } else {
    apply_order(single_, order);
    apply_order(touching_, order);
  }
}

std::size_t Wall::bytes() const {
  return single_.capacity() * sizeof(ContactHistory) + touching_.capacity() +
         slots_.capacity() * sizeof(WallSlots) + candidates_.capacity() * sizeof(std::uint32_t);
}

} // namespace pulvis::dem
