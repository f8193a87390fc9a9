// Solver::write_checkpoint / read_checkpoint: the run's state, each part by its owner, and the
// solver's own clock, counters, ledger and clump bookkeeping.
#include "dem/engine/solver.hpp"

#include "base/error.hpp"
#include "dem/particles/reorder.hpp"

#include <algorithm>
#include <memory>

#include <fmt/format.h>

namespace pulvis::dem {

void Solver::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  PULVIS_CHECK(record_ == nullptr, "a checkpoint cannot be written while a thermal record is open");
  if (!halo_) {
    write_state(out, prefix);
    return;
  }
  // Decomposed: each rank's state as an archive of its own, written by that rank under
  // prefix/rank_<r> of the same file (parallel HDF5), with the rank count (on another count the
  // parts are dealt out afresh).
  ArchiveWriter part = ArchiveWriter::in_memory();
  write_state(part, "dem");
  halo_->write_checkpoint(part, "halo");
  out.put_int(prefix + "/ranks", halo_->size());
  out.put(prefix + "/clock", std::vector<double>{t_, motion_origin_, settings_.dt}); // every rank's
  out.put_parts(prefix, halo_->communicator(), part.image());
}

void Solver::read_checkpoint(const ArchiveReader& in, const std::string& prefix) {
  decided_ahead_   = false; // the first step decides at its drift, as the written run's did ahead
  const bool split = in.has(prefix + "/ranks");
  const int  here  = halo_ ? halo_->size() : 1;
  if (split) {
    const auto ranks = in.integer(prefix + "/ranks");
    in.require(ranks >= 1, "no rank count");
    if (halo_ && ranks == here) { // each rank its own part: the run continues bit for bit
      const auto          name  = fmt::format("{}/rank_{}", prefix, halo_->rank());
      const auto          bytes = in.uint8s(name);
      const ArchiveReader part(bytes, in.path().string() + ":" + name);
      read_state(part, "dem");
      halo_->read_checkpoint(part, "halo");
      return;
    }
    // Another rank count: every part is read, and the particles (and bodies) dealt out afresh.
    std::vector<std::vector<std::uint8_t>>      bytes;
    std::vector<std::unique_ptr<ArchiveReader>> readers;
    for (std::int64_t r = 0; r < ranks; ++r) {
      const auto name = fmt::format("{}/rank_{}", prefix, r);
      bytes.push_back(in.uint8s(name));
      readers.push_back(
          std::make_unique<ArchiveReader>(bytes.back(), in.path().string() + ":" + name));
    }
    std::vector<const ArchiveReader*> parts;
    for (const auto& r : readers)
      parts.push_back(r.get());
    read_redistributed(parts, "dem");
    return;
  }
  if (halo_) { // one part (a run on one rank, or every particle on every rank): dealt out
    read_redistributed({&in}, prefix);
    return;
  }
  read_state(in, prefix);
}

