/// \file
/// The digital heat-kernel Laplace–Beltrami operator L_h (METHOD §5; Caissard, Coeurjolly,
/// Lachaud, Roussillon, JMIV 2019):
///
///     (L_h f)(s) = 1 / (4 π t^2) Σ_r exp(-|ṙ - ṡ|^2 / (4t)) (f(r) - f(s)) μ(r),
///
/// over all surfels r, with t = c h^α. Conventions: Δ = div grad (unit sphere: L_h z -> -2 z),
/// so L_h is negative semi-definite in the μ-weighted inner product; M = diag(μ); the
/// symmetric form A = M L_h = C (M W M - diag(M W M 1)) has A 1 = 0.
///
/// Evaluations:
///  - apply(): exact and fast. The centroids lie on the lattice (h/2) Z^3 and the Gaussian is
///    separable, so Σ_r W_rs g_r is a discrete convolution evaluated at lattice points, done
///    plane by plane: a pass along x from the sources, a dense matrix product along y (GEMM),
///    and an accumulation along z at the targets. No truncation: the result equals the pairwise
///    sum up to floating point.
///  - apply_dense(): the plain double loop over pairs (parallel), the reference.
///  - sparse_matrix() / symmetric_matrix(): truncated at ρ = sqrt(4 t ln(1/ε)), so that every
///    dropped weight is below ε times the largest (exp(-ρ^2 / 4t) = ε).
///
/// Point_heat_laplacian (point_heat_laplacian.h, with heat_kernel_cutoff) is the same operator
/// for points off any lattice (e.g. L_MESH on Γ^P).
#ifndef DLAP_HEAT_LAPLACIAN_H
#define DLAP_HEAT_LAPLACIAN_H

#include "dlap/support/parallel.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

#include "dlap/surface/digital_surface.h"
#include "dlap/support/errors.h"
#include "dlap/internal/cell_grid.h"
#include "dlap/support/named_parameters.h"
#include "dlap/operators/point_heat_laplacian.h"
#include "dlap/support/resources.h"

namespace dlap {

/// t = t_coefficient * h^alpha (defaults c = 0.1, α = 1/3), or the absolute `t`.
/// Throws Input_error for h <= 0, α <= 0, c <= 0, t <= 0 or non-finite values.
inline double heat_kernel_time(double h, const Named_parameters& np = {}) {
  if (!(h > 0) || !std::isfinite(h)) throw Input_error("the grid step h must be a positive finite number");
  if (np.t_value()) {
    const double t = *np.t_value();
    if (!(t > 0) || !std::isfinite(t)) throw Input_error("the heat kernel time t must be a positive finite number");
    return t;
  }
  const double c = np.t_coefficient_or(0.1), alpha = np.alpha_or(1.0 / 3.0);
  if (!(c > 0) || !std::isfinite(c)) throw Input_error("the coefficient c of t = c h^alpha must be positive and finite");
  if (!(alpha > 0) || !std::isfinite(alpha)) throw Input_error("alpha of t = c h^alpha must be positive and finite");
  return c * std::pow(h, alpha);
}

/// L_h on surfel centroids (points of (h/2) Z^3).
class Heat_laplacian {
 public:
  /// `half_lattice[i]` = 2 (ṡ_i - origin) / h (integers), `measures[i]` = μ(s_i).
  Heat_laplacian(std::vector<std::array<int, 3>> half_lattice, std::vector<double> measures, double h, double t)
      : q_(std::move(half_lattice)), mu_(measures.size()), h_(h), t_(t) {
    if (q_.empty()) throw Input_error("L_h: the surface is empty");
    if (q_.size() != measures.size()) throw Input_error("L_h: one measure per surfel is needed");
    if (!(h > 0) || !std::isfinite(h)) throw Input_error("L_h: h must be a positive finite number");
    if (!(t > 0) || !std::isfinite(t)) throw Input_error("L_h: t must be a positive finite number");
    for (std::size_t i = 0; i < measures.size(); ++i) {
      if (!(measures[i] >= 0) || !std::isfinite(measures[i])) throw Input_error("L_h: surfel measures must be finite and >= 0");
      mu_[Eigen::Index(i)] = measures[i];
    }
  }

  /// L_h of a digital surface with its measures μ (estimate_normals() first); t from the
  /// named parameters t, or t_coefficient and alpha (heat_kernel_time).
  explicit Heat_laplacian(const Digital_surface& surface, const Named_parameters& np = {})
      : Heat_laplacian(surface.half_lattice(), surface.measures(), surface.h(), heat_kernel_time(surface.h(), np)) {}
  /// The same with other measures: a readable Face_index -> double map of μ.
  template <class MeasureMap>
  Heat_laplacian(const Digital_surface& surface, const MeasureMap& measures, const Named_parameters& np = {})
      : Heat_laplacian(surface.half_lattice(), measures_of(surface, measures), surface.h(),
                       heat_kernel_time(surface.h(), np)) {}

