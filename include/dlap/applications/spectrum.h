/// \file
/// Eigenpairs of Laplace–Beltrami operators on digital surfaces (METHOD §5, §8 E4):
///
///     A φ = λ M φ,   A symmetric negative semi-definite (A 1 = 0), M diagonal positive,
///
/// for the `count` eigenvalues of smallest |λ|, returned in ascending |λ| (λ_0 ≈ 0 with a
/// constant φ_0 on a connected surface), with M-orthonormal eigenvectors (φ_iᵀ M φ_j = δ_ij).
/// Sign: the analyst's (unit sphere: λ = -l(l+1) with multiplicity 2l+1).
///  - L_h: A = M L_h (Heat_laplacian's symmetric form), M = diag(μ);
///  - L_COT on Γ or Γ^P: A = Q, M = D (classical_laplacians.h).
///
/// Solvers (Spectra 1.0, implicitly restarted Lanczos with full re-orthogonalization):
///  - Eigen_solver_mode::shift_invert (GEigsMode::ShiftInvert): Lanczos on (A - σM)^-1 M, whose
///    largest |ν| = 1 / |λ - σ| are the λ nearest σ. σ is taken slightly *positive*: all λ are
///    <= 0, so the nearest to σ are those of smallest |λ| (σ - λ = σ + |λ| is monotone in |λ|),
///    and σM - A is symmetric positive definite, so it is factorised once by a sparse LDLᵀ
///    (no pivoting needed, no risk of a zero pivot at λ = 0 as with σ = 0, nor an indefinite
///    matrix as with σ < 0). Convergence takes a few restarts whatever the conditioning. This
///    is the solver of L_COT (Q is very sparse: about 7 entries a row) and of sparse L_h.
///  - Eigen_solver_mode::cholesky (GEigsMode::Cholesky): Lanczos on M^-1/2 A M^-1/2 (M is
///    diagonal, so its Cholesky factor is M^1/2), largest algebraic eigenvalues (λ <= 0: the
///    smallest |λ|). Only products with A are needed. This is the solver of L_h: for the
///    recommended t the Gaussian is wide (the cut-off sqrt(4t ln(1/ε)) exceeds the sphere's
///    diameter at t = h = 0.05, ε = 1e-12), so the truncated matrix is nearly dense and its
///    factor out of reach (n^2 / 2 entries), while Heat_laplacian::apply() gives A φ exactly
///    in O(n) memory. L_h's spectrum is bounded (|λ| <~ 1/t) and its low end well separated,
///    so Lanczos converges in a few restarts too. For L_COT it would not: its spectrum
///    reaches 1/h^2 and the low eigenvalues are relatively clustered.
///  - Eigen_solver_mode::automatic: shift-invert when the LDLᵀ factor of σM - A, predicted
///    from the elimination tree, fits the memory limit and costs at most max_factor_flops
///    multiply-adds (1e10, about 10 s); Cholesky mode otherwise.
///
/// Memory is checked (resources.h) before the Krylov basis, the matrix and the factor are
/// allocated. Degenerate eigenvalues (the sphere's multiplicities 3, 5, 7 are partly exact
/// under the cube's symmetry group) need a Krylov subspace larger than `count`: the default
/// subspace is max(2 count + 20, 3 count), and `extra` eigenpairs beyond `count` are computed
/// and dropped, so that a copy of a repeated eigenvalue found late does not displace the last
/// wanted one.
#ifndef DLAP_SPECTRUM_H
#define DLAP_SPECTRUM_H


#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <string>

#include "dlap/operators/heat_laplacian.h"
#include "dlap/support/kernel.h"

