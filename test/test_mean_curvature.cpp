// Tests of mean_curvature.h (Ĥ_{L_h}) and of the II curvatures (Ĥ_II of normal_estimation.h,
// principal curvatures of ii_curvature.h): spheres, a torus, the Goursat surface's convergence
// and signs, moved shapes, bad input.
#include "dlap/applications/mean_curvature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "dlap/support/convergence.h"
#include "dlap/volume/digitization.h"
#include "dlap/estimation/ii_curvature.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/mean_curvature_estimators.h"
#include "dlap/estimation/normal_estimation.h"
#include "fixtures.h"

namespace {

using namespace dlap;

// Mean and max |Ĥ_{L_h} - H(ξ(ṡ))| with II normals and μ; t = c h^(1/3).
std::pair<double, double> errors(const Implicit_shape& shape, double h, double c) {
  Digital_surface s = test::shape_surface(shape, h);
  const Heat_laplacian L(s, parameters::t_coefficient(c));
  const auto H = test::add_scalar_map(s, "f:mean_curvature");
  estimate_heat_laplacian_mean_curvature(s, L, H);
  const auto centroids = s.centroid_map();
  double sum = 0, worst = 0;
  for (auto f : s.mesh().faces()) {
    const Point_3& p = centroids[f];
    const double truth = shape.mean_curvature(shape.project(Eigen::Vector3d(p.x(), p.y(), p.z())));
    const double e = std::abs(H[f] - truth);
    sum += e;
    worst = std::max(worst, e);
  }
  return {sum / double(s.number_of_surfels()), worst};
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
  Digital_surface a = test::sphere_surface(0.2, Normal_estimator::trivial);
  Digital_surface b(gauss_digitize(test::unit_sphere(), 0.25));
  const Heat_laplacian L(b, test::add_scalar_map(b, "f:constant_mu", 0.04));
  const auto H = test::add_scalar_map(a, "f:mean_curvature");
  EXPECT_THROW(estimate_heat_laplacian_mean_curvature(a, L, H), Input_error);
}

using test::Scalar_map;
using Normal_map = test::Vector_map;

using test::Moved_shape;  // the shape rotated by Q, then moved by c

// Error statistics of one estimate against H(ξ(ṡ)).
struct Estimator_errors {
  double mean = 0, max = 0;
  std::size_t concave = 0, concave_right_sign = 0;  // surfels with true H < -0.05, and those with Ĥ < 0
};

// Ĥ_{L_h} (one call, t = c h^(1/3)) and Ĥ_II (R = ii_k h^(1/3)) of one digitization: the
// article's rules (length_scale 1), whose c and k these tests study.
struct Both {
  Estimator_errors heat, ii;
  std::size_t surfels = 0;
};

Both heat_and_ii_errors(const Implicit_shape& shape, double h, double c, double ii_k = 2.0) {
  Digital_surface s(gauss_digitize(shape, h));
  // The II normals with Ĥ_II from the same balls, then kept as the surface's normals.
  const Normal_map normals = test::add_vector_map(s, "f:ii_normal");
  const Scalar_map H_ii = test::add_scalar_map(s, "f:ii_mean_curvature");
  const II_summary ii = estimate_ii_normals(s, normals, H_ii, parameters::length_scale(1.0).radius_k(ii_k));
  s.set_normals(normals, {"ii", ii.radius, ii.fallbacks, 0.0});
  const Scalar_map H = test::add_scalar_map(s, "f:mean_curvature");
  const double t = estimate_heat_laplacian_mean_curvature(s, H, parameters::length_scale(1.0).t_coefficient(c));
  EXPECT_DOUBLE_EQ(t, c * std::cbrt(h));
  const auto centroids = s.centroid_map();
  Both b;
  b.surfels = s.number_of_surfels();
  auto add = [](Estimator_errors& e, double estimate, double truth) {
    e.mean += std::abs(estimate - truth);
    e.max = std::max(e.max, std::abs(estimate - truth));
    if (truth < -0.05) {
      ++e.concave;
      if (estimate < 0) ++e.concave_right_sign;
    }
  };
  for (auto f : s.mesh().faces()) {
    const Point_3& p = centroids[f];
    const double truth = shape.mean_curvature(shape.project(Eigen::Vector3d(p.x(), p.y(), p.z())));
    add(b.heat, H[f], truth);
    add(b.ii, H_ii[f], truth);
  }
  b.heat.mean /= double(b.surfels);
  b.ii.mean /= double(b.surfels);
  return b;
}

// Both Ĥ_{L_h} (with c = 0.5) and Ĥ_II (R = 3 h^(1/3); with
// R = 2 h^(1/3) its l∞ error stalls, 0.204 then 0.206 at h = 0.1, 0.05) tend to 1/2, errors decreasing.
TEST(MeanCurvature, HeatAndIntegralInvariantOnSphereOfRadiusTwo) {
  const Sphere_shape sphere(Eigen::Vector3d::Zero(), 2.0);
  Both previous;
  previous.heat.mean = previous.heat.max = previous.ii.mean = previous.ii.max = 1e9;
  for (double h : {0.2, 0.1, 0.05}) {
    const Both b = heat_and_ii_errors(sphere, h, 0.5, 3.0);
    std::cout << "sphere r = 2, h = " << h << ": L_h mean " << b.heat.mean << " max " << b.heat.max << "; II mean "
              << b.ii.mean << " max " << b.ii.max << "\n";
    EXPECT_LT(b.heat.mean, previous.heat.mean) << "h = " << h;
    EXPECT_LT(b.heat.max, previous.heat.max) << "h = " << h;
    EXPECT_LT(b.ii.mean, previous.ii.mean) << "h = " << h;
    EXPECT_LT(b.ii.max, previous.ii.max) << "h = " << h;
    previous = b;
  }
  EXPECT_LT(previous.heat.mean, 0.05);
  EXPECT_LT(previous.ii.mean, 0.07);
}

// Goursat surface (METHOD §7): both converge (positive fitted rates of the mean and l∞ errors),
// Ĥ_{L_h} (c = 1.5: its radii of curvature are about 2.5 times the unit sphere's, see
// heat_mean_curvature_time) is the more accurate in l∞ at every h (against II of radius 2 and
// 3 h^(1/3)) and gets the sign of every concave surfel (true H < -0.05) right; II, whose error
// is about as large as |H| there, gets most of them.
TEST(MeanCurvature, GoursatHeatAndIntegralInvariantConvergeWithTheRightSigns) {
  const Goursat_shape goursat;
  const std::vector<double> steps{0.3, 0.2, 0.14};
  std::vector<double> heat_mean, heat_max, ii_mean, ii_max;
  for (double h : steps) {
    const Both b = heat_and_ii_errors(goursat, h, 1.5, 3.0);
    std::cout << "Goursat h = " << h << " (" << b.surfels << " surfels): L_h mean " << b.heat.mean << " max " << b.heat.max
              << " concave right " << b.heat.concave_right_sign << "/" << b.heat.concave << "; II(3) mean " << b.ii.mean
              << " max " << b.ii.max << " concave right " << b.ii.concave_right_sign << "\n";
    heat_mean.push_back(b.heat.mean);
    heat_max.push_back(b.heat.max);
    ii_mean.push_back(b.ii.mean);
    ii_max.push_back(b.ii.max);
    EXPECT_GT(b.heat.concave, 1000u);
    EXPECT_EQ(b.heat.concave_right_sign, b.heat.concave) << "h = " << h;
    EXPECT_GT(double(b.ii.concave_right_sign), 0.75 * double(b.ii.concave)) << "h = " << h;
    EXPECT_LT(b.heat.max, b.ii.max) << "h = " << h;
    if (h == steps.front()) {
      const Both default_ii = heat_and_ii_errors(goursat, h, 1.5, 2.0);
      EXPECT_LT(b.heat.max, default_ii.ii.max);
    }
  }
  EXPECT_GT(fitted_rate(steps, heat_mean), 0.3);
  EXPECT_GT(fitted_rate(steps, heat_max), 0.2);
  EXPECT_GT(fitted_rate(steps, ii_mean), 0.3);
  EXPECT_GT(fitted_rate(steps, ii_max), 0.2);
}

// A non-lattice translation of the Goursat surface and a rotation of an ellipsoid change the
// digitization, not the error statistics beyond their noise.
TEST(MeanCurvature, TranslationAndRotationLeaveErrorsStable) {
  const double h = 0.2;
  const Goursat_shape goursat;
  const Moved_shape moved(goursat, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.123, 0.456, 0.789) * h);
  const Both a = heat_and_ii_errors(goursat, h, 1.5), b = heat_and_ii_errors(moved, h, 1.5);
  std::cout << "Goursat h = " << h << ": L_h mean " << a.heat.mean << " / moved " << b.heat.mean << ", max " << a.heat.max
            << " / " << b.heat.max << "; II mean " << a.ii.mean << " / " << b.ii.mean << ", max " << a.ii.max << " / "
            << b.ii.max << "\n";
  EXPECT_NEAR(b.heat.mean, a.heat.mean, 0.1 * a.heat.mean);
  EXPECT_NEAR(b.heat.max, a.heat.max, 0.3 * a.heat.max);
  EXPECT_NEAR(b.ii.mean, a.ii.mean, 0.1 * a.ii.mean);
  EXPECT_NEAR(b.ii.max, a.ii.max, 0.3 * a.ii.max);
  const Ellipsoid_shape ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d(3.0, 2.0, 1.5));
  const Eigen::Matrix3d Q = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Moved_shape rotated(ellipsoid, Q, Eigen::Vector3d(0.05, -0.08, 0.03));
  const Both c = heat_and_ii_errors(ellipsoid, h, 0.5), d = heat_and_ii_errors(rotated, h, 0.5);
  std::cout << "ellipsoid h = " << h << ": L_h mean " << c.heat.mean << " / rotated " << d.heat.mean << "; II mean "
            << c.ii.mean << " / " << d.ii.mean << "\n";
  EXPECT_NEAR(d.heat.mean, c.heat.mean, 0.25 * c.heat.mean);
  EXPECT_NEAR(d.ii.mean, c.ii.mean, 0.25 * c.ii.mean);
}

