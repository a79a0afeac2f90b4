// Tests of voronoi_covariance.h: the clipped ball against analytic moments (the icosahedron,
// its half, a lattice cube), against CGAL::compute_vcm on points in general position, and its
// independence from neighbour order and thread count.
#include "dlap/estimation/voronoi_covariance.h"

#include <CGAL/vcm_estimate_normals.h>
#include <gtest/gtest.h>

#include "dlap/support/errors.h"
#include "dlap/support/parallel.h"
#if DLAP_HAS_TBB
#include <tbb/task_arena.h>
#endif

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace dlap;

const double phi = (1.0 + std::sqrt(5.0)) / 2.0;

// ∫ |x|² over the regular icosahedron of in-radius R: edge a = 2√3 R / φ², volume
// 5 (3 + √5) a³ / 12, moment of inertia about an axis φ² V a² / 10 = (2/3) ∫ |x|².
double icosahedron_second_moment(double R) {
  const double a = 2.0 * std::sqrt(3.0) * R / (phi * phi);
  const double volume = 5.0 * (3.0 + std::sqrt(5.0)) * a * a * a / 12.0;
  return 1.5 * phi * phi / 10.0 * volume * a * a;
}

void expect_diagonal(const Covariance_3& c, double diagonal, double tolerance) {
  EXPECT_NEAR(c[0], diagonal, tolerance);
  EXPECT_NEAR(c[3], diagonal, tolerance);
  EXPECT_NEAR(c[5], diagonal, tolerance);
  for (int k : {1, 2, 4}) EXPECT_NEAR(c[k], 0.0, tolerance);
}

TEST(VoronoiCovariance, AloneIsTheIcosahedronsIsotropicMoment) {
  for (double R : {1.0, 0.03, 250.0}) {
    const double m = icosahedron_second_moment(R) / 3;
    expect_diagonal(clipped_ball_covariance(Point_3(1, -2, 3), {}, R), m, 1e-12 * m);
  }
}

TEST(VoronoiCovariance, ANeighbourAtTheCentreKeepsHalf) {
  // The icosahedron is symmetric under x → −x: a bisector through the centre halves every moment.
  const double R = 2.0, m = icosahedron_second_moment(R) / 3;
  const Covariance_3 c = clipped_ball_covariance(Point_3(0, 0, 0), {Point_3(1e-9, 0, 0)}, R);
  expect_diagonal(c, m / 2, 1e-7 * m);
  // A neighbour beyond twice the circumradius (1.2584 R) does not cut.
  expect_diagonal(clipped_ball_covariance(Point_3(0, 0, 0), {Point_3(0, 0, 2.52 * R)}, R), m, 1e-12 * m);
}

std::vector<Point_3> cubic_lattice(int n, double a) {
  std::vector<Point_3> points;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) points.emplace_back(a * i, a * j, a * k);
  return points;
}

TEST(VoronoiCovariance, ALatticeCellIsItsCube) {
  // The cell of a cubic lattice of step a is the cube of side a, inside the icosahedron when
  // its half-diagonal √3 a / 2 is below R: ∫ x² = a⁵ / 12. Any superset of the neighbours, in
  // any order, gives the same cell (the cospherical corners are a degenerate Delaunay case).
  const double a = 0.1, R = 0.1, cube = std::pow(a, 5) / 12;
  std::vector<Point_3> lattice = cubic_lattice(5, a);
  const Point_3 centre(2 * a, 2 * a, 2 * a);
  lattice.erase(std::find(lattice.begin(), lattice.end(), centre));
  const Covariance_3 c = clipped_ball_covariance(centre, lattice, R);
  expect_diagonal(c, cube, 1e-12 * cube);
  std::shuffle(lattice.begin(), lattice.end(), std::mt19937(7));
  const Covariance_3 shuffled = clipped_ball_covariance(centre, lattice, R);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(shuffled[k], c[k], 1e-14 * cube);

  const std::vector<Covariance_3> all = voronoi_covariances(cubic_lattice(5, a), R);
  expect_diagonal(all[2 * 25 + 2 * 5 + 2], cube, 1e-12 * cube);  // the interior point (2, 2, 2)
}

// Points in general position near a sphere: CGAL's quickhull is sound there, so
// CGAL::compute_vcm (no convolution) is an independent second implementation.
TEST(VoronoiCovariance, EqualsCgalsComputeVcmInGeneralPosition) {
  std::mt19937 random(3);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  std::vector<Point_3> points;
  for (int i = 0; i < 400; ++i) {
    const Vector_3 d(gauss(random), gauss(random), gauss(random));
    const double r = 1.0 + noise(random);
    points.push_back(CGAL::ORIGIN + d * (r / std::sqrt(d.squared_length())));
  }
  const double R = 0.3;
  std::vector<std::array<double, 6>> expected;
  CGAL::compute_vcm(points, expected, R, 0.0);
  const std::vector<Covariance_3> covariances = voronoi_covariances(points, R);
  ASSERT_EQ(covariances.size(), expected.size());
  const double scale = icosahedron_second_moment(R);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 6; ++k) ASSERT_NEAR(covariances[i][k], expected[i][k], 1e-10 * scale) << i << " " << k;
}

#if DLAP_HAS_TBB
TEST(VoronoiCovariance, DoesNotDependOnTheNumberOfThreads) {
  std::vector<Point_3> points = cubic_lattice(12, 0.05);
  for (std::size_t i = 0; i < points.size(); i += 7) points[i] = points[i] + Vector_3(1e-3, -2e-3, 0.5e-3);
  std::vector<Covariance_3> serial;
  tbb::task_arena(1).execute([&] { serial = voronoi_covariances(points, 0.2); });
  EXPECT_EQ(voronoi_covariances(points, 0.2), serial);
}
#endif

TEST(VoronoiCovariance, RefusesDuplicatesAndBadRadii) {
  EXPECT_THROW(voronoi_covariances({Point_3(0, 0, 0), Point_3(1, 0, 0), Point_3(0, 0, 0)}, 1.0), Input_error);
  EXPECT_THROW(clipped_ball_covariance(Point_3(0, 0, 0), {Point_3(0, 0, 0)}, 1.0), Input_error);
  for (double R : {0.0, -1.0, std::nan(""), double(INFINITY)})
    EXPECT_THROW(voronoi_covariances({Point_3(0, 0, 0), Point_3(1, 0, 0)}, R), Input_error);
}

}  // namespace
