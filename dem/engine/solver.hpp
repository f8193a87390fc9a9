#pragma once
/// @file solver.hpp
/// @brief The DEM time loop for spheres: velocity Verlet, linked-cell Verlet lists, periodic
/// ghosts, walls.
///
/// One step (velocity Verlet; Allen & Tildesley, Computer Simulation of Liquids, 2nd ed., 3.2):
///   v += dt/2 F/m,  w += dt/2 T/I,  x += dt v      (kick, drift)
///   move walls to t + dt; rebuild the Verlet list if needed, else refresh ghosts
///   F, T = gravity + contacts(x, v)                 (forces at t + dt, half-step velocities)
///   v += dt/2 F/m,  w += dt/2 T/I                   (kick)
/// Translation and rotation of spheres are both second order; without damping the energy error
/// is O(dt^2) and bounded (symplectic).
///
/// Clumps (dem/clumps/bodies.hpp) take the same step on their bodies: the kick and drift move the
/// bodies (translation as above, rotation by the splitting integrator of the Euler equations,
/// dem/clumps/rigid_rotation.hpp), the sub-spheres are placed from them, and the forces on the
/// sub-spheres are summed into the bodies' forces and torques before the second kick. A scene of
/// spheres only has no bodies and runs the sphere loops alone.
///
/// The contact law is chosen once per scene and resolved at compile time: the solver holds the
/// std::variant of the registry's laws (dem/contact/contact_laws.hpp) and visits it once per
/// step, outside the loops.

#include "dem/clumps/bodies.hpp"
#include "dem/contact/contact_laws.hpp"
#include "dem/contact/pair_params.hpp"
#include "dem/heat/heat.hpp"
#include "dem/heat/heat_integrator.hpp"
#include "dem/heat/softening.hpp"
#include "dem/heat/thermal_replay.hpp"
#include "dem/neighbors/neighbor_list.hpp"
#include "dem/parallel/halo.hpp"
#include "dem/particles/domain.hpp"
#include "dem/particles/particles.hpp"
#include "dem/walls/wall.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <variant>
#include <vector>

namespace pulvis::dem {

struct SolverSettings {
  Domain                domain;
  Vec3                  gravity{0, 0, -9.81}; ///< [m/s^2]
  double                dt   = 0;             ///< time step [s]
  double                skin = 0;             ///< Verlet skin [m]
  ContactModels         contact;              ///< one model per role (dem/contact/models.hpp)
  std::vector<Material> materials;            ///< particles' and walls' materials
  /// A contact deeper than this fraction of the smaller radius stops the run (instability); a
  /// clump's radius is its volume-equivalent one (size_radii), and a pair's depth counts at
  /// least against r_i + r_j, where the centres would pass.
  double max_overlap_fraction = 0.5;
  /// The stiff core of every contact beyond a fraction of that depth (overlap_core.hpp).
  OverlapCoreSettings core;
  /// The largest damping of a contact the step integrates (damping_limit.hpp).
  DampingLimitSettings damping_limit;
  /// The closing speed the time step was chosen for [m/s] (0: not known); a failure names a
  /// faster collision as its cause (overlap_diagnosis.hpp).
  double design_speed = 0;
  /// Heat transfer; disabled: no thermal arrays, no thermal work.
  HeatSettings heat;
  /// Spread the particles over the ranks of this communicator (dem/parallel/halo.hpp; every rank
  /// passes the same particles, each keeps its slab's). MPI_COMM_NULL, or one rank: this process
  /// holds and computes every particle.
  MPI_Comm decomposition = MPI_COMM_NULL;
};

struct Energies {
  double               translational = 0; ///< sum m v^2 / 2 [J]
  double               rotational    = 0; ///< sum I w^2 / 2 [J]
  double               gravitational = 0; ///< -sum m g.x [J]
  double               elastic       = 0; ///< stored in contacts and van der Waals gaps [J]
  [[nodiscard]] double kinetic() const { return translational + rotational; }
  [[nodiscard]] double total() const { return kinetic() + gravitational + elastic; }
};

/// What a run reports of the solver's state, over all ranks of a decomposition (Solver::totals).
struct SolverTotals {
  std::size_t         particles            = 0; ///< owned particles (sub-spheres included)
  std::size_t         contacts             = 0;
  std::size_t         removed              = 0;
  double              max_overlap_fraction = 0;
  std::vector<Vec3>   wall_force, wall_torque; ///< per wall [N], [N m]
  std::vector<double> wall_heat;               ///< Wall::heat.into_powder per wall [J]
  /// Heat (with a scene with heat): the ledger's entries summed, its stored energy and
  /// imbalance, and the particles' temperatures.
  HeatLedger ledger;
  double     stored = 0, imbalance = 0;
  double     heat_capacity    = 0; ///< sum of the particles' C [J/K]
  double     temperature_mean = 0, temperature_min = 0, temperature_max = 0;
  /// Translational kinetic energy of the free spheres and the bodies [J], and their number: a
  /// clump counts once (what "settled" and "static" are judged by).
  double      kinetic_free = 0;
  std::size_t n_free       = 0;
  std::size_t listed_pairs = 0, ghosts = 0, memory_bytes = 0;
};

class Solver {
public:
  /// `bodies`: the clumps whose sub-spheres are among `particles` (none: spheres only).
  Solver(SolverSettings settings, ParticleStore particles, std::vector<Wall> walls,
         BodyStore bodies = {});

