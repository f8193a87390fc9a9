#include "dem/engine/solver.hpp"

#include "dem/engine/overlap_diagnosis.hpp"

#include "base/error.hpp"
#include "base/log.hpp"
#include "dem/contact/cohesion.hpp"
#include "dem/engine/pair_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace pulvis::dem {

Solver::Solver(SolverSettings settings, ParticleStore particles, std::vector<Wall> walls,
               BodyStore bodies)
    : settings_(std::move(settings)), particles_(std::move(particles)), walls_(std::move(walls)),
      bodies_(std::move(bodies)),
      pairs_(settings_.materials, settings_.contact,
             ConductionOptions{settings_.heat.radius_exponent}, settings_.core,
             settings_.max_overlap_fraction, settings_.damping_limit),
      law_(make_contact_law(settings_.contact)) {
  PULVIS_CHECK(settings_.dt > 0, "time step must be positive, got {}", settings_.dt);
  PULVIS_CHECK(settings_.skin > 0, "Verlet skin must be positive, got {}", settings_.skin);
  for (std::size_t i = 0; i < particles_.n_local; ++i)
    PULVIS_CHECK(particles_.material[i] < settings_.materials.size(),
                 "particle {} has material index {} of {}", particles_.id[i],
                 particles_.material[i], settings_.materials.size());
  PULVIS_CHECK(bodies_.empty() || particles_.has_clumps(), "{} bodies without sub-spheres",
               bodies_.size());
  if (particles_.has_clumps())
    for (std::size_t i = 0; i < particles_.n_local; ++i)
      PULVIS_CHECK(particles_.body[i] == ParticleStore::kFree ||
                       particles_.body[i] < bodies_.size(),
                   "particle {} belongs to body {} of {}", particles_.id[i], particles_.body[i],
                   bodies_.size());
  for (auto& w : walls_) {
    PULVIS_CHECK(w.material() < settings_.materials.size(), "wall '{}' has an unknown material",
                 w.name());
    w.resize(particles_.n_local);
  }
  if (settings_.heat.enabled) {
    PULVIS_CHECK(particles_.has_heat() && particles_.heat_capacity.size() == particles_.n_local,
                 "a scene with heat needs a temperature and heat capacity for every particle");
    // 1/C kept beside C for the update; recomputed here in case C was set directly.
    auto& p = particles_;
    p.inv_heat_capacity.resize(p.n_local);
    for (std::size_t i = 0; i < p.n_local; ++i) {
      PULVIS_CHECK(p.heat_capacity[i] > 0, "particle {} has heat capacity {}", p.id[i],
                   p.heat_capacity[i]);
      p.inv_heat_capacity[i] = 1.0 / p.heat_capacity[i];
    }
    if (!bodies_.empty()) { // one temperature per body: its sub-spheres' capacity-weighted mean
      std::vector<double> ct(bodies_.size(), 0.0), c(bodies_.size(), 0.0);
      for (std::size_t i = 0; i < p.n_local; ++i)
        if (p.is_member(i))
          ct[p.body[i]] += p.heat_capacity[i] * p.temperature[i],
              c[p.body[i]] += p.heat_capacity[i];
      for (std::size_t i = 0; i < p.n_local; ++i)
        if (p.is_member(i))
          p.temperature[i] = ct[p.body[i]] / c[p.body[i]];
    }
    double sum = 0;
    for (double t : particles_.temperature)
      sum += t;
    ledger_.reference_temperature = particles_.n_local ? sum / double(particles_.n_local) : 0;
    ledger_.stored_initial        = ledger_.stored(particles_);
    ledger_.wall_in.assign(walls_.size(), 0.0);
  }
  // A law with twisting keeps each pair's twist angle; the others do not carry it.
  std::visit([&]<class Law>(const Law&) { neighbors_.keep_twist(Law::twisting_type::active); },
             law_);
  set_reach(); // from every particle, before a decomposition keeps this rank's
  for (std::size_t i = 0; i < particles_.n_local; ++i)
    if (particles_.is_member(i))
      body_reach_ = std::max(body_reach_, norm(particles_.body_offset[i]));
  rest_margin_ = body_reach_;
  if (settings_.decomposition != MPI_COMM_NULL) {
    int ranks = 1;
    MPI_Comm_size(settings_.decomposition, &ranks);
    if (ranks > 1) {
      PULVIS_CHECK(particles_.n_ghost() == 0, "a decomposition needs particles without ghosts");
      halo_ = std::make_shared<Halo>(settings_.decomposition, settings_.domain);
      if (bodies_.empty())
        halo_->distribute(particles_);
      else
        particles_.remove_if(keep_own_bodies());
      neighbors_.set_radius_bound(r_max_);
      for (auto& w : walls_)
        w.resize(particles_.n_local);
      if (settings_.heat.enabled) { // T_ref is every rank's, the initial store this rank's
        ledger_.stored_initial = ledger_.stored(particles_);
        heat_.set_exchange(halo_.get());
      }
    }
  }
  rebuild();
  compute_forces();
}

