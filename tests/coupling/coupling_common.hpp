#pragma once
// Helpers shared by the coupled DEM-FEM verification tests (tests/coupling/test_coupled_*.cpp):
// spheres held at a fixed overlap on the plane wall that is the top of a box-meshed substrate,
// the exchange built directly (dem::Solver + fem::Substrate + coupling::PlateExchange, no scene
// file and no resolve_coupling), and the energy bookkeeping over both models.
//
// Holding the contacts: the spheres have a huge density (PlateCase::density, 1e20 to 1e28
// kg/m^3), no gravity and no velocity, so that the Hertz spring of the contact has a period far
// above the run (its omega t stays below 1e-3: the overlap moves by less than 1e-6 of itself);
// the steady test re-reads the overlap from the position anyway. The heat capacity is set
// directly (C is then independent of the density), and the DEM step can be as long as a coupling
// window, since the mechanics are static and the particle heat balance is sub-stepped by the
// integrator itself (heat_integrator.hpp).
#include "../verification/heat_common.hpp"

#include "coupling/plate_exchange.hpp"
#include "fem/settings.hpp"
#include "fem/substrate.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

namespace pulvis::coupling::verification {

using dem::verification::thermal_material;

inline constexpr double kHeavy = 1e20; // [kg/m^3]

/// One sphere (or a few) on a box-meshed plate [0, W]^2 x [-L, 0] whose top z = 0 is the coupled
/// DEM plane wall.
struct PlateCase {
  // Spheres.
  double              radius     = 1e-3; ///< [m]
  double              overlap    = 1e-6; ///< [m], held
  double              k_particle = 16;   ///< [W/(m K)]
  double              capacity   = 1e20; ///< C of each sphere [J/K]
  std::vector<double> t_particle{400};   ///< initial temperatures [K], one per sphere
  std::vector<Vec3>   centres_xy;        ///< (x, y) of each sphere; default: the plate centre
  double              k_wall  = -1;      ///< DEM wall material conductivity; < 0: the plate's
  double              density = kHeavy;  ///< [kg/m^3]: heavy, so that the contact stays put
  // Plate.
  double   width = 8e-3, thickness = 4e-3; ///< W, L [m]
  unsigned cells_xy = 8, cells_z = 4;
  double   k_plate = 16, rho_plate = 8000, c_plate = 500; ///< SI
  double   t_plate          = 300;                        ///< initial [K]
  bool     bottom_held      = true;                       ///< Dirichlet bottom at t_plate
  bool     lumped           = false;
  double   solver_tolerance = 1e-12;
  // Steps.
  double dem_dt = 1e-3; ///< [s]
};

/// The substrate settings of a case.
inline fem::SubstrateSettings substrate_settings(const PlateCase& c) {
  fem::SubstrateSettings s;
  fem::Material          m;
  m.name                = "plate";
  m.conductivity        = c.k_plate;
  m.density             = c.rho_plate;
  m.heat_capacity       = c.c_plate;
  s.materials           = {m};
  s.mesh.lower          = {0, 0, -c.thickness};
  s.mesh.upper          = {c.width, c.width, 0};
  s.mesh.cells          = {c.cells_xy, c.cells_xy, c.cells_z};
  s.mesh.material       = "plate";
  s.initial_temperature = c.t_plate;
  s.lumped_mass         = c.lumped;
  s.solver_tolerance    = c.solver_tolerance;
  fem::BoundaryCondition top;
  top.faces   = {"top"};
  top.coupled = true;
  s.boundaries.push_back(top);
  if (c.bottom_held) {
    fem::BoundaryCondition bottom;
    bottom.faces              = {"bottom"};
    bottom.dirichlet          = true;
    bottom.temperature.times  = {0};
    bottom.temperature.values = {c.t_plate};
    s.boundaries.push_back(bottom);
  }
  return s;
}

/// The DEM side of a case: spheres at rest at the given overlap on the plane z = 0.
inline dem::Solver make_solver(const PlateCase& c) {
  using namespace dem;
  using namespace dem::verification;
  const double k_wall = c.k_wall > 0 ? c.k_wall : c.k_plate;
  // c of the sphere material is irrelevant (C is set below); E and nu fix only the mechanics.
  const Material mp = thermal_material(1e8, c.density, 0.3, 1, c.k_particle, 0.5);
  const Material mw = thermal_material(2e11, 8000, 0.3, 500, k_wall, 0.5);
  SolverSettings s  = heat_settings({mp, mw}, c.dem_dt, 0.1 * c.radius);
  s.domain.lower    = {-c.width, -c.width, -c.width};
  s.domain.upper    = {2 * c.width, 2 * c.width, 2 * c.width};
  ParticleStore     p;
  std::vector<Vec3> xy = c.centres_xy;
  if (xy.empty())
    xy = {{0.5 * c.width, 0.5 * c.width, 0}};
  for (std::size_t k = 0; k < xy.size(); ++k)
    p.add({xy[k].x, xy[k].y, c.radius - c.overlap}, {}, c.radius, c.density, 0, std::uint32_t(k));
  std::vector<double> t = c.t_particle;
  t.resize(xy.size(), c.t_particle.back());
  enable_heat(p, t, s.materials);
  for (auto& cap : p.heat_capacity)
    cap = c.capacity;
  PlaneGeometry floor;
  floor.normal = {0, 0, 1};
  return Solver(s, std::move(p), {Wall("plate", floor, 1)});
}

/// A whole coupled case, built directly (bypassing the scene reader and resolve_coupling).
struct Coupled {
  fem::SubstrateSettings         settings;
  dem::Solver                    solver;
  fem::Substrate                 substrate;
  std::unique_ptr<PlateExchange> exchange;
  double                         particle_energy0 = 0; ///< sum C T at the start [J]

