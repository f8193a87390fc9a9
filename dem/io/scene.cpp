#include "dem/io/scene.hpp"

#include "dem/io/clump_insertion.hpp"
#include "dem/io/clump_scene.hpp"

#include "dem/contact/contact_scene.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/heat/heat.hpp"

#include "base/error.hpp"
#include "base/log.hpp"
#include "base/resources.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>

namespace pulvis::dem {

namespace {

using MaterialIndex = std::map<std::string, std::uint16_t>;

Domain read_domain(const SceneNode& n) {
  Domain d;
  d.lower = n.vector("lower");
  d.upper = n.vector("upper");
  for (int k = 0; k < 3; ++k)
    if (!(d.upper[k] > d.lower[k]))
      n.fail("upper", fmt::format("must exceed lower in every direction (axis {}: {:g} <= {:g})",
                                  "xyz"[k], d.upper[k], d.lower[k]));
  if (n.has("periodic")) {
    const auto p = n.child("periodic").items();
    if (p.size() != 3)
      n.fail("periodic", "expected three booleans [x, y, z]");
    for (int k = 0; k < 3; ++k) {
      const std::string s = p[k].as_text();
      if (s != "true" && s != "false")
        p[k].fail("", "expected true or false");
      d.periodic[k] = s == "true";
    }
  }
  n.finish();
  return d;
}

Material read_material(const SceneNode& n, const std::string& name, const ContactModels& models,
                       bool heat) {
  Material m;
  m.name = name;
  // Upper bounds far above any solid (osmium 2.3e4 kg/m^3, diamond 1.2e12 Pa; density scaling
  // included) keep every derived quantity (mass, contact time, step) finite.
  m.density        = n.number("density", Range{0.0, 1e6, true, false});
  m.youngs_modulus = n.number("youngs_modulus", Range{0.0, 1e13, true, false});
  m.poisson_ratio  = n.number("poisson_ratio", 0.3, Range{-1.0, 0.5, true, true});
  m.friction       = n.number("friction", 0.5, Range::non_negative());
  read_model_keys(n, models, m);
  m.heat_capacity        = n.number("heat_capacity", 0.0, Range{0.0, 1e5, true, false});
  m.thermal_conductivity = n.number("thermal_conductivity", 0.0, Range{0.0, 1e4, true, false});
  m.emissivity           = n.number("emissivity", 0.0, Range::unit_closed());
  m.real_youngs_modulus  = n.number("real_youngs_modulus", 0.0, Range{0.0, 1e13, true, false});
  if (!heat)
    for (const char* key :
         {"heat_capacity", "thermal_conductivity", "emissivity", "real_youngs_modulus"})
      if (n.has(key))
        n.fail(key, "a thermal property needs a `heat` section in the scene");
  n.finish();
  return m;
}

/// A direction: any non-zero vector, normalised.
Vec3 direction(const SceneNode& n, const std::string& key) {
  const Vec3 v = n.vector(key);
  if (norm(v) == 0)
    n.fail(key, "must not be the zero vector");
  return normalized(v);
}

std::vector<MotionComponent> read_motion(const SceneNode& wall) {
  std::vector<MotionComponent> parts;
  if (!wall.has("motion"))
    return parts;
  for (const auto& m : wall.list("motion")) {
    const std::string type  = m.choice("type", {"linear", "rotation", "vibration", "lowering"});
    const double      start = m.number("start", 0.0, Range::non_negative());
    if (type == "lowering") { // it ends after its duration: a stop would say something else
      if (m.has("stop"))
        m.fail("stop", "a lowering motion ends after its `duration`; it takes no stop");
      parts.push_back(LoweringMotion{m.number("depth", Range::positive()), start,
                                     m.number("duration", Range::positive())});
      m.finish();
      continue;
    }
    const double stop = m.number("stop", kForever, Range::non_negative());
    if (m.has("stop") && !(stop > start))
      m.fail("stop", "must be later than start");
    if (type == "linear") {
      parts.push_back(LinearMotion{m.vector("velocity"), start, stop});
    } else if (type == "rotation") {
      parts.push_back(RotationMotion{direction(m, "axis"), m.vector("center"),
                                     m.number("angular_velocity"), start, stop});
    } else if (type == "vibration") {
      parts.push_back(VibrationMotion{direction(m, "direction"),
                                      m.number("amplitude", Range::positive()),
                                      m.number("frequency", Range::positive()), start, stop});
    } else {
      throw Error(fmt::format("{}: motion type '{}' has no reader (dem/io/scene.cpp, read_motion)",
                              m.where(), type));
    }
    m.finish();
  }
  return parts;
}

std::uint16_t material_of(const SceneNode& n, const MaterialIndex& mats) {
  const std::string name = n.text("material");
  auto              it   = mats.find(name);
  if (it == mats.end()) {
    std::set<std::string> known;
    for (const auto& [k, v] : mats)
      known.insert(k);
    const std::string guess = did_you_mean(name, known);
    std::string       list;
    for (const auto& k : known)
      list += (list.empty() ? "" : ", ") + k;
    n.fail("material",
           fmt::format("unknown material; defined: {}{}", list,
                       guess.empty() ? "" : fmt::format(" (did you mean '{}'?)", guess)));
  }
  return it->second;
}

PlaneGeometry plane_display(PlaneGeometry g, const Domain& d) {
  const Vec3 mid = (d.lower + d.upper) * 0.5, len = d.length();
  g.display_center = mid - g.normal * dot(mid - g.point, g.normal);
  int axis         = -1;
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(g.normal[k]) - 1) < 1e-12)
      axis = k;
  if (axis >= 0) {
    Vec3 u, v;
    u[(axis + 1) % 3] = 0.5 * len[(axis + 1) % 3];
    v[(axis + 2) % 3] = 0.5 * len[(axis + 2) % 3];
    g.display_u       = u;
    g.display_v       = v;
  } else {
    const Vec3   t = std::abs(g.normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const double h = 0.5 * norm(len);
    g.display_u    = normalized(cross(g.normal, t)) * h;
    g.display_v    = normalized(cross(g.normal, g.display_u)) * h;
  }
  return g;
}

Wall read_wall(const SceneNode& n, std::size_t index, const MaterialIndex& mats, const Domain& d,
               bool heat) {
  const std::string name = n.text("name", fmt::format("wall{}", index));
  const std::string type = n.choice("type", {"plane", "box", "cylinder", "mesh"});
  const auto        mat  = material_of(n, mats);
  WallGeometry      geom;
  if (type == "plane") {
    PlaneGeometry g;
    g.point  = n.vector("point");
    g.normal = direction(n, "normal");
    geom     = plane_display(g, d);
  } else if (type == "box") {
    BoxGeometry g{n.vector("lower"), n.vector("upper")};
    for (int k = 0; k < 3; ++k)
      if (!(g.upper[k] > g.lower[k]))
        n.fail("upper", fmt::format("must exceed lower along {} (box would be empty)", "xyz"[k]));
    geom = g;
  } else if (type == "cylinder") {
    CylinderGeometry g;
    g.base   = n.vector("base");
    g.axis   = direction(n, "axis");
    g.radius = n.number("radius", Range::positive());
    g.length = n.number("length", Range::positive());
    geom     = g;
  } else {
    const std::string file   = n.file_path("file");
    const double      scale  = n.number("scale", 1.0, Range::positive());
    const Vec3        offset = n.vector("offset", Vec3{});
    geom                     = MeshGeometry::from_stl(file, scale, offset);
  }
  WallMotion motion;
  try {
    motion = WallMotion(read_motion(n));
  } catch (const Error& e) {
    n.fail("motion", e.what());
  }
  WallThermal thermal;
  if (n.has("temperature")) {
    if (!heat)
      n.fail("temperature", "a wall temperature needs a `heat` section in the scene");
    const auto t = n.entry("temperature");
    if (t.is_map()) {
      thermal.mode = WallThermal::Mode::schedule;
      for (const auto& row : t.list("schedule")) {
        const auto v = row.items();
        if (v.size() != 2)
          row.fail("", "expected [time, temperature]");
        thermal.schedule.emplace_back(v[0].as_number(Range::non_negative()),
                                      v[1].as_number(Range::positive()));
        if (thermal.schedule.size() > 1 &&
            !(thermal.schedule.back().first > thermal.schedule[thermal.schedule.size() - 2].first))
          row.fail("", "schedule times must increase");
      }
      if (thermal.schedule.empty())
        t.fail("schedule", "needs at least one [time, temperature] row");
      t.finish();
    } else {
      thermal.mode        = WallThermal::Mode::fixed;
      thermal.temperature = n.number("temperature", Range::positive());
    }
  }
  n.finish();
  Wall w(name, std::move(geom), mat, std::move(motion));
  w.thermal = std::move(thermal);
  return w;
}

/// Axis-aligned bounds of a wall at rest (body frame = world frame at t = 0).
void wall_bounds(const Wall& w, Vec3& lo, Vec3& hi) {
  std::vector<Vec3>                         pts;
  std::vector<std::array<std::uint32_t, 3>> tris;
  wall_surface(w.geometry(), pts, tris);
  lo = hi = pts.at(0);
  for (const auto& p : pts)
    for (int k = 0; k < 3; ++k)
      lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
}

bool boxes_overlap(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  for (int k = 0; k < 3; ++k)
    if (a1[k] <= b0[k] || b1[k] <= a0[k])
      return false;
  return true;
}

SizeDistribution read_distribution(const SceneNode& n) {
  SizeDistribution  s;
  const std::string kind = n.choice("distribution", {"constant", "normal", "lognormal", "table"});
  using K                = SizeDistribution::Kind;
  if (kind == "constant") {
    s.kind     = K::constant;
    s.diameter = n.number("value", Range::positive());
  } else if (kind == "normal") {
    s.kind    = K::normal;
    s.mean    = n.number("mean", Range::positive());
    s.std_dev = n.number("std", Range::non_negative());
  } else if (kind == "lognormal") {
    s.kind   = K::lognormal;
    s.median = n.number("median", Range::positive());
    s.sigma  = n.number("sigma", Range::non_negative());
  } else {
    s.kind                 = K::table;
    s.table_by_volume      = n.choice("basis", {"volume", "number"}, "volume") == "volume";
    const std::string unit = n.choice("unit", {"m", "um"}, "m");
    read_size_table(n.file_path("file"), s, unit == "um");
  }
  s.min = n.number("min", 0.0, Range::non_negative());
  s.max = n.number("max", std::numeric_limits<double>::infinity(), Range::positive());
  n.finish();
  return s;
}

/// The diameter below which half the weight lies (0 for none).
double weighted_median(std::vector<std::pair<double, double>> sizes) {
  std::sort(sizes.begin(), sizes.end());
  double total = 0;
  for (const auto& s : sizes)
    total += s.second;
  double sum = 0;
  for (const auto& s : sizes)
    if ((sum += s.second) >= 0.5 * total)
      return s.first;
  return sizes.empty() ? 0.0 : sizes.back().first;
}

/// A particle surface as a contact meets it: its material, the mass a contact on it moves and
/// its radius of curvature. A sphere: its mass and radius. A sub-sphere of a clump: the body's
/// mass times contact_mass_fraction (the body, not the sub-sphere, is what the contact pushes)
/// and the sub-sphere's radius.
struct ContactPartner {
  std::size_t material = 0;
  double      mass     = 0; ///< [kg]
  double      radius   = 0; ///< [m]
};

/// The partners of the smallest bodies of shape `sh` (scaled by `scale`) of density `rho`.
void add_clump_partners(std::vector<ContactPartner>& out, const ClumpShape& sh, double scale,
                        double rho, std::size_t mat) {
  const double body = rho * sh.properties.volume * scale * scale * scale;
  for (std::size_t k = 0; k < sh.spheres.size(); ++k)
    out.push_back({mat, body * contact_mass_fraction(sh, k), scale * sh.spheres.radius[k]});
}

/// Chooses or checks the time step from the stiffest contact the scene can have: the smallest
/// particles, at the largest expected speed (time_step.hpp). Every pair of `partners` and every
/// partner against every wall is a candidate; the Rayleigh time of a partner is that of a sphere
/// of its radius and mass, pi r sqrt(rho_eff/G) / (0.1631 nu + 0.8766) with
/// rho_eff = m / (4/3 pi r^3) (for a sphere its own density).
void choose_time_step(DemScene& scene, const SceneNode& time,
                      const std::vector<ContactPartner>& partners, double d_min, double d_max,
                      double v_insert) {
  auto& st             = scene.settings;
  auto& ts             = scene.time_step;
  ts.smallest_diameter = d_min;
  ts.largest_diameter  = d_max;
  // Largest expected particle speed: free fall across the domain, insertion velocity, and the
  // walls, which can throw particles at their own speed.
  double v      = std::sqrt(2 * norm(st.gravity) * st.domain.length().z);
  v             = std::max(v, v_insert);
  double v_wall = 0;
  for (const auto& w : scene.walls) {
    Vec3 centre;
    for (const auto& part : w.motion().parts())
      if (const auto* r = std::get_if<RotationMotion>(&part))
        centre = r->center;
    v_wall = std::max(v_wall, w.motion().max_speed(wall_reach(w.geometry(), centre)));
  }
  v            = std::max({v, v_wall, 1e-3});
  ts.max_speed = time.number("max_speed", v, Range::positive());
  // Contacts close at relative speeds: two particles head-on at twice the particle speed, a
  // particle and a moving wall at the sum of their speeds.
  ts.pair_closing_speed = 2 * ts.max_speed;
  ts.wall_closing_speed = ts.max_speed + v_wall;

  double       t_r = INFINITY, t_c = INFINITY;
  const double f_e     = st.heat.max_softening_factor(); // the stiffest state reachable
  auto         contact = [&](const Material& ma, const Material& mb, double m_star, double r_star,
                     double speed) {
    return st.contact.get<NormalRole>().visit(
        [&]<class Normal>() { return Normal::contact_time(ma, mb, m_star, r_star, speed, f_e); });
  };
  for (std::size_t i = 0; i < partners.size(); ++i) {
    const ContactPartner& a  = partners[i];
    const Material&       ma = st.materials[a.material];
    st.contact.get<NormalRole>().visit([&]<class Normal>() {
      if constexpr (Normal::rayleigh_limited) {
        const double rho_eff = a.mass / (4.0 / 3.0 * std::numbers::pi * std::pow(a.radius, 3));
        t_r                  = std::min(t_r,
                                        rayleigh_time(a.radius, rho_eff, f_e * ma.youngs_modulus, ma.poisson_ratio));
      }
    });
    for (std::size_t j = i; j < partners.size(); ++j) {
      const ContactPartner& b = partners[j];
      t_c                     = std::min(t_c,
                                         contact(ma, st.materials[b.material], a.mass * b.mass / (a.mass + b.mass),
                                                 a.radius * b.radius / (a.radius + b.radius), ts.pair_closing_speed));
    }
    for (const auto& w : scene.walls)
      t_c = std::min(
          t_c, contact(ma, st.materials[w.material()], a.mass, a.radius, ts.wall_closing_speed));
  }
  ts.rayleigh           = std::isfinite(t_r) ? t_r : 0;
  ts.contact_time       = t_c;
  const double fraction = time.number("rayleigh_fraction", kDefaultRayleighFraction,
                                      Range{0.0, kMaxRayleighFraction, true, false});
  // Steps per worst-case contact of the automatic step: the accuracy against cost trade of a
  // scene's contacts (docs/accuracy.md measures it), bounded below by the stability refusal.
  const double per_contact = time.number("steps_per_contact", kMinStepsPerContact,
                                         Range::at_least(kMinStepsPerContactUser));
  const double auto_dt =
      std::min(std::isfinite(t_r) ? fraction * t_r : INFINITY, t_c / per_contact);
  ts.bound = std::min(std::isfinite(t_r) ? kMaxRayleighFraction * t_r : INFINITY,
                      t_c / kMinStepsPerContactUser);
  ts.automatic = !time.has("step") || time.text("step") == "auto";
  if (ts.automatic) {
    ts.chosen = auto_dt;
  } else {
    ts.chosen = time.number("step", Range::positive());
    if (ts.chosen > ts.bound)
      time.fail(
          "step",
          fmt::format(
              "above the stable bound {:.4g} s (= min({:g} x Rayleigh time {:.4g} s, Hertz contact "
              "time {:.4g} s at a closing speed of up to {:.3g} m/s / {:g}) for the smallest "
              "particle, d = {:.3g} m); use a step <= {:.4g} s or 'auto' ({:.4g} s)",
              ts.bound, kMaxRayleighFraction, t_r, t_c,
              std::max(ts.pair_closing_speed, ts.wall_closing_speed), kMinStepsPerContactUser,
              d_min, ts.bound, auto_dt));
  }
  st.dt           = ts.chosen;
  st.design_speed = std::max(ts.pair_closing_speed, ts.wall_closing_speed);
}

/// Thermal time constants of the smallest particle: one contact of an impact at max_speed
/// (a = sqrt(R* delta_max), delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)), six such contacts
/// for particle-particle conduction.
void estimate_thermal_times(DemScene& scene, const std::vector<bool>& particle_mat) {
  const auto&     st = scene.settings;
  const PairTable pairs(st.materials, st.contact, ConductionOptions{st.heat.radius_exponent});
  const double    r = 0.5 * scene.time_step.smallest_diameter, v = scene.time_step.max_speed;
  const double    area = 4 * std::numbers::pi * r * r;
  ThermalTimes    tt{INFINITY, INFINITY, INFINITY, INFINITY};
  auto            radius = [&](double e_star, double m_star, double r_star) {
    return hertz_impact_contact_radius(m_star, r_star, e_star, v);
  };
  for (std::size_t a = 0; a < st.materials.size(); ++a) {
    if (!particle_mat[a])
      continue;
    const Material& m    = st.materials[a];
    const double    mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double    cap  = mass * m.heat_capacity;
    const auto&     pp   = pairs(a, a);
    if (pp.conduction > 0)
      tt.contact =
          std::min(tt.contact, cap / (6 * pp.conduction * radius(pp.e_star, mass / 2, r / 2)));
    for (const auto& w : scene.walls) {
      const auto& pw = pairs(a, w.material());
      if (w.thermal.conducts() && pw.conduction > 0)
        tt.wall =
            std::min(tt.wall, cap / contact_conductance(pw.conduction, radius(pw.e_star, mass, r)));
    }
    if (st.heat.convection) {
      const double h = st.heat.ranz_marshall
                           ? ranz_marshall_h(2 * r, st.heat.gas_conductivity, st.heat.gas_density,
                                             st.heat.gas_viscosity, st.heat.gas_heat_capacity, 0.0)
                           : st.heat.h;
      if (h > 0)
        tt.convection = std::min(tt.convection, cap / (h * area));
    }
    if (st.heat.radiation && m.emissivity > 0) {
      const double t = st.heat.background_temperature;
      tt.radiation =
          std::min(tt.radiation, cap / (4 * m.emissivity * kStefanBoltzmann * area * t * t * t));
    }
  }
  scene.thermal_times = tt;
}

HeatSettings read_heat(const SceneNode& n) {
  HeatSettings h;
  h.enabled = true;
  if (auto gas = n.optional_child("gas")) {
    h.convection      = true;
    h.gas_temperature = gas->number("temperature", Range::positive());
    h.gas_velocity    = gas->vector("velocity", Vec3{});
    if (gas->has("h") == gas->has("ranz_marshall"))
      gas->fail("h", "give either h [W/(m^2 K)] or ranz_marshall (gas properties)");
    if (gas->has("h")) {
      h.h = gas->number("h", Range::non_negative());
    } else {
      const auto rm       = gas->child("ranz_marshall");
      h.ranz_marshall     = true;
      h.gas_conductivity  = rm.number("conductivity", Range::positive());
      h.gas_density       = rm.number("density", Range::positive());
      h.gas_viscosity     = rm.number("viscosity", Range::positive());
      h.gas_heat_capacity = rm.number("heat_capacity", Range::positive());
      rm.finish();
    }
    gas->finish();
  }
  if (auto rad = n.optional_child("radiation")) {
    h.radiation              = true;
    h.background_temperature = rad->number("background_temperature", Range::positive());
    rad->finish();
  }
  h.radius_exponent = n.number("contact_radius_exponent", 1.0 / 3.0, Range{0.0, 1.0});
  if (auto soft = n.optional_child("softening")) {
    h.softening        = true;
    h.alpha            = soft->number("alpha", Range::positive());
    h.melt_temperature = soft->number("melting_temperature", 451.0, Range::positive());
    h.melt_width       = soft->number("width", 20.0, Range::positive());
    h.minimum_fraction = soft->number("minimum_fraction", 0.01, Range::unit_open());
    soft->finish();
  }
  n.finish();
  return h;
}

} // namespace