std::pair<double, double> Solver::reaches(const SolverSettings& settings, const PairTable& pairs,
                                          double r_max, const std::vector<char>& used,
                                          const std::vector<std::uint16_t>& walls) {
  const auto& models = settings.contact;
  if (!has_cohesion(models))
    return {0.0, 0.0};
  // The softest state reachable breaks last (xi_c grows as E*^(-2/3)).
  const double soft  = settings.heat.softening ? settings.heat.minimum_fraction : 1.0;
  auto         reach = [&](std::size_t a, std::size_t b, double r_star) {
    PairParams pp = pairs(a, b);
    soften(pp, soft);
    return std::max(interaction_reach(models, pairs(a, b), r_star),
                            interaction_reach(models, pp, r_star));
  };
  double pair = 0, wall = 0;
  for (std::size_t a = 0; a < used.size(); ++a) {
    if (!used[a])
      continue;
    for (std::size_t b = 0; b < used.size(); ++b)
      if (used[b])
        pair = std::max(pair, reach(a, b, 0.5 * r_max));
    for (const auto m : walls)
      wall = std::max(wall, reach(a, m, r_max));
  }
  return {pair, wall};
}

void Solver::set_reach() {
  const auto&       q     = particles_;
  double            r_max = 0;
  std::vector<char> used(settings_.materials.size(), 0);
  for (std::size_t i = 0; i < q.n_local; ++i) {
    r_max               = std::max(r_max, q.radius[i]);
    used[q.material[i]] = 1;
  }
  r_max_ = r_max;
  neighbors_.set_class_reference(r_max);
  std::vector<std::uint16_t> walls;
  for (const auto& w : walls_)
    walls.push_back(w.material());
  std::tie(pair_reach_, wall_reach_) = reaches(settings_, pairs_, r_max, used, walls);
  neighbors_.set_reach(pair_reach_);
}

void Solver::update_sizes() {
  if (!particles_.has_clumps())
    return;
  std::vector<double> density;
  for (const auto& m : settings_.materials)
    density.push_back(m.density);
  size_radii(particles_, density, size_radius_);
}

void Solver::start_motion() {
  if (motion_started_)
    return;
  motion_started_ = true;
  motion_origin_  = t_;
}

void Solver::remove_outside(std::vector<char>& remove, std::size_t& n_out) {
  auto& p = particles_;
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (!settings_.domain.contains(p.x[i])) {
      if (remove.empty())
        remove.assign(p.n_local, 0);
      remove[i] = 1;
    }
  if (!remove.empty() && !bodies_.empty()) {
    // A body leaves with all its sub-spheres as soon as one of them is out.
    std::vector<char> gone(bodies_.size(), 0);
    for (std::size_t i = 0; i < p.n_local; ++i)
      if (remove[i] && p.body[i] != ParticleStore::kFree)
        gone[p.body[i]] = 1;
    for (std::size_t i = 0; i < p.n_local; ++i)
      if (p.body[i] != ParticleStore::kFree && gone[p.body[i]])
        remove[i] = 1;
    bodies_.remove_if(gone, p);
  }
  for (char r : remove)
    n_out += r != 0;
}

void Solver::rebuild() {
  auto&             p       = particles_;
  std::vector<char> remove  = std::move(taken_); // whole bodies (take_out)
  const std::size_t n_taken = std::size_t(std::count(remove.begin(), remove.end(), char(1)));
  taken_.clear();
  std::size_t n_out = 0;
  remove_outside(remove, n_out); // counts the taken too
  if (settings_.heat.enabled && n_out > 0)
    for (std::size_t i = 0; i < p.n_local; ++i)
      if (remove[i])
        ledger_.removed_out +=
            p.heat_capacity[i] * (p.temperature[i] - ledger_.reference_temperature);
  if (!bodies_.empty()) {
    // Bodies' centres into the periodic box, their sub-spheres placed without images; the list
    // then wraps the sub-spheres, and the images it chose are kept for the steps until the next
    // build (a sub-sphere stays on its side of the boundary while its body moves).
    for (auto& x : bodies_.x)
      x = settings_.domain.wrap(x);
    place_members(bodies_, p, {}, arms_);
  }
  std::vector<std::uint32_t> removed; // for a thermal replay, which moves temperatures by id
  if (record_)
    for (std::size_t i = 0; i < remove.size(); ++i)
      if (remove[i])
        removed.push_back(p.id[i]);
  std::vector<std::uint32_t> order;
  neighbors_.set_rest_below(rest_below()); // frozen pairs: only those in contact are listed
  if (halo_) {
    // Histories by pair id first (they travel with the particles), then the moves, then the list
    // with this build's halo copies.
    neighbors_.stash_histories(p);
    p.clear_ghosts();
    if (!p.has_clumps()) { // the scene's, not this rank's bodies: the ranks' collectives match
      halo_->rebalance(p, {}, particle_loads());
      halo_->migrate(p, walls_, neighbors_, remove);
    } else {
      migrate_with_bodies(remove);
    }
    // A sub-sphere lies up to body_reach_ outside its body's slab.
    const double cut = 2 * r_max_ + pair_reach_ + settings_.skin + body_reach_;
    neighbors_.set_halo_width(cut);
    order = neighbors_.build(p, halo_->local_domain(), settings_.skin, {},
                             [&](ParticleStore& q) { halo_->exchange_ghosts(q, cut); });
  } else {
    order = neighbors_.build(p, settings_.domain, settings_.skin, remove);
  }
  if (!bodies_.empty()) {
    Vec3 lengths;
    for (int a = 0; a < 3; ++a)
      lengths[a] = settings_.domain.periodic[a] ? settings_.domain.length()[a] : 0;
    member_images(bodies_, p, lengths, images_, arms_);
  }
  for (auto& w : walls_)
    w.reorder(order);
  update_sizes();
  if (record_)
    record_->on_rebuild(p, std::move(removed));
  n_removed_ += n_out - n_taken;
}

