/// \file
/// Functions on surfels as Eigen vectors: entry i belongs to face i of the digital surface
/// (= surfel i, the order of make_digital_surface). These are the inputs and the ground truth
/// of the operators of METHOD §5–§6:
///  - centroid_coordinates: the centroids ṡ (n x 3);
///  - ambient_on_surfels:   u(ṡ), an ambient function sampled at the centroids (real data);
///  - tube_extension:       ũ(s) = u(ξ(ṡ)), the article's tube extension (METHOD §4);
///  - true_laplace_beltrami: Δ_S u at ξ(ṡ) (METHOD §4), the value L_h ũ should converge to.
///
/// Sign convention: the analyst's (unit sphere: Δ_S z = -2 z). All functions evaluate the
/// surfels in parallel with TBB; Ambient_function and Implicit_shape are thread-safe.
#ifndef DLAP_SURFACE_FUNCTIONS_H
#define DLAP_SURFACE_FUNCTIONS_H

#include "dlap/support/parallel.h"

#include <Eigen/Core>

#include "dlap/shapes/ambient_functions.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/shapes/ground_truth.h"
#include "dlap/shapes/implicit_shapes.h"

namespace dlap {

namespace internal {

/// Calls `visit(i, ṡ_i)` for every surfel i, in parallel.
template <class Visit>
void for_each_centroid(const Digital_surface& surface, Visit&& visit) {
  const auto centroids = surface.centroid_map();
  const std::size_t n = surface.number_of_surfels();
  internal::parallel_for_ranges(n, 256, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t i = r_begin; i != r_end; ++i) {
      const Point_3& c = centroids[Face_index(Surface_mesh::size_type(i))];
      visit(Eigen::Index(i), Eigen::Vector3d(c.x(), c.y(), c.z()));
    }
  });
}

}  // namespace internal

/// The surfel centroids ṡ_i = h (z + σ e_i / 2) as the rows of an n x 3 matrix: the
/// embedding x that the operators are applied to for Ĥ (mean_curvature.h).
inline Eigen::MatrixXd centroid_coordinates(const Digital_surface& surface) {
  Eigen::MatrixXd x(Eigen::Index(surface.number_of_surfels()), 3);
  internal::for_each_centroid(surface, [&](Eigen::Index i, const Eigen::Vector3d& c) { x.row(i) = c.transpose(); });
  return x;
}

/// u(ṡ_i): the ambient function at the centroids (the only choice when the surface is unknown).
inline Eigen::VectorXd ambient_on_surfels(const Digital_surface& surface, const Ambient_function& u) {
  Eigen::VectorXd f(Eigen::Index(surface.number_of_surfels()));
  internal::for_each_centroid(surface, [&](Eigen::Index i, const Eigen::Vector3d& c) { f[i] = u.value(c); });
  return f;
}

/// METHOD §4 tube extension ũ(s_i) = u(ξ(ṡ_i)), ξ = shape.project.
inline Eigen::VectorXd tube_extension(const Digital_surface& surface, const Implicit_shape& shape,
                                      const Ambient_function& u) {
  Eigen::VectorXd f(Eigen::Index(surface.number_of_surfels()));
  internal::for_each_centroid(surface, [&](Eigen::Index i, const Eigen::Vector3d& c) { f[i] = u.value(shape.project(c)); });
  return f;
}

/// METHOD §4 ground truth (Δ_S u)(ξ(ṡ_i)) (laplace_beltrami of ground_truth.h).
inline Eigen::VectorXd true_laplace_beltrami(const Digital_surface& surface, const Implicit_shape& shape,
                                             const Ambient_function& u) {
  Eigen::VectorXd f(Eigen::Index(surface.number_of_surfels()));
  internal::for_each_centroid(surface, [&](Eigen::Index i, const Eigen::Vector3d& c) {
    f[i] = laplace_beltrami(shape, u, shape.project(c));
  });
  return f;
}

}  // namespace dlap

#endif
