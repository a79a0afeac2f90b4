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

#include <Spectra/SymGEigsShiftSolver.h>
#include <Spectra/SymGEigsSolver.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "dlap/operators/classical_laplacians.h"
#include "dlap/support/errors.h"
#include "dlap/applications/heat_diffusion.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/support/resources.h"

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

namespace internal {

// Spectra operation: y = A x with A given as a function on matrices (one column here).
template <class Apply>
class Function_product {
 public:
  using Scalar = double;
  Function_product(Apply apply, Eigen::Index n) : apply_(std::move(apply)), n_(n) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void perform_op(const double* x, double* y) const {
    const Eigen::MatrixXd in = Eigen::Map<const Eigen::VectorXd>(x, n_);
    Eigen::Map<Eigen::VectorXd>(y, n_) = apply_(in).col(0);
    ++products;
  }
  mutable long products = 0;

 private:
  Apply apply_;
  Eigen::Index n_;
};

// Spectra "Cholesky" operation of a diagonal M = L Lᵀ, L = M^1/2.
class Diagonal_cholesky {
 public:
  using Scalar = double;
  explicit Diagonal_cholesky(const Eigen::VectorXd& mass) : inverse_root_(mass.cwiseSqrt().cwiseInverse()) {}
  Eigen::Index rows() const { return inverse_root_.size(); }
  Eigen::Index cols() const { return inverse_root_.size(); }
  void lower_triangular_solve(const double* x, double* y) const { solve(x, y); }
  void upper_triangular_solve(const double* x, double* y) const { solve(x, y); }

 private:
  void solve(const double* x, double* y) const {
    const Eigen::Index n = rows();
    Eigen::Map<Eigen::VectorXd>(y, n) = Eigen::Map<const Eigen::VectorXd>(x, n).cwiseProduct(inverse_root_);
  }
  Eigen::VectorXd inverse_root_;
};

// Spectra operation: y = (A - σ M)^-1 x, by the LDLᵀ of σM - A (positive definite for σ > 0).
class Shifted_solve {
 public:
  using Scalar = double;
  Shifted_solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& mass, double sigma)
      : factor_(shifted(A, mass, sigma)), n_(A.rows()) {}
  const Spd_factorization& factor() const { return factor_; }
  Spd_factorization& factor() { return factor_; }
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void set_shift(double) {}  // σ is fixed at construction
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Eigen::VectorXd>(y, n_) = -factor_.solve(Eigen::Map<const Eigen::VectorXd>(x, n_)).col(0);
    ++solves;
  }
  mutable long solves = 0;

 private:
  static Eigen::SparseMatrix<double> shifted(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& mass, double sigma) {
    Eigen::SparseMatrix<double> K = -A;
    K += Eigen::SparseMatrix<double>((sigma * mass).asDiagonal());
    return K;
  }
  Spd_factorization factor_;
  Eigen::Index n_;
};

// Spectra operation: y = M x.
class Diagonal_product {
 public:
  using Scalar = double;
  explicit Diagonal_product(const Eigen::VectorXd& mass) : mass_(mass) {}
  Eigen::Index rows() const { return mass_.size(); }
  Eigen::Index cols() const { return mass_.size(); }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Eigen::VectorXd>(y, mass_.size()) = Eigen::Map<const Eigen::VectorXd>(x, mass_.size()).cwiseProduct(mass_);
  }

 private:
  const Eigen::VectorXd& mass_;
};

struct Solver_sizes {
  Eigen::Index wanted, ncv;
};

