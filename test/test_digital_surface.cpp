// Tests of digital_surface.h and dual_triangulation.h: the quad mesh ∂_h M and Γ, Γ^P.
#include "dlap/surface/digital_surface.h"

#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "dlap/surface/dual_triangulation.h"

namespace {

using namespace dlap;
namespace PMP = CGAL::Polygon_mesh_processing;

// A volume over the box [lo, hi]^3 filled by an integer predicate (exact, independent of
// any shape code).
Binary_volume<> volume_from(int lo, int hi, double h, const std::function<bool(int, int, int)>& inside) {
  Binary_volume<> v({lo, lo, lo}, {hi - lo + 1, hi - lo + 1, hi - lo + 1}, h);
  for (int z = lo; z <= hi; ++z)
    for (int y = lo; y <= hi; ++y)
      for (int x = lo; x <= hi; ++x) v.set({x, y, z}, inside(x, y, z));
  return v;
}

// Unit ball at h = 1/N: z inside iff |z|^2 <= N^2 (exact integers).
Binary_volume<> unit_ball(int N) {
  return volume_from(-N - 1, N + 1, 1.0 / N, [N](int x, int y, int z) { return x * x + y * y + z * z <= N * N; });
}

// Independent count of surfels: inside voxels times outside 6-neighbours.
std::size_t brute_force_surfels(const Binary_volume<>& v) {
  std::size_t count = 0;
  const Lattice_point lo = v.lower(), hi = v.upper();
  for (int z = lo[2] - 1; z <= hi[2] + 1; ++z)
    for (int y = lo[1] - 1; y <= hi[1] + 1; ++y)
      for (int x = lo[0] - 1; x <= hi[0] + 1; ++x) {
        if (!v.contains({x, y, z})) continue;
        const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& e : d) count += v.contains({x + e[0], y + e[1], z + e[2]}) ? 0 : 1;
      }
  return count;
}

std::size_t components(const Surface_mesh& mesh) {
  std::vector<std::size_t> ids(mesh.number_of_faces());
  return PMP::connected_components(mesh, CGAL::make_property_map(ids));
}

// The checks every digital surface must pass: valid, closed, manifold, CGAL's normals equal
// the trivial normals, centroids are the face barycentres.
void expect_valid_closed_manifold(const Surface_mesh& mesh) {
  EXPECT_TRUE(mesh.is_valid(false));
  EXPECT_TRUE(CGAL::is_closed(mesh));
  for (auto v : mesh.vertices()) EXPECT_FALSE(PMP::is_non_manifold_vertex(v, mesh));
  const auto trivial = trivial_normal_map(mesh);
  const auto centroid = centroid_map(mesh);
  for (auto f : mesh.faces()) {
    const Vector_3 n = PMP::compute_face_normal(f, mesh);
    EXPECT_NEAR((n - trivial[f]).squared_length(), 0.0, 1e-24);
    double c[3] = {0, 0, 0};
    int k = 0;
    for (auto v : vertices_around_face(mesh.halfedge(f), mesh)) {
      for (int a = 0; a < 3; ++a) c[a] += mesh.point(v)[a] / 4;
      ++k;
    }
    EXPECT_EQ(k, 4);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(c[a], centroid[f][a], 1e-12);
  }
}

void expect_dual_is_consistent(const Surface_mesh& quad, const Surface_mesh& gamma, bool smooth_shape = false);

TEST(DigitalSurface, SingleVoxelIsACube) {
  const auto v = volume_from(0, 0, 1.0, [](int, int, int) { return true; });
  const Digital_surface s = make_digital_surface(v);
  EXPECT_EQ(s.mesh.number_of_faces(), 6u);
  EXPECT_EQ(s.mesh.number_of_vertices(), 8u);
  EXPECT_EQ(s.mesh.number_of_edges(), 12u);
  EXPECT_EQ(euler_characteristic(s.mesh), 2);
  expect_valid_closed_manifold(s.mesh);
}

TEST(DigitalSurface, EmptySetIsAnError) {
  const auto v = volume_from(0, 3, 1.0, [](int, int, int) { return false; });
  EXPECT_THROW(make_digital_surface(v), Input_error);
}

TEST(DigitalSurface, FullBoxIsOneSphere) {
  const auto v = volume_from(0, 3, 1.0, [](int, int, int) { return true; });
  const Digital_surface s = make_digital_surface(v);
  EXPECT_EQ(s.mesh.number_of_faces(), 6u * 16u);
  EXPECT_EQ(euler_characteristic(s.mesh), 2);
  EXPECT_EQ(components(s.mesh), 1u);
  expect_valid_closed_manifold(s.mesh);
}

