#include "coupling/plate_exchange.hpp"

#include "coupling/macro_step.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::coupling {

PlateExchange::PlateExchange(dem::Solver& solver, std::size_t wall, fem::Substrate& substrate,
                             const fem::SubstrateSettings& settings, CouplingOptions options)
    : solver_(solver), wall_(wall), substrate_(substrate), options_(options),
      acceleration_(options), lower_(settings.mesh.lower), upper_(settings.mesh.upper) {
  const double h = 0.5 * substrate.info().top_mesh_size;
  nx_            = std::max(2, int(std::ceil((upper_.x - lower_.x) / h)) + 1);
  ny_            = std::max(2, int(std::ceil((upper_.y - lower_.y) / h)) + 1);
  couple(wall_);
  locate_lattice();
  start_ = sample();
  end_   = start_;
}

void PlateExchange::couple(std::size_t wall) {
  auto& w                   = solver_.walls_mutable()[wall];
  w.thermal.mode            = dem::WallThermal::Mode::callback;
  w.thermal.at_point        = [this](const Vec3& p, double t) { return plate_temperature(p, t); };
  w.thermal.conductivity_at = [this](const Vec3& p) {
    const LatticeCell c = cell_of(p);
    return conductivity_[std::size_t(c.j) * std::size_t(nx_ - 1) + std::size_t(c.i)];
  };
  w.resize(solver_.particles().n_local); // allocates the per-particle deposits
  walls_.push_back(std::uint32_t(wall));
}

double PlateExchange::top_at(double x, double y) const {
  if (part_ && x >= part_->x0 && x <= part_->x1 && y >= part_->y0 && y <= part_->y1)
    return part_->top;
  return upper_.z;
}

void PlateExchange::locate_lattice() {
  std::vector<Vec3> centres;
  for (int j = 0; j + 1 < ny_; ++j)
    for (int i = 0; i + 1 < nx_; ++i) {
      const double x = lower_.x + (upper_.x - lower_.x) * (i + 0.5) / (nx_ - 1);
      const double y = lower_.y + (upper_.y - lower_.y) * (j + 0.5) / (ny_ - 1);
      centres.push_back({x, y, top_at(x, y)});
    }
  conductivity_ = substrate_.conductivity_at(centres);
  // The lattice lies on mesh vertices, edges and faces: located once (slow there), read often.
  std::vector<Vec3> points;
  points.reserve(std::size_t(nx_) * std::size_t(ny_));
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const double x = lower_.x + (upper_.x - lower_.x) * i / (nx_ - 1);
      const double y = lower_.y + (upper_.y - lower_.y) * j / (ny_ - 1);
      points.push_back({x, y, top_at(x, y)});
    }
  probe_ = substrate_.add_probe_set(points);
}

void PlateExchange::add_part(std::size_t wall, double x0, double x1, double y0, double y1) {
  PULVIS_CHECK(!part_, "coupling: a second part");
  part_ = Part{wall, x0, x1, y0, y1, upper_.z};
  couple(wall);
}

void PlateExchange::set_part_top(double z) {
  PULVIS_CHECK(part_.has_value(), "coupling: a part's top without a part");
  part_->top = z;
  locate_lattice();
}

std::vector<double> PlateExchange::sample() const {
  return substrate_.probe_temperatures(probe_);
}

PlateExchange::LatticeCell PlateExchange::cell_of(const Vec3& p) const {
  // Periodic powder strips may sit slightly outside the plate between list rebuilds: clamp.
  const double u = std::clamp((p.x - lower_.x) / (upper_.x - lower_.x), 0.0, 1.0) * (nx_ - 1);
  const double v = std::clamp((p.y - lower_.y) / (upper_.y - lower_.y), 0.0, 1.0) * (ny_ - 1);
  const int    i = std::min(int(u), nx_ - 2), j = std::min(int(v), ny_ - 2);
  return {i, j, u - i, v - j};
}

double PlateExchange::interpolate(const std::vector<double>& lattice, const Vec3& p) const {
  const auto [i, j, fu, fv] = cell_of(p);
  auto t                    = [&](int a, int b) {
    return lattice[std::size_t(b) * std::size_t(nx_) + std::size_t(a)];
  };
  return (1 - fu) * (1 - fv) * t(i, j) + fu * (1 - fv) * t(i + 1, j) + (1 - fu) * fv * t(i, j + 1) +
         fu * fv * t(i + 1, j + 1);
}

double PlateExchange::plate_temperature(const Vec3& p, double t) const {
  const double a = interpolate(start_, p);
  if (!interpolate_in_time_)
    return a;
  // Implicit: linear in time between the window's start and its (iterated) end.
  const double s = std::clamp((t - t_start_) / t_length_, 0.0, 1.0);
  return a + s * (interpolate(end_, p) - a);
}

