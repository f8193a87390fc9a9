#include "dem/io/insertion.hpp"

#include "dem/io/placement.hpp"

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
                               double density, std::uint32_t& next_id, bool skip_clump_members) {
  std::ifstream in(path);
  if (!in)
    throw InputError(fmt::format("{}: cannot open the particle file", path));
  std::string              line;
  std::vector<std::string> names;
  int                      line_no = 0;
  while (names.empty() && std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#')
      continue;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) {
      c.erase(0, c.find_first_not_of(" \t"));
      c.erase(c.find_last_not_of(" \t\r") + 1);
      names.push_back(c);
    }
  }
  auto col = [&](const std::string& n) {
    auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : int(it - names.begin());
  };
  const int cx = col("x"), cy = col("y"), cz = col("z"), cr = col("r"), cd = col("d");
  const int cvx = col("vx"), cvy = col("vy"), cvz = col("vz"), cbody = col("body");
  PULVIS_INPUT_CHECK(cx >= 0 && cy >= 0 && cz >= 0 && (cr >= 0 || cd >= 0),
                     "{}:{}: the header must name columns x, y, z and r (or d)", path, line_no);
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
      continue;
    std::vector<double> v;
    std::stringstream   ss(line);
    for (std::string c; std::getline(ss, c, ',');) {
      try {
        v.push_back(std::stod(c));
      } catch (...) {
        throw InputError(fmt::format("{}:{}: '{}' is not a number", path, line_no, c));
      }
    }
    PULVIS_INPUT_CHECK(v.size() >= names.size(), "{}:{}: expected {} columns, got {}", path,
                       line_no, names.size(), v.size());
    if (skip_clump_members && cbody >= 0 && v[cbody] >= 0)
      continue;
    const double r = cr >= 0 ? v[cr] : 0.5 * v[cd];
    PULVIS_INPUT_CHECK(r > 0 && std::isfinite(r), "{}:{}: radius {:g} must be > 0", path, line_no,
                       r);
    const Vec3 vel{cvx >= 0 ? v[cvx] : 0, cvy >= 0 ? v[cvy] : 0, cvz >= 0 ? v[cvz] : 0};
    p.add({v[cx], v[cy], v[cz]}, vel, r, density, material, next_id++);
    ++n;
  }
  PULVIS_INPUT_CHECK(n > 0 || skip_clump_members, "{}: no particles in the file", path);
  return n;
}

void write_particle_file(const ParticleStore& p, const std::string& path) {
  std::ofstream out(path);
  if (!out)
    throw RunError(fmt::format("{}: cannot write the particle file", path));
  const bool clumps = p.has_clumps();
  out << "id,x,y,z,r,vx,vy,vz" << (clumps ? ",body\n" : "\n");
  out.precision(17);
  for (std::size_t i = 0; i < p.n_local; ++i) {
    out << p.id[i] << ',' << p.x[i].x << ',' << p.x[i].y << ',' << p.x[i].z << ',' << p.radius[i]
        << ',' << p.v[i].x << ',' << p.v[i].y << ',' << p.v[i].z;
    if (clumps)
      out << ',' << (p.body[i] == ParticleStore::kFree ? -1L : long(p.body[i]));
    out << '\n';
  }
  out.close();
  if (!out)
    throw RunError(fmt::format("{}: writing the particle file failed (disk full?)", path));
}

} // namespace pulvis::dem