namespace {
/// A guard of the contacts (contact.core, contact.damping_limit): on unless the key says `off`;
/// calls read(map) with the key's map, if it has one, before that map's finish().
template <class Read> bool read_guard(const SceneNode& contact, const std::string& key, Read read) {
  if (!contact.has(key))
    return true;
  if (contact.entry(key).is_scalar()) {
    (void)contact.choice(key, {"off"});
    return false;
  }
  const SceneNode n = contact.child(key);
  read(n);
  n.finish();
  return true;
}

/// contact.core (overlap_core.hpp): `off`, or a map of onset and steps_per_period.
OverlapCoreSettings read_core(const SceneNode& contact) {
  OverlapCoreSettings core;
  core.enabled = read_guard(contact, "core", [&](const SceneNode& n) {
    core.onset = n.number("onset", core.onset, Range::unit_open());
    core.steps_per_period =
        n.number("steps_per_period", core.steps_per_period, Range::at_least(10));
  });
  return core;
}

/// contact.damping_limit (damping_limit.hpp): `off`, or a map with `fraction` (kappa).
DampingLimitSettings read_damping_limit(const SceneNode& contact) {
  DampingLimitSettings limit;
  limit.enabled = read_guard(contact, "damping_limit", [&](const SceneNode& n) {
    limit.fraction = n.number("fraction", limit.fraction, Range{0.0, 1.0, true, false});
  });
  return limit;
}
} // namespace

