/// \file
/// Ground truth of METHOD §4: the Laplace-Beltrami operator of an ambient function
/// restricted to an implicit surface, and the surface quantities at projected points.
#ifndef DLAP_GROUND_TRUTH_H
#define DLAP_GROUND_TRUTH_H

#include <dlap/shapes/ambient_functions.h>
#include <dlap/shapes/implicit_shapes.h>

#include <Eigen/Core>

namespace dlap {

/// §4: `Delta_S u = Delta u - n^T (Hess u) n - 2H (grad u · n)` at a point p of the
/// surface F = 0 (n = grad F / |grad F|, H = shape.mean_curvature(p)). Sign: the
/// analyst's (unit sphere: Delta_S z = -2z). p must lie on the surface (e.g. p = xi(x));
/// off the surface the formula is that of the level set of F through p.
inline double laplace_beltrami(const Implicit_shape& shape, const Ambient_function& u,
                               const Eigen::Vector3d& p_on_surface) {
  const Eigen::Vector3d n = shape.normal(p_on_surface);
  const Eigen::Matrix3d hu = u.hessian(p_on_surface);
  return hu.trace() - n.dot(hu * n) - 2.0 * shape.mean_curvature(p_on_surface) * u.gradient(p_on_surface).dot(n);
}

/// The same, with the surface point given by the projection: laplace_beltrami(shape, u, shape.project(x)).
inline double laplace_beltrami_at_projection(const Implicit_shape& shape, const Ambient_function& u,
                                             const Eigen::Vector3d& x) {
  return laplace_beltrami(shape, u, shape.project(x));
}

}  // namespace dlap

#endif
