#include "coupling/stability.hpp"

#include "dem/contact/pair_params.hpp"
#include "dem/contact/time_step.hpp"

#include "base/error.hpp"
#include "base/log.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pulvis::coupling {

double slab_admittance(double k, double rho_c, double h, double thickness, double dt, double theta,
                       bool lumped, bool far_end_held) {
  // S = M/dt + theta K on n cells; solve S x = e_0 by the Thomas algorithm, Y = 1 / x_0. Node 0
  // is the interface. Cells are capped: beyond the penetration depth the slab is effectively
  // infinite, unless steady (then n follows L / h up to the cap, and h grows to keep L exact).
  const long   n           = std::clamp(long(std::ceil(thickness / h)), 1L, 20000L);
  const double hc          = thickness / double(n);
  const double m_diag      = lumped ? rho_c * hc / 2 : rho_c * hc / 3,
               m_off       = lumped ? 0 : rho_c * hc / 6;
  const double      k_diag = k / hc;
  const std::size_t nodes  = std::size_t(far_end_held ? n : n + 1); // a held far node is no unknown
  std::vector<double> sub(nodes), diag(nodes), super(nodes), rhs(nodes, 0.0), x(nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    const bool end = (i == 0) || (!far_end_held && i + 1 == nodes);
    diag[i]        = (end ? 1.0 : 2.0) * (m_diag / dt + theta * k_diag);
    sub[i] = super[i] = m_off / dt - theta * k_diag;
  }
  rhs[0] = 1;
  for (std::size_t i = 1; i < nodes; ++i) { // forward sweep
    const double w = sub[i] / diag[i - 1];
    diag[i] -= w * super[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  x[nodes - 1] = rhs[nodes - 1] / diag[nodes - 1];
  for (std::size_t i = nodes - 1; i-- > 0;)
    x[i] = (rhs[i] - super[i] * x[i + 1]) / diag[i];
  return 1 / x[0];
}

namespace {
/// Materials with a face on the top surface z = upper.z (all of them for a Gmsh mesh).
std::vector<const fem::Material*> top_materials(const fem::SubstrateSettings& s) {
  std::vector<const fem::Material*> out;
  auto                              add = [&](const std::string& name) {
    for (const auto& m : s.materials)
      if (m.name == name && std::find(out.begin(), out.end(), &m) == out.end())
        out.push_back(&m);
  };
  if (s.mesh.source == fem::MeshSource::gmsh) {
    for (const auto& m : s.materials)
      out.push_back(&m);
    return out;
  }
  add(s.mesh.material);
  for (const auto& b : s.mesh.blocks)
    if (b.upper.z >= s.mesh.upper.z - 1e-12 * std::abs(s.mesh.upper.z - s.mesh.lower.z))
      add(b.material);
  return out;
}

bool bottom_held(const fem::SubstrateSettings& s) {
  for (const auto& bc : s.boundaries)
    if (bc.dirichlet)
      for (const auto& f : bc.faces)
        if (f == "bottom" || f == "z_min")
          return true;
  return false;
}
} // namespace

ExchangeStability exchange_stability(const dem::DemScene& ds, std::size_t coupled_wall,
                                     const fem::SubstrateSettings& sub, double top_mesh_size,
                                     double macro_step) {
  const auto&       st = ds.settings;
  ExchangeStability out;

  // Powder side: the smallest particle of every particle material against the coupled wall.
  const dem::PairTable pairs(st.materials, st.contact,
                             dem::ConductionOptions{st.heat.radius_exponent});
  const double         r    = 0.5 * ds.time_step.smallest_diameter;
  const auto           wall = ds.walls[coupled_wall].material();
  out.contacts_per_area     = 0.9069 / (std::numbers::pi * r * r);
  for (const auto& ins : ds.insertions) {
    std::size_t a = 0;
    while (a < st.materials.size() && st.materials[a].name != ins.material)
      ++a;
    if (a == st.materials.size())
      continue;
    const auto&  m    = st.materials[a];
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double cap  = mass * m.heat_capacity;
    const auto&  pw   = pairs(a, wall);
    const double h0   = dem::contact_conductance(
          pw.conduction,
          dem::hertz_impact_contact_radius(mass, r, pw.e_star, ds.time_step.max_speed));
    // The contact conducts with the substrate's local conductivity (PlateExchange): the most
    // conductive top material bounds it.
    const double kp = m.thermal_conductivity, km = st.materials[wall].thermal_conductivity;
    for (const fem::Material* t : top_materials(sub)) {
      const double kw = t->conductivity;
      const double h  = h0 * dem::local_wall_factor(kp, km, kw);
      const double y  = out.contacts_per_area / (1 / h + macro_step / cap);
      if (y > out.powder_admittance) {
        out.powder_admittance   = y;
        out.contact_conductance = h;
        out.particle_capacity   = cap;
        out.powder_time         = cap / h;
      }
    }
  }
  // Substrate side: the least admittant top material; the fastest for the mesh time.
  out.substrate_admittance = INFINITY;
  for (const fem::Material* m : top_materials(sub)) {
    const double y = slab_admittance(m->conductivity, m->volumetric_heat_capacity(), top_mesh_size,
                                     sub.mesh.upper.z - sub.mesh.lower.z, macro_step, sub.theta,
                                     sub.lumped_mass, bottom_held(sub));
    if (y < out.substrate_admittance) {
      out.substrate_admittance = y;
      out.substrate_material   = m->name.c_str();
    }
    const double t     = top_mesh_size * top_mesh_size / m->diffusivity();
    out.substrate_time = out.substrate_time > 0 ? std::min(out.substrate_time, t) : t;
  }
  return out;
}

} // namespace pulvis::coupling
