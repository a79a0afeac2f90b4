/// \file
/// The heat-kernel operator for points off any lattice (METHOD §5, §6): Point_heat_laplacian,
/// e.g. L_MESH of Belkin, Sun and Wang on Γ^P (classical_laplacians.h), and the kernel cutoff
/// heat_kernel_cutoff shared with L_h (heat_laplacian.h). Its own header so that the classical
/// operators do not depend on the whole of L_h.
#ifndef DLAP_POINT_HEAT_LAPLACIAN_H
#define DLAP_POINT_HEAT_LAPLACIAN_H

#include "dlap/support/parallel.h"

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "dlap/internal/cell_grid.h"
#include "dlap/support/errors.h"

namespace dlap {

/// ρ = sqrt(4 t ln(1/ε)): beyond it every kernel weight is below ε.
inline double heat_kernel_cutoff(double t, double epsilon) {
  if (!(epsilon > 0 && epsilon < 1)) throw Input_error("the kernel tolerance must lie in (0, 1)");
  return std::sqrt(4.0 * t * std::log(1.0 / epsilon));
}

/// The heat-kernel operator for points off any lattice (for instance L_MESH of Belkin, Sun and
/// Wang on Γ^P, METHOD §6): (L f)(w) = C Σ_p a_p exp(-|p - w|^2 / 4t) (f(p) - f(w)), with the
/// weights a_p (the area weights A_f / 3 summed per vertex for L_MESH). Pairs beyond
/// heat_kernel_cutoff(t, ε) are found with a grid of cells of that size and the others
/// dropped; ε = 0 sums all pairs.
class Point_heat_laplacian {
 public:
  /// Points p, their weights a_p, the time t and the tolerance ε (0: all pairs). Throws
  /// Input_error for no points, one weight per point missing, t <= 0, ε outside [0, 1) or
  /// non-finite values.
  Point_heat_laplacian(std::vector<Eigen::Vector3d> points, std::vector<double> weights, double t, double epsilon = 0.0)
      : p_(std::move(points)), a_(std::move(weights)), t_(t), epsilon_(epsilon) {
    if (p_.empty()) throw Input_error("heat kernel operator: no points");
    if (p_.size() != a_.size()) throw Input_error("heat kernel operator: one weight per point is needed");
    if (!(t > 0) || !std::isfinite(t)) throw Input_error("heat kernel operator: t must be a positive finite number");
    if (!std::isfinite(1.0 / (4.0 * M_PI * t * t)))
      throw Input_error("heat kernel operator: t = " + number_text(t) + " is too small: the normalisation "
                        "1/(4 pi t^2) overflows");
    if (!(epsilon >= 0 && epsilon < 1)) throw Input_error("heat kernel operator: the tolerance must lie in [0, 1)");
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (!p_[i].allFinite() || !std::isfinite(a_[i])) throw Input_error("heat kernel operator: non-finite point or weight");
  }
  /// Number of points n.
  std::size_t size() const { return p_.size(); }
  /// Heat-kernel time t.
  double t() const { return t_; }

  /// L applied to each column of `f` (n x m).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& f) const {
    if (std::size_t(f.rows()) != size())
      throw Input_error("heat kernel operator: the function has " + std::to_string(f.rows()) + " values for " +
                        std::to_string(size()) + " points");
    const std::size_t n = size();
    const Eigen::Index m = f.cols();
    const double C = 1.0 / (4.0 * M_PI * t_ * t_), inv4t = 1.0 / (4.0 * t_);
    Eigen::MatrixXd result(Eigen::Index(n), m);
    auto add_pair = [&](std::size_t w, std::size_t r, Eigen::VectorXd& sum) {
      const double k = a_[r] * std::exp(-(p_[r] - p_[w]).squaredNorm() * inv4t);
      for (Eigen::Index c = 0; c < m; ++c) sum[c] += k * (f(Eigen::Index(r), c) - f(Eigen::Index(w), c));
    };
    if (epsilon_ == 0.0) {
      internal::parallel_for_ranges(n, 64, [&](std::size_t range_begin, std::size_t range_end) {
        Eigen::VectorXd sum(m);
        for (std::size_t w = range_begin; w != range_end; ++w) {
          sum.setZero();
          for (std::size_t r = 0; r < n; ++r) add_pair(w, r, sum);
          result.row(Eigen::Index(w)) = C * sum.transpose();
        }
      });
      return result;
    }
    const double rho = heat_kernel_cutoff(t_, epsilon_);
    auto cell_of = [rho](const Eigen::Vector3d& p) {
      return internal::Cell_grid::Cell{long(std::floor(p[0] / rho)), long(std::floor(p[1] / rho)), long(std::floor(p[2] / rho))};
    };
    const internal::Cell_grid grid(n, [&](std::size_t i) { return cell_of(p_[i]); });
    internal::parallel_for_ranges(n, 64, [&](std::size_t range_begin, std::size_t range_end) {
      Eigen::VectorXd sum(m);
      for (std::size_t w = range_begin; w != range_end; ++w) {
        sum.setZero();
        grid.for_each_around(cell_of(p_[w]), [&](std::size_t r) {
          if ((p_[r] - p_[w]).squaredNorm() <= rho * rho) add_pair(w, r, sum);
        });
        result.row(Eigen::Index(w)) = C * sum.transpose();
      }
    });
    return result;
  }

 private:
  std::vector<Eigen::Vector3d> p_;
  std::vector<double> a_;
  double t_, epsilon_;
};

}  // namespace dlap

#endif
