#pragma once
// The granular gas of the periodic tests (test_periodic.cpp, tests/parallel/): 512 frictional,
// damped spheres in a periodic cube.
#include "verification_common.hpp"

#include "dem/contact/time_step.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace pulvis::dem::verification {

constexpr double kR      = 1e-3;
constexpr double kRho    = 2500;
constexpr double kYoungs = 2e8;

struct GasScene {
  std::vector<Vec3>   x, v, w;
  std::vector<double> r;
  double              box = 0;
  double              dt  = 0;
};

inline Material gas_material() {
  return make_material(kYoungs, kRho, 0.3, /*friction*/ 0.5, /*rolling*/ 0.1, /*restitution*/ 0.7);
}

/// 512 spheres at packing fraction 0.3, placed by random sequential insertion (big ones first) in
/// the periodic cube: 90 % with radii 0.8 R .. 1.2 R, 10 % with radius 2 R (the big ones make the
/// cells hold several spheres, so that the memory order within a cell matters). Gaussian velocities
/// (1 m/s per component, zero total momentum) and spins (1/R per component).
inline GasScene make_gas() {
  GasScene                               s;
  const int                              n = 512;
  std::mt19937_64                        rng(7);
  std::normal_distribution<double>       gauss(0, 1.0);
  std::uniform_real_distribution<double> uni(0, 1);
  double                                 vol = 0;
  for (int q = 0; q < n; ++q) {
    s.r.push_back(q < n / 10 ? 2 * kR : (0.8 + 0.4 * uni(rng)) * kR);
    vol += 4.0 / 3.0 * kPi * s.r.back() * s.r.back() * s.r.back();
  }
  s.box = std::cbrt(vol / 0.3);
  for (int q = 0; q < n; ++q) {
    for (;;) {
      const Vec3 x{uni(rng) * s.box, uni(rng) * s.box, uni(rng) * s.box};
      bool       free = true;
      for (int o = 0; o < q && free; ++o) {
        Vec3 d = x - s.x[o];
        for (int k = 0; k < 3; ++k)
          d[k] -= s.box * std::round(d[k] / s.box);
        free = norm(d) > 1.01 * (s.r[q] + s.r[o]);
      }
      if (free) {
        s.x.push_back(x);
        break;
      }
    }
    s.v.push_back({gauss(rng), gauss(rng), gauss(rng)});
    s.w.push_back(Vec3{gauss(rng), gauss(rng), gauss(rng)} * (1.0 / kR));
  }
  Vec3   mean;
  double mtot = 0;
  for (int q = 0; q < n; ++q) {
    const double m = sphere_mass(s.r[q], kRho);
    mean += s.v[q] * m;
    mtot += m;
  }
  for (auto& u : s.v)
    u -= mean / mtot;
  // Step: 1/50 of the shortest contact (two small spheres at 6 m/s).
  const Material mat = gas_material();
  const double   rs = 0.4 * kR, ms = 0.5 * sphere_mass(0.8 * kR, kRho);
  s.dt = hertz_contact_time(ms, rs, effective_youngs(mat, mat), 6.0) / 50;
  return s;
}

inline SolverSettings gas_settings(const GasScene& s, const Vec3& lower) {
  SolverSettings st;
  st.domain.lower    = lower;
  st.domain.upper    = lower + Vec3{s.box, s.box, s.box};
  st.domain.periodic = {true, true, true};
  st.gravity         = {};
  st.dt              = s.dt;
  st.skin            = 0.1 * kR; // small: many rebuilds, so contact history is carried often
  st.contact         = choose<Hertz, RestitutionDamping>();
  st.contact.get<RollingRole>() = RollingChoice::of<ElasticPlasticRolling>();
  st.materials                  = {gas_material()};
  return st;
}

/// The scene with particles inserted in `order`, positions shifted by `shift`.
inline ParticleStore store(const GasScene& s, const std::vector<std::uint32_t>& order,
                           const Vec3& shift) {
  ParticleStore p;
  for (auto q : order) {
    p.add(s.x[q] + shift, s.v[q], s.r[q], kRho, 0, q);
    p.omega.back() = s.w[q];
  }
  return p;
}

inline std::vector<std::uint32_t> identity(std::size_t n) {
  std::vector<std::uint32_t> o(n);
  for (std::uint32_t q = 0; q < n; ++q)
    o[q] = q;
  return o;
}

inline constexpr long kSteps = 800; // ~0.5 R of travel per sphere, ~1-2 collisions each

/// Largest |a - b| over ids, positions compared modulo the box.
inline double max_position_difference(const ById& a, const ById& b, double box) {
  double m = 0;
  for (std::size_t q = 0; q < a.x.size(); ++q)
    for (int d = 0; d < 3; ++d) {
      double diff = a.x[q][d] - b.x[q][d];
      diff -= box * std::round(diff / box);
      m = std::max(m, std::abs(diff));
    }
  return m;
}
inline double max_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double m = 0;
  for (std::size_t q = 0; q < a.size(); ++q)
    m = std::max(m, norm(a[q] - b[q]));
  return m;
}

/// Velocities follow positions through the contacts: a position difference dx changes a contact
/// force by k dx, hence a velocity by ~w_c dx with w_c = pi/t_c the contact frequency; spins by
/// ~(5/2) of that over R (I = (2/5) m R^2, lever arm R). Allowed: 1e-9 R w_c, t_c = 50 dt.
inline double dv_tolerance(const GasScene& s) {
  return 1e-9 * kR * kPi / (50 * s.dt);
}

} // namespace pulvis::dem::verification
