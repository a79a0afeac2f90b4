// Tests of corrected_curvature.h: the corrected normal current measures (CNC, ICNC) and Ĥ from
// their ball ratio, with II normals, on spheres, the Goursat surface, moved shapes, bad input.
#include "dlap/estimation/corrected_curvature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "dlap/support/convergence.h"
#include "dlap/volume/digitization.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"
#include "fixtures.h"

namespace {

using namespace dlap;
using test::Scalar_map;
using Normal_map = test::Vector_map;

using test::Moved_shape;  // the shape rotated by Q, then moved by c

struct Corrected_errors {
  double mean = 0, max = 0;
  std::size_t concave = 0, concave_wrong_sign = 0;  // surfels with true H < -0.05, and those with Ĥ >= 0
  std::size_t surfels = 0;
};

// Corrected_errors of Ĥ (CNC or ICNC) against H(ξ(ṡ)), with II normals of radius 3 h^(1/3) (DGtal's
// comparison setting: the smoother normals suit the corrected measures).
Corrected_errors corrected_errors(const Implicit_shape& shape, double h, Corrected_normal_field field, const Named_parameters& np = {}) {
  // The article's rules (L = 1), as DGtal's reference values use them.
  Digital_surface s = test::shape_surface(shape, h, Normal_estimator::ii, parameters::length_scale(1.0).radius_k(3.0));
  const Scalar_map H = test::add_scalar_map(s, "f:corrected_mean_curvature");
  const Corrected_curvature_summary summary =
      estimate_corrected_mean_curvatures(s, H, field, np.length_scale_value() ? np : np.length_scale(1.0));
  EXPECT_EQ(summary.degenerate, 0u);
  const auto centroids = s.centroid_map();
  Corrected_errors e;
  e.surfels = s.number_of_surfels();
  for (auto f : s.mesh().faces()) {
    const Point_3& p = centroids[f];
    const double truth = shape.mean_curvature(shape.project(Eigen::Vector3d(p.x(), p.y(), p.z())));
    const double error = std::abs(H[f] - truth);
    e.mean += error;
    e.max = std::max(e.max, error);
    if (truth < -0.05) {
      ++e.concave;
      if (H[f] >= 0) ++e.concave_wrong_sign;
    }
  }
  e.mean /= double(e.surfels);
  return e;
}

const char* field_name(Corrected_normal_field field) { return field == Corrected_normal_field::constant ? "CNC" : "ICNC"; }

// On a face whose vertices x_i = r u_i lie on a sphere of radius r with the sphere's normals u_i,
// μ1 = 2 μ0 / r exactly (the interpolated x and u stay proportional): Ĥ = 1 / r.
TEST(CorrectedMeasures, FacesOnASphereGiveItsCurvatureExactly) {
  const double r = 2.0;
  auto on_sphere = [r](double theta, double phi) {
    return Eigen::Vector3d(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta));
  };
  // Counter-clockwise seen from outside: e_θ × e_φ points outward.
  const std::vector<Eigen::Vector3d> quad{on_sphere(0.3, 0.1), on_sphere(0.65, 0.05), on_sphere(0.7, 0.6), on_sphere(0.35, 0.5)};
  const std::vector<Eigen::Vector3d> triangle{on_sphere(0.3, 0.1), on_sphere(0.8, 0.4), on_sphere(0.4, 0.9)};
  for (const auto& x : {quad, triangle}) {
    std::vector<Eigen::Vector3d> u;
    for (const auto& p : x) u.push_back(p / r);
    double mu0, mu1;
    internal::interpolated_face_measures(x, u, mu0, mu1);
    EXPECT_GT(mu0, 0.0);
    EXPECT_NEAR(mu1 / (2 * mu0), 1 / r, 1e-12);
    // Reversed orientation, reversed normals: the same measures.
    std::vector<Eigen::Vector3d> xr(x.rbegin(), x.rend()), ur;
    for (const auto& p : xr) ur.push_back(-p / r);
    double mu0r, mu1r;
    internal::interpolated_face_measures(xr, ur, mu0r, mu1r);
    EXPECT_NEAR(mu0r, mu0, 1e-12);
    EXPECT_NEAR(mu1r, -mu1, 1e-12);  // seen from the other side, the sphere is concave
  }
}

