#pragma once
/// @file anisotropy.hpp
/// @brief Local structural anisotropy Q_k of Rieser, Goodrich, Liu & Durian, PRL 116, 088001
/// (2016), on a planar layer, and the moments of its distribution.
///
/// Each particle's field C_i = c_i - r_i points from its centre r_i to its cell's centroid c_i,
/// towards free volume. On each triangle k of the dual triangulation C is taken linear between
/// its three vertices; its divergence there, times the triangle's area A_k, is
///   A_k (div C)_k = 1/2 sum_{i=1..3} [C_i^x (y_{i+1} - y_{i+2}) + C_i^y (x_{i+2} - x_{i+1})]
/// (vertices counter-clockwise, indices cyclic), and
///   Q_k = A_k (div C)_k / <A>,
/// <A> the mean triangle area (physics.md §4.1). The divergence is exact for a linear field, and
/// over a periodic triangulation sum_k Q_k = 0 (the edge fluxes cancel in pairs). Q_k > 0 marks
/// over-packed regions, Q_k < 0 under-packed ones; the standard deviation and skewness of {Q_k}
/// measure how heterogeneous the packing is.

#include <array>
#include <cstdint>
#include <vector>

namespace pulvis::dem {

/// Q_k of each triangle. Vertex positions along a periodic axis (period > 0) are unwrapped to
/// the image nearest to the triangle's first vertex.
[[nodiscard]] std::vector<double> q_values(const std::vector<std::array<double, 2>>&        xy,
                                           const std::vector<std::array<double, 2>>&        field,
                                           const std::vector<std::array<std::uint32_t, 3>>& tri,
                                           const std::array<double, 2>&                     period);

/// Area, centroid and vertices of each triangle (unwrapped as in q_values).
struct TriangleGeometry {
  std::vector<double>                               area;
  std::vector<std::array<double, 2>>                centroid;
  std::vector<std::array<std::array<double, 2>, 3>> vertices;
};
[[nodiscard]] TriangleGeometry
triangle_geometry(const std::vector<std::array<double, 2>>&        xy,
                  const std::vector<std::array<std::uint32_t, 3>>& tri,
                  const std::array<double, 2>&                     period);

/// Mean, standard deviation (population, 1/n) and skewness (g1 = m3 / m2^{3/2}) of values, and
/// their sum.
struct Moments {
  double      mean = 0, std = 0, skewness = 0, sum = 0;
  std::size_t count = 0;
};
[[nodiscard]] Moments moments(const std::vector<double>& v);

} // namespace pulvis::dem
