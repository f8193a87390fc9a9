#pragma once
/// @file pair_kernel.hpp
/// @brief The particle-particle contact forces of one step, computed in blocks of contacts so that
/// the contact law runs in SIMD lanes.
///
/// The scalar loop (one listed pair at a time: distance, "touching?" branch, contact law) is bound
/// by the latency of its sqrt and divisions, and about half of the listed pairs touch, so the
/// branch is unpredictable. The kernel therefore works in three passes over blocks of
/// ContactBlock::kSize touching contacts:
///
///  1. collect (scalar, branch-free append): for each owned i and each listed pair k = (i, j),
///     the distance; a touching pair is appended to the block (k, i, j, d = x_i - x_j, |d|^2).
///     A pair that stopped touching gets its history cleared here (rare, so well predicted).
///  2. evaluate (vectorised): gather the partners' state and the histories into the block's
///     arrays (structure of arrays), then one loop over the block computes the contact geometry
///     and calls the law's `ContactLaw::evaluate`, the same function the walls use. The laws in
///     contact_law.hpp are written without branches (selects), so GCC 12 vectorises the whole
///     loop (pair_kernel.cpp is built with -fno-math-errno -fno-trapping-math so that sqrt and
///     the guarded divisions need no branch). On x86-64 the function is cloned for AVX-512 and
///     AVX2 and the loader picks the best the CPU has (`target_clones`); the fallback uses SSE2.
///     A law whose normal model solves for its contact radius (`ContactLaw::radius_first`, JKR)
///     gets a first, short loop over the block for the distance and the radius: that chain of
///     dependent roots runs many contacts side by side there, not one after the other inside
///     the long loop of the whole law (the JKR law on the same contacts: +30 % -> +21 %).
///  3. scatter (scalar): the forces and torques go to i and j and the histories back to the
///     list, in the order of the list.
///
/// The operations and their order are those of the scalar loop (selects give what the branches
/// gave; the file is built with -ffp-contract=off, so no clone fuses a multiply-add), and forces
/// are summed in the same order: the results are those of the scalar loop bit for bit, on every
/// clone.
///
/// Per-contact physics belongs in `evaluate_block` (pair_kernel.cpp), in the block marked
/// "per-contact law": gather the extra inputs in pass 2, add output arrays to ContactBlock,
/// scatter them in pass 3. Heat does so: the softened parameters E*(T_ij) are gathered per
/// contact (pass 2a), the contact radius a comes out of the law (pass 2b), and the link
/// H = 4 k_eff a is appended in pass 3.

#include "dem/contact/contact_laws.hpp"
#include "dem/contact/pair_params.hpp"
#include "dem/heat/heat.hpp"
#include "dem/heat/heat_integrator.hpp"
#include "dem/heat/softening.hpp"
#include "dem/neighbors/neighbor_list.hpp"
#include "dem/particles/particles.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace pulvis::dem {

/// What pair_forces reports besides the forces.
struct PairStats {
  /// Largest overlap / the smaller particle's size (`size`; at most r_i + r_j)
  double      max_overlap = 0;
  std::size_t n_contacts  = 0; ///< touching pairs
};

/// Heat of the particle contacts (a scene with heat): E*(T) softening of each contact at its mean
/// temperature, and a thermal link (owned i, owned owner of j, H = conduction a) per conducting
/// contact, appended in list order.
struct PairHeat {
  const HeatSettings*       settings  = nullptr;
  std::vector<ThermalLink>* links     = nullptr;
  ContactSoftening*         softening = nullptr; ///< with settings->softening
  /// Each link's H (T_j - T_i) and H also go into these sums (when given).
  PairHeatSums* sums = nullptr;
  /// Appends the links to `links` (a step that needs them: heat sub-steps, a thermal record).
  bool record_links = true;
  /// Only the links, once more, after the step's forces: nothing else is written (forces,
  /// histories, flags, sums). The same positions, flags and temperatures give the same links in
  /// the same order as the step's own pass (a contact's radius depends on its depth, its
  /// adhesive state and E*(T_ij), not on the tangential history).
  bool links_only = false;
};

/// Adds the contact forces and torques of all touching listed pairs to p.force and p.torque
/// (ghost partners included; fold them afterwards), and keeps the pair histories and touching
/// flags of the list; with `heat`, also its softening and links. `law` is the scene's law (one
/// kernel per valid law of the registry, contact_laws.hpp, chosen here once per call). `reach`:
/// how far beyond contact the law can act [m] (ContactLaw::reach, the largest over the scene's
/// pairs); a law that acts beyond contact is evaluated on every listed pair within it, and keeps
/// its pairs' touching flags by its own rule (an adhesive contact holds to its break). `size`:
/// per particle the size its depths are measured against (size_radii(); nullptr: the radius).
/// `rest_below`: a pair of two particles whose centres both lie below this height is held at
/// rest (frozen powder, Solver::freeze_below): no force and no history, only its touching flag,
/// its count and, with heat, its conduction link (ContactLaw::at_rest); -inf: none.
PairStats pair_forces(const AnyContactLaw& law, ParticleStore& p, NeighborList& list,
                      const PairTable& pairs, double dt, PairHeat* heat = nullptr, double reach = 0,
                      const double* size = nullptr, double rest_below = -INFINITY);

} // namespace pulvis::dem