TEST(MeanCurvature, EmbeddingLaplacianOfTheWrongSizeIsRejected) {
  Digital_surface s(gauss_digitize(test::unit_sphere(), 0.25));
  const Normal_map normals = s.mesh().add_property_map<Face_index, Vector_3>("f:up", Vector_3(0, 0, 1)).first;
  const Scalar_map H = test::add_scalar_map(s, "f:H");
  const Eigen::MatrixXd x = centroid_coordinates(s);
  ASSERT_EQ(std::size_t(x.rows()), s.number_of_surfels());
  // L x = -2 x on the unit sphere's centroids gives Ĥ = n̂ · x (here the z coordinate).
  mean_curvature_from_laplacian_of_embedding(s, Eigen::MatrixXd(-2.0 * x), normals, H);
  for (auto f : s.mesh().faces()) ASSERT_DOUBLE_EQ(H[f], x(Eigen::Index(f), 2));
  EXPECT_THROW(mean_curvature_from_laplacian_of_embedding(s, Eigen::MatrixXd(x.topRows(3)), normals, H), Input_error);
  EXPECT_THROW(mean_curvature_from_laplacian_of_embedding(s, Eigen::MatrixXd(x.leftCols(2)), normals, H), Input_error);
  Eigen::MatrixXd bad = x;
  bad(0, 0) = std::nan("");
  EXPECT_THROW(mean_curvature_from_laplacian_of_embedding(s, bad, normals, H), Input_error);
  EXPECT_THROW(centroid_coordinates(Digital_surface()), Input_error);
  // Without normals of its own, the surface can give neither n̂ nor μ.
  EXPECT_THROW(mean_curvature_from_laplacian_of_embedding(s, Eigen::MatrixXd(-2.0 * x), H), Input_error);
  EXPECT_THROW(estimate_heat_laplacian_mean_curvature(s, H), Input_error);
  // With them, the variant that reads the surface's normals gives the same Ĥ.
  s.set_normals(normals, {"up", 0.0, 0, 0.0});
  const Scalar_map H_own = test::add_scalar_map(s, "f:H_own");
  mean_curvature_from_laplacian_of_embedding(s, Eigen::MatrixXd(-2.0 * x), H_own);
  for (auto f : s.mesh().faces()) ASSERT_EQ(H_own[f], H[f]);
  EXPECT_THROW(estimate_heat_laplacian_mean_curvature(s, H, parameters::t_coefficient(0.0)), Input_error);
  EXPECT_THROW(estimate_heat_laplacian_mean_curvature(s, H, parameters::t(std::nan(""))), Input_error);
}

