#include "app/scene/analysis_settings.hpp"

#include <fmt/format.h>

#include <set>

namespace pulvis::app {

namespace {
/// Two numbers [start, end] with end > start, inside the domain along axis d (unless periodic).
std::array<double, 2> interval(const SceneNode& n, const std::string& key,
                               const dem::Domain& domain, int d) {
  const auto v = n.numbers(key);
  if (v.size() != 2 || !(v[1] > v[0]))
    n.fail(key, "two numbers [start, end] with end > start [m]");
  const double lo = domain.lower[d], hi = domain.upper[d], tol = 1e-9 * (hi - lo);
  if (v[0] < lo - tol || v[1] > hi + tol)
    n.fail(key, fmt::format("inside the domain, [{:g}, {:g}] m along {}", lo, hi, "xyz"[d]));
  return {v[0], v[1]};
}

/// A layer's bottom and height [m] whose band [bottom, bottom + height] lies inside the domain.
void inside_along_z(const SceneNode& n, double bottom, double height, const dem::Domain& domain) {
  const double lo = domain.lower.z, hi = domain.upper.z, tol = 1e-9 * (hi - lo);
  if (bottom < lo - tol)
    n.fail("bottom", fmt::format("inside the domain, [{:g}, {:g}] m along z", lo, hi));
  if (bottom + height > hi + tol)
    n.fail("height", fmt::format("a band that ends inside the domain: bottom {:g} m + height {:g} "
                                 "m is above its top {:g} m",
                                 bottom, height, hi));
}
} // namespace

AnalysisSettings read_analysis(const SceneNode& a, const dem::Domain& domain) {
  AnalysisSettings out;
  if (const auto pk = a.optional_child("packing")) {
    PackingSettings ps;
    const auto      x = interval(*pk, "x", domain, 0);
    ps.x0             = x[0];
    ps.x1             = x[1];
    ps.bins           = int(pk->integer("bins", 20, 1, 100000));
    ps.z0             = pk->number("bottom", 0.0);
    ps.height         = pk->number("height", Range::positive());
    inside_along_z(*pk, ps.z0, ps.height, domain);
    pk->finish();
    out.packing = ps;
  }
  if (a.has("boxes")) {
    std::set<std::string> names;
    for (const auto& b : a.list("boxes")) {
      BoxSettings bs;
      bs.name  = b.text("name");
      bs.lower = b.vector("lower");
      bs.upper = b.vector("upper");
      if (!names.insert(bs.name).second)
        b.fail("name", "a name no other box has");
      for (int d = 0; d < 3; ++d) {
        if (!(bs.upper[d] > bs.lower[d]))
          b.fail("upper", "above `lower` along every axis");
        const double tol = 1e-9 * (domain.upper[d] - domain.lower[d]);
        if (bs.lower[d] < domain.lower[d] - tol || bs.upper[d] > domain.upper[d] + tol)
          b.fail(bs.lower[d] < domain.lower[d] - tol ? "lower" : "upper",
                 fmt::format("inside the domain, [{:g}, {:g}] m along {}", domain.lower[d],
                             domain.upper[d], "xyz"[d]));
      }
      b.finish();
      out.boxes.push_back(bs);
    }
  }
  if (const auto s = a.optional_child("surface")) {
    SurfaceSettings ss;
    const auto      x = interval(*s, "x", domain, 0);
    ss.x0             = x[0];
    ss.x1             = x[1];
    if (s->has("y")) {
      const auto y = interval(*s, "y", domain, 1);
      ss.y0        = y[0];
      ss.y1        = y[1];
    } else {
      ss.y0 = domain.lower.y;
      ss.y1 = domain.upper.y;
    }
    ss.bottom = s->number("bottom", 0.0);
    inside_along_z(*s, ss.bottom, 0.0, domain);
    ss.nodes_per_diameter = int(s->integer("nodes_per_diameter", 10, 4, 200));
    ss.bins               = int(s->integer("bins", 50, 1, 100000));
    s->finish();
    out.surface = ss;
  }
  if (const auto s = a.optional_child("structure")) {
    StructureSettings ss;
    const auto        x = interval(*s, "x", domain, 0);
    ss.x0               = x[0];
    ss.x1               = x[1];
    ss.bottom           = s->number("bottom", 0.0);
    ss.height           = s->number("height", Range::positive());
    inside_along_z(*s, ss.bottom, ss.height, domain);
    s->finish();
    out.structure = ss;
  }
  out.pictures = a.boolean("pictures", true);
  a.finish();
  return out;
}

} // namespace pulvis::app
