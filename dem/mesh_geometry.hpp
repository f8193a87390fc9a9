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

#include "base/vec3.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pulvis::dem {

struct WallContact;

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
  // Acceleration structure over triangles (uniform grid in the body frame), built once.
  std::array<int, 3>                        grid_n_{1, 1, 1};
  Vec3                                      grid_h_{1, 1, 1};
  std::vector<std::uint32_t>                cell_start_, cell_tris_;
};

} // namespace pulvis::dem
