#include "dem/heat/thermal_replay.hpp"

#include "base/error.hpp"

#include <algorithm>

#include <unordered_map>

namespace pulvis::dem {

void ThermalRecord::IdIndex::index(std::span<const std::uint32_t> ids) {
  for (std::uint32_t k = 0; k < ids.size(); ++k) {
    if (ids[k] >= slot_.size())
      slot_.resize(std::size_t(ids[k]) + 1 + slot_.size() / 2, kNone);
    slot_[ids[k]] = k;
  }
}

void ThermalRecord::IdIndex::clear(std::span<const std::uint32_t> ids) {
  for (auto id : ids)
    slot_[id] = kNone;
}

namespace {
/// Bytes of a vector's storage.
template <class T> std::size_t held(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

/// How often a decomposed record compares its size with the limit (a collective): the window
/// may pass the limit by this many steps' links before it stops.
constexpr std::size_t kLimitEvery = 16;
} // namespace

std::size_t ThermalRecord::Build::bytes() const {
  return held(id) + held(heat_capacity) + held(inv_heat_capacity) + held(radius) + held(material) +
         held(body) + held(area) + held(removed);
}

ThermalRecord::Build ThermalRecord::take_build(const ParticleStore& p) const {
  const auto n  = long(p.n_local);
  auto       of = [n](const auto& v) { return std::vector(v.begin(), v.begin() + n); };
  Build      b;
  b.id                = of(p.id);
  b.heat_capacity     = of(p.heat_capacity);
  b.inv_heat_capacity = of(p.inv_heat_capacity);
  b.radius            = of(p.radius);
  b.material          = of(p.material);
  if (!p.body.empty())
    b.body = of(p.body);
  if (!p.area.empty())
    b.area = of(p.area);
  b.n_remote = p.n_remote;
  if (ranks_)
    b.lists = ranks_->keep_lists();
  return b;
}

void ThermalRecord::begin(const ParticleStore& p, const HeatLedger& ledger,
                          const std::vector<Wall>& walls, bool velocities, ReplayExchange* ranks) {
  ranks_ = ranks;
  if (ranks_)
    ranks_->forget_kept_lists();
  start_ = take_build(p);
  temperature_.assign(p.temperature.begin(), p.temperature.begin() + long(p.n_local));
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
  builds_.clear();
  pending_build_ = -1;
}

void ThermalRecord::on_rebuild(const ParticleStore& p, std::vector<std::uint32_t> removed) {
  if (pending_build_ >= 0) { // two builds before a step: the replay enters the later one only
    auto& earlier = builds_.back().removed;
    removed.insert(removed.begin(), earlier.begin(), earlier.end());
    builds_.pop_back();
  }
  builds_.push_back(take_build(p));
  builds_.back().removed = std::move(removed);
  pending_build_         = long(builds_.size()) - 1;
}

void ThermalRecord::on_step(const HeatIntegrator& heat, const ParticleStore& p, double t) {
  links_.insert(links_.end(), heat.links.begin(), heat.links.end());
  wall_links_.insert(wall_links_.end(), heat.wall_links.begin(), heat.wall_links.end());
  if (velocities_) {
    v_.insert(v_.end(), p.v.begin(), p.v.begin() + long(p.n_local));
    v_end_.push_back(v_.size());
  }
  steps_.push_back({links_.size(), wall_links_.size(), pending_build_, t});
  pending_build_ = -1;
  check_limit();
}

void ThermalRecord::check_limit() {
  if (!std::isfinite(limit_))
    return;
  double held_bytes = double(bytes());
  if (ranks_) { // every rank decides alike, on the sum, every kLimitEvery steps
    if (steps_.size() % kLimitEvery != 0)
      return;
    held_bytes = ranks_->sum(held_bytes);
  }
  if (held_bytes > limit_)
    throw RunError(fmt::format(
        "the thermal record of an implicit coupling window holds {:.2f} GB after {} DEM steps, "
        "above its limit of {:.2f} GB (coupling.record_limit): a shorter coupling.macro_step "
        "needs less, the explicit scheme none",
        held_bytes / 1e9, steps_.size(), limit_ / 1e9));
}

std::size_t ThermalRecord::bytes() const {
  std::size_t b = held(links_) + held(wall_links_) + held(v_) + held(steps_) + start_.bytes() +
                  (ranks_ ? ranks_->kept_bytes() : 0);
  for (const auto& o : builds_)
    b += o.bytes();
  return b;
}

void ThermalRecord::enter_build(const Build& b, std::vector<Wall>& walls, HeatLedger& ledger) {
  ParticleStore& q = scratch_;
  // Where each particle was before the build and is after it, by id (ids are dense: a table).
  before_.index(std::span(q.id.data(), q.n_local));
  after_.index(b.id);
  // As Solver::rebuild: the energy of the particles that left the run leaves with them, summed
  // in their order.
  for (auto id : b.removed) {
    const auto i = before_.find(id);
    PULVIS_ASSERT(i != IdIndex::kNone, "thermal replay: removed particle {} was not here", id);
    ledger.removed_out += q.heat_capacity[i] * (q.temperature[i] - ledger.reference_temperature);
  }
  // Which stay on this rank (kept, in their order, and their place among the kept); the rest left
  // the run or went to another rank, which receives their temperatures (in the first pass they
  // travelled in the migration).
  std::vector<std::uint32_t> kept, place(q.n_local, 0);
  kept.reserve(q.n_local);
  std::vector<double> left; // (id, T) of those that changed rank
  for (std::uint32_t i = 0; i < q.n_local; ++i)
    if (after_.find(q.id[i]) != IdIndex::kNone)
      place[i] = std::uint32_t(kept.size()), kept.push_back(i);
    else if (ranks_)
      left.insert(left.end(), {double(q.id[i]), q.temperature[i]});
  PULVIS_ASSERT(ranks_ || kept.size() + b.removed.size() == q.n_local,
                "thermal replay: a build drops {} particles, {} of them recorded as removed",
                q.n_local - kept.size(), b.removed.size());
  std::unordered_map<std::uint32_t, double> arrived;
  if (ranks_) { // every rank rebuilds at the same step: one all-gather of the movers
    const std::vector<double> all = ranks_->all_gather(left);
    for (std::size_t k = 0; k + 1 < all.size(); k += 2)
      arrived.emplace(std::uint32_t(all[k]), all[k + 1]);
  }
  // The walls' heat records as in the first pass: the kept particles' deposits in their order,
  // the others' become orphans (in their order), arrivals start empty; then the build's order.
  std::vector<double>        t(b.id.size());
  std::vector<std::uint32_t> order(b.id.size());
  std::uint32_t              n_arrived = 0;
  for (std::size_t k = 0; k < b.id.size(); ++k) {
    if (const auto i = before_.find(b.id[k]); i != IdIndex::kNone) {
      t[k]     = q.temperature[i];
      order[k] = place[i];
      continue;
    }
    const auto it = arrived.find(b.id[k]);
    PULVIS_CHECK(it != arrived.end(),
                 "thermal replay: particle {} appears at a build without arriving from a rank",
                 b.id[k]);
    t[k]     = it->second;
    order[k] = std::uint32_t(kept.size()) + n_arrived++;
  }
  before_.clear(std::span(q.id.data(), q.n_local));
  after_.clear(b.id);
  for (auto& w : walls) {
    w.heat.reorder(kept);
    if (w.thermal.mode == WallThermal::Mode::callback)
      w.heat.deposits.resize(b.id.size());
    w.heat.reorder(order);
  }
  load(b, std::move(t));
}

void ThermalRecord::load(const Build& b, std::vector<double> temperature) {
  ParticleStore& q    = scratch_;
  q.id                = b.id;
  q.heat_capacity     = b.heat_capacity;
  q.inv_heat_capacity = b.inv_heat_capacity;
  q.radius            = b.radius;
  q.material          = b.material;
  q.body              = b.body;
  q.area              = b.area;
  q.n_local           = b.id.size();
  q.n_remote          = b.n_remote;
  temperature.resize(q.n_local + q.n_remote); // the halo copies', sent each step
  q.temperature = std::move(temperature);
}

void ThermalRecord::replay(ParticleStore& p, std::vector<Wall>& walls, HeatLedger& ledger,
                           HeatIntegrator& heat, const HeatSettings& s, double dt,
                           const std::vector<std::uint32_t>& replayed,
                           const WallTemperature&            wall_temperature) {
  PULVIS_CHECK(wall_heat_.size() == walls.size(), "thermal replay: {} walls recorded, {} now",
               wall_heat_.size(), walls.size());
  // The thermal fields of the window's start, in the start's order.
  ParticleStore& q = scratch_;
  q.with_heat      = true;
  q.with_clumps    = p.has_clumps();
  load(start_, temperature_);
  ledger = ledger_;
  for (std::size_t k = 0; k < walls.size(); ++k)
    walls[k].heat = wall_heat_[k];
  std::vector<WallHeat*> sinks;
  sinks.reserve(walls.size());
  for (auto& w : walls)
    sinks.push_back(&w.heat);
  if (ranks_)
    ranks_->use_kept_lists(start_.lists);

  std::vector<WallThermalLink> wl;
  std::size_t                  l0 = 0, w0 = 0, v0 = 0;
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    const Step& st = steps_[k];
    if (st.build >= 0) {
      const Build& b = builds_[std::size_t(st.build)];
      enter_build(b, walls, ledger);
      if (ranks_)
        ranks_->use_kept_lists(b.lists);
    }
    if (ranks_) // the owners' temperatures into their copies, as the step's refresh did
      ranks_->refresh_temperatures(q);
    wl.assign(wall_links_.begin() + long(w0), wall_links_.begin() + long(st.wall_links_end));
    for (auto& l : wl)
      if (std::find(replayed.begin(), replayed.end(), l.wall) != replayed.end())
        l.t_wall = wall_temperature(l.point, st.time);
    if (velocities_) {
      q.v.assign(v_.begin() + long(v0), v_.begin() + long(v_end_[k]));
      v0 = v_end_[k];
    }
    heat.advance(q, std::span(links_.data() + l0, st.links_end - l0), wl, sinks, s, dt, ledger);
    l0 = st.links_end;
    w0 = st.wall_links_end;
  }
  // The lists in use are the window's last build's again, which the run has now.
  PULVIS_CHECK(q.n_local == p.n_local && std::equal(q.id.begin(), q.id.end(), p.id.begin(),
                                                    p.id.begin() + long(p.n_local)),
               "thermal replay ends with {} particles in another order than the run's {}",
               q.n_local, p.n_local);
  std::copy(q.temperature.begin(), q.temperature.begin() + long(q.n_local), p.temperature.begin());
}

} // namespace pulvis::dem