// A single voxel of side h with its trivial normals: CNC area 6 h^2 and total μ1 = Σ_edges
// angle × length = 12 (π/2) h = 6 π h (twice the total mean curvature of a cube, 3 π h).
TEST(CorrectedMeasures, VoxelCubeHasTheCubesTotalMeanCurvature) {
  const double h = 0.5;
  Binary_volume<> volume({-1, -1, -1}, {3, 3, 3}, h);
  volume.set({0, 0, 0}, true);
  Digital_surface s(volume);
  ASSERT_EQ(s.number_of_surfels(), 6u);
  const Normal_map normals = test::add_vector_map(s, "f:trivial");
  estimate_trivial_normals(s, normals);
  const Scalar_map mu0 = test::add_scalar_map(s, "f:mu0"), mu1 = test::add_scalar_map(s, "f:mu1");
  compute_constant_corrected_measures(s.mesh(), normals, mu0, mu1);
  double area = 0, total = 0;
  for (auto f : s.mesh().faces()) {
    EXPECT_NEAR(mu0[f], h * h, 1e-15);
    EXPECT_NEAR(mu1[f], M_PI * h, 1e-14);  // 4 edges, half of (π/2) h each
    area += mu0[f];
    total += mu1[f];
  }
  EXPECT_NEAR(area, 6 * h * h, 1e-14);
  EXPECT_NEAR(total, 6 * M_PI * h, 1e-13);
  // Normals pointing inward (against the faces' orientation): μ0 < 0, μ1 unchanged (the arcs
  // between opposite normals turn about the same axes), so Ĥ = μ1 / 2μ0 changes sign.
  for (auto f : s.mesh().faces()) normals[f] = -normals[f];
  compute_constant_corrected_measures(s.mesh(), normals, mu0, mu1);
  for (auto f : s.mesh().faces()) {
    EXPECT_NEAR(mu0[f], -h * h, 1e-15);
    EXPECT_NEAR(mu1[f], M_PI * h, 1e-14);
  }
}

TEST(CorrectedCurvature, SphereOfRadiusTwoTendsToOneHalf) {
  const Sphere_shape sphere(Eigen::Vector3d::Zero(), 2.0);
  for (Corrected_normal_field field : {Corrected_normal_field::constant, Corrected_normal_field::interpolated}) {
    double previous_mean = 1e9, previous_max = 1e9;
    for (double h : {0.2, 0.1, 0.05}) {
      const Corrected_errors e = corrected_errors(sphere, h, field);
      std::cout << field_name(field) << " sphere r = 2, h = " << h << ": mean " << e.mean << ", max " << e.max << "\n";
      EXPECT_LT(e.mean, previous_mean) << field_name(field) << " h = " << h;
      EXPECT_LT(e.max, previous_max) << field_name(field) << " h = " << h;
      previous_mean = e.mean;
      previous_max = e.max;
    }
    EXPECT_LT(previous_mean, 0.005) << field_name(field);
    EXPECT_LT(previous_max, 0.02) << field_name(field);
  }
}

