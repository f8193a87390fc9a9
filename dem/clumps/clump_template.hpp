#pragma once
/// @file clump_template.hpp
/// @brief A multisphere template: overlapping spheres forming one rigid body, and the mass
/// properties of their union.
///
/// A clump (multisphere particle) is a rigid body of overlapping sub-spheres (Favier et al.,
/// Eng. Comput. 16 (1999) 467; Kruggel-Emden et al., Powder Technol. 171 (2007) 157). Its mass,
/// centre of mass and inertia tensor are those of the **union** of the sub-spheres: where spheres
/// overlap the material counts once. Summing the spheres' own properties counts the lenses twice
/// and is wrong by the overlap fraction (Ostanin et al., Comput. Part. Mech. (2023), sec. 3.3).
///
/// The union is integrated exactly where it can be (one sphere; two overlapping spheres, from the
/// spherical-cap formulas), and otherwise on a regular grid of sample points clipped to the
/// bounding box of the spheres, to a stated accuracy (`UnionIntegration`). The result is cached per
/// template: the solver never integrates during a run.

#include "base/vec3.hpp"

#include <array>
#include <string>
#include <vector>

namespace pulvis::dem {

/// A template as a user gives it: sphere centres and radii in any frame and any length unit
/// (SI in scenes). Scaled copies are made by `scaled`.
struct ClumpTemplate {
  std::string         name;   ///< for messages and reports
  std::vector<Vec3>   center; ///< sub-sphere centres [m]
  std::vector<double> radius; ///< sub-sphere radii [m]

  [[nodiscard]] std::size_t size() const { return center.size(); }
};

/// How the union is integrated where no exact formula applies.
struct UnionIntegration {
  /// Target relative accuracy of the volume and of the principal moments. The grid is refined
  /// (sample spacing halved) until two successive refinements agree to this, or `max_cells` is
  /// reached; the reported `relative_error` is the last change (Richardson estimate).
  double tolerance = 1e-3;
  /// Largest number of grid samples along the longest edge of the bounding box.
  int max_cells = 512;
};

/// Mass properties of a union per unit density, in the template's frame.
struct UnionProperties {
  double volume = 0; ///< union volume V [m^3]
  Vec3   centroid;   ///< centre of the union [m]
  /// Principal moments of inertia per unit density, ascending [m^5] (I = rho * principal).
  std::array<double, 3> principal{};
  /// Principal axes (unit, right-handed: axes[2] = axes[0] x axes[1]) in the template frame,
  /// axes[k] belonging to principal[k].
  std::array<Vec3, 3> axes{};
  double              surface_area = 0; ///< area of the union's surface [m^2]
  /// Per sub-sphere: the part of its surface not inside any other sub-sphere [m^2]; these sum to
  /// `surface_area`. Convection and radiation of a clump act on these parts.
  std::vector<double> exposed_area;
  /// Estimated relative error of volume and moments (0 where the formula is exact).
  double relative_error = 0;
  bool   exact          = false; ///< one sphere, or two overlapping spheres