void Solver::read_redistributed(const std::vector<const ArchiveReader*>& parts,
                                const std::string&                       prefix) {
  // Each part read into a solver of its own (this scene, no particles, no decomposition), then
  // taken apart: the particles with their forces, their wall states and heat deposits, and the
  // histories of the pairs they list; the bodies with their sub-spheres, each sub-sphere naming
  // its body by its index in all parts' bodies; the sums of the ledger and the walls' heat go to
  // rank 0.
  SolverSettings alone = settings_;
  alone.decomposition  = MPI_COMM_NULL;
  const bool    heat   = settings_.heat.enabled;
  const bool    clumps = particles_.has_clumps();
  ParticleStore all;
  all.with_heat   = heat;
  all.with_clumps = clumps;
  BodyStore         all_bodies;
  std::vector<Vec3> images, arms; // per sub-sphere, as the parts keep them
  std::vector<std::vector<WallParticleState>> states(walls_.size());
  std::vector<std::vector<HeatDeposit>>       deposits(walls_.size()), orphans(walls_.size());
  std::vector<double>                         into(walls_.size(), 0.0);
  std::vector<CarriedHistory>                 histories;
  HeatLedger                                  sums;
  std::size_t                                 removed = 0;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    ParticleStore none;
    none.with_heat   = heat;
    none.with_clumps = clumps;
    Solver part(alone, std::move(none), walls_);
    part.read_state(*parts[k], prefix);
    part.neighbors_.set_class_reference(r_max_); // the keys of this run's classes
    auto& q = part.particles_;
    part.neighbors_.stash_histories(q);
    const auto first_body = std::uint32_t(all_bodies.size());
    {
      Parcel bodies;
      for (std::size_t b = 0; b < part.bodies_.size(); ++b)
        part.bodies_.to_parcel(b, bodies);
      ParcelReader r(bodies.bytes);
      while (!r.done())
        all_bodies.from_parcel(r);
    }
    Parcel one;
    for (std::size_t i = 0; i < q.n_local; ++i) {
      one.clear();
      q.owned_to_parcel(i, one);
      ParcelReader r(one.bytes);
      all.owned_from_parcel(r);
      all.force.back()  = q.force[i];
      all.torque.back() = q.torque[i];
      if (q.is_member(i)) {
        all.body.back() = first_body + q.body[i];
        images.push_back(part.images_[i]);
        arms.push_back(part.arms_[i]);
      } else if (clumps) {
        images.push_back({});
        arms.push_back({});
      }
      for (std::size_t w = 0; w < walls_.size(); ++w) {
        const auto& pw = part.walls_[w];
        states[w].push_back(pw.particle_state(i));
        deposits[w].push_back(i < pw.heat.deposits.size() ? pw.heat.deposits[i] : HeatDeposit{});
      }
      part.neighbors_.carried_histories(q.id[i], histories);
    }
    const auto& l = part.ledger_;
    sums.stored_initial += l.stored_initial;
    sums.convection_in += l.convection_in;
    sums.radiation_in += l.radiation_in;
    sums.removed_out += l.removed_out;
    sums.turnover += l.turnover;
    sums.wall_in.resize(l.wall_in.size(), 0.0);
    for (std::size_t w = 0; w < l.wall_in.size(); ++w)
      sums.wall_in[w] += l.wall_in[w];
    removed += part.n_removed_;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      into[w] += part.walls_[w].heat.into_powder;
      const auto& o = part.walls_[w].heat.orphans;
      orphans[w].insert(orphans[w].end(), o.begin(), o.end());
    }
    if (k == 0) { // the clock, counters and walls' poses are every part's
      t_              = part.t_;
      steps_          = part.steps_;
      motion_started_ = part.motion_started_;
      motion_origin_  = part.motion_origin_;
      floor_warned_   = part.floor_warned_;
      softening_      = part.softening_;
      pair_reach_     = part.pair_reach_;
      wall_reach_     = part.wall_reach_;
      frozen_below_   = part.frozen_below_;
      rest_margin_    = part.rest_margin_;
      heat_.set_last_step(part.heat_.shortest_time_constant(), part.heat_.substeps());
      sums.reference_temperature = l.reference_temperature;
      walls_                     = part.walls_;
    }
  }
  {
    std::vector<std::uint32_t> ids(all.id.begin(), all.id.begin() + long(all.n_local));
    std::sort(ids.begin(), ids.end());
    const auto twice = std::adjacent_find(ids.begin(), ids.end());
    parts[0]->require(twice == ids.end(), fmt::format("particle {} is in two ranks' parts",
                                                      twice == ids.end() ? 0 : *twice));
  }
  // This rank's share, with what belongs to each particle; a body and all its sub-spheres go to
  // the rank of its centre of mass (keep_own_bodies, as for a scene's bodies).
  const bool lead = !halo_ || halo_->rank() == 0;
  particles_      = std::move(all);
  bodies_         = std::move(all_bodies);
  images_         = std::move(images);
  arms_           = std::move(arms);
  if (halo_) {
    const auto other = clumps ? keep_own_bodies() : halo_->others_of_all(particles_);
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      apply_keep(states[w], other);
      apply_keep(deposits[w], other);
    }
    if (clumps) {
      apply_keep(images_, other);
      apply_keep(arms_, other);
    }
    particles_.remove_if(other);
  }
  ledger_                       = lead ? sums : HeatLedger{};
  ledger_.reference_temperature = sums.reference_temperature;
  if (heat)
    ledger_.wall_in.resize(walls_.size(), 0.0);
  n_removed_ = lead ? removed : 0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    auto& wall = walls_[w];
    wall.resize(particles_.n_local);
    for (std::size_t i = 0; i < particles_.n_local; ++i)
      wall.set_particle_state(i, states[w][i]);
    if (!wall.heat.deposits.empty())
      wall.heat.deposits = deposits[w];
    wall.heat.into_powder = lead ? into[w] : 0.0;
    wall.heat.orphans     = lead ? orphans[w] : std::vector<HeatDeposit>{};
  }
  neighbors_.set_reach(pair_reach_);
  neighbors_.restash(histories);
  rebuild(); // this rank's list and halo copies; the forces are the checkpoint's
}

void Solver::write_state(ArchiveWriter& out, const std::string& prefix) const {
  out.put_int(prefix + "/contact_law", std::int64_t(law_.index()));
  out.put(prefix + "/clock", std::vector<double>{t_, motion_origin_, settings_.dt});
  out.put(prefix + "/counters",
          std::vector<std::int64_t>{steps_, motion_started_ ? 1 : 0, std::int64_t(n_contacts_),
                                    std::int64_t(n_removed_), floor_warned_ ? 1 : 0,
                                    softening_.floored ? 1 : 0, heat_.substeps()});
  out.put(prefix + "/reports",
          std::vector<double>{max_overlap_, pair_reach_, wall_reach_, softening_.floored_at,
                              heat_.shortest_time_constant()});
  out.put(prefix + "/frozen", std::vector<double>{frozen_below_, rest_margin_});
  particles_.write_checkpoint(out, prefix + "/particles");
  neighbors_.write_checkpoint(out, prefix + "/neighbors");
  bodies_.write_checkpoint(out, prefix + "/bodies");
  out.put(prefix + "/bodies/images", std::span<const Vec3>(images_));
  out.put(prefix + "/bodies/arms", std::span<const Vec3>(arms_));
  out.put_int(prefix + "/walls/size", std::int64_t(walls_.size()));
  for (std::size_t k = 0; k < walls_.size(); ++k)
    walls_[k].write_checkpoint(out, fmt::format("{}/walls/{}", prefix, k));
  const auto& l = ledger_;
  out.put(prefix + "/ledger/sums",
          std::vector<double>{l.reference_temperature, l.stored_initial, l.convection_in,
                              l.radiation_in, l.removed_out, l.turnover});
  out.put(prefix + "/ledger/wall_in", std::span<const double>(l.wall_in));
}