namespace dlap {

/// How the eigensolvers compute the smallest eigenpairs.
enum class Eigen_solver_mode {
  automatic,     ///< shift-invert if its sparse factor is affordable, else Cholesky mode
  cholesky,      ///< Lanczos on M^-1/2 A M^-1/2 (products with A only)
  shift_invert   ///< Lanczos on (A - σM)^-1 M, σ > 0 small (sparse LDLᵀ of σM - A)
};

/// "automatic", "cholesky" or "shift-invert".
inline std::string to_string(Eigen_solver_mode mode) {
  switch (mode) {
    case Eigen_solver_mode::cholesky: return "cholesky";
    case Eigen_solver_mode::shift_invert: return "shift-invert";
    default: return "automatic";
  }
}

/// Options of the eigensolvers; defaults in brackets.
struct Spectrum_options {
  int count = 16;                                     ///< eigenpairs wanted, 1 <= count < n [16]
  Eigen_solver_mode mode = Eigen_solver_mode::automatic;  ///< the solver [automatic]
  int subspace = 0;                                   ///< Krylov dimension (Spectra's ncv); 0: max(2 k + 20, 3 k), k = count + extra
  int extra = -1;                                     ///< eigenpairs computed beyond count and dropped; -1: min(count, 8)
  double tolerance = 1e-10;                           ///< Spectra's relative tolerance on the Ritz values
  int max_restarts = 1000;                            ///< Spectra's maxit
  double shift = 0;                                   ///< σ > 0 of shift-invert; 0: 1e-3 × 4π / Σ M (scale-free)
  double max_factor_flops = 1e10;                     ///< automatic: largest LDLᵀ cost (multiply-adds) for shift-invert [1e10, ~10 s]
  /// Called after each product with A (Cholesky mode) or solve with σM - A (shift-invert),
  /// with their count so far and the mode: progress for long runs (Lanczos has no fraction
  /// done to report). [none]
  std::function<void(long operations, const std::string& mode)> on_operation;
};

/// The result: eigenvalues in ascending |λ| and M-orthonormal eigenvectors (columns).
struct Eigenpairs {
  Eigen::VectorXd values;    ///< eigenvalues λ_i
  Eigen::MatrixXd vectors;   ///< eigenvectors φ_i, one per column
  std::string mode;          ///< "cholesky" or "shift-invert"
  double shift = 0;          ///< σ (shift-invert)
  long restarts = 0;         ///< Spectra's iterations
  long operations = 0;       ///< products with A (Cholesky) or solves with σM - A (shift-invert)
  double residual = 0;       ///< max_i ‖M^-1/2 (A φ_i - λ_i M φ_i)‖ (an eigenvalue lies within it of λ_i)
  double factor_nonzeros = 0;  ///< nonzeros of the LDLᵀ factor (shift-invert)
  long massless = 0;         ///< heat_laplacian_eigenpairs: surfels of μ = 0, solved for afterwards
};

/// A linear operator given by its action on the columns of a matrix (n x m -> n x m).
using Operator_product = std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>;

/// Smallest-|λ| eigenpairs of A φ = λ M φ, A given by its action `apply(X)` (n x m -> n x m,
/// A symmetric negative semi-definite), M = diag(mass) > 0: Spectra's Cholesky mode. Throws
/// Input_error for count < 1 or count >= n, Error when Lanczos does not converge.
Eigenpairs smallest_eigenpairs(const Operator_product& apply, const Eigen::VectorXd& mass,
                               const Spectrum_options& options = {});

/// Smallest-|λ| eigenpairs of A φ = λ M φ for a sparse A (symmetric, negative semi-definite,
/// full storage) and M = diag(mass) > 0, by the mode of `options` (see the top of the file).
Eigenpairs smallest_eigenpairs(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& mass,
                               const Spectrum_options& options = {});

/// How L_h is applied inside the eigensolver.
enum class Heat_laplacian_evaluation {
  exact,  ///< Heat_laplacian::apply (separable convolution, no truncation, O(n) memory), Cholesky mode
  sparse  ///< the truncated symmetric_matrix(epsilon), any mode
};

/// The cheaper evaluation of L_h for `count` eigenpairs, by a cost model fitted on the
/// project's 2-core machine (doc/benchmarks.md, "Spectrum: exact or sparse"):
///   exact:  Heat_laplacian::plan(1).seconds() per product (the cost model of apply(), full
///           lattice or banded);
///   sparse: nonzeros ≈ n min(n, 1.5 π ρ² / h²) (ρ = heat_kernel_cutoff(t, epsilon): the
///           surfels of a flat disc of radius ρ), 5.3e-10 s per nonzero per product and
///           1.2e-6 s per nonzero to assemble, and only if its 24 bytes per nonzero fit in
///           half the memory limit;
/// with 50 products per eigenpair (measured: 9 to 71).
struct Heat_laplacian_evaluation_choice {
  Heat_laplacian_evaluation evaluation = Heat_laplacian_evaluation::exact;  ///< the cheaper
  double exact_seconds = 0;   ///< the model's estimate for exact
  double sparse_seconds = 0;  ///< the model's estimate for sparse (infinite when it does not fit)
  double nonzeros = 0;        ///< the estimated nonzeros of the truncated matrix
};
/// The choice for `count` eigenpairs of `L`, the truncated matrix dropping pairs beyond
/// heat_kernel_cutoff(t, epsilon).
Heat_laplacian_evaluation_choice choose_heat_laplacian_evaluation(const Heat_laplacian& L, int count, double epsilon = 1e-12);

/// Eigenpairs of L_h: A = M L_h (symmetric form), M = diag(μ). `exact` (default) runs the
/// Cholesky mode on the exact product; `sparse` assembles the truncated matrix (memory
/// checked by symmetric_matrix) and runs the mode of `options`.
///
/// Surfels of measure μ = 0 (an estimated normal orthogonal to the surfel's, which happens on
/// real images) make M singular. They do not enter the other rows of L_h (each term carries
/// μ(r)), so the problem is solved on the surfels of positive measure and φ is then completed
/// at each massless surfel s from its own row, L_h φ (s) = λ φ(s):
/// φ(s) = C Σ_r W_sr μ(r) φ(r) / (C Σ_r W_sr μ(r) + λ). The pairs returned satisfy
/// L_h φ = λ φ at every surfel; Eigenpairs::massless counts those surfels.
Eigenpairs heat_laplacian_eigenpairs(const Heat_laplacian& L, const Spectrum_options& options = {},
                                     Heat_laplacian_evaluation evaluation = Heat_laplacian_evaluation::exact,
                                     double epsilon = 1e-12);

/// Eigenpairs of L_COT = D^-1 Q on a triangle mesh (Γ, Γ^P or any): Q φ = λ D φ; vertex i is
/// entry i of the eigenvectors.
Eigenpairs cotangent_eigenpairs(const Surface_mesh& triangle_mesh, const Spectrum_options& options = {});

}  // namespace dlap

#endif
