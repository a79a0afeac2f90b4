// Tests of spectrum.h: the Lanczos solvers against a dense reference, the unit sphere's
// spectrum -l(l+1) (multiplicity 2l + 1) for L_h and L_COT, and the errors.
#include "dlap/applications/spectrum.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>
#include <memory>

#include "dlap/support/resources.h"
#include "dlap/volume/digitization.h"
#include "dlap/operators/classical_laplacians.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"
#include "fixtures.h"

namespace {

using namespace dlap;

// The unit sphere at step h with μ from II normals.
struct Spectrum_sphere {
  Digital_surface surface;
  explicit Spectrum_sphere(double h) : surface(test::sphere_surface(h)) {}
  Heat_laplacian laplacian(double t) const { return Heat_laplacian(surface, parameters::t(t)); }
  Surface_mesh projected_gamma() const {
    const Sphere_shape sphere;
    return make_projected_dual_triangulation(surface, [&](const Point_3& p) {
      const Eigen::Vector3d q = sphere.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
      return Point_3(q[0], q[1], q[2]);
    });
  }
};

// Dense generalized eigenvalues of (A, diag(M)), sorted by |λ|.
Eigen::VectorXd dense_eigenvalues(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& mass) {
  const Eigen::MatrixXd a = Eigen::MatrixXd(A), m = mass.asDiagonal();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(0.5 * (a + a.transpose()), m);
  Eigen::VectorXd values = solver.eigenvalues();  // ascending: -λmax ... 0
  return values.reverse();                        // λ <= 0: descending = ascending |λ|
}

void expect_m_orthonormal(const Eigenpairs& e, const Eigen::VectorXd& mass, double tolerance) {
  const Eigen::MatrixXd gram = e.vectors.transpose() * mass.asDiagonal() * e.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), tolerance);
}

void expect_eigenvalues(const Eigenpairs& e, const Eigen::VectorXd& reference, double tolerance, const char* what) {
  ASSERT_LE(e.values.size(), reference.size());
  for (Eigen::Index i = 0; i < e.values.size(); ++i)
    EXPECT_NEAR(e.values[i], reference[i], tolerance * std::max(1.0, std::abs(reference[i]))) << what << " index " << i;
}

TEST(Spectrum, MatchesDenseReferenceForAllSolvers) {
  const Spectrum_sphere s(0.2);
  const Heat_laplacian L = s.laplacian(0.05);
  const Eigen::SparseMatrix<double> A = L.symmetric_matrix(1e-15);
  const Eigen::VectorXd reference = dense_eigenvalues(A, L.measures());
  Spectrum_options o;
  o.count = 16;
  // Exact L_h (Cholesky mode, matrix-free), the truncated matrix in both modes.
  const Eigenpairs exact = heat_laplacian_eigenpairs(L, o);
  EXPECT_EQ(exact.mode, "cholesky");
  expect_eigenvalues(exact, reference, 1e-8, "L_h exact");
  expect_m_orthonormal(exact, L.measures(), 1e-10);
  EXPECT_LT(exact.residual, 1e-8);
  for (Eigen_solver_mode mode : {Eigen_solver_mode::cholesky, Eigen_solver_mode::shift_invert}) {
    o.mode = mode;
    const Eigenpairs sparse = heat_laplacian_eigenpairs(L, o, Heat_laplacian_evaluation::sparse, 1e-15);
    EXPECT_EQ(sparse.mode, to_string(mode));
    expect_eigenvalues(sparse, reference, 1e-8, "L_h sparse");
    expect_m_orthonormal(sparse, L.measures(), 1e-10);
    // The eigenvectors agree up to rotations inside eigenspaces: compare the projectors of
    // the well-separated first four (l = 0, 1).
    const Eigen::MatrixXd P1 = sparse.vectors.leftCols(4) * sparse.vectors.leftCols(4).transpose() * L.measures().asDiagonal();
    const Eigen::MatrixXd P2 = exact.vectors.leftCols(4) * exact.vectors.leftCols(4).transpose() * L.measures().asDiagonal();
    EXPECT_LT((P1 - P2).cwiseAbs().maxCoeff(), 1e-6);
  }
  // L_COT on Γ^P: shift-invert by default (automatic), checked against the dense problem.
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  const Surface_mesh gamma_p = s.projected_gamma();
  cotangent_laplacian(gamma_p, Q, D);
  o.mode = Eigen_solver_mode::automatic;
  const Eigenpairs cot = cotangent_eigenpairs(gamma_p, o);
  EXPECT_EQ(cot.mode, "shift-invert");
  EXPECT_GT(cot.factor_nonzeros, 0.0);
  expect_eigenvalues(cot, dense_eigenvalues(Q, D), 1e-8, "L_COT");
  expect_m_orthonormal(cot, D, 1e-10);
}

