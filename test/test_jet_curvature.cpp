// Tests of jet_curvature.h: CGAL jet fitting on surfel centroids, oriented by II normals:
// spheres, a torus's principal directions, the Goursat surface, moved shapes, bad input.
#include "dlap/estimation/jet_curvature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "dlap/support/convergence.h"
#include "dlap/volume/digitization.h"
#include "dlap/support/errors.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"
#include "fixtures.h"

namespace {

using namespace dlap;
using Scalar_map = Surface_mesh::Property_map<Face_index, double>;
using Normal_map = Surface_mesh::Property_map<Face_index, Vector_3>;

using test::Moved_shape;  // the shape rotated by Q, then moved by c

struct Jet_errors {
  double mean = 0, max = 0;
  std::size_t concave = 0, concave_right_sign = 0;  // surfels with true H < -0.05, and those with Ĥ < 0
};

Jet_errors jet_errors(const Implicit_shape& shape, double h, const Named_parameters& np = {}) {
  Digital_surface s = test::shape_surface(shape, h);  // II normals orient the fits
  const Scalar_map H = test::add_scalar_map(s, "f:jet_mean_curvature");
  const Jet_curvature_summary summary = estimate_jet_mean_curvatures(s, H, np);
  EXPECT_EQ(summary.failures, 0u);
  const auto centroids = s.centroid_map();
  Jet_errors r;
  for (auto f : s.mesh().faces()) {
    const Point_3& p = centroids[f];
    const double truth = shape.mean_curvature(shape.project(Eigen::Vector3d(p.x(), p.y(), p.z())));
    r.mean += std::abs(H[f] - truth);
    r.max = std::max(r.max, std::abs(H[f] - truth));
    if (truth < -0.05) {
      ++r.concave;
      if (H[f] < 0) ++r.concave_right_sign;
    }
  }
  r.mean /= double(s.number_of_surfels());
  return r;
}

// At the default radius the mean error decreases with h, but the l∞ error stalls (0.65, 0.40,
// 0.44 at h = 0.2, 0.1, 0.05: a few fits dominated by the centroids' staircase); a ball 1.5 times
// wider makes both decrease.
TEST(JetCurvature, SphereOfRadiusTwoTendsToOneHalf) {
  const Sphere_shape sphere(Eigen::Vector3d::Zero(), 2.0);
  double previous_mean = 1e9;
  for (double h : {0.2, 0.1, 0.05}) {
    const Jet_errors e = jet_errors(sphere, h);
    std::cout << "jet, sphere r = 2, h = " << h << ": mean " << e.mean << ", max " << e.max << "\n";
    EXPECT_LT(e.mean, previous_mean) << "h = " << h;
    previous_mean = e.mean;
  }
  EXPECT_LT(previous_mean, 0.05);
  double previous_max = 1e9;
  previous_mean = 1e9;
  for (double h : {0.2, 0.14, 0.1}) {
    const Jet_errors e = jet_errors(sphere, h, parameters::radius_k(1.5));
    std::cout << "jet R = 1.5 h^(1/3), sphere r = 2, h = " << h << ": mean " << e.mean << ", max " << e.max << "\n";
    EXPECT_LT(e.mean, previous_mean) << "h = " << h;
    EXPECT_LT(e.max, previous_max) << "h = " << h;
    previous_mean = e.mean;
    previous_max = e.max;
  }
  EXPECT_LT(previous_max, 0.2);
}

// Torus R = 3, r = 1 at h = 0.1: on the outer equator (|z| small, far from the axis) the
// principal curvatures are 1 / (R + r) along the circle of the axis (k1, direction e_φ) and
// 1 / r around the tube (k2, direction e_z).
TEST(JetCurvature, TorusPrincipalCurvaturesAndDirections) {
  const Torus_shape torus(Eigen::Vector3d::Zero(), 3.0, 1.0);
  const double h = 0.1;
  Digital_surface s = test::shape_surface(torus, h);
  const Scalar_map k1 = test::add_scalar_map(s, "f:k1"), k2 = test::add_scalar_map(s, "f:k2");
  const Normal_map d1 = test::add_vector_map(s, "f:d1"), d2 = test::add_vector_map(s, "f:d2");
  estimate_jet_principal_curvatures(s, k1, k2, d1, d2);
  const Scalar_map H = test::add_scalar_map(s, "f:H");
  estimate_jet_mean_curvatures(s, H);
  const auto centroids = s.centroid_map();
  const Normal_map normals = s.normal_map();
  std::size_t count = 0;
  double k1_error = 0, k2_error = 0, d1_dot = 0, d2_dot = 0;
  for (auto f : s.mesh().faces()) {
    ASSERT_LE(k1[f], k2[f]);
    ASSERT_DOUBLE_EQ(H[f], 0.5 * (k1[f] + k2[f]));
    ASSERT_NEAR(std::sqrt(d1[f].squared_length()), 1.0, 1e-9);
    ASSERT_NEAR(d1[f] * d2[f], 0.0, 1e-9);
    ASSERT_NEAR(d1[f] * normals[f], 0.0, 0.2);  // tangent to the fitted surface, close to n̂'s plane
    const Point_3& p = centroids[f];
    const double rho = std::hypot(p.x(), p.y());
    if (std::abs(p.z()) > 0.2 || rho < 3.5) continue;
    ++count;
    k1_error += std::abs(k1[f] - 0.25);
    k2_error += std::abs(k2[f] - 1.0);
    d1_dot += std::abs(d1[f] * Vector_3(-p.y() / rho, p.x() / rho, 0.0));
    d2_dot += std::abs(d2[f].z());
  }
  ASSERT_GT(count, 100u);
  std::cout << "torus outer equator: mean |k1 - 1/4| " << k1_error / count << ", |k2 - 1| " << k2_error / count
            << ", |d1.e_phi| " << d1_dot / count << ", |d2.e_z| " << d2_dot / count << "\n";
  EXPECT_LT(k1_error / double(count), 0.1);
  EXPECT_LT(k2_error / double(count), 0.15);
  EXPECT_GT(d1_dot / double(count), 0.9);
  EXPECT_GT(d2_dot / double(count), 0.9);
}

// Goursat surface (METHOD §7) with the default radius h^(1/3): positive fitted rates. At that
// radius the fit is dominated by the O(h) staircase of the centroids (amplified by 1 / R^2), so
// the concave signs only come right with a wider ball (radius_k = 2.5 at h = 0.4).
TEST(JetCurvature, GoursatConvergesAndWiderBallsGetTheConcaveSigns) {
  const Goursat_shape goursat;
  const std::vector<double> steps{0.3, 0.2, 0.14};
  std::vector<double> means, maxima;
  for (double h : steps) {
    const Jet_errors e = jet_errors(goursat, h);
    std::cout << "jet, Goursat h = " << h << ": mean " << e.mean << ", max " << e.max << ", concave right "
              << e.concave_right_sign << " / " << e.concave << "\n";
    means.push_back(e.mean);
    maxima.push_back(e.max);
  }
  EXPECT_GT(fitted_rate(steps, means), 0.3);
  EXPECT_GT(fitted_rate(steps, maxima), 0.1);
  const Jet_errors wide = jet_errors(goursat, 0.4, parameters::length_scale(1.0).radius_k(2.5));  // the article's rule
  std::cout << "jet, Goursat h = 0.4, R = 2.5 h^(1/3): mean " << wide.mean << ", max " << wide.max << ", concave right "
            << wide.concave_right_sign << " / " << wide.concave << "\n";
  EXPECT_GT(wide.concave, 500u);
  EXPECT_EQ(wide.concave_right_sign, wide.concave);
  EXPECT_LT(wide.mean, 0.04);
}

// A non-lattice translation and a rotation change the digitization, not the error statistics.
TEST(JetCurvature, TranslationAndRotationLeaveErrorsStable) {
  const double h = 0.1;
  const Ellipsoid_shape ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d(2.0, 1.5, 1.0));
  const Moved_shape moved(ellipsoid, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.123, 0.456, 0.789) * h);
  const Eigen::Matrix3d Q = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Moved_shape rotated(ellipsoid, Q, Eigen::Vector3d(0.05, -0.08, 0.03));
  const Jet_errors a = jet_errors(ellipsoid, h), b = jet_errors(moved, h), c = jet_errors(rotated, h);
  std::cout << "jet, ellipsoid h = " << h << ": mean " << a.mean << " / translated " << b.mean << " / rotated " << c.mean
            << "; max " << a.max << " / " << b.max << " / " << c.max << "\n";
  EXPECT_NEAR(b.mean, a.mean, 0.15 * a.mean);
  EXPECT_NEAR(c.mean, a.mean, 0.3 * a.mean);
}