// Goursat surface (METHOD §7): positive fitted rates of both errors, every concave surfel
// (true H < -0.05) with a negative estimate, and DGtal 2.1's CNC accuracy (l∞ 0.099 at
// h = 0.3, 0.082 at h = 0.2, same II normals, R = h^(1/2)) matched with R = h^(1/3).
TEST(CorrectedCurvature, GoursatConvergesWithTheRightSigns) {
  const Goursat_shape goursat;
  const std::vector<double> steps{0.3, 0.2, 0.14};
  for (Corrected_normal_field field : {Corrected_normal_field::constant, Corrected_normal_field::interpolated}) {
    std::vector<double> means, maxima;
    for (double h : steps) {
      const Corrected_errors e = corrected_errors(goursat, h, field);
      std::cout << field_name(field) << " Goursat h = " << h << " (" << e.surfels << " surfels): mean " << e.mean << ", max "
                << e.max << ", concave " << e.concave << "\n";
      means.push_back(e.mean);
      maxima.push_back(e.max);
      EXPECT_GT(e.concave, 1000u);
      EXPECT_EQ(e.concave_wrong_sign, 0u) << field_name(field) << " h = " << h;
    }
    EXPECT_GT(fitted_rate(steps, means), 0.3) << field_name(field);
    EXPECT_GT(fitted_rate(steps, maxima), 0.3) << field_name(field);
    EXPECT_LT(maxima[0], 0.099) << field_name(field);
    EXPECT_LT(maxima[1], 0.082) << field_name(field);
  }
}

// Invariance: a non-lattice translation of the Goursat surface, and a rotation of an
// ellipsoid, change the digitization but not the error statistics beyond their noise.
TEST(CorrectedCurvature, TranslationAndRotationLeaveErrorsStable) {
  const double h = 0.2;
  const Goursat_shape goursat;
  const Moved_shape moved(goursat, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.123, 0.456, 0.789) * h);
  const Ellipsoid_shape ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d(3.0, 2.0, 1.5));
  const Eigen::Matrix3d Q = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Moved_shape rotated(ellipsoid, Q, Eigen::Vector3d(0.05, -0.08, 0.03));
  for (Corrected_normal_field field : {Corrected_normal_field::constant, Corrected_normal_field::interpolated}) {
    const Corrected_errors a = corrected_errors(goursat, h, field), b = corrected_errors(moved, h, field);
    std::cout << field_name(field) << " Goursat h = " << h << ": mean " << a.mean << " / moved " << b.mean << ", max "
              << a.max << " / " << b.max << "\n";
    EXPECT_NEAR(b.mean, a.mean, 0.1 * a.mean) << field_name(field);
    EXPECT_NEAR(b.max, a.max, 0.35 * a.max) << field_name(field);
    const Corrected_errors c = corrected_errors(ellipsoid, h, field), d = corrected_errors(rotated, h, field);
    std::cout << field_name(field) << " ellipsoid h = " << h << ": mean " << c.mean << " / rotated " << d.mean << ", max "
              << c.max << " / " << d.max << "\n";
    EXPECT_NEAR(d.mean, c.mean, 0.1 * c.mean) << field_name(field);
    EXPECT_NEAR(d.max, c.max, 0.3 * c.max) << field_name(field);
  }
}

TEST(CorrectedCurvature, ParallelEqualsSequentialAndSummaryIsFilled) {
  Digital_surface s = test::sphere_surface(0.1);
  const Scalar_map a = test::add_scalar_map(s, "f:a"), b = test::add_scalar_map(s, "f:b");
  const std::vector<std::string> properties = s.mesh().properties<Face_index>();
  const Corrected_curvature_summary sa = estimate_corrected_mean_curvatures(s, a, Corrected_normal_field::interpolated);
  estimate_corrected_mean_curvatures(s, b, Corrected_normal_field::interpolated, parameters::parallel(false));
  for (auto f : s.mesh().faces()) ASSERT_EQ(a[f], b[f]);
  EXPECT_DOUBLE_EQ(sa.radius, std::cbrt(s.length_scale() * s.length_scale() * 0.1));  // L^(2/3) h^(1/3)
  EXPECT_GE(sa.min_faces, 50u);  // π (R/h)^2 ≈ 68 surfels of area h^2 in a flat ball
  EXPECT_GE(sa.max_faces, sa.min_faces);
  // The measures μ0, μ1 stay inside the estimator: the surface gains no property.
  EXPECT_EQ(s.mesh().properties<Face_index>(), properties);
  EXPECT_DOUBLE_EQ(corrected_curvature_radius(0.1, parameters::radius(0.7)), 0.7);
  EXPECT_DOUBLE_EQ(corrected_curvature_radius(0.008, parameters::radius_k(2.0)), 0.4);
}

