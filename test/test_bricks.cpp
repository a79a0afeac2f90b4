// Bricks with halos (volume/bricks.h): the owned boxes tile the volume, the halo follows the
// radius and the reach, and the pipeline on bricks gives the whole volume's results.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <map>
#include <tuple>

#include "dlap/applications/mean_curvature.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/support/errors.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/volume/bricks.h"

namespace {

using namespace dlap;

// A gyroid sheet |sin x cos y + sin y cos z + sin z cos x| <= 0.6 of period `period` voxels: thin
// walls and tunnels that every brick cuts through.
Binary_volume<> gyroid_sheet(int side, int period) {
  Binary_volume<> v({0, 0, 0}, {side, side, side}, 1.0);
  const double w = 2 * M_PI / period;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const double x = w * i, y = w * j, z = w * k;
        const double g = std::sin(x) * std::cos(y) + std::sin(y) * std::cos(z) + std::sin(z) * std::cos(x);
        v.set({i, j, k}, std::abs(g) <= 0.6);
      }
  return v;
}

TEST(Bricks, OwnedBoxesTileTheVolumeAndReadBoxesAddTheHaloClipped) {
  const Lattice_point lower{-7, 3, 11};
  const std::array<int, 3> dims{50, 37, 23}, halo{5, 4, 9};
  const std::vector<Brick> bricks = make_bricks(lower, dims, 16, halo);
  ASSERT_EQ(bricks.size(), 4u * 3u * 2u);  // ceil(50/16) x ceil(37/16) x ceil(23/16)
  // Every voxel of the box is owned exactly once.
  std::vector<int> owners(std::size_t(dims[0]) * dims[1] * dims[2], 0);
  for (const Brick& b : bricks) {
    for (int z = b.lower[2]; z < b.lower[2] + b.dims[2]; ++z)
      for (int y = b.lower[1]; y < b.lower[1] + b.dims[1]; ++y)
        for (int x = b.lower[0]; x < b.lower[0] + b.dims[0]; ++x)
          ++owners[std::size_t(x - lower[0]) + dims[0] * (std::size_t(y - lower[1]) + dims[1] * std::size_t(z - lower[2]))];
    for (std::size_t a = 0; a < 3; ++a) {  // read = owned grown by the halo, inside the box
      EXPECT_EQ(b.read_lower[a], std::max(lower[a], b.lower[a] - halo[a]));
      EXPECT_EQ(b.read_lower[a] + b.read_dims[a], std::min(lower[a] + dims[a], b.lower[a] + b.dims[a] + halo[a]));
    }
  }
  EXPECT_TRUE(std::all_of(owners.begin(), owners.end(), [](int n) { return n == 1; }));
  // x fastest: the second brick follows along x, the last one ends at the box's corner.
  EXPECT_EQ(bricks[1].lower, (Lattice_point{lower[0] + 16, lower[1], lower[2]}));
  EXPECT_EQ(bricks.back().dims, (std::array<int, 3>{50 - 48, 37 - 32, 23 - 16}));

  EXPECT_THROW(make_bricks(lower, dims, 0, halo), Input_error);
  EXPECT_THROW(make_bricks(lower, {50, 0, 23}, 16, halo), Input_error);
  EXPECT_THROW(make_bricks(lower, dims, 16, {5, -1, 9}), Input_error);
}

TEST(Bricks, HaloIsTheRadiusPlusTheReachInVoxelsPlusTwo) {
  // ρ = sqrt(4 t ln(1/ε)) (every weight beyond it is below ε): 8.58 for t = 0.5, ε = 1e-16.
  const double rho = std::sqrt(4 * 0.5 * std::log(1e16));
  EXPECT_EQ(brick_halo_voxels(3.0, 0.5, {1, 1, 1}), (std::array<int, 3>{14, 14, 14}));  // 3 + 9 + 2
  EXPECT_EQ(brick_halo_voxels(3.0, 0.5, {1, 1, 2})[2], int(std::ceil((3.0 + rho) / 2)) + 2);  // 6 + 2
  EXPECT_EQ(brick_halo_voxels(0.3, 0.0, {0.1, 0.1, 0.1}), (std::array<int, 3>{5, 5, 5}));  // normals alone: 3 + 2
  EXPECT_THROW(brick_halo_voxels(-1, 0.5, {1, 1, 1}), Input_error);
  EXPECT_THROW(brick_halo_voxels(3, std::nan(""), {1, 1, 1}), Input_error);
  EXPECT_THROW(brick_halo_voxels(3, 0.5, {1, 0, 1}), Input_error);
}

TEST(Bricks, BrickVolumeKeepsTheLatticeAndRefusesABoxOutside) {
  Binary_volume<> v({2, 3, 4}, {6, 5, 4}, {0.5, 0.5, 1.5}, {1, 2, 3});
  v.set({3, 4, 5}, true);
  v.set({7, 7, 7}, true);
  const Brick b = make_bricks(v.lower(), v.dims(), 3, {1, 1, 1})[0];  // owns [2,5) x [3,6) x [4,7)
  const Binary_volume<> part = brick_volume(v, b);
  EXPECT_EQ(part.lower(), b.read_lower);
  EXPECT_EQ(part.count(), 1u);  // (7, 7, 7) is outside the read box [2,6) x [3,7) x [4,8)
  EXPECT_TRUE(part.contains({3, 4, 5}));
  EXPECT_EQ(part.center({3, 4, 5}), v.center({3, 4, 5}));
  Brick outside = b;
  outside.read_lower[0] = 1;
  EXPECT_THROW(brick_volume(v, outside), Input_error);
}

