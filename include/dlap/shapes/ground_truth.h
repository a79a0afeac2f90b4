/// \file
/// Ground truth of METHOD §4: the Laplace-Beltrami operator of an ambient function
/// restricted to an implicit surface, and the surface quantities at projected points; the
/// spectrum of the unit sphere and of the Gaussian-kernel operator that L_h discretises.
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

/// The degree l of the index-th eigenvalue (from 0, in increasing |λ|) of the Laplace–Beltrami
/// operator of the unit sphere: 0; 1 1 1; 2 (x5); ... Its eigenvalue is -l(l + 1).
int unit_sphere_eigenvalue_degree(int index);

/// The eigenvalue of degree l of the continuous Gaussian-kernel operator that L_h discretises,
/// (L_t f)(x) = 1/(4πt²) ∫_S exp(-|x - y|² / 4t) (f(y) - f(x)) dy, on the unit sphere. By the
/// Funk–Hecke formula (|x - y|² = 2 - 2s, s = cos θ) with s = 1 - 2tu:
///   λ_l(t) = 1/t ∫_0^{1/t} e^{-u} (P_l(1 - 2tu) - 1) du
/// (l = 1: -2 (1 - e^{-1/t} (1 + 1/t)); to first order in t, -l(l+1) + (t/2) l(l+1) (l(l+1) - 2)).
/// It separates the kernel's bias (λ_l(t) + l(l+1)) from the discretisation error (λ - λ_l(t)).
/// Simpson's rule on 4000 intervals; t > 0 (unit sphere: t in units of radius²).
double unit_sphere_gaussian_kernel_eigenvalue(int l, double t);

}  // namespace dlap

#endif