  /// Advances one time step.
  void step();
  /// Advances n steps.
  void run_steps(long n);
  /// Starts the prescribed wall motion now (the spreading phase); before, walls are at rest.
  void start_motion();
  /// Adds particles between steps (a dose of powder, solver_insert.cpp): the owned particles of
  /// `batch` (free spheres, or sub-spheres of the bodies of `batch_bodies`, indexed there) join
  /// this solver with their state; under a decomposition every rank passes the same batch and
  /// keeps what its slab owns (bodies by their centres). Each starts under gravity alone (the
  /// force of its first half kick), so it must touch nothing: the caller places the batch clear
  /// of every particle and wall. Its ids must be new. With heat, each particle's enthalpy
  /// C (T - T_ref) enters the ledger's stored_initial (the particles' stored energy when they
  /// entered the run), so the ledger's balance holds across a dose. The lists are rebuilt at
  /// once. Collective; not while a thermal record is open.
  void insert(const ParticleStore& batch, const BodyStore& batch_bodies = {});
  /// Takes the flagged owned particles out of the run between steps (a build's fused layer,
  /// solver_insert.cpp): a flagged sub-sphere takes its whole body. With heat, their enthalpy
  /// C (T - T_ref) leaves through the ledger's removed_out, as for particles leaving the domain
  /// (they are not counted in n_removed()). The lists are rebuilt at once. Returns the particles
  /// taken out on this rank. Collective; not while a thermal record is open.
  std::size_t take_out(std::vector<char> flags);
  /// Freezes the powder whose centres lie below z (a build's powder buried under its top layers;
  /// docs/build.md, "Frozen powder"): from the next force evaluation on, a free sphere whose
  /// centre, or a clump whose centre of mass, lies below z is held at rest (no force, torque or
  /// velocity: the step leaves it where it is) and stays a contact partner of the particles in
  /// motion (their contacts with it are computed in full); a pair of two frozen particles
  /// conducts through its contact as it was when it froze (ContactLaw::at_rest) and costs no
  /// contact law, nor does a frozen particle's contact with a wall (conduction only). The height
  /// only rises: a lower z than the present one is ignored. Collective under a decomposition.
  void freeze_below(double z);
  /// The height below which particles are frozen [m] (-inf: none).
  [[nodiscard]] double frozen_below() const { return frozen_below_; }
  /// The owned particles frozen now (sub-spheres counted), over all ranks. Collective.
  [[nodiscard]] std::size_t n_frozen() const;
  /// The largest particle id and body id over all ranks (0 without any), for new ids. Collective.
  [[nodiscard]] std::pair<std::uint32_t, std::uint32_t> largest_ids() const;

  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] long   steps() const { return steps_; }
  [[nodiscard]] double dt() const { return settings_.dt; }
  [[nodiscard]] bool   motion_started() const { return motion_started_; }
  [[nodiscard]] double motion_time() const { return motion_started_ ? t_ - motion_origin_ : 0; }

