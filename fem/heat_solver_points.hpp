#pragma once
/// @file heat_solver_points.hpp
/// @brief Between the project's Vec3 and deal.II's Point<dim>: the conversion and the box test
/// the heat solver's mesh builders share (heat_solver.cc, heat_solver_growth.cc). Private to fem/.

#include "base/vec3.hpp"

#include <deal.II/base/point.h>

namespace pulvis::fem::internal {

/// The first dim coordinates of v.
template <int dim> dealii::Point<dim> to_point(const Vec3& v) {
  dealii::Point<dim> p;
  for (unsigned d = 0; d < dim; ++d)
    p[d] = v[static_cast<int>(d)];
  return p;
}

/// Whether p lies in the box [lo, hi] (its first dim coordinates, faces included).
template <int dim> bool inside(const dealii::Point<dim>& p, const Vec3& lo, const Vec3& hi) {
  for (unsigned d = 0; d < dim; ++d)
    if (p[d] < lo[static_cast<int>(d)] || p[d] > hi[static_cast<int>(d)])
      return false;
  return true;
}

} // namespace pulvis::fem::internal
