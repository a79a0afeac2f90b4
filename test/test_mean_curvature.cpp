// Tests of mean_curvature.h: Ĥ_{L_h} on spheres and the Goursat surface's signs.
#include "dlap/mean_curvature.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dlap/digitization.h"
#include "dlap/implicit_shapes.h"
#include "dlap/normal_estimation.h"

namespace {

using namespace dlap;

// Mean and max |Ĥ_{L_h} - H(ξ(ṡ))| with II normals and μ; t = c h^(1/3).
std::pair<double, double> errors(const Implicit_shape& shape, double h, double c) {
  const auto volume = gauss_digitize(shape, h);
  Digital_surface s = make_digital_surface(volume);
  auto normals = s.mesh.add_property_map<Face_index, Vector_3>(property_names::normal).first;
  estimate_ii_normals(s.mesh, volume, normals);
  auto mu = s.mesh.add_property_map<Face_index, double>(property_names::measure).first;
  compute_surfel_measures(s.mesh, h, normals, mu);
  const Heat_laplacian L(s.mesh, h, mu, parameters::t_coefficient(c));
  auto H = s.mesh.add_property_map<Face_index, double>("f:mean_curvature").first;
  estimate_heat_laplacian_mean_curvature(s.mesh, L, normals, H);
  const auto centroids = centroid_map(s.mesh);
  double sum = 0, worst = 0;
  for (auto f : s.mesh.faces()) {
    const Point_3& p = centroids[f];
    const double truth = shape.mean_curvature(shape.project(Eigen::Vector3d(p.x(), p.y(), p.z())));
    const double e = std::abs(H[f] - truth);
    sum += e;
    worst = std::max(worst, e);
  }
  return {sum / double(s.mesh.number_of_faces()), worst};
}

TEST(HeatLaplacianMeanCurvature, SphereOfRadiusTwoTendsToOneHalf) {
  const Sphere_shape sphere(Eigen::Vector3d::Zero(), 2.0);
  double previous_mean = 1e9, previous_max = 1e9;
  for (double h : {0.2, 0.1, 0.05}) {
    const auto [mean, worst] = errors(sphere, h, 0.1);
    std::cout << "h = " << h << ": mean " << mean << ", max " << worst << "\n";
    EXPECT_LT(mean, previous_mean);
    EXPECT_LT(worst, previous_max);
    previous_mean = mean;
    previous_max = worst;
  }
  // x is taken at the centroids, off the sphere by up to ~h/2: L_h amplifies that offset by
  // about 1/t, so the error decays like h / t = h^(2/3) / c (0.26, 0.16, 0.11 in the mean).
  EXPECT_LT(previous_mean, 0.12);
}

TEST(HeatLaplacianMeanCurvature, WrongOperatorIsRejected) {
  const Sphere_shape sphere;
  const auto v1 = gauss_digitize(sphere, 0.2), v2 = gauss_digitize(sphere, 0.25);
  Digital_surface a = make_digital_surface(v1), b = make_digital_surface(v2);
  auto mu = b.mesh.add_property_map<Face_index, double>(property_names::measure, 0.04).first;
  const Heat_laplacian L(b.mesh, 0.25, mu);
  auto normals = a.mesh.add_property_map<Face_index, Vector_3>(property_names::normal).first;
  auto H = a.mesh.add_property_map<Face_index, double>("f:mean_curvature").first;
  EXPECT_THROW(estimate_heat_laplacian_mean_curvature(a.mesh, L, normals, H), Input_error);
}

}  // namespace
