#pragma once
/// @file overlap_diagnosis.hpp
/// @brief Why a contact got deeper than `contact.max_overlap_fraction`: the cause, named.
///
/// The same symptom (an overlap beyond the limit) has different causes that need different
/// cures, and "lower the time step" cures only one of them:
/// - a kinematic squeeze: a wall whose motion is prescribed (a blade, a roller) presses a
///   particle into the plate or its neighbours, itself or through a particle on top of it (a
///   clump by any of its sub-spheres); contact forces cannot slow a prescribed motion, so no step
///   is small enough: widen the gap or slow the wall;
/// - the softening floor: at the contact temperature E*(T) has reached its floor
///   (heat.softening.minimum_fraction E0*), particles near melting are too soft for the load;
/// - a closing speed above the one the time step was chosen for (a collision faster than the
///   automatic step assumed): lower time.step or the speeds;
/// - otherwise a step too large for the stiffness, or particles too soft for the loads.
/// Called once, when a run fails: a full pass over the pairs and walls.

#include "dem/engine/solver.hpp"

#include <string>

namespace pulvis::dem {

/// The deepest contact now and the cause it shows, as a sentence for the failure message.
/// Depths are measured as the run measures them: against `size` (size_radii), at most r_i + r_j.
[[nodiscard]] std::string diagnose_overlap(const ParticleStore& p, const NeighborList& pairs,
                                           const std::vector<Wall>& walls,
                                           const SolverSettings& settings, double time,
                                           const double* size);

} // namespace pulvis::dem
