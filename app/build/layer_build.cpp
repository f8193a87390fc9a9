#include "app/build/layer_build.hpp"

#include "dem/analysis/box_packing.hpp"
#include "dem/analysis/grains.hpp"
#include "dem/analysis/surface.hpp"
#include "dem/io/clump_insertion.hpp"
#include "dem/io/insertion.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

namespace pulvis::app {

namespace {

/// The largest of a value over all ranks.
double largest(const dem::Solver& s, double mine) {
  if (s.decomposed()) // the element-wise form: max(double) would take a step's carried values
    s.halo()->max(std::span<double>(&mine, 1));
  return mine;
}

double summed(const dem::Solver& s, double mine) {
  return s.decomposed() ? s.halo()->sum(mine) : mine;
}

/// Whether a sphere (centre c, radius r) reaches into the box.
bool reaches_into(const dem::BoxGeometry& box, const Vec3& c, double r) {
  const Vec3 q{std::clamp(c.x, box.lower.x, box.upper.x), std::clamp(c.y, box.lower.y, box.upper.y),
               std::clamp(c.z, box.lower.z, box.upper.z)};
  return norm2(c - q) < r * r;
}

} // namespace

LayerBuild::LayerBuild(const Scene& scene, const std::filesystem::path& out_dir, bool writer)
    : scene_(scene), build_(*scene.build), out_dir_(out_dir), writer_(writer) {
  if (build_.part)
    top_ = build_.part->plate_z;
}

std::vector<std::int64_t> LayerBuild::state() const {
  return {next_, std::int64_t(rows_), dosed_particles_, dosed_bodies_};
}

std::vector<double> LayerBuild::part_state() const {
  return {top_, fused_volume_, fused_enthalpy_, activated_, column_solid_};
}

void LayerBuild::resume(const std::vector<std::int64_t>& state, const std::vector<double>& part,
                        dem::Solver& solver, SubstrateLink& substrate) {
  PULVIS_CHECK(state.size() == 4, "a build's checkpoint state of {} entries", state.size());
  PULVIS_CHECK(part.size() == 5, "a build's part state of {} entries", part.size());
  next_            = int(state[0]);
  rows_            = std::size_t(state[1]);
  dosed_particles_ = long(state[2]);
  dosed_bodies_    = long(state[3]);
  top_             = part[0];
  fused_volume_    = part[1];
  fused_enthalpy_  = part[2];
  activated_       = part[3];
  column_solid_    = part[4];
  if (build_.part && top_ > build_.part->plate_z) {
    const auto& p = *build_.part;
    solver.walls_mutable()[p.wall].reshape(part_box(p, scene_.dem.settings.domain, top_));
    substrate.set_part_top(top_);
  }
}

bool LayerBuild::due(dem::Solver& solver, SubstrateLink& substrate) {
  if (next_ >= build_.layers || !solver.motion_started())
    return false;
  const double at = build_.dose_time[std::size_t(next_)];
  if (solver.motion_time() < at - 0.5 * solver.dt())
    return false;
  end_layer(solver, substrate, next_ - 1); // the layer before ends where the next dose begins
  freeze(solver, next_ - 1);
  dose(solver, next_);
  ++next_;
  return true;
}

void LayerBuild::finish(dem::Solver& solver, SubstrateLink& substrate) {
  if (rows_ < std::size_t(next_))
    end_layer(solver, substrate, next_ - 1);
}

void LayerBuild::freeze(dem::Solver& solver, int ended) {
  if (build_.freeze_depth == 0)
    return;
  const double z = build_.layer_top(ended) - build_.layer_thickness * build_.freeze_depth;
  if (!(z > solver.frozen_below()))
    return;
  solver.freeze_below(z);
  log_info("powder below z = {:.4g} mm frozen ({} layers under the top): {} particles at rest",
           z * 1e3, build_.freeze_depth, solver.n_frozen());
}

void LayerBuild::dose(dem::Solver& solver, int layer) {
  const auto&     src  = build_.dose;
  const auto&     ds   = scene_.dem;
  const auto&     dom  = ds.settings.domain;
  dem::RegionFill fill = src.fill;
  // On the powder under the region's footprint (it falls from there), and at least as high above
  // the entry's region as the spreader has risen (a dose on a chamber's wall rises with its top).
  const auto& p   = solver.particles();
  double      top = fill.lower.z + build_.layer_thickness * layer;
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

LayerBuild::Fusion LayerBuild::fuse(dem::Solver& solver, SubstrateLink& substrate) {
  const auto& part = *build_.part;
  const auto& dom  = scene_.dem.settings.domain;
  const auto& p    = solver.particles();
  const auto& bs   = solver.bodies();
  Fusion      f;
  f.top_before = f.top = top_;
  // The grains of this rank: free spheres and bodies, each with its centre, volume and spheres.
  std::vector<std::vector<std::size_t>> members(bs.size());
  std::vector<std::size_t>              free;
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (p.has_clumps() && p.body[i] != dem::ParticleStore::kFree)
      members[p.body[i]].push_back(i);
    else
      free.push_back(i);
  const auto over = [&](const Vec3& c) {
    const Vec3 w = dom.wrap(c);
    return part.covers(w.x, w.y) && w.z > top_;
  };
  std::vector<char> fused_free(free.size(), 0), fused_body(bs.size(), 0);
  double            volume = 0; // this rank's
  for (int pass = 0; pass < 16; ++pass) {
    const double     top = top_ + summed(solver, volume) / part.area();
    dem::BoxGeometry box = part_box(part, dom, top);
    box.lower.z          = top_;
    double added         = 0;
    for (std::size_t k = 0; k < free.size(); ++k) {
      const std::size_t i = free[k];
      if (!fused_free[k] &&
          (over(p.x[i]) || (top > top_ && reaches_into(box, dom.wrap(p.x[i]), p.radius[i])))) {
        fused_free[k] = 1;
        added += 4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i];
      }
    }
    for (std::size_t b = 0; b < bs.size(); ++b) {
      if (fused_body[b] || members[b].empty())
        continue;
      bool in = over(bs.x[b]);
      for (std::size_t k = 0; !in && top > top_ && k < members[b].size(); ++k)
        in = reaches_into(box, dom.wrap(p.x[members[b][k]]), p.radius[members[b][k]]);
      if (in) {
        fused_body[b]  = 1;
        const double s = bs.scale[b];
        added += scene_.dem.shapes[bs.shape[b]].properties.volume * s * s * s;
      }
    }
    volume += added;
    f.top = top;
    if (summed(solver, added) == 0)
      break;
  }
  f.volume = summed(solver, volume);
  if (f.volume / part.area() < 0.05 * build_.layer_thickness) { // hardly anything: stays powder
    f.top = top_;
    return f;
  }
  f.top = top_ + f.volume / part.area();
  std::vector<char> flags(p.n_local, 0);
  double            enthalpy = 0;
  for (std::size_t k = 0; k < free.size(); ++k)
    if (fused_free[k]) {
      flags[free[k]] = 1;
      ++f.particles;
    }
  for (std::size_t b = 0; b < bs.size(); ++b)
    if (fused_body[b]) {
      ++f.bodies;
      for (auto i : members[b])
        flags[i] = 1, ++f.particles;
    }
  if (solver.has_heat()) // absolute (from 0 K), as the substrate's stored energy is
    for (std::size_t i = 0; i < p.n_local; ++i)
      if (flags[i])
        enthalpy += p.heat_capacity[i] * p.temperature[i];
  f.enthalpy  = summed(solver, enthalpy);
  f.particles = long(summed(solver, double(f.particles)));
  f.bodies    = long(summed(solver, double(f.bodies)));
  (void)solver.take_out(std::move(flags));
  solver.walls_mutable()[part.wall].reshape(part_box(part, dom, f.top));
  f.activated = substrate.grow_part(f.top, part.fusion_temperature);
  top_        = f.top;
  fused_volume_ += f.volume;
  fused_enthalpy_ += f.enthalpy;
  activated_ += f.activated;
  log_info("layer fused: {} {} ({:.4g} mm^3) over the part, its top from {:.4g} to {:.4g} mm",
           p.has_clumps() ? f.bodies : f.particles, p.has_clumps() ? "bodies" : "particles",
           f.volume * 1e9, f.top_before * 1e3, f.top * 1e3);
  return f;
}

LayerBuild::Measures LayerBuild::measure(const dem::Grains& grains, const Vec3& lower,
                                         const Vec3& upper) {
  const auto&  dom = scene_.dem.settings.domain;
  const double x0 = lower.x, x1 = upper.x, z0 = lower.z, z1 = upper.z;
  Measures     m;
  m.phi            = dem::box_packing_density(grains, lower, upper);
  const double h   = std::max(grains.smallest_diameter(), 1e-9) / 4;
  const double z_b = build_.part ? build_.part->plate_z : 0.0;
  const auto r = dem::roughness(dem::height_map(grains, x0, x1, dom.lower.y, dom.upper.y, h, z_b));
  m.sa = r.s_a, m.sq = r.s_q, m.covered = r.covered;
  if (build_.part) {
    const auto& part = *build_.part;
    m.depth_over     = z1 - top_;
    if (m.depth_over > 0)
      m.phi_over =
          dem::box_packing_density(grains, {part.x0, part.y0, top_}, {part.x1, part.y1, z1});
    // The band beside the part: the band less its part over the footprint.
    const Vec3   fl{std::max(x0, part.x0), std::max(dom.lower.y, part.y0), z0};
    const Vec3   fu{std::min(x1, part.x1), std::min(dom.upper.y, part.y1), z1};
    const double v_band = (x1 - x0) * (dom.upper.y - dom.lower.y) * (z1 - z0);
    const double v_foot =
        fu.x > fl.x && fu.y > fl.y ? (fu.x - fl.x) * (fu.y - fl.y) * (z1 - z0) : 0;
    const double solid_foot = v_foot > 0 ? dem::box_packing_density(grains, fl, fu) * v_foot : 0;
    m.phi_beside = v_band > v_foot ? (m.phi * v_band - solid_foot) / (v_band - v_foot) : 0;
  }
  // What the layer added beside the part, as a machine's powder per area: the solid in the
  // window's whole column (less the footprint's) over the column's area times t. Unlike the
  // band it does not see the surface's roughness: at a steady state it is the bed's packing.
  const Vec3   cl{x0, dom.lower.y, dom.lower.z}, cu{x1, dom.upper.y, dom.upper.z};
  const double v_col = (x1 - x0) * (dom.upper.y - dom.lower.y) * (cu.z - cl.z);
  double       solid = dem::box_packing_density(grains, cl, cu) * v_col;
  double       area  = (x1 - x0) * (dom.upper.y - dom.lower.y);
  if (build_.part) {
    const auto&  part = *build_.part;
    const double fx0 = std::max(x0, part.x0), fx1 = std::min(x1, part.x1);
    const double fy0 = std::max(dom.lower.y, part.y0), fy1 = std::min(dom.upper.y, part.y1);
    if (fx1 > fx0 && fy1 > fy0) {
      const double v_f = (fx1 - fx0) * (fy1 - fy0) * (cu.z - cl.z);
      solid -= dem::box_packing_density(grains, {fx0, fy0, cl.z}, {fx1, fy1, cu.z}) * v_f;
      area -= (fx1 - fx0) * (fy1 - fy0);
    }
  }
  m.deposited   = area > 0 ? (solid - column_solid_) / (area * build_.layer_thickness) : 0;
  column_solid_ = solid;
  return m;
}

void LayerBuild::write_row(const std::vector<double>& row) {
  if (!csv_) {
    std::vector<std::string> columns{
        "layer",           "time",        "dosed_particles", "dosed_bodies",   "particles",
        "removed",         "band_bottom", "band_top",        "packing",        "deposited_packing",
        "surface_sa",      "surface_sq",  "covered",         "kinetic_energy", "mean_temperature",
        "frozen_particles"};
    if (build_.part)
      columns.insert(columns.end(), {"layer_over_part", "packing_over_part", "packing_beside",
                                     "fused_particles", "fused_bodies", "fused_volume", "part_top",
                                     "fused_enthalpy", "activated_energy", "part_top_temperature"});
    if (rows_ == 0)
      csv_.emplace((out_dir_ / "layers.csv").string(), columns);
    else // a continued run: its rows before the checkpoint are kept
      csv_.emplace((out_dir_ / "layers.csv").string(), columns, rows_);
  }
  csv_->row(row);
}

void LayerBuild::end_layer(dem::Solver& solver, SubstrateLink& substrate, int layer) {
  const auto& ds  = scene_.dem;
  const auto& dom = ds.settings.domain;
  // The band of this layer: one thickness under the spreader's gap of the layer.
  const double z1 = build_.layer_top(layer);
  const double z0 = std::max(dom.lower.z, z1 - build_.layer_thickness);
  double       x0 = build_.dose.fill.upper.x, x1 = x0 + build_.travel;
  if (scene_.analysis.packing)
    x0 = scene_.analysis.packing->x0, x1 = scene_.analysis.packing->x1;
  const auto totals   = solver.totals();
  const auto gathered = solver.gather(0);
  const auto energies = solver.energies();
  const auto frozen   = solver.n_frozen();
  // Measured before the fusion (every rank's grains, on the writer).
  Measures m;
  if (writer_)
    m = measure(dem::grains_of(gathered.particles, gathered.bodies, ds.shapes, dem::periods(dom)),
                {x0, dom.lower.y, z0}, {x1, dom.upper.y, z1});
  double t_mean = 0;
  if (totals.particles > 0 && solver.has_heat())
    t_mean = totals.stored / std::max(totals.heat_capacity, 1e-300) +
             solver.heat_ledger().reference_temperature;
  Fusion f;
  f.top_before = f.top = top_;
  // The part's top as the layer lay on it (before this layer's solid forms over it).
  const double t_part =
      build_.part ? substrate.part_top_temperature() : std::numeric_limits<double>::quiet_NaN();
  if (build_.part)
    f = fuse(solver, substrate);
  if (!writer_)
    return void(++rows_);
  std::vector<double> row{double(layer + 1),
                          solver.time(),
                          double(layer == 0 ? 0 : dosed_particles_),
                          double(layer == 0 ? 0 : dosed_bodies_),
                          double(totals.particles),
                          double(totals.removed),
                          z0,
                          z1,
                          m.phi,
                          m.deposited,
                          m.sa,
                          m.sq,
                          m.covered,
                          energies.kinetic(),
                          t_mean,
                          double(frozen)};
  if (build_.part)
    row.insert(row.end(), {m.depth_over, m.phi_over, m.phi_beside, double(f.particles),
                           double(f.bodies), f.volume, f.top, f.enthalpy, f.activated, t_part});
  write_row(row);
  ++rows_;
  const auto   now  = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(now - layer_started_).count();
  layer_started_    = now;
  log_info("layer {} of {} ends at t = {:.4g} s: packing {:.3f} in z = [{:.3g}, {:.3g}] m{}; "
           "{:.1f} s of wall time, {} of {} particles frozen",
           layer + 1, build_.layers, solver.time(), m.phi, z0, z1,
           build_.part
               ? fmt::format("; over the part {:.3g} m deep at {:.3f}", m.depth_over, m.phi_over)
               : "",
           wall, frozen, totals.particles);
}

} // namespace pulvis::app
