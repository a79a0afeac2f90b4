// Tests of internal/surface_walk.h: a walk reaches the connected part of the surface and no
// other (exact counts of boxes' surfels), stays on its sheet of a thin plate (against a Euclidean
// count on that sheet alone), and visits the same faces in the same order whatever the faces'
// numbering (spatial_order); the ball sums taking whole patches sum the same faces as face by
// face (a shell whose two sheets share the patches' cubes), equal to round-off.
#include "dlap/internal/surface_walk.h"
#include "dlap/internal/ball_sums.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "dlap/surface/digital_surface.h"

namespace {

using namespace dlap;

// The voxels of the boxes [lo, hi] (inclusive), in a volume over [-2, 24]^3, h = 0.5.
Digital_surface boxes(const std::vector<std::array<int, 6>>& list) {
  Binary_volume<> v({-2, -2, -2}, {27, 27, 27}, 0.5);
  for (const auto& b : list)
    for (int z = b[2]; z <= b[5]; ++z)
      for (int y = b[1]; y <= b[4]; ++y)
        for (int x = b[0]; x <= b[3]; ++x) v.set({x, y, z}, true);
  return Digital_surface(std::move(v));
}

std::vector<Eigen::Vector3d> centres(const Digital_surface& surface) {
  std::vector<Eigen::Vector3d> c(surface.number_of_surfels());
  const auto centroids = surface.centroid_map();
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = internal::to_eigen(centroids[Digital_surface::face(i)]);
  return c;
}

std::size_t face_with_centre(const std::vector<Eigen::Vector3d>& c, const Eigen::Vector3d& p) {
  for (std::size_t i = 0; i < c.size(); ++i)
    if ((c[i] - p).norm() < 1e-12) return i;
  ADD_FAILURE() << "no face has the centre " << p.transpose();
  return 0;
}

TEST(SurfaceWalk, ReachesItsComponentAndNoOther) {
  // A 3 x 4 x 5 box has 2 (12 + 15 + 20) = 94 surfels, a 2 x 2 x 2 box 24; they do not touch.
  const Digital_surface surface = boxes({{0, 0, 0, 2, 3, 4}, {10, 10, 10, 11, 11, 11}});
  ASSERT_EQ(surface.number_of_surfels(), 94u + 24u);
  const auto next = internal::quad_neighbours(surface.mesh());
  const auto c = centres(surface);
  internal::Surface_walk walk;
  std::size_t small = 0, large = 0;
  for (std::size_t s = 0; s < c.size(); ++s) {
    const std::size_t reached = walk.walk(next, std::uint32_t(s), [](std::uint32_t) { return true; });
    (c[s].x() > 4.0 ? small : large) += 1;
    EXPECT_EQ(reached, c[s].x() > 4.0 ? 24u : 94u) << "seed " << s;
  }
  EXPECT_EQ(small, 24u);
  EXPECT_EQ(large, 94u);
}

TEST(SurfaceWalk, StaysOnItsSheetOfAThinPlate) {
  // A plate one voxel (0.5) thick, 20 x 20 voxels: within 2.5 of the middle of its top, the
  // bottom sheet is 0.5 away, but the walk reaches it only around the rim, more than 5 away.
  const Digital_surface surface = boxes({{0, 0, 5, 19, 19, 5}});
  const auto next = internal::quad_neighbours(surface.mesh());
  const auto c = centres(surface);
  double top = c[0].z();
  for (const auto& q : c) top = std::max(top, q.z());
  const Eigen::Vector3d p(5.0, 5.0, top);
  const std::size_t seed = face_with_centre(c, p);
  const double r = 2.5;
  std::size_t on_top = 0, within = 0;
  for (const auto& q : c) {
    within += (q - p).norm() <= r;
    on_top += (q - p).norm() <= r && std::abs(q.z() - top) < 1e-12;
  }
  ASSERT_GT(within, on_top);  // the facing sheet is inside the ball
  internal::Surface_walk walk;
  std::vector<std::uint32_t> entered;
  walk.walk(next, std::uint32_t(seed), [&](std::uint32_t f) {
    if ((c[f] - p).norm() > r) return false;
    entered.push_back(f);
    return true;
  });
  EXPECT_EQ(entered.size(), on_top);
  for (std::uint32_t f : entered) EXPECT_NEAR(c[f].z(), top, 1e-12);
}

TEST(SurfaceWalk, SameFacesInTheSameOrderWhateverTheNumbering) {
  Binary_volume<> v({-9, -9, -9}, {19, 19, 19}, 0.1);
  for (int z = -9; z <= 9; ++z)
    for (int y = -9; y <= 9; ++y)
      for (int x = -9; x <= 9; ++x) v.set({x, y, z}, x * x + 2 * y * y + 3 * z * z <= 60);
  const Digital_surface surface(std::move(v));
  const auto next = internal::quad_neighbours(surface.mesh());
  const auto c = centres(surface);
  const auto order = internal::spatial_order(c, surface.h());
  // A permutation, and one that moves faces (the surfels are not in Morton order).
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::uint32_t> identity(order.size());
  std::iota(identity.begin(), identity.end(), 0u);
  ASSERT_EQ(sorted, identity);
  EXPECT_NE(order, identity);
  const auto moved = internal::renumbered(next, order);
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t e = 0; e < 4; ++e) ASSERT_EQ(order[moved[k][e]], next[order[k]][e]);
  std::vector<std::uint32_t> position(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) position[order[k]] = std::uint32_t(k);
  internal::Surface_walk walk, moved_walk;
  for (std::size_t s = 0; s < c.size(); s += 37) {
    std::vector<std::uint32_t> a, b;
    walk.walk(next, std::uint32_t(s), [&](std::uint32_t f) { return (c[f] - c[s]).norm() <= 0.35 && (a.push_back(f), true); });
    moved_walk.walk(moved, position[s], [&](std::uint32_t k) {
      return (c[order[k]] - c[s]).norm() <= 0.35 && (b.push_back(order[k]), true);
    });
    ASSERT_GT(a.size(), 20u);
    EXPECT_EQ(a, b) << "seed " << s;
  }
}