inline Solver_sizes check_spectrum_request(Eigen::Index n, const Spectrum_options& o) {
  if (o.count < 1) throw Input_error("spectrum: the number of eigenpairs must be at least 1 (got " + std::to_string(o.count) + ")");
  if (Eigen::Index(o.count) >= n)
    throw Input_error("spectrum: " + std::to_string(o.count) + " eigenpairs asked of an operator of size " + std::to_string(n) +
                      "; at most " + std::to_string(n - 1) + " (n - 1) can be computed");
  if (!(o.tolerance > 0 && o.tolerance < 1)) throw Input_error("spectrum: the tolerance must lie in (0, 1)");
  if (o.max_restarts < 1) throw Input_error("spectrum: the number of restarts must be at least 1");
  if (o.subspace < 0 || o.subspace == 1) throw Input_error("spectrum: the subspace dimension must be 0 (automatic) or >= 2");
  if (!(o.shift >= 0) || !std::isfinite(o.shift)) throw Input_error("spectrum: the shift must be 0 (automatic) or positive");
  const Eigen::Index extra = o.extra >= 0 ? o.extra : std::min(o.count, 8);
  const Eigen::Index wanted = std::min<Eigen::Index>(o.count + extra, n - 1);
  Eigen::Index ncv = o.subspace > 0 ? o.subspace : std::max<Eigen::Index>(2 * wanted + 20, 3 * wanted);
  ncv = std::min(ncv, n);
  if (ncv <= wanted)
    throw Input_error("spectrum: the subspace dimension " + std::to_string(ncv) + " must exceed the " +
                      std::to_string(wanted) + " eigenpairs computed");
  // Spectra keeps the Krylov basis (ncv vectors), its Lanczos factorization and the Ritz vectors.
  check_memory(double(n) * double(ncv + wanted + 4) * 2.0 * sizeof(double),
               "the Krylov basis of the eigensolver (" + std::to_string(ncv) + " vectors of " + std::to_string(n) + ")",
               "ask for fewer eigenpairs or a smaller subspace");
  return {wanted, ncv};
}

// Keeps the `count` eigenpairs of smallest |λ|, sorted, and measures the residuals.
template <class Apply>
void finish(Eigenpairs& e, const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors, int count, const Apply& apply,
            const Eigen::VectorXd& mass) {
  std::vector<Eigen::Index> order(std::size_t(values.size()));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return std::abs(values[a]) < std::abs(values[b]); });
  const Eigen::Index k = std::min<Eigen::Index>(count, values.size());
  e.values.resize(k);
  e.vectors.resize(vectors.rows(), k);
  for (Eigen::Index i = 0; i < k; ++i) {
    e.values[i] = values[order[std::size_t(i)]];
    e.vectors.col(i) = vectors.col(order[std::size_t(i)]);
    // Spectra's vectors are M-orthonormal in exact arithmetic; renormalise against drift.
    e.vectors.col(i) /= std::sqrt(e.vectors.col(i).dot(mass.cwiseProduct(e.vectors.col(i))));
    // A sign convention for reproducible output: the largest entry is positive.
    Eigen::Index at;
    e.vectors.col(i).cwiseAbs().maxCoeff(&at);
    if (e.vectors(at, i) < 0) e.vectors.col(i) = -e.vectors.col(i);
  }
  const Eigen::MatrixXd Aphi = apply(e.vectors);
  const Eigen::VectorXd inverse_root = mass.cwiseSqrt().cwiseInverse();
  e.residual = 0;
  for (Eigen::Index i = 0; i < k; ++i)
    e.residual = std::max(
        e.residual,
        (inverse_root.asDiagonal() * (Aphi.col(i) - e.values[i] * mass.cwiseProduct(e.vectors.col(i)))).norm());
}

[[noreturn]] inline void not_converged(const std::string& mode, long found, long wanted, long restarts, long ncv) {
  throw Error("spectrum: the " + mode + " Lanczos solver did not converge: " + std::to_string(found) + " of " +
              std::to_string(wanted) + " eigenpairs after " + std::to_string(restarts) + " restarts with a subspace of " +
              std::to_string(ncv) + " (raise the subspace dimension, the number of restarts or the tolerance)");
}

}  // namespace internal

/// Smallest-|λ| eigenpairs of A φ = λ M φ, A given by its action `apply(X)` (n x m -> n x m,
/// A symmetric negative semi-definite), M = diag(mass) > 0: Spectra's Cholesky mode. Throws
/// Input_error for count < 1 or count >= n, Error when Lanczos does not converge.
template <class Apply>
Eigenpairs smallest_eigenpairs(const Apply& apply, const Eigen::VectorXd& mass, const Spectrum_options& options = {}) {
  const Eigen::Index n = mass.size();
  internal::check_mass(mass, n, "spectrum");
  const internal::Solver_sizes sizes = internal::check_spectrum_request(n, options);
  internal::Function_product<const Apply&> op(apply, n);
  internal::Diagonal_cholesky cholesky(mass);
  Spectra::SymGEigsSolver<internal::Function_product<const Apply&>, internal::Diagonal_cholesky, Spectra::GEigsMode::Cholesky>
      solver(op, cholesky, sizes.wanted, sizes.ncv);
  solver.init();
  // λ <= 0: the largest algebraic eigenvalues are those of smallest |λ|.
  const Eigen::Index found = solver.compute(Spectra::SortRule::LargestAlge, options.max_restarts, options.tolerance,
                                            Spectra::SortRule::LargestAlge);
  if (solver.info() != Spectra::CompInfo::Successful || found < sizes.wanted)
    internal::not_converged("cholesky", long(found), long(sizes.wanted), long(solver.num_iterations()), long(sizes.ncv));
  Eigenpairs e;
  e.mode = "cholesky";
  e.restarts = long(solver.num_iterations());
  e.operations = op.products;
  internal::finish(e, solver.eigenvalues(), solver.eigenvectors(), options.count, apply, mass);
  return e;
}

