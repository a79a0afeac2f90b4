#include "dlap/operators/sheet_heat_laplacian.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "dlap/support/errors.h"
#include "dlap/support/parallel.h"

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
  const auto centroid_map = surface.centroid_map();
  std::vector<Eigen::Vector3d> c(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point_3& p = centroid_map[Digital_surface::face(i)];
    c[i] = Eigen::Vector3d(p.x(), p.y(), p.z());
  }
  const auto next = edge_neighbours(surface.mesh());
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(Eigen::Index(rows.size()), f.cols());
  std::atomic<std::size_t> least{std::numeric_limits<std::size_t>::max()}, most{0}, done{0};
  std::atomic<bool> cancelled{false};
  const auto& callback = np.callback_value();
  auto run = [&](std::size_t first, std::size_t last) {
    // Per range: a visit stamp per surfel (no clearing between rows) and the search's queue.
    std::vector<std::uint32_t> stamp(n, 0);
    std::vector<std::uint32_t> queue;
    std::uint32_t mark = 0;
    for (std::size_t k = first; k < last && !cancelled; ++k) {
      const std::size_t s = rows[k];
      ++mark;
      queue.assign(1, std::uint32_t(s));
      stamp[s] = mark;
      Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(f.cols());
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const std::uint32_t r = queue[q];
        const double d2 = (c[r] - c[s]).squaredNorm();
        if (r != s) sum += (std::exp(-d2 / (4.0 * t)) * mu[r]) * (f.row(Eigen::Index(r)) - f.row(Eigen::Index(s)));
        for (const std::uint32_t g : next[r])
          if (stamp[g] != mark && (c[g] - c[s]).squaredNorm() <= reach2) stamp[g] = mark, queue.push_back(g);
      }
      result.row(Eigen::Index(k)) = C * sum;
      std::size_t seen = least.load();
      while (queue.size() < seen && !least.compare_exchange_weak(seen, queue.size())) {}
      seen = most.load();
      while (queue.size() > seen && !most.compare_exchange_weak(seen, queue.size())) {}
    }
    const std::size_t total = done += last - first;
    if (callback && *callback && !(*callback)(double(total) / double(std::max<std::size_t>(rows.size(), 1)))) cancelled = true;
  };
  if (np.parallel_or(true))
    internal::parallel_for_ranges(rows.size(), std::max<std::size_t>(64, rows.size() / 32), run);  // few ranges: one stamp array each
  else
    for (std::size_t i = 0; i < rows.size(); i += 64) run(i, std::min(rows.size(), i + 64));
  if (cancelled) throw Error("L_h on the sheet cancelled");
  if (summary) {
    summary->rows = rows.size();
    summary->least_reached = rows.empty() ? 0 : least.load();
    summary->most_reached = most.load();
    summary->reach = reach;
  }
  return result;
}

}  // namespace dlap
