// Estimators on digital surfaces of anisotropic voxels (#17 item 3): the II normals (row sums
// of an ellipsoid of voxels, against the brute-force scan and the true normals), their
// measures (area), and CNC mean curvature, on the unit sphere digitized with h x h x 2h and
// h x 2h x 4h voxels, next to cubes of the same finest and coarsest sizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "dlap/estimation/corrected_curvature.h"
#include "dlap/estimation/normal_estimation.h"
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

}  // namespace
