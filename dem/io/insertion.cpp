#include "dem/io/insertion.hpp"

#include "dem/io/placement.hpp"

#include "base/csv_table.hpp"
#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace pulvis::dem {

namespace {
double sphere_volume(double d) {
  return std::numbers::pi / 6 * d * d * d;
}
} // namespace

FillResult fill_region(ParticleStore& p, const RegionFill& spec, const DiameterSampler& sizes,
                       std::uint32_t& next_id, const std::vector<Wall>& walls,
                       const Domain& domain) {
  std::mt19937_64     rng(spec.seed);
  std::vector<double> diameters;
  double              volume        = 0;
  const Vec3          len           = spec.upper - spec.lower;
  const double        region_volume = len.x * len.y * len.z;
  if (spec.count >= 0) {
    for (long k = 0; k < spec.count; ++k)
      diameters.push_back(sizes.sample(rng));
  } else {
    PULVIS_INPUT_CHECK(spec.bulk_volume < 0.74 * region_volume,
                       "{}: bulk particle volume {:g} m^3 cannot fit into a region of {:g} m^3",
                       spec.name, spec.bulk_volume, region_volume);
    while (volume < spec.bulk_volume) {
      diameters.push_back(sizes.sample(rng));
      volume += sphere_volume(diameters.back());
    }
  }
  std::sort(diameters.begin(), diameters.end(), std::greater<>());

  Placement place(p, walls, domain, sizes.largest());

  std::uniform_real_distribution<double> u01(0.0, 1.0);
  FillResult                             res;
  for (const double d : diameters) {
    const double r = 0.5 * d;
    PULVIS_INPUT_CHECK(
        len.x > d && len.y > d && len.z > d,
        "{}: region {:g} x {:g} x {:g} m is smaller than a particle of diameter {:g}", spec.name,
        len.x, len.y, len.z, d);
    bool placed = false;
    for (int attempt = 0; attempt < spec.attempts && !placed; ++attempt) {
      Vec3 x;
      for (int k = 0; k < 3; ++k)
        x[k] = spec.lower[k] + r + u01(rng) * (len[k] - d);
      if (!domain.contains(x))
        continue;
      if (place.overlaps(x, r))
        continue;
      const auto idx = std::uint32_t(p.n_local);
      p.add(domain.wrap(x), spec.velocity, r, spec.density, spec.material, next_id++);
      place.add(idx);
      placed = true;
    }
    if (!placed) {
      const double fraction = res.volume / region_volume;
      throw InputError(fmt::format(
          "{}: could place only {} of {} particles (solid fraction {:.3f} of the region; random "
          "insertion jams near 0.38). Enlarge the region to at least {:.3g} m^3 or ask for less.",
          spec.name, res.placed, diameters.size(), fraction,
          (spec.bulk_volume > 0 ? spec.bulk_volume : res.volume) / 0.3));
    }
    ++res.placed;
    res.volume += sphere_volume(d);
  }
  res.solid_fraction = res.volume / region_volume;
  return res;
}

std::size_t read_particle_file(ParticleStore& p, const std::string& path, std::uint16_t material,
                               double density, std::uint32_t& next_id, bool skip_clump_members,
                               std::vector<int>* lines) {
  const auto table = CsvTable::read(path, "particle file");
  const int  cx = table.column("x"), cy = table.column("y"), cz = table.column("z");
  const int  cr = table.column("r"), cd = table.column("d");
  const int  cvx = table.column("vx"), cvy = table.column("vy"), cvz = table.column("vz");
  const int  cwx = table.column("wx"), cwy = table.column("wy"), cwz = table.column("wz");
  const int  cbody = table.column("body"), ct = table.column("T");
  PULVIS_INPUT_CHECK(cx >= 0 && cy >= 0 && cz >= 0 && (cr >= 0 || cd >= 0),
                     "{}:{}: the header must name columns x, y, z and r (or d)", path,
                     table.header_line());
  // A column Pulvis does not know is most likely a typo ("vw" for "vz") whose values would be
  // dropped without a word.
  static const std::vector<std::string> known = {"id", "x",  "y",  "z",  "r",  "d",    "vx",
                                                 "vy", "vz", "wx", "wy", "wz", "body", "T"};
  for (const auto& c : table.columns())
    PULVIS_INPUT_CHECK(std::find(known.begin(), known.end(), c) != known.end(),
                       "{}:{}: unknown column '{}'; a particle file has x, y, z, r (or d) and "
                       "optionally id, vx, vy, vz, wx, wy, wz, T, body",
                       path, table.header_line(), c);
  PULVIS_INPUT_CHECK(cr < 0 || cd < 0,
                     "{}:{}: the header names both r and d; give the radius or the diameter", path,
                     table.header_line());
  std::size_t n = 0;
  for (const auto& row : table.rows()) {
    // Every field is a number, the ones Pulvis does not use (id, a temperature) included: a
    // malformed row is a sign of a damaged file.
    for (int c = 0; c < int(row.cells.size()); ++c)
      (void)table.number(row, c);
    if (skip_clump_members && cbody >= 0 && table.number(row, cbody) >= 0)
      continue;
    const double r = cr >= 0 ? table.number(row, cr) : 0.5 * table.number(row, cd);
    if (!(r > 0))
      table.fail(row, fmt::format("radius {:g} must be > 0", r));
    auto value = [&](int c) { return c >= 0 ? table.number(row, c) : 0.0; };
    p.add({value(cx), value(cy), value(cz)}, {value(cvx), value(cvy), value(cvz)}, r, density,
          material, next_id++);
    p.omega.back() = {value(cwx), value(cwy), value(cwz)};
    if (ct >= 0) { // the file's temperatures, kept for the scene to use (a store without heat)
      const double t = table.number(row, ct);
      if (!(t > 0))
        table.fail(row, fmt::format("temperature T = {:g} K must be > 0", t));
      p.temperature.push_back(t);
    }
    if (lines)
      lines->push_back(row.line);
    ++n;
  }
  PULVIS_INPUT_CHECK(n > 0 || skip_clump_members, "{}: no particles in the file", path);
  return n;
}

