#include "dem/wall.hpp"

namespace pulvis::dem {

Wall::Wall(std::string name, WallGeometry geometry, std::uint16_t material, WallMotion motion)
    : name_(std::move(name)), geometry_(std::move(geometry)), material_(material),
      motion_(std::move(motion)), multi_(multi_contact(geometry_)) {
  set_time(0, false);
}

void Wall::set_time(double t, bool started) {
  pose_ = motion_.pose(started ? t : 0.0);
  if (!started) {
    pose_.velocity         = {};
    pose_.angular_velocity = 0;
  }
}

void Wall::resize(std::size_t n) {
  if (multi_)
    slots_.resize(n);
  else {
    single_.resize(n);
    touching_.resize(n);
  }
}

namespace {
template <class T> void apply(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}
} // namespace

void Wall::reorder(const std::vector<std::uint32_t>& order) {
  if (multi_) {
    apply(slots_, order);
  } else {
    apply(single_, order);
    apply(touching_, order);
  }
}

std::size_t Wall::bytes() const {
  return single_.capacity() * sizeof(ContactHistory) + touching_.capacity() + slots_.capacity() * sizeof(WallSlots);
}

} // namespace pulvis::dem
