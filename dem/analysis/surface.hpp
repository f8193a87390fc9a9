#pragma once
/// @file surface.hpp
/// @brief The top surface of a layer: a digitised height map and its roughness.
///
/// On a grid of nodes at the centres of square cells of side h over the window [x0, x1] x
/// [y0, y1], the surface height is the top of the highest sphere above the node,
///   z_s(x, y) = max over spheres with rho^2 = (x - x_p)^2 + (y - y_p)^2 < R_p^2 of
///               z_p + sqrt(R_p^2 - rho^2),
/// or the substrate's height z_base where no sphere covers the node (physics.md §4.2; clumps by
/// their sub-spheres, which is the surface of their union). The roughness is taken about the mean
/// height <z_s> over all nodes:
///   S_a = <|z_s - <z_s>|>        (arithmetic mean deviation)
///   S_q = sqrt(<(z_s - <z_s>)^2>) (root mean square),
/// the areal parameters of ISO 25178 on the digitised surface, with no filtering or form removal.
/// The grid should resolve the smallest sphere: h <= d_min / 4.

#include "dem/analysis/grains.hpp"

#include <vector>

namespace pulvis::dem {

struct HeightMap {
  double              x0 = 0, y0 = 0; ///< lower corner of the window [m]
  double              hx = 0, hy = 0; ///< cell sides [m]
  int                 nx = 0, ny = 0;
  std::vector<double> z;       ///< node (i, j) at x0 + (i + 1/2) hx, y0 + (j + 1/2) hy: z[j nx + i]
  std::vector<char>   covered; ///< a sphere covers the node
};

struct Roughness {
  double mean_height = 0; ///< <z_s> [m]
  double s_a         = 0; ///< [m]
  double s_q         = 0; ///< [m]
  double covered     = 0; ///< fraction of nodes a sphere covers
};

/// The height map of the window with cells of sides at most h (the window is cut into a whole
/// number of cells along each axis). Spheres' periodic images count.
[[nodiscard]] HeightMap height_map(const Grains& g, double x0, double x1, double y0, double y1,
                                   double h, double z_base);

[[nodiscard]] Roughness roughness(const HeightMap& m);

/// Mean height of each column of nodes along x (nx values, at x0 + (i + 1/2) hx).
[[nodiscard]] std::vector<double> height_profile_x(const HeightMap& m);

} // namespace pulvis::dem
