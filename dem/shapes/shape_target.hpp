#pragma once
/// @file shape_target.hpp
/// @brief The mass properties of a target shape (what a multisphere template should match):
/// exactly for a superquadric and a closed triangle surface, approximately for a voxel image.
///
/// Per unit density, about the centroid: volume V, second-moment tensor S = int r r^T dV, inertia
/// tensor I = tr(S) 1 - S, its eigenvalues (principal moments, ascending) and eigenvectors (axes),
/// and the extents of the shape along those axes sorted into L >= I >= S (Zingg 1935; Blott & Pye,
/// Sedimentology 55 (2008) 31), the same definitions `shape_descriptors` applies to a union.
///
/// - Superquadric: V and S from the beta-function formulas (voxel_image.hpp), the surface area
///   from the triangulated parametric surface, extents 2a, 2b, 2c.
/// - Closed triangle surface: the divergence theorem over the signed tetrahedra (0, p0, p1, p2) of
///   the outward-wound triangles (F. Tonon, J. Math. Stat. 1 (2005) 8): a tetrahedron of
///   determinant D = p0 . (p1 x p2) has volume D/6, first moment D/24 (p0 + p1 + p2) and second
///   moment D/120 (sum_k p_k p_k^T + s s^T) with s = p0 + p1 + p2; the area is the sum of the
///   triangle areas, the extents those of the vertices. A surface wound inwards throughout gives a
///   negative volume and is turned round; one whose triangles are wound inconsistently (a directed
///   edge used twice) has no defined orientation, and `target_of_mesh` returns nothing.
/// - Voxel image: every inside voxel as a cube of edge h (int x^2 over it: h^3 (x_c^2 + h^2/12));
///   no surface area (a staircase overestimates it by up to half), extents from the voxel cubes.

#include "dem/clumps/clump_template.hpp"

#include "base/vec3.hpp"

#include <array>
#include <limits>
#include <optional>
#include <string>

namespace pulvis::dem {

class MeshGeometry;
struct Superquadric;
struct VoxelImage;

struct ShapeTarget {
  std::string           method; ///< how the properties were obtained, for reports
  double                volume       = 0;
  double                surface_area = std::numeric_limits<double>::quiet_NaN(); ///< NaN: unknown
  Vec3                  centroid;
  std::array<double, 3> principal{}; ///< principal moments per unit density, ascending [m^5]
  std::array<Vec3, 3>   axes{};      ///< unit principal axes, right-handed
  std::array<double, 3> extents{};   ///< L >= I >= S along the principal axes [m]

  /// L, I, S, elongation I/L, flatness S/I, aspect S/L and (where the area is known) Wadell's
  /// sphericity, as `shape_descriptors` gives them for a union.
  [[nodiscard]] ShapeDescriptors descriptors() const;
  [[nodiscard]] double           equivalent_diameter() const;
};

/// The target with lengths times `factor` (volume ~ f^3, area ~ f^2, moments ~ f^5).
[[nodiscard]] ShapeTarget scaled(const ShapeTarget& t, double factor);

[[nodiscard]] ShapeTarget                target_of_superquadric(const Superquadric& s);
[[nodiscard]] std::optional<ShapeTarget> target_of_mesh(const MeshGeometry& mesh);
[[nodiscard]] ShapeTarget                target_of_image(const VoxelImage& img);

} // namespace pulvis::dem
