// Shared set-up of the tests: digital surfaces with their normals and measures.
//
// Every helper does what a test would otherwise spell out (digitize, build the surface,
// estimate the normals, which also gives the measures μ), with the library's defaults, so
// that results are those of the plain calls:
//
//     const dlap::Digital_surface s = dlap::test::sphere_surface(0.1);  // II normals, R = 2 h^(1/3)
//     const dlap::Heat_laplacian L(s);                                 // reads s.measure_map()
#ifndef DLAP_TEST_FIXTURES_H
#define DLAP_TEST_FIXTURES_H

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "dlap/estimation/normal_estimation.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/support/named_parameters.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"

namespace dlap::test {

/// A face property map Face_index -> double (curvatures, functions).
using Scalar_map = Surface_mesh::Property_map<Face_index, double>;
/// A face property map Face_index -> Vector_3 (normals, directions).
using Vector_map = Surface_mesh::Property_map<Face_index, Vector_3>;

/// The unit sphere centred at the origin.
inline const Sphere_shape& unit_sphere() {
  static const Sphere_shape sphere;
  return sphere;
}

/// The digital surface of `volume` with normals from `estimator` (and the measures μ).
inline Digital_surface surface_with_normals(Binary_volume<> volume, Normal_estimator estimator = Normal_estimator::ii,
                                            const Named_parameters& np = {}) {
  Digital_surface surface(std::move(volume));
  estimate_normals(surface, estimator, np);
  return surface;
}

/// The digital surface of `volume` with the true normals of `shape` (and the measures μ).
template <class Shape>
Digital_surface surface_with_true_normals(Binary_volume<> volume, const Shape& shape) {
  Digital_surface surface(std::move(volume));
  set_true_normals(surface, shape);
  return surface;
}

/// ∂_h of the Gauss digitization of `shape` at step h, with normals from `estimator`.
template <class Shape>
Digital_surface shape_surface(const Shape& shape, double h, Normal_estimator estimator = Normal_estimator::ii,
                              const Named_parameters& np = {}) {
  return surface_with_normals(gauss_digitize(shape, h), estimator, np);
}

/// ∂_h of the digitized unit sphere at step h, with normals from `estimator`.
inline Digital_surface sphere_surface(double h, Normal_estimator estimator = Normal_estimator::ii,
                                      const Named_parameters& np = {}) {
  return shape_surface(unit_sphere(), h, estimator, np);
}

/// ∂_h of the digitized unit sphere at step h, with the sphere's true normals.
inline Digital_surface sphere_surface_with_true_normals(double h) {
  return surface_with_true_normals(gauss_digitize(unit_sphere(), h), unit_sphere());
}

/// A new face property `name` of the surface's mesh, filled with `value`.
inline Scalar_map add_scalar_map(Digital_surface& surface, const char* name, double value = 0.0) {
  return surface.mesh().add_property_map<Face_index, double>(name, value).first;
}

/// A new face property `name` of the surface's mesh, filled with the zero vector.
inline Vector_map add_vector_map(Digital_surface& surface, const char* name) {
  return surface.mesh().add_property_map<Face_index, Vector_3>(name, Vector_3(0, 0, 0)).first;
}

/// Three functions of the centroids, as columns: z, x^2 and exp(x) + 0.3 y.
inline Eigen::MatrixXd centroid_test_functions(const Digital_surface& surface) {
  const auto centroids = surface.centroid_map();
  Eigen::MatrixXd f(Eigen::Index(surface.number_of_surfels()), 3);
  for (auto face : surface.mesh().faces()) {
    const Point_3& p = centroids[face];
    const Eigen::Index i = Eigen::Index(std::size_t(face));
    f(i, 0) = p.z();
    f(i, 1) = p.x() * p.x();
    f(i, 2) = std::exp(p.x()) + 0.3 * p.y();
  }
  return f;
}

/// max |a - b| / max |b|.
inline double max_relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}

/// `base` moved by the rotation Q and the translation c: x -> Q x + c (the same shape in
/// general position, off the grid's axes).
class Moved_shape : public Implicit_shape {
 public:
  Moved_shape(const Implicit_shape& base, const Eigen::Matrix3d& Q, const Eigen::Vector3d& c) : base_(base), Q_(Q), c_(c) {}
  std::string name() const override { return "moved " + base_.name(); }
  double value(const Eigen::Vector3d& p) const override { return base_.value(local(p)); }
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override { return Q_ * base_.gradient(local(p)); }
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override { return Q_ * base_.hessian(local(p)) * Q_.transpose(); }
  Eigen::Vector3d project(const Eigen::Vector3d& x) const override { return Q_ * base_.project(local(x)) + c_; }
  Bounding_box bounding_box() const override {
    const Bounding_box b = base_.bounding_box();
    Bounding_box r{Eigen::Vector3d::Constant(1e300), Eigen::Vector3d::Constant(-1e300)};
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d q(corner & 1 ? b.max[0] : b.min[0], corner & 2 ? b.max[1] : b.min[1], corner & 4 ? b.max[2] : b.min[2]);
      const Eigen::Vector3d p = Q_ * q + c_;
      r.min = r.min.cwiseMin(p);
      r.max = r.max.cwiseMax(p);
    }
    return r;
  }

 private:
  Eigen::Vector3d local(const Eigen::Vector3d& p) const { return Q_.transpose() * (p - c_); }
  const Implicit_shape& base_;
  Eigen::Matrix3d Q_;
  Eigen::Vector3d c_;
};

}  // namespace dlap::test

#endif