TEST(Spectrum, UnitSphereHeatLaplacianAtTEqualsH) {
  // h = 0.05, t = h (α = 1, c = 1), II normals: 7542 surfels.
  const double h = 0.05;
  const Spectrum_sphere s(h);
  const Heat_laplacian L(s.surface, parameters::length_scale(1.0).alpha(1.0).t_coefficient(1.0));
  ASSERT_DOUBLE_EQ(L.t(), h);
  Spectrum_options o;
  o.count = 16;
  const Eigenpairs e = heat_laplacian_eigenpairs(L, o);
  ASSERT_EQ(e.values.size(), 16);
  std::cout << "L_h, h = 0.05, t = h: " << e.values.transpose() << "\n  (" << e.restarts << " restarts, " << e.operations
            << " products, residual " << e.residual << ")\n";
  // λ_0 = 0 to the solver's tolerance, with a constant eigenvector (1 / sqrt(Σ μ)).
  EXPECT_LT(std::abs(e.values[0]), 1e-9);
  const Eigen::VectorXd phi0 = e.vectors.col(0);
  EXPECT_LT((phi0.maxCoeff() - phi0.minCoeff()) / std::abs(phi0.mean()), 1e-8);
  EXPECT_NEAR(std::abs(phi0.mean()), 1.0 / std::sqrt(L.measures().sum()), 1e-9);
  // l = 1 within 5% of -2, l = 2 within 15% of -6 (the kernel's bias is about +12t = 0.6).
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(e.values[i], -2.0, 0.05 * 2.0) << i;
  for (int i = 4; i <= 8; ++i) EXPECT_NEAR(e.values[i], -6.0, 0.15 * 6.0) << i;
  // Clusters: the gaps between multiplicities exceed the spread within them.
  const double spread1 = e.values[1] - e.values[3], spread2 = e.values[4] - e.values[8];
  const double spread3 = e.values[9] - e.values[15];
  EXPECT_GT(e.values[0] - e.values[1], 10 * spread1);
  EXPECT_GT(e.values[3] - e.values[4], 10 * std::max(spread1, spread2));
  EXPECT_GT(e.values[8] - e.values[9], 10 * std::max(spread2, spread3));
  expect_m_orthonormal(e, L.measures(), 1e-10);
  // The l = 1 eigenspace is that of the coordinates: z is almost in it.
  const auto centroids = s.surface.centroid_map();
  Eigen::VectorXd z(Eigen::Index(L.size()));
  for (auto f : s.surface.mesh().faces()) z[Eigen::Index(std::size_t(f))] = centroids[f].z();
  const Eigen::VectorXd coefficients = e.vectors.leftCols(4).transpose() * L.measures().asDiagonal() * z;
  EXPECT_GT(coefficients.tail(3).squaredNorm() / z.dot(L.measures().asDiagonal() * z), 0.999);
}

TEST(Spectrum, UnitSphereCotangentOnProjectedGamma) {
  const Spectrum_sphere s(0.05);
  Spectrum_options o;
  o.count = 16;
  const Eigenpairs e = cotangent_eigenpairs(s.projected_gamma(), o);
  std::cout << "L_COT on Gamma^P, h = 0.05: " << e.values.transpose() << "\n";
  EXPECT_LT(std::abs(e.values[0]), 1e-9);
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(e.values[i], -2.0, 0.01 * 2.0);
  for (int i = 4; i <= 8; ++i) EXPECT_NEAR(e.values[i], -6.0, 0.01 * 6.0);
  for (int i = 9; i <= 15; ++i) EXPECT_NEAR(e.values[i], -12.0, 0.01 * 12.0);
  // On Γ (centroids, not projected) the staircase biases it: reported, loosely bounded.
  const Eigenpairs g = cotangent_eigenpairs(make_dual_triangulation(s.surface), o);
  std::cout << "L_COT on Gamma, h = 0.05: " << g.values.transpose() << "\n";
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(g.values[i], -2.0, 0.15 * 2.0);
}