void Solver::step() {
  auto&        p  = particles_;
  const double dt = settings_.dt, half = 0.5 * dt;
  for_free([&](std::size_t i) {
    p.v[i] += p.force[i] * (half * p.inv_mass[i]);
    p.omega[i] += p.torque[i] * (half * p.inv_inertia[i]);
    p.x[i] += p.v[i] * dt;
  });
  if (!bodies_.empty()) {
    kick_bodies(bodies_, half);
    drift_bodies(bodies_, dt);
    place_members(bodies_, p, images_, arms_);
  }
  t_ += dt;
  ++steps_;
  for (auto& w : walls_)
    w.set_time(t_ - motion_origin_, motion_started_);
  bool stale = false;
  if (!halo_)
    stale = neighbors_.needs_rebuild(p);
  else if (decided_ahead_) // by the last step's last collective
    stale = stale_ahead_, decided_ahead_ = false;
  else
    stale = stale_over_ranks(largest_displacements([&](std::size_t i) { return p.x[i]; }));
  if (stale) {
    if (halo_) { // one rank's failure stops every rank, with its message
      std::string error;
      try {
        check_state();
      } catch (const RunError& e) {
        error = e.what();
      }
      halo_->check(error);
    } else {
      check_state();
    }
    rebuild();
  } else {
    if (halo_)
      halo_->refresh(p);
    p.update_ghosts();
  }
  compute_forces();
  for_free([&](std::size_t i) {
    p.v[i] += p.force[i] * (half * p.inv_mass[i]);
    p.omega[i] += p.torque[i] * (half * p.inv_inertia[i]);
  });
  if (!bodies_.empty()) {
    kick_bodies(bodies_, half);
    update_member_velocities(bodies_, p, arms_);
  }
  // Over ranks, the step's checks ride on its last collective (the heat's sub-step count, if
  // any): the largest overlap and, for the next step's rebuild decision, the two largest
  // displacements its drift will give (computed ahead as the drift computes them; clumps, whose
  // sub-spheres follow their bodies, decide at the drift).
  std::array<double, 3> checks{max_overlap_, 0, 0};
  const bool            ahead = halo_ && !p.has_clumps(); // alike on every rank
  if (ahead) {
    const auto d = largest_displacements([&](std::size_t i) {
      const Vec3 v = p.v[i] + p.force[i] * (half * p.inv_mass[i]);
      return p.x[i] + v * dt;
    });
    checks[1] = d.first, checks[2] = d.second;
  }
  const std::span<const double> mine(checks.data(), ahead ? 3 : 1);
  if (halo_ && settings_.heat.enabled)
    halo_->carry(mine);
  if (settings_.heat.enabled) {
    if (record_)
      record_->on_step(heat_, p, t_);
    heat_.advance(
        p, walls_, settings_.heat, dt, ledger_,
        links_recorded_ ? std::function<void()>{} : [this] { make_links(); });
    if (softening_.floored && !floor_warned_) {
      floor_warned_ = true;
      log_warn(
          "E*(T) reached its floor of {:g} E0* at a contact temperature of {:.2f} K (t = {:.4e} "
          "s): the softening law would give a non-positive modulus above {:.2f} K; contacts "
          "use the floor from here on",
          settings_.heat.minimum_fraction, softening_.floored_at, t_,
          settings_.heat.floor_temperature());
    }
  }
  double worst = max_overlap_;
  if (halo_) {
    std::vector<double>        gathered; // without heat: this step's own collective
    const std::vector<double>& all =
        settings_.heat.enabled ? halo_->carried() : (gathered = halo_->all_gather_equal(mine));
    PULVIS_ASSERT(all.size() == mine.size() * std::size_t(halo_->size()),
                  "the step's checks: {} values from the ranks", all.size());
    TwoLargest d;
    for (std::size_t k = 0; k < all.size(); k += mine.size()) {
      worst = std::max(worst, all[k]);
      for (std::size_t m = 1; m < mine.size(); ++m) // every rank's two largest displacements
        d.take(all[k + m]);
    }
    if (ahead) {
      stale_ahead_   = neighbors_.stale_after(d.first, d.second);
      decided_ahead_ = true;
    }
  }
  if (settings_.core.enabled && !core_warned_ &&
      worst > settings_.core.onset * settings_.max_overlap_fraction) {
    core_warned_ = true; // `worst` is every rank's: one warning, from the first rank
    if (!halo_ || halo_->rank() == 0)
      log_warn("a contact reached the stiff core at t = {:.4e} s ({:.0f} % of the smaller "
               "radius, the core from {:.0f} %): beyond the soft law's range, it is held by the "
               "core's spring (contact.core; docs/clumps.md)",
               t_, 100 * worst, 100 * settings_.core.onset * settings_.max_overlap_fraction);
  }
  if (worst > settings_.max_overlap_fraction && halo_) {
    halo_->check(max_overlap_ > settings_.max_overlap_fraction ? unstable_message() : "");
  } else if (worst > settings_.max_overlap_fraction)
    throw RunError(unstable_message());
}

