#include "dem/solver.hpp"

#include "base/error.hpp"
#include "dem/pair_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::dem {

AnyContactLaw make_contact_law(NormalLaw normal, RollingLaw rolling) {
  auto with_rolling = [&]<class N>() -> AnyContactLaw {
    switch (rolling) {
    case RollingLaw::none: return ContactLaw<N, NoRolling>{};
    case RollingLaw::constant_torque: return ContactLaw<N, ConstantTorqueRolling>{};
    case RollingLaw::elastic_plastic: return ContactLaw<N, ElasticPlasticRolling>{};
    }
    return ContactLaw<N, NoRolling>{};
  };
  switch (normal) {
  case NormalLaw::hertz_viscoelastic: return with_rolling.operator()<HertzViscoelastic>();
  case NormalLaw::hertz_restitution: return with_rolling.operator()<HertzRestitution>();
  case NormalLaw::linear: return with_rolling.operator()<LinearSpringDashpot>();
  }
  return ContactLaw<HertzViscoelastic, NoRolling>{};
}

Solver::Solver(SolverSettings settings, ParticleStore particles, std::vector<Wall> walls)
    : settings_(std::move(settings)), particles_(std::move(particles)), walls_(std::move(walls)),
      pairs_(settings_.materials, settings_.normal),
      law_(make_contact_law(settings_.normal, settings_.rolling)) {
  PULVIS_CHECK(settings_.dt > 0, "time step must be positive, got {}", settings_.dt);
  PULVIS_CHECK(settings_.skin > 0, "Verlet skin must be positive, got {}", settings_.skin);
  for (std::size_t i = 0; i < particles_.n_local; ++i)
    PULVIS_CHECK(particles_.material[i] < settings_.materials.size(),
                 "particle {} has material index {} of {}", particles_.id[i],
                 particles_.material[i], settings_.materials.size());
  for (auto& w : walls_) {
    PULVIS_CHECK(w.material() < settings_.materials.size(), "wall '{}' has an unknown material",
                 w.name());
    w.resize(particles_.n_local);
  }
  rebuild();
  compute_forces();
}

void Solver::start_motion() {
  if (motion_started_) return;
  motion_started_ = true;
  motion_origin_  = t_;
}

void Solver::rebuild() {
  auto&             p = particles_;
  std::vector<char> remove;
  std::size_t       n_out = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (!settings_.domain.contains(p.x[i])) {
      if (remove.empty()) remove.assign(p.n_local, 0);
      remove[i] = 1;
      ++n_out;
    }
  const auto order = neighbors_.build(p, settings_.domain, settings_.skin, remove);
  for (auto& w : walls_) w.reorder(order);
  n_removed_ += n_out;
}

void Solver::step() {
  auto&        p  = particles_;
  const double dt = settings_.dt, half = 0.5 * dt;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    p.v[i] += p.force[i] * (half * p.inv_mass[i]);
    p.omega[i] += p.torque[i] * (half * p.inv_inertia[i]);
    p.x[i] += p.v[i] * dt;
  }
  t_ += dt;
  ++steps_;
  for (auto& w : walls_) w.set_time(t_ - motion_origin_, motion_started_);
  if (neighbors_.needs_rebuild(p)) {
    check_state();
    rebuild();
  } else {
    p.update_ghosts();
  }
  compute_forces();
  for (std::size_t i = 0; i < p.n_local; ++i) {
    p.v[i] += p.force[i] * (half * p.inv_mass[i]);
    p.omega[i] += p.torque[i] * (half * p.inv_inertia[i]);
  }
  if (max_overlap_ > settings_.max_overlap_fraction)
    throw RunError(fmt::format(
        "unstable at t = {:.6e} s (step {}): a contact overlaps {:.0f} % of the smaller radius "
        "(limit {:.0f} %). The time step is too large for the stiffness and speeds, or the "
        "particles are too soft for the loads: lower time.step (or time.rayleigh_fraction), "
        "raise the Young's modulus, or lower the wall speed.",
        t_, steps_, 100 * max_overlap_, 100 * settings_.max_overlap_fraction));
}

void Solver::run_steps(long n) {
  for (long k = 0; k < n; ++k) step();
}

void Solver::check_state() const {
  const auto& p = particles_;
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (!std::isfinite(p.x[i].x + p.x[i].y + p.x[i].z + p.v[i].x + p.v[i].y + p.v[i].z))
      throw RunError(fmt::format("unstable at t = {:.6e} s (step {}): particle {} has a "
                                 "non-finite position or velocity",
                                 t_, steps_, p.id[i]));
}

void Solver::compute_forces() {
  auto& p = particles_;
  std::fill(p.force.begin(), p.force.end(), Vec3{});
  std::fill(p.torque.begin(), p.torque.end(), Vec3{});
  for (std::size_t i = 0; i < p.n_local; ++i) p.force[i] = settings_.gravity * p.mass(i);
  max_overlap_ = 0;
  n_contacts_  = 0;
  std::visit(
      [&]<class Law>(const Law&) {
        pair_forces<Law>();
        p.fold_ghost_forces();
        wall_forces<Law>();
      },
      law_);
}