TEST(Spectrum, AutomaticModeFallsBackToCholeskyForCostlyFactors) {
  const Spectrum_sphere s(0.2);
  const Heat_laplacian L = s.laplacian(0.2);  // wide kernel: the truncated matrix is dense
  const Eigen::SparseMatrix<double> A = L.symmetric_matrix();
  Spectrum_options o;
  o.count = 4;
  EXPECT_EQ(smallest_eigenpairs(A, L.measures(), o).mode, "shift-invert");  // n^3 / 6 ~ 1e7 multiply-adds
  o.max_factor_flops = 1e6;
  const Eigenpairs automatic = smallest_eigenpairs(A, L.measures(), o);
  EXPECT_EQ(automatic.mode, "cholesky");
  EXPECT_EQ(automatic.factor_nonzeros, 0.0);
  // Forced shift-invert with too little memory for the ordering and the factor.
  o.mode = Eigen_solver_mode::shift_invert;
  set_memory_limit_bytes(std::size_t(A.nonZeros()) * 12);
  EXPECT_THROW(smallest_eigenpairs(A, L.measures(), o), Resource_error);
  set_memory_limit_bytes(0);
}

TEST(Spectrum, SurfelsOfMeasureZeroAreSolvedForFromTheirOwnRow) {
  // Real images give surfels whose II normal is orthogonal to their own (μ = 0, bunny-64 at
  // R = 2 voxels). Zero three measures on the sphere: the pairs must still satisfy
  // L_h φ = λ φ at every surfel, the massless ones included, for both evaluations.
  const Spectrum_sphere s(0.2);
  const std::vector<std::size_t> zeroed = {3, 100, 250};
  std::vector<double> measures = s.surface.measures();
  for (std::size_t i : zeroed) measures[i] = 0;
  const Heat_laplacian L(s.surface.half_lattice(), measures, s.surface.h(), 0.1);
  Spectrum_options o;
  o.count = 6;
  for (const auto evaluation : {Heat_laplacian_evaluation::exact, Heat_laplacian_evaluation::sparse}) {
    const Eigenpairs e = heat_laplacian_eigenpairs(L, o, evaluation);
    EXPECT_EQ(e.massless, 3);
    ASSERT_EQ(e.values.size(), 6);
    EXPECT_LT(std::abs(e.values[0]), 1e-8);
    EXPECT_NEAR(e.values[1], -2.0, 0.2);
    const Eigen::MatrixXd lphi = L.apply(e.vectors);
    for (Eigen::Index i = 0; i < e.values.size(); ++i) {
      const Eigen::VectorXd residual = lphi.col(i) - e.values[i] * e.vectors.col(i);
      EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-6 * (1.0 + std::abs(e.values[i]))) << "pair " << i;
      for (std::size_t z : zeroed) EXPECT_NE(e.vectors(Eigen::Index(z), i), 0.0);  // completed, not left at 0
    }
    // φ0 is constant, at the massless surfels too.
    EXPECT_LT((e.vectors.col(0).array() - e.vectors(0, 0)).abs().maxCoeff(), 1e-6 * std::abs(e.vectors(0, 0)));
    // M-orthonormal on the surfels that carry mass.
    const Eigen::VectorXd mu = Eigen::Map<const Eigen::VectorXd>(measures.data(), Eigen::Index(measures.size()));
    expect_m_orthonormal(e, mu, 1e-8);
  }
}