void Solver::read_state(const ArchiveReader& in, const std::string& prefix) {
  in.require(in.integer(prefix + "/contact_law") == std::int64_t(law_.index()),
             "written with another contact law than the scene's");
  const auto n_walls = in.integer(prefix + "/walls/size");
  in.require(n_walls == std::int64_t(walls_.size()),
             fmt::format("it has {} walls, the scene {}", n_walls, walls_.size()));
  const bool heat   = settings_.heat.enabled;
  const bool clumps = particles_.has_clumps(); // the scene's (a rank may hold none of them)
  particles_.read_checkpoint(in, prefix + "/particles");
  auto& p = particles_;
  in.require(p.has_heat() == heat, heat ? "written without heat, the scene has heat"
                                        : "written with heat, the scene "
                                          "has none");
  for (std::size_t i = 0; i < p.size(); ++i)
    in.require(p.material[i] < settings_.materials.size(),
               fmt::format("particle {} has material {} of the scene's {}", p.id[i], p.material[i],
                           settings_.materials.size()));
  neighbors_.read_checkpoint(in, prefix + "/neighbors", p);
  bodies_.read_checkpoint(in, prefix + "/bodies");
  in.get(prefix + "/bodies/images", images_);
  in.get(prefix + "/bodies/arms", arms_);
  in.require(p.body.size() == (clumps ? p.size() : 0) && (clumps || bodies_.empty()),
             clumps ? "written without clumps, the scene has clumps"
                    : "written with clumps, the scene has none");
  if (p.has_clumps()) {
    // Halo copies of another rank's sub-spheres, and their periodic images, carry kRemoteBody.
    for (std::size_t i = 0; i < p.size(); ++i)
      in.require(
          p.body[i] == ParticleStore::kFree || p.body[i] < bodies_.size() ||
              (i >= p.n_local && p.body[i] == ParticleStore::kRemoteBody),
          fmt::format("particle {} belongs to body {} of {}", p.id[i], p.body[i], bodies_.size()));
    in.require(images_.size() == p.n_local && arms_.size() == p.n_local,
               "the sub-spheres' images and arms are not one per particle");
  }
  for (std::size_t k = 0; k < walls_.size(); ++k)
    walls_[k].read_checkpoint(in, fmt::format("{}/walls/{}", prefix, k), p.n_local);

  const auto clock = in.doubles(prefix + "/clock", 3);
  t_               = clock[0];
  motion_origin_   = clock[1];
  if (in.has(prefix + "/frozen")) { // a checkpoint of before freezing has no powder frozen
    const auto frozen = in.doubles(prefix + "/frozen", 2);
    frozen_below_     = frozen[0];
    rest_margin_      = frozen[1];
  }
  const auto counters = in.int64s(prefix + "/counters");
  in.require(counters.size() == 7,
             fmt::format("'{}/counters' has {} entries, not 7", prefix, counters.size()));
  steps_                = long(counters[0]);
  motion_started_       = counters[1] != 0;
  n_contacts_           = std::size_t(counters[2]);
  n_removed_            = std::size_t(counters[3]);
  floor_warned_         = counters[4] != 0;
  softening_.floored    = counters[5] != 0;
  const auto reports    = in.doubles(prefix + "/reports", 5);
  max_overlap_          = reports[0];
  pair_reach_           = reports[1];
  wall_reach_           = reports[2];
  softening_.floored_at = reports[3];
  heat_.set_last_step(reports[4], int(counters[6]));
  neighbors_.set_reach(pair_reach_);

  const auto sums               = in.doubles(prefix + "/ledger/sums", 6);
  ledger_.reference_temperature = sums[0];
  ledger_.stored_initial        = sums[1];
  ledger_.convection_in         = sums[2];
  ledger_.radiation_in          = sums[3];
  ledger_.removed_out           = sums[4];
  ledger_.turnover              = sums[5];
  in.get(prefix + "/ledger/wall_in", ledger_.wall_in);
  in.require(ledger_.wall_in.size() == (heat ? walls_.size() : 0),
             "the ledger's wall entries are not one per wall");
  update_sizes();
}

} // namespace pulvis::dem
