#include "dem/heat/thermal_replay.hpp"

#include "dem/particles/reorder.hpp"

#include "base/error.hpp"

namespace pulvis::dem {

void ThermalRecord::begin(const ParticleStore& p, const HeatLedger& ledger,
                          const std::vector<Wall>& walls, bool velocities) {
  const std::size_t n = p.n_local;
  temperature_.assign(p.temperature.begin(), p.temperature.begin() + long(n));
  heat_capacity_.assign(p.heat_capacity.begin(), p.heat_capacity.begin() + long(n));
  radius_.assign(p.radius.begin(), p.radius.begin() + long(n));
  material_.assign(p.material.begin(), p.material.begin() + long(n));
  ledger_ = ledger;
  wall_heat_.clear();
  for (const auto& w : walls)
    wall_heat_.push_back(w.heat);
  velocities_ = velocities;
  steps_.clear();
  links_.clear();
  wall_links_.clear();
  v_.clear();
  v_end_.clear();
  orders_.clear();
  pending_rebuild_ = -1;
}

void ThermalRecord::on_rebuild(const std::vector<std::uint32_t>& order) {
  orders_.push_back(order);
  pending_rebuild_ = long(orders_.size()) - 1;
}

void ThermalRecord::on_step(const HeatIntegrator& heat, const ParticleStore& p, double t) {
  links_.insert(links_.end(), heat.links.begin(), heat.links.end());
  wall_links_.insert(wall_links_.end(), heat.wall_links.begin(), heat.wall_links.end());
  if (velocities_) {
    v_.insert(v_.end(), p.v.begin(), p.v.begin() + long(p.n_local));
    v_end_.push_back(v_.size());
  }
  steps_.push_back({links_.size(), wall_links_.size(), pending_rebuild_, t});
  pending_rebuild_ = -1;
  if (double(bytes()) > limit_)
    throw RunError(fmt::format(
        "the thermal record of an implicit coupling window holds {:.2f} GB after {} DEM steps, "
        "above "
        "its limit of {:.2f} GB (coupling.record_limit): a shorter coupling.macro_step needs less, "
        "the explicit scheme none",
        double(bytes()) / 1e9, steps_.size(), limit_ / 1e9));
}

std::size_t ThermalRecord::bytes() const {
  std::size_t b = links_.capacity() * sizeof(ThermalLink) +
                  wall_links_.capacity() * sizeof(WallThermalLink) + v_.capacity() * sizeof(Vec3) +
                  steps_.capacity() * sizeof(Step);
  for (const auto& o : orders_)
    b += o.capacity() * sizeof(std::uint32_t);
  return b;
}

void ThermalRecord::replay(ParticleStore& p, std::vector<Wall>& walls, HeatLedger& ledger,
                           HeatIntegrator& heat, const HeatSettings& s, double dt,
                           std::uint32_t wall, const WallTemperature& wall_temperature) {
  PULVIS_CHECK(wall_heat_.size() == walls.size(), "thermal replay: {} walls recorded, {} now",
               wall_heat_.size(), walls.size());
  // The thermal fields of the window's start, in the start's order.
  ParticleStore& q = scratch_;
  q.temperature    = temperature_;
  q.heat_capacity  = heat_capacity_;
  q.radius         = radius_;
  q.material       = material_;
  q.inv_heat_capacity.resize(q.heat_capacity.size());
  for (std::size_t i = 0; i < q.heat_capacity.size(); ++i)
    q.inv_heat_capacity[i] = 1 / q.heat_capacity[i];
  q.n_local = temperature_.size();
  ledger    = ledger_;
  for (std::size_t k = 0; k < walls.size(); ++k)
    walls[k].heat = wall_heat_[k];
  std::vector<WallHeat*> sinks;
  sinks.reserve(walls.size());
  for (auto& w : walls)
    sinks.push_back(&w.heat);

  std::vector<WallThermalLink> wl;
  std::size_t                  l0 = 0, w0 = 0, v0 = 0;
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    const Step& st = steps_[k];
    if (st.rebuild >= 0) {
      // As Solver::rebuild: the energy of the particles dropped leaves with them.
      const auto&       order = orders_[std::size_t(st.rebuild)];
      std::vector<char> kept(q.n_local, 0);
      for (auto o : order)
        kept[o] = 1;
      for (std::size_t i = 0; i < q.n_local; ++i)
        if (!kept[i])
          ledger.removed_out +=
              q.heat_capacity[i] * (q.temperature[i] - ledger.reference_temperature);
      apply_order(q.temperature, order);
      apply_order(q.heat_capacity, order);
      apply_order(q.inv_heat_capacity, order);
      apply_order(q.radius, order);
      apply_order(q.material, order);
      q.n_local = order.size();
      for (auto& w : walls)
        w.heat.reorder(order);
    }
    wl.assign(wall_links_.begin() + long(w0), wall_links_.begin() + long(st.wall_links_end));
    for (auto& l : wl)
      if (l.wall == wall)
        l.t_wall = wall_temperature(l.point, st.time);
    if (velocities_) {
      q.v.assign(v_.begin() + long(v0), v_.begin() + long(v_end_[k]));
      v0 = v_end_[k];
    }
    heat.advance(q, std::span(links_.data() + l0, st.links_end - l0), wl, sinks, s, dt, ledger);
    l0 = st.links_end;
    w0 = st.wall_links_end;
  }
  PULVIS_CHECK(q.n_local == p.n_local, "thermal replay ends with {} particles, the run has {}",
               q.n_local, p.n_local);
  std::copy(q.temperature.begin(), q.temperature.end(), p.temperature.begin());
}

} // namespace pulvis::dem