TEST(JetCurvature, ParallelEqualsSequentialAndSummary) {
  Digital_surface s = test::sphere_surface(0.1);
  const Scalar_map a = test::add_scalar_map(s, "f:a"), b = test::add_scalar_map(s, "f:b");
  const Jet_curvature_summary sa = estimate_jet_mean_curvatures(s, a);
  const Jet_curvature_summary sb = estimate_jet_mean_curvatures(s, b, parameters::parallel(false));
  for (auto f : s.mesh().faces()) ASSERT_EQ(a[f], b[f]);
  EXPECT_DOUBLE_EQ(sa.radius, std::cbrt(s.length_scale() * s.length_scale() * 0.1));  // L^(2/3) h^(1/3)
  EXPECT_EQ(sa.min_neighbors, sb.min_neighbors);
  EXPECT_GE(sa.min_neighbors, 12u);
  EXPECT_EQ(sa.failures, 0u);
  // A cap on the neighbours.
  const Jet_curvature_summary capped = estimate_jet_mean_curvatures(s, b, parameters::neighbors(30));
  EXPECT_EQ(capped.max_neighbors, 30u);
  // A tiny radius: too few centroids within it, the nearest are used.
  const Jet_curvature_summary tiny = estimate_jet_mean_curvatures(s, b, parameters::radius(0.12));
  EXPECT_GT(tiny.widened, 0u);
  EXPECT_EQ(tiny.failures, 0u);
  // Degree 4 (15 coefficients) works too.
  Jet_fitting_options quartic;
  quartic.degree = 4;
  EXPECT_EQ(estimate_jet_mean_curvatures(s, b, {}, quartic).failures, 0u);
  EXPECT_DOUBLE_EQ(jet_radius(0.1, parameters::radius(0.3)), 0.3);
  EXPECT_DOUBLE_EQ(jet_radius(0.008, parameters::radius_k(2.0)), 0.4);
}

