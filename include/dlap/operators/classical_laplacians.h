/// \file
/// Classical discrete Laplacians that L_h is compared with (METHOD §6), as sparse matrices
/// acting on per-vertex (or per-surfel) values. Sign: the analyst's, L u ≈ Δ_S u (L 1 = 0,
/// positive weights off the diagonal).
///  - combinatorial_laplacian: L_COMBI on the surfel graph of a digital surface (two surfels
///    are adjacent when they share a linel): (L u)(w) = Σ_{p ~ w} (u(p) - u(w));
///  - cotangent_laplacian: L_COT = D^-1 Q on a triangle mesh (Γ, Γ^P or any), with CGAL's
///    cotangent weights: Q_ij = (cot α_ij + cot β_ij) / 2, Q_ii = -Σ_j Q_ij, and D_ii one third
///    of the area of the triangles around vertex i;
///  - mesh_heat_laplacian: L_MESH of Belkin, Sun and Wang (2008) on a triangle mesh,
///    (L u)(w) = 1/(4πt^2) Σ_f (A_f/3) Σ_{p in f} exp(-|p - w|^2/4t) (u(p) - u(w)), i.e. the
///    off-lattice heat-kernel operator with the lumped areas D as weights.
#ifndef DLAP_CLASSICAL_LAPLACIANS_H
#define DLAP_CLASSICAL_LAPLACIANS_H

#include <CGAL/Weights/cotangent_weights.h>
#include <CGAL/Weights/utils.h>

#include <Eigen/SparseCore>
#include <cmath>
#include <vector>

#include "dlap/surface/digital_surface.h"
#include "dlap/support/errors.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/support/kernel.h"

namespace dlap {

/// L_COMBI of a digital surface (face i = surfel i): an n x n sparse matrix.
inline Eigen::SparseMatrix<double> combinatorial_laplacian(const Surface_mesh& digital_surface) {
  const Eigen::Index n = Eigen::Index(digital_surface.number_of_faces());
  if (n == 0) throw Input_error("L_COMBI: the surface is empty");
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(std::size_t(5 * n));
  for (Face_index f : digital_surface.faces()) {
    double degree = 0;
    for (auto h : CGAL::halfedges_around_face(digital_surface.halfedge(f), digital_surface)) {
      const Face_index g = digital_surface.face(digital_surface.opposite(h));
      if (g == Surface_mesh::null_face()) continue;
      triplets.emplace_back(int(std::size_t(f)), int(std::size_t(g)), 1.0);
      degree += 1;
    }
    triplets.emplace_back(int(std::size_t(f)), int(std::size_t(f)), -degree);
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

/// The parts of L_COT on a triangle mesh: Q (symmetric, rows summing to 0) and the lumped
/// areas D (D_ii = 1/3 of the area around vertex i). Vertex i is row i. Throws Input_error for
/// a mesh that is not a triangle mesh or has a vertex of zero area.
inline void cotangent_laplacian(const Surface_mesh& triangle_mesh, Eigen::SparseMatrix<double>& Q, Eigen::VectorXd& D) {
  if (!CGAL::is_triangle_mesh(triangle_mesh)) throw Input_error("L_COT: the mesh is not a triangle mesh");
  const Eigen::Index n = Eigen::Index(triangle_mesh.number_of_vertices());
  if (n == 0) throw Input_error("L_COT: the mesh is empty");
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(std::size_t(7 * n));
  D = Eigen::VectorXd::Zero(n);
  for (Face_index f : triangle_mesh.faces()) {
    const auto h = triangle_mesh.halfedge(f);
    const Point_3& a = triangle_mesh.point(triangle_mesh.source(h));
    const Point_3& b = triangle_mesh.point(triangle_mesh.target(h));
    const Point_3& c = triangle_mesh.point(triangle_mesh.target(triangle_mesh.next(h)));
    const double area = std::sqrt(CGAL::squared_area(a, b, c));
    for (auto v : CGAL::vertices_around_face(h, triangle_mesh)) D[Eigen::Index(std::size_t(v))] += area / 3.0;
  }
  for (auto e : triangle_mesh.edges()) {
    const auto h = triangle_mesh.halfedge(e), o = triangle_mesh.opposite(h);
    const Vertex_index i = triangle_mesh.source(h), j = triangle_mesh.target(h);
    const Point_3 &q = triangle_mesh.point(i), &r = triangle_mesh.point(j);
    double w = 0;  // (cot α + cot β) / 2 over the one or two triangles of the edge
    // CGAL::Weights::cotangent_weight(t, r, p, q) = 2 (cot at t + cot at p) for the edge q r.
    if (!triangle_mesh.is_border(h) && !triangle_mesh.is_border(o)) {
      const Point_3& t = triangle_mesh.point(triangle_mesh.target(triangle_mesh.next(o)));
      const Point_3& p = triangle_mesh.point(triangle_mesh.target(triangle_mesh.next(h)));
      w = CGAL::Weights::cotangent_weight(t, r, p, q) / 4.0;
    } else {
      const auto inner = triangle_mesh.is_border(h) ? o : h;
      const Point_3& p = triangle_mesh.point(triangle_mesh.target(triangle_mesh.next(inner)));
      w = CGAL::Weights::half_cotangent_weight(CGAL::Weights::cotangent(q, p, r)) / 4.0;
    }
    const int a = int(std::size_t(i)), b = int(std::size_t(j));
    triplets.emplace_back(a, b, w);
    triplets.emplace_back(b, a, w);
    triplets.emplace_back(a, a, -w);
    triplets.emplace_back(b, b, -w);
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(D[i] > 0)) throw Input_error("L_COT: a vertex has no area around it");
  Q.resize(n, n);
  Q.setFromTriplets(triplets.begin(), triplets.end());
}

/// L_COT = D^-1 Q as one sparse matrix.
inline Eigen::SparseMatrix<double> cotangent_laplacian(const Surface_mesh& triangle_mesh) {
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  cotangent_laplacian(triangle_mesh, Q, D);
  // Rows scaled in place: Eigen's diagonal-times-sparse product with an unevaluated
  // cwiseInverse() is three orders of magnitude slower (16 s at 188k vertices).
  for (Eigen::Index k = 0; k < Q.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Q, k); it; ++it) it.valueRef() /= D[it.row()];
  return Q;
}

/// L_MESH on a triangle mesh (vertex i is row i): Point_heat_laplacian with weights D_ii, the
/// third of the area around vertex i; pairs beyond heat_kernel_cutoff(t, epsilon) are dropped
/// (epsilon = 0: all pairs).
inline Point_heat_laplacian mesh_heat_laplacian(const Surface_mesh& triangle_mesh, double t, double epsilon = 0.0) {
  Eigen::SparseMatrix<double> Q;
  Eigen::VectorXd D;
  cotangent_laplacian(triangle_mesh, Q, D);
  std::vector<Eigen::Vector3d> points(triangle_mesh.number_of_vertices());
  for (Vertex_index v : triangle_mesh.vertices()) {
    const Point_3& p = triangle_mesh.point(v);
    points[std::size_t(v)] = Eigen::Vector3d(p.x(), p.y(), p.z());
  }
  return Point_heat_laplacian(std::move(points), std::vector<double>(D.data(), D.data() + D.size()), t, epsilon);
}

}  // namespace dlap

#endif
