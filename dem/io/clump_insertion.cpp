#include "dem/io/clump_insertion.hpp"

#include "dem/io/placement.hpp"

#include "base/csv_table.hpp"
#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace pulvis::dem {

namespace {
struct Draw {
  std::uint16_t shape;
  double        scale;
  double        volume; ///< union volume at this scale [m^3]
  double        reach;  ///< largest |s_k| + r_k at this scale [m]
};

double reach_of(const ClumpShape& s) {
  double r = 0;
  for (std::size_t k = 0; k < s.spheres.size(); ++k)
    r = std::max(r, norm(s.spheres.center[k]) + s.spheres.radius[k]);
  return r;
}

Eigen::Quaterniond random_orientation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond               q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized();
}
} // namespace

FillResult fill_region_clumps(ParticleStore& p, BodyStore& bodies, const ClumpFill& spec,
                              const std::vector<ClumpShape>& shapes, const DiameterSampler* sizes,
                              std::uint32_t& next_id, std::uint32_t& next_body,
                              const std::vector<Wall>& walls, const Domain& domain) {
  const RegionFill& reg = spec.region;
  PULVIS_ASSERT(!spec.shapes.empty() && spec.shapes.size() == spec.fractions.size(),
                "clump fill without templates");
  std::mt19937_64                 rng(reg.seed);
  std::discrete_distribution<int> pick(spec.fractions.begin(), spec.fractions.end());
  const Vec3                      len           = reg.upper - reg.lower;
  const double                    region_volume = len.x * len.y * len.z;
  std::vector<Draw>               draws;
  double                          volume = 0;
  auto                            draw   = [&] {
    const std::uint16_t s     = spec.shapes[std::size_t(pick(rng))];
    const ClumpShape&   shape = shapes[s];
    const double        scale = sizes ? sizes->sample(rng) / shape.equivalent_diameter() : 1.0;
    draws.push_back(
                                     {s, scale, shape.properties.volume * scale * scale * scale, reach_of(shape) * scale});
    volume += draws.back().volume;
  };
  if (reg.count >= 0) {
    for (long k = 0; k < reg.count; ++k)
      draw();
  } else {
    PULVIS_INPUT_CHECK(reg.bulk_volume < 0.6 * region_volume,
                       "{}: bulk particle volume {:g} m^3 cannot fit into a region of {:g} m^3",
                       reg.name, reg.bulk_volume, region_volume);
    while (volume < reg.bulk_volume)
      draw();
  }
  std::sort(draws.begin(), draws.end(),
            [](const Draw& a, const Draw& b) { return a.volume > b.volume; });
  double reach_max = 0;
  for (const auto& d : draws)
    reach_max = std::max(reach_max, d.reach);
  // Cells as large as a body: a sub-sphere of a body whose centre was wrapped into the box may
  // stick out of it by up to `reach`, and the periodic images of candidates must still meet it.
  Placement place(p, walls, domain, 2 * reach_max);

  std::uniform_real_distribution<double> u01(0.0, 1.0);
  FillResult                             res;
  std::vector<Vec3>                      xs;
  for (const Draw& d : draws) {
    const ClumpShape& shape = shapes[d.shape];
    PULVIS_INPUT_CHECK(len.x > 2 * d.reach && len.y > 2 * d.reach && len.z > 2 * d.reach,
                       "{}: region {:g} x {:g} x {:g} m is smaller than a body of template '{}' "
                       "reaching {:g} m from its centre",
                       reg.name, len.x, len.y, len.z, shape.name(), d.reach);
    bool placed = false;
    for (int attempt = 0; attempt < reg.attempts && !placed; ++attempt) {
      Vec3 c;
      for (int k = 0; k < 3; ++k)
        c[k] = reg.lower[k] + d.reach + u01(rng) * (len[k] - 2 * d.reach);
      const Eigen::Quaterniond q   = random_orientation(rng);
      const Eigen::Matrix3d    rot = q.toRotationMatrix();
      xs.clear();
      bool clear = true;
      for (std::size_t k = 0; k < shape.spheres.size() && clear; ++k) {
        const Vec3   x = c + to_vec3(rot * to_eigen(shape.spheres.center[k] * d.scale));
        const double r = shape.spheres.radius[k] * d.scale;
        clear          = domain.contains(x) && !place.overlaps(x, r);
        xs.push_back(x);
      }
      if (!clear)
        continue;
      ClumpPlacement where;
      where.scale       = d.scale;
      where.centre      = domain.wrap(c);
      where.orientation = q;
      where.velocity    = reg.velocity;
      const auto first  = std::uint32_t(p.n_local);
      add_clump(p, bodies, shape, d.shape, where, reg.density, reg.material, next_id, next_body++);
      for (auto i = first; i < p.n_local; ++i)
        place.add(i);
      placed = true;
    }
    if (!placed) {
      const double fraction = res.volume / region_volume;
      throw InputError(fmt::format(
          "{}: could place only {} of {} bodies (solid fraction {:.3f} of the region; random "
          "insertion of clumps jams below 0.35). Enlarge the region to at least {:.3g} m^3 or "
          "ask for less.",
          reg.name, res.placed, draws.size(), fraction,
          (reg.bulk_volume > 0 ? reg.bulk_volume : volume) / 0.25));
    }
    ++res.placed;
    res.volume += d.volume;
  }
  res.solid_fraction = res.volume / region_volume;
  return res;
}

