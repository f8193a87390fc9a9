/// @file clump_command.cpp
/// @brief `pulvis clump`; see clump_command.hpp.

#include "app/cli/clump_command.hpp"

#include "dem/clumps/clump_template.hpp"
#include "dem/clumps/template_file.hpp"
#include "dem/shapes/euclidean_clump.hpp"
#include "dem/shapes/shape_target.hpp"
#include "dem/shapes/voxel_image.hpp"
#include "dem/walls/mesh_geometry.hpp"

#include "base/error.hpp"
#include "base/version.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace pulvis::app {

CLI::App* add_clump_subcommand(CLI::App& app, ClumpCommand& c) {
  auto* s = app.add_subcommand(
      "clump", "Generate a multisphere template of a shape (CLUMP's Euclidean distance-transform "
               "method) and report how well it matches");
  auto* stl =
      s->add_option("--stl", c.stl, "Closed STL surface of the particle")->check(CLI::ExistingFile);
  s->add_option("--scale", c.scale, "Metres per STL length unit (default 1)")->needs(stl);
  auto* ell = s->add_option("--ellipsoid", c.ellipsoid, "Ellipsoid semi-axes a,b,c [m]")
                  ->delimiter(',')
                  ->expected(3);
  auto* sq = s->add_option("--superquadric", c.superquadric,
                           "Superquadric a,b,c,e1,e2: semi-axes [m] along x, y, z and the "
                           "north-south and east-west exponents in [0.1, 2] (1,1: ellipsoid)")
                 ->delimiter(',')
                 ->expected(5);
  stl->excludes(ell)->excludes(sq);
  ell->excludes(sq);
  s->add_option("--spheres,-n", c.spheres, "Number of sub-spheres N, at most (default 10)");
  s->add_option("--min-radius", c.min_radius,
                "Stop before a sub-sphere smaller than this [m] (default 0)");
  s->add_option("--overlap", c.overlap,
                "Overlap in [0, 1): later spheres may overlap each by this fraction of its "
                "radius (default 0.6)");
  s->add_option("--divisions", c.divisions,
                "Voxels along the shortest bounding-box edge (default 50)");
  s->add_option("--rmax-ratio", c.rmax_ratio,
                "Cap on the radii as a fraction of the largest inscribed sphere, in (0, 1] "
                "(default 1: no cap)");
  s->add_option("--diameter", c.diameter,
                "Scale the result so that the union of the sub-spheres has this "
                "volume-equivalent diameter [m] (default: no scaling)");
  s->add_option("--out,-o", c.out, "Write the template (x y z r per line, metres) to this file");
  s->add_option("--vtk", c.vtk, "Write the sub-spheres as VTK points with a radius array (.vtp)");
  s->footer("Exactly one of --stl, --ellipsoid, --superquadric. The spheres are inscribed in the "
            "voxelised shape, largest first; their union fills the shape only partly (see the "
            "report), more so with more spheres and more overlap.");
  return s;
}

namespace {

/// The command as it can be run again, every parameter included.
std::string command_line(const ClumpCommand& c) {
  auto list     = [](const std::vector<double>& v) { return fmt::format("{}", fmt::join(v, ",")); };
  std::string s = "pulvis clump";
  if (!c.stl.empty())
    s += fmt::format(" --stl {} --scale {}", c.stl, c.scale);
  if (!c.ellipsoid.empty())
    s += " --ellipsoid " + list(c.ellipsoid);
  if (!c.superquadric.empty())
    s += " --superquadric " + list(c.superquadric);
  s += fmt::format(" --spheres {} --min-radius {} --overlap {} --divisions {} --rmax-ratio {}",
                   c.spheres, c.min_radius, c.overlap, c.divisions, c.rmax_ratio);
  if (c.diameter > 0)
    s += fmt::format(" --diameter {}", c.diameter);
  return s;
}

void write_vtp(const std::string& path, const dem::ClumpTemplate& t) {
  vtkNew<vtkPoints> points;
  points->SetDataType(VTK_DOUBLE);
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("radius");
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const vtkIdType id = points->InsertNextPoint(t.center[i].x, t.center[i].y, t.center[i].z);
    radius->InsertNextValue(t.radius[i]);
    verts->InsertNextCell(1, &id);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetVerts(verts);
  data->GetPointData()->AddArray(radius);
  data->GetPointData()->SetActiveScalars("radius");
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAscii();
  if (writer->Write() != 1 || writer->GetErrorCode() != 0)
    throw Error(fmt::format("cannot write VTK file '{}' (vtkXMLPolyDataWriter error code {})", path,
                            writer->GetErrorCode()));
}

std::string percent(double clump, double target) {
  if (!std::isfinite(target))
    return "n/a";
  return fmt::format("{:+.2f} %", 100 * (clump / target - 1));
}

std::string value(double x) {
  return std::isfinite(x) ? fmt::format("{:.5g}", x) : "n/a";
}

/// The report table: one line per quantity, target, clump, difference.
std::string report(const ClumpCommand& c, const std::string& source, const dem::VoxelImage& img,
                   const dem::EuclideanClump& gen, const dem::ClumpMatch& m, double factor) {
  const auto& t = gen.clump;
  std::string s = fmt::format("pulvis clump: {}\n", source);
  s += fmt::format("voxel image: {} x {} x {} voxels of {:.4g} m, {} inside ({} divisions)\n",
                   img.nx, img.ny, img.nz, img.h, img.count(), c.divisions);
  s += fmt::format("generator: N = {}, r_min = {} m, overlap = {}, r_max_ratio = {}; stopped: {}\n",
                   c.spheres, c.min_radius, c.overlap, c.rmax_ratio, gen.stop_reason);
  const auto [rmin, rmax] = std::minmax_element(t.radius.begin(), t.radius.end());
  s += fmt::format("spheres: {}, radii {:.4g} .. {:.4g} m\n", t.size(), *rmax, *rmin);
  if (factor != 1)
    s += fmt::format("scaled by {:.6g} so that the union's volume-equivalent diameter is {} m\n",
                     factor, c.diameter);
  s += fmt::format("target properties: {}; union: {}\n", m.target.method,
                   m.clump.exact ? "exact"
                                 : fmt::format("grid integration, estimated relative error {:.1e}",
                                               m.clump.relative_error));
  s += fmt::format("{:<28}{:>14}{:>14}{:>12}\n", "quantity", "target", "clump", "difference");
  auto row = [&s](const std::string& name, double target, double clump) {
    s += fmt::format("{:<28}{:>14}{:>14}{:>12}\n", name, value(target), value(clump),
                     percent(clump, target));
  };
  row("volume [m^3]", m.target.volume, m.clump.volume);
  row("surface area [m^2]", m.target.surface_area, m.clump.surface_area);
  for (std::size_t k = 0; k < 3; ++k)
    row(fmt::format("principal moment I{} [m^5]", k + 1), m.target.principal[k],
        m.clump.principal[k]);
  for (std::size_t k = 0; k < 3; ++k) // the moments per unit volume: the shape of the inertia
    row(fmt::format("gyration radius k{} [m]", k + 1),
        std::sqrt(m.target.principal[k] / m.target.volume),
        std::sqrt(m.clump.principal[k] / m.clump.volume));
  row("equivalent diameter [m]", m.target.equivalent_diameter(), m.clump.equivalent_diameter());
  const auto &a = m.target_shape, &b = m.clump_shape;
  row("length L [m]", a.length, b.length);
  row("width I [m]", a.width, b.width);
  row("thickness S [m]", a.thickness, b.thickness);
  row("elongation I/L", a.elongation, b.elongation);
  row("flatness S/I", a.flatness, b.flatness);
  row("aspect S/L", a.aspect, b.aspect);
  row("sphericity", a.sphericity, b.sphericity);
  return s;
}

} // namespace