  /// Number of surfels n.
  std::size_t size() const { return q_.size(); }
  /// Heat-kernel time t.
  double t() const { return t_; }
  /// Grid step h.
  double h() const { return h_; }
  /// 1 / (4 π t^2).
  double normalization() const { return 1.0 / (4.0 * M_PI * t_ * t_); }
  /// μ(s_i), the diagonal of M.
  const Eigen::VectorXd& measures() const { return mu_; }
  /// 2 (ṡ_i - origin) / h of every surfel.
  const std::vector<std::array<int, 3>>& half_lattice() const { return q_; }

  /// L_h applied to each column of `f` (n x m): exact separable convolution (see the top).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& f) const;
  /// L_h of a face property map of the digital surface (Face_index -> double) into `result`.
  template <class InputMap, class OutputMap>
  void apply(const Digital_surface& surface, const InputMap& f, OutputMap result) const {
    if (surface.number_of_surfels() != size()) throw Input_error("L_h: the surface does not match the operator");
    Eigen::MatrixXd values(Eigen::Index(size()), 1);
    for (std::size_t i = 0; i < size(); ++i) values(Eigen::Index(i), 0) = get(f, Digital_surface::face(i));
    const Eigen::MatrixXd out = apply(values);
    for (std::size_t i = 0; i < size(); ++i) put(result, Digital_surface::face(i), out(Eigen::Index(i), 0));
  }
  /// The same as the pairwise double loop (O(n^2), parallel): the reference.
  Eigen::MatrixXd apply_dense(const Eigen::MatrixXd& f) const;
  /// Truncated L_h = C (W M - diag(W M 1)) with pairs beyond heat_kernel_cutoff(t, ε) dropped.
  /// Each row loses at most ε of each weight; throws Resource_error when the matrix would not fit.
  Eigen::SparseMatrix<double> sparse_matrix(double epsilon = 1e-12) const { return assemble(epsilon, false); }
  /// Symmetric form A = M L_h, truncated the same way (symmetric, A 1 = 0).
  Eigen::SparseMatrix<double> symmetric_matrix(double epsilon = 1e-12) const { return assemble(epsilon, true); }

  /// The values of a Face_index -> double map, face by face.
  template <class MeasureMap>
  static std::vector<double> measures_of(const Digital_surface& surface, const MeasureMap& measures) {
    std::vector<double> mu(surface.number_of_surfels());
    for (std::size_t i = 0; i < mu.size(); ++i) mu[i] = get(measures, Digital_surface::face(i));
    return mu;
  }

 private:
  void check_values(const Eigen::MatrixXd& f) const {
    if (std::size_t(f.rows()) != size())
      throw Input_error("L_h: the function has " + std::to_string(f.rows()) + " values for " + std::to_string(size()) +
                        " surfels");
    if (!f.allFinite()) throw Input_error("L_h: the function has non-finite values");
  }
  double kernel_1d(int d) const {
    const double x = 0.5 * h_ * d;
    return std::exp(-x * x / (4.0 * t_));
  }
  Eigen::SparseMatrix<double> assemble(double epsilon, bool symmetric) const;

