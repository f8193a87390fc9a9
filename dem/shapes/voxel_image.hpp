#pragma once
/// @file voxel_image.hpp
/// @brief A boolean voxel image of a particle shape, and the voxelisation of a closed triangle
/// surface, of an ellipsoid and of a superquadric.
///
/// The image is a regular grid of nx x ny x nz cubic voxels of edge h; voxel (i, j, k) is the cube
/// [o + (i, j, k) h, o + (i + 1, j + 1, k + 1) h] with o the lower corner `origin`, and it is
/// inside the shape when its centre o + (i + 1/2, j + 1/2, k + 1/2) h is. Voxels are numbered x
/// fastest.
///
/// Resolution, as in CLUMP (Angelidakis et al., SoftwareX 15 (2021) 100735; the parameter `div`
/// of its voxeliser): h = (shortest edge of the shape's axis-aligned bounding box) / divisions,
/// default 50. The grid covers the bounding box with one empty layer of voxels around it, centred
/// on the box, so that every boundary voxel is outside and the distance transform sees the shape
/// surrounded by background. For a shape symmetric about the box centre (the superquadric) the
/// number of voxels along each axis is made odd, so that a voxel centre lies at the centre of
/// symmetry, where the largest inscribed sphere is centred (with an even number the best centre
/// available is sqrt(3)/2 voxel off, and the first sphere loses as much radius). A mesh keeps the
/// box edges half a voxel from the voxel centres instead (a cube of m voxels voxelises exactly).
///
/// Triangle surface (`voxelize_mesh`): ray parity along z. For each column (i, j) the vertical
/// line through the column centre is intersected with every triangle whose projection on the
/// x-y plane contains it; a voxel centre is inside when an odd number of crossings lies below it.
/// A line through a shared edge or vertex must count one crossing, not two or none: the point-in-
/// triangle test uses the top-left fill rule on the projected, counter-clockwise triangle, with
/// the edge function of each edge evaluated from its lower-numbered vertex (so the two triangles
/// of an edge see exactly opposite values and exactly one of them takes a point on it). Triangles
/// whose projection has zero area (vertical faces) are never crossed. The surface must be closed
/// (`open_edge_count` == 0), otherwise parity has no meaning; `voxelize_stl` refuses an open one.
///
/// Superquadric (`voxelize_superquadric`), Barr's inside-outside function (A. H. Barr, IEEE
/// Comput. Graph. Appl. 1 (1981) 11; Jaklic, Leonardis & Solina, Segmentation and Recovery of
/// Superquadrics, Kluwer 2000, ch. 2):
///
///   F(x, y, z) = ( |x/a|^(2/e2) + |y/b|^(2/e2) )^(e2/e1) + |z/c|^(2/e1)  <=  1
///
/// with semi-axes a, b, c along x, y, z, e1 the north-south (z) and e2 the east-west (x-y)
/// exponent: e1 = e2 = 1 is the ellipsoid, e -> 0 the box, e = 2 the octahedron-like diamond.
/// Exponents are accepted in [0.1, 2] (convex shapes).

#include "base/vec3.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pulvis::dem {

class MeshGeometry;

/// A boolean voxel image (see the file comment for the geometry).
struct VoxelImage {
  int                       nx = 0, ny = 0, nz = 0;
  double                    h = 0;  ///< voxel edge [m]
  Vec3                      origin; ///< lower corner of voxel (0, 0, 0) [m]
  std::vector<std::uint8_t> inside; ///< 1 inside, 0 outside; x fastest

  VoxelImage() = default;
  VoxelImage(int ax, int ay, int az, double edge, Vec3 lower);

