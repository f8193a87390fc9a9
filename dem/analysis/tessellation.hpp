#pragma once
/// @file tessellation.hpp
/// @brief Radical (Laguerre) Voronoi tessellations of a layer with voro++ (Rycroft 2009, Chaos
/// 19, 041111): cells in 3D for the local packing fraction, and the tessellation of the centres
/// projected onto the substrate plane with its dual triangulation for Q_k (anisotropy.hpp).
///
/// In a radical tessellation the cell of sphere i is the set of points x with
/// |x - r_i|^2 - R_i^2 <= |x - r_j|^2 - R_j^2 for all j: the faces between touching spheres pass
/// through their contact, so that polydisperse packings are cut fairly (a large sphere is not
/// given part of its small neighbour's space as the ordinary Voronoi tessellation would).
///
/// The planar tessellation is computed by voro++ as the 3D tessellation of the points placed in
/// the plane z = 0 of a thin container: every cell is then a prism over the 2D radical cell, so the
/// 2D cell is its cross-section, its area the prism's volume over its height, its centroid the
/// prism's, and its side faces the 2D cell's edges, in angular order. Each vertex of a 2D cell,
/// between consecutive edges shared with cells j and k, is a vertex of the dual triangle
/// (i, j, k); a triangle is listed once.

#include "dem/analysis/grains.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace pulvis::dem {

struct LocalPacking {
  std::vector<double> density; ///< per grain: V_grain / sum of its spheres' cell volumes; 0 if
                               ///< not computed (a sphere outside the box)
  std::vector<char> interior;  ///< per grain: no cell of it touches a non-periodic side face
};

/// The local packing fraction of the grains whose spheres lie in the box [lower, upper] (along a
/// periodic axis the box must span the period). Cells are clipped by the box's faces.
[[nodiscard]] LocalPacking local_packing(const Grains& g, const Vec3& lower, const Vec3& upper,
                                         const std::array<bool, 3>& periodic);

struct PlanarTessellation {
  std::vector<std::array<double, 2>> offset;   ///< C_i = cell centroid - point [m]
  std::vector<double>                area;     ///< cell area [m^2]; 0 for an empty cell
  std::vector<char>                  boundary; ///< the cell touches a non-periodic edge
  /// Dual triangles (point indices), counter-clockwise after unwrapping; those with a vertex
  /// whose cell touches a non-periodic edge or is empty are left out.
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// The radical tessellation of points (x_i, y_i) with weights R_i^2 in [x0, x1] x [y0, y1],
/// periodic along the flagged axes. Points outside the rectangle along a non-periodic axis are
/// not allowed.
[[nodiscard]] PlanarTessellation planar_tessellation(const std::vector<std::array<double, 2>>& xy,
                                                     const std::vector<double>& radius, double x0,
                                                     double x1, double y0, double y1,
                                                     bool periodic_x, bool periodic_y);

} // namespace pulvis::dem
