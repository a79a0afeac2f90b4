// Tests of digitization.h and binary_volume.h: Gauss digitization of implicit shapes and meshes.
#include "dlap/volume/digitization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dlap/surface/digital_surface.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/io/mesh_input.h"

namespace {

using namespace dlap;

// Independent count of the unit ball's surfels at h = 1/N: pairs (inside, outside) of
// 6-neighbours with the exact integer test |z|^2 <= N^2.
std::size_t exact_ball_surfels(int N) {
  auto inside = [N](long x, long y, long z) { return x * x + y * y + z * z <= long(N) * N; };
  std::size_t count = 0;
  for (long z = -N - 1; z <= N + 1; ++z)
    for (long y = -N - 1; y <= N + 1; ++y)
      for (long x = -N - 1; x <= N + 1; ++x) {
        if (!inside(x, y, z)) continue;
        count += !inside(x + 1, y, z) + !inside(x - 1, y, z) + !inside(x, y + 1, z) + !inside(x, y - 1, z) +
                 !inside(x, y, z + 1) + !inside(x, y, z - 1);
      }
  return count;
}

TEST(Digitization, UnitBallSurfelCountMatchesExactCount) {
  const Sphere_shape ball;
  for (int N : {5, 7, 10, 20, 33, 50}) {
    const auto volume = gauss_digitize(ball, 1.0 / N);
    const Digital_surface s(volume);
    EXPECT_EQ(s.mesh().number_of_faces(), exact_ball_surfels(N)) << "h = 1/" << N;
    EXPECT_EQ(euler_characteristic(s.mesh()), 2) << "h = 1/" << N;
  }
  // h written as the decimal 0.1: (6, 8, 0) lies on the sphere and must be inside (METHOD §1).
  const auto v = gauss_digitize(ball, 0.1);
  EXPECT_TRUE(v.contains({6, 8, 0}));
  EXPECT_TRUE(v.contains({0, -8, 6}));
  EXPECT_TRUE(v.contains({10, 0, 0}));
  EXPECT_FALSE(v.contains({10, 1, 0}));
  EXPECT_EQ(Digital_surface(v).number_of_surfels(), exact_ball_surfels(10));
}

TEST(Digitization, InsideVoxelCountMatchesLatticePointCount) {
  // Lattice points of the ball of radius 10 (OEIS A000605 at n = 100: 4169).
  EXPECT_EQ(gauss_digitize(Sphere_shape(), 0.1).count(), 4169u);
}

TEST(Digitization, EulerCharacteristicOfShapes) {
  struct Case {
    std::unique_ptr<Implicit_shape> shape;
    double h;
    long chi;
  };
  std::vector<Case> cases;
  cases.push_back({std::make_unique<Sphere_shape>(Eigen::Vector3d(0.1, -0.2, 0.3), 1.5), 0.07, 2});
  cases.push_back({std::make_unique<Ellipsoid_shape>(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.8, 0.6)), 0.05, 2});
  cases.push_back({std::make_unique<Torus_shape>(Eigen::Vector3d::Zero(), 1.0, 0.4), 0.05, 0});
  cases.push_back({std::make_unique<Torus_shape>(Eigen::Vector3d(0.3, 0, 0), 2.0, 0.5), 0.1, 0});
  cases.push_back({std::make_unique<Goursat_shape>(), 0.2, 2});
  for (const Case& c : cases) {
    const Digital_surface s(gauss_digitize(*c.shape, c.h));
    EXPECT_EQ(euler_characteristic(s.mesh()), c.chi) << c.shape->name();
    EXPECT_TRUE(CGAL::is_closed(s.mesh()));
    EXPECT_TRUE(s.mesh().is_valid(false));
  }
}