TEST(DigitalSurface, EdgeSharingVoxels) {
  const auto v = volume_from(0, 1, 1.0, [](int x, int y, int z) { return z == 0 && x == y; });
  // 6-connected inside: two separate cubes, the shared linel and its pointels split.
  const Digital_surface s6 = make_digital_surface(v);
  EXPECT_EQ(s6.mesh.number_of_vertices(), 16u);
  EXPECT_EQ(euler_characteristic(s6.mesh), 4);
  EXPECT_EQ(components(s6.mesh), 2u);
  expect_valid_closed_manifold(s6.mesh);
  // 18-connected inside: one sphere pinched along the linel (14 vertices, 2 edges on the linel).
  const Digital_surface s18 = make_digital_surface(v, {Adjacency::interior_18, true});
  EXPECT_EQ(s18.mesh.number_of_vertices(), 14u);
  EXPECT_EQ(euler_characteristic(s18.mesh), 2);
  EXPECT_EQ(components(s18.mesh), 1u);
  expect_valid_closed_manifold(s18.mesh);
}

TEST(DigitalSurface, CornerSharingVoxels) {
  const auto v = volume_from(0, 1, 1.0, [](int x, int y, int z) { return x == y && y == z; });
  for (Adjacency a : {Adjacency::interior_6, Adjacency::interior_18}) {
    const Digital_surface s = make_digital_surface(v, {a, true});
    EXPECT_EQ(s.mesh.number_of_vertices(), 16u);  // the shared pointel is split
    EXPECT_EQ(euler_characteristic(s.mesh), 4);
    EXPECT_EQ(components(s.mesh), 2u);
    expect_valid_closed_manifold(s.mesh);
  }
}

TEST(DigitalSurface, CheckerboardBlock) {
  // 3x3x3 block, voxels of even coordinate sum: 14 voxels touching only along edges.
  const auto v = volume_from(0, 2, 1.0, [](int x, int y, int z) { return (x + y + z) % 2 == 0; });
  const Digital_surface s6 = make_digital_surface(v);
  EXPECT_EQ(s6.mesh.number_of_faces(), 14u * 6u);
  EXPECT_EQ(euler_characteristic(s6.mesh), 28);  // 14 separate cubes
  EXPECT_EQ(components(s6.mesh), 14u);
  expect_valid_closed_manifold(s6.mesh);
  // 18-connected: one inside component; the centre voxel (1,1,1) is an enclosed outside
  // 6-component, so there are two surfaces (outer one and the cavity's cube).
  const Digital_surface s18 = make_digital_surface(v, {Adjacency::interior_18, true});
  EXPECT_EQ(components(s18.mesh), 2u);
  EXPECT_EQ(euler_characteristic(s18.mesh) % 2, 0);
  expect_valid_closed_manifold(s18.mesh);
}

TEST(DigitalSurface, SurfelCountMatchesBruteForceOnBalls) {
  for (int N : {5, 8, 10, 16, 25}) {
    const auto v = unit_ball(N);
    const Digital_surface s = make_digital_surface(v);
    EXPECT_EQ(s.mesh.number_of_faces(), brute_force_surfels(v)) << "h = 1/" << N;
    EXPECT_EQ(euler_characteristic(s.mesh), 2) << "h = 1/" << N;
    EXPECT_EQ(components(s.mesh), 1u);
    expect_valid_closed_manifold(s.mesh);
  }
}

TEST(DigitalSurface, TorusHasEulerCharacteristicZero) {
  // R = 1, r = 0.4 at h = 0.1, i.e. 10 and 4 in units of h.
  const auto v = volume_from(-16, 16, 0.1, [](int x, int y, int z) {
    const double q = std::sqrt(double(x * x + y * y)) - 10.0;
    return q * q + double(z * z) <= 16.0;
  });
  const Digital_surface s = make_digital_surface(v);
  EXPECT_EQ(euler_characteristic(s.mesh), 0);
  EXPECT_EQ(components(s.mesh), 1u);
  EXPECT_EQ(s.mesh.number_of_faces(), brute_force_surfels(v));
  expect_valid_closed_manifold(s.mesh);
}

TEST(DigitalSurface, SequentialAndParallelBuildsAgree) {
  const auto v = unit_ball(12);
  const Digital_surface a = make_digital_surface(v, {Adjacency::interior_6, true});
  const Digital_surface b = make_digital_surface(v, {Adjacency::interior_6, false});
  ASSERT_EQ(a.mesh.number_of_faces(), b.mesh.number_of_faces());
  const auto sa = surfel_map(a.mesh), sb = surfel_map(b.mesh);
  for (auto f : a.mesh.faces()) EXPECT_TRUE(sa[f] == sb[f]);
}

