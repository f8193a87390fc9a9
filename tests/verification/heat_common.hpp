#pragma once
// Helpers shared by the thermal verification tests (tests/verification/test_heat_*.cpp).
#include "verification_common.hpp"

#include "dem/contact/time_step.hpp"
#include "dem/heat/heat.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace pulvis::dem::verification {

/// A Hertz material with thermal properties: specific heat c [J/(kg K)], conductivity k [W/(m K)].
inline Material thermal_material(double youngs, double density, double poisson, double c, double k,
                                 double restitution = 1, double friction = 0.5) {
  Material m             = make_material(youngs, density, poisson, friction, 0, restitution);
  m.heat_capacity        = c;
  m.thermal_conductivity = k;
  return m;
}

/// Settings of a heat test: no gravity, a large closed box, Hertz with restitution damping, heat on
/// (no convection, no radiation, no softening unless the test turns them on).
inline SolverSettings heat_settings(std::vector<Material> materials, double dt, double skin) {
  SolverSettings s;
  s.domain.lower               = {-10, -10, -10};
  s.domain.upper               = {10, 10, 10};
  s.gravity                    = {0, 0, 0};
  s.contact                    = choose<Hertz, RestitutionDamping>();
  s.contact.get<RollingRole>() = RollingChoice::of<NoRolling>();
  s.dt                         = dt;
  s.skin                       = skin;
  s.heat.enabled               = true;
  s.heat.emissivity_by_material.assign(materials.size(), 0.0);
  for (std::size_t k = 0; k < materials.size(); ++k)
    s.heat.emissivity_by_material[k] = materials[k].emissivity;
  s.materials = std::move(materials);
  return s;
}

/// Gives the particles their initial temperatures and C = m c from the materials.
inline void enable_heat(ParticleStore& p, const std::vector<double>& t,
                        const std::vector<Material>& materials) {
  std::vector<double> c;
  for (const auto& m : materials)
    c.push_back(m.heat_capacity);
  p.enable_heat(t, c);
}

/// Temperature of the particle with global id `pid`.
inline double temperature_of(const Solver& s, std::uint32_t pid) {
  return s.particles().temperature[index_of(s.particles(), pid)];
}
inline double capacity_of(const Solver& s, std::uint32_t pid) {
  return s.particles().heat_capacity[index_of(s.particles(), pid)];
}

/// sum C_i T_i over owned particles [J].
inline double thermal_energy(const Solver& s) {
  const auto& p = s.particles();
  double      e = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    e += p.heat_capacity[i] * p.temperature[i];
  return e;
}

/// E* of two materials, written out (Johnson): 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
inline double e_star(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}

/// Hertz overlap under a static load F: F = (4/3) E* sqrt(R*) xi^(3/2).
inline double hertz_overlap(double force, double es, double r_star) {
  return std::pow(force / (4.0 / 3.0 * es * std::sqrt(r_star)), 2.0 / 3.0);
}

/// A jostling bed: bidisperse spheres (r = 30 / 45 um, 50/50) on a jittered, nearly touching
/// lattice in a box periodic in x and y, over an adiabatic floor z = 0, with random velocities
/// (components in [-v0, v0]) and, with heat, random temperatures in [300, 500] K.
struct Bed {
  SolverSettings    settings;
  ParticleStore     particles;
  std::vector<Wall> walls;
};
inline Bed make_bed(bool heat, int nx = 6, int layers = 9, double v0 = 0.05, unsigned seed = 7) {
  const double rs = 30e-6, rl = 45e-6, rho = 2500, e = 1e7, nu = 0.3;
  const double a = 2 * rl * 1.02, side = nx * a;
  const double dt = 0.15 * rayleigh_time(rs, rho, e, nu);
  // Specific heat: C/H = 300 dt for a small sphere at an overlap of 1 % of its radius.
  const double k  = 1;
  const double hs = 2 * k * std::sqrt(0.5 * rs * 0.01 * rs);
  const double c  = 300 * dt * hs / sphere_mass(rs, rho);
  Bed          b;
  b.settings              = heat_settings({thermal_material(e, rho, nu, c, k, 0.5)}, dt, 0.25 * rs);
  b.settings.heat.enabled = heat;
  b.settings.gravity      = {0, 0, -9.81};
  b.settings.domain.lower = {0, 0, -4 * rl};
  b.settings.domain.upper = {side, side, 2 * layers * a + 0.01};
  b.settings.domain.periodic = {true, true, false};
  std::mt19937_64                        rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), temp(300, 500);
  std::vector<double>                    t;
  std::uint32_t                          id = 0;
  for (int iz = 0; iz < layers; ++iz)
    for (int iy = 0; iy < nx; ++iy)
      for (int ix = 0; ix < nx; ++ix, ++id) {
        const double r = (id % 2) ? rl : rs;
        const double j = 0.4 * (a - 2 * r);
        b.particles.add({(ix + 0.5) * a + j * u(rng), (iy + 0.5) * a + j * u(rng),
                         rl * 1.02 + iz * a + j * u(rng)},
                        {v0 * u(rng), v0 * u(rng), v0 * u(rng)}, r, rho, 0, id);
        t.push_back(temp(rng));
      }
  if (heat)
    enable_heat(b.particles, t, b.settings.materials);
  PlaneGeometry floor;
  floor.normal = {0, 0, 1};
  b.walls.emplace_back("floor", floor, std::uint16_t(0));
  return b;
}

} // namespace pulvis::dem::verification
