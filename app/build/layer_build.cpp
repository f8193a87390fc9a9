#include "app/build/layer_build.hpp"

#include "dem/analysis/box_packing.hpp"
#include "dem/analysis/grains.hpp"
#include "dem/io/clump_insertion.hpp"
#include "dem/io/insertion.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace pulvis::app {

namespace {

/// The largest of a value over all ranks.
double largest(const dem::Solver& s, double mine) {
  if (s.decomposed()) // the element-wise form: max(double) would take a step's carried values
    s.halo()->max(std::span<double>(&mine, 1));
  return mine;
}

} // namespace

LayerBuild::LayerBuild(const Scene& scene, const std::filesystem::path& out_dir, bool writer)
    : scene_(scene), build_(*scene.build), out_dir_(out_dir), writer_(writer) {}

std::vector<std::int64_t> LayerBuild::state() const {
  return {next_, std::int64_t(rows_), dosed_particles_, dosed_bodies_};
}

void LayerBuild::resume(const std::vector<std::int64_t>& state) {
  PULVIS_CHECK(state.size() == 4, "a build's checkpoint state of {} entries", state.size());
  next_            = int(state[0]);
  rows_            = std::size_t(state[1]);
  dosed_particles_ = long(state[2]);
  dosed_bodies_    = long(state[3]);
}

bool LayerBuild::due(dem::Solver& solver) {
  if (next_ >= build_.layers || !solver.motion_started())
    return false;
  const double at = build_.dose_time[std::size_t(next_)];
  if (solver.motion_time() < at - 0.5 * solver.dt())
    return false;
  record(solver, next_ - 1); // the layer before ends where the next dose begins
  dose(solver, next_);
  ++next_;
  return true;
}

void LayerBuild::finish(dem::Solver& solver) {
  if (rows_ < std::size_t(next_))
    record(solver, next_ - 1);
}

void LayerBuild::dose(dem::Solver& solver, int layer) {
  const auto&     src  = build_.dose;
  const auto&     ds   = scene_.dem;
  const auto&     dom  = ds.settings.domain;
  dem::RegionFill fill = src.fill;
  // On the powder under the region's footprint (it falls from there).
  const auto& p   = solver.particles();
  double      top = fill.lower.z;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const Vec3& x = p.x[i];
    if (x.x >= fill.lower.x && x.x <= fill.upper.x && x.y >= fill.lower.y && x.y <= fill.upper.y)
      top = std::max(top, x.z + p.radius[i]);
  }
  top               = largest(solver, top);
  const double high = fill.upper.z - fill.lower.z;
  fill.lower.z      = top;
  fill.upper.z      = top + high;
  if (fill.upper.z > dom.upper.z)
    throw RunError(fmt::format(
        "build: the dose of layer {} needs its region up to z = {:.4g} m (the powder under it "
        "reaches {:.4g} m), above the domain's top {:.4g} m: raise domain.upper, or lower the "
        "region of the first particles entry or build.dose.factor",
        layer + 1, fill.upper.z, top, dom.upper.z));
  if (fill.count > 0)
    fill.count = std::max(1L, std::lround(double(fill.count) * build_.dose_factor));
  else
    fill.bulk_volume *= build_.dose_factor;
  fill.seed += 1000003ULL * std::uint64_t(layer); // a dose of its own, the same on every rank
  const auto [last_id, last_body] = solver.largest_ids();
  std::uint32_t      next_id = last_id + 1, next_body = last_body + 1;
  dem::ParticleStore batch;
  dem::BodyStore     bodies;
  if (src.clumps()) {
    const dem::ClumpFill cf{fill, src.shapes, src.fractions};
    (void)dem::fill_region_clumps(batch, bodies, cf, ds.shapes, src.sizes ? &*src.sizes : nullptr,
                                  next_id, next_body, solver.walls(), dom);
  } else {
    (void)dem::fill_region(batch, fill, *src.sizes, next_id, solver.walls(), dom);
  }
  if (solver.has_heat()) {
    std::vector<double> specific(ds.settings.materials.size(), 0.0);
    for (std::size_t m = 0; m < specific.size(); ++m)
      specific[m] = ds.settings.materials[m].heat_capacity;
    batch.enable_heat(std::vector<double>(batch.n_local, src.temperature), specific);
  }
  dosed_particles_ = long(batch.n_local);
  dosed_bodies_    = long(bodies.size());
  solver.insert(batch, bodies);
  log_info("layer {} of {}: {} {} dosed at t = {:.4g} s over z = {:.3g} m", layer + 1,
           build_.layers, src.clumps() ? dosed_bodies_ : dosed_particles_,
           src.clumps() ? "bodies" : "particles", solver.time(), top);
}

void LayerBuild::record(dem::Solver& solver, int layer) {
  const auto& ds  = scene_.dem;
  const auto& dom = ds.settings.domain;
  // The band of this layer: one thickness under the spreader's gap of the layer.
  const double z1 = build_.gap + build_.layer_thickness * layer;
  const double z0 = std::max(dom.lower.z, z1 - build_.layer_thickness);
  double       x0 = build_.dose.fill.upper.x, x1 = x0 + build_.travel;
  if (scene_.analysis.packing)
    x0 = scene_.analysis.packing->x0, x1 = scene_.analysis.packing->x1;
  const Vec3 lower{x0, dom.lower.y, z0}, upper{x1, dom.upper.y, z1};
  const auto totals   = solver.totals();
  const auto gathered = solver.gather(0);
  const auto energies = solver.energies();
  if (!writer_)
    return void(++rows_);
  const auto grains =
      dem::grains_of(gathered.particles, gathered.bodies, ds.shapes, dem::periods(dom));
  const double phi    = dem::box_packing_density(grains, lower, upper);
  double       t_mean = 0;
  if (totals.particles > 0 && solver.has_heat())
    t_mean = totals.stored / std::max(totals.heat_capacity, 1e-300) +
             solver.heat_ledger().reference_temperature;
  if (!csv_) {
    const std::vector<std::string> columns{
        "layer",     "time",           "dosed_particles", "dosed_bodies",
        "particles", "removed",        "band_bottom",     "band_top",
        "packing",   "kinetic_energy", "mean_temperature"};
    if (rows_ == 0)
      csv_.emplace((out_dir_ / "layers.csv").string(), columns);
    else // a continued run: its rows before the checkpoint are kept
      csv_.emplace((out_dir_ / "layers.csv").string(), columns, rows_);
  }
  csv_->row({double(layer + 1), solver.time(), double(layer == 0 ? 0 : dosed_particles_),
             double(layer == 0 ? 0 : dosed_bodies_), double(totals.particles),
             double(totals.removed), z0, z1, phi, energies.kinetic(), t_mean});
  ++rows_;
  log_info("layer {} of {} ends at t = {:.4g} s: packing {:.3f} in z = [{:.3g}, {:.3g}] m",
           layer + 1, build_.layers, solver.time(), phi, z0, z1);
}

} // namespace pulvis::app