void write_body_file(const BodyStore& bodies, const std::vector<ClumpShape>& shapes,
                     const std::string& path) {
  std::ofstream out(path);
  if (!out)
    throw RunError(fmt::format("{}: cannot write the body file", path));
  out << "id,template,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,scale\n";
  out.precision(17);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& s = shapes[bodies.shape[b]];
    const auto& q = bodies.q[b];
    out << bodies.id[b] << ',' << s.name() << ',' << bodies.x[b].x << ',' << bodies.x[b].y << ','
        << bodies.x[b].z << ',' << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z() << ','
        << bodies.v[b].x << ',' << bodies.v[b].y << ',' << bodies.v[b].z << ',' << bodies.omega[b].x
        << ',' << bodies.omega[b].y << ',' << bodies.omega[b].z << ',' << bodies.scale[b] << '\n';
  }
}

std::size_t read_body_file(ParticleStore& p, BodyStore& bodies,
                           const std::vector<ClumpShape>& shapes, const std::string& path,
                           double density, std::uint16_t material, std::uint32_t& next_id,
                           std::uint32_t& next_body, std::vector<int>* lines) {
  static const char* const columns[] = {"id", "template", "x",  "y",  "z",  "qw", "qx", "qy",
                                        "qz", "vx",       "vy", "vz", "wx", "wy", "wz", "scale"};
  const auto               table     = CsvTable::read(path, "body file");
  bool                     ok        = table.columns().size() == std::size(columns);
  for (std::size_t k = 0; ok && k < std::size(columns); ++k)
    ok = table.columns()[k] == columns[k];
  PULVIS_INPUT_CHECK(ok,
                     "{}:{}: the header must be "
                     "id,template,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,scale",
                     path, table.header_line());
  std::size_t n = 0;
  for (const auto& row : table.rows()) {
    const int line_no = row.line;
    auto      it      = std::find_if(shapes.begin(), shapes.end(),
                                     [&](const ClumpShape& s) { return s.name() == row.cells[1]; });
    PULVIS_INPUT_CHECK(it != shapes.end(), "{}:{}: template '{}' is not among the scene's", path,
                       line_no, row.cells[1]);
    double v[16];
    v[0] = table.number(row, 0);
    // The bodies are numbered in file order; an id that could not be one is a file's mistake.
    PULVIS_INPUT_CHECK(v[0] >= 0 && v[0] == std::floor(v[0]) && v[0] < 4294967295.0,
                       "{}:{}: id {:g} must be a whole number from 0 (the bodies are numbered in "
                       "the file's order)",
                       path, line_no, v[0]);
    for (int k = 2; k < int(std::size(columns)); ++k)
      v[k] = table.number(row, k);
    const Eigen::Quaterniond q(v[5], v[6], v[7], v[8]);
    PULVIS_INPUT_CHECK(std::abs(q.norm() - 1) < 1e-6,
                       "{}:{}: the orientation quaternion has norm {:g}, not 1", path, line_no,
                       q.norm());
    PULVIS_INPUT_CHECK(v[15] > 0, "{}:{}: scale {:g} must be > 0", path, line_no, v[15]);
    ClumpPlacement where;
    where.scale            = v[15];
    where.centre           = {v[2], v[3], v[4]};
    where.orientation      = q;
    where.velocity         = {v[9], v[10], v[11]};
    where.angular_velocity = {v[12], v[13], v[14]};
    add_clump(p, bodies, *it, std::uint16_t(it - shapes.begin()), where, density, material, next_id,
              next_body++);
    if (lines)
      lines->push_back(line_no);
    ++n;
  }
  PULVIS_INPUT_CHECK(n > 0, "{}: no bodies in the file", path);
  return n;
}

void check_file_bodies(const ParticleStore& p, const std::vector<int>& lines,
                       const std::string& path, const std::vector<Wall>& walls,
                       const Domain& domain, double max_overlap_fraction, double density) {
  const Placement     place(p, walls, domain, 0.0);
  std::vector<double> size;
  std::uint16_t       n_materials = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    n_materials = std::max(n_materials, std::uint16_t(p.material[i] + 1));
  size_radii(p, std::vector<double>(n_materials, density), size);
  auto line_of = [&](std::size_t i) { return lines.at(p.body[i]); };
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const Vec3& x = p.x[i];
    for (int d = 0; d < 3; ++d) {
      // Along a periodic axis a body may sit across the boundary, not periods away (1e30 m would
      // wrap to a place the round-off picks).
      const double l = domain.upper[d] - domain.lower[d];
      PULVIS_INPUT_CHECK(
          !domain.periodic[d] || (x[d] >= domain.lower[d] - l && x[d] <= domain.upper[d] + l),
          "{}:{}: a sub-sphere of this body, at ({:g}, {:g}, {:g}), lies more than "
          "one period outside the periodic domain along {} ([{:g}, {:g}])",
          path, line_of(i), x.x, x.y, x.z, "xyz"[d], domain.lower[d], domain.upper[d]);
      PULVIS_INPUT_CHECK(domain.periodic[d] || (x[d] >= domain.lower[d] && x[d] <= domain.upper[d]),
                         "{}:{}: a sub-sphere of this body, at ({:g}, {:g}, {:g}), lies outside "
                         "the domain along {} ([{:g}, {:g}])",
                         path, line_of(i), x.x, x.y, x.z, "xyz"[d], domain.lower[d],
                         domain.upper[d]);
    }
    const auto clash = place.deepest(x, p.radius[i], p.body[i], size[i], size.data());
    if (clash.fraction > max_overlap_fraction)
      throw InputError(fmt::format(
          "{}:{}: a sub-sphere of this body {} {:.3g} % of the smaller body's size; a contact "
          "deeper than contact.max_overlap_fraction = {:g} % stops the run as unstable at its "
          "first step",
          path, line_of(i),
          clash.particle >= 0
              ? fmt::format("overlaps the body of line {} by", line_of(std::size_t(clash.particle)))
              : fmt::format("reaches into wall '{}' by", walls[clash.wall].name()),
          100 * clash.fraction, 100 * max_overlap_fraction));
  }
}

} // namespace pulvis::dem
