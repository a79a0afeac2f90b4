#include "dlap/operators/sheet_heat_laplacian.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "dlap/support/errors.h"
#include "dlap/support/parallel.h"
#include "dlap/surface/surface_functions.h"

namespace dlap {
namespace {

// The faces across the four edges of every quad (surfel order).
std::vector<std::array<std::uint32_t, 4>> edge_neighbours(const Surface_mesh& mesh) {
  std::vector<std::array<std::uint32_t, 4>> next(mesh.number_of_faces());
  for (Face_index f : mesh.faces()) {
    int k = 0;
    for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const Face_index g = mesh.face(mesh.opposite(h));
      next[std::size_t(f)][std::size_t(k++)] = g == Surface_mesh::null_face() ? std::uint32_t(f) : std::uint32_t(g);
      if (k == 4) break;
    }
    for (; k < 4; ++k) next[std::size_t(f)][std::size_t(k)] = std::uint32_t(f);
  }
  return next;
}

}  // namespace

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
  const auto next = edge_neighbours(surface.mesh());
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(Eigen::Index(rows.size()), f.cols());
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex merge;
  std::size_t least = std::numeric_limits<std::size_t>::max(), most = 0;
  const auto& callback = np.callback_value();
  // A visit stamp per surfel (no clearing between rows) and the search's queue: one per range.
  struct Scratch {
    std::vector<std::uint32_t> stamp, queue;
    std::uint32_t mark = 0;
  };
  auto run = [&](std::size_t first, std::size_t last, Scratch& scratch) {
    if (scratch.stamp.empty()) scratch.stamp.assign(n, 0);
    std::vector<std::uint32_t>& queue = scratch.queue;
    std::size_t fewest = std::numeric_limits<std::size_t>::max(), largest = 0;
    for (std::size_t k = first; k < last && !cancelled; ++k) {
      const std::size_t s = rows[k];
      const std::uint32_t mark = ++scratch.mark;
      queue.assign(1, std::uint32_t(s));
      scratch.stamp[s] = mark;
      Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(f.cols());
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const std::uint32_t r = queue[q];
        const double d2 = (c.row(Eigen::Index(r)) - c.row(Eigen::Index(s))).squaredNorm();
        if (r != s) sum += (std::exp(-d2 / (4.0 * t)) * mu[r]) * (f.row(Eigen::Index(r)) - f.row(Eigen::Index(s)));
        for (const std::uint32_t g : next[r])
          if (scratch.stamp[g] != mark && (c.row(Eigen::Index(g)) - c.row(Eigen::Index(s))).squaredNorm() <= reach2)
            scratch.stamp[g] = mark, queue.push_back(g);
      }
      result.row(Eigen::Index(k)) = C * sum;
      fewest = std::min(fewest, queue.size()), largest = std::max(largest, queue.size());
    }
    {
      const std::lock_guard<std::mutex> lock(merge);
      least = std::min(least, fewest), most = std::max(most, largest);
    }
    const std::size_t total = done += last - first;
    if (callback && *callback && !(*callback)(double(total) / double(std::max<std::size_t>(rows.size(), 1)))) cancelled = true;
  };
  if (np.parallel_or(true)) {
    // Few ranges (at least rows / 32 each): each allocates its stamps.
    internal::parallel_for_ranges(rows.size(), std::max<std::size_t>(64, rows.size() / 32), [&](std::size_t a, std::size_t b) {
      Scratch scratch;
      run(a, b, scratch);
    });
  } else {
    Scratch scratch;
    for (std::size_t i = 0; i < rows.size(); i += 64) run(i, std::min(rows.size(), i + 64), scratch);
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
