#include "app/output/cohesion_json.hpp"

#include "dem/contact/cohesion.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pulvis::app {

nlohmann::ordered_json cohesion_json(const dem::SolverSettings&        st,
                                     const std::vector<char>&          particle_material,
                                     const CohesionSizes&              sizes,
                                     const std::vector<std::uint16_t>& walls) {
  using Json = nlohmann::ordered_json;
  if (!dem::has_cohesion(st.contact))
    return Json(nullptr);
  const dem::PairTable pairs(st.materials, st.contact);
  const double         g = norm(st.gravity);
  const auto [pair_reach, wall_reach] =
      dem::Solver::reaches(st, pairs, 0.5 * sizes.largest, particle_material, walls);
  Json j;
  j["bond_number_definition"] = std::string(dem::kBondNumberDefinition);
  j["gravity_m_per_s2"]       = g;
  Json mats                   = Json::array();
  for (std::size_t a = 0; a < st.materials.size(); ++a) {
    if (!particle_material[a])
      continue;
    const auto& m  = st.materials[a];
    const auto& pp = pairs(a, a);
    auto        at = [&](double d) {
      return Json{{"diameter_m", d},
                  {"cohesive_force_N", dem::cohesive_force(st.contact, pp, 0.25 * d)},
                  {"bond_number", g > 0 ? Json(dem::bond_number(st.contact, pp, d, m.density, g))
                                               : Json(nullptr)}};
    };
    mats.push_back({{"material", m.name},
                    {"smallest", at(sizes.smallest)},
                    {"median", at(sizes.median)},
                    {"largest", at(sizes.largest)}});
  }
  j["materials"]          = mats;
  j["pair_reach_m"]       = pair_reach;
  j["wall_reach_m"]       = wall_reach;
  j["neighbor_list_note"] = "pairs are listed to a gap of pair_reach + skin";
  return j;
}

std::string cohesion_lines(const nlohmann::ordered_json& c) {
  if (c.is_null())
    return {};
  std::string s;
  for (const auto& m : c["materials"]) {
    auto bo = [&](const char* k) {
      const auto& e = m[k];
      if (e["bond_number"].is_null()) // no gravity: no weight to compare with
        return fmt::format("none (d = {:.3g} m, no gravity)", e["diameter_m"].get<double>());
      return fmt::format("{:.3g} (d = {:.3g} m)", e["bond_number"].get<double>(),
                         e["diameter_m"].get<double>());
    };
    s += fmt::format("cohesion         {}: Bond number {} smallest, {} median, {} largest\n",
                     m["material"].get<std::string>(), bo("smallest"), bo("median"), bo("largest"));
  }
  s += fmt::format("                 Bo = largest attraction of a like pair / weight; the law "
                   "reaches {:.3g} m beyond contact between particles, {:.3g} m to walls\n",
                   c["pair_reach_m"].get<double>(), c["wall_reach_m"].get<double>());
  return s;
}

} // namespace pulvis::app