  std::vector<std::array<int, 3>> q_;
  Eigen::VectorXd mu_;
  double h_, t_;
};

inline Eigen::MatrixXd Heat_laplacian::apply(const Eigen::MatrixXd& f) const {
  check_values(f);
  const std::size_t n = size();
  const Eigen::Index m = f.cols(), signals = m + 1;  // μ f_0, ..., μ f_{m-1}, μ
  std::array<int, 3> lo = q_[0], hi = q_[0];
  for (const auto& q : q_)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], q[a]), hi[a] = std::max(hi[a], q[a]);
  const int Lx = hi[0] - lo[0] + 1, Ly = hi[1] - lo[1] + 1, Lz = hi[2] - lo[2] + 1;
  const int Lmax = std::max({Lx, Ly, Lz});
  std::vector<double> k1(static_cast<std::size_t>(Lmax));
  for (int d = 0; d < Lmax; ++d) k1[std::size_t(d)] = kernel_1d(d);
  // Per-thread buffers: the x-pass (rows with sources x (x, signal)) and the y-pass result.
  check_memory(2.0 * 2.0 * double(Ly) * double(Lx) * double(signals) * 8.0 + double(n) * double(signals) * 8.0 * 3.0,
               "applying L_h (" + std::to_string(Lx) + " x " + std::to_string(Ly) + " x " + std::to_string(Lz) +
                   " lattice, " + std::to_string(signals) + " signals)");

  // Sources grouped by plane z.
  std::vector<std::vector<std::size_t>> planes(static_cast<std::size_t>(Lz));
  for (std::size_t i = 0; i < n; ++i) planes[std::size_t(q_[i][2] - lo[2])].push_back(i);
  std::vector<int> nonempty;
  for (int z = 0; z < Lz; ++z)
    if (!planes[std::size_t(z)].empty()) nonempty.push_back(z);

  // Row-major passes: a source writes one contiguous row of X, a target reads contiguous signals of Y.
  using Row_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct Workspace {
    Row_matrix x_pass, y_pass, accumulated;
    Eigen::MatrixXd kernel_y;
  };
  // One block of planes per thread (every blocks-th plane, for balance), each with its own
  // accumulator, summed in block order: the result does not depend on the scheduling.
  const std::size_t blocks = std::min<std::size_t>(nonempty.size(), std::size_t(std::max(1, internal::max_concurrency())));
  std::vector<Workspace> workspaces(blocks);
  internal::parallel_for_each_index(blocks, [&](std::size_t b) {
    Workspace& w = workspaces[b];
    w.accumulated = Row_matrix::Zero(Eigen::Index(n), signals);
    for (std::size_t p = b; p < nonempty.size(); p += blocks) {
      const int z = nonempty[p];
      const auto& sources = planes[std::size_t(z)];
      // Distinct rows y holding sources in this plane.
      std::vector<int> rows;
      for (std::size_t i : sources) rows.push_back(q_[i][1] - lo[1]);
      std::sort(rows.begin(), rows.end());
      rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
      const Eigen::Index R = Eigen::Index(rows.size());
      // x-pass: X(row, x * signals + c) = Σ_sources in row g_c K(x - x_r).
      w.x_pass.setZero(R, Eigen::Index(Lx) * signals);
      for (std::size_t i : sources) {
        const Eigen::Index row = Eigen::Index(std::lower_bound(rows.begin(), rows.end(), q_[i][1] - lo[1]) - rows.begin());
        const int xr = q_[i][0] - lo[0];
        const double mu = mu_[Eigen::Index(i)];
        double g[64];
        const Eigen::Index chunk = std::min<Eigen::Index>(m, 63);
        double* out = w.x_pass.row(row).data();
        for (Eigen::Index c0 = 0; c0 < m; c0 += chunk) {
          const Eigen::Index c1 = std::min(m, c0 + chunk);
          for (Eigen::Index c = c0; c < c1; ++c) g[c - c0] = f(Eigen::Index(i), c);
          for (int x = 0; x < Lx; ++x) {
            const double k = k1[std::size_t(std::abs(x - xr))] * mu;
            double* cell = out + Eigen::Index(x) * signals;
            for (Eigen::Index c = c0; c < c1; ++c) cell[c] += k * g[c - c0];
          }
        }
        for (int x = 0; x < Lx; ++x) out[Eigen::Index(x) * signals + m] += k1[std::size_t(std::abs(x - xr))] * mu;
      }
      // y-pass: Y = K_y X, K_y(y, j) = K(y - rows[j]).
      w.kernel_y.resize(Ly, R);
      for (Eigen::Index j = 0; j < R; ++j)
        for (int y = 0; y < Ly; ++y) w.kernel_y(y, j) = k1[std::size_t(std::abs(y - rows[std::size_t(j)]))];
      w.y_pass.noalias() = w.kernel_y * w.x_pass;
      // z-pass at the targets.
      for (std::size_t s = 0; s < n; ++s) {
        const double k = k1[std::size_t(std::abs(q_[s][2] - lo[2] - z))];
        if (k == 0.0) continue;
        const double* in = w.y_pass.row(q_[s][1] - lo[1]).data() + Eigen::Index(q_[s][0] - lo[0]) * signals;
        double* acc = w.accumulated.row(Eigen::Index(s)).data();
        for (Eigen::Index c = 0; c < signals; ++c) acc[c] += k * in[c];
      }
    }
  });
  Row_matrix sums = Row_matrix::Zero(Eigen::Index(n), signals);
  for (const Workspace& w : workspaces) sums += w.accumulated;
  // (L f)(s) = C (Σ_r W μ_r f_r - f_s Σ_r W μ_r); the r = s terms cancel.
  Eigen::MatrixXd result(Eigen::Index(n), m);
  const double C = normalization();
  for (Eigen::Index c = 0; c < m; ++c) result.col(c) = C * (sums.col(c) - f.col(c).cwiseProduct(sums.col(m)));
  return result;
}