std::vector<std::uint32_t> Solver::particle_loads() const {
  // Units of about 3.7 ns on the machine of the fit (docs/performance.md): 26 ns a particle,
  // 11 ns a listed pair, 28 ns more when it touches, 117 ns a wall contact.
  constexpr std::uint32_t kParticle = 7, kListedPair = 3, kPairContact = 8, kWallContact = 32;
  // A frozen particle (freeze_below) is not integrated and its contacts with frozen partners
  // and walls cost no law: counted as a listed pair each (an estimate, not fitted).
  const std::size_t          n = particles_.n_local;
  std::vector<std::uint32_t> load(n, kParticle);
  const auto&                offsets  = neighbors_.offsets();
  const auto&                touching = neighbors_.touching_flags();
  const bool                 any      = frozen_below_ > -INFINITY;
  std::vector<char>          rest(n, 0);
  if (any)
    for (std::size_t i = 0; i < n; ++i)
      rest[i] = frozen(i);
  if (offsets.size() == n + 1) // the list of the last build: the present order
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k)
        load[i] += kListedPair + (touching[k] && !rest[i] ? kPairContact : 0);
  for (const auto& w : walls_)
    if (w.n_particles() == n)
      for (std::size_t i = 0; i < n; ++i)
        load[i] += (rest[i] ? kListedPair : kWallContact) * std::uint32_t(w.n_contacts(i));
  return load;
}

bool Solver::stale_over_ranks(TwoLargest mine) const {
  const double              local[2] = {mine.first, mine.second};
  const std::vector<double> all      = halo_->all_gather_equal(local);
  TwoLargest                d;
  for (double x : all)
    d.take(x);
  return neighbors_.stale_after(d.first, d.second);
}

std::string Solver::unstable_message() const {
  return std::string(fmt::format(
      "unstable at t = {:.6e} s (step {}): a contact overlaps {:.0f} % of the smaller {} "
      "(limit {:.0f} %): {}",
      t_, steps_, 100 * max_overlap_,
      particles_.has_clumps() ? "particle's radius (a clump's: its volume-equivalent radius)"
                              : "radius",
      100 * settings_.max_overlap_fraction,
      diagnose_overlap(particles_, neighbors_, walls_, settings_, t_, sizes())));
}

void Solver::record_thermal(ThermalRecord* record) {
  PULVIS_CHECK(!record || settings_.heat.enabled, "a thermal record needs a scene with heat");
  record_ = record;
  if (record_)
    record_->begin(particles_, ledger_, walls_,
                   settings_.heat.convection && settings_.heat.ranz_marshall, halo_.get());
}

void Solver::replay_thermal(ThermalRecord& record, const std::vector<std::uint32_t>& replayed,
                            const ThermalRecord::WallTemperature& t_wall) {
  record.replay(particles_, walls_, ledger_, heat_, settings_.heat, settings_.dt, replayed, t_wall);
}

void Solver::run_steps(long n) {
  for (long k = 0; k < n; ++k)
    step();
}

void Solver::check_state() const {
  const auto& p = particles_;
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (!std::isfinite(p.x[i].x + p.x[i].y + p.x[i].z + p.v[i].x + p.v[i].y + p.v[i].z))
      throw RunError(fmt::format("unstable at t = {:.6e} s (step {}): particle {} has a "
                                 "non-finite position or velocity",
                                 t_, steps_, p.id[i]));
  if (settings_.heat.enabled)
    for (std::size_t i = 0; i < p.n_local; ++i)
      if (!(p.temperature[i] > 0) || !std::isfinite(p.temperature[i]))
        throw RunError(
            fmt::format("thermally unstable at t = {:.6e} s (step {}): particle {} has the "
                        "temperature {:g} K. With a coupled substrate: see the "
                        "amplification factor in `pulvis check`",
                        t_, steps_, p.id[i], p.temperature[i]));
}

