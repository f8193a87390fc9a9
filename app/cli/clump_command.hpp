#pragma once
/// @file clump_command.hpp
/// @brief `pulvis clump`: a multisphere template from an STL surface, an ellipsoid or a
/// superquadric, by the Euclidean distance-transform generator (dem/shapes/euclidean_clump.hpp).
///
///   pulvis clump (--stl FILE [--scale s] | --ellipsoid a,b,c | --superquadric a,b,c,e1,e2)
///                [--spheres N] [--min-radius r] [--overlap o] [--divisions n] [--rmax-ratio q]
///                [--diameter D] [--out FILE.txt] [--vtk FILE.vtp]
///
/// It prints the template against its target (volume, surface area, principal moments and radii
/// of gyration sqrt(I_k / V), equivalent diameter, Zingg's L, I, S and the ratios of
/// dem/clumps/clump_template.hpp's ShapeDescriptors), writes the template as text
/// (dem/clumps/template_file.hpp) with the full command in its header, and the sub-spheres as
/// VTK points with a `radius` array (ParaView: Glyph with a sphere scaled by radius, or Point
/// Gaussian with Scale Array = radius and a scale factor of 1).
///
/// `--diameter D` scales template and target together, after generation, so that the union of
/// the sub-spheres has the volume-equivalent diameter D: the inscribed spheres fill the shape only
/// partly, and a template for a given particle size must carry that size's volume.

#include <ostream>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace pulvis::app {

struct ClumpCommand {
  std::string         stl;
  double              scale = 1;
  std::vector<double> ellipsoid;    ///< a, b, c
  std::vector<double> superquadric; ///< a, b, c, e1, e2
  int                 spheres    = 10;
  double              min_radius = 0;
  double              overlap    = 0.6;
  int                 divisions  = 50;
  double              rmax_ratio = 1;
  double              diameter   = 0; ///< 0: no scaling
  std::string         out, vtk;
};

/// Adds the `clump` subcommand with its options, bound to `c`, and returns it.
CLI::App* add_clump_subcommand(CLI::App& app, ClumpCommand& c);

/// Runs it: prints the report to `out`, writes the files asked for. Throws InputError on bad
/// input (an open STL, a parameter out of range, a template that is not one connected body),
/// Error if a file cannot be written.
void run_clump_command(const ClumpCommand& c, std::ostream& out);

} // namespace pulvis::app
