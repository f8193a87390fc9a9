#pragma once
/// @file box_packing.hpp
/// @brief Packing density in an axis-aligned box: the exact volume of a sphere clipped by a box.
///
/// The packing density of a box B is phi = sum_p V(p ∩ B) / V_B and its porosity 1 - phi
/// (physics.md §4.2; Nasato et al. 2021 measure the porosity of the layer over the fused part and
/// beside it this way). V(sphere ∩ box) is exact to round-off: the sphere's cross-section at
/// height z is a disk, and the area of a disk clipped by a rectangle has a closed form (four
/// quadrant areas by inclusion–exclusion, each from the primitive of sqrt(rho^2 - x^2)); the
/// integral over z is split where the disk's radius crosses the distance to an edge or a corner
/// of the rectangle, the only points where the area is not smooth, and each piece is integrated by
/// 12-point Gauss–Legendre after the substitution z = a + (b - a)(3u^2 - 2u^3), which makes the
/// (z - z_k)^{3/2} behaviour at those points smooth. A sphere wholly inside, outside, or cut by
/// the box's z faces only takes the closed forms (ball, nothing, spherical caps).
///
/// Clumps count by their union: each sub-sphere's clipped volume is weighted by its grain's
/// V_union / sum V_spheres (Grains::volume_factor); a body wholly inside the box counts exactly
/// its union's volume, one the box cuts counts its sub-spheres' clipped parts at that ratio.

#include "dem/analysis/grains.hpp"

namespace pulvis::dem {

/// Area of the disk of radius rho centred at the origin inside [x0, x1] x [y0, y1].
[[nodiscard]] double disk_rectangle_area(double rho, double x0, double x1, double y0, double y1);

/// Volume of the sphere (centre c, radius r) inside the box [lower, upper].
[[nodiscard]] double sphere_box_volume(const Vec3& c, double r, const Vec3& lower,
                                       const Vec3& upper);

/// Solid volume fraction of the grains in the box [lower, upper].
[[nodiscard]] double box_packing_density(const Grains& g, const Vec3& lower, const Vec3& upper);

} // namespace pulvis::dem