  /// Diameter of the sphere of the same volume [m].
  [[nodiscard]] double equivalent_diameter() const;
};

/// Checks a template and throws InputError naming it and the reason: no spheres, a radius that is
/// not positive and finite, a non-finite centre, or a body that is not connected (a sub-sphere, or
/// a group of them, that overlaps none of the rest: it would not move with the body in reality).
/// `lines`, if given: each sub-sphere's line in its file, named in messages.
void validate_template(const ClumpTemplate& t, const std::vector<int>* lines = nullptr);

/// The union's mass properties (see the file comment for the method).
///
/// The template is validated first. Sub-spheres inside another (d + r_i <= r_j) do not change the
/// union and are set aside. One sphere left: V = 4/3 pi r^3, moments 8/15 pi r^5. Two: with d the
/// distance of the centres, z along c2 - c1 from c1, the radical plane z = h = (d^2 + r1^2 -
/// r2^2) / (2 d) cuts the union into two disjoint slabs of balls, ball 1 for z < h and ball 2 for
/// z > h (the part of ball 1 beyond the plane lies in ball 2 and vice versa). A slab u0 < u < u1 of
/// a ball of radius r about its centre has, with A(u) = pi (r^2 - u^2),
///     int dV = int A du,  int u dV = int u A du,  int u^2 dV = int u^2 A du,
///     int rho^2 dV = int A^2 / (2 pi) du   (rho: distance from the axis),
/// polynomials in u taken in closed form; the union's moments are their sums, shifted to z by
/// the parallel-axis theorem. The moment about the axis is int rho^2 dV, that about any
/// perpendicular axis through the centroid int (z - z_c)^2 dV + 1/2 int rho^2 dV. The volume is
/// then V1 + V2 - V_lens with the lens of the textbook, pi (r1 + r2 - d)^2 (d^2 + 2 d r2 - 3 r2^2
/// + 2 d r1 + 6 r1 r2 - 3 r1^2) / (12 d). Three or more: `union_properties_grid`.
[[nodiscard]] UnionProperties union_properties(const ClumpTemplate&    t,
                                               const UnionIntegration& how = {});

/// The grid integration alone, for any template (also one or two spheres, where
/// `union_properties` uses the exact formulas): the independent check of those formulas.
///
/// Method: the axis along the longest edge of the bounding box is integrated exactly, the other
/// two are sampled at cell centres of spacing h = (longest edge) / n. On each sampled line the
/// chords of the spheres are the intervals c_x -+ sqrt(r^2 - rho^2); their union is formed and
/// int dx, int x dx, int x^2 dx are taken over it in closed form. The integrand of the remaining
/// 2-D sum vanishes like sqrt(distance) at the silhouette of the body, so the sum converges about
/// as h^2 (measured in tests/unit/test_clump_template.cpp). n starts at the larger of 16 and
/// 4 (longest edge) / r_min and doubles (the last level being `max_cells`) until the volume and
/// the three principal moments change by less than `tolerance` (relative); `relative_error` is that
/// last change, `exact` is false. Areas are those of `exposed_areas`.
[[nodiscard]] UnionProperties union_properties_grid(const ClumpTemplate&    t,
                                                    const UnionIntegration& how = {});

/// Per sub-sphere, the area of its surface outside every other sub-sphere [m^2].
///
/// Sphere j cuts from the unit sphere of directions u of sphere i the cap u . n_ij > cos a_ij,
/// n_ij = (c_j - c_i) / d, cos a_ij = (r_i^2 + d^2 - r_j^2) / (2 r_i d) (cos a >= 1: no cut;
/// <= -1: sphere i lies inside j and has no exposed surface; of identical spheres the first keeps
/// the surface). One cap: A_i = 2 pi r_i^2 (1 + cos a), exact. Several: A_i = r_i^2 int_{-1}^{1}
/// g(t) dt over t = cos(theta) about an axis, g the azimuthal length of the ring at t outside all
/// caps, from the closed-form arcs phi_j -+ acos((cos a_j - t t_j) / (sin(theta) sin(theta_j))).
/// g is smooth between the break points where a ring touches a cap (t = cos(theta_j -+ a_j)) or
/// passes through a point where two cap circles cross; [-1, 1] is split there and each piece
/// integrated by Gauss-Legendre after t = (a+b)/2 - (b-a)/2 cos(s), which removes the square-root
/// behaviour at the ends. The result is accurate to round-off (better than 1e-10 relative).
[[nodiscard]] std::vector<double> exposed_areas(const ClumpTemplate& t);

/// Sets `u.principal` (ascending) and `u.axes` (unit, right-handed; each axis signed so that its
/// largest component is positive, which makes the frame reproducible) from the inertia tensor per
/// unit density about the centroid, row-major and symmetric, with
/// Eigen::SelfAdjointEigenSolver.
void set_principal_axes(UnionProperties& u, const std::array<std::array<double, 3>, 3>& inertia);

/// The inertia tensor per unit density about the centroid in the template frame,
/// sum_k principal[k] axes[k] axes[k]^T [m^5].
[[nodiscard]] std::array<std::array<double, 3>, 3> inertia_tensor(const UnionProperties& u);

/// Shape descriptors from the extents of the union along its principal axes: L >= I >= S are the
/// lengths of the union's bounding box in its principal frame (Zingg 1935; Blott & Pye,
/// Sedimentology 55 (2008) 31).
struct ShapeDescriptors {
  double length = 0, width = 0, thickness = 0; ///< L, I, S [m]
  double elongation = 0;                       ///< I / L (1 for a sphere)
  double flatness   = 0;                       ///< S / I
  double aspect     = 0;                       ///< S / L
  double sphericity = 0; ///< Wadell: pi^(1/3) (6 V)^(2/3) / A (1 for a sphere)
};
[[nodiscard]] ShapeDescriptors shape_descriptors(const ClumpTemplate& t, const UnionProperties& u);

/// The descriptors of any body from its three extents (any order), volume and surface area: the
/// one place of the definitions above, also for target shapes that are not clumps.
[[nodiscard]] ShapeDescriptors shape_descriptors(std::array<double, 3> extents, double volume,
                                                 double surface_area);

/// The template moved to its centroid and rotated into its principal frame (axes become x, y, z),
/// the frame in which a body stores its sub-spheres.
[[nodiscard]] ClumpTemplate to_principal_frame(const ClumpTemplate& t, const UnionProperties& u);

/// The template scaled by `factor` about the origin (lengths times factor).
[[nodiscard]] ClumpTemplate scaled(const ClumpTemplate& t, double factor);

/// Scale properties: volume ~ s^3, moments ~ s^5, areas ~ s^2, centroid ~ s.
[[nodiscard]] UnionProperties scaled(const UnionProperties& u, double factor);

} // namespace pulvis::dem
