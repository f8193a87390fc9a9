#pragma once
/// @file stability.hpp
/// @brief Stability of the powder-substrate exchange and the automatic macro step.
///
/// Dirichlet-Neumann analysis (docs/coupling.md, "Stability"): an interface temperature error theta
/// on the side that receives temperature (D, here the particles) draws the heat Y_D theta from it;
/// the side that receives that heat (N, the substrate) answers with the temperature error -Y_D/Y_N
/// theta. The explicit staggered scheme, and the unrelaxed implicit iteration, are stable
/// (convergent) iff the amplification factor rho = Y_D / Y_N < 1; relaxation with omega < 2 / (1 +
/// rho) converges for any rho, fastest at omega* = 1 / (1 + rho). Y are admittances per unit plate
/// area over one macro step dt [W/(m^2 K)]:
/// - powder: Y_D = n_c / (1/H + dt/C): n_c contacts per unit area (a dense monolayer of the
///   smallest particles, 0.9069 / (pi r^2)), each a lumped particle of heat capacity C behind the
///   wall conductance H at the Hertz contact radius of an impact at the largest expected speed
///   (an upper bound for H, so the estimate errs on the unstable side);
/// - substrate: Y_N = 1 / (S^-1)_00 of the discrete 1D problem through the plate thickness with
///   the top-surface mesh size h, S = M/dt + theta K (P1, consistent or lumped mass as the
///   substrate; far end held if the bottom is a Dirichlet boundary, insulated otherwise), for the
///   least admittant material on the top surface. It spans the limits rho c h / dt (mesh
///   under-resolved), e / sqrt(dt) (resolved transient) and k / L (steady).
/// The reversed assignment (substrate receives temperature, powder receives heat) has 1 / rho.
///
/// Automatic macro step: a fraction f of the shorter of the substrate's mesh time h^2 / alpha
/// (the fastest material) and the powder's wall time constant C / H, a whole number of DEM steps.

#include "coupling/coupling_options.hpp"
#include "dem/io/scene.hpp"

#include "fem/settings.hpp"

#include <cstddef>

#include <string>

namespace pulvis::coupling {

/// Admittance per unit area [W/(m^2 K)] of a 1D P1 slab of thickness L in cells of size h for a
/// step dt of the theta scheme; far end held (Dirichlet) or insulated.
[[nodiscard]] double slab_admittance(double k, double rho_c, double h, double thickness, double dt,
                                     double theta, bool lumped, bool far_end_held);

/// The estimate for the particles of `ds` on its wall `coupled_wall`, the top of `substrate`.
[[nodiscard]] ExchangeStability exchange_stability(const dem::DemScene&          ds,
                                                   std::size_t                   coupled_wall,
                                                   const fem::SubstrateSettings& substrate,
                                                   double top_mesh_size, double macro_step);

} // namespace pulvis::coupling
