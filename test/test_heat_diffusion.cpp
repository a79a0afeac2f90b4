// Tests of heat_diffusion.h: conservation of the heat 1ᵀ M u, decrease of the Dirichlet
// energy, decay of an eigenfunction, agreement of the sparse and matrix-free solvers,
// the factor-size prediction, and the errors.
#include "dlap/applications/heat_diffusion.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <random>

#include "dlap/operators/classical_laplacians.h"
#include "dlap/volume/digitization.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"
#include "fixtures.h"

namespace {

using namespace dlap;

struct Diffusion_sphere {
  Digital_surface surface;
  explicit Diffusion_sphere(double h) : surface(test::sphere_surface(h)) {}
  Heat_laplacian laplacian(double t) const { return Heat_laplacian(surface, parameters::t(t)); }
};

// A rough initial state: z plus a spike and noise.
Eigen::VectorXd initial_state(const Digital_surface& digital_surface) {
  const auto centroids = digital_surface.centroid_map();
  std::mt19937 random(3);
  std::uniform_real_distribution<double> noise(-0.5, 0.5);
  Eigen::VectorXd u(Eigen::Index(digital_surface.number_of_surfels()));
  for (auto f : digital_surface.mesh().faces()) u[Eigen::Index(std::size_t(f))] = centroids[f].z() + noise(random);
  u[0] += 50.0;
  return u;
}

// Conservation to 1e-10 (relative to Σ M |u0|) and a strictly decreasing energy over `steps`.
void expect_conservative_and_dissipative(const Heat_diffusion& diffusion, Eigen::VectorXd u, int steps) {
  const double heat0 = diffusion.heat(u), scale = diffusion.mass().dot(u.cwiseAbs());
  double energy = diffusion.dirichlet_energy(u);
  EXPECT_GT(energy, 0.0);
  for (int k = 0; k < steps; ++k) {
    u = diffusion.step(u);
    EXPECT_LT(std::abs(diffusion.heat(u) - heat0), 1e-10 * scale) << "step " << k;
    const double next = diffusion.dirichlet_energy(u);
    EXPECT_LT(next, energy) << "step " << k;
    EXPECT_GE(next, 0.0);
    energy = next;
  }
}

TEST(HeatDiffusion, SparseHeatLaplacianConservesHeatAndDissipatesEnergy) {
  const Diffusion_sphere s(0.1);
  const Heat_laplacian L = s.laplacian(0.01);
  const Heat_diffusion diffusion(L.symmetric_matrix(), L.measures(), 0.01);
  expect_conservative_and_dissipative(diffusion, initial_state(s.surface), 20);
}

TEST(HeatDiffusion, SurfelsOfMeasureZeroAreSolvedForFromTheirOwnRow) {
  // Real images give surfels of μ = 0 (their II normal orthogonal to their own). Zero three
  // measures: each step must still satisfy the implicit Euler equation u' - τ L_h u' = u at
  // every surfel, the massless ones included, and conserve the heat of the others.
  const Diffusion_sphere s(0.2);
  const std::vector<std::size_t> zeroed = {3, 100, 250};
  std::vector<double> measures = s.surface.measures();
  for (std::size_t i : zeroed) measures[i] = 0;
  const Heat_laplacian L(s.surface.half_lattice(), measures, s.surface.h(), 0.05);
  const double tau = 0.02;
  const Heat_diffusion diffusion(L, tau);
  EXPECT_EQ(diffusion.massless(), 3);
  const Eigen::VectorXd u = initial_state(s.surface);
  const Eigen::VectorXd next = diffusion.step(u);
  const Eigen::VectorXd residual = next - tau * L.apply(next) - u;
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9 * u.cwiseAbs().maxCoeff());
  for (std::size_t z : zeroed) EXPECT_NE(next[Eigen::Index(z)], u[Eigen::Index(z)]);  // completed, not left as it was
  EXPECT_LT(std::abs(diffusion.heat(next) - diffusion.heat(u)), 1e-10 * diffusion.mass().dot(u.cwiseAbs()));
  // All measures zero but one: nothing to diffuse on.
  std::vector<double> one(measures.size(), 0.0);
  one[0] = 1.0;
  const Heat_laplacian degenerate(s.surface.half_lattice(), one, s.surface.h(), 0.05);
  EXPECT_THROW(Heat_diffusion(degenerate, tau), Input_error);
}