// Normal, μ and Ĥ_{L_h} of every surfel of the whole volume, by surfel.
struct Surfel_values {
  Vector_3 normal;
  double mu = 0, H = 0;
};
using Surfel_key = std::tuple<int, int, int, int, int>;
Surfel_key key_of(const Surfel& s) { return {s.voxel[0], s.voxel[1], s.voxel[2], s.axis, s.sign}; }

// The pipeline on a surface: II normals of radius R, μ, L_h at time t (explicit parameters, not
// the defaults, which depend on the whole shape), Ĥ_{L_h}; the values of the surfels `keep` says.
template <class Keep>
std::map<Surfel_key, Surfel_values> pipeline(Binary_volume<> volume, double R, double t, Keep keep) {
  Digital_surface surface(std::move(volume));
  estimate_normals(surface, Normal_estimator::ii, parameters::radius(R));
  const Heat_laplacian L(surface, parameters::t(t));
  auto H = surface.mesh().add_property_map<Face_index, double>("f:test_H", 0.0).first;
  estimate_heat_laplacian_mean_curvature(surface, L, H);
  const auto surfels = surface.surfel_map();
  const auto normals = surface.normal_map();
  const auto mu = surface.measure_map();
  std::map<Surfel_key, Surfel_values> values;
  for (Face_index f : surface.mesh().faces())
    if (keep(surfels[f])) values[key_of(surfels[f])] = {normals[f], mu[f], H[f]};
  return values;
}

// The largest differences between the bricks' values of their own surfels and the whole volume's.
struct Brick_differences {
  std::size_t owned = 0;  // surfels owned, over all bricks
  double normal = 0, mu = 0, H = 0;
};
Brick_differences bricked_against_whole(const Binary_volume<>& whole, const std::map<Surfel_key, Surfel_values>& reference,
                                        double R, double t, const std::array<int, 3>& halo) {
  Brick_differences d;
  for (const Brick& b : make_bricks(whole.lower(), whole.dims(), 24, halo)) {
    const auto part = pipeline(brick_volume(whole, b), R, t, [&](const Surfel& s) { return b.owns(s); });
    for (const auto& [key, v] : part) {
      const Surfel_values& w = reference.at(key);  // throws if a brick's surfel is not the whole's
      d.normal = std::max(d.normal, std::sqrt((v.normal - w.normal).squared_length()));
      d.mu = std::max(d.mu, std::abs(v.mu - w.mu));
      d.H = std::max(d.H, std::abs(v.H - w.H));
    }
    d.owned += part.size();
  }
  return d;
}

TEST(Bricks, NormalsMeasuresAndLhCurvatureOnBricksEqualTheWholeVolume) {
  const double R = 3, t = 0.5;  // voxel units (h = 1)
  const Binary_volume<> whole = gyroid_sheet(56, 28);
  const auto reference = pipeline(whole, R, t, [](const Surfel&) { return true; });
  double max_H = 0;
  for (const auto& [key, v] : reference) max_H = std::max(max_H, std::abs(v.H));

  // Bricks of 24 voxels (cutting walls and tunnels of the period-28 sheet) with the halo of R and ρ.
  const Brick_differences d = bricked_against_whole(whole, reference, R, t, brick_halo_voxels(R, t, whole.spacing()));
  EXPECT_EQ(d.owned, reference.size());  // every surfel owned once (keys are unique within a brick)
  EXPECT_EQ(d.normal, 0.0);              // the same voxels in the same order: the same bits
  EXPECT_EQ(d.mu, 0.0);
  EXPECT_LE(d.H, 1e-12 * max_H);         // L_h's sums over another lattice: rounding only

  // The checks can fail. A halo for the normals alone (R + 2 voxels) cuts L_h's kernel where its
  // weight is still e^(-5^2 / 4t) = 4e-6 of its peak (measured: Ĥ moves by 4e-4 of its largest
  // value, against 8e-14 with the full halo). A halo of 2 voxels cuts the II balls (radius 3):
  // the normals change (measured: by 0.22).
  const double short_H = bricked_against_whole(whole, reference, R, t, brick_halo_voxels(R, 0.0, whole.spacing())).H;
  const double short_normal = bricked_against_whole(whole, reference, R, t, {2, 2, 2}).normal;
  EXPECT_GT(short_H, 1e-8 * max_H);
  EXPECT_GT(short_normal, 1e-3);
  std::printf("%zu surfels; max |dH| / max |H|: %.3g with the halo, %.3g with R's alone; max |dn| with 2 voxels: %.3g\n",
              reference.size(), d.H / max_H, short_H / max_H, short_normal);
}

}  // namespace
