// The coupling of a scene completed once the substrate's mesh is known (scene.hpp).
#include "app/scene/scene.hpp"
#include "coupling/stability.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::app {

void resolve_coupling(Scene& scene, const fem::SubstrateInfo& info) {
  const double dt  = scene.dem.settings.dt;
  double       tau = 0;
  if (scene.macro_step_choice.automatic) {
    // The time scales do not depend on the macro step except through Y_D: take them at one step.
    const auto probe = coupling::exchange_stability(scene.dem, scene.coupled_wall, *scene.substrate,
                                                    info.top_mesh_size, dt);
    tau              = std::min(probe.substrate_time, probe.powder_time);
  }
  scene.macro_step = MacroStep(scene.macro_step_choice, dt, tau);
  scene.stability  = coupling::exchange_stability(scene.dem, scene.coupled_wall, *scene.substrate,
                                                  info.top_mesh_size, scene.macro_step.seconds());
  scene.coupling_resolved = true;
  const auto&  s          = scene.stability;
  const double rho        = s.factor();
  if (scene.coupling.omega <= 0)
    scene.coupling.omega = std::min(1.0, s.optimal_relaxation());
  if (scene.coupling.scheme == CouplingScheme::explicit_staggered && rho >= 1)
    throw InputError(fmt::format(
        "{}: coupling: the explicit scheme would be unstable: the Dirichlet-Neumann amplification "
        "factor Y_powder / Y_substrate = {:.3g} / {:.3g} = {:.3g} is >= 1 (powder admittance "
        "through {:.3g} contacts/m^2 of H = {:.3g} W/K, C = {:.3g} J/K; substrate '{}' with top "
        "mesh size {:.3g} m, macro step {:.4g} s). Use coupling.scheme: implicit (relaxation "
        "aitken, or a relaxation_factor below {:.3g}), or a smaller coupling.macro_step: the "
        "substrate's admittance rises as the step shrinks",
        scene.file, s.powder_admittance, s.substrate_admittance, rho, s.contacts_per_area,
        s.contact_conductance, s.particle_capacity, s.substrate_material, info.top_mesh_size,
        scene.macro_step.seconds(), 2 / (1 + rho)));
  if (scene.coupling.scheme == CouplingScheme::explicit_staggered && rho > 0.5)
    log_warn("coupling: the explicit scheme's amplification factor is {:.3g} (stable below 1): "
             "little margin; a smaller coupling.macro_step or scheme: implicit is safer",
             rho);
}

} // namespace pulvis::app