TEST(HeatDiffusion, MatrixFreeHeatLaplacianMatchesTheSparseSolver) {
  const Diffusion_sphere s(0.1);
  const Heat_laplacian L = s.laplacian(0.01);
  const Heat_diffusion sparse(L.symmetric_matrix(1e-15), L.measures(), 0.02);
  const Heat_diffusion free(L, 0.02);
  const Eigen::VectorXd u0 = initial_state(s.surface);
  const Eigen::VectorXd a = sparse.steps(u0, 3), b = free.steps(u0, 3);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * u0.cwiseAbs().maxCoeff());
  EXPECT_GT(free.last_iterations(), 0);
  EXPECT_LT(free.last_iterations(), 100);  // I - τ L_h is well conditioned
  expect_conservative_and_dissipative(free, u0, 10);
  // Several columns at once give the same as one by one.
  Eigen::MatrixXd two(u0.size(), 2);
  two << u0, -2.0 * u0;
  const Eigen::MatrixXd both = free.step(two);
  EXPECT_LT((both.col(0) - free.step(u0)).cwiseAbs().maxCoeff(), 1e-9 * u0.cwiseAbs().maxCoeff());
  EXPECT_LT((both.col(1) + 2.0 * both.col(0)).cwiseAbs().maxCoeff(), 1e-9 * u0.cwiseAbs().maxCoeff());
}

TEST(HeatDiffusion, CotangentOnProjectedGammaDecaysTheFirstHarmonics) {
  // On Γ^P of the unit sphere, z is nearly an eigenfunction (λ = -2): each step divides it by
  // 1 + 2τ; the energy decreases and the heat (1ᵀ D z = 0) stays.
  const Sphere_shape sphere;
  const Digital_surface surface(gauss_digitize(sphere, 0.05));
  const Surface_mesh gamma_p = make_projected_dual_triangulation(surface, [&](const Point_3& p) {
    const Eigen::Vector3d q = sphere.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
    return Point_3(q[0], q[1], q[2]);
  });
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  cotangent_laplacian(gamma_p, Q, D);
  const double tau = 0.05;
  const Heat_diffusion diffusion(Q, D, tau);
  Eigen::VectorXd z(D.size());
  for (auto v : gamma_p.vertices()) z[Eigen::Index(std::size_t(v))] = gamma_p.point(v).z();
  const int steps = 10;
  const Eigen::VectorXd u = diffusion.steps(z, steps);
  const double expected = std::pow(1.0 + 2.0 * tau, -steps);
  EXPECT_NEAR(u.dot(D.asDiagonal() * z) / z.dot(D.asDiagonal() * z), expected, 0.005 * expected);
  expect_conservative_and_dissipative(diffusion, z + Eigen::VectorXd::Constant(z.size(), 1.0), steps);
}

TEST(HeatDiffusion, PredictsTheFactorSize) {
  // The elimination-tree count equals the nonzeros Eigen allocates for the factor.
  const Diffusion_sphere s(0.2);
  const Surface_mesh gamma = make_dual_triangulation(s.surface);
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  cotangent_laplacian(gamma, Q, D);
  Eigen::SparseMatrix<double> K = -0.1 * Q;
  K += Eigen::SparseMatrix<double>(D.asDiagonal());
  const internal::Factor_size size = internal::predict_factor(K);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt(K);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  EXPECT_EQ(size.nonzeros, double(ldlt.matrixL().nestedExpression().nonZeros()));
  internal::Spd_factorization ordered(K);
  EXPECT_LT(ordered.predicted().nonzeros, size.nonzeros);  // AMD reduces the fill
}

TEST(HeatDiffusion, Errors) {
  const Diffusion_sphere s(0.2);
  const Heat_laplacian L = s.laplacian(0.05);
  const Eigen::SparseMatrix<double> A = L.symmetric_matrix();
  EXPECT_THROW(Heat_diffusion(A, L.measures(), 0.0), Input_error);
  EXPECT_THROW(Heat_diffusion(A, L.measures(), -1.0), Input_error);
  EXPECT_THROW(Heat_diffusion(A, L.measures(), std::nan("")), Input_error);
  EXPECT_THROW(Heat_diffusion(L, 0.0), Input_error);
  EXPECT_THROW(Heat_diffusion(L, 0.1, 0.0), Input_error);
  Eigen::VectorXd mass = L.measures();
  mass[2] = 0.0;
  EXPECT_THROW(Heat_diffusion(A, mass, 0.1), Input_error);
  EXPECT_THROW(Heat_diffusion(A, mass.head(10), 0.1), Input_error);
  // A positive definite A makes M - τA indefinite for a large τ: refused, not silently solved.
  Eigen::SparseMatrix<double> bad = -A;
  EXPECT_THROW(Heat_diffusion(bad, L.measures(), 1e3), Error);
  const Heat_diffusion diffusion(A, L.measures(), 0.1);
  EXPECT_THROW(diffusion.step(Eigen::VectorXd::Ones(5)), Input_error);
  Eigen::VectorXd nan = Eigen::VectorXd::Ones(diffusion.size());
  nan[1] = std::nan("");
  EXPECT_THROW(diffusion.step(nan), Input_error);
  EXPECT_THROW(diffusion.steps(nan, -1), Input_error);
  // The factor is refused before it is allocated when memory is short.
  set_memory_limit_bytes(std::size_t(A.nonZeros()) * 16);
  EXPECT_THROW(Heat_diffusion(A, L.measures(), 0.1), Resource_error);
  set_memory_limit_bytes(0);
}

}  // namespace