void Solver::compute_forces() {
  auto& p = particles_;
  std::fill(p.force.begin(), p.force.end(), Vec3{});
  std::fill(p.torque.begin(), p.torque.end(), Vec3{});
  for_free([&](std::size_t i) { p.force[i] = settings_.gravity * p.mass(i); });
  max_overlap_ = 0;
  n_contacts_  = 0;
  heat_.links.clear();
  heat_.wall_links.clear();
  // The links are kept only for what reads them: heat sub-steps and a thermal record. The sums
  // of an ordinary step come out of the pair kernel directly (1.3 % of the dense bed's time with
  // heat went into links no one read, docs/performance.md).
  links_recorded_ =
      settings_.heat.enabled && (keep_links_ || record_ || heat_.wants_links(settings_.dt));
  if (links_recorded_)
    heat_.links.reserve(neighbors_.n_pairs());
  // Over ranks, the halo copies' forces (and heat sums) go back after the walls (which touch
  // owned particles only): one message per step, which waits for the other ranks once.
  if (settings_.heat.enabled) {
    pair_forces<true>();
    p.fold_ghost_forces();
    std::visit([&]<class Law>(const Law&) { wall_forces<Law, true>(); }, law_);
    if (halo_) {
      auto& sums = heat_.pair_sums();
      halo_->fold_forces(p, sums.rate, sums.conductance);
      sums.folded = true;
    }
  } else {
    pair_forces<false>();
    p.fold_ghost_forces();
    std::visit([&]<class Law>(const Law&) { wall_forces<Law, false>(); }, law_);
    if (halo_)
      halo_->fold_forces(p);
  }
  if (!bodies_.empty())
    gather_loads(bodies_, p, settings_.gravity, arms_);
  if (frozen_below_ > -INFINITY)
    hold_frozen();
}

void Solver::hold_frozen() {
  // Sub-spheres too: their forces are already summed into their bodies', their velocities
  // follow their bodies' (held below).
  auto& p = particles_;
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (frozen(i))
      p.force[i] = p.torque[i] = p.v[i] = p.omega[i] = Vec3{};
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    if (bodies_.x[b].z < frozen_below_)
      bodies_.force[b] = bodies_.torque[b] = bodies_.v[b] = bodies_.l[b] = bodies_.omega[b] = {};
}

void Solver::freeze_below(double z) {
  PULVIS_CHECK(!settings_.domain.periodic[2], "freezing below a height needs a z that is not "
                                              "periodic");
  if (!(z > frozen_below_))
    return;
  frozen_below_ = z;
  hold_frozen(); // at rest from now: the next step's first kick moves nothing frozen
}

std::size_t Solver::n_frozen() const {
  std::size_t n = 0;
  if (frozen_below_ > -INFINITY)
    for (std::size_t i = 0; i < particles_.n_local; ++i)
      n += frozen(i);
  return halo_ ? std::size_t(halo_->sum(double(n))) : n;
}

template <bool Heat> void Solver::pair_forces() {
  PairHeat heat{&settings_.heat, &heat_.links, &softening_,
                Heat ? &heat_.begin_pair_sums(particles_.n_local + particles_.n_remote) : nullptr};
  heat.record_links = links_recorded_;
  const PairStats s = dem::pair_forces(law_, particles_, neighbors_, pairs_, settings_.dt,
                                       Heat ? &heat : nullptr, pair_reach_, sizes(), rest_below());
  max_overlap_      = std::max(max_overlap_, s.max_overlap);
  n_contacts_ += s.n_contacts;
}

void Solver::make_links() {
  ++links_made_after_;
  heat_.links.clear();
  heat_.links.reserve(neighbors_.n_pairs());
  PairHeat heat{&settings_.heat, &heat_.links, &softening_, nullptr};
  heat.links_only = true;
  (void)dem::pair_forces(law_, particles_, neighbors_, pairs_, settings_.dt, &heat, pair_reach_,
                         sizes(), rest_below());
}

template <class Law, bool Heat> void Solver::wall_forces() {
  for (std::uint32_t k = 0; k < walls_.size(); ++k) {
    Wall& w  = walls_[k];
    w.force  = {};
    w.torque = {};
    std::visit([&](const auto& g) { wall_forces<Law, Heat>(w, k, g); }, w.geometry());
  }
}

