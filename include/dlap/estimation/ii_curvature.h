/// \file
/// Integral Invariant principal curvatures and directions (Coeurjolly, Lachaud, Levallois,
/// "Multigrid convergent principal curvature estimators in digital geometry", CVIU 2014), from
/// the same ball X_R(s) and covariance J as the II normals and Ĥ_II of normal_estimation.h
/// (METHOD §3).
///
/// With λ1 >= λ2 >= λ3 the eigenvalues of J = h^3 Σ (h z - b)(h z - b)^T (continuous units:
/// h^5 times the covariance in voxel units), and the tangent eigenvectors v1, v2 of λ1, λ2:
///
///     k1 = 6 / (π R^6) (λ2 - 3 λ1) + 8 / (5 R),   direction v1,
///     k2 = 6 / (π R^6) (λ1 - 3 λ2) + 8 / (5 R),   direction v2,
///
/// so k1 <= k2 (k2 - k1 = 24 (λ1 - λ2) / (π R^6)): the ball spreads farthest along the flattest
/// direction. Both are positive on a sphere (inside to the inside of the ball); on a plane
/// λ1 = λ2 = 2π R^5 / 15 gives 0. Error O(h^(1/3)) with R = k h^(1/3).
/// The eigenvector of λ3 is the II normal (oriented as in estimate_ii_normals).
#ifndef DLAP_II_CURVATURE_H
#define DLAP_II_CURVATURE_H

#include "dlap/estimation/normal_estimation.h"

namespace dlap {

namespace internal {

struct II_principal {
  double k1 = 0, k2 = 0;
  Eigen::Vector3d d1 = Eigen::Vector3d::Zero(), d2 = Eigen::Vector3d::Zero();
  bool fallback = false;
};

// k1, k2 and directions from a covariance in voxel units (file comment).
inline II_principal ii_principal_from_covariance(const Eigen::Matrix3d& J_voxels, double h, double R) {
  II_principal p;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(J_voxels);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) {
    p.fallback = true;
    return p;
  }
  const double scale = std::pow(h, 5);
  const double l1 = scale * solver.eigenvalues()[2], l2 = scale * solver.eigenvalues()[1];  // ascending order
  const double c = 6.0 / (M_PI * std::pow(R, 6)), d = 8.0 / (5.0 * R);
  p.k1 = c * (l2 - 3.0 * l1) + d;
  p.k2 = c * (l1 - 3.0 * l2) + d;
  p.d1 = solver.eigenvectors().col(2);
  p.d2 = solver.eigenvectors().col(1);
  return p;
}

}  // namespace internal

/// II principal curvatures k1 <= k2 into `k1`, `k2` (Face_index -> double) and their unit
/// directions into `d1`, `d2` (Face_index -> Vector_3), on a digital surface. Same ball, radius
/// (radius or radius_k L^(2/3) h^(1/3), radius_k = 2, L the surface's length_scale()), kernel (ii_kernel), parallelism and errors as
/// estimate_ii_normals() (one driver, internal::for_each_ii_covariance); the returned summary
/// gives R and counts failed eigen-decompositions in `fallbacks` (then k1 = k2 = 0); its ball
/// volume fractions are not filled.
template <class K1Map, class K2Map, class D1Map, class D2Map>
II_summary estimate_ii_principal_curvatures(const Digital_surface& surface, K1Map k1, K2Map k2, D1Map d1, D2Map d2,
                                            const Named_parameters& np = {}) {
  const double h = internal::ii_length_unit(surface);  // the largest voxel size for anisotropic voxels
  const double R = ii_radius(h, with_length_scale_of(surface, np));
  std::vector<internal::II_principal> estimates(surface.number_of_surfels());
  II_summary summary;
  summary.radius = R;
  internal::for_each_ii_covariance<false>(
      surface, R, np, "integral invariant curvature estimation",
      [&](std::size_t i, const Surfel&, const Eigen::Matrix3d& J, const Eigen::Vector3d&, double) {
        estimates[i] = internal::ii_principal_from_covariance(J, h, R);
      });
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    const Face_index f = Digital_surface::face(i);
    const internal::II_principal& e = estimates[i];
    put(k1, f, e.k1);
    put(k2, f, e.k2);
    put(d1, f, Vector_3(e.d1[0], e.d1[1], e.d1[2]));
    put(d2, f, Vector_3(e.d2[0], e.d2[1], e.d2[2]));
    summary.fallbacks += e.fallback ? 1 : 0;
  }
  return summary;
}

}  // namespace dlap

#endif