void PlateExchange::begin_window(double length) {
  PULVIS_CHECK(length > 0, "coupling window of {} s", length);
  t_start_  = solver_.time();
  t_length_ = length;
  if (options_.scheme == CouplingScheme::implicit) {
    // First iterate: the converged end of the last window, held (constant extrapolation), so the
    // mechanical pass sees what the explicit scheme would.
    end_                 = start_;
    interpolate_in_time_ = true;
    deposited_start_     = deposited_;
    substrate_.save_state();
    record_.set_limit(options_.record_limit_bytes);
    solver_.record_thermal(&record_);
  }
}

void PlateExchange::deposit_window() {
  std::vector<Vec3>   points;
  std::vector<double> joules;
  auto                take = [&](dem::HeatDeposit& d) {
    if (d.weight <= 0)
      return;
    Vec3 p = d.point / d.weight;
    p.x    = std::clamp(p.x, lower_.x, upper_.x);
    p.y    = std::clamp(p.y, lower_.y, upper_.y);
    p.z    = top_at(p.x, p.y);
    points.push_back(p);
    joules.push_back(-d.energy); // what the powder gained, the substrate lost
    d = {};
  };
  for (const std::uint32_t k : walls_) {
    auto& heat = solver_.walls_mutable()[k].heat;
    for (auto& d : heat.deposits)
      take(d);
    for (auto& d : heat.orphans)
      take(d);
    heat.orphans.clear();
  }
  if (solver_.decomposed()) { // every rank's deposits, in rank order: each deposits its FE part
    std::vector<double> mine;
    for (std::size_t k = 0; k < points.size(); ++k)
      mine.insert(mine.end(), {points[k].x, points[k].y, points[k].z, joules[k]});
    const auto all = solver_.halo()->all_gather(mine);
    points.clear();
    joules.clear();
    for (std::size_t k = 0; k + 3 < all.size(); k += 4) {
      points.push_back({all[k], all[k + 1], all[k + 2]});
      joules.push_back(all[k + 3]);
    }
  }
  for (double q : joules)
    deposited_ += q;
  substrate_.deposit(points, joules);
}

WindowReport PlateExchange::end_window() {
  const double actual = solver_.time() - t_start_;
  PULVIS_CHECK(actual > 0, "coupling: end_window() without DEM steps since begin_window()");
  const double length = MacroStep::window_length(t_length_, actual);
  ++windows_;
  if (options_.scheme == CouplingScheme::explicit_staggered) {
    deposit_window();
    substrate_.advance(length);
    start_ = sample();
    for (double t : start_)
      if (!(t > 0) || !std::isfinite(t))
        throw RunError(fmt::format(
            "explicit coupling unstable at t = {:.6e} s: the substrate's top temperature reached "
            "{:g} K. The scene's amplification factor (`pulvis check`) is near or above 1 for the "
            "present contacts: lower coupling.macro_step or use coupling.scheme: implicit",
            solver_.time(), t));
    ++solves_;
    max_used_ = std::max(max_used_, 1);
    return {};
  }

  solver_.record_thermal(nullptr); // the record enforced its size limit while it grew
  // Fixed point x = H(x) on the lattice of the window's end: H runs the particles' heat balance
  // with the plate temperature interpolated between start_ and x, deposits it and solves the
  // substrate, and samples the result.
  std::vector<double> x = end_, r;
  WindowReport        rep;
  acceleration_.initialize();
  for (int k = 1;; ++k) {
    deposit_window();
    substrate_.advance(length);
    ++solves_;
    const std::vector<double> hx = sample();
    r.resize(x.size());
    double res = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      r[i] = hx[i] - x[i];
      res  = std::max(res, std::abs(r[i]));
    }
    PULVIS_CHECK(std::isfinite(res),
                 "implicit coupling diverged at t = {:.6e} s (iteration {}): lower "
                 "coupling.relaxation_factor or coupling.macro_step",
                 solver_.time(), k);
    rep.iterations = k;
    rep.residual   = res;
    if (res <= options_.tolerance || k >= options_.max_iterations) {
      rep.converged = res <= options_.tolerance;
      start_        = hx;
      break;
    }
    acceleration_.perform(x, r);
    // Back to the window's start on both sides; replay the particles' heat with the new end.
    substrate_.restore_state();
    deposited_ = deposited_start_;
    end_       = x;
    solver_.replay_thermal(record_, walls_,
                           [this](const Vec3& p, double t) { return plate_temperature(p, t); });
  }
  acceleration_.finish();
  max_used_ = std::max(max_used_, rep.iterations);
  if (!rep.converged) {
    if (unconverged_ == 0)
      log_warn("implicit coupling did not converge within {} iterations at t = {:.4e} s "
               "(lattice change {:.3g} K, tolerance {:.3g} K); the window is kept (energy is still "
               "conserved). Raise coupling.max_iterations or lower coupling.macro_step{}",
               options_.max_iterations, solver_.time(), rep.residual, options_.tolerance,
               options_.relaxation == Relaxation::aitken ? "" : ", or use relaxation: aitken");
    ++unconverged_;
  }
  return rep;
}

} // namespace pulvis::coupling