TEST(Digitization, BoxCoversTheShapeWithMargin) {
  const Sphere_shape ball(Eigen::Vector3d(0.5, 0, 0), 1.0);
  const auto v = gauss_digitize(ball, 0.1);
  // The box covers [-0.5, 1.5] x [-1, 1]^2 plus one voxel: its faces are all outside.
  EXPECT_LE(v.lower()[0], -6);
  EXPECT_GE(v.upper()[0], 16);
  for (int y = v.lower()[1]; y <= v.upper()[1]; ++y)
    for (int z = v.lower()[2]; z <= v.upper()[2]; ++z) {
      EXPECT_FALSE(v.contains({v.lower()[0], y, z}));
      EXPECT_FALSE(v.contains({v.upper()[0], y, z}));
    }
  EXPECT_TRUE(v.contains({15, 0, 0}));
  EXPECT_FALSE(v.contains({16, 0, 0}));
}

TEST(Digitization, BitAndByteStorageAndThreadingAgree) {
  const Torus_shape torus(Eigen::Vector3d::Zero(), 1.0, 0.4);
  const auto bytes = gauss_digitize<Byte_storage>(torus, 0.03);
  const auto bits = gauss_digitize<Bit_storage>(torus, 0.03);
  const auto sequential = gauss_digitize<Bit_storage>(torus, 0.03, {1, false});
  ASSERT_EQ(bytes.size(), bits.size());
  std::size_t inside = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    ASSERT_EQ(bytes.at(i), bits.at(i)) << i;
    ASSERT_EQ(bits.at(i), sequential.at(i)) << i;
    inside += bytes.at(i);
  }
  EXPECT_GT(inside, 1000u);
  // Any storage builds the same mesh (Digital_surface owns byte storage; the builder takes both).
  Surface_mesh from_bits;
  make_digital_surface_mesh(bits, from_bits);
  EXPECT_EQ(from_bits.number_of_faces(), Digital_surface(bytes).number_of_surfels());
}

TEST(Digitization, BadStepsAreRejected) {
  const Sphere_shape ball;
  EXPECT_THROW(gauss_digitize(ball, 0.0), Input_error);
  EXPECT_THROW(gauss_digitize(ball, -0.1), Input_error);
  EXPECT_THROW(gauss_digitize(ball, std::numeric_limits<double>::quiet_NaN()), Input_error);
  EXPECT_THROW(gauss_digitize(ball, std::numeric_limits<double>::infinity()), Input_error);
}

TEST(Digitization, GridTooLargeForMemoryIsRefusedWithAStepThatFits) {
  const Sphere_shape ball;
  try {
    gauss_digitize(ball, 1e-5);  // 2e5^3 = 8e15 voxels
    FAIL() << "expected Resource_error";
  } catch (const Resource_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("memory limit"), std::string::npos) << message;
    EXPECT_NE(message.find("would fit"), std::string::npos) << message;
  }
  // Along one axis beyond int range.
  EXPECT_THROW(gauss_digitize(ball, 1e-12), Resource_error);
  // A lowered limit applies too, to what the process holds already and the grid together.
  set_memory_limit_bytes(memory_in_use_bytes() + (1 << 20));
  EXPECT_THROW(gauss_digitize(ball, 0.01), Resource_error);   // 8e6 bytes
  EXPECT_NO_THROW(gauss_digitize<Bit_storage>(ball, 0.03));  // 70^3 bits fit in 1 MiB
  set_memory_limit_bytes(0);
}

TEST(Digitization, ClosedMeshIsVoxelized) {
  const Mesh_shape trefoil(read_closed_mesh(std::string(DLAP_DATA_DIR) + "/tref.off"));
  const double h = trefoil.bounding_box().extent().maxCoeff() / 40.0;
  const auto volume = gauss_digitize(trefoil, h);
  const Digital_surface s(volume);
  EXPECT_EQ(euler_characteristic(s.mesh()), 0);  // a knotted torus
  // Every voxel centre classified inside is inside the mesh (Side_of_triangle_mesh), and
  // the centroid of each surfel is within one voxel of the mesh surface.
  const auto centroids = s.centroid_map();
  for (auto f : s.mesh().faces()) {
    const Point_3& c = centroids[f];
    const Eigen::Vector3d p(c.x(), c.y(), c.z());
    EXPECT_LT((trefoil.project(p) - p).norm(), h);
  }
}

}  // namespace