/// Smallest-|λ| eigenpairs of A φ = λ M φ for a sparse A (symmetric, negative semi-definite,
/// full storage) and M = diag(mass) > 0, by the mode of `options` (see the top of the file).
inline Eigenpairs smallest_eigenpairs(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& mass,
                                      const Spectrum_options& options = {}) {
  const Eigen::Index n = mass.size();
  if (A.rows() != n || A.cols() != n)
    throw Input_error("spectrum: the matrix is " + std::to_string(A.rows()) + " x " + std::to_string(A.cols()) + " for a mass of " +
                      std::to_string(n));
  internal::check_mass(mass, n, "spectrum");
  const internal::Solver_sizes sizes = internal::check_spectrum_request(n, options);
  auto product = [&A](const Eigen::MatrixXd& x) { return Eigen::MatrixXd(A * x); };
  if (options.mode == Eigen_solver_mode::cholesky) return smallest_eigenpairs(product, mass, options);

  // σ: small against the first nonzero |λ| (about 4π / area for a closed surface of genus 0),
  // large enough to keep σM - A well conditioned (λ_max / σ).
  const double sigma = options.shift > 0 ? options.shift : 1e-3 * 4.0 * M_PI / mass.sum();
  std::unique_ptr<internal::Shifted_solve> solver_of_shift;
  try {
    solver_of_shift = std::make_unique<internal::Shifted_solve>(A, mass, sigma);  // ordering and symbolic analysis
  } catch (const Resource_error&) {
    if (options.mode != Eigen_solver_mode::automatic) throw;
    return smallest_eigenpairs(product, mass, options);
  }
  internal::Shifted_solve& solve = *solver_of_shift;
  const internal::Factor_size& predicted = solve.factor().predicted();
  if (options.mode == Eigen_solver_mode::automatic) {
    const bool fits = solve.factor().bytes() <= double(memory_limit_bytes());
    if (!fits || predicted.flops > options.max_factor_flops) return smallest_eigenpairs(product, mass, options);
  }
  solve.factor().factorize("sigma M - A (shift-invert eigensolver)",
                           "use --mode cholesky (products with A only) or a smaller t");
  internal::Diagonal_product mass_product(mass);
  Spectra::SymGEigsShiftSolver<internal::Shifted_solve, internal::Diagonal_product, Spectra::GEigsMode::ShiftInvert> solver(
      solve, mass_product, sizes.wanted, sizes.ncv, sigma);
  solver.init();
  // ν = 1 / (λ - σ): the largest |ν| are the λ nearest σ, i.e. of smallest |λ|.
  const Eigen::Index found = solver.compute(Spectra::SortRule::LargestMagn, options.max_restarts, options.tolerance,
                                            Spectra::SortRule::LargestAlge);
  if (solver.info() != Spectra::CompInfo::Successful || found < sizes.wanted)
    internal::not_converged("shift-invert", long(found), long(sizes.wanted), long(solver.num_iterations()), long(sizes.ncv));
  Eigenpairs e;
  e.mode = "shift-invert";
  e.shift = sigma;
  e.restarts = long(solver.num_iterations());
  e.operations = solve.solves;
  e.factor_nonzeros = predicted.nonzeros;
  internal::finish(e, solver.eigenvalues(), solver.eigenvectors(), options.count, product, mass);
  return e;
}