DemSceneDescription parse_dem_scene(const SceneNode& root) {
  DemSceneDescription description;
  DemScene&           scene = description.scene;
  scene.title               = root.text("title", "");
  auto& st                  = scene.settings;

  // Contact laws first: materials are validated against them. A scene without a contact
  // section has the default core.
  st.core.enabled          = true;
  st.damping_limit.enabled = true;
  if (auto c = root.optional_child("contact")) {
    st.contact              = read_contact_models(*c);
    st.max_overlap_fraction = c->number("max_overlap_fraction", 0.5, Range::unit_open());
    st.core                 = read_core(*c);
    st.damping_limit        = read_damping_limit(*c);
    c->finish();
  }

  if (auto heat = root.optional_child("heat"))
    st.heat = read_heat(*heat);

  MaterialIndex mats;
  const auto    mat_node = root.child("materials");
  for (const auto& name : mat_node.keys()) {
    const auto node = mat_node.entry(name);
    if (!node.is_map())
      mat_node.fail(name, "a material is a map of properties");
    mats[name] = std::uint16_t(st.materials.size());
    st.materials.push_back(read_material(node, name, st.contact, st.heat.enabled));
  }
  if (st.materials.empty())
    root.fail("materials", "define at least one material");

  st.domain  = read_domain(root.child("domain"));
  st.gravity = root.vector("gravity", Vec3{0, 0, -9.81});

  // Walls.
  if (root.has("walls")) {
    const auto list = root.list("walls");
    for (std::size_t k = 0; k < list.size(); ++k) {
      scene.walls.push_back(read_wall(list[k], k, mats, st.domain, st.heat.enabled));
      for (std::size_t o = 0; o + 1 < scene.walls.size(); ++o)
        if (scene.walls[o].name() == scene.walls.back().name())
          list[k].fail("name", "another wall has this name");
    }
  }

  // Particles: region fills and files, described (build_dem_scene inserts them).
  double d_min = INFINITY, d_max = 0, v_insert = 0;
  double d_body_min = INFINITY; // the smallest moving unit: a sphere, or a clump's equivalent size
  std::vector<std::pair<double, double>> sizes; // (diameter, number weight), for the median
  std::vector<std::pair<Vec3, Vec3>>     regions;
  std::vector<ContactPartner>            partners; // the time step's contacts
  auto add_sphere_partner = [&](std::size_t mat, double diameter) {
    const double r = 0.5 * diameter;
    partners.push_back(
        {mat, st.materials[mat].density * 4.0 / 3.0 * std::numbers::pi * r * r * r, r});
  };
  std::vector<bool> particle_mat(st.materials.size(), false);
  auto              read_temperature = [&](const SceneNode& n) {
    if (!st.heat.enabled) {
      if (n.has("temperature"))
        n.fail("temperature", "a particle temperature needs a `heat` section in the scene");
      return 0.0;
    }
    return n.number("temperature", Range::positive());
  };
  scene.shapes = read_templates(root);
  // The lightest a contact on a body can find it (damping_limit.hpp), over every template.
  for (const auto& sh : scene.shapes)
    for (std::size_t k = 0; k < sh.spheres.size(); ++k)
      st.damping_limit.mass_fraction =
          std::min(st.damping_limit.mass_fraction, contact_mass_fraction(sh, k));
  const auto plist = root.list("particles");
  for (std::size_t k = 0; k < plist.size(); ++k) {
    const auto&  n    = plist[k];
    const auto   mat  = material_of(n, mats);
    const double rho  = st.materials[mat].density;
    particle_mat[mat] = true;
    InsertionReport rep;
    rep.name     = n.text("name", fmt::format("particles[{}]", k));
    rep.material = st.materials[mat].name;
    ParticleSource source;
    source.material = mat;
    if (n.has("templates"))
      read_template_choice(n, scene.shapes, source.shapes, source.fractions);
    // Per sub-sphere diameter relative to the body's volume-equivalent one, over the templates
    // used: the time step and the cells need the smallest and largest sub-spheres.
    double rel_small = 1, rel_large = 1, mean_spheres = 1;
    if (source.clumps()) {
      rel_small = INFINITY, rel_large = 0, mean_spheres = 0;
      for (std::size_t c = 0; c < source.shapes.size(); ++c) {
        const auto& sh = scene.shapes[source.shapes[c]];
        for (double r : sh.spheres.radius) {
          rel_small = std::min(rel_small, 2 * r / sh.equivalent_diameter());
          rel_large = std::max(rel_large, 2 * r / sh.equivalent_diameter());
        }
        mean_spheres += source.fractions[c] * double(sh.spheres.size());
      }
    }
    if (source.clumps() && n.has("file")) {
      source.body_file   = n.file_path("file");
      source.temperature = read_temperature(n);
      n.finish();
      ParticleStore    tmp;
      BodyStore        tmp_bodies;
      std::uint32_t    tmp_id = 0, tmp_body = 0;
      std::vector<int> lines;
      read_body_file(tmp, tmp_bodies, scene.shapes, source.body_file, rho, mat, tmp_id, tmp_body,
                     &lines);
      check_file_bodies(tmp, lines, source.body_file, scene.walls, st.domain,
                        st.max_overlap_fraction, rho);
      for (std::size_t i = 0; i < tmp.n_local; ++i) {
        d_min = std::min(d_min, 2 * tmp.radius[i]);
        d_max = std::max(d_max, 2 * tmp.radius[i]);
      }
      std::vector<double> smallest_scale(scene.shapes.size(), INFINITY);
      for (std::size_t b = 0; b < tmp_bodies.size(); ++b)
        smallest_scale[tmp_bodies.shape[b]] =
            std::min(smallest_scale[tmp_bodies.shape[b]], tmp_bodies.scale[b]);
      for (std::size_t c = 0; c < scene.shapes.size(); ++c)
        if (std::isfinite(smallest_scale[c]))
          add_clump_partners(partners, scene.shapes[c], smallest_scale[c], rho, mat);
      for (std::size_t b = 0; b < tmp_bodies.size(); ++b) {
        v_insert = std::max(v_insert, norm(tmp_bodies.v[b]));
        rep.volume += tmp_bodies.mass(b) / rho;
        sizes.emplace_back(std::cbrt(6 / std::numbers::pi * tmp_bodies.mass(b) / rho), 1.0);
        d_body_min = std::min(d_body_min, sizes.back().first);
      }
      rep.estimated_count  = double(tmp.n_local);
      rep.estimated_bodies = double(tmp_bodies.size());
      scene.insertions.push_back(rep);
      description.sources.push_back(std::move(source));
      continue;
    }
    if (n.has("file")) {
      const std::string file   = n.file_path("file");
      ParticleStore&    tmp    = source.file_particles.emplace();
      std::uint32_t     tmp_id = 0;
      std::vector<int>  lines;
      read_particle_file(tmp, file, mat, rho, tmp_id, false, &lines);
      // A file with a temperature column (a run's final_particles.csv) needs no entry temperature.
      source.temperature = st.heat.enabled && !n.has("temperature") && !tmp.temperature.empty()
                               ? 0.0
                               : read_temperature(n);
      n.finish();
      check_file_particles(tmp, lines, file, scene.walls, st.domain, st.max_overlap_fraction);
      if (tmp.n_local > 0)
        add_sphere_partner(
            mat, 2 * *std::min_element(tmp.radius.begin(), tmp.radius.begin() + tmp.n_local));
      for (std::size_t i = 0; i < tmp.n_local; ++i) {
        d_min      = std::min(d_min, 2 * tmp.radius[i]);
        d_body_min = std::min(d_body_min, 2 * tmp.radius[i]);
        d_max      = std::max(d_max, 2 * tmp.radius[i]);
        v_insert   = std::max(v_insert, norm(tmp.v[i]));
        rep.volume += 4.0 / 3.0 * std::numbers::pi * std::pow(tmp.radius[i], 3);
        sizes.emplace_back(2 * tmp.radius[i], 1.0);
      }
      rep.estimated_count = double(tmp.n_local);
      scene.insertions.push_back(rep);
      description.sources.push_back(std::move(source));
      continue;
    }
    RegionFill& fill  = source.fill;
    fill.name         = rep.name;
    fill.material     = mat;
    fill.density      = rho;
    const auto region = n.child("region");
    fill.lower        = region.vector("lower");
    fill.upper        = region.vector("upper");
    for (int d = 0; d < 3; ++d)
      if (!(fill.upper[d] > fill.lower[d]))
        region.fail("upper",
                    fmt::format("must exceed lower along {} (the region is empty)", "xyz"[d]));
    for (int d = 0; d < 3; ++d)
      if (!st.domain.periodic[d] &&
          (fill.lower[d] < st.domain.lower[d] || fill.upper[d] > st.domain.upper[d]))
        region.fail("lower",
                    fmt::format("the region must lie inside the domain along {}", "xyz"[d]));
    region.finish();
    for (const auto& [lo, hi] : regions)
      if (boxes_overlap(lo, hi, fill.lower, fill.upper))
        n.fail("region", "overlaps the region of an earlier particles entry");
    regions.emplace_back(fill.lower, fill.upper);
    for (const auto& w : scene.walls) {
      Vec3 lo, hi;
      wall_bounds(w, lo, hi);
      const bool is_plane = std::holds_alternative<PlaneGeometry>(w.geometry());
      if (is_plane) {
        const auto& g = std::get<PlaneGeometry>(w.geometry());
        for (int c = 0; c < 8; ++c) {
          const Vec3 corner{c & 1 ? fill.upper.x : fill.lower.x,
                            c & 2 ? fill.upper.y : fill.lower.y,
                            c & 4 ? fill.upper.z : fill.lower.z};
          if (dot(corner - g.point, g.normal) < 0)
            n.fail("region", fmt::format("reaches behind the plane wall '{}'", w.name()));
        }
      } else if (!std::holds_alternative<MeshGeometry>(w.geometry()) &&
                 boxes_overlap(lo, hi, fill.lower, fill.upper)) {
        n.fail("region", fmt::format("overlaps wall '{}'", w.name()));
      }
    }
    if (n.has("count") == n.has("bulk_volume"))
      n.fail("count", "give exactly one of count and bulk_volume");
    fill.count       = n.integer("count", -1, 1, 100000000);
    fill.bulk_volume = n.number("bulk_volume", -1.0, Range::positive());
    if (const double v =
            (fill.upper - fill.lower).x * (fill.upper - fill.lower).y * (fill.upper - fill.lower).z;
        fill.bulk_volume > 0.74 * v)
      n.fail("bulk_volume",
             fmt::format("cannot fit into the region of {:.4g} m^3: spheres fill at most 74 % "
                         "of a space (random insertion about 38 %)",
                         v));
    fill.velocity      = n.vector("velocity", Vec3{});
    fill.seed          = std::uint64_t(n.integer("seed", 1, 0, 1L << 40));
    source.temperature = read_temperature(n);
    fill.attempts      = int(n.integer("attempts", 5000, 1, 10000000));
    std::optional<DiameterSampler> sampler;
    if (!source.clumps() || n.has("diameter")) { // clumps without one keep the templates' sizes
      const auto dist_node = n.child("diameter");
      try {
        sampler.emplace(read_distribution(dist_node));
      } catch (const InputError& e) {
        if (std::string(e.what()).find(':') != std::string::npos &&
            std::string(e.what()).rfind(dist_node.file(), 0) == 0)
          throw;
        dist_node.fail("distribution", e.what());
      }
    }
    n.finish();
    double mean_v = 0, small = INFINITY, large = 0;
    if (sampler) {
      mean_v = sampler->mean_volume();
      small  = sampler->smallest() * rel_small;
      large  = sampler->largest() * rel_large;
    } else { // clumps at their templates' sizes
      for (std::size_t c = 0; c < source.shapes.size(); ++c) {
        const auto& sh = scene.shapes[source.shapes[c]];
        mean_v += source.fractions[c] * sh.properties.volume;
        for (double r : sh.spheres.radius)
          small = std::min(small, 2 * r), large = std::max(large, 2 * r);
      }
    }
    if (sampler && !source.clumps()) {
      const Vec3   len    = fill.upper - fill.lower;
      const double extent = std::min({len.x, len.y, len.z});
      if (!(extent > sampler->largest()))
        n.fail("region",
               fmt::format("the region's smallest extent, {:.4g} m, does not exceed the largest "
                           "diameter the distribution gives, {:.4g} m: such a particle cannot be "
                           "placed in it (enlarge the region or cut the distribution with max)",
                           extent, sampler->largest()));
    }
    if (source.clumps()) { // as clump_insertion.cpp places them: a body whole inside the region
      const Vec3   len    = fill.upper - fill.lower;
      const double extent = std::min({len.x, len.y, len.z});
      if (fill.bulk_volume > 0.6 * len.x * len.y * len.z)
        n.fail("bulk_volume",
               fmt::format("cannot fit into the region of {:.4g} m^3: the insertion of clumps "
                           "takes at most 60 % of it",
                           len.x * len.y * len.z));
      for (std::size_t c = 0; c < source.shapes.size(); ++c) {
        const auto& sh    = scene.shapes[source.shapes[c]];
        double      reach = 0; // farthest sub-sphere surface from the centre of mass
        for (std::size_t s = 0; s < sh.spheres.size(); ++s)
          reach = std::max(reach, norm(sh.spheres.center[s]) + sh.spheres.radius[s]);
        if (sampler)
          reach *= sampler->largest() / sh.equivalent_diameter();
        if (!(extent > 2 * reach))
          n.fail(
              "region",
              fmt::format("the region's smallest extent, {:.4g} m, does not exceed the size of a "
                          "body of template '{}' ({:.4g} m across{}): it cannot be placed in it "
                          "(enlarge the region{})",
                          extent, sh.name(), 2 * reach,
                          sampler ? " at the distribution's largest size" : "",
                          sampler ? " or cut the distribution with max" : ""));
      }
    }
    if (!source.clumps())
      add_sphere_partner(mat, small);
    else
      for (std::size_t c = 0; c < source.shapes.size(); ++c) {
        const auto& sh = scene.shapes[source.shapes[c]];
        add_clump_partners(
            partners, sh, sampler ? sampler->smallest() / sh.equivalent_diameter() : 1.0, rho, mat);
      }
    d_min = std::min(d_min, small);
    if (!source.clumps())
      d_body_min = std::min(d_body_min, small);
    else if (sampler)
      d_body_min = std::min(d_body_min, sampler->smallest());
    else
      for (std::size_t c = 0; c < source.shapes.size(); ++c)
        d_body_min = std::min(d_body_min, scene.shapes[source.shapes[c]].equivalent_diameter());
    d_max    = std::max(d_max, large);
    v_insert = std::max(v_insert, norm(fill.velocity));
    rep.estimated_count =
        (fill.count > 0 ? double(fill.count) : fill.bulk_volume / mean_v) * mean_spheres;
    rep.volume = fill.count > 0 ? fill.count * mean_v : fill.bulk_volume;
    if (source.clumps())
      rep.estimated_bodies = rep.estimated_count / mean_spheres;
    {
      const double count = rep.estimated_count / mean_spheres; // particles or bodies
      if (sampler) {
        std::mt19937_64 rng(12345);
        constexpr int   kSamples = 1000;
        for (int q = 0; q < kSamples; ++q)
          sizes.emplace_back(sampler->sample(rng), count / kSamples);
        // The distribution's bounds, without weight: the extremes, not those of the draws.
        sizes.emplace_back(sampler->smallest(), 0.0);
        sizes.emplace_back(sampler->largest(), 0.0);
      } else {
        for (std::size_t c = 0; c < source.shapes.size(); ++c)
          sizes.emplace_back(scene.shapes[source.shapes[c]].equivalent_diameter(),
                             count * source.fractions[c]);
      }
    }
    if (sampler)
      source.sizes.emplace(std::move(*sampler));
    scene.insertions.push_back(rep);
    description.sources.push_back(std::move(source));
  }
  for (const auto& r : scene.insertions)
    scene.estimated_particles += r.estimated_count, scene.estimated_bodies += r.estimated_bodies;
  if (st.heat.enabled) {
    st.heat.emissivity_by_material.assign(st.materials.size(), 0.0);
    for (std::size_t m = 0; m < st.materials.size(); ++m) {
      const auto& mat                   = st.materials[m];
      st.heat.emissivity_by_material[m] = mat.emissivity;
      const auto node                   = mat_node.entry(mat.name);
      if (particle_mat[m]) {
        if (mat.heat_capacity <= 0)
          node.fail("heat_capacity", "required for particles in a scene with heat [J/(kg K)]");
        if (mat.thermal_conductivity <= 0)
          node.fail("thermal_conductivity",
                    "required for particles in a scene with heat [W/(m K)]");
        if (st.heat.radiation && mat.emissivity <= 0)
          node.fail("emissivity", "required for particles when heat.radiation is on");
      }
    }
    for (const auto& w : scene.walls)
      if (w.thermal.conducts() && st.materials[w.material()].thermal_conductivity <= 0)
        mat_node.entry(st.materials[w.material()].name)
            .fail("thermal_conductivity",
                  fmt::format("required: wall '{}' has a temperature", w.name()));
  }

  // Time: end, step and the checks on it.
  const auto time = root.child("time");
  scene.t_end     = time.number("end", Range::positive());
  choose_time_step(scene, time, partners, d_min, d_max, v_insert);
  scene.time_step.median_diameter = weighted_median(sizes);
  if (!sizes.empty()) {
    const auto [lo, hi]                        = std::minmax_element(sizes.begin(), sizes.end());
    scene.time_step.smallest_particle_diameter = lo->first;
    scene.time_step.largest_particle_diameter  = hi->first;
  }
  if (const double steps = scene.t_end / st.dt; steps > kMaxSteps)
    time.fail("end", fmt::format("{:.3g} steps of {:.4g} s to reach t = {:g} s: more than the {:g} "
                                 "steps a run may take; shorten the end time or raise the step",
                                 steps, st.dt, scene.t_end, kMaxSteps));
  time.finish();
  if (st.heat.enabled)
    estimate_thermal_times(scene, particle_mat);

  // Neighbour list skin: a quarter of the smallest moving unit, a sphere or a clump (whose
  // sub-spheres move with it; a quarter of the smallest sub-sphere rebuilt the list of the PA12
  // clump case every 11 steps while the powder fell).
  st.skin = 0.25 * (std::isfinite(d_body_min) ? d_body_min : d_min);
  if (auto nb = root.optional_child("neighbor")) {
    st.skin = nb->number("skin", st.skin, Range::positive());
    nb->finish();
  }
  // A periodic axis shorter than twice the interaction range would let a particle meet its own
  // image: refused here, with the numbers the neighbour list would stop on.
  {
    std::vector<char>          used(particle_mat.begin(), particle_mat.end());
    std::vector<std::uint16_t> wall_mats;
    for (const auto& w : scene.walls)
      wall_mats.push_back(w.material());
    const PairTable pairs(st.materials, st.contact);
    const double    reach = Solver::reaches(st, pairs, 0.5 * d_max, used, wall_mats).first;
    const double    cut   = d_max + reach + st.skin;
    for (int d = 0; d < 3; ++d)
      if (st.domain.periodic[d] && st.domain.upper[d] - st.domain.lower[d] < 2 * cut)
        root.child("domain").fail(
            "upper", fmt::format("the periodic length {:.4g} m along {} is below twice the "
                                 "interaction range, 2 x (d_max {:.4g} m + skin {:.4g} m{}) = "
                                 "{:.4g} m: a particle would meet its own image",
                                 st.domain.upper[d] - st.domain.lower[d], "xyz"[d], d_max, st.skin,
                                 reach > 0 ? fmt::format(" + cohesive reach {:.4g} m", reach) : "",
                                 2 * cut));
  }

  if (auto ph = root.optional_child("phases")) {
    if (auto s = ph->optional_child("settle")) {
      scene.phases.settle_max_time = s->number("max_time", Range::non_negative());
      scene.phases.settle_ke = s->number("kinetic_energy_per_particle", 1e-15, Range::positive());
      s->finish();
    }
    if (auto s = ph->optional_child("static")) {
      scene.phases.stop_when_static = s->boolean("stop", true);
      scene.phases.static_ke = s->number("kinetic_energy_per_particle", 1e-15, Range::positive());
      s->finish();
    }
    ph->finish();
  }
  if (auto out = root.optional_child("output")) {
    scene.output.interval =
        out->number("interval", std::min(1e-3, scene.t_end / 100), Range::positive());
    scene.output.vtk_interval =
        out->number("vtk_interval", scene.t_end / 50, Range::non_negative());
    scene.output.checkpoint_interval =
        out->number("checkpoint_interval", scene.t_end / 10, Range::non_negative());
    out->finish();
  } else {
    scene.output.interval            = std::min(1e-3, scene.t_end / 100);
    scene.output.vtk_interval        = scene.t_end / 50;
    scene.output.checkpoint_interval = scene.t_end / 10;
  }
  // Refused before anything is allocated: a scene that cannot fit in this machine's memory.
  if (const double mem = estimate_memory(scene, scene.estimated_particles),
      have             = physical_memory_bytes();
      have > 0 && mem > kMemoryShare * have)
    root.fail("particles",
              fmt::format("about {:.3g} particles need about {:.3g} GB of memory; this machine has "
                          "{:.3g} GB ({:g} % may be planned): fewer or larger particles, or a "
                          "smaller region",
                          scene.estimated_particles, mem / 1e9, have / 1e9, 100 * kMemoryShare));
  return description;
}

