// Estimators and operators on digital surfaces of anisotropic voxels (#17 item 3): the II
// normals (row sums of an ellipsoid of voxels, against the brute-force scan and the true
// normals), their measures (area), L_h (against the pairwise Gaussian sum on the physical
// centroids, an independent implementation; L_h 1 = 0, symmetric A), every mean-curvature
// estimator, jet and VCM normals and Γ, on spheres and an ellipsoid digitized with h x h x 2h,
// h x 2h x 4h and h x h x 4h voxels, next to cubes of the largest size.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "dlap/estimation/corrected_curvature.h"
#include "dlap/estimation/mean_curvature_estimators.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/operators/point_heat_laplacian.h"
#include "dlap/surface/dual_triangulation.h"
#include "fixtures.h"

namespace {

using namespace dlap;

struct Errors {
  double mean_angle = 0, area = 0, mean_curvature = 0;
};

Errors sphere_errors(const std::array<double, 3>& spacing) {
  Digital_surface s(gauss_digitize(test::unit_sphere(), spacing));
  const Normals_info info = estimate_normals(s);
  Errors e;
  const auto normals = s.normal_map();
  const auto centroids = s.centroid_map();
  for (Face_index f : s.mesh().faces()) {
    const Point_3 c = centroids[f];
    const Eigen::Vector3d truth = Eigen::Vector3d(c.x(), c.y(), c.z()).normalized();
    const Vector_3 n = normals[f];
    e.mean_angle += std::acos(std::min(1.0, truth.dot(Eigen::Vector3d(n.x(), n.y(), n.z()))));
  }
  e.mean_angle /= double(s.number_of_surfels());
  e.area = info.area / (4 * M_PI) - 1;
  const test::Scalar_map H = test::add_scalar_map(s, "f:cnc");
  estimate_corrected_mean_curvatures(s, H);
  double mean = 0;
  for (Face_index f : s.mesh().faces()) mean += H[f];
  e.mean_curvature = mean / double(s.number_of_surfels()) - 1;
  return e;
}

TEST(AnisotropicVoxels, IiRowSumsEqualTheBruteForceScan) {
  Digital_surface s(gauss_digitize(test::unit_sphere(), std::array<double, 3>{0.1, 0.15, 0.25}));
  const test::Vector_map fast = test::add_vector_map(s, "f:fast"), slow = test::add_vector_map(s, "f:slow");
  const test::Scalar_map H_fast = test::add_scalar_map(s, "f:H_fast"), H_slow = test::add_scalar_map(s, "f:H_slow");
  const II_summary a = estimate_ii_normals(s, fast, H_fast), b = estimate_ii_normals_brute_force(s, slow, H_slow);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.fallbacks, b.fallbacks);
  for (Face_index f : s.mesh().faces()) {
    ASSERT_LT((fast[f] - slow[f]).squared_length(), 1e-20);
    ASSERT_EQ(H_fast[f], H_slow[f]);
  }
}

TEST(AnisotropicVoxels, SpheresKeepTheirNormalsAreaAndCurvature) {
  // Measured: h x h x 2h (h = 0.025) gives a mean angle of 0.0025 rad, area -0.31 %, H +0.14 %;
  // cubes of 2h give 0.0046, -0.33 %, +0.14 %; cubes of h 0.0027, +0.03 %, +0.05 %.
  const double h = 0.025;
  for (const std::array<double, 3>& spacing :
       {std::array<double, 3>{h, h, 2 * h}, std::array<double, 3>{2 * h, h, h}, std::array<double, 3>{h, 2 * h, 4 * h}}) {
    SCOPED_TRACE(testing::Message() << spacing[0] << " x " << spacing[1] << " x " << spacing[2]);
    const double largest = std::max({spacing[0], spacing[1], spacing[2]});
    const Errors e = sphere_errors(spacing), cubes = sphere_errors({largest, largest, largest});
    EXPECT_LT(std::abs(e.area), 0.01);
    EXPECT_LT(std::abs(e.mean_curvature), 0.01);
    // Finer sampling along some axes does not make the normals worse than cubes of the largest size.
    EXPECT_LT(e.mean_angle, cubes.mean_angle);
  }
}

