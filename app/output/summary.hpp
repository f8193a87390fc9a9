#pragma once
/// @file summary.hpp
/// @brief summary.json: what a run did and how it ended (status, diagnosis, time step, contact
/// models, particles, walls, heat and temperature statistics, the coupled substrate's blocks,
/// packing, memory). Written at the end of a run and when it fails.

#include "app/scene/scene.hpp"
#include "app/substrate/substrate_link.hpp"
#include "dem/engine/solver.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace pulvis::app {

/// How the run went, besides the solver's state.
struct RunRecord {
  std::string status = "ok"; ///< "ok" or "failed"
  std::string diagnosis;     ///< the failure's message
  std::string stop_reason       = "end time reached";
  double      wall_time_s       = 0;
  double      particle_steps    = 0; ///< sum over steps of the owned particles
  double      settle_end        = 0; ///< [s]
  std::size_t particles_initial = 0;
  std::string restarted_from;   ///< the checkpoint this run continued from (empty: none)
  double      restart_time = 0; ///< its time [s]
  /// Where one rank's wall time went since this process started [s].
  struct WallTimes {
    double total     = 0;
    double particles = 0; ///< DEM steps (forces, integration, heat, neighbour lists)
    double messages  = 0; ///< of the particles' time: the decomposition's messages and waiting
    double substrate = 0; ///< coupling windows: the exchange and the substrate's solves
    double output    = 0; ///< series rows, ParaView frames, checkpoints
  };
  std::vector<WallTimes> wall_times; ///< one per rank, in rank order
};

/// The run's summary.json. Collective under a decomposition (every rank calls): counts, ledgers and
/// loads are every rank's; `particles` and `bodies` are every rank's on the writing rank (the
/// solver's own on one rank), for the distributions.
[[nodiscard]] nlohmann::ordered_json
run_summary(const Scene& scene, const dem::Solver& solver, const dem::ParticleStore& particles,
            const dem::BodyStore& bodies, const SubstrateLink& substrate, const RunRecord& record);

} // namespace pulvis::app