TEST(CorrectedCurvature, BadInputIsRejected) {
  Digital_surface s = test::sphere_surface(0.2);
  const Scalar_map H = test::add_scalar_map(s, "f:H");
  const double nan = std::nan("");
  for (const Named_parameters& np : {parameters::radius(0.0), parameters::radius(-1.0), parameters::radius(nan),
                                     parameters::radius_k(0.0), parameters::radius_k(nan)})
    EXPECT_THROW(estimate_corrected_mean_curvatures(s, H, Corrected_normal_field::constant, np), Input_error);
  // h now comes from the surface; the radius rule still rejects a bad one.
  EXPECT_THROW(corrected_curvature_radius(0.0), Input_error);
  EXPECT_THROW(corrected_curvature_radius(nan), Input_error);
  // An empty surface, and one without normals.
  EXPECT_THROW(estimate_corrected_mean_curvatures(Digital_surface(), H), Input_error);
  const Digital_surface bare(gauss_digitize(test::unit_sphere(), 0.2));
  EXPECT_THROW(estimate_corrected_mean_curvatures(bare, H), Input_error);
  // A zero normal, and a non-finite measure.
  Digital_surface zero_normals = s;
  zero_normals.set_normals(test::add_vector_map(zero_normals, "f:zero"), {"zero", 0.0, 0, 0.0});
  EXPECT_THROW(estimate_corrected_mean_curvatures(zero_normals, H), Input_error);
  EXPECT_THROW(estimate_corrected_mean_curvatures(zero_normals, H, Corrected_normal_field::interpolated), Input_error);
  const Scalar_map mu0 = test::add_scalar_map(s, "f:m0", 1.0), mu1 = test::add_scalar_map(s, "f:m1", 0.0);
  mu1[Face_index(3)] = nan;
  EXPECT_THROW(estimate_mean_curvatures_from_measures(s, mu0, mu1, H), Input_error);
}

// A ball whose μ0 is a sliver of π R² gives Ĥ = 0 and is counted, not μ1 / (2 μ0) (which
// would be 10^4 here); μ0 <= 0 is counted apart. Synthetic face measures: μ1 = h² / R per face.
TEST(CorrectedCurvature, BallsWithTooLittleAreaAreCountedNotDivided) {
  Digital_surface s = test::sphere_surface(0.1);
  const double h = 0.1, R = 0.3;
  const Scalar_map H = test::add_scalar_map(s, "f:H");
  const Scalar_map mu1 = test::add_scalar_map(s, "f:m1", h * h / R);
  // Surfel areas: every ball holds about π R² / h² faces, well above 5 % of π R².
  const Scalar_map full = test::add_scalar_map(s, "f:full", h * h);
  Corrected_curvature_summary summary = estimate_mean_curvatures_from_measures(s, full, mu1, H, parameters::radius(R));
  EXPECT_EQ(summary.small_area, 0u);
  EXPECT_EQ(summary.degenerate, 0u);
  EXPECT_NEAR(H[Face_index(0)], 1.0 / (2.0 * R), 0.1 / R);  // Σ w h²/R / (2 Σ w h²)
  // 10^-4 of that area: every ball below 5 % of π R².
  const Scalar_map sliver = test::add_scalar_map(s, "f:sliver", 1e-4 * h * h);
  summary = estimate_mean_curvatures_from_measures(s, sliver, mu1, H, parameters::radius(R));
  EXPECT_EQ(summary.small_area, s.number_of_surfels());
  EXPECT_EQ(summary.degenerate, 0u);
  for (Face_index f : s.mesh().faces()) ASSERT_EQ(H[f], 0.0);
  // Negative areas (normals opposite to the faces): degenerate, not small.
  const Scalar_map flipped = test::add_scalar_map(s, "f:flipped", -h * h);
  summary = estimate_mean_curvatures_from_measures(s, flipped, mu1, H, parameters::radius(R));
  EXPECT_EQ(summary.degenerate, s.number_of_surfels());
  EXPECT_EQ(summary.small_area, 0u);
}

}  // namespace