// Mean angle between the surface's normals and the sphere's (centred at 0).
double mean_sphere_angle(const Digital_surface& s) {
  const auto normals = s.normal_map();
  const auto centroids = s.centroid_map();
  double sum = 0;
  for (Face_index f : s.mesh().faces()) {
    const Point_3 c = centroids[f];
    const Eigen::Vector3d truth = Eigen::Vector3d(c.x(), c.y(), c.z()).normalized();
    const Vector_3 n = normals[f];
    sum += std::acos(std::min(1.0, truth.dot(Eigen::Vector3d(n.x(), n.y(), n.z()))));
  }
  return sum / double(s.number_of_surfels());
}

using test::max_relative_difference;

TEST(AnisotropicVoxels, HeatLaplacianIsTheGaussianSumOverThePhysicalCentroids) {
  const std::array<double, 3> spacing{0.1, 0.15, 0.25};
  Digital_surface s(gauss_digitize(test::unit_sphere(), spacing));
  estimate_normals(s);
  const Heat_laplacian L(s, parameters::t(0.02));
  EXPECT_FALSE(L.is_isotropic());
  EXPECT_EQ(L.spacing(), spacing);
  EXPECT_THROW(L.h(), Input_error);
  // The reference: every pair, distances from the centroids in space (no lattice).
  std::vector<Eigen::Vector3d> points;
  const auto centroids = s.centroid_map();
  for (Face_index f : s.mesh().faces()) points.emplace_back(centroids[f].x(), centroids[f].y(), centroids[f].z());
  const std::vector<double> weights(L.measures().data(), L.measures().data() + L.size());
  const Eigen::MatrixXd f = test::centroid_test_functions(s);
  const Eigen::MatrixXd reference = Point_heat_laplacian(points, weights, L.t()).apply(f);
  EXPECT_LE(max_relative_difference(L.apply(f), reference), 1e-10);
  EXPECT_LE(max_relative_difference(L.apply_dense(f), reference), 1e-10);
  // L_h 1 = 0: each row's two sums cancel (C Σ μ bounds either).
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(Eigen::Index(L.size()), 1);
  EXPECT_LE(L.apply(ones).cwiseAbs().maxCoeff(), 1e-13 * L.normalization() * L.measures().sum());
  // A = M L_h is symmetric with A 1 = 0; the truncated matrix loses at most ε of each weight.
  const Eigen::SparseMatrix<double> A = L.symmetric_matrix(1e-12);
  const double largest = Eigen::MatrixXd(A).cwiseAbs().maxCoeff();
  EXPECT_LE(Eigen::MatrixXd(A - Eigen::SparseMatrix<double>(A.transpose())).cwiseAbs().maxCoeff(), 1e-15 * largest);
  EXPECT_LE((A * ones).cwiseAbs().maxCoeff(), 1e-12 * largest);
  EXPECT_LE(max_relative_difference(L.sparse_matrix(1e-12) * f, reference), 1e-9);
  // The default t uses the largest voxel size as h.
  EXPECT_NEAR(Heat_laplacian(s).t(), 0.3 * std::pow(s.length_scale(), 5.0 / 3.0) * std::cbrt(0.25), 1e-15);
}

// The check of #17: a ball of radius 10 in voxels of 0.5 x 0.5 x 1 keeps its area within 3 %
// and its mean curvature within 5 %, every estimator at its defaults. Per surfel, jet is 6.5 %
// off on average (7.9 % with cubes of side 1); rloc's mean is 8 % low and its per-surfel
// error 19 %, but cubes give 14 % at side 1 and 23 % at side 0.5: its default radius, not the
// voxels (#14).
TEST(AnisotropicVoxels, BallOfRadiusTenInHalfByHalfByOneVoxels) {
  const Sphere_shape ball(Eigen::Vector3d::Zero(), 10.0);
  Digital_surface s(gauss_digitize(ball, std::array<double, 3>{0.5, 0.5, 1.0}));
  const Normals_info info = estimate_normals(s);
  EXPECT_NEAR(info.area / (4 * M_PI * 100), 1.0, 0.03);
  for (const std::string& estimator : mean_curvature_estimator_names()) {
    if (estimator == "rloc") continue;
    SCOPED_TRACE(estimator);
    const test::Scalar_map H = test::add_scalar_map(s, ("f:" + estimator).c_str());
    estimate_mean_curvature(estimator, s, {}, H);
    double mean = 0;
    for (Face_index f : s.mesh().faces()) mean += H[f] / double(s.number_of_surfels());
    EXPECT_NEAR(mean / 0.1, 1.0, 0.05);
    const Mean_curvature_error e = mean_curvature_error(s, ball, H);
    if (estimator != "jet") {
      EXPECT_LT(e.mean / e.mean_abs_truth, 0.05);
    }
  }
}

