#pragma once
/// @file plate_exchange.hpp
/// @brief The thermal exchange between the powder (DEM) and the substrate (FEM) through the
/// substrate's top surface, explicit staggered, one exchange per macro step.
///
/// Dirichlet-Neumann in the stable assignment (coupling.md §3): the particles, the side of low
/// interface admittance, receive the substrate's temperature; the substrate, of high admittance,
/// receives the heat.
/// - Consistent read: at the start of each macro step the substrate temperature is sampled on a
///   lattice over the top surface (spacing half the top-surface mesh size) and every DEM contact
///   with the plate wall gets the bilinear interpolant at its contact point.
/// - Conservative write: the heat that crossed each particle's plate contact during the macro
///   step (summed over the DEM steps, Wall::deposits) is deposited into the substrate at the
///   contact's mean point with the opposite sign, through the shape functions (fem::Substrate
///   ::deposit), so the substrate receives exactly the joules the particles gained or lost.
/// Only the coupling layer sees both models.

#include "dem/solver.hpp"
#include "fem/substrate.hpp"

#include <vector>

namespace pulvis::coupling {

class PlateExchange {
public:
  /// `wall` is the index of the DEM plane wall that is the substrate's top surface.
  PlateExchange(dem::Solver& solver, std::size_t wall, fem::Substrate& substrate,
                const fem::SubstrateSettings& settings);
  /// Samples the substrate's top temperature for the next macro step.
  void read_temperatures();
  /// Deposits the heat of the macro step into the substrate and advances it by dt.
  void deposit_and_advance(double dt);
  /// Joules the substrate received from the powder so far (> 0 into the substrate).
  [[nodiscard]] double deposited() const { return deposited_; }

private:
  [[nodiscard]] double interpolate(const Vec3& p) const;

  dem::Solver&    solver_;
  std::size_t     wall_;
  fem::Substrate& substrate_;
  Vec3            lower_, upper_;  // substrate box
  int             nx_ = 2, ny_ = 2;
  std::vector<double> lattice_;
  double          deposited_ = 0;
};

} // namespace pulvis::coupling
