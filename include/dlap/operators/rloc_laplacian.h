/// \file
/// L_R-LOC of Hildebrandt and Polthier (2011), METHOD §6: the cotangent Laplacian averaged
/// locally, L = Φ L_COT, on a triangle mesh (Γ, Γ^P or any other; vertex i is row i):
///
///     (L u)_i = Σ_j Φ_ij (L_COT u)_j,   Φ_ij = φ_i(v_j) w_j / Σ_k φ_i(v_k) w_k,
///     φ_i(v)  = max(1 - |v - v_i| / r, 0),
///
/// with w_j = 1 (Rloc_weights::uniform, the article's choice) or w_j = D_jj, the lumped area of
/// L_COT (Rloc_weights::area, the documented option). r = h^(1/3) in the comparisons of §6
/// (rloc_radius, support/scale_rules.h). Sign: the analyst's, L u ≈ Δ_S u; the rows of Φ sum to 1, so L 1 = 0.
///
/// Φ is never stored: with r = h^(1/3) a row has Θ(h^(-4/3)) entries (about 2000 on the unit
/// sphere at h = 0.01, 4e8 in all, 5 GB as a sparse matrix). apply() evaluates φ on the fly,
/// finding the v_j within r of v_i in a grid of cells of side r. Rows are computed in parallel
/// (TBB), each by one task and summed in a fixed order, so the result does not depend on the
/// number of threads.
///
/// The mesh is any CGAL FaceGraph that is a triangle mesh (CGAL::Surface_mesh, with or without
/// removed elements, CGAL::Polyhedron_3, ...). Named parameters (named_parameters.h): `radius`
/// r (required), `rloc_weights` (Rloc_weights, declared in named_parameters.h; default
/// uniform), and as for L_COT, `vertex_point_map` and `vertex_index_map` (row of each vertex,
/// default: its position in vertices(mesh)).
#ifndef DLAP_RLOC_LAPLACIAN_H
#define DLAP_RLOC_LAPLACIAN_H

#include "dlap/support/parallel.h"
#include "dlap/support/scale_rules.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "dlap/internal/cell_grid.h"
#include "dlap/internal/mesh_indices.h"
#include "dlap/operators/classical_laplacians.h"
#include "dlap/support/errors.h"
#include "dlap/support/named_parameters.h"
#include "dlap/support/resources.h"