inline Eigen::MatrixXd Heat_laplacian::apply_dense(const Eigen::MatrixXd& f) const {
  check_values(f);
  const std::size_t n = size();
  const Eigen::Index m = f.cols();
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(Eigen::Index(n), m);
  const double scale = 0.25 * h_ * h_ / (4.0 * t_);  // |ṙ - ṡ|^2 / 4t from half-lattice units
  const double C = normalization();
  internal::parallel_for_ranges(n, 64, [&](std::size_t range_begin, std::size_t range_end) {
    Eigen::VectorXd sum(m);
    for (std::size_t s = range_begin; s != range_end; ++s) {
      sum.setZero();
      for (std::size_t r = 0; r < n; ++r) {
        if (r == s) continue;
        const double dx = q_[r][0] - q_[s][0], dy = q_[r][1] - q_[s][1], dz = q_[r][2] - q_[s][2];
        const double w = std::exp(-(dx * dx + dy * dy + dz * dz) * scale) * mu_[Eigen::Index(r)];
        for (Eigen::Index c = 0; c < m; ++c) sum[c] += w * (f(Eigen::Index(r), c) - f(Eigen::Index(s), c));
      }
      result.row(Eigen::Index(s)) = C * sum.transpose();
    }
  });
  return result;
}

inline Eigen::SparseMatrix<double> Heat_laplacian::assemble(double epsilon, bool symmetric) const {
  const double rho = heat_kernel_cutoff(t_, epsilon);
  const std::size_t n = size();
  // Cells of side ρ on the half lattice; pairs are looked for in the 27 neighbouring cells.
  const double cell = std::max(rho / (0.5 * h_), 1.0);
  auto cell_of = [&](const std::array<int, 3>& q) {
    return internal::Cell_grid::Cell{long(std::floor(q[0] / cell)), long(std::floor(q[1] / cell)), long(std::floor(q[2] / cell))};
  };
  const internal::Cell_grid grid(n, [&](std::size_t i) { return cell_of(q_[i]); });
  const double rho2 = (rho / (0.5 * h_)) * (rho / (0.5 * h_));
  const double scale = 0.25 * h_ * h_ / (4.0 * t_);
  auto for_neighbours = [&](std::size_t s, auto&& visit) {
    grid.for_each_around(cell_of(q_[s]), [&](std::size_t r) {
      if (r == s) return;
      const double ex = q_[r][0] - q_[s][0], ey = q_[r][1] - q_[s][1], ez = q_[r][2] - q_[s][2];
      const double d2 = ex * ex + ey * ey + ez * ez;
      if (d2 <= rho2) visit(r, std::exp(-d2 * scale));
    });
  };
  // Count first, so that a matrix too large for memory is refused before it is built.
  std::vector<std::size_t> counts(n, 0);
  internal::parallel_for_each_index(n, [&](std::size_t s) { for_neighbours(s, [&](std::size_t, double) { ++counts[s]; }); });
  double nonzeros = double(n);
  for (std::size_t c : counts) nonzeros += double(c);
  check_memory(nonzeros * 2.0 * (sizeof(double) + sizeof(int)),
               "the truncated L_h matrix (" + std::to_string(std::size_t(nonzeros)) + " nonzeros, cut-off " +
                   std::to_string(rho) + ")",
               "use a smaller t or a larger tolerance, or apply L_h without a matrix");
  const double C = normalization();
  std::vector<std::vector<Eigen::Triplet<double>>> rows(n);
  internal::parallel_for_each_index(n, [&](std::size_t s) {
    auto& row = rows[s];
    row.reserve(counts[s] + 1);
    const double scale_s = symmetric ? mu_[Eigen::Index(s)] : 1.0;
    double diagonal = 0.0;
    for_neighbours(s, [&](std::size_t r, double w) {
      const double value = C * scale_s * w * mu_[Eigen::Index(r)];
      row.emplace_back(int(s), int(r), value);
      diagonal -= value;
    });
    row.emplace_back(int(s), int(s), diagonal);
  });
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(std::size_t(nonzeros));
  for (auto& row : rows) {
    triplets.insert(triplets.end(), row.begin(), row.end());
    std::vector<Eigen::Triplet<double>>().swap(row);
  }
  Eigen::SparseMatrix<double> matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  return matrix;
}

}  // namespace dlap

#endif