DemScene build_dem_scene(DemSceneDescription description) {
  DemScene&           scene   = description.scene;
  const auto&         st      = scene.settings;
  std::uint32_t       next_id = 0, next_body = 0;
  std::vector<double> initial_temperature;
  for (std::size_t k = 0; k < description.sources.size(); ++k) {
    const ParticleSource& source = description.sources[k];
    InsertionReport&      rep    = scene.insertions[k];
    if (source.clumps()) {
      const double rho   = st.materials[source.material].density;
      const auto   first = scene.bodies.size();
      if (!source.body_file.empty()) {
        read_body_file(scene.particles, scene.bodies, scene.shapes, source.body_file, rho,
                       source.material, next_id, next_body);
        rep.result.placed = scene.bodies.size() - first;
      } else {
        ClumpFill fill{source.fill, source.shapes, source.fractions};
        rep.result = fill_region_clumps(scene.particles, scene.bodies, fill, scene.shapes,
                                        source.sizes ? &*source.sizes : nullptr, next_id, next_body,
                                        scene.walls, st.domain);
        rep.volume = rep.result.volume;
      }
      initial_temperature.resize(scene.particles.n_local, source.temperature);
      continue;
    }
    if (source.file_particles) {
      const ParticleStore& file = *source.file_particles;
      const double         rho  = st.materials[source.material].density;
      for (std::size_t i = 0; i < file.n_local; ++i) {
        scene.particles.add(file.x[i], file.v[i], file.radius[i], rho, source.material, next_id++);
        scene.particles.omega.back() = file.omega[i];
        // The entry's temperature, else the file's column T.
        initial_temperature.push_back(source.temperature > 0 || file.temperature.empty()
                                          ? source.temperature
                                          : file.temperature[i]);
      }
      rep.result.placed = file.n_local;
    } else {
      rep.result =
          fill_region(scene.particles, source.fill, *source.sizes, next_id, scene.walls, st.domain);
      initial_temperature.resize(scene.particles.n_local, source.temperature);
      rep.volume = rep.result.volume;
    }
  }
  if (st.heat.enabled) {
    std::vector<double> specific(st.materials.size(), 0.0);
    for (std::size_t m = 0; m < st.materials.size(); ++m)
      specific[m] = st.materials[m].heat_capacity;
    scene.particles.enable_heat(initial_temperature, specific);
  }
  scene.inserted = true;
  return std::move(description.scene);
}

