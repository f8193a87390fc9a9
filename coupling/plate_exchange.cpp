#include "coupling/plate_exchange.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::coupling {

PlateExchange::PlateExchange(dem::Solver& solver, std::size_t wall, fem::Substrate& substrate,
                             const fem::SubstrateSettings& settings)
    : solver_(solver), wall_(wall), substrate_(substrate), lower_(settings.mesh.lower),
      upper_(settings.mesh.upper) {
  const double h = 0.5 * substrate.info().top_mesh_size;
  nx_            = std::max(2, int(std::ceil((upper_.x - lower_.x) / h)) + 1);
  ny_            = std::max(2, int(std::ceil((upper_.y - lower_.y) / h)) + 1);
  auto& w        = solver_.walls_mutable()[wall_];
  w.thermal.mode     = dem::WallThermal::Mode::callback;
  w.thermal.at_point = [this](const Vec3& p) { return interpolate(p); };
  w.resize(solver_.particles().n_local);  // allocates the per-particle deposits
  read_temperatures();
}

void PlateExchange::read_temperatures() {
  std::vector<Vec3> points;
  points.reserve(std::size_t(nx_) * ny_);
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i)
      points.push_back({lower_.x + (upper_.x - lower_.x) * i / (nx_ - 1),
                        lower_.y + (upper_.y - lower_.y) * j / (ny_ - 1), upper_.z});
  lattice_ = substrate_.temperature_at(points);
}

double PlateExchange::interpolate(const Vec3& p) const {
  // Periodic powder strips may sit slightly outside the plate between list rebuilds: clamp.
  const double u  = std::clamp((p.x - lower_.x) / (upper_.x - lower_.x), 0.0, 1.0) * (nx_ - 1);
  const double v  = std::clamp((p.y - lower_.y) / (upper_.y - lower_.y), 0.0, 1.0) * (ny_ - 1);
  const int    i  = std::min(int(u), nx_ - 2), j = std::min(int(v), ny_ - 2);
  const double fu = u - i, fv = v - j;
  auto         t  = [&](int a, int b) { return lattice_[std::size_t(b) * nx_ + a]; };
  return (1 - fu) * (1 - fv) * t(i, j) + fu * (1 - fv) * t(i + 1, j) + (1 - fu) * fv * t(i, j + 1) +
         fu * fv * t(i + 1, j + 1);
}

void PlateExchange::deposit_and_advance(double dt) {
  auto&             w = solver_.walls_mutable()[wall_];
  std::vector<Vec3> points;
  std::vector<double> joules;
  auto take = [&](dem::HeatDeposit& d) {
    if (d.weight <= 0) return;
    Vec3 p = d.point / d.weight;
    p.x    = std::clamp(p.x, lower_.x, upper_.x);
    p.y    = std::clamp(p.y, lower_.y, upper_.y);
    p.z    = upper_.z;
    points.push_back(p);
    joules.push_back(-d.energy);  // what the powder gained, the substrate lost
    deposited_ -= d.energy;
    d = {};
  };
  for (auto& d : w.deposits) take(d);
  for (auto& d : w.orphan_deposits) take(d);
  w.orphan_deposits.clear();
  substrate_.deposit(points, joules);
  substrate_.advance(dt);
  read_temperatures();
}

} // namespace pulvis::coupling
