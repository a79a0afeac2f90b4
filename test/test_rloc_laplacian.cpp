// Tests of rloc_laplacian.h: L_R-LOC = Φ L_COT against a dense Φ, on a flat digital patch, on
// icospheres (exact vertices on the unit sphere) and on Γ^P of the digital unit sphere.
#include "dlap/operators/rloc_laplacian.h"

#include <gtest/gtest.h>
#include "dlap/support/parallel.h"
#if DLAP_HAS_TBB
#include <tbb/task_arena.h>
#endif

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
    const Rloc_laplacian L(mesh, parameters::radius(0.3).rloc_weights(area ? Rloc_weights::area : Rloc_weights::uniform));
    const Eigen::MatrixXd Lu = L.apply(u), reference = dense_rloc(mesh, 0.3, area, u);
    EXPECT_LT((Lu - reference).cwiseAbs().maxCoeff(), 1e-12 * reference.cwiseAbs().maxCoeff()) << "area " << area;
    // Several columns at once are the columns one by one (up to Eigen's use of FMA for blocks).
    EXPECT_LT((L.apply(u.col(1)) - Lu.col(1)).cwiseAbs().maxCoeff(), 1e-13 * Lu.col(1).cwiseAbs().maxCoeff());
  }
}

#if DLAP_HAS_TBB
TEST(RlocLaplacian, DoesNotDependOnTheNumberOfThreads) {
  const Surface_mesh mesh = jittered_icosphere();
  const Eigen::MatrixXd u = vertex_coordinates(mesh);
  const Rloc_laplacian L(mesh, parameters::radius(0.4));
  Eigen::MatrixXd serial;
  tbb::task_arena(1).execute([&] { serial = L.apply(u); });
  EXPECT_EQ((L.apply(u) - serial).cwiseAbs().maxCoeff(), 0.0);
}
#endif