template <class Law, bool Heat, class Geometry>
void Solver::wall_forces(Wall& w, std::uint32_t index, const Geometry& g) {
  auto&          p      = particles_;
  const double   dt     = settings_.dt;
  const WallPose pose   = w.pose();
  const bool     turned = pose.rotated();
  const Vec3     w_wall = pose.axis * pose.angular_velocity;
  const Vec3     ref    = w.reference();
  const auto     mat_w  = w.material();
  WallContact    buf[kMaxWallContacts];
  double         max_ov  = 0;
  std::size_t    n_touch = 0;
  // A law acting beyond contact sees the wall within its reach: the search inflates the sphere
  // by it, and the overlap is corrected back (negative: a gap).
  const double  reach = Law::reaches ? wall_reach_ : 0.0;
  const double* size  = sizes();
  if (w.candidates_stale(0.5 * settings_.skin))
    find_wall_candidates(w, g, reach);
  const bool any_frozen = frozen_below_ > -INFINITY;
  for (const std::uint32_t i : w.candidates()) {
    const double ri   = p.radius[i];
    const bool   rest = any_frozen && frozen(i); // conduction only (freeze_below)
    const Vec3   xb   = turned ? pose.to_body(p.x[i]) : p.x[i] - pose.translation;
    const int    nc   = contacts(g, xb, ri + reach, buf);
    if (!w.multi()) {
      std::uint8_t& touch = w.touching(i);
      if (nc == 0) {
        if (touch) { // the contact just ended: forget its history
          w.single(i) = ContactHistory{};
          touch       = 0;
        }
        continue;
      }
      if constexpr (!Law::reaches)
        touch = 1;
    }
    WallSlots* slots = w.multi() ? &w.slots(i) : nullptr;
    WallSlots  next;
    unsigned   taken = 0;
    for (int q = 0; q < nc; ++q) {
      const WallContact& wc = buf[q];
      ContactState       c;
      c.n               = turned ? pose.direction_to_world(wc.normal) : wc.normal;
      c.overlap         = wc.overlap - reach;
      c.r_star          = ri;
      c.m_star          = p.mass(i);
      c.arm_i           = ri - wc.overlap;
      c.arm_j           = 0;
      const Vec3 point  = p.x[i] - c.n * c.arm_i;
      c.v_rel           = p.v[i] - cross(p.omega[i] * c.arm_i, c.n) - pose.velocity_at(point);
      c.omega_rel       = p.omega[i] - w_wall;
      c.inv_inertia_sum = p.inv_inertia[i];
      c.depth_scale     = size[i];
      ContactHistory* h = nullptr;
      if (slots) {
        // Carry the history of the previous contact whose normal is closest (within ~25 deg).
        // Each previous slot is carried to at most one current contact.
        ContactHistory carried{};
        double         best = 0.9;
        int            from = -1;
        for (int s = 0; s < slots->count; ++s) {
          const double a = dot(slots->normal[s], c.n);
          if (!(taken & (1u << s)) && a > best)
            best = a, from = s;
        }
        if (from >= 0) {
          carried = slots->history[from];
          taken |= 1u << from;
          c.bonded = (slots->bonded >> from) & 1u;
        }
        next.normal[q]  = c.n;
        next.history[q] = carried;
        h               = &next.history[q];
      } else {
        h        = &w.single(i);
        c.bonded = w.touching(i) != 0;
      }
      const PairParams& pp = pairs_(p.material[i], mat_w);
      ContactResult     r;
      if constexpr (Heat) {
        const bool   conducts = w.thermal.conducts() && pp.conduction > 0;
        const double t_wall   = conducts ? w.thermal.temperature_at(t_, point) : p.temperature[i];
        PairParams   soft;
        const PairParams* used = &pp;
        if (settings_.heat.softening) {
          soft = pp;
          softening_.apply(settings_.heat, soft, 0.5 * (p.temperature[i] + t_wall));
          used = &soft;
        }
        r = rest ? Law::at_rest(*used, c) : Law::evaluate(*used, c, *h, dt);
        if (conducts && r.contact) {
          double conductance = contact_conductance(pp.conduction, r.radius);
          if (w.thermal.conductivity_at) // the wall's local k_w in place of its material's
            conductance *= local_wall_factor(
                settings_.materials[p.material[i]].thermal_conductivity,
                settings_.materials[mat_w].thermal_conductivity, w.thermal.conductivity_at(point));
          heat_.wall_links.push_back({std::uint32_t(i), index, conductance, t_wall, point});
        }
      } else {
        r = rest ? Law::at_rest(pp, c) : Law::evaluate(pp, c, *h, dt);
      }
      p.force[i] += r.force;
      p.torque[i] += r.torque_i;
      w.force -= r.force;
      w.torque += cross(point - ref, -r.force) + r.torque_j;
      max_ov = std::max(max_ov, c.overlap / size[i]);
      if constexpr (Law::reaches) {
        if (slots)
          next.bonded |= std::uint8_t(r.contact) << q;
        else
          w.touching(i) = r.contact;
      }
      n_touch += r.contact;
    }
    if (slots) {
      next.count = std::uint8_t(nc);
      *slots     = next;
    }
  }
  max_overlap_ = std::max(max_overlap_, max_ov);
  n_contacts_ += n_touch;
}

template <class Geometry>
void Solver::find_wall_candidates(Wall& w, const Geometry& g, double reach) {
  // Measured from the particles' positions at the last list build, which each stays within a
  // skin of while the list holds (NeighborList::needs_rebuild), with a margin of 1.5 skins: that
  // skin, and half a skin that the wall may move before the list is made again.
  auto&                      p      = particles_;
  const auto&                x0     = neighbors_.positions_at_build();
  const WallPose             pose   = w.pose();
  const bool                 turned = pose.rotated();
  const double               margin = reach + 1.5 * settings_.skin;
  WallContact                buf[kMaxWallContacts];
  std::vector<std::uint32_t> list;
  PULVIS_ASSERT(x0.size() == p.n_local, "wall candidates need the list's build positions");
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const Vec3 xb = turned ? pose.to_body(x0[i]) : x0[i] - pose.translation;
    if (contacts(g, xb, p.radius[i] + margin, buf) > 0) {
      list.push_back(std::uint32_t(i));
    } else if (w.multi()) { // out of reach: any contact it had has ended
      w.slots(i) = WallSlots{};
    } else if (w.touching(i)) {
      w.single(i)   = ContactHistory{};
      w.touching(i) = 0;
    }
  }
  w.set_candidates(std::move(list));
}

