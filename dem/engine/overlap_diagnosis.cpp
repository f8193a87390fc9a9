/// @file overlap_diagnosis.cpp
/// @brief The cause of an overlap beyond the limit (overlap_diagnosis.hpp).
#include "dem/engine/overlap_diagnosis.hpp"

#include "dem/clumps/bodies.hpp"
#include "dem/walls/wall_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pulvis::dem {

namespace {

struct Deepest {
  double      fraction = 0;
  std::size_t i        = 0;
  long        j        = -1; ///< the other particle, or -1 for a wall
  std::size_t wall     = 0;
  Vec3        normal; ///< from the other body towards i
  Vec3        point;  ///< contact point (walls)
};

/// The wall contacts of particle i: (wall index, contact) pairs.
template <class F>
void for_wall_contacts(const ParticleStore& p, const std::vector<Wall>& walls, std::size_t i,
                       F&& f) {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    WallContact c[kMaxWallContacts];
    const auto& pose = walls[w].pose();
    const int   n    = wall_contacts(walls[w].geometry(), pose.to_body(p.x[i]), p.radius[i], c);
    for (int k = 0; k < n; ++k)
      f(w, pose.to_world(c[k].point), pose.direction_to_world(c[k].normal), c[k].overlap);
  }
}

std::string describe(const ParticleStore& p, std::size_t i, const double* size) {
  std::string s = fmt::format("particle {} at ({:.4g}, {:.4g}, {:.4g}) m, d = {:.3g} m", p.id[i],
                              p.x[i].x, p.x[i].y, p.x[i].z, 2 * p.radius[i]);
  if (p.is_member(i))
    s += fmt::format(" (a sub-sphere of a clump of d = {:.3g} m)", 2 * size[i]);
  if (!p.temperature.empty())
    s += fmt::format(", T = {:.1f} K", p.temperature[i]);
  return s;
}

/// The owned particles that move as one with particle k: the sub-spheres of its clump on this
/// rank, or k itself (a sphere, or a halo copy of another rank's sub-sphere).
std::vector<std::size_t> one_particle(const ParticleStore& p, std::size_t k) {
  k = p.owner(std::uint32_t(k));
  if (!p.is_member(k) || k >= p.n_local)
    return {k};
  std::vector<std::size_t> all;
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (p.body[i] == p.body[k])
      all.push_back(i);
  return all;
}

/// The particles touching any of `group`, each given by one of its spheres.
std::vector<std::size_t> touching(const ParticleStore& p, const NeighborList& pairs,
                                  const std::vector<std::size_t>& group) {
  std::vector<char> in(p.size(), 0);
  for (const auto k : group)
    in[k] = 1;
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < p.n_local; ++i)
    for (auto k = pairs.begin(i); k < pairs.end(i); ++k) {
      const std::size_t j = p.owner(pairs.partner(k));
      if (in[i] == in[j] || norm(p.x[i] - p.x[pairs.partner(k)]) >= p.radius[i] + p.radius[j])
        continue;
      out.push_back(in[i] ? j : i);
    }
  return out;
}

} // namespace

