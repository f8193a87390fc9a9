#pragma once
/// @file euclidean_clump.hpp
/// @brief The Euclidean-distance-transform multisphere generator of CLUMP (Angelidakis, Nadimi,
/// Otsubo & Utili, SoftwareX 15 (2021) 100735, "Euclidean 3D"), the exact 3-D distance transform
/// it needs, and the comparison of a generated template with its target shape.
///
/// Distance transform (Felzenszwalb & Huttenlocher, Theory Comput. 8 (2012) 415): the squared
/// Euclidean distance from each voxel centre to the nearest background voxel centre,
///
///   D(p) = min_{q background} |p - q|^2     (voxel units; 0 on the background),
///
/// is separable: D = T_z T_y T_x f with f = 0 on the background and +inf inside, and the 1-D
/// transform T g(p) = min_q ((p - q)^2 + g(q)) is the lower envelope of the parabolas rooted at the
/// finite samples, found in O(n) (the parabolas of q and v cross at
/// s = ((g(q) + q^2) - (g(v) + v^2)) / (2 q - 2 v)). Inputs are integers and the envelope only
/// selects which integer (p - q)^2 + g(q) is taken, so D is exact. This is MATLAB's bwdist(~img)
/// squared, the transform CLUMP uses; with no background voxel at all D is +inf.
///
/// Generator (CLUMP's GenerateClump_Euclidean_3D): with R the inside voxels still uncovered,
///   1. r_k = max_p sqrt(D_R(p)); among the voxels reaching it take the one farthest from the
///      centroid of the whole image (ties then in voxel order, x fastest);
///   2. the sphere: centre at that voxel's centre, radius rho_k = min(r_k h, rho_max), with
///      rho_max = r_max_ratio r_1 h (r_max_ratio < 1 is CLUMP's "Extended Euclidean" variant,
///      which caps the spheres at that fraction of the largest inscribed one);
///   3. remove from R the voxels whose centres lie within (1 - overlap) rho_k of the centre, so
///      that later spheres overlap this one by up to overlap x rho_k;
///   4. repeat until N spheres, rho_k < r_min, or R is empty.
/// r_k h is the distance to the nearest outside voxel centre. Over all directions the nearest one
/// lies just beyond a curved surface, so r_k h is close to the true inscribed radius there; next to
/// a flat face aligned with the grid it is half a voxel too large.
///
/// The spheres are inscribed: their union lies inside the shape (to a voxel) and fills it only
/// partly, better as N and the overlap grow. For an ellipsoid of axes 2 : 1.4 : 1 at 50 divisions
/// and overlap 0.6 the union holds 59 %, 74 % and 84 % of the volume with N = 3, 10, 40
/// (tests/unit/test_clump_generator.cpp). A template meant to carry a given mass is scaled
/// afterwards (`pulvis clump --diameter`).
///
/// The result is a template in the image's frame (the target's frame: for a superquadric, centred
/// at the origin with its axes along x, y, z). `match_target` compares its union (union_properties)
/// with the target: volume, surface area, principal moments, shape descriptors.

#include "dem/clumps/clump_template.hpp"
#include "dem/shapes/shape_target.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pulvis::dem {

struct VoxelImage;

/// D for a foreground mask of nx x ny x nz voxels, x fastest (file comment).
[[nodiscard]] std::vector<double>
squared_distance_transform(const std::vector<std::uint8_t>& inside, int nx, int ny, int nz);

/// The generator's parameters (CLUMP's N, rMin, overlap, rMax_ratio).
struct EuclideanClumpOptions {
  int    spheres     = 10;  ///< N, at most this many sub-spheres, >= 1
  double min_radius  = 0;   ///< r_min [m], stop before a sphere smaller than this; >= 0
  double overlap     = 0.6; ///< in [0, 1): fraction of each radius later spheres may overlap
  double r_max_ratio = 1;   ///< in (0, 1]: cap on the radii relative to the largest inscribed

  /// Throws InputError naming the parameter and its range.
  void validate() const;
};

/// A generated template and why the generation stopped.
struct EuclideanClump {
  ClumpTemplate clump;
  std::string   stop_reason; ///< "N spheres", "r_min reached" or "shape fully covered"
};

/// The generator (file comment). Throws InputError for invalid options or an image with no
/// inside voxel.
[[nodiscard]] EuclideanClump euclidean_clump(const VoxelImage&            img,
                                             const EuclideanClumpOptions& options,
                                             const std::string&           name = "clump");

/// A template against its target: the union's properties and (clump - target) / target.
struct ClumpMatch {
  UnionProperties       clump;        ///< of the union of the sub-spheres
  ShapeDescriptors      clump_shape;  ///< of the union
  ShapeTarget           target;       ///< what it should match
  ShapeDescriptors      target_shape; ///< of the target
  double                volume_difference = 0;
  double                area_difference   = 0; ///< NaN where the target's area is unknown
  std::array<double, 3> moment_difference{};   ///< per principal moment, ascending
};

[[nodiscard]] ClumpMatch match_target(const ClumpTemplate& t, const ShapeTarget& target,
                                      const UnionIntegration& how = {});

/// Scales a template and its match by `factor` (all lengths; the differences are unchanged).
void scale_match(ClumpTemplate& t, ClumpMatch& m, double factor);

} // namespace pulvis::dem
