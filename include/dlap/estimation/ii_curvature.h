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
/// directions into `d1`, `d2` (Face_index -> Vector_3), for the digital surface of `volume`.
/// Same ball, radius (radius or radius_k h^(1/3), radius_k = 2), kernel (ii_kernel), parallelism
/// and errors as estimate_ii_normals(); the returned summary gives R and counts failed
/// eigen-decompositions in `fallbacks` (then k1 = k2 = 0); its ball volume fractions are not filled.
template <class Storage, class K1Map, class K2Map, class D1Map, class D2Map>
II_summary estimate_ii_principal_curvatures(const Surface_mesh& surface, const Binary_volume<Storage>& volume, K1Map k1,
                                            K2Map k2, D1Map d1, D2Map d2, const Named_parameters& np = {}) {
  const double h = volume.h();
  II_summary summary;
  summary.radius = ii_radius(h, np);
  const double R = summary.radius, rho = R / h;
  const auto cells = surfel_map(surface);
  if (!cells) throw Input_error("the mesh is not a digital surface (no \"f:surfel\" property)");
  const std::size_t n = surface.number_of_faces();
  if (n == 0) throw Input_error("the digital surface is empty");
  {
    Lattice_point lo = cells[Face_index(0)].voxel, hi = lo;
    for (std::size_t i = 0; i < n; ++i) {
      const Lattice_point& z = cells[Face_index(Surface_mesh::size_type(i))].voxel;
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], z[a]), hi[a] = std::max(hi[a], z[a]);
    }
    const int extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) + 1;
    if (rho > double(extent))
      throw Input_error("the II radius R = " + std::to_string(R) + " is larger than the shape (" +
                        std::to_string(extent * h) + " across); use a smaller R");
  }
  const II_kernel kernel = np.ii_kernel_or(II_kernel::centroid);
  const internal::Ball_rows centroid_balls[3] = {internal::Ball_rows(rho, {1, 0, 0}), internal::Ball_rows(rho, {0, 1, 0}),
                                                 internal::Ball_rows(rho, {0, 0, 1})};
  const internal::Ball_rows voxel_ball(rho, {0, 0, 0});
  const internal::Row_runs runs(volume);
  const Lattice_point lower = volume.lower();
  auto moments_at = [&](const Lattice_point& c, const internal::Ball_rows& ball) {
    internal::Ball_moments moments;
    const int cx = c[0] - lower[0], cy = c[1] - lower[1], cz = c[2] - lower[2];
    for (const auto& row : ball.rows) runs.accumulate(cy + row.dy, cz + row.dz, cx + row.x0, cx + row.x1, cx, cy, cz, moments);
    return moments;
  };
  std::vector<internal::II_principal> estimates(n);
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  const auto& callback = np.callback_value();
  auto estimate_range = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last && !cancelled; ++i) {
      const Surfel s = cells[Face_index(Surface_mesh::size_type(i))];
      Eigen::Vector3d mean;
      Eigen::Matrix3d J;
      if (kernel == II_kernel::centroid) {
        J = internal::centred_covariance(moments_at(internal::lower_voxel(s), centroid_balls[s.axis]), mean);
      } else {
        Lattice_point outer = s.voxel;
        outer[s.axis] += s.sign;
        Eigen::Vector3d mean_out;
        J = 0.5 * (internal::centred_covariance(moments_at(s.voxel, voxel_ball), mean) +
                   internal::centred_covariance(moments_at(outer, voxel_ball), mean_out));
      }
      estimates[i] = internal::ii_principal_from_covariance(J, h, R);
    }
    const std::size_t total = done += last - first;
    if (callback && *callback && !(*callback)(double(total) / double(n))) cancelled = true;
  };
  if (np.parallel_or(true))
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                      [&](const tbb::blocked_range<std::size_t>& r) { estimate_range(r.begin(), r.end()); });
  else
    for (std::size_t i = 0; i < n; i += 256) estimate_range(i, std::min(n, i + 256));
  if (cancelled) throw Error("integral invariant curvature estimation cancelled");
  for (std::size_t i = 0; i < n; ++i) {
    const Face_index f{Surface_mesh::size_type(i)};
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