Energies Solver::energies() const {
  const auto& p = particles_;
  Energies    e;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    if (p.is_member(i))
      continue;
    const double m = p.mass(i);
    e.translational += 0.5 * m * norm2(p.v[i]);
    e.rotational += 0.5 / p.inv_inertia[i] * norm2(p.omega[i]);
    e.gravitational -= m * dot(settings_.gravity, p.x[i]);
  }
  const BodyEnergies be = body_energies(bodies_, settings_.gravity);
  e.translational += be.translational;
  e.rotational += be.rotational;
  e.gravitational += be.gravitational;
  // The stored (reversible) energy of every pair and wall contact the law acts on, on the branch
  // the contact is on. A formed contact (touching, or held by the bonded flag its history keeps:
  // an adhesive neck at a negative overlap, Law::in_contact) holds the normal model's U(xi)
  // (hertz.hpp, dmt.hpp, jkr.hpp), the stiff core's, and with van der Waals the gap's U(0); a
  // pair apart holds van der Waals' U(s) within the cut-off (hamaker.hpp), 0 beyond. dU/dxi is
  // the elastic force on each branch, so KE + PE changes only by the dashpots' work and, where
  // the branch changes (JKR's snap-in at touch and break at xi_c), by the jump of U between the
  // branches: the energy the hysteresis dissipates (jkr.hpp; the ledger of
  // tests/verification/test_energy_audit.cpp). The flags are those of the last force evaluation,
  // at these positions (before any, every touching pair is formed, as the first will find).
  std::visit(
      [&]<class Law>(const Law&) {
        using N            = typename Law::normal_type;
        using V            = typename Law::van_der_waals_type;
        const double* size = sizes();
        const double  dt   = settings_.dt;
        // U of a contact (formed: xi may be < 0 for an adhesive law) or of a gap (-xi).
        auto stored = [&](const PairParams& pp, double xi, double r_star, bool formed, double l,
                          double m_star) {
          double u = 0;
          if (formed)
            u = N::energy(pp, xi, r_star) + overlap_core_energy(pp.core, xi, l, m_star, dt);
          if constexpr (V::active)
            u += V::energy(pp, formed ? 0.0 : -xi, r_star);
          return u;
        };
        const std::uint8_t* touching = neighbors_.touching_flags().data();
        const double        pair_gap = Law::reaches ? pair_reach_ : 0.0;
        const double        wall_gap = Law::reaches ? wall_reach_ : 0.0;
        for (std::size_t i = 0; i < p.n_local; ++i) {
          for (std::uint32_t k = neighbors_.begin(i); k < neighbors_.end(i); ++k) {
            const std::uint32_t j    = neighbors_.partner(k);
            const double        rsum = p.radius[i] + p.radius[j];
            const double        dist = norm(p.x[i] - p.x[j]);
            if (!(dist < rsum + pair_gap))
              continue;
            const double xi     = rsum - dist;
            const bool   formed = Law::reaches ? xi >= 0 || touching[k] != 0 : xi > 0;
            e.elastic +=
                stored(pairs_(p.material[i], p.material[j]), xi, p.radius[i] * p.radius[j] / rsum,
                       formed, pair_depth_scale(size[i], size[j], p.radius[i], p.radius[j]),
                       1 / (p.inv_mass[i] + p.inv_mass[j]));
          }
          for (const auto& w : walls_) {
            WallContact buf[kMaxWallContacts];
            const auto& pose = w.pose();
            const int   nc =
                wall_contacts(w.geometry(), pose.to_body(p.x[i]), p.radius[i] + wall_gap, buf);
            if (nc == 0)
              continue;
            const PairParams& pp = pairs_(p.material[i], w.material());
            // Which contacts were formed at the last evaluation, at these positions: the same
            // search gives the same contacts in the same order (Solver::wall_forces).
            unsigned bonded = 0;
            if constexpr (Law::reaches) {
              if (i < w.n_particles())
                bonded = w.multi() ? w.particle_state(i).slots.bonded : unsigned(w.n_contacts(i));
            }
            for (int q = 0; q < nc; ++q) {
              const double xi     = buf[q].overlap - wall_gap;
              const bool   formed = Law::reaches ? xi >= 0 || ((bonded >> q) & 1u) != 0 : xi > 0;
              e.elastic += stored(pp, xi, p.radius[i], formed, size[i], p.mass(i));
            }
          }
        }
      },
      law_);
  if (halo_) {
    double sums[4] = {e.translational, e.rotational, e.gravitational, e.elastic};
    halo_->sum(sums);
    e = {sums[0], sums[1], sums[2], sums[3]};
  }
  return e;
}

