#pragma once
// Helpers shared by the verification tests (tests/verification/test_*.cpp).
#include "dem/clumps/clump_shape.hpp"
#include "dem/clumps/clump_template.hpp"
#include "dem/engine/solver.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace pulvis::dem::verification {

inline constexpr double kPi = std::numbers::pi;

/// A Hertz material. `restitution` <= 0 or == 1 means elastic (no normal or tangential damping).
inline Material make_material(double youngs, double density, double poisson, double friction,
                              double rolling = 0, double restitution = 1) {
  Material m;
  m.name             = "verification";
  m.density          = density;
  m.youngs_modulus   = youngs;
  m.poisson_ratio    = poisson;
  m.friction         = friction;
  m.rolling_friction = rolling;
  if (restitution < 1) {
    m.damping.restitution = restitution;
  } else {
    m.damping.restitution = -1;
    m.damping.constant_a  = 0; // elastic: A = 0 (viscoelastic law), eta = 0 (others)
  }
  return m;
}

/// The plane z = 0 with its normal up.
inline PlaneGeometry floor_plane() {
  PlaneGeometry g;
  g.normal = {0, 0, 1};
  return g;
}
/// A wall of material 0 on floor_plane().
inline Wall floor_wall(std::string name = "floor") {
  return Wall(std::move(name), floor_plane(), 0);
}

/// A dumbbell clump: two spheres of radius r whose centres lie d apart along the body's x axis.
inline ClumpShape dumbbell_shape(double r, double d) {
  ClumpTemplate t;
  t.name   = "dumbbell";
  t.center = {{-d / 2, 0, 0}, {d / 2, 0, 0}};
  t.radius = {r, r};
  return make_clump_shape(t);
}

inline double sphere_mass(double r, double density) {
  return density * 4.0 / 3.0 * kPi * r * r * r;
}

/// Index of the owned particle with global id `pid` (the solver sorts particles in memory).
inline std::size_t index_of(const ParticleStore& p, std::uint32_t pid) {
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (p.id[i] == pid)
      return i;
  return p.n_local;
}

/// Per-id copies of positions, velocities and spins (so that runs can be compared by id).
struct ById {
  std::vector<Vec3> x, v, w;
};
inline ById by_id(const ParticleStore& p) {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    n = std::max(n, p.id[i] + 1);
  ById out;
  out.x.resize(n);
  out.v.resize(n);
  out.w.resize(n);
  for (std::size_t i = 0; i < p.n_local; ++i) {
    out.x[p.id[i]] = p.x[i];
    out.v[p.id[i]] = p.v[i];
    out.w[p.id[i]] = p.omega[i];
  }
  return out;
}

} // namespace pulvis::dem::verification