TEST(DigitalSurface, IndexMapsVoxelFacesBackToFaces) {
  const auto v = unit_ball(7);
  const Digital_surface s = make_digital_surface(v);
  const auto cells = surfel_map(s.mesh);
  for (auto f : s.mesh.faces()) {
    const auto g = s.index.face(cells[f]);
    ASSERT_TRUE(g.has_value());
    EXPECT_EQ(*g, f);
    // The opposite side of a surfel is never a surfel of the same voxel in the same direction.
    Surfel inner = cells[f];
    inner.sign = -inner.sign;
    inner.voxel[inner.axis] -= cells[f].sign;  // the voxel behind, facing back: inside, so no surfel
    if (v.contains(inner.voxel)) {
      EXPECT_FALSE(s.index.face(inner).has_value());
    }
  }
  EXPECT_FALSE(s.index.face({0, 0, 0}, 0, 1).has_value());          // centre voxel: no surfel
  EXPECT_FALSE(s.index.face({1000, 0, 0}, 0, 1).has_value());       // outside the box
}

// DGtal 2.1.1 on the unit ball at h = 0.2 (shared data): 486 surfels, same centroids and
// trivial normals.
TEST(DigitalSurface, MatchesDGtalOnUnitBall) {
  std::ifstream in(std::string(DLAP_DATA_DIR) + "/dgtal_unit_ball_h0.2.txt");
  ASSERT_TRUE(in.good());
  std::map<std::array<long, 3>, std::array<int, 3>> dgtal;  // centroid in units of h/2 -> normal
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double c[3], t[3];
    row >> c[0] >> c[1] >> c[2] >> t[0] >> t[1] >> t[2];
    dgtal[{std::lround(c[0] / 0.1), std::lround(c[1] / 0.1), std::lround(c[2] / 0.1)}] = {int(t[0]), int(t[1]), int(t[2])};
  }
  ASSERT_EQ(dgtal.size(), 486u);
  const Digital_surface s = make_digital_surface(unit_ball(5));
  ASSERT_EQ(s.mesh.number_of_faces(), 486u);
  const auto centroid = centroid_map(s.mesh);
  const auto normal = trivial_normal_map(s.mesh);
  for (auto f : s.mesh.faces()) {
    const std::array<long, 3> key{std::lround(centroid[f].x() / 0.1), std::lround(centroid[f].y() / 0.1),
                                  std::lround(centroid[f].z() / 0.1)};
    const auto it = dgtal.find(key);
    ASSERT_NE(it, dgtal.end());
    EXPECT_EQ(it->second[0], int(normal[f].x()));
    EXPECT_EQ(it->second[1], int(normal[f].y()));
    EXPECT_EQ(it->second[2], int(normal[f].z()));
  }
}

TEST(DigitalSurface, CentroidsHaveExactlyOneOddHalfCoordinate) {
  const Digital_surface s = make_digital_surface(unit_ball(9));
  const auto centroid = centroid_map(s.mesh);
  for (auto f : s.mesh.faces()) {
    int odd = 0;
    for (int a = 0; a < 3; ++a) {
      const double u = centroid[f][a] / (s.h / 2);
      EXPECT_NEAR(u, std::round(u), 1e-9);
      odd += std::abs(std::lround(u)) % 2;
    }
    EXPECT_EQ(odd, 1);
  }
}

TEST(DigitalSurface, TrivialAreaTendsToThreeHalvesOfTheSphere) {
  // Σ h^2 / 4π: 1.5136 at h = 1/10, then within 2e-3 of 3/2 (it oscillates, as digital counts do).
  auto ratio = [](int N) {
    return double(make_digital_surface(unit_ball(N)).mesh.number_of_faces()) / (N * double(N)) / (4 * M_PI);
  };
  const double coarse = std::abs(ratio(10) - 1.5);
  EXPECT_GT(coarse, 0.01);
  for (int N : {20, 40, 80}) EXPECT_LT(std::abs(ratio(N) - 1.5), 0.003) << "h = 1/" << N;
}