TEST(BallSums, PatchesSumTheSameFacesAsFaceByFace) {
  // A shell 2 voxels thick between radii 26 and 28 (h = 0.1): balls of 20 voxels hold both sheets,
  // the walk only its own.
  Binary_volume<> v({-30, -30, -30}, {61, 61, 61}, 0.1);
  for (int z = -30; z <= 30; ++z)
    for (int y = -30; y <= 30; ++y)
      for (int x = -30; x <= 30; ++x) {
        const int r2 = x * x + y * y + z * z;
        v.set({x, y, z}, r2 <= 28 * 28 && r2 > 26 * 26);
      }
  const Digital_surface surface(std::move(v));
  const std::size_t n = surface.number_of_surfels();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(0.5, 1.5);
  std::vector<double> m0(n), m1(n);
  for (std::size_t i = 0; i < n; ++i) m0[i] = uniform(random), m1[i] = uniform(random) - 1.0;
  const double h = surface.h(), r = 20 * h;
  const internal::Ball_sums by_face(surface, m0, m1, 0.0), by_patch(surface, m0, m1, 2 * internal::ball_patches_from_steps * h);
  ASSERT_EQ(by_face.order(), by_patch.order());
  const auto c = centres(surface);
  internal::Surface_walk walk;
  std::size_t reordered = 0;  // balls whose sums were added in another order: patches were taken
  for (std::size_t k = 0; k < n; k += 97) {
    const auto a = by_face.at(k, r, walk), b = by_patch.at(k, r, walk);
    reordered += a.m0 != b.m0 || a.m1 != b.m1;
    // Independent of both: the faces of this sheet (the same side of the mid-radius 27) within r.
    const std::size_t s = by_face.order()[k];
    const bool outer = c[s].norm() > 2.7;
    std::size_t sheet = 0;
    for (const auto& q : c) sheet += (q.norm() > 2.7) == outer && (q - c[s]).norm() + 0.071 <= r;
    EXPECT_GE(a.faces, sheet) << "seed " << s;
    EXPECT_LT(a.faces, sheet + sheet / 5) << "seed " << s;
    EXPECT_EQ(a.faces, b.faces) << "seed " << s;
    EXPECT_NEAR(a.m0, b.m0, 1e-12 * a.faces) << "seed " << s;
    EXPECT_NEAR(a.m1, b.m1, 1e-12 * a.faces) << "seed " << s;
  }
  EXPECT_GT(reordered, 0u);
}

}  // namespace