// II principal curvatures (ii_curvature.h): sphere of radius 2 (both -> 1/2), torus's outer
// equator (k1 = 1 / (R + r) along e_φ, k2 = 1 / r along e_z), and k1 <= k2 everywhere.
TEST(IntegralInvariantCurvatures, SphereAndTorusPrincipalCurvatures) {
  {
    const Sphere_shape sphere(Eigen::Vector3d::Zero(), 2.0);
    double previous = 1e9;
    for (double h : {0.2, 0.1, 0.05}) {
      Digital_surface s(gauss_digitize(sphere, h));
      const Scalar_map k1 = test::add_scalar_map(s, "f:k1"), k2 = test::add_scalar_map(s, "f:k2");
      const Normal_map d1 = test::add_vector_map(s, "f:d1"), d2 = test::add_vector_map(s, "f:d2");
      const II_summary summary = estimate_ii_principal_curvatures(s, k1, k2, d1, d2);
      EXPECT_EQ(summary.fallbacks, 0u);
      EXPECT_DOUBLE_EQ(summary.radius, 2.0 * std::cbrt(s.length_scale() * s.length_scale() * h));  // 2 L^(2/3) h^(1/3)
      double error = 0;
      for (auto f : s.mesh().faces()) {
        ASSERT_LE(k1[f], k2[f]);
        error += std::abs(k1[f] - 0.5) + std::abs(k2[f] - 0.5);
      }
      error /= 2.0 * double(s.number_of_surfels());
      std::cout << "II principal curvatures, sphere r = 2, h = " << h << ": mean error " << error << "\n";
      EXPECT_LT(error, previous);
      previous = error;
    }
    EXPECT_LT(previous, 0.1);
  }
  const Torus_shape torus(Eigen::Vector3d::Zero(), 2.0, 0.75);
  const double h = 0.05;
  Digital_surface s(gauss_digitize(torus, h));
  const Scalar_map k1 = test::add_scalar_map(s, "f:k1"), k2 = test::add_scalar_map(s, "f:k2");
  const Normal_map d1 = test::add_vector_map(s, "f:d1"), d2 = test::add_vector_map(s, "f:d2");
  estimate_ii_principal_curvatures(s, k1, k2, d1, d2, parameters::radius(0.5));
  const auto centroids = s.centroid_map();
  std::size_t count = 0;
  double k1_error = 0, k2_error = 0, d1_dot = 0, d2_dot = 0;
  for (auto f : s.mesh().faces()) {
    ASSERT_LE(k1[f], k2[f]);
    const Point_3& p = centroids[f];
    const double rho = std::hypot(p.x(), p.y());
    if (std::abs(p.z()) > 0.15 || rho < 2.5) continue;
    ++count;
    k1_error += std::abs(k1[f] - 1 / 2.75);
    k2_error += std::abs(k2[f] - 1 / 0.75);
    d1_dot += std::abs(d1[f] * Vector_3(-p.y() / rho, p.x() / rho, 0.0));
    d2_dot += std::abs(d2[f].z());
  }
  ASSERT_GT(count, 100u);
  std::cout << "II, torus outer equator: mean |k1 - 1/2.75| " << k1_error / count << ", |k2 - 1/0.75| " << k2_error / count
            << ", |d1.e_phi| " << d1_dot / count << ", |d2.e_z| " << d2_dot / count << "\n";
  EXPECT_LT(k1_error / double(count), 0.15);
  EXPECT_LT(k2_error / double(count), 0.15);
  EXPECT_GT(d1_dot / double(count), 0.95);
  EXPECT_GT(d2_dot / double(count), 0.95);
  // Bad radius: the same checks as the II normals.
  EXPECT_THROW(estimate_ii_principal_curvatures(s, k1, k2, d1, d2, parameters::radius(0.01)), Input_error);
  EXPECT_THROW(estimate_ii_principal_curvatures(s, k1, k2, d1, d2, parameters::radius_k(std::nan(""))), Input_error);
}