std::string diagnose_overlap(const ParticleStore& p, const NeighborList& pairs,
                             const std::vector<Wall>& walls, const SolverSettings& settings,
                             double time, const double* size) {
  Deepest worst;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    for (auto k = pairs.begin(i); k < pairs.end(i); ++k) {
      const std::size_t j = pairs.partner(k);
      if (!p.body.empty() && p.body[i] != ParticleStore::kFree && p.body[i] == p.body[j])
        continue; // sub-spheres of one clump overlap by design
      const Vec3   d   = p.x[i] - p.x[j];
      const double gap = norm(d) - p.radius[i] - p.radius[j];
      const double f   = -gap / pair_depth_scale(size[i], size[j], p.radius[i], p.radius[j]);
      if (f > worst.fraction)
        worst = {f, i, long(j), 0, d / norm(d), {}};
    }
    for_wall_contacts(p, walls, i, [&](std::size_t w, const Vec3& q, const Vec3& n, double ov) {
      if (ov / size[i] > worst.fraction)
        worst = {ov / size[i], i, -1, w, n, q};
    });
  }
  if (worst.fraction <= 0)
    return "no contact is that deep any more (it was resolved within the step): the time step "
           "is too large for the stiffness and speeds; lower time.step";
  const std::size_t i     = worst.i;
  const std::string where = fmt::format(
      "the deepest contact, {:.0f} % of the smaller {}, is between {} and {}", 100 * worst.fraction,
      p.has_clumps() ? "particle's radius" : "radius", describe(p, i, size),
      worst.j >= 0 ? describe(p, std::size_t(worst.j), size)
                   : fmt::format("wall '{}'", walls[worst.wall].name()));

  // 1. A prescribed wall motion driving one of the contact's particles (a clump by any of its
  // sub-spheres), or a particle pressed on one of them.
  auto moving_wall_on = [&](const std::vector<std::size_t>& group, std::size_t& wall,
                            double& speed) {
    bool found = false;
    for (const auto k : group)
      for_wall_contacts(p, walls, k, [&](std::size_t w, const Vec3& q, const Vec3&, double) {
        const double v = norm(walls[w].pose().velocity_at(q));
        if (walls[w].motion().moves() && v > 0 && (!found || v > speed)) {
          found = true;
          wall  = w;
          speed = v;
        }
      });
    return found;
  };
  std::vector<std::size_t> squeezed = one_particle(p, i);
  if (worst.j >= 0)
    for (const auto k : one_particle(p, std::size_t(worst.j)))
      squeezed.push_back(k);
  std::size_t wall  = 0;
  double      speed = 0;
  std::string through;
  bool        driven = moving_wall_on(squeezed, wall, speed);
  for (const auto k : driven ? std::vector<std::size_t>{} : touching(p, pairs, squeezed))
    if (moving_wall_on(one_particle(p, k), wall, speed)) {
      driven  = true;
      through = fmt::format(" through particle {}, which presses on it", p.id[k]);
      break;
    }
  // A contact closing far faster than the wall moves is not driven by it: the step lost the
  // contact (a reversal growing from step to step), whatever wall is near.
  Vec3 v_rel = p.v[i];
  if (worst.j >= 0)
    v_rel -= p.v[std::size_t(worst.j)];
  else
    v_rel -= walls[worst.wall].pose().velocity_at(worst.point);
  const double closing = std::abs(dot(v_rel, worst.normal));
  const double design  = settings.design_speed;
  if (driven && closing > 10 * speed && design > 0 && closing > design)
    return fmt::format(
        "{}; they close at {:.3g} m/s, above the {:.3g} m/s the time step ({:.4g} s) was chosen "
        "for and far faster than wall '{}' moves ({:.3g} m/s): not a squeeze by the wall but a "
        "contact the step does not resolve. Lower time.step{}",
        where, closing, design, settings.dt, walls[wall].name(), speed,
        settings.damping_limit.enabled
            ? ""
            : ", or limit the damping to what the step integrates (contact.damping_limit)");
  if (driven && settings.core.enabled)
    return fmt::format(
        "{}; it is a kinematic squeeze: wall '{}' moves at {:.3g} m/s on a prescribed path and "
        "drives it{}, and contact forces cannot slow a prescribed motion. The contact's stiff "
        "core (contact.core, from {:.0f} % of the depth limit) is the stiffest spring this step "
        "integrates, a period of {:g} steps; a smaller time.step stiffens it (as 1/dt^2). Or "
        "slow the wall, stiffen the particles, or, if powder is caught under wall '{}', widen "
        "the gap there (t = {:.6e} s)",
        where, walls[wall].name(), speed, through, 100 * settings.core.onset,
        settings.core.steps_per_period, walls[wall].name(), time);
  if (driven)
    return fmt::format(
        "{}; it is a kinematic squeeze: wall '{}' moves at {:.3g} m/s on a prescribed path and "
        "drives it{}, and contact forces cannot slow a prescribed motion, so no smaller step "
        "helps. Slow the wall, stiffen the particles, give the contacts a stiff core "
        "(contact.core), or, if powder is caught under wall '{}', widen the gap there to more "
        "than the largest particle (t = {:.6e} s)",
        where, walls[wall].name(), speed, through, walls[wall].name(), time);

  // 2. The softening floor at the contact's temperature (the mean of its two sides, as the
  // contact law softens it; a conducting wall's side is its temperature at the contact).
  const auto& heat = settings.heat;
  std::string softened;
  if (heat.enabled && heat.softening && !p.temperature.empty()) {
    double t = p.temperature[i];
    if (worst.j >= 0)
      t = 0.5 * (t + p.temperature[std::size_t(worst.j)]);
    else if (walls[worst.wall].thermal.conducts())
      t = 0.5 * (t + walls[worst.wall].thermal.temperature_at(time, worst.point));
    const double t_floor = heat.floor_temperature();
    if (t >= t_floor)
      return fmt::format(
          "{}; at its contact temperature of {:.1f} K the stiffness is at the softening floor "
          "(E*(T) = {:g} E0* above {:.1f} K, heat.softening.minimum_fraction): particles this "
          "close to melting are too soft for the load. Raise minimum_fraction or E0*, or keep the "
          "contacts below {:.1f} K",
          where, t, heat.minimum_fraction, t_floor, t_floor);
    const double f = softening_factor(t, heat.alpha, heat.melt_temperature, heat.melt_width);
    if (f < 1)
      softened = fmt::format(" (softened to E*(T) = {:.3g} E0* at its contact temperature of "
                             "{:.1f} K)",
                             f, t);
  }

  // 3. A closing speed above the one the step was chosen for.
  if (design > 0 && closing > design)
    return fmt::format(
        "{}; they close at {:.3g} m/s, above the {:.3g} m/s the time step ({:.4g} s) was chosen "
        "for: lower time.step, or the speeds that drive the powder",
        where, closing, design, settings.dt);
  // 4. Slow: not an impact the step could miss, but a load the contact cannot carry.
  if (design > 0 && closing < 0.5 * design)
    return fmt::format(
        "{}; they close at only {:.3g} m/s (the step was chosen for {:.3g} m/s), so the step is "
        "not the cause: the contact{} is too soft for the load on it (the powder's weight, a "
        "wall). Raise the Young's modulus{}, lower the load, or allow deeper contacts "
        "(contact.max_overlap_fraction)",
        where, closing, design, softened, softened.empty() ? "" : " or keep the powder cooler");
  return fmt::format(
      "{}; they close at {:.3g} m/s. The time step ({:.4g} s) is too large for the stiffness{}, or "
      "the particles are too soft for the loads: lower time.step (or time.rayleigh_fraction), "
      "raise the Young's modulus, or lower the loads",
      where, closing, settings.dt, softened);
}

} // namespace pulvis::dem
