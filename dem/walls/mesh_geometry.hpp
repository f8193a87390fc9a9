#pragma once
/// @file mesh_geometry.hpp
/// @brief A rigid triangle-mesh wall (read from STL) and sphere contacts with it.
///
/// A sphere touches a mesh on faces, edges and vertices. Each touching triangle yields its closest
/// point, which lies in the triangle's interior (face contact), on an edge, or at a vertex. A
/// sphere resting on a flat triangulated floor must feel exactly one contact, wherever it sits
/// relative to the triangulation: contacts whose closest point is shared by several triangles (an
/// edge or a vertex) are reported once, and an edge or vertex contact is dropped when a face
/// contact of an adjacent triangle with the same closest point exists (no double counting on
/// shared edges). The result equals the analytic plane for any flat triangulation.
///
/// Precisely: the closest points of the triangles within r of the centre are taken nearest
/// first and grouped, a point within 1e-5 r of a group's first point joining that group (the
/// same contact reached through several triangles, or found again after round-off). A group is a
/// contact unless its point lies on another touching triangle whose own closest point is
/// elsewhere: that triangle is then nearer (its closest point is unique), and the group's point
/// is the shadow of its contact. Since the distance restricted to one triangle is convex, the
/// contacts are the local minima of the distance over the mesh: one on a flat or convex surface,
/// one per face in a concave crease. A group with a point in a face interior takes the face's
/// plane as the contact plane, exactly as PlaneGeometry does (a point found on an edge or vertex
/// would tilt the normal by its round-off divided by the distance). The test is geometric, so it
/// needs no adjacency and also holds for meshes whose coincident vertices were not merged. With
/// the 1e-5 r tolerance a shadow is at least 5e-11 r nearer, far above round-off even for
/// triangles 1e5 r large; two true contacts closer than that only occur in a concave crease that
/// is flat to within 1e-5 rad, which then acts as flat.
///
/// The mesh is a surface, not a solid: a centre that crossed it is pushed to the side it is on.
///
/// Triangles are found through a uniform grid over the mesh's bounding box, built once: the cell
/// size is about the mean triangle extent (enlarged so that there are at most a few cells per
/// triangle), and every triangle is listed in each cell its bounding box overlaps. A query visits
/// the cells overlapping the sphere's bounding box, and handles a triangle listed in several of
/// them only in the first one (the cell at the larger of the two boxes' lower corners).
///
/// STL input (from_stl): binary when the size is 84 + 50 n for the n triangles its header
/// declares (a binary header may begin with "solid" too), else ASCII. Corners closer than 1e-8
/// of the bounding-box diagonal (in every coordinate) become one vertex, triangles whose area is
/// below 1e-10 of their longest edge squared after merging are dropped, unused vertices removed.

#include "dem/walls/wall_contact.hpp"

#include "base/vec3.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pulvis::dem {

class MeshGeometry {
public:
  MeshGeometry() = default;
  /// From vertices and triangles (indices into vertices), body frame.
  MeshGeometry(std::vector<Vec3> vertices, std::vector<std::array<std::uint32_t, 3>> triangles);

  /// Reads an STL file, binary or ASCII (detected from the content), scales every coordinate by
  /// `scale` and then adds `offset`. Vertices shared by triangles are merged. Throws InputError
  /// naming the file on unreadable or malformed input.
  static MeshGeometry from_stl(const std::string& path, double scale = 1.0, Vec3 offset = {});

  /// Contacts of the sphere (centre c, radius r, body frame) with the mesh, de-duplicated as
  /// described above; writes at most `max_out` to out and returns the count.
  int contacts(const Vec3& c, double r, WallContact* out, int max_out) const;

  [[nodiscard]] const std::vector<Vec3>& vertices() const { return vertices_; }
  [[nodiscard]] const std::vector<std::array<std::uint32_t, 3>>& triangles() const {
    return triangles_;
  }
  [[nodiscard]] Vec3 lower() const { return lower_; }
  [[nodiscard]] Vec3 upper() const { return upper_; }

private:
  std::vector<Vec3>                         vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  Vec3                                      lower_, upper_;
  /// Builds the grid below (constructor).
  void build_grid();
  /// Grid cell containing point p, clamped to the grid.
  [[nodiscard]] std::array<int, 3> cell_of(const Vec3& p) const;

  // Acceleration structure over triangles (uniform grid in the body frame), built once: the
  // triangles listed in cell k are cell_tris_[cell_start_[k] .. cell_start_[k + 1]), cells
  // numbered x fastest.
  std::array<int, 3>         grid_n_{1, 1, 1};
  Vec3                       grid_h_{1, 1, 1};
  std::vector<std::uint32_t> cell_start_, cell_tris_;
};

} // namespace pulvis::dem