DemScene read_dem_scene(const SceneNode& root, bool insert) {
  DemSceneDescription description = parse_dem_scene(root);
  if (insert)
    return build_dem_scene(std::move(description));
  return std::move(description.scene);
}

} // namespace pulvis::dem

namespace pulvis::dem {

double ThermalTimes::shortest() const {
  return std::min({contact, wall, convection, radiation});
}

double estimate_memory(const DemScene& scene, double n) {
  // Per owned particle: the SoA fields, the position at the last list build, about 8 listed
  // pairs (index + history), the cell scratch, per-wall history, ~15 % ghosts in thin periodic
  // layers; measured sizes, see docs/performance.md.
  const double fields = ParticleStore{}.bytes() + sizeof(Vec3);
  const double pairs =
      8.0 * (sizeof(std::uint32_t) + sizeof(PairHistory) +
             (scene.settings.contact.uses<TwistingFriction>() ? sizeof(double) : 0));
  const double cells = 3.0 * sizeof(std::uint32_t);
  double       walls = 0;
  for (const auto& w : scene.walls)
    walls += w.multi() ? sizeof(WallSlots) : sizeof(ContactHistory);
  // Heat: temperature and capacity per particle, a thermal link per contact (~2 per particle).
  const double heat =
      scene.settings.heat.enabled ? 2 * sizeof(double) + 2.0 * sizeof(ThermalLink) : 0.0;
  // Clumps: body, offset, share and area per sub-sphere, its image and arm, and the body state
  // shared by its sub-spheres (n counts sub-spheres; ten per body as the chapter's).
  const double clumps = scene.shapes.empty()
                            ? 0.0
                            : sizeof(std::uint32_t) + 3 * sizeof(Vec3) + 2 * sizeof(double) +
                                  BodyStore::bytes_per_body() / 10.0;
  return n * (1.15 * fields + pairs + cells + walls + heat + clumps);
}

} // namespace pulvis::dem