TEST(RlocLaplacian, IsTheCotangentLaplacianForARadiusBelowTheEdges) {
  // φ_i(v_j) = 0 for every j != i, so Φ = I.
  const Surface_mesh mesh = internal::make_icosphere(4);
  const Eigen::MatrixXd x = vertex_coordinates(mesh);
  const Eigen::MatrixXd cot = cotangent_laplacian(mesh) * x;
  const Rloc_laplacian L(mesh, parameters::radius(0.05));  // the shortest edge is 0.069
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
    const Eigen::MatrixXd Lu = Rloc_laplacian(gamma, parameters::radius(r).rloc_weights(w)).apply(u);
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

// The continuous R-LOC of z on the unit sphere: Φ averages Δz = -2z over the cap with the hat
// weights φ(d) = 1 - d/r of the chord d = 2 sin(θ/2); by Funk–Hecke the average of the degree-1
// function z is c(r) z, c(r) = ∫ φ cos θ sin θ dθ / ∫ φ sin θ dθ over 0 <= θ <= 2 asin(r/2)
// (Simpson's rule, 2000 panels: exact to 1e-12 here). Independent of the code under test.
double rloc_sphere_factor(double r) {
  const double top = 2 * std::asin(r / 2);
  const int panels = 2000;
  double num = 0, den = 0;
  for (int k = 0; k <= 2 * panels; ++k) {
    const double theta = top * k / (2 * panels), weight = (k == 0 || k == 2 * panels) ? 1 : (k % 2 ? 4 : 2);
    const double phi = std::max(1 - 2 * std::sin(theta / 2) / r, 0.0) * std::sin(theta);
    num += weight * phi * std::cos(theta), den += weight * phi;
  }
  return num / den;
}

// Level 5 (10242 vertices, mean edge e = 0.038), against the continuous operator -2 c(r) z.
// Bounds from the structure of the operator, not from measurements:
//  - area weights: Σ_j φ_j D_j (L_COT z)_j = Σ_j φ_j (Q z)_j, D cancels (so does the O(1)
//    error of D^-1 at the valence-5 vertices); Σ_j φ_j (Q z)_j is the cotangent Dirichlet form
//    of φ and z, second-order consistent on a mesh inscribed in the sphere with near-regular
//    triangles, an error of order e^2 |∇φ|_L1 = e^2 π r (|∇φ| = 1/r on area π r^2), over the
//    hat's mass Σ_j φ_j D_j ≈ π r^2 / 3: bound 3 e^2 / r, with a factor 2 of margin;
//  - uniform weights: the area weights times 1/D_j, whose ratio over the mesh is κ = max D /
//    min D. A weighted average with weights varying by a factor κ moves by at most
//    (√κ - 1) / (√κ + 1) times the oscillation of the averaged values (a two-point extremal
//    problem); the values L_COT z oscillate over a cap by at most 2 · 2r (z, on a chord of 2r,
//    times 2) plus twice L_COT's own l_inf error.
TEST(RlocLaplacian, IsCloseToTheTruthOnAnIcosphere) {
  const Surface_mesh mesh = internal::make_icosphere(5);
  const Eigen::VectorXd z = vertex_coordinates(mesh).col(2);
  double e = 0;
  for (auto edge : mesh.edges())
    e += std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(edge, 0)), mesh.point(mesh.vertex(edge, 1))));
  e /= double(mesh.number_of_edges());
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  cotangent_laplacian(mesh, Q, D);
  const double cot_error = (D.cwiseInverse().asDiagonal() * (Q * z) + 2 * z).cwiseAbs().maxCoeff();
  const double sqrt_kappa = std::sqrt(D.maxCoeff() / D.minCoeff());
  for (double r : {0.2, 0.4}) {
    const double c = rloc_sphere_factor(r);
    const Eigen::VectorXd area = Rloc_laplacian(mesh, parameters::radius(r).rloc_weights(Rloc_weights::area)).apply(z);
    const Eigen::VectorXd uniform = Rloc_laplacian(mesh, parameters::radius(r)).apply(z);
    const double area_error = (area + 2 * c * z).cwiseAbs().maxCoeff(), area_bound = 2 * 3 * e * e / r;
    const double gap = (uniform - area).cwiseAbs().maxCoeff();
    const double gap_bound = (sqrt_kappa - 1) / (sqrt_kappa + 1) * (4 * r + 2 * cot_error);
    std::cout << "R-LOC on the icosphere, r = " << r << ", c(r) = " << c << ": l_inf error of the area weights "
              << area_error << " (bound " << area_bound << "), |uniform - area| " << gap << " (bound " << gap_bound
              << ")\n";
    EXPECT_LT(area_error, area_bound);
    EXPECT_LT(gap, gap_bound);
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
// not undo). The area weights average D_jj (L_COT u)_j = (Q u)_j, an integral quantity: the
// cotangent Dirichlet form of φ and z, consistent to O(h) on Γ^P (its normals are O(h)
// accurate), an error h |∇φ|_L1 = π r h over the hat's mass π r^2 / 3, i.e. 3 h / r = 3 h^(2/3):
// bounded by that (theory, not the measured 0.3 h / r) and converging at a rate near 2/3.
TEST(RlocLaplacian, OnTheProjectedDualOfTheDigitalSphere) {
  std::vector<double> hs, uniform_errors, area_errors;
  for (double h : {0.1, 0.05, 0.025}) {
    const Surface_mesh gamma_p = projected_dual_of_the_unit_sphere(h);
    const Eigen::MatrixXd x = vertex_coordinates(gamma_p);
    Eigen::MatrixXd u(x.rows(), 2);
    u << x.col(2), Eigen::VectorXd::Ones(x.rows());
    const double r = rloc_radius(h);
    const Eigen::MatrixXd uniform = Rloc_laplacian(gamma_p, parameters::radius(r)).apply(u);
    const Eigen::MatrixXd area = Rloc_laplacian(gamma_p, parameters::radius(r).rloc_weights(Rloc_weights::area)).apply(u);
    const double cot_error = (cotangent_laplacian(gamma_p) * u.col(0) + 2 * u.col(0)).cwiseAbs().maxCoeff();
    hs.push_back(h);
    uniform_errors.push_back((uniform.col(0) + 2 * u.col(0)).cwiseAbs().maxCoeff());
    area_errors.push_back((area.col(0) + 2 * u.col(0)).cwiseAbs().maxCoeff());
    std::cout << "Γ^P, h = " << h << ", r = " << r << ": l_inf error of z, R-LOC uniform " << uniform_errors.back()
              << ", R-LOC area " << area_errors.back() << ", L_COT " << cot_error << "\n";
    // L 1 = 0: Φ averages L_COT 1, itself zero up to the rounding of Q 1 / D (D ~ h^2).
    EXPECT_LT(uniform.col(1).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT(area.col(1).cwiseAbs().maxCoeff(), 1e-11);
    // The uniform average does not undo L_COT's 1 / D_jj errors, but averages them over the
    // Θ((r / h)^2) vertices of a cap: far below L_COT's own error, and above the area weights'.
    EXPECT_LT(uniform_errors.back(), 0.1 * cot_error);
    EXPECT_GT(uniform_errors.back(), area_errors.back());
    EXPECT_LT(area_errors.back(), 3 * h / r);
  }
  const double rate = fitted_rate(hs, area_errors);
  std::cout << "R-LOC area on Γ^P: fitted rate " << rate << ", uniform " << fitted_rate(hs, uniform_errors) << "\n";
  EXPECT_GT(rate, 0.5);  // theory 2/3 (h / r = h^(2/3))
}

TEST(RlocLaplacian, RejectsWrongInputs) {
  const Surface_mesh mesh = internal::make_icosphere(1);
  for (double r : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(Rloc_laplacian(mesh, parameters::radius(r)), Input_error) << r;
  EXPECT_THROW(Rloc_laplacian(mesh, parameters::rloc_weights(Rloc_weights::area)), Input_error);  // no radius
  EXPECT_THROW(rloc_radius(0.0), Input_error);
  EXPECT_THROW(rloc_radius(-0.1), Input_error);
  EXPECT_NEAR(rloc_radius(0.001), 0.1, 1e-15);
  const Digital_surface quads = Digital_surface(gauss_digitize(Sphere_shape(), 0.5));
  EXPECT_THROW(Rloc_laplacian(quads.mesh(), parameters::radius(1.0)), Input_error);
  EXPECT_THROW(Rloc_laplacian(Surface_mesh(), parameters::radius(1.0)), Input_error);
  const Rloc_laplacian L(mesh, parameters::radius(0.5));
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
  const Rloc_laplacian L(mesh, parameters::radius(0.5));
  L.apply(mesh, u, Lu);
  const Eigen::VectorXd reference = L.apply(vertex_coordinates(mesh).col(2));
  for (Vertex_index v : mesh.vertices()) EXPECT_EQ(Lu[v], reference[Eigen::Index(std::size_t(v))]);
}

}  // namespace