namespace dlap {

/// L_R-LOC = Φ L_COT on a triangle mesh, applied without storing Φ (see the top of the file).
class Rloc_laplacian {
 public:
  /// L_R-LOC of `mesh` with the radius r = `radius` of `np` (required) and the weights
  /// `rloc_weights`. Throws Input_error for an empty mesh, a mesh that is not a triangle mesh,
  /// non-finite points, a vertex with no area around it, or a radius that is missing, not
  /// positive or not finite; Resource_error when the operator would not fit in memory.
  template <class TriangleMesh, class NamedParameters>
  Rloc_laplacian(const TriangleMesh& mesh, const NamedParameters& np)
      : r_(internal::dlap_options(np).radius_or(0.0)),
        weights_(internal::dlap_options(np).rloc_weights_or(Rloc_weights::uniform)) {
    const double r = r_;
    if (!(r > 0) || !std::isfinite(r))
      throw Input_error("L_R-LOC: the radius r must be a positive finite number (parameters::radius)");
    const std::size_t n = internal::vertex_count(mesh);
    if (n == 0 || internal::face_count(mesh) == 0) throw Input_error("L_R-LOC: the mesh is empty");
    if (!CGAL::is_triangle_mesh(mesh)) throw Input_error("L_R-LOC: the mesh is not a triangle mesh");
    // Q and D (about 7 entries a row), points, order, weights and the grid's buckets.
    check_memory(double(n) * (7.0 * 16.0 + 24.0 + 8.0 + 8.0 + 8.0 + 64.0),
                 "L_R-LOC on " + std::to_string(n) + " vertices");
    cotangent_laplacian(mesh, Q_, D_, np);

    // Vertices sorted by grid cell, so that the neighbours of a vertex are a few contiguous runs.
    std::vector<Eigen::Vector3d> p(n);
    double extent = 0;
    const auto vpm = internal::vertex_point_map(mesh, np);
    const auto row = internal::vertex_rows(mesh, np, "L_R-LOC");
    for (auto v : vertices(mesh)) {
      Eigen::Vector3d& q = p[get(row, v)];
      q = internal::to_vector3d(get(vpm, v));
      if (!q.allFinite()) throw Input_error("L_R-LOC: the mesh has a non-finite point");
      extent = std::max(extent, q.cwiseAbs().maxCoeff());
    }
    if (!(extent / r < 1e15)) throw Input_error("L_R-LOC: the radius r is too small for the size of the mesh");
    std::vector<internal::Cell_grid::Cell> cells(n);
    for (std::size_t i = 0; i < n; ++i) cells[i] = cell_of(p[i]);
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), std::size_t(0));
    std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
      const auto &ca = cells[a], &cb = cells[b];
      if (ca[2] != cb[2]) return ca[2] < cb[2];
      if (ca[1] != cb[1]) return ca[1] < cb[1];
      if (ca[0] != cb[0]) return ca[0] < cb[0];
      return a < b;
    });
    points_.resize(n);
    w_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      points_[s] = p[order_[s]];
      w_[s] = weights_ == Rloc_weights::area ? D_[Eigen::Index(order_[s])] : 1.0;
    }
    grid_.emplace(n, [&](std::size_t s) { return cells[order_[s]]; });
  }

  /// Number of vertices n.
  std::size_t size() const { return order_.size(); }
  /// Radius r.
  double radius() const { return r_; }
  /// The weights of Φ.
  Rloc_weights weights() const { return weights_; }
  /// Q of L_COT = D^-1 Q (symmetric, rows summing to 0).
  const Eigen::SparseMatrix<double>& cotangent_stiffness() const { return Q_; }
  /// D of L_COT: one third of the area of the triangles around each vertex.
  const Eigen::VectorXd& lumped_areas() const { return D_; }

  /// L_R-LOC applied to each column of `u` (n x m).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& u) const {
    check_values(u);
    const Eigen::MatrixXd Qu = Q_ * u;
    return average(D_.cwiseInverse().asDiagonal() * Qu);
  }

  /// Φ g for each column of `g` (n x m): the local average alone.
  Eigen::MatrixXd average(const Eigen::MatrixXd& g) const {
    check_values(g);
    const std::size_t n = size();
    const Eigen::Index m = g.cols(), signals = m + 1;  // w g_0, ..., w g_{m-1}, w
    check_memory(double(n) * double(signals + m) * 8.0 * 2.0,
                 "applying L_R-LOC to " + std::to_string(m) + " functions on " + std::to_string(n) + " vertices");
    // Row-major, in grid order: a neighbour's signals are contiguous, and so are the runs of neighbours.
    using Row_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Row_matrix S(Eigen::Index(n), signals);
    for (std::size_t s = 0; s < n; ++s) {
      for (Eigen::Index c = 0; c < m; ++c) S(Eigen::Index(s), c) = w_[s] * g(Eigen::Index(order_[s]), c);
      S(Eigen::Index(s), m) = w_[s];
    }
    Eigen::MatrixXd result(Eigen::Index(n), m);
    const double inv_r = 1.0 / r_, r2 = r_ * r_;
    internal::parallel_for_ranges(n, 32, [&](std::size_t range_begin, std::size_t range_end) {
      std::vector<double> sum(static_cast<std::size_t>(signals));
      for (std::size_t s = range_begin; s != range_end; ++s) {
        std::fill(sum.begin(), sum.end(), 0.0);
        const Eigen::Vector3d& ps = points_[s];
        grid_->for_each_around(cell_of(ps), [&](std::size_t j) {
          const double d2 = (points_[j] - ps).squaredNorm();
          if (!(d2 < r2)) return;
          const double phi = 1.0 - std::sqrt(d2) * inv_r;
          const double* in = S.data() + Eigen::Index(j) * signals;
          for (Eigen::Index c = 0; c < signals; ++c) sum[std::size_t(c)] += phi * in[c];
        });
        // The vertex itself has φ = 1 and w > 0, so the normalisation is positive.
        const double inv_norm = 1.0 / sum[std::size_t(m)];
        for (Eigen::Index c = 0; c < m; ++c) result(Eigen::Index(order_[s]), c) = sum[std::size_t(c)] * inv_norm;
      }
    });
    return result;
  }

  /// L_R-LOC of a vertex property map `u` of the mesh (vertex -> double) into `result`; `np`
  /// must give the rows (vertex_index_map) the operator was built with.
  template <class TriangleMesh, class InputMap, class OutputMap, class NamedParameters = Named_parameters>
  void apply(const TriangleMesh& mesh, const InputMap& u, OutputMap result,
             const NamedParameters& np = NamedParameters()) const {
    if (internal::vertex_count(mesh) != size()) throw Input_error("L_R-LOC: the mesh does not match the operator");
    const auto row = internal::vertex_rows(mesh, np, "L_R-LOC");
    Eigen::MatrixXd values(Eigen::Index(size()), 1);
    for (auto v : vertices(mesh)) values(Eigen::Index(get(row, v)), 0) = get(u, v);
    const Eigen::MatrixXd out = apply(values);
    for (auto v : vertices(mesh)) put(result, v, out(Eigen::Index(get(row, v)), 0));
  }

 private:
  internal::Cell_grid::Cell cell_of(const Eigen::Vector3d& p) const {
    return {long(std::floor(p[0] / r_)), long(std::floor(p[1] / r_)), long(std::floor(p[2] / r_))};
  }
  void check_values(const Eigen::MatrixXd& u) const {
    if (std::size_t(u.rows()) != size())
      throw Input_error("L_R-LOC: the function has " + std::to_string(u.rows()) + " values for " +
                        std::to_string(size()) + " vertices");
    if (!u.allFinite()) throw Input_error("L_R-LOC: the function has non-finite values");
  }

  double r_;
  Rloc_weights weights_;
  Eigen::SparseMatrix<double> Q_;
  Eigen::VectorXd D_;
  std::vector<std::size_t> order_;         // grid position -> vertex
  std::vector<Eigen::Vector3d> points_;    // by grid position
  std::vector<double> w_;                  // by grid position
  std::optional<internal::Cell_grid> grid_;  // over grid positions
};

}  // namespace dlap

#endif