void check_file_particles(ParticleStore& p, const std::vector<int>& lines, const std::string& path,
                          const std::vector<Wall>& walls, const Domain& domain,
                          double max_overlap_fraction) {
  PULVIS_ASSERT(lines.size() == p.n_local, "{} lines for {} particles", lines.size(), p.n_local);
  double d_max = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    d_max = std::max(d_max, 2.0 * p.radius[i]);
  ParticleStore placed;
  Placement     place(placed, walls, domain, d_max);
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const Vec3   x = p.x[i];
    const double r = p.radius[i];
    for (int d = 0; d < 3; ++d)
      PULVIS_INPUT_CHECK(domain.periodic[d] || (x[d] >= domain.lower[d] && x[d] <= domain.upper[d]),
                         "{}:{}: the particle at ({:g}, {:g}, {:g}) lies outside the domain along "
                         "{} ([{:g}, {:g}])",
                         path, lines[i], x.x, x.y, x.z, "xyz"[d], domain.lower[d], domain.upper[d]);
    p.x[i]             = domain.wrap(x);
    const auto clash   = place.deepest(p.x[i], r);
    const auto allowed = max_overlap_fraction;
    if (clash.fraction > allowed) {
      const std::string with =
          clash.particle >= 0
              ? fmt::format("the particle of line {}", lines[std::size_t(clash.particle)])
              : fmt::format("wall '{}'", walls[clash.wall].name());
      const std::string how = clash.particle < 0 && clash.fraction >= 1
                                  ? fmt::format("has its centre inside or behind {}", with)
                                  : fmt::format("overlaps {} by {:.3g} % of the smaller radius",
                                                with, 100 * clash.fraction);
      throw InputError(fmt::format(
          "{}:{}: the particle at ({:g}, {:g}, {:g}) with radius {:g} {}; a contact deeper than "
          "contact.max_overlap_fraction = {:g} % stops the run as unstable at its first step",
          path, lines[i], x.x, x.y, x.z, r, how, 100 * allowed));
    }
    placed.add(p.x[i], p.v[i], r, 1.0, 0, p.id[i]); // only position and radius are tested
    place.add(std::uint32_t(placed.n_local - 1));
  }
}

void write_particle_file(const ParticleStore& p, const std::string& path) {
  std::ofstream out(path);
  if (!out)
    throw RunError(fmt::format("{}: cannot write the particle file", path));
  const bool clumps = p.has_clumps(), heat = p.has_heat();
  out << "id,x,y,z,r,vx,vy,vz,wx,wy,wz" << (heat ? ",T" : "") << (clumps ? ",body\n" : "\n");
  out.precision(17);
  for (std::size_t i = 0; i < p.n_local; ++i) {
    out << p.id[i] << ',' << p.x[i].x << ',' << p.x[i].y << ',' << p.x[i].z << ',' << p.radius[i]
        << ',' << p.v[i].x << ',' << p.v[i].y << ',' << p.v[i].z << ',' << p.omega[i].x << ','
        << p.omega[i].y << ',' << p.omega[i].z;
    if (heat)
      out << ',' << p.temperature[i];
    if (clumps)
      out << ',' << (p.body[i] == ParticleStore::kFree ? -1L : long(p.body[i]));
    out << '\n';
  }
  out.close();
  if (!out)
    throw RunError(fmt::format("{}: writing the particle file failed (disk full?)", path));
}

} // namespace pulvis::dem
