// Tests of dlap/volume/resampling.h: anisotropic voxels resampled to cubes. Exact counts on a
// box, and on a ball of radius 10 sampled with voxels 0.5 x 0.5 x 1 and 0.5 x 0.5 x 2 the area
// (within 3 %) and the mean curvature of L_h (within 5 %) of the resampled surface.
#include "dlap/volume/resampling.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "dlap/applications/mean_curvature.h"
#include "dlap/support/errors.h"
#include "fixtures.h"

namespace {

using namespace dlap;

/// The voxels of index z centred at origin + spacing * z (per axis) inside the ball of
/// radius r centred at 0: a Gauss digitization with anisotropic voxels, written directly.
Binary_volume<> anisotropic_ball(double r, const std::array<double, 3>& spacing, std::array<double, 3>& origin) {
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) {
    const int half = int(std::ceil(r / spacing[a])) + 2;
    dims[a] = 2 * half + 1;
    origin[a] = -half * spacing[a];
  }
  Binary_volume<> v({0, 0, 0}, dims, 1.0);
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const double x = origin[0] + spacing[0] * i, y = origin[1] + spacing[1] * j, z = origin[2] + spacing[2] * k;
        if (x * x + y * y + z * z <= r * r) v.set({i, j, k}, true);
      }
  return v;
}

TEST(Resampling, ABoxKeepsItsSpanAlongFineAxesAndGrowsHalfwayAlongCoarseOnes) {
  // Inside: x in 2..4, y in 1..2, z in 1..3 of a 7 x 4 x 5 image with voxels 1 x 1 x 2.
  Binary_volume<> v({0, 0, 0}, {7, 4, 5}, 1.0);
  for (int z = 1; z <= 3; ++z)
    for (int y = 1; y <= 2; ++y)
      for (int x = 2; x <= 4; ++x) v.set({x, y, z}, true);
  const Binary_volume<> cubes = resample_to_cubes(v, {1, 1, 2}, 1.0, {10, 20, 30});
  EXPECT_EQ(cubes.dims(), (std::array<int, 3>{7, 4, 9}));  // z centres 0, 2, ..., 8 -> cubes 0..8
  EXPECT_EQ(cubes.h(), 1.0);
  EXPECT_EQ(cubes.origin(), (std::array<double, 3>{10, 20, 30}));
  // z: inside samples at 2, 4, 6, outside at 0 and 8; the cubes at 1 and 7 interpolate to 1/2.
  EXPECT_EQ(cubes.count(), 3u * 2u * 7u);
  EXPECT_TRUE(cubes.contains({2, 1, 1}));
  EXPECT_TRUE(cubes.contains({4, 2, 7}));
  EXPECT_FALSE(cubes.contains({4, 2, 8}));
  EXPECT_FALSE(cubes.contains({5, 2, 4}));
  // One bit per voxel gives the same set (written by one thread).
  Binary_volume<Bit_storage> bits({0, 0, 0}, {7, 4, 5}, 1.0);
  for (std::size_t i = 0; i < v.size(); ++i) bits.set_at(i, v.at(i));
  const Binary_volume<Bit_storage> bit_cubes = resample_to_cubes(bits, {1, 1, 2}, 1.0, {10, 20, 30});
  for (std::size_t i = 0; i < cubes.size(); ++i) ASSERT_EQ(bit_cubes.at(i), cubes.at(i)) << i;
}

TEST(Resampling, BadParametersAreRefused) {
  const Binary_volume<> v({0, 0, 0}, {3, 3, 3}, 1.0);
  EXPECT_THROW(resample_to_cubes(v, {1, 1, 0}, 1.0, {0, 0, 0}), Input_error);
  EXPECT_THROW(resample_to_cubes(v, {1, 1, 1}, std::nan(""), {0, 0, 0}), Input_error);
  const Binary_volume<> shifted({1, 0, 0}, {3, 3, 3}, 1.0);
  EXPECT_THROW(resample_to_cubes(shifted, {1, 1, 1}, 1.0, {0, 0, 0}), Input_error);
}

struct Ball_errors {
  double area, mean_curvature;  // relative
};

Ball_errors resampled_ball_errors(const std::array<double, 3>& spacing) {
  const double r = 10;
  std::array<double, 3> origin{};
  const Binary_volume<> v = anisotropic_ball(r, spacing, origin);
  const double h = std::min({spacing[0], spacing[1], spacing[2]});
  Digital_surface s = test::surface_with_normals(resample_to_cubes(v, spacing, h, origin));
  const double area = s.normals_info().area;
  const test::Scalar_map H = test::add_scalar_map(s, "f:mean_curvature");
  estimate_heat_laplacian_mean_curvature(s, H);
  double mean = 0;
  for (Face_index f : s.mesh().faces()) mean += H[f];
  mean /= double(s.number_of_surfels());
  return {area / (4 * M_PI * r * r) - 1, mean * r - 1};
}

TEST(Resampling, ABallSampledWithAnisotropicVoxelsKeepsItsAreaAndCurvature) {
  for (const std::array<double, 3>& spacing :
       {std::array<double, 3>{0.5, 0.5, 1.0}, std::array<double, 3>{0.5, 0.5, 2.0}, std::array<double, 3>{1.0, 0.5, 0.5}}) {
    SCOPED_TRACE(testing::Message() << spacing[0] << " x " << spacing[1] << " x " << spacing[2]);
    const Ball_errors e = resampled_ball_errors(spacing);
    EXPECT_LT(std::abs(e.area), 0.03) << e.area;
    EXPECT_LT(std::abs(e.mean_curvature), 0.05) << e.mean_curvature;
  }
}

}  // namespace