  Coupled(const PlateCase& c, CouplingOptions options)
      : settings(substrate_settings(c)), solver(make_solver(c)),
        substrate(settings, MPI_COMM_WORLD) {
    exchange         = std::make_unique<PlateExchange>(solver, 0, substrate, settings, options);
    particle_energy0 = dem::verification::thermal_energy(solver);
  }
  Coupled(const Coupled&)            = delete; // the exchange holds references to the members
  Coupled& operator=(const Coupled&) = delete;
  /// One macro step of n DEM steps.
  WindowReport window(long n) {
    exchange->begin_window(double(n) * solver.dt());
    solver.run_steps(n);
    return exchange->end_window();
  }
  /// Change of the particles' stored heat since the start [J].
  [[nodiscard]] double particle_change() const {
    return dem::verification::thermal_energy(solver) - particle_energy0;
  }
  /// Heat the particles received through the plate wall so far (their ledger) [J].
  [[nodiscard]] double particle_wall_in() const { return solver.heat_ledger().wall_in.at(0); }
  /// Temperature of sphere `pid` [K].
  [[nodiscard]] double t_particle(std::uint32_t pid = 0) const {
    return dem::verification::temperature_of(solver, pid);
  }
  /// Substrate temperature at a top-surface point [K].
  [[nodiscard]] double t_plate_at(double x, double y) const {
    return substrate.temperature_at({{x, y, 0}})[0];
  }
};

/// Q1 surface-node excess and the box correction of the steady sphere-on-plate problem.
/// R_box: the resistance of the plate between a point source at the centre of the top face of the
/// box [0, W]^2 x [-L, 0] (sides insulated, bottom held, top insulated elsewhere) and its bottom,
/// minus the half-space part 1/(2 pi k r) whose disc average is the constriction 1/(4 a k) that
/// the contact law already contains. Insulated sides with the source in the middle are a square
/// lattice of period W of sources; its surface temperature is
///   T(rho) = Q/(k W^2) [ L + sum_{K != 0} e^{i K.rho} tanh(|K| L) / |K| ],  K = 2 pi (p, q) / W,
/// and with tanh = 1 - (1 - tanh), the lattice sum of 1/|K| is 1/(2 pi rho) + Z/(2 pi W) +
/// O(rho^2), Z = 4 zeta(1/2) beta(1/2) = -3.900264920 (the square-lattice Epstein zeta at s = 1/2,
/// checked by Ewald summation). Hence
///   k R_box = L/W^2 + Z/(2 pi W) - (1/W^2) sum_{K != 0} (1 - tanh(|K| L)) / |K|,
/// the last sum converging like e^{-2|K| L}.
inline double box_resistance(double k, double width, double thickness) {
  constexpr double kZ   = -3.900264920001956;
  const double     pi   = std::numbers::pi;
  double           tail = 0;
  for (int p = -60; p <= 60; ++p)
    for (int q = -60; q <= 60; ++q) {
      if (p == 0 && q == 0)
        continue;
      const double kk = 2 * pi * std::hypot(double(p), double(q)) / width;
      tail += 2 / (std::exp(2 * kk * thickness) + 1) / kk; // 1 - tanh, without cancellation
    }
  return (thickness / (width * width) + kZ / (2 * pi * width) - tail / (width * width)) / k;
}

} // namespace pulvis::coupling::verification