template <class Law> void Solver::pair_forces() {
  const PairStats s = dem::pair_forces<Law>(particles_, neighbors_, pairs_, settings_.dt);
  max_overlap_      = std::max(max_overlap_, s.max_overlap);
  n_contacts_ += s.n_contacts;
}

template <class Law> void Solver::wall_forces() {
  for (auto& w : walls_) {
    w.force  = {};
    w.torque = {};
    std::visit([&](const auto& g) { wall_forces<Law>(w, g); }, w.geometry());
  }
}

template <class Law, class Geometry> void Solver::wall_forces(Wall& w, const Geometry& g) {
  auto&          p      = particles_;
  const double   dt     = settings_.dt;
  const WallPose pose   = w.pose();
  const bool     turned = pose.rotated();
  const Vec3     w_wall = pose.axis * pose.angular_velocity;
  const Vec3     ref    = w.reference();
  const auto     mat_w  = w.material();
  WallContact    buf[kMaxWallContacts];
  double         max_ov   = 0;
  std::size_t    n_touch  = 0;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const double ri = p.radius[i];
    const Vec3   xb = turned ? pose.to_body(p.x[i]) : p.x[i] - pose.translation;
    const int    nc = contacts(g, xb, ri, buf);
    if (!w.multi()) {
      std::uint8_t& touch = w.touching(i);
      if (nc == 0) {
        if (touch) {  // the contact just ended: forget its history
          w.single(i) = ContactHistory{};
          touch       = 0;
        }
        continue;
      }
      touch = 1;
    }
    WallSlots* slots = w.multi() ? &w.slots(i) : nullptr;
    WallSlots  next;
    unsigned   taken = 0;
    for (int q = 0; q < nc; ++q) {
      const WallContact& wc = buf[q];
      ContactState       c;
      c.n       = turned ? pose.direction_to_world(wc.normal) : wc.normal;
      c.overlap = wc.overlap;
      c.r_star  = ri;
      c.m_star  = p.mass(i);
      c.arm_i   = ri - wc.overlap;
      c.arm_j   = 0;
      const Vec3 point = p.x[i] - c.n * c.arm_i;
      c.v_rel     = p.v[i] - cross(p.omega[i] * c.arm_i, c.n) - pose.velocity_at(point);
      c.omega_rel = p.omega[i] - w_wall;
      c.inv_inertia_sum = p.inv_inertia[i];
      ContactHistory* h = nullptr;
      if (slots) {
        // Carry the history of the previous contact whose normal is closest (within ~25 deg).
        // Each previous slot is carried to at most one current contact.
        ContactHistory carried{};
        double         best = 0.9;
        int            from = -1;
        for (int s = 0; s < slots->count; ++s) {
          const double a = dot(slots->normal[s], c.n);
          if (!(taken & (1u << s)) && a > best) best = a, from = s;
        }
        if (from >= 0) {
          carried = slots->history[from];
          taken |= 1u << from;
        }
        next.normal[q]  = c.n;
        next.history[q] = carried;
        h               = &next.history[q];
      } else {
        h = &w.single(i);
      }
      const ContactResult r = Law::evaluate(pairs_(p.material[i], mat_w), c, *h, dt);
      p.force[i] += r.force;
      p.torque[i] += r.torque_i;
      w.force -= r.force;
      w.torque += cross(point - ref, -r.force) + r.torque_j;
      max_ov = std::max(max_ov, wc.overlap / ri);
      ++n_touch;
    }
    if (slots) {
      next.count = std::uint8_t(nc);
      *slots     = next;
    }
  }
  max_overlap_ = std::max(max_overlap_, max_ov);
  n_contacts_ += n_touch;
}

Energies Solver::energies() const {
  const auto& p = particles_;
  Energies    e;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const double m = p.mass(i);
    e.translational += 0.5 * m * norm2(p.v[i]);
    e.rotational += 0.5 / p.inv_inertia[i] * norm2(p.omega[i]);
    e.gravitational -= m * dot(settings_.gravity, p.x[i]);
  }
  std::visit(
      [&]<class Law>(const Law&) {
        using N = typename Law::normal_type;
        for (std::size_t i = 0; i < p.n_local; ++i) {
          for (std::uint32_t k = neighbors_.begin(i); k < neighbors_.end(i); ++k) {
            const std::uint32_t j    = neighbors_.partner(k);
            const double        rsum = p.radius[i] + p.radius[j];
            const double        dist = norm(p.x[i] - p.x[j]);
            if (dist < rsum)
              e.elastic += N::energy(pairs_(p.material[i], p.material[j]), rsum - dist,
                                     p.radius[i] * p.radius[j] / rsum);
          }
          for (const auto& w : walls_) {
            WallContact  buf[kMaxWallContacts];
            const auto&  pose = w.pose();
            const int    nc   = wall_contacts(w.geometry(), pose.to_body(p.x[i]), p.radius[i], buf);
            for (int q = 0; q < nc; ++q)
              e.elastic += N::energy(pairs_(p.material[i], w.material()), buf[q].overlap,
                                     p.radius[i]);
          }
        }
      },
      law_);
  return e;
}

std::size_t Solver::bytes() const {
  std::size_t b = particles_.bytes() * particles_.x.capacity() + neighbors_.bytes();
  for (const auto& w : walls_) b += w.bytes();
  return b;
}

} // namespace pulvis::dem
