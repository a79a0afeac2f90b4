// Mean curvature through a Laplace–Beltrami operator (METHOD §7): Δ_S x = -2 H n for the
// embedding x, so Ĥ_L(s) = -1/2 n̂(s) · (L x)(s), x taken at the surfel centroids (real data
// has no ξ). H > 0 on a sphere with the outward normal.
#ifndef DLAP_MEAN_CURVATURE_H
#define DLAP_MEAN_CURVATURE_H

#include <Eigen/Core>

#include "dlap/digital_surface.h"
#include "dlap/errors.h"
#include "dlap/heat_laplacian.h"

namespace dlap {

/// Ĥ_{L_h}: L_h applied to the three centroid coordinates at once, projected on the estimated
/// normals `normals` (Face_index -> Vector_3), written to `mean_curvatures` (Face_index -> double).
template <class NormalMap, class CurvatureMap>
void estimate_heat_laplacian_mean_curvature(const Surface_mesh& digital_surface, const Heat_laplacian& L,
                                            const NormalMap& normals, CurvatureMap mean_curvatures) {
  const std::size_t n = digital_surface.number_of_faces();
  if (n != L.size()) throw Input_error("mean curvature: the operator does not match the surface");
  const auto centroids = centroid_map(digital_surface);
  Eigen::MatrixXd x(Eigen::Index(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const Point_3& c = centroids[Face_index(Surface_mesh::size_type(i))];
    x.row(Eigen::Index(i)) << c.x(), c.y(), c.z();
  }
  const Eigen::MatrixXd lx = L.apply(x);
  for (std::size_t i = 0; i < n; ++i) {
    const Face_index f(static_cast<Surface_mesh::size_type>(i));
    const Vector_3 nf = get(normals, f);
    const Eigen::Index r = Eigen::Index(i);
    put(mean_curvatures, f, -0.5 * (nf.x() * lx(r, 0) + nf.y() * lx(r, 1) + nf.z() * lx(r, 2)));
  }
}

}  // namespace dlap

#endif