  [[nodiscard]] std::size_t size() const { return inside.size(); }
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * std::size_t(k));
  }
  [[nodiscard]] Vec3 center(int i, int j, int k) const {
    return origin + Vec3{(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
  }
  /// Centre of voxel number n.
  [[nodiscard]] Vec3        center(std::size_t n) const;
  [[nodiscard]] std::size_t count() const; ///< voxels inside
  [[nodiscard]] double      volume() const { return double(count()) * h * h * h; }
};

/// Resolution limits: divisions along the shortest edge, and voxels in all.
inline constexpr int         kMinDivisions = 5;
inline constexpr int         kMaxDivisions = 1000;
inline constexpr std::size_t kMaxVoxels    = 40'000'000;

/// An empty image covering the box [lower, upper] at `divisions` voxels along its shortest edge,
/// with one empty layer around it (see the file comment). Throws InputError, with `what` naming
/// the shape, for divisions outside [kMinDivisions, kMaxDivisions], a degenerate box, or more than
/// kMaxVoxels voxels.
/// `centre_voxel`: odd counts, a voxel centred at the box centre (file comment).
[[nodiscard]] VoxelImage empty_image(const Vec3& lower, const Vec3& upper, int divisions,
                                     const std::string& what, bool centre_voxel = false);

/// Number of edges of the mesh not shared by exactly two triangles (0 for a closed surface).
[[nodiscard]] std::size_t open_edge_count(const MeshGeometry& mesh);

/// Throws InputError naming `path` and the number of open edges unless open_edge_count(mesh) == 0.
void require_closed(const MeshGeometry& mesh, const std::string& path);

/// The inside of a closed triangle surface by ray parity along z (file comment). The mesh is not
/// checked for closure here; `voxelize_stl` does.
[[nodiscard]] VoxelImage voxelize_mesh(const MeshGeometry& mesh, int divisions = 50);

/// Reads an STL file (MeshGeometry::from_stl, coordinates times `scale`), refuses a surface that is
/// not closed (InputError naming the file and the number of open edges) and voxelises it.
[[nodiscard]] VoxelImage voxelize_stl(const std::string& path, double scale = 1,
                                      int divisions = 50);

/// A superquadric centred at the origin with its axes along x, y, z (file comment).
struct Superquadric {
  double a = 1, b = 1, c = 1; ///< semi-axes along x, y, z [m]
  double e1 = 1, e2 = 1;      ///< north-south and east-west shape exponents

  /// Throws InputError for a semi-axis that is not positive and finite or an exponent outside
  /// [0.1, 2].
  void validate() const;
  /// F(x, y, z) <= 1.
  [[nodiscard]] bool inside(const Vec3& p) const;
  /// V = 2 a b c e1 e2 B(e1/2 + 1, e1) B(e2/2, e2/2) (Jaklic et al. 2000, sec. 2.5), B the beta
  /// function; 4/3 pi a b c for the ellipsoid.
  [[nodiscard]] double volume() const;
  /// The second moments (integral of x^2, y^2, z^2 over the body) [m^5]:
  ///   int x^2 = a^2 K,  int y^2 = b^2 K,  K = a b c e1 e2 B(3 e2/2, e2/2) B(e1/2, 2 e1 + 1) / 2,
  ///   int z^2 = 2 a b c^3 e1 e2 B(e2/2, e2/2 + 1) B(3 e1/2, e1 + 1)
  /// (Jaklic et al. 2000, sec. 2.5; V/5 times a^2, b^2, c^2 for the ellipsoid).
  [[nodiscard]] std::array<double, 3> second_moments() const;
  /// Surface area [m^2] (no closed form): the area of the triangulated parametric surface
  /// x = a cos^e1(eta) cos^e2(w), y = b cos^e1(eta) sin^e2(w), z = c sin^e1(eta) (signed powers),
  /// with n x n parameter cells per octant; the error falls as 1/n^2 (below 1e-5 at the default).
  [[nodiscard]] double surface_area(int n = 400) const;
  /// The same shape with lengths times `factor`.
  [[nodiscard]] Superquadric scaled(double factor) const;
};

/// The image of a superquadric (an ellipsoid when e1 = e2 = 1) at `divisions` voxels along its
/// shortest axis 2 min(a, b, c).
[[nodiscard]] VoxelImage voxelize_superquadric(const Superquadric& s, int divisions = 50);

} // namespace pulvis::dem
