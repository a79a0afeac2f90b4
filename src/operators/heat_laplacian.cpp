// L_h's evaluations (heat_laplacian.h), compiled once: the separable convolution, the
// pairwise reference and the truncated matrices.
#include "dlap/operators/heat_laplacian.h"

#include <unordered_map>

#include "dlap/internal/cell_grid.h"
#include "dlap/support/parallel.h"

namespace dlap {

Eigen::MatrixXd Heat_laplacian::apply(const Eigen::MatrixXd& f) const {
  check_values(f);
  const std::size_t n = size();
  const Eigen::Index m = f.cols(), signals = m + 1;  // μ f_0, ..., μ f_{m-1}, μ
  std::array<int, 3> lo = q_[0], hi = q_[0];
  for (const auto& q : q_)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], q[a]), hi[a] = std::max(hi[a], q[a]);
  const int Lx = hi[0] - lo[0] + 1, Ly = hi[1] - lo[1] + 1, Lz = hi[2] - lo[2] + 1;
  // One 1-D kernel per axis (the same three for cubic voxels).
  const std::array<int, 3> extent{Lx, Ly, Lz};
  std::array<std::vector<double>, 3> kernels;
  for (int a = 0; a < 3; ++a) {
    kernels[std::size_t(a)].resize(std::size_t(extent[std::size_t(a)]));
    for (int d = 0; d < extent[std::size_t(a)]; ++d) kernels[std::size_t(a)][std::size_t(d)] = kernel_1d(a, d);
  }
  const std::vector<double>&kx = kernels[0], &ky = kernels[1], &kz = kernels[2];
  // The x-pass and y-pass planes, K_y, the sums, the result and its copy to the caller.
  check_memory(2.0 * double(Ly) * double(Lx) * double(signals) * 8.0 + double(Ly) * double(Ly) * 8.0 +
                   double(n) * double(signals + 2 * m) * 8.0,
               "applying L_h (" + std::to_string(Lx) + " x " + std::to_string(Ly) + " x " + std::to_string(Lz) +
                   " lattice, " + std::to_string(signals) + " signals)");

  // Sources grouped by plane z.
  std::vector<std::vector<std::size_t>> planes(static_cast<std::size_t>(Lz));
  for (std::size_t i = 0; i < n; ++i) planes[std::size_t(q_[i][2] - lo[2])].push_back(i);
  std::vector<int> nonempty;
  for (int z = 0; z < Lz; ++z)
    if (!planes[std::size_t(z)].empty()) nonempty.push_back(z);

  // Row-major passes: a source writes one contiguous row of X, a target reads contiguous signals of Y.
  // The planes go in order and each pass splits into pieces that do not depend on the thread
  // count (rows, fixed column blocks, targets), so the result is the same bits on any number
  // of cores.
  using Row_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Row_matrix x_pass, y_pass, sums = Row_matrix::Zero(Eigen::Index(n), signals);
  Eigen::MatrixXd kernel_y;
  const Eigen::Index columns = Eigen::Index(Lx) * signals, column_block = 256;
  for (const int z : nonempty) {
    // Sources of this plane by row y (index order within a row), rows in increasing y.
    std::vector<std::pair<int, std::size_t>> by_row;
    for (std::size_t i : planes[std::size_t(z)]) by_row.emplace_back(q_[i][1] - lo[1], i);
    std::stable_sort(by_row.begin(), by_row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<int> rows;
    std::vector<std::size_t> row_start;
    for (std::size_t k = 0; k < by_row.size(); ++k)
      if (rows.empty() || rows.back() != by_row[k].first) rows.push_back(by_row[k].first), row_start.push_back(k);
    row_start.push_back(by_row.size());
    const Eigen::Index R = Eigen::Index(rows.size());
    // x-pass: X(row, x * signals + c) = Σ_sources in row g_c K(x - x_r).
    x_pass.setZero(R, columns);
    internal::parallel_for_ranges(rows.size(), 16, [&](std::size_t row_begin, std::size_t row_end) {
      for (std::size_t row = row_begin; row < row_end; ++row) {
        double* out = x_pass.row(Eigen::Index(row)).data();
        for (std::size_t k = row_start[row]; k < row_start[row + 1]; ++k) {
          const std::size_t i = by_row[k].second;
          const int xr = q_[i][0] - lo[0];
          const double mu = mu_[Eigen::Index(i)];
          double g[64];
          const Eigen::Index chunk = std::min<Eigen::Index>(m, 63);
          for (Eigen::Index c0 = 0; c0 < m; c0 += chunk) {
            const Eigen::Index c1 = std::min(m, c0 + chunk);
            for (Eigen::Index c = c0; c < c1; ++c) g[c - c0] = f(Eigen::Index(i), c);
            for (int x = 0; x < Lx; ++x) {
              const double k_x = kx[std::size_t(std::abs(x - xr))] * mu;
              double* cell = out + Eigen::Index(x) * signals;
              for (Eigen::Index c = c0; c < c1; ++c) cell[c] += k_x * g[c - c0];
            }
          }
          for (int x = 0; x < Lx; ++x) out[Eigen::Index(x) * signals + m] += kx[std::size_t(std::abs(x - xr))] * mu;
        }
      }
    });
    // y-pass: Y = K_y X, K_y(y, j) = K(y - rows[j]), by blocks of columns.
    kernel_y.resize(Ly, R);
    for (Eigen::Index j = 0; j < R; ++j)
      for (int y = 0; y < Ly; ++y) kernel_y(y, j) = ky[std::size_t(std::abs(y - rows[std::size_t(j)]))];
    y_pass.resize(Ly, columns);
    const std::size_t blocks = std::size_t((columns + column_block - 1) / column_block);
    internal::parallel_for_each_index(blocks, [&](std::size_t b) {
      const Eigen::Index c0 = Eigen::Index(b) * column_block, width = std::min(column_block, columns - c0);
      y_pass.middleCols(c0, width).noalias() = kernel_y * x_pass.middleCols(c0, width);
    });
    // z-pass at the targets.
    internal::parallel_for_ranges(n, 1024, [&](std::size_t s_begin, std::size_t s_end) {
      for (std::size_t s = s_begin; s < s_end; ++s) {
        const double k = kz[std::size_t(std::abs(q_[s][2] - lo[2] - z))];
        if (k == 0.0) continue;
        const double* in = y_pass.row(q_[s][1] - lo[1]).data() + Eigen::Index(q_[s][0] - lo[0]) * signals;
        double* acc = sums.row(Eigen::Index(s)).data();
        for (Eigen::Index c = 0; c < signals; ++c) acc[c] += k * in[c];
      }
    });
  }
  // (L f)(s) = C (Σ_r W μ_r f_r - f_s Σ_r W μ_r); the r = s terms cancel.
  Eigen::MatrixXd result(Eigen::Index(n), m);
  const double C = normalization();
  for (Eigen::Index c = 0; c < m; ++c) result.col(c) = C * (sums.col(c) - f.col(c).cwiseProduct(sums.col(m)));
  return result;
}

