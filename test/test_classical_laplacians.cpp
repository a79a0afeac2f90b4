// Tests of classical_laplacians.h: L_COT against an independent cotangent computation, on a
// planar grid where it is the 5-point stencil, and L_COMBI on the surfel graph.
#include "dlap/classical_laplacians.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "dlap/digitization.h"
#include "dlap/dual_triangulation.h"
#include "dlap/implicit_shapes.h"

namespace {

using namespace dlap;

// Γ of the digital unit ball at h = 0.2 with every vertex moved at random: a generic triangle mesh.
Surface_mesh random_triangle_mesh() {
  Surface_mesh mesh = make_dual_triangulation(make_digital_surface(gauss_digitize(Sphere_shape(), 0.2)).mesh);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  for (auto v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    mesh.point(v) = Point_3(p.x() + jitter(random), p.y() + jitter(random), p.z() + jitter(random));
  }
  return mesh;
}

TEST(CotangentLaplacian, MatchesAnIndependentComputation) {
  const Surface_mesh mesh = random_triangle_mesh();
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  cotangent_laplacian(mesh, Q, D);
  // Independent: every corner adds cot(angle) / 2 to the opposite edge, from dot and cross products.
  const Eigen::Index n = Eigen::Index(mesh.number_of_vertices());
  Eigen::MatrixXd reference = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd area = Eigen::VectorXd::Zero(n);
  for (auto f : mesh.faces()) {
    std::array<Eigen::Index, 3> id;
    std::array<Eigen::Vector3d, 3> p;
    int k = 0;
    for (auto v : vertices_around_face(mesh.halfedge(f), mesh)) {
      id[std::size_t(k)] = Eigen::Index(std::size_t(v));
      p[std::size_t(k)] = Eigen::Vector3d(mesh.point(v).x(), mesh.point(v).y(), mesh.point(v).z());
      ++k;
    }
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = p[std::size_t((c + 1) % 3)] - p[std::size_t(c)], w = p[std::size_t((c + 2) % 3)] - p[std::size_t(c)];
      const double cot = u.dot(w) / u.cross(w).norm();
      const Eigen::Index a = id[std::size_t((c + 1) % 3)], b = id[std::size_t((c + 2) % 3)];
      reference(a, b) += cot / 2, reference(b, a) += cot / 2;
      reference(a, a) -= cot / 2, reference(b, b) -= cot / 2;
      area[id[std::size_t(c)]] += (p[1] - p[0]).cross(p[2] - p[0]).norm() / 6;
    }
  }
  EXPECT_LT((Eigen::MatrixXd(Q) - reference).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((D - area).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_GT(D.minCoeff(), 0.0);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  EXPECT_LT((Q * ones).cwiseAbs().maxCoeff(), 1e-12);               // rows sum to zero
  EXPECT_LT((cotangent_laplacian(mesh) * ones).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((Eigen::MatrixXd(Q) - Eigen::MatrixXd(Q).transpose()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(CotangentLaplacian, IsTheFivePointStencilOnARegularGrid) {
  // (N+1)^2 points of step s, every square split along the same diagonal.
  const int N = 8;
  const double s = 0.25;
  Surface_mesh grid;
  std::vector<Vertex_index> v;
  for (int j = 0; j <= N; ++j)
    for (int i = 0; i <= N; ++i) v.push_back(grid.add_vertex(Point_3(i * s, j * s, 0.3)));
  auto at = [&](int i, int j) { return v[std::size_t(j * (N + 1) + i)]; };
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      grid.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      grid.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(grid);
  Eigen::MatrixXd f(Eigen::Index(grid.number_of_vertices()), 3);
  for (auto u : grid.vertices()) {
    const Point_3& p = grid.point(u);
    f.row(Eigen::Index(std::size_t(u))) << 2 * p.x() - p.y(), p.x() * p.x(), p.x() * p.x() + p.y() * p.y();
  }
  const Eigen::MatrixXd Lf = L * f;
  for (int j = 1; j < N; ++j)
    for (int i = 1; i < N; ++i) {
      const Eigen::Index r = Eigen::Index(std::size_t(at(i, j)));
      EXPECT_NEAR(Lf(r, 0), 0.0, 1e-12);  // linear functions: 0 away from the border
      EXPECT_NEAR(Lf(r, 1), 2.0, 1e-12);  // Δ x^2 = 2
      EXPECT_NEAR(Lf(r, 2), 4.0, 1e-12);
    }
}

TEST(CotangentLaplacian, RejectsQuadMeshes) {
  const Digital_surface s = make_digital_surface(gauss_digitize(Sphere_shape(), 0.5));
  EXPECT_THROW(cotangent_laplacian(s.mesh), Input_error);
}

TEST(CombinatorialLaplacian, SurfelGraph) {
  const Digital_surface cube = make_digital_surface(gauss_digitize(Sphere_shape(Eigen::Vector3d::Zero(), 0.1), 1.0));
  ASSERT_EQ(cube.mesh.number_of_faces(), 6u);  // a single voxel
  const Eigen::MatrixXd L(combinatorial_laplacian(cube.mesh));
  for (Eigen::Index i = 0; i < 6; ++i) {
    EXPECT_EQ(L(i, i), -4.0);  // each face of a cube touches four others
    EXPECT_EQ(L.row(i).sum(), 0.0);
  }
  EXPECT_EQ((L - L.transpose()).cwiseAbs().maxCoeff(), 0.0);
  const Digital_surface ball = make_digital_surface(gauss_digitize(Sphere_shape(), 0.1));
  const Eigen::SparseMatrix<double> B = combinatorial_laplacian(ball.mesh);
  EXPECT_EQ(B.rows(), Eigen::Index(ball.mesh.number_of_faces()));
  EXPECT_EQ((B * Eigen::VectorXd::Ones(B.rows())).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(B.nonZeros(), Eigen::Index(5 * ball.mesh.number_of_faces()));  // 4 linels per surfel
}

// L_MESH on Γ^P of the unit sphere (vertices exactly on the sphere): L z -> -2 z.
TEST(MeshHeatLaplacian, ConvergesOnTheProjectedDualOfTheSphere) {
  const Sphere_shape sphere;
  double previous = 1e9;
  for (double h : {0.1, 0.05, 0.025}) {
    const Digital_surface s = make_digital_surface(gauss_digitize(sphere, h));
    const Surface_mesh gamma_p = make_projected_dual_triangulation(s.mesh, [&](const Point_3& p) {
      const Eigen::Vector3d q = sphere.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
      return Point_3(q.x(), q.y(), q.z());
    });
    const Point_heat_laplacian L = mesh_heat_laplacian(gamma_p, 0.1 * std::cbrt(h), 1e-12);
    Eigen::MatrixXd z(Eigen::Index(gamma_p.number_of_vertices()), 1);
    for (auto v : gamma_p.vertices()) z(Eigen::Index(std::size_t(v)), 0) = gamma_p.point(v).z();
    const double error = (L.apply(z) + 2 * z).cwiseAbs().maxCoeff();
    std::cout << "L_MESH on Γ^P, h = " << h << ": l_inf error of z " << error << "\n";
    EXPECT_LT(error, previous);
    previous = error;
  }
  EXPECT_LT(previous, 0.005);  // 0.0148, 0.0052, 0.0018: about h^1.5
}

}  // namespace