void run_clump_command(const ClumpCommand& c, std::ostream& out) {
  const int sources =
      int(!c.stl.empty()) + int(!c.ellipsoid.empty()) + int(!c.superquadric.empty());
  PULVIS_INPUT_CHECK(sources == 1, "pulvis clump: give exactly one of --stl, --ellipsoid, "
                                   "--superquadric (see pulvis clump --help)");
  PULVIS_INPUT_CHECK(c.diameter == 0 || (std::isfinite(c.diameter) && c.diameter > 0),
                     "pulvis clump: --diameter must be positive and finite, got {}", c.diameter);
  dem::EuclideanClumpOptions opt;
  opt.spheres     = c.spheres;
  opt.min_radius  = c.min_radius;
  opt.overlap     = c.overlap;
  opt.r_max_ratio = c.rmax_ratio;
  opt.validate(); // before the voxelisation, which may take a while

  dem::VoxelImage  img;
  dem::ShapeTarget target;
  std::string      source, name;
  if (!c.stl.empty()) {
    const auto mesh = dem::MeshGeometry::from_stl(c.stl, c.scale);
    dem::require_closed(mesh, c.stl);
    img              = dem::voxelize_mesh(mesh, c.divisions);
    const auto exact = dem::target_of_mesh(mesh);
    target           = exact ? *exact : dem::target_of_image(img);
    if (!exact)
      target.method += " (the STL's triangles are wound inconsistently)";
    source =
        fmt::format("STL '{}' ({} triangles, scale {})", c.stl, mesh.triangles().size(), c.scale);
    name = std::filesystem::path(c.stl).stem().string();
  } else {
    const auto&             p = c.ellipsoid.empty() ? c.superquadric : c.ellipsoid;
    const dem::Superquadric shape{p[0], p[1], p[2], c.ellipsoid.empty() ? p[3] : 1.0,
                                  c.ellipsoid.empty() ? p[4] : 1.0};
    img    = dem::voxelize_superquadric(shape, c.divisions);
    target = dem::target_of_superquadric(shape);
    source = c.ellipsoid.empty()
                 ? fmt::format("superquadric a = {} m, b = {} m, c = {} m, e1 = {}, e2 = {}",
                               shape.a, shape.b, shape.c, shape.e1, shape.e2)
                 : fmt::format("ellipsoid a = {} m, b = {} m, c = {} m", shape.a, shape.b, shape.c);
    name   = c.ellipsoid.empty() ? "superquadric" : "ellipsoid";
  }
  if (!c.out.empty())
    name = std::filesystem::path(c.out).stem().string();

  auto gen = dem::euclidean_clump(img, opt, name);
  try {
    dem::validate_template(gen.clump);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}; a larger --overlap (now {}) makes the spheres overlap",
                                 e.what(), c.overlap));
  }
  dem::ClumpMatch m      = dem::match_target(gen.clump, target);
  double          factor = 1;
  if (c.diameter > 0) {
    factor = c.diameter / m.clump.equivalent_diameter();
    dem::scale_match(gen.clump, m, factor);
  }
  const std::string text = report(c, source, img, gen, m, factor);
  out << text;

  if (!c.out.empty()) {
    std::string header = fmt::format("Multisphere template written by pulvis {} (Euclidean "
                                     "distance-transform generator, dem/shapes/)\n"
                                     "command: {}\n",
                                     kVersion, command_line(c));
    header += text;
    dem::write_template_file(c.out, gen.clump, header);
    out << "template written to " << c.out << '\n';
  }
  if (!c.vtk.empty()) {
    write_vtp(c.vtk, gen.clump);
    out << "sub-spheres written to " << c.vtk << '\n';
  }
}

} // namespace pulvis::app