// The kernel's normal coherence (heat_kernel_normal_coherence). On a sphere of radius r, with
// u = 1 - cos θ, the kernel e^(-|x - y|²/4t) = e^(-a u), a = r²/2t, the area element ∝ du and
// n · n' = 1 - u, so c = 1 - E[u] = 1 - 1/a + 2/(e^(2a) - 1) (exactly, for the continuous sphere).
double sphere_coherence(double r, double t) {
  const double a = r * r / (2.0 * t);
  return 1.0 - 1.0 / a + 2.0 / std::expm1(2.0 * a);
}

TEST(KernelCoherence, SphereFollowsTheClosedForm) {
  const Digital_surface s = test::sphere_surface_with_true_normals(0.05);
  for (double t : {0.02, 0.08, 0.3}) {
    const Heat_laplacian L(s, parameters::t(t));
    const Eigen::VectorXd c = heat_kernel_normal_coherence(s, L);
    const double expected = sphere_coherence(1.0, t);
    std::cout << "t = " << t << ": coherence in [" << c.minCoeff() << ", " << c.maxCoeff() << "], closed form " << expected << "\n";
    // The digital measures μ integrate the area to O(h): within 2 % everywhere.
    EXPECT_NEAR(c.minCoeff(), expected, 0.02);
    EXPECT_NEAR(c.maxCoeff(), expected, 0.02);
  }
}

