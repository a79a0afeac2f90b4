#include "dlap/operators/sheet_heat_laplacian.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "dlap/internal/surface_walk.h"
#include "dlap/support/errors.h"
#include "dlap/support/parallel.h"
#include "dlap/surface/surface_functions.h"

namespace dlap {

Eigen::MatrixXd sheet_restricted_heat_laplacian_rows(const Digital_surface& surface, double t,
                                                     const std::vector<std::size_t>& rows, const Eigen::MatrixXd& f,
                                                     const Named_parameters& np, Sheet_rows_summary* summary) {
  const std::size_t n = surface.number_of_surfels();
  if (!(t > 0) || !std::isfinite(t)) throw Input_error("L_h on the sheet: t must be a positive finite number");
  if (std::size_t(f.rows()) != n)
    throw Input_error("L_h on the sheet: f must have one row per surfel (" + std::to_string(n) + "), not " +
                      std::to_string(f.rows()));
  for (std::size_t r : rows)
    if (r >= n) throw Input_error("L_h on the sheet: row " + std::to_string(r) + " is not a surfel");
  const double epsilon = np.tolerance_or(1e-12);
  if (!(epsilon > 0 && epsilon < 1)) throw Input_error("L_h on the sheet: the tolerance must be in (0, 1)");
  const double reach = std::sqrt(4.0 * t * std::log(1.0 / epsilon));
  const double reach2 = reach * reach, C = 1.0 / (4.0 * M_PI * t * t);
  const std::vector<double> mu = surface.measures();
  const Eigen::MatrixXd c = centroid_coordinates(surface);
  const internal::Quad_neighbours next = internal::quad_neighbours(surface.mesh());
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(Eigen::Index(rows.size()), f.cols());
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex merge;
  std::size_t least = std::numeric_limits<std::size_t>::max(), most = 0;
  const auto& callback = np.callback_value();
  auto run = [&](std::size_t first, std::size_t last, internal::Surface_walk& walk) {
    std::size_t fewest = std::numeric_limits<std::size_t>::max(), largest = 0;
    for (std::size_t k = first; k < last && !cancelled; ++k) {
      const std::size_t s = rows[k];
      Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(f.cols());
      const std::size_t reached = walk.walk(next, std::uint32_t(s), [&](std::uint32_t r) {
        const double d2 = (c.row(Eigen::Index(r)) - c.row(Eigen::Index(s))).squaredNorm();
        if (d2 > reach2) return false;
        if (r != s) sum += (std::exp(-d2 / (4.0 * t)) * mu[r]) * (f.row(Eigen::Index(r)) - f.row(Eigen::Index(s)));
        return true;
      });
      result.row(Eigen::Index(k)) = C * sum;
      fewest = std::min(fewest, reached), largest = std::max(largest, reached);
    }
    {
      const std::lock_guard<std::mutex> lock(merge);
      least = std::min(least, fewest), most = std::max(most, largest);
    }
    const std::size_t total = done += last - first;
    if (callback && *callback && !(*callback)(double(total) / double(std::max<std::size_t>(rows.size(), 1)))) cancelled = true;
  };
  if (np.parallel_or(true)) {
    // One walk (its stamps) per thread; ranges of at least rows / 32 for the progress reports.
    internal::Per_thread<internal::Surface_walk> walks;
    internal::parallel_for_ranges(rows.size(), std::max<std::size_t>(64, rows.size() / 32),
                                  [&](std::size_t a, std::size_t b) { run(a, b, walks.local()); });
  } else {
    internal::Surface_walk walk;
    for (std::size_t i = 0; i < rows.size(); i += 64) run(i, std::min(rows.size(), i + 64), walk);
  }
  if (cancelled) throw Error("L_h on the sheet cancelled");
  if (summary) {
    summary->rows = rows.size();
    summary->least_reached = rows.empty() ? 0 : least;
    summary->most_reached = most;
    summary->reach = reach;
  }
  return result;
}

}  // namespace dlap