  [[nodiscard]] const ParticleStore&     particles() const { return particles_; }
  [[nodiscard]] const std::vector<Wall>& walls() const { return walls_; }
  [[nodiscard]] const BodyStore&         bodies() const { return bodies_; }
  [[nodiscard]] const SolverSettings&    settings() const { return settings_; }
  [[nodiscard]] const NeighborList&      neighbors() const { return neighbors_; }
  [[nodiscard]] const PairTable&         pairs() const { return pairs_; }

  /// Sums over all ranks under a decomposition (collective then: every rank calls).
  [[nodiscard]] Energies energies() const;
  /// The same for what a run reports (collective under a decomposition).
  [[nodiscard]] SolverTotals totals() const;
  [[nodiscard]] std::size_t  n_contacts() const { return n_contacts_; }
  [[nodiscard]] std::size_t  n_removed() const { return n_removed_; }
  /// Largest overlap / smaller radius (as max_overlap_fraction measures it) in the last force
  /// evaluation.
  [[nodiscard]] double max_overlap_fraction() const { return max_overlap_; }
  /// How far beyond contact the contact law acts [m]: between particles (the neighbour list
  /// reaches this far beyond its skin) and between a particle and a wall. 0 without cohesion.
  [[nodiscard]] double pair_reach() const { return pair_reach_; }
  [[nodiscard]] double wall_reach() const { return wall_reach_; }
  /// The two reaches for particles of the materials flagged in `used` (largest radius r_max)
  /// and walls of the materials `walls`, at the softest modulus the scene's heat can reach.
  [[nodiscard]] static std::pair<double, double> reaches(const SolverSettings& settings,
                                                         const PairTable& pairs, double r_max,
                                                         const std::vector<char>&          used,
                                                         const std::vector<std::uint16_t>& walls);
  /// The whole state of the run (solver_checkpoint.cpp) under `prefix`: particles, bodies, the
  /// neighbour list with its histories, walls, the heat ledger, time and counters. Written
  /// between steps (not while a thermal record is open); read into a solver made from the same
  /// scene, after which the next step() is the step the checkpointed run took next, bit for bit.
  /// Reading throws InputError (naming the file and what differs) for a checkpoint of another
  /// scene: other walls, heat or clumps switched on or off, another contact law.
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix);
  /// Memory held by particles, lists and histories [bytes].
  [[nodiscard]] std::size_t bytes() const;

  /// Every rank's owned particles by ascending id and their bodies by ascending id (the
  /// sub-spheres' `body` indexing these), on rank `root`; empty elsewhere. Collective under a
  /// decomposition; for output, which is then the same whatever the rank count.
  struct Gathered {
    ParticleStore particles;
    BodyStore     bodies;
  };
  [[nodiscard]] Gathered gather(int root = 0) const;

  /// The decomposition over ranks (nullptr: this process holds every particle).
  [[nodiscard]] const Halo* halo() const { return halo_.get(); }
  [[nodiscard]] bool        decomposed() const { return halo_ != nullptr; }

  [[nodiscard]] bool                  has_heat() const { return settings_.heat.enabled; }
  [[nodiscard]] const HeatLedger&     heat_ledger() const { return ledger_; }
  [[nodiscard]] const HeatIntegrator& heat() const { return heat_; }
  /// Walls, for the coupling (temperature callbacks, draining deposits).
  [[nodiscard]] std::vector<Wall>& walls_mutable() { return walls_; }
  /// Starts recording the thermal links of the following steps into `record` (thermal_replay.hpp);
  /// nullptr stops. The record must outlive the recording.
  void record_thermal(ThermalRecord* record);
  /// Records every step's thermal links in heat().links (diagnostics); by default a step keeps
  /// them only when its heat needs them (sub-steps, a thermal record).
  void keep_links(bool on) { keep_links_ = on; }
  /// Steps whose links were made after their forces (sub-steps that the last step did not
  /// announce).
  [[nodiscard]] std::size_t n_links_made_after() const { return links_made_after_; }
  /// Integrates the recorded window's heat balance again from its start, the walls `replayed`
  /// taking their temperatures from `t_wall`; the mechanics are not touched.
  void replay_thermal(ThermalRecord& record, const std::vector<std::uint32_t>& replayed,
                      const ThermalRecord::WallTemperature& t_wall);