// Random voxel sets exercise every local configuration of the topology rule.
TEST(DigitalSurface, RandomVoxelSetsGiveClosedManifolds) {
  unsigned state = 12345;
  auto random_bit = [&state]() {
    state = state * 1103515245u + 12345u;
    return (state >> 16) & 1u;
  };
  for (int trial = 0; trial < 6; ++trial) {
    Binary_volume<> v({0, 0, 0}, {7, 7, 7}, 1.0);
    for (std::size_t i = 0; i < v.size(); ++i) v.set_at(i, random_bit());
    for (Adjacency a : {Adjacency::interior_6, Adjacency::interior_18}) {
      const Digital_surface s = make_digital_surface(v, {a, true});
      EXPECT_EQ(s.mesh.number_of_faces(), brute_force_surfels(v));
      expect_valid_closed_manifold(s.mesh);
      EXPECT_EQ(euler_characteristic(s.mesh) % 2, 0);
      expect_dual_is_consistent(s.mesh, make_dual_triangulation(s.mesh));
    }
  }
}

// ---------------------------------------------------------------- Γ and Γ^P

void expect_dual_is_consistent(const Surface_mesh& quad, const Surface_mesh& gamma, bool smooth_shape) {
  EXPECT_EQ(gamma.number_of_vertices(), quad.number_of_faces());
  EXPECT_EQ(gamma.number_of_faces(), 4 * quad.number_of_faces() - 2 * quad.number_of_vertices());
  EXPECT_TRUE(gamma.is_valid(false));
  EXPECT_TRUE(CGAL::is_closed(gamma));
  EXPECT_EQ(euler_characteristic(gamma), euler_characteristic(quad));
  for (auto v : gamma.vertices()) EXPECT_FALSE(PMP::is_non_manifold_vertex(v, gamma));
  // Every linel is an edge of Γ between the two surfels it separates.
  std::set<std::pair<std::size_t, std::size_t>> dual_edges;
  for (auto e : gamma.edges()) {
    std::size_t a = std::size_t(gamma.source(gamma.halfedge(e))), b = std::size_t(gamma.target(gamma.halfedge(e)));
    dual_edges.insert({std::min(a, b), std::max(a, b)});
  }
  for (auto e : quad.edges()) {
    const std::size_t a = std::size_t(quad.face(quad.halfedge(e))), b = std::size_t(quad.face(quad.opposite(quad.halfedge(e))));
    EXPECT_TRUE(dual_edges.count({std::min(a, b), std::max(a, b)})) << a << " " << b;
  }
  // Triangles face outwards: their normal agrees with the trivial normals of their corners
  // (adversarial voxel sets have flat or pinched umbrellas where both can vanish).
  const auto trivial = trivial_normal_map(quad);
  for (auto f : gamma.faces()) {
    const Vector_3 n = PMP::compute_face_normal(f, gamma);
    Vector_3 mean(0, 0, 0);
    for (auto v : vertices_around_face(gamma.halfedge(f), gamma)) mean = mean + trivial[Face_index(std::size_t(v))];
    if (smooth_shape) {
      EXPECT_GT(n * mean, 0.0);
    } else {
      EXPECT_GE(n * mean, 0.0);
    }
  }
}

TEST(DualTriangulation, GammaOfBallAndAdversarialSets) {
  const Digital_surface ball = make_digital_surface(unit_ball(10));
  expect_dual_is_consistent(ball.mesh, make_dual_triangulation(ball.mesh), true);
  const auto single = make_digital_surface(volume_from(0, 0, 1.0, [](int, int, int) { return true; }));
  const Surface_mesh octahedron = make_dual_triangulation(single.mesh);
  EXPECT_EQ(octahedron.number_of_faces(), 8u);
  expect_dual_is_consistent(single.mesh, octahedron);
  const auto edge = make_digital_surface(volume_from(0, 1, 1.0, [](int x, int y, int z) { return z == 0 && x == y; }),
                                         {Adjacency::interior_18, true});
  expect_dual_is_consistent(edge.mesh, make_dual_triangulation(edge.mesh));
  const auto block = make_digital_surface(volume_from(0, 3, 1.0, [](int x, int, int z) { return x < 3 || z < 2; }));
  expect_dual_is_consistent(block.mesh, make_dual_triangulation(block.mesh));
}

TEST(DualTriangulation, ProjectedGammaLiesOnTheSphere) {
  const Digital_surface s = make_digital_surface(unit_ball(10));
  const Surface_mesh gamma_p = make_projected_dual_triangulation(s.mesh, [](const Point_3& p) {
    const double r = std::sqrt(CGAL::squared_distance(p, Point_3(CGAL::ORIGIN)));
    return Point_3(p.x() / r, p.y() / r, p.z() / r);
  });
  expect_dual_is_consistent(s.mesh, gamma_p, true);
  for (auto v : gamma_p.vertices())
    EXPECT_NEAR(std::sqrt(CGAL::squared_distance(gamma_p.point(v), Point_3(CGAL::ORIGIN))), 1.0, 1e-14);
}

}  // namespace