TEST(Spectrum, Errors) {
  const Spectrum_sphere s(0.2);
  const Heat_laplacian L = s.laplacian(0.05);
  const std::size_t n = L.size();
  Spectrum_options o;
  o.count = 0;
  EXPECT_THROW(heat_laplacian_eigenpairs(L, o), Input_error);
  o.count = int(n);
  EXPECT_THROW(heat_laplacian_eigenpairs(L, o), Input_error);
  try {
    heat_laplacian_eigenpairs(L, o);
  } catch (const Input_error& e) {
    EXPECT_NE(std::string(e.what()).find("at most " + std::to_string(n - 1)), std::string::npos) << e.what();
  }
  o.count = 4;
  o.mode = Eigen_solver_mode::shift_invert;
  EXPECT_THROW(heat_laplacian_eigenpairs(L, o), Input_error);  // the exact L_h has no matrix to factorise
  o.mode = Eigen_solver_mode::automatic;
  o.tolerance = 0;
  EXPECT_THROW(heat_laplacian_eigenpairs(L, o), Input_error);
  o.tolerance = 1e-10;
  o.subspace = 3;  // not more than the 4 + 4 eigenpairs computed
  EXPECT_THROW(heat_laplacian_eigenpairs(L, o), Input_error);
  // No convergence: one restart of a minimal subspace at a tight tolerance.
  o.subspace = 10;
  o.extra = 0;
  o.count = 8;
  o.max_restarts = 1;
  o.tolerance = 1e-14;
  EXPECT_THROW(heat_laplacian_eigenpairs(L, o), Error);
  try {
    heat_laplacian_eigenpairs(L, o);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge"), std::string::npos) << e.what();
  }
  // A zero mass, a mismatched matrix, a mesh that is not triangulated.
  Eigen::VectorXd mass = L.measures();
  mass[3] = 0;
  Spectrum_options ok;
  ok.count = 4;
  EXPECT_THROW(smallest_eigenpairs(L.symmetric_matrix(), mass, ok), Input_error);
  EXPECT_THROW(smallest_eigenpairs(Eigen::SparseMatrix<double>(3, 3), L.measures(), ok), Input_error);
  EXPECT_THROW(cotangent_eigenpairs(s.surface.mesh(), ok), Input_error);
  // Not enough memory for the Krylov basis.
  set_memory_limit_bytes(1000);
  EXPECT_THROW(heat_laplacian_eigenpairs(L, ok), Resource_error);
  set_memory_limit_bytes(0);
}

// The evaluation cost model: a kernel a few voxels wide gives a sparse matrix cheaper than the
// exact convolution over the whole lattice box; a kernel as wide as the sphere does not (every
// row full), nor does a matrix that would not fit in the memory limit.
TEST(Spectrum, EvaluationCostModelPicksTheCheaperForm) {
  const Spectrum_sphere s(0.05);  // 7542 surfels, a box of 81^3 half-lattice points
  // t = 0.002: cut-off ρ = sqrt(4 t ln 10^12) = 0.47 = 9.4 voxels, 1.5 π ρ² = 416 per row.
  const Heat_laplacian narrow = s.laplacian(0.002);
  const Heat_laplacian_evaluation_choice a = choose_heat_laplacian_evaluation(narrow, 8);
  EXPECT_NEAR(a.nonzeros, 7542 * 1.5 * M_PI * (4 * 0.002 * std::log(1e12)) / (0.05 * 0.05), 1.0);
  // The exact product runs banded there (reach 0.54 of a box of side 2), and wins: `dlap
  // spectrum --shape sphere --h 0.05 --t 0.002 --count 8`: exact 2.8-3.3 s, sparse 3.9 s (it
  // was 6.7 s on the full lattice, when sparse won).
  EXPECT_EQ(narrow.plan().evaluation, Heat_kernel_evaluation::banded);
  EXPECT_EQ(a.evaluation, Heat_laplacian_evaluation::exact);
  // t = 0.11 (the default at this h): ρ = 3.5, every row holds every surfel.
  const Heat_laplacian wide = s.laplacian(0.11);
  const Heat_laplacian_evaluation_choice b = choose_heat_laplacian_evaluation(wide, 8);
  EXPECT_DOUBLE_EQ(b.nonzeros, 7542.0 * 7542.0);
  EXPECT_EQ(b.evaluation, Heat_laplacian_evaluation::exact);
  // The full lattice's cost does not depend on t; the band's shrinks with it.
  EXPECT_DOUBLE_EQ(wide.plan().full_lattice_seconds, narrow.plan().full_lattice_seconds);
  EXPECT_LT(narrow.plan().banded_seconds, 0.8 * wide.plan().banded_seconds);
  EXPECT_DOUBLE_EQ(b.exact_seconds, 400 * wide.plan().seconds());
  EXPECT_LT(a.exact_seconds, 0.8 * b.exact_seconds);
  // 1 MiB of memory: the narrow matrix (3.1e6 nonzeros, 75 MB) no longer fits.
  set_memory_limit_bytes(1 << 20);
  const Heat_laplacian_evaluation_choice c = choose_heat_laplacian_evaluation(narrow, 8);
  set_memory_limit_bytes(0);
  EXPECT_EQ(c.evaluation, Heat_laplacian_evaluation::exact);
  EXPECT_TRUE(std::isinf(c.sparse_seconds));
}

}  // namespace