// A plate `thickness` voxels thick, 40 x 40 voxels wide (h = 1), with II normals.
Digital_surface plate_surface(int thickness) {
  Binary_volume<> v({0, 0, 0}, {44, 44, thickness + 4}, 1.0);
  for (int z = 2; z < 2 + thickness; ++z)
    for (int y = 2; y < 42; ++y)
      for (int x = 2; x < 42; ++x) v.set({x, y, z}, true);
  return test::surface_with_normals(std::move(v));
}

// The coherence on the plate's two large faces, 12 voxels or more from its rim (which then weighs
// less than e^(-144/4t)): the other face is the only other sheet in reach.
std::vector<double> face_coherence(const Digital_surface& s, double t) {
  const Heat_laplacian L(s, parameters::t(t));
  const Eigen::VectorXd c = heat_kernel_normal_coherence(s, L);
  std::vector<double> inner;
  const auto centroids = s.centroid_map();
  const auto trivial = s.trivial_normal_map();
  for (auto f : s.mesh().faces()) {
    const Point_3& p = centroids[f];
    if (std::abs(trivial[f].z()) == 1 && p.x() > 14 && p.x() < 30 && p.y() > 14 && p.y() < 30)
      inner.push_back(c[Eigen::Index(std::size_t(f))]);
  }
  return inner;
}

TEST(KernelCoherence, FacingSheetsOfAThinPlateAreFound) {
  // t = 4 voxel²: the other face, d voxels away, weighs w = e^(-d²/4t) of a face's own mass,
  // with the opposite normal: c = (1 - w) / (1 + w). d = 3: w = 0.57, c = 0.27 (facing);
  // d = 12: w = 1.2e-4, c = 0.9998 (flat, alone).
  const std::vector<double> thin = face_coherence(plate_surface(3), 4.0);
  const std::vector<double> thick = face_coherence(plate_surface(12), 4.0);
  ASSERT_GT(thin.size(), 400u);
  ASSERT_EQ(thin.size(), thick.size());
  const double w3 = std::exp(-9.0 / 16.0), w12 = std::exp(-144.0 / 16.0);
  for (double c : thin) EXPECT_NEAR(c, (1 - w3) / (1 + w3), 0.05);
  for (double c : thick) EXPECT_NEAR(c, (1 - w12) / (1 + w12), 0.01);
}

TEST(KernelCoherence, TheRegistryCountsIncoherentSurfels) {
  Digital_surface s = plate_surface(3);
  Mean_curvature_parameters p;
  p.t = 4.0;
  auto H = test::add_scalar_map(s, "f:mean_curvature");
  auto coherence = test::add_scalar_map(s, "f:kernel_coherence", 2.0);
  p.kernel_coherence_map = coherence;
  const Report on = estimate_mean_curvature("lh", s, p, H);
  const std::vector<double> faces = face_coherence(s, 4.0);
  std::size_t below = 0;
  for (auto f : s.mesh().faces()) below += coherence[f] < 0.5;
  EXPECT_EQ(std::get<long long>(*on.find("incoherent_kernel_surfels")), (long long)below);
  EXPECT_GE(below, faces.size());  // at least the two large faces' inner parts
  EXPECT_TRUE(std::get<bool>(*on.find("kernel_coherence_checked")));
  p.kernel_coherence = false;
  const Report off = estimate_mean_curvature("lh", s, p, H);
  EXPECT_FALSE(std::get<bool>(*off.find("kernel_coherence_checked")));
  EXPECT_EQ(off.find("incoherent_kernel_surfels"), nullptr);
}

}  // namespace