TEST(JetCurvature, BadInputIsRejected) {
  Digital_surface s = test::sphere_surface(0.2);
  const Scalar_map H = test::add_scalar_map(s, "f:H");
  const double nan = std::nan("");
  for (const Named_parameters& np : {parameters::radius(0.0), parameters::radius(-1.0), parameters::radius(nan),
                                     parameters::radius_k(0.0), parameters::radius_k(nan), parameters::neighbors(3)})
    EXPECT_THROW(estimate_jet_mean_curvatures(s, H, np), Input_error);
  // h now comes from the surface; the radius rule still rejects a bad one.
  EXPECT_THROW(jet_radius(0.0), Input_error);
  EXPECT_THROW(jet_radius(nan), Input_error);
  for (auto [d, m] : {std::pair{1, 1}, std::pair{2, 3}, std::pair{5, 2}}) {
    Jet_fitting_options o;
    o.degree = d;
    o.monge_degree = m;
    EXPECT_THROW(estimate_jet_mean_curvatures(s, H, {}, o), Input_error);
  }
  Digital_surface empty;
  const Scalar_map empty_H = test::add_scalar_map(empty, "f:H");
  EXPECT_THROW(estimate_jet_mean_curvatures(empty, empty_H), Input_error);  // no surfel
  Digital_surface bare(gauss_digitize(test::unit_sphere(), 0.2));
  EXPECT_THROW(estimate_jet_mean_curvatures(bare, test::add_scalar_map(bare, "f:H")), Input_error);  // no normals
  EXPECT_THROW(estimate_jet_mean_curvatures(s, Scalar_map()), Input_error);                            // no output map
  EXPECT_THROW(estimate_jet_principal_curvatures(s, Scalar_map(), H, Normal_map(), Normal_map()), Input_error);
}

}  // namespace