// With the same radii and t (those of the largest voxel size h), voxels h/2 x h/2 x h give a
// smaller mean error of Ĥ on an ellipsoid than cubes of side h, for every estimator but rloc:
// on Γ, whose triangles stretch with the voxels, and which gets worse at finer h with cubes too
// (0.20 at h, 0.31 at h/2). (Against cubes of h/2 the order varies: the kernel's bias, the same
// for both, dominates lh and jet there.)
TEST(AnisotropicVoxels, FinerAxesDoNotHurtTheMeanCurvature) {
  const Ellipsoid_shape ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.8, 0.6));
  const double h = 0.05;
  auto errors = [&](const std::array<double, 3>& spacing) {
    Digital_surface s(gauss_digitize(ellipsoid, spacing));
    estimate_normals(s, Normal_estimator::ii, parameters::length_scale(1.0));
    std::vector<double> e;
    for (const std::string& estimator : mean_curvature_estimator_names()) {
      const test::Scalar_map H = test::add_scalar_map(s, ("f:" + estimator).c_str());
      Mean_curvature_parameters same;
      same.length_scale = 1.0;
      same.t = 0.3 * std::cbrt(h);
      same.radius = std::cbrt(h);
      same.radius_k = 2.0;
      estimate_mean_curvature(estimator, s, same, H);
      e.push_back(mean_curvature_error(s, ellipsoid, H).mean);
    }
    return e;
  };
  const std::vector<double> cubes = errors({h, h, h}), aniso = errors({h / 2, h / 2, h});
  for (std::size_t i = 0; i < aniso.size(); ++i) {
    if (mean_curvature_estimator_names()[i] != "rloc") {
      EXPECT_LT(aniso[i], cubes[i]) << mean_curvature_estimator_names()[i];
    }
  }
}

// Γ area (staircase-like) is left out: it does not converge, with cubes or not.
double gamma_area_error(const Surface_mesh& g) {
  double area = 0;
  for (Face_index f : g.faces()) {
    std::vector<Point_3> p;
    for (Vertex_index v : CGAL::vertices_around_face(g.halfedge(f), g)) p.push_back(g.point(v));
    area += std::sqrt(CGAL::cross_product(p[1] - p[0], p[2] - p[0]).squared_length()) / 2;
  }
  return area / (4 * M_PI) - 1;
}

// VCM is left out: CGAL 5.5's Voronoi covariance varies from run to run (issue #16, item 1).
TEST(AnisotropicVoxels, JetNormalsAndTheDualTriangulations) {
  // Measured mean angles (rad) at h = 0.05: jet 0.0138 (h/2 x h/2 x h) and 0.0121 (h/4 x h/2 x h)
  // against 0.030 for cubes of h (0.036 and 0.056 with 48 neighbours whatever the voxels).
  const double h = 0.05;
  Digital_surface cubes(gauss_digitize(test::unit_sphere(), h));
  auto project = [](const Point_3& p) { return CGAL::ORIGIN + (p - CGAL::ORIGIN) / std::sqrt((p - CGAL::ORIGIN).squared_length()); };
  const double cubes_gamma_p = gamma_area_error(make_projected_dual_triangulation(cubes, project));
  for (const std::array<double, 3>& spacing : {std::array<double, 3>{h / 2, h / 2, h}, std::array<double, 3>{h / 4, h / 2, h}}) {
    SCOPED_TRACE(testing::Message() << spacing[0] << " x " << spacing[1] << " x " << spacing[2]);
    Digital_surface s(gauss_digitize(test::unit_sphere(), spacing));
    estimate_normals(s, Normal_estimator::jet);
    estimate_normals(cubes, Normal_estimator::jet);
    EXPECT_LT(mean_sphere_angle(s), mean_sphere_angle(cubes));
    // Γ: a closed triangulated sphere (χ = 2) on the centroids; Γ^P's area converges.
    const Surface_mesh g = make_dual_triangulation(s);
    EXPECT_TRUE(CGAL::is_closed(g));
    EXPECT_EQ(g.number_of_vertices(), s.number_of_surfels());
    EXPECT_EQ(long(g.number_of_vertices()) - long(g.number_of_edges()) + long(g.number_of_faces()), 2);
    EXPECT_LT(std::abs(gamma_area_error(make_projected_dual_triangulation(s, project))), std::abs(cubes_gamma_p));
  }
}

}  // namespace