/// How L_h is applied inside the eigensolver.
enum class Heat_laplacian_evaluation {
  exact,  ///< Heat_laplacian::apply (separable convolution, no truncation, O(n) memory), Cholesky mode
  sparse  ///< the truncated symmetric_matrix(epsilon), any mode
};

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
inline Eigenpairs heat_laplacian_eigenpairs(const Heat_laplacian& L, const Spectrum_options& options = {},
                                            Heat_laplacian_evaluation evaluation = Heat_laplacian_evaluation::exact,
                                            double epsilon = 1e-12) {
  internal::check_spectrum_request(Eigen::Index(L.size()), options);  // fail before any heavy work
  if (evaluation == Heat_laplacian_evaluation::exact && options.mode == Eigen_solver_mode::shift_invert)
    throw Input_error("spectrum: shift-invert needs the sparse (truncated) L_h matrix; the exact L_h runs in Cholesky mode");
  const Eigen::VectorXd& mu = L.measures();
  const Eigen::Index n = mu.size();
  std::vector<Eigen::Index> kept;  // surfels of positive measure
  for (Eigen::Index i = 0; i < n; ++i)
    if (mu[i] > 0) kept.push_back(i);
  const Eigen::Index k = Eigen::Index(kept.size());
  if (k == n) {
    if (evaluation == Heat_laplacian_evaluation::sparse) return smallest_eigenpairs(L.symmetric_matrix(epsilon), mu, options);
    auto product = [&L, &mu](const Eigen::MatrixXd& x) { return Eigen::MatrixXd(mu.asDiagonal() * L.apply(x)); };
    return smallest_eigenpairs(product, mu, options);
  }
  if (k < 2) throw Input_error("spectrum: fewer than two surfels have a positive measure μ");
  auto expand = [&](const Eigen::MatrixXd& reduced) {
    Eigen::MatrixXd full = Eigen::MatrixXd::Zero(n, reduced.cols());
    for (Eigen::Index j = 0; j < k; ++j) full.row(kept[std::size_t(j)]) = reduced.row(j);
    return full;
  };
  auto restrict_rows = [&](const Eigen::MatrixXd& full) {
    Eigen::MatrixXd reduced(k, full.cols());
    for (Eigen::Index j = 0; j < k; ++j) reduced.row(j) = full.row(kept[std::size_t(j)]);
    return reduced;
  };
  Eigen::VectorXd mu_kept(k);
  for (Eigen::Index j = 0; j < k; ++j) mu_kept[j] = mu[kept[std::size_t(j)]];
  Eigenpairs e;
  if (evaluation == Heat_laplacian_evaluation::sparse) {
    const Eigen::SparseMatrix<double> A = L.symmetric_matrix(epsilon);
    std::vector<Eigen::Triplet<double>> pick;
    for (Eigen::Index j = 0; j < k; ++j) pick.emplace_back(j, kept[std::size_t(j)], 1.0);
    Eigen::SparseMatrix<double> P(k, n);
    P.setFromTriplets(pick.begin(), pick.end());
    const Eigen::SparseMatrix<double> A_kept = P * A * Eigen::SparseMatrix<double>(P.transpose());
    e = smallest_eigenpairs(A_kept, mu_kept, options);
  } else {
    auto product = [&](const Eigen::MatrixXd& x) {
      return Eigen::MatrixXd(mu_kept.asDiagonal() * restrict_rows(L.apply(expand(x))));
    };
    e = smallest_eigenpairs(product, mu_kept, options);
  }
  // Complete φ at the massless surfels: with φ(s) = 0 there, L_h φ (s) = a(s); applying L_h to
  // the indicator of the massless surfels gives -b(s) = -C Σ_r W_sr μ(r) at those surfels.
  Eigen::MatrixXd phi = expand(e.vectors);
  const Eigen::MatrixXd a = L.apply(phi);
  Eigen::VectorXd indicator = Eigen::VectorXd::Ones(n);
  for (Eigen::Index j : kept) indicator[j] = 0;
  const Eigen::VectorXd minus_b = L.apply(indicator);
  for (Eigen::Index s = 0; s < n; ++s) {
    if (mu[s] > 0) continue;
    for (Eigen::Index i = 0; i < phi.cols(); ++i) {
      const double denominator = -minus_b[s] + e.values[i];
      if (!(std::abs(denominator) > 1e-12 * std::abs(minus_b[s])))
        throw Input_error("spectrum: a surfel of measure 0 resonates with the eigenvalue " + std::to_string(e.values[i]));
      phi(s, i) = a(s, i) / denominator;
    }
  }
  e.vectors = std::move(phi);
  e.massless = long(n - k);
  return e;
}

/// Eigenpairs of L_COT = D^-1 Q on a triangle mesh (Γ, Γ^P or any): Q φ = λ D φ; vertex i is
/// entry i of the eigenvectors.
inline Eigenpairs cotangent_eigenpairs(const Surface_mesh& triangle_mesh, const Spectrum_options& options = {}) {
  internal::check_spectrum_request(Eigen::Index(triangle_mesh.number_of_vertices()), options);
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  cotangent_laplacian(triangle_mesh, Q, D);
  return smallest_eigenpairs(Q, D, options);
}

}  // namespace dlap

#endif