Eigen::MatrixXd Heat_laplacian::apply_dense(const Eigen::MatrixXd& f) const {
  check_values(f);
  const std::size_t n = size();
  const Eigen::Index m = f.cols();
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(Eigen::Index(n), m);
  const double scale = 0.25 * spacing_[0] * spacing_[0] / (4.0 * t_);  // |ṙ - ṡ|^2 / 4t from half-lattice units
  const double wy = axis_weight(1), wz = axis_weight(2);
  const double C = normalization();
  internal::parallel_for_ranges(n, 64, [&](std::size_t range_begin, std::size_t range_end) {
    Eigen::VectorXd sum(m);
    for (std::size_t s = range_begin; s != range_end; ++s) {
      sum.setZero();
      for (std::size_t r = 0; r < n; ++r) {
        if (r == s) continue;
        const double dx = q_[r][0] - q_[s][0], dy = q_[r][1] - q_[s][1], dz = q_[r][2] - q_[s][2];
        const double w = std::exp(-(dx * dx + dy * dy * wy + dz * dz * wz) * scale) * mu_[Eigen::Index(r)];
        for (Eigen::Index c = 0; c < m; ++c) sum[c] += w * (f(Eigen::Index(r), c) - f(Eigen::Index(s), c));
      }
      result.row(Eigen::Index(s)) = C * sum.transpose();
    }
  });
  return result;
}

Eigen::SparseMatrix<double> Heat_laplacian::assemble(double epsilon, bool symmetric) const {
  const double rho = heat_kernel_cutoff(t_, epsilon);
  const std::size_t n = size();
  // Cells of side ρ (per axis, in half steps of that axis); pairs are looked for in the 27
  // neighbouring cells.
  std::array<double, 3> cell;
  for (int a = 0; a < 3; ++a) cell[std::size_t(a)] = std::max(rho / (0.5 * spacing_[std::size_t(a)]), 1.0);
  auto cell_of = [&](const std::array<int, 3>& q) {
    return internal::Cell_grid::Cell{long(std::floor(q[0] / cell[0])), long(std::floor(q[1] / cell[1])),
                                     long(std::floor(q[2] / cell[2]))};
  };
  const internal::Cell_grid grid(n, [&](std::size_t i) { return cell_of(q_[i]); });
  const double rho2 = (rho / (0.5 * spacing_[0])) * (rho / (0.5 * spacing_[0]));  // in half steps along x
  const double scale = 0.25 * spacing_[0] * spacing_[0] / (4.0 * t_);
  const double wy = axis_weight(1), wz = axis_weight(2);
  auto for_neighbours = [&](std::size_t s, auto&& visit) {
    grid.for_each_around(cell_of(q_[s]), [&](std::size_t r) {
      if (r == s) return;
      const double ex = q_[r][0] - q_[s][0], ey = q_[r][1] - q_[s][1], ez = q_[r][2] - q_[s][2];
      const double d2 = ex * ex + ey * ey * wy + ez * ez * wz;
      if (d2 <= rho2) visit(r, std::exp(-d2 * scale));
    });
  };
  // Count first, so that a matrix too large for memory is refused before it is built.
  std::vector<std::size_t> counts(n, 0);
  internal::parallel_for_each_index(n, [&](std::size_t s) { for_neighbours(s, [&](std::size_t, double) { ++counts[s]; }); });
  double nonzeros = double(n);
  for (std::size_t c : counts) nonzeros += double(c);
  // Built as per-row triplets (16 B a nonzero), gathered into one list (16 B: the freed rows stay
  // with the allocator), then compressed by Eigen through a transposed copy (12 B) into the
  // result (12 B), with Eigen's slack: 64 B. Measured peak (less the start and the Krylov basis)
  // of `dlap spectrum --evaluation sparse` on the sphere at h = 0.02: 57-63 B a nonzero for
  // 6.3e6-24.8e6 nonzeros (it was estimated at 24 B, and a run peaked at 2.5 times its check).
  check_memory(nonzeros * 64.0,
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