SolverTotals Solver::totals() const {
  const auto&  p = particles_;
  SolverTotals t;
  t.particles            = p.n_local;
  t.contacts             = n_contacts_;
  t.removed              = n_removed_;
  t.max_overlap_fraction = max_overlap_;
  t.listed_pairs         = neighbors_.n_pairs();
  t.ghosts               = p.n_ghost();
  t.memory_bytes         = bytes();
  for (const auto& w : walls_) {
    t.wall_force.push_back(w.force);
    t.wall_torque.push_back(w.torque);
    t.wall_heat.push_back(w.heat.into_powder);
  }
  // The frozen grains are at rest by decree: "settled" and "static" judge the others.
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (!p.is_member(i) && !(p.x[i].z < frozen_below_)) {
      t.kinetic_free += 0.5 * p.mass(i) * norm2(p.v[i]);
      ++t.n_free;
    }
  for (std::size_t j = 0; j < bodies_.size(); ++j)
    if (!(bodies_.x[j].z < frozen_below_)) {
      t.kinetic_free += 0.5 * bodies_.mass(j) * norm2(bodies_.v[j]);
      ++t.n_free;
    }
  double t_sum = 0;
  if (settings_.heat.enabled) {
    t.ledger = ledger_;
    t.stored = ledger_.stored(p);
    for (double c : p.heat_capacity)
      t.heat_capacity += c;
    t.temperature_min = INFINITY;
    t.temperature_max = -INFINITY;
    for (std::size_t i = 0; i < p.n_local; ++i) {
      t.temperature_min = std::min(t.temperature_min, p.temperature[i]);
      t.temperature_max = std::max(t.temperature_max, p.temperature[i]);
      t_sum += p.temperature[i];
    }
  }
  if (halo_) { // one vector of sums, one of maxima (a minimum as the maximum of its negative)
    std::vector<double> sum{double(t.particles),
                            double(t.contacts),
                            double(t.removed),
                            t.kinetic_free,
                            double(t.n_free),
                            t_sum,
                            t.stored,
                            t.ledger.stored_initial,
                            t.ledger.convection_in,
                            t.ledger.radiation_in,
                            t.ledger.removed_out,
                            t.ledger.turnover,
                            double(t.listed_pairs),
                            double(t.ghosts),
                            double(t.memory_bytes),
                            t.heat_capacity};
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      for (int d = 0; d < 3; ++d)
        sum.push_back(t.wall_force[k][d]), sum.push_back(t.wall_torque[k][d]);
      sum.push_back(t.wall_heat[k]);
      sum.push_back(k < t.ledger.wall_in.size() ? t.ledger.wall_in[k] : 0.0);
    }
    halo_->sum(sum);
    std::size_t at          = 0;
    t.particles             = std::size_t(sum[at++]);
    t.contacts              = std::size_t(sum[at++]);
    t.removed               = std::size_t(sum[at++]);
    t.kinetic_free          = sum[at++];
    t.n_free                = std::size_t(sum[at++]);
    t_sum                   = sum[at++];
    t.stored                = sum[at++];
    t.ledger.stored_initial = sum[at++];
    t.ledger.convection_in  = sum[at++];
    t.ledger.radiation_in   = sum[at++];
    t.ledger.removed_out    = sum[at++];
    t.ledger.turnover       = sum[at++];
    t.listed_pairs          = std::size_t(sum[at++]);
    t.ghosts                = std::size_t(sum[at++]);
    t.memory_bytes          = std::size_t(sum[at++]);
    t.heat_capacity         = sum[at++];
    if (settings_.heat.enabled)
      t.ledger.wall_in.assign(walls_.size(), 0.0);
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      for (int d = 0; d < 3; ++d)
        t.wall_force[k][d] = sum[at++], t.wall_torque[k][d] = sum[at++];
      t.wall_heat[k]  = sum[at++];
      const double in = sum[at++];
      if (settings_.heat.enabled)
        t.ledger.wall_in[k] = in;
    }
    double most[3] = {t.max_overlap_fraction, t.temperature_max, -t.temperature_min};
    halo_->max(most);
    t.max_overlap_fraction = most[0];
    t.temperature_max      = most[1];
    t.temperature_min      = -most[2];
  }
  if (settings_.heat.enabled) {
    t.temperature_mean = t.particles ? t_sum / double(t.particles) : 0;
    if (t.particles == 0)
      t.temperature_min = t.temperature_max = 0;
    t.imbalance =
        t.ledger.turnover > 0
            ? std::abs(t.stored - t.ledger.stored_initial - t.ledger.net_in()) / t.ledger.turnover
            : 0;
  }
  return t;
}

std::size_t Solver::bytes() const {
  std::size_t b = particles_.bytes() * particles_.x.capacity() + neighbors_.bytes();
  for (const auto& w : walls_)
    b += w.bytes();
  b += bodies_.size() * BodyStore::bytes_per_body() +
       (images_.capacity() + arms_.capacity()) * sizeof(Vec3);
  return b;
}

} // namespace pulvis::dem