private:
  void                      rebuild();
  void                      compute_forces();
  template <bool Heat> void pair_forces();
  /// The step's thermal links, by the pair kernel once more (PairHeat::links_only), for a step
  /// whose pair pass did not record them and which turns out to need heat sub-steps.
  void                                 make_links();
  template <class Law, bool Heat> void wall_forces();
  template <class Law, bool Heat, class Geometry>
  void wall_forces(Wall& w, std::uint32_t index, const Geometry& g);
  /// Makes the wall's candidate list (Wall::candidates) from every owned particle.
  template <class Geometry> void find_wall_candidates(Wall& w, const Geometry& g, double reach);
  void                           check_state() const;
  /// This process's part of write_checkpoint / read_checkpoint.
  void write_state(ArchiveWriter& out, const std::string& prefix) const;
  void read_state(const ArchiveReader& in, const std::string& prefix);
  /// Reads the parts of a checkpoint written on another rank count and deals the particles out
  /// over this run's ranks (the same physics, not the same bits: new lists and halo copies).
  void                      read_redistributed(const std::vector<const ArchiveReader*>& parts,
                                               const std::string&                       prefix);
  [[nodiscard]] std::string unstable_message() const;
  void                      set_reach();
  /// Whether owned particle i is frozen (freeze_below): a free sphere by its centre, a
  /// sub-sphere by its body's centre of mass.
  [[nodiscard]] bool frozen(std::size_t i) const {
    return particles_.is_member(i) ? bodies_.x[particles_.body[i]].z < frozen_below_
                                   : particles_.x[i].z < frozen_below_;
  }
  /// Zeroes the frozen particles' and bodies' forces, torques and velocities (after the forces).
  void hold_frozen();
  /// The height below which a pair of particles is certainly frozen on both sides, by their own
  /// centres: a sub-sphere lies within rest_margin_ of its body's centre.
  [[nodiscard]] double rest_below() const { return frozen_below_ - rest_margin_; }
  /// Per particle the size contact depths are measured against (size_radii): the radius of a
  /// scene of spheres, the bodies' sizes with clumps (made again at each build).
  [[nodiscard]] const double* sizes() const {
    return size_radius_.empty() ? particles_.radius.data() : size_radius_.data();
  }
  void update_sizes();
  // Clumps over ranks (body_migration.cpp).
  /// Per owned particle the x that decides its rank: its own, a sub-sphere's body's centre.
  [[nodiscard]] std::vector<double> owner_keys() const;
  /// Of bodies and particles every rank holds whole (a scene as read, a checkpoint read on
  /// another rank count): keeps this rank's bodies (each on the rank of its centre of mass) and
  /// returns the flags of the particles that are another rank's, for the caller to drop with
  /// what it keeps beside them.
  [[nodiscard]] std::vector<char> keep_own_bodies();
  /// Rebalances and moves bodies with their sub-spheres (and free particles) to their ranks.
  void migrate_with_bodies(const std::vector<char>& remove);
  void remove_outside(std::vector<char>& remove, std::size_t& n_out);

  /// The two largest of a set of values (squared displacements since the last build).
  struct TwoLargest {
    double first = 0, second = 0;
    void   take(double x) {
        if (x > first)
        second = first, first = x;
      else if (x > second)
        second = x;
    }
  };
  /// Of the owned particles at positions x(i) (their next drift's, or their present ones).
  template <class X> [[nodiscard]] TwoLargest largest_displacements(X&& x) const {
    const auto& at_build = neighbors_.positions_at_build();
    if (at_build.size() != particles_.n_local)
      return {INFINITY, INFINITY};
    TwoLargest d;
    for (std::size_t i = 0; i < particles_.n_local; ++i)
      d.take(norm2(x(i) - at_build[i]));
    return d;
  }
  /// Each owned particle's load for balancing the ranks (Halo::rebalance), in integer units from
  /// the last force evaluation: 7 per particle, 3 per pair it lists and 8 more if the pair
  /// touches, 32 per wall contact. The weights are a least-squares fit of each rank's measured
  /// compute time per step, between the builds of the full heated-plate case on two ranks, to
  /// these four counts (docs/performance.md, "Balancing by measured costs"): deterministic, so a
  /// run's decomposition, and its result, do not depend on the machine's timing.
  [[nodiscard]] std::vector<std::uint32_t> particle_loads() const;
  /// Whether the list needs a build, by every rank's two largest displacements (the rule of
  /// NeighborList::needs_rebuild over all ranks' particles; collective).
  [[nodiscard]] bool stale_over_ranks(TwoLargest mine) const;

  template <class F> void for_free(F&& f) {
    const auto& p = particles_;
    if (!p.has_clumps())
      for (std::size_t i = 0; i < p.n_local; ++i)
        f(i);
    else
      for (std::size_t i = 0; i < p.n_local; ++i)
        if (p.body[i] == ParticleStore::kFree)
          f(i);
  }

  SolverSettings      settings_;
  ParticleStore       particles_;
  std::vector<Wall>   walls_;
  BodyStore           bodies_;
  std::vector<Vec3>   images_;      // periodic image of each sub-sphere relative to its body
  std::vector<Vec3>   arms_;        // R s_i of each sub-sphere, from the last placement
  std::vector<double> size_radius_; // size_radii() with clumps, from the last build
  PairTable           pairs_;
  AnyContactLaw       law_;
  NeighborList        neighbors_;
  double              t_              = 0;
  long                steps_          = 0;
  bool                motion_started_ = false;
  double              motion_origin_  = 0;
  std::size_t         n_contacts_     = 0;
  std::size_t         n_removed_      = 0;
  std::vector<char>   taken_; // owned particles the next build takes out (take_out)
  double              max_overlap_ = 0;
  double              pair_reach_  = 0;
  double              wall_reach_  = 0;
  HeatIntegrator      heat_;
  HeatLedger          ledger_;
  ThermalRecord*      record_         = nullptr;
  bool                links_recorded_ = true; // this step's pair pass recorded its links
  // Over ranks: the next step's rebuild decision, taken with this step's last collective.
  bool                  decided_ahead_ = false, stale_ahead_ = false;
  bool                  keep_links_       = false;
  std::size_t           links_made_after_ = 0;
  ContactSoftening      softening_;
  bool                  floor_warned_ = false;
  bool                  core_warned_  = false; ///< a contact reached the stiff core's onset
  std::shared_ptr<Halo> halo_;                 // with a decomposition over several ranks
  double                r_max_ = 0;            // largest radius of all ranks' particles
  double body_reach_           = 0; // farthest sub-sphere centre from its body's centre of mass
  double frozen_below_         = -INFINITY; // freeze_below's height [m]
  // The farthest sub-sphere centre from its body's of every body the run has held, on every rank
  // (the scene's and every dose's clumps; body_reach_ is the scene's, for the halo) [m].
  double rest_margin_ = 0;
};

} // namespace pulvis::dem
