// Tests of rloc_laplacian.h: L_R-LOC = Φ L_COT against a dense Φ, on a flat digital patch, on
// icospheres (exact vertices on the unit sphere) and on Γ^P of the digital unit sphere.
#include "dlap/operators/rloc_laplacian.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "dlap/support/convergence.h"
#include "dlap/volume/digitization.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/shapes/implicit_shapes.h"
#include "fixtures/icosphere.h"

namespace {

using namespace dlap;

Eigen::MatrixXd vertex_coordinates(const Surface_mesh& mesh) {
  Eigen::MatrixXd x(Eigen::Index(mesh.number_of_vertices()), 3);
  for (Vertex_index v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    x.row(Eigen::Index(std::size_t(v))) << p.x(), p.y(), p.z();
  }
  return x;
}

// Φ L_COT with Φ as a dense matrix, straight from the formulas of METHOD §6.
Eigen::MatrixXd dense_rloc(const Surface_mesh& mesh, double r, bool area_weights, const Eigen::MatrixXd& u) {
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  cotangent_laplacian(mesh, Q, D);
  const Eigen::MatrixXd x = vertex_coordinates(mesh);
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd phi(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      phi(i, j) = std::max(1.0 - (x.row(j) - x.row(i)).norm() / r, 0.0) * (area_weights ? D[j] : 1.0);
  const Eigen::VectorXd rows = phi.rowwise().sum();
  return rows.cwiseInverse().asDiagonal() * (phi * (D.cwiseInverse().asDiagonal() * (Q * u)));
}

// The icosphere of level 3 with its vertices moved at random: a generic closed triangle mesh.
Surface_mesh jittered_icosphere() {
  Surface_mesh mesh = internal::make_icosphere(3);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (Vertex_index v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    mesh.point(v) = Point_3(p.x() + jitter(random), p.y() + jitter(random), p.z() + jitter(random));
  }
  return mesh;
}

TEST(RlocLaplacian, MatchesADenseAverage) {
  const Surface_mesh mesh = jittered_icosphere();
  const Eigen::MatrixXd x = vertex_coordinates(mesh);
  Eigen::MatrixXd u(x.rows(), 3);
  u << x.col(2), x.col(0).cwiseProduct(x.col(1)), x.col(0).array().exp().matrix();
  for (bool area : {false, true}) {
    const Rloc_laplacian L(mesh, 0.3, area ? Rloc_weights::area : Rloc_weights::uniform);
    const Eigen::MatrixXd Lu = L.apply(u), reference = dense_rloc(mesh, 0.3, area, u);
    EXPECT_LT((Lu - reference).cwiseAbs().maxCoeff(), 1e-12 * reference.cwiseAbs().maxCoeff()) << "area " << area;
    // Several columns at once are the columns one by one (up to Eigen's use of FMA for blocks).
    EXPECT_LT((L.apply(u.col(1)) - Lu.col(1)).cwiseAbs().maxCoeff(), 1e-13 * Lu.col(1).cwiseAbs().maxCoeff());
  }
}

TEST(RlocLaplacian, DoesNotDependOnTheNumberOfThreads) {
  const Surface_mesh mesh = jittered_icosphere();
  const Eigen::MatrixXd u = vertex_coordinates(mesh);
  const Rloc_laplacian L(mesh, 0.4);
  Eigen::MatrixXd serial;
  tbb::task_arena(1).execute([&] { serial = L.apply(u); });
  EXPECT_EQ((L.apply(u) - serial).cwiseAbs().maxCoeff(), 0.0);
}

TEST(RlocLaplacian, IsTheCotangentLaplacianForARadiusBelowTheEdges) {
  // φ_i(v_j) = 0 for every j != i, so Φ = I.
  const Surface_mesh mesh = internal::make_icosphere(4);
  const Eigen::MatrixXd x = vertex_coordinates(mesh);
  const Eigen::MatrixXd cot = cotangent_laplacian(mesh) * x;
  const Rloc_laplacian L(mesh, 0.05);  // the shortest edge is 0.069
  // Same sum in another order (D^-1 applied before or after Q): rounding of a sum that cancels to 2.
  EXPECT_LT((L.apply(x) - cot).cwiseAbs().maxCoeff(), 1e-11);
}

// Voxels [1, N]^2 x [1, K] of step h: the top face z = (K + 1/2) h is a flat square grid of centroids.
Digital_surface thick_slab(int N, int K, double h) {
  Binary_volume<> volume({0, 0, 0}, {N + 2, N + 2, K + 2}, h);
  for (int z = 1; z <= K; ++z)
    for (int y = 1; y <= N; ++y)
      for (int x = 1; x <= N; ++x) volume.set({x, y, z}, true);
  return Digital_surface(volume);
}

TEST(RlocLaplacian, IsExactForQuadraticsOnAFlatPatch) {
  const int N = 60, K = 12;
  const double h = 0.1, r = 0.6;
  const Surface_mesh gamma = make_dual_triangulation(thick_slab(N, K, h));
  const Eigen::MatrixXd x = vertex_coordinates(gamma);
  Eigen::MatrixXd u(x.rows(), 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    u.row(i) << x(i, 0) - 2 * x(i, 1) + 3 * x(i, 2), x(i, 0) * x(i, 0), x(i, 0) * x(i, 0) + x(i, 1) * x(i, 1);
  // L_COT is the 5-point stencil over D = h^2 on the flat Γ (see test_classical_laplacians), so
  // L_COT u = (0, 2, 4) wherever the stencil stays on the top face; Φ averages these exact
  // values at the vertices farther than r from the top face's border rows, whatever the weights.
  const double top = h * (K + 0.5), lo = h + r + 0.5 * h, hi = h * N - r - 0.5 * h;
  for (Rloc_weights w : {Rloc_weights::uniform, Rloc_weights::area}) {
    const Eigen::MatrixXd Lu = Rloc_laplacian(gamma, r, w).apply(u);
    int checked = 0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      if (std::abs(x(i, 2) - top) > 1e-9 || x(i, 0) < lo || x(i, 0) > hi || x(i, 1) < lo || x(i, 1) > hi) continue;
      ++checked;
      EXPECT_NEAR(Lu(i, 0), 0.0, 1e-11);
      EXPECT_NEAR(Lu(i, 1), 2.0, 1e-11);
      EXPECT_NEAR(Lu(i, 2), 4.0, 1e-11);
    }
    EXPECT_EQ(checked, 46 * 46);  // x, y in 0.8 .. 5.3
  }
}

TEST(RlocLaplacian, IsCloseToTheTruthOnAnIcosphere) {
  // Level 5 (10242 vertices, edges about 0.038). Averaging z over a cap of radius r with the hat
  // weights scales it by about 1 - 0.15 r^2 (the hat's mean of d^2 is 0.3 r^2, the mean of
  // cos d is 1 - <d^2>/2), the bias of Φ on an eigenfunction; the rest is L_COT's own error,
  // largest at the 12 vertices of valence 5, averaged away.
  const Surface_mesh mesh = internal::make_icosphere(5);
  const Eigen::VectorXd z = vertex_coordinates(mesh).col(2);
  for (Rloc_weights w : {Rloc_weights::uniform, Rloc_weights::area}) {
    const bool area = w == Rloc_weights::area;
    const double near = (Rloc_laplacian(mesh, 0.2, w).apply(z) + 2 * z).cwiseAbs().maxCoeff();
    const double r = 0.4, bias = 1 - 0.15 * r * r;
    const Eigen::VectorXd Lz = Rloc_laplacian(mesh, r, w).apply(z);
    const double far = (Lz + 2 * z).cwiseAbs().maxCoeff(), corrected = (Lz + 2 * bias * z).cwiseAbs().maxCoeff();
    std::cout << "R-LOC (" << (area ? "area" : "uniform") << ") on the icosphere: l_inf error of z " << near
              << " (r = 0.2), " << far << " (r = 0.4), against -2 (1 - 0.15 r^2) z: " << corrected << "\n";
    EXPECT_LT(near, 0.02);                       // 0.016, 0.012
    EXPECT_LT(far, 0.06);                        // 0.052, 0.048: the bias 2 * 0.15 * 0.16 = 0.048
    EXPECT_LT(corrected, area ? 0.003 : 0.025);  // 0.0012, 0.018
  }
}

Surface_mesh projected_dual_of_the_unit_sphere(double h) {
  const Sphere_shape sphere;
  const Digital_surface s = Digital_surface(gauss_digitize(sphere, h));
  return make_projected_dual_triangulation(s, [&](const Point_3& p) {
    const Eigen::Vector3d q = sphere.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
    return Point_3(q.x(), q.y(), q.z());
  });
}

// Γ^P of the digital unit sphere, r = h^(1/3) (METHOD §6). The article reports that R-LOC does
// not converge pointwise on digital surfaces: with uniform weights the l_inf error of z stays
// near 0.13 while L_COT's stays near 4 (its errors go as 1 / D_jj, which the uniform average does
// not undo). The area weights average D_jj (L_COT u)_j = (Q u)_j, an integral quantity, and
// their error does decrease here.
TEST(RlocLaplacian, OnTheProjectedDualOfTheDigitalSphere) {
  std::vector<double> hs, uniform_errors, area_errors;
  for (double h : {0.1, 0.05, 0.025}) {
    const Surface_mesh gamma_p = projected_dual_of_the_unit_sphere(h);
    const Eigen::MatrixXd x = vertex_coordinates(gamma_p);
    Eigen::MatrixXd u(x.rows(), 2);
    u << x.col(2), Eigen::VectorXd::Ones(x.rows());
    const double r = rloc_radius(h);
    const Eigen::MatrixXd uniform = Rloc_laplacian(gamma_p, r).apply(u);
    const Eigen::MatrixXd area = Rloc_laplacian(gamma_p, r, Rloc_weights::area).apply(u);
    const double cot_error = (cotangent_laplacian(gamma_p) * u.col(0) + 2 * u.col(0)).cwiseAbs().maxCoeff();
    hs.push_back(h);
    uniform_errors.push_back((uniform.col(0) + 2 * u.col(0)).cwiseAbs().maxCoeff());
    area_errors.push_back((area.col(0) + 2 * u.col(0)).cwiseAbs().maxCoeff());
    std::cout << "Γ^P, h = " << h << ", r = " << r << ": l_inf error of z, R-LOC uniform " << uniform_errors.back()
              << ", R-LOC area " << area_errors.back() << ", L_COT " << cot_error << "\n";
    // L 1 = 0: Φ averages L_COT 1, itself zero up to the rounding of Q 1 / D (D ~ h^2).
    EXPECT_LT(uniform.col(1).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT(area.col(1).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT(uniform_errors.back(), 0.25);  // 0.20, 0.12, 0.13
    EXPECT_LT(uniform_errors.back(), 0.1 * cot_error);
    EXPECT_LT(area_errors.back(), 0.08);     // 0.072, 0.043, 0.026
  }
  const double rate = fitted_rate(hs, area_errors);
  std::cout << "R-LOC area on Γ^P: fitted rate " << rate << ", uniform " << fitted_rate(hs, uniform_errors) << "\n";
  EXPECT_GT(rate, 0.5);  // 0.73
}

TEST(RlocLaplacian, RejectsWrongInputs) {
  const Surface_mesh mesh = internal::make_icosphere(1);
  for (double r : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(Rloc_laplacian(mesh, r), Input_error) << r;
  EXPECT_THROW(rloc_radius(0.0), Input_error);
  EXPECT_THROW(rloc_radius(-0.1), Input_error);
  EXPECT_NEAR(rloc_radius(0.001), 0.1, 1e-15);
  const Digital_surface quads = Digital_surface(gauss_digitize(Sphere_shape(), 0.5));
  EXPECT_THROW(Rloc_laplacian(quads.mesh(), 1.0), Input_error);
  EXPECT_THROW(Rloc_laplacian(Surface_mesh(), 1.0), Input_error);
  const Rloc_laplacian L(mesh, 0.5);
  EXPECT_EQ(L.size(), mesh.number_of_vertices());
  EXPECT_THROW(L.apply(Eigen::MatrixXd::Zero(Eigen::Index(L.size()) + 1, 1)), Input_error);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(Eigen::Index(L.size()), 2);
  bad(3, 1) = std::nan("");
  EXPECT_THROW(L.apply(bad), Input_error);
}

TEST(RlocLaplacian, AppliesToVertexPropertyMaps) {
  Surface_mesh mesh = internal::make_icosphere(2);
  auto u = mesh.add_property_map<Vertex_index, double>("v:u", 0.0).first;
  auto Lu = mesh.add_property_map<Vertex_index, double>("v:Lu", 0.0).first;
  for (Vertex_index v : mesh.vertices()) u[v] = mesh.point(v).z();
  const Rloc_laplacian L(mesh, 0.5);
  L.apply(mesh, u, Lu);
  const Eigen::VectorXd reference = L.apply(vertex_coordinates(mesh).col(2));
  for (Vertex_index v : mesh.vertices()) EXPECT_EQ(Lu[v], reference[Eigen::Index(std::size_t(v))]);
}

}  // namespace
