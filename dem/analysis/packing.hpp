#pragma once
/// @file packing.hpp
/// @brief Packing density of a spread layer along the spreading direction.
///
/// The layer is the slab z0 <= z <= z0 + height over the domain's width; along x it is cut into
/// bins. The packing density of a bin is the solid volume inside it over the bin's volume; each
/// sphere's volume is clipped exactly to the slab (two spherical caps, V_cap = pi h^2 (3R - h) / 3)
/// and counted in the bin of its centre.
///
/// Clumps: their sub-spheres overlap, so each sub-sphere's clipped volume is weighted by its
/// template's V_union / sum V_spheres (`volume_factor`, per particle; 1 for a free sphere). A body
/// wholly inside the slab then counts exactly its union volume; a body the slab's faces cut counts
/// its sub-spheres' clipped parts at that ratio (the lenses are assumed spread evenly).

#include "dem/clumps/bodies.hpp"
#include "dem/clumps/clump_shape.hpp"
#include "dem/particles/particles.hpp"

#include <vector>

namespace pulvis::dem {

struct PackingProfile {
  std::vector<double> x;        ///< bin centres [m]
  std::vector<double> density;  ///< solid volume fraction per bin
  double              mean = 0; ///< over the whole profile
};

/// Bins of [x0, x1) of a layer of the given height above z0, width `width` (the domain's, in y).
[[nodiscard]] PackingProfile packing_profile(const ParticleStore& p, double x0, double x1, int bins,
                                             double z0, double height, double width,
                                             const std::vector<double>& volume_factor = {});

/// packing_profile's volume_factor for clumps: each sub-sphere's V_union / sum V_spheres of its
/// body's template, so that a body's lenses count once (empty without clumps).
[[nodiscard]] std::vector<double> clump_volume_factors(const ParticleStore&           p,
                                                       const BodyStore&               bodies,
                                                       const std::vector<ClumpShape>& shapes);

/// Volume of a sphere (centre height zc, radius r) between the planes z = a and z = b > a.
[[nodiscard]] double sphere_slab_volume(double zc, double r, double a, double b);

} // namespace pulvis::dem
