/// \file
/// Polygonal Laplacians on general polygon meshes (METHOD §6), acting on per-vertex values
/// (on a digital surface: pointels). Sign: the analyst's, L u ≈ Δ_S u.
///  - alexa_wardetzky_laplacian: L_QUAD, Alexa and Wardetzky, "Discrete Laplacians on general
///    polygonal meshes" (SIGGRAPH 2011), for ∂_h M and for ∂_h M with pointels moved by ξ;
///  - de_goes_laplacian: de Goes, Butts and Desbrun, "Discrete differential operators on
///    polygonal meshes" (SIGGRAPH 2020), optionally with a corrected normal per face as in
///    Coeurjolly and Lachaud, "A simple discrete calculus for digital surfaces" (DGMM 2022),
///    e.g. the II normals of ∂_h M (METHOD §3).
///
/// Both give L = D^-1 Q with
///  - Q the stiffness: symmetric, negative semi-definite, Q 1 = 0 (row i = vertex i of the
///    vertex_index_map, by default the position in vertices(mesh): std::size_t(v) for a
///    Surface_mesh without removed elements);
///  - D the lumped mass ("vertex area"): D_ii = Σ_{faces f ∋ i} A_f / n_f, the area A_f of
///    each face shared equally by its n_f vertices (A_f the corrected area for corrected normals).
///
/// Both reduce to the cotan Laplacian L_COT (Q and D) on triangle meshes, whatever λ, and
/// are exact for linear functions on planar regions. Meshes with borders are accepted (the
/// border rows are then the natural, Neumann, discretisation); no face may be degenerate.
///
/// Per face f with vertices x_0..x_{n-1} (counter-clockwise, indices mod n), values u_i:
///
///     d u:  (d u)_i = u_{i+1} - u_i (the edge differences, d the n x n coboundary);
///     e_i = x_{i+1} - x_i,  m_i = (x_i + x_{i+1}) / 2,  c = Σ x_i / n;
///     vector area a_f = 1/2 Σ x_i × x_{i+1},  A_f = |a_f|,  n_f = a_f / A_f.
///
/// Each face adds K_f = d^T M_f d, M_f an inner product on the face's edge 1-forms, to -Q.
///
/// Both are templates on the mesh, any CGAL FaceListGraph (CGAL::Surface_mesh, with or without
/// removed elements, CGAL::Polyhedron_3, ...), with CGAL-style named parameters
/// (named_parameters.h): `vertex_point_map` (default get(CGAL::vertex_point, mesh)),
/// `vertex_index_map` (row of each vertex, a bijection onto 0..n-1; default: its position in
/// vertices(mesh)), `lambda` (λ), and for de Goes `face_normal_map` (corrected normals).
#ifndef DLAP_POLYGONAL_LAPLACIANS_H
#define DLAP_POLYGONAL_LAPLACIANS_H

#include "dlap/support/parallel.h"

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "dlap/internal/mesh_indices.h"
#include "dlap/support/errors.h"
#include "dlap/support/kernel.h"
#include "dlap/support/named_parameters.h"

namespace dlap {

/// Default λ of alexa_wardetzky_laplacian: the weight of the term that makes M_f definite
/// (U_f = λ I). The article leaves λ > 0 free; 1 is the value we use (see the doc of
/// alexa_wardetzky_laplacian).
inline constexpr double alexa_wardetzky_default_lambda = 1.0;
/// Default λ of de_goes_laplacian: 1, the value of de Goes et al. (and of DGtal's
/// PolygonalCalculus, Coeurjolly and Lachaud's implementation).
inline constexpr double de_goes_default_lambda = 1.0;

/// A polygonal Laplacian L = D^-1 Q (see the file comment).
struct Polygonal_laplacian {
  Eigen::SparseMatrix<double> Q;  ///< stiffness: symmetric, negative semi-definite, Q 1 = 0
  Eigen::VectorXd D;              ///< lumped mass: D_ii = Σ_{f ∋ i} A_f / n_f > 0

  /// L = D^-1 Q (not symmetric; use Q and D for eigenproblems Q φ = λ D φ and implicit steps).
  /// Scales the rows of a copy of Q in place: O(nnz), where Eigen's diagonal-times-sparse
  /// product assigned to a sparse matrix took 34 s for the unit sphere at h = 0.01.
  Eigen::SparseMatrix<double> laplacian() const {
    Eigen::SparseMatrix<double> L = Q;
    for (Eigen::Index k = 0; k < L.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it) it.valueRef() /= D[it.row()];
    return L;
  }
};

namespace internal {

// Per-face dense matrices, with fixed maximum size MaxN (no heap allocation) for the common
// small polygons, or unbounded when MaxN = Eigen::Dynamic.
template <int MaxN>
struct Face_types {
  using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::ColMajor, MaxN, 3>;  // n x 3
  using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxN, MaxN>;
  using Tangent = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, MaxN>;  // 3 x n
};

// Why a face was rejected (the first rejected face, in faces(mesh) order, is reported).
enum class Face_status : std::uint8_t { ok, non_finite, degenerate, bad_normal, normal_in_plane };

inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& n) {
  Eigen::Matrix3d m;
  m << 0.0, -n.z(), n.y(), n.z(), 0.0, -n.x(), -n.y(), n.x(), 0.0;
  return m;
}

// Vector area a = 1/2 Σ x_i × x_{i+1}, about the centroid to limit cancellation.
template <class Points>
Eigen::Vector3d vector_area(const Points& X, const Eigen::Vector3d& c) {
  const Eigen::Index n = X.rows();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = X.row(i).transpose() - c, q = X.row((i + 1) % n).transpose() - c;
    a += p.cross(q);
  }
  return 0.5 * a;
}

// A face is degenerate when its area is negligible against its squared edge lengths.
template <class Points>
double degeneracy_scale(const Points& X) {
  const Eigen::Index n = X.rows();
  double s = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) s += (X.row((i + 1) % n) - X.row(i)).squaredNorm();
  return 1e-13 * s;
}

// Makes K_f exactly symmetric with rows summing to zero (true in exact arithmetic since
// d 1 = 0), so that Q inherits both properties to rounding of the assembly sums only.
template <class Square>
void symmetrize_with_zero_row_sums(Square& K) {
  const Eigen::Index n = K.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) K(i, j) = K(j, i) = 0.5 * (K(i, j) + K(j, i));
  for (Eigen::Index i = 0; i < n; ++i) {
    double off = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) off += K(i, j);
    K(i, i) = -off;
  }
}

// Alexa–Wardetzky (2011, §3): M_f = (1/A_f) B_f B_f^T + λ C_f C_f^T, with B_f the rows m_i
// (edge midpoints) and C_f an orthonormal basis of ker(Ê_f^T), Ê_f the edges of the polygon
// flattened along n_f (projected on the plane orthogonal to n_f); U_f = I.
//  - consistency: for u = g·x, d u = E_f g and B_f^T E_f g = g × a_f, so
//    u^T K_f u = |g × a_f|^2 / A_f = A_f |g_tangent|^2, the exact Dirichlet energy;
//  - d^T B_f has rows m_{i-1} - m_i = (x_{i-1} - x_{i+1}) / 2, so the first term is W W^T / A_f;
//  - C_f C_f^T = I - Π_f, Π_f the orthogonal projector onto im(Ê_f) = im(E_f T), T a basis of
//    the plane orthogonal to n_f: no SVD, and independent of the choice of C_f.
// On a triangle im(d) = im(Ê_f), so the λ term vanishes and K_f is the cotan stiffness.
// Returns A_f (the mass share is A_f / n_f).
template <int MaxN>
double alexa_wardetzky_face(const typename Face_types<MaxN>::Points& X, double lambda,
                            typename Face_types<MaxN>::Square& K, Face_status& status) {
  using Points = typename Face_types<MaxN>::Points;
  const Eigen::Index n = X.rows();
  const Eigen::Vector3d c = X.colwise().mean().transpose();
  const Eigen::Vector3d a = vector_area(X, c);
  const double A = a.norm();
  if (!(A > degeneracy_scale(X))) {
    status = Face_status::degenerate;
    return 0.0;
  }
  const Eigen::Vector3d nf = a / A;
  Points W(n, 3);  // d^T B_f
  for (Eigen::Index i = 0; i < n; ++i) W.row(i) = 0.5 * (X.row((i + n - 1) % n) - X.row((i + 1) % n));
  K = (W * W.transpose()) / A;
  if (lambda != 0.0) {
    // Orthonormal basis (t1, t2) of the plane orthogonal to n_f.
    Eigen::Index k = 0;
    nf.cwiseAbs().minCoeff(&k);
    const Eigen::Vector3d t1 = nf.cross(Eigen::Vector3d::Unit(k)).normalized(), t2 = nf.cross(t1);
    Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::ColMajor, MaxN, 2> Y(n, 2), dY(n, 2);  // Ê_f T, d^T Ê_f T
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d e = (X.row((i + 1) % n) - X.row(i)).transpose();
      Y(i, 0) = e.dot(t1), Y(i, 1) = e.dot(t2);
    }
    for (Eigen::Index i = 0; i < n; ++i) dY.row(i) = Y.row((i + n - 1) % n) - Y.row(i);
    // d^T (I - Π) d = d^T d - (d^T Y) (Y^T Y)^-1 (d^T Y)^T; d^T d is the cycle Laplacian.
    const Eigen::Matrix2d gram = Y.transpose() * Y;
    typename Face_types<MaxN>::Square S = -(dY * gram.inverse() * dY.transpose());
    for (Eigen::Index i = 0; i < n; ++i) {
      S(i, i) += 2.0;
      S(i, (i + 1) % n) -= 1.0;
      S((i + 1) % n, i) -= 1.0;
    }
    K += lambda * S;
  }
  symmetrize_with_zero_row_sums(K);
  return A;
}

// de Goes, Butts and Desbrun (2020, §4): gradient G_f = U_f d, sharp
// U_f = (1/A_f) [n_f]_× (B_f - 1 c^T)^T, flat V_f = E_f (I - n_f n_f^T), projection
// P_f = I - V_f U_f, inner product on 1-forms (§4.4) M_f = A_f U_f^T U_f + λ P_f^T P_f,
// so K_f = A_f G_f^T G_f + λ (P_f d)^T (P_f d). Column j of G_f is
// (1/A_f) n_f × (x_{j-1} - x_{j+1}) / 2, the gradient of the discrete Stokes formula.
// Corrected normal (Coeurjolly and Lachaud 2022): with a unit u_f given, the face's vertices are
// first projected on the plane orthogonal to u_f, x_i ← x_i - ((x_i - c)·u_f) u_f, and the
// operators are those of the projected, planar polygon: its vector area is (a_f·u_f) u_f, so
// n_f = ±u_f and A_f = |a_f·u_f| (the corrected area; for a surfel, μ(s) = h^2 |n̂·n_s| of
// METHOD §3). A u_f with a_f·u_f < 0 flips the projected polygon, which changes nothing but
// the sign of n_f (as in DGtal's PolygonalCalculus). Without u_f this is plain de Goes et al.;
// with u_f = n_f it is the same operator, since K_f is unchanged by flattening along n_f.
// Returns A_f.
template <int MaxN>
double de_goes_face(typename Face_types<MaxN>::Points X, const Eigen::Vector3d* corrected_normal, double lambda,
                    typename Face_types<MaxN>::Square& K, Face_status& status) {
  using Points = typename Face_types<MaxN>::Points;
  using Square = typename Face_types<MaxN>::Square;
  using Tangent = typename Face_types<MaxN>::Tangent;
  const Eigen::Index n = X.rows();
  const double scale = degeneracy_scale(X);
  Eigen::Vector3d c = X.colwise().mean().transpose();
  if (corrected_normal) {
    const Eigen::Vector3d& u = *corrected_normal;
    if (!(vector_area(X, c).norm() > scale)) {
      status = Face_status::degenerate;
      return 0.0;
    }
    for (Eigen::Index i = 0; i < n; ++i) X.row(i) -= ((X.row(i).transpose() - c).dot(u)) * u.transpose();
    c = X.colwise().mean().transpose();
  }
  const Eigen::Vector3d a = vector_area(X, c);
  const double A = a.norm();
  if (!(A > scale)) {
    status = corrected_normal ? Face_status::normal_in_plane : Face_status::degenerate;
    return 0.0;
  }
  const Eigen::Vector3d nf = a / A;
  const Eigen::Matrix3d N = cross_matrix(nf);
  Tangent Bc(3, n);  // (B_f - 1 c^T)^T: midpoints about the centroid
  Points E(n, 3);    // edges
  for (Eigen::Index i = 0; i < n; ++i) {
    Bc.col(i) = 0.5 * (X.row(i) + X.row((i + 1) % n)).transpose() - c;
    E.row(i) = X.row((i + 1) % n) - X.row(i);
  }
  const Tangent U = (N * Bc) / A;                                            // sharp, 3 x n
  const Points V = E * (Eigen::Matrix3d::Identity() - nf * nf.transpose());  // flat, n x 3
  Square P = -(V * U);                                                       // projection
  P.diagonal().array() += 1.0;
  Tangent G(3, n);  // U_f d
  Square Pd(n, n);  // P_f d
  for (Eigen::Index j = 0; j < n; ++j) {
    G.col(j) = U.col((j + n - 1) % n) - U.col(j);
    Pd.col(j) = P.col((j + n - 1) % n) - P.col(j);
  }
  K = A * (G.transpose() * G);
  if (lambda != 0.0) K += lambda * (Pd.transpose() * Pd);
  symmetrize_with_zero_row_sums(K);
  return A;
}

// Shared driver: gathers each face's vertices, computes K_f (in parallel, on all cores) with
// `face_kernel.operator()<MaxN>(face, X, K, status)` (returns A_f), and assembles Q = -Σ K_f and D.
template <class PolygonMesh, class NamedParameters, class FaceKernel>
Polygonal_laplacian assemble_polygonal_laplacian(const PolygonMesh& mesh, const NamedParameters& np,
                                                 const std::string& name, double lambda, FaceKernel face_kernel) {
  using face_descriptor = typename boost::graph_traits<PolygonMesh>::face_descriptor;
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    throw Input_error(name + ": lambda must be a finite number >= 0 (got " + std::to_string(lambda) + ")");
  const std::size_t nv = vertex_count(mesh);
  std::vector<face_descriptor> faces_list;
  for (face_descriptor f : faces(mesh)) faces_list.push_back(f);
  const std::size_t nf = faces_list.size();
  if (nv == 0 || nf == 0) throw Input_error(name + ": the mesh is empty (no vertex or no face)");
  const auto vpm = vertex_point_map(mesh, np);
  const auto vertex_index = vertex_rows(mesh, np, name);

  // Vertex rows per face, and offsets of each face's vertices and K_f entries.
  std::vector<std::size_t> vertex_offset(nf + 1, 0), entry_offset(nf + 1, 0);
  std::vector<std::size_t> rows;
  rows.reserve(4 * nf);
  for (std::size_t k = 0; k < nf; ++k) {
    std::size_t degree = 0;
    for (auto v : CGAL::vertices_around_face(halfedge(faces_list[k], mesh), mesh)) {
      rows.push_back(get(vertex_index, v));
      ++degree;
    }
    vertex_offset[k + 1] = vertex_offset[k] + degree;
    entry_offset[k + 1] = entry_offset[k] + degree * degree;
  }
  std::vector<double> entries(entry_offset[nf]), areas(nf, 0.0);
  std::vector<Face_status> status(nf, Face_status::ok);
  auto compute = [&](auto max_size_tag, std::size_t k) {
    constexpr int MaxN = decltype(max_size_tag)::value;
    using Types = Face_types<MaxN>;
    const Eigen::Index n = Eigen::Index(vertex_offset[k + 1] - vertex_offset[k]);
    typename Types::Points X(n, 3);
    Eigen::Index i = 0;
    for (auto v : CGAL::vertices_around_face(halfedge(faces_list[k], mesh), mesh))
      X.row(i++) = to_vector3d(get(vpm, v)).transpose();
    if (!X.allFinite()) {
      status[k] = Face_status::non_finite;
      return;
    }
    typename Types::Square K(n, n);
    areas[k] = face_kernel.template operator()<MaxN>(faces_list[k], X, K, status[k]);
    if (status[k] != Face_status::ok) return;
    double* out = entries.data() + entry_offset[k];
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index s = 0; s < n; ++s) *out++ = K(r, s);
  };
  internal::parallel_for_ranges(nf, 512, [&](std::size_t range_begin, std::size_t range_end) {
    for (std::size_t k = range_begin; k != range_end; ++k) {
      if (vertex_offset[k + 1] - vertex_offset[k] <= 8)
        compute(std::integral_constant<int, 8>(), k);
      else
        compute(std::integral_constant<int, Eigen::Dynamic>(), k);
    }
  });
  for (std::size_t k = 0; k < nf; ++k) {
    const std::string face = "face " + std::to_string(k) + " (in faces(mesh) order)";
    switch (status[k]) {
      case Face_status::ok: break;
      case Face_status::non_finite: throw Input_error(name + ": " + face + " has a vertex with a non-finite coordinate");
      case Face_status::degenerate: throw Input_error(name + ": " + face + " is degenerate (its vector area is zero)");
      case Face_status::bad_normal: throw Input_error(name + ": the corrected normal of " + face + " is zero or not finite");
      case Face_status::normal_in_plane:
        throw Input_error(name + ": the corrected normal of " + face +
                          " lies in the face's plane (the face projects to zero area along it)");
    }
  }

  // Assembly straight into the compressed matrix, row by row in parallel (no triplet list:
  // on this machine its page faults cost more than the face matrices). Q is symmetric, so
  // column i (column-major storage) is row i. Each entry sums its faces in increasing order,
  // so Q is bitwise symmetric and the result does not depend on the number of threads.
  std::vector<std::size_t> corner_offset(nv + 1, 0), corner_face(rows.size()), corners(rows.size());
  for (std::size_t k = 0; k < nf; ++k)
    for (std::size_t t = vertex_offset[k]; t < vertex_offset[k + 1]; ++t) {
      corner_face[t] = k;
      ++corner_offset[rows[t] + 1];
    }
  for (std::size_t i = 0; i < nv; ++i) corner_offset[i + 1] += corner_offset[i];
  {
    std::vector<std::size_t> cursor(corner_offset.begin(), corner_offset.end() - 1);
    for (std::size_t t = 0; t < rows.size(); ++t) corners[cursor[rows[t]]++] = t;  // increasing faces
  }
  for (std::size_t i = 0; i < nv; ++i)
    if (corner_offset[i + 1] == corner_offset[i])
      throw Input_error(name + ": vertex " + std::to_string(i) + " belongs to no face (isolated vertex)");
  // The sorted distinct columns of row i, in `columns`.
  auto row_pattern = [&](std::size_t i, std::vector<std::size_t>& columns) {
    columns.clear();
    for (std::size_t c = corner_offset[i]; c < corner_offset[i + 1]; ++c) {
      const std::size_t k = corner_face[corners[c]];
      columns.insert(columns.end(), rows.begin() + std::ptrdiff_t(vertex_offset[k]),
                     rows.begin() + std::ptrdiff_t(vertex_offset[k + 1]));
    }
    std::sort(columns.begin(), columns.end());
    columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
  };
  std::vector<std::size_t> row_size(nv);
  internal::parallel_for_ranges(nv, 1024, [&](std::size_t range_begin, std::size_t range_end) {
    std::vector<std::size_t> columns;
    for (std::size_t i = range_begin; i != range_end; ++i) {
      row_pattern(i, columns);
      row_size[i] = columns.size();
    }
  });
  std::size_t nonzeros = 0;
  for (std::size_t i = 0; i < nv; ++i) nonzeros += row_size[i];
  if (nonzeros > std::size_t(std::numeric_limits<int>::max()))
    throw Resource_error(name + ": " + std::to_string(nonzeros) + " non-zeros exceed the sparse matrix's index type");
  Polygonal_laplacian result;
  result.D.resize(Eigen::Index(nv));
  result.Q.resize(Eigen::Index(nv), Eigen::Index(nv));
  result.Q.resizeNonZeros(Eigen::Index(nonzeros));
  int* outer = result.Q.outerIndexPtr();
  int* inner = result.Q.innerIndexPtr();
  double* value = result.Q.valuePtr();
  outer[0] = 0;
  for (std::size_t i = 0; i < nv; ++i) outer[i + 1] = outer[i] + int(row_size[i]);
  internal::parallel_for_ranges(nv, 1024, [&](std::size_t range_begin, std::size_t range_end) {
    std::vector<std::size_t> columns;
    for (std::size_t i = range_begin; i != range_end; ++i) {
      row_pattern(i, columns);
      int* row_inner = inner + outer[i];
      double* row_value = value + outer[i];
      for (std::size_t c = 0; c < columns.size(); ++c) row_inner[c] = int(columns[c]), row_value[c] = 0.0;
      double mass = 0.0;
      for (std::size_t c = corner_offset[i]; c < corner_offset[i + 1]; ++c) {
        const std::size_t t = corners[c], k = corner_face[t];
        const std::size_t n = vertex_offset[k + 1] - vertex_offset[k], r = t - vertex_offset[k];
        const double* K = entries.data() + entry_offset[k] + r * n;
        for (std::size_t s = 0; s < n; ++s) {
          const std::size_t j = rows[vertex_offset[k] + s];
          const std::size_t at = std::size_t(std::lower_bound(columns.begin(), columns.end(), j) - columns.begin());
          row_value[at] -= K[s];
        }
        mass += areas[k] / double(n);
      }
      result.D[Eigen::Index(i)] = mass;
    }
  });
  return result;
}

// The per-face kernels of the drivers below (local classes cannot have member templates).
struct Alexa_wardetzky_kernel {
  double lambda;
  template <int MaxN, class Face>
  double operator()(Face, const typename Face_types<MaxN>::Points& X, typename Face_types<MaxN>::Square& K,
                    Face_status& status) const {
    return alexa_wardetzky_face<MaxN>(X, lambda, K, status);
  }
};

struct De_goes_kernel {
  double lambda;
  template <int MaxN, class Face>
  double operator()(Face, const typename Face_types<MaxN>::Points& X, typename Face_types<MaxN>::Square& K,
                    Face_status& status) const {
    return de_goes_face<MaxN>(X, nullptr, lambda, K, status);
  }
};

template <class FaceNormalMap>
struct Corrected_de_goes_kernel {
  FaceNormalMap normals;
  double lambda;
  template <int MaxN, class Face>
  double operator()(Face f, const typename Face_types<MaxN>::Points& X, typename Face_types<MaxN>::Square& K,
                    Face_status& status) const {
    const Eigen::Vector3d u = to_vector3d(get(normals, f));
    const double length = u.norm();
    if (!(length > 0.0) || !std::isfinite(length)) {
      status = Face_status::bad_normal;
      return 0.0;
    }
    const Eigen::Vector3d unit = u / length;
    return de_goes_face<MaxN>(X, &unit, lambda, K, status);
  }
};

}  // namespace internal

/// L_QUAD: the polygonal Laplacian of Alexa and Wardetzky (2011) on a polygon mesh (a model
/// of FaceListGraph, e.g. Surface_mesh: ∂_h M, or ∂_h M with pointels moved by ξ, given as a
/// vertex_point_map). Per face: M_f = (1/A_f) B_f B_f^T + λ C_f C_f^T (see
/// internal::alexa_wardetzky_face); Q = -Σ_f d_f^T M_f d_f, D_ii = Σ_{f ∋ i} A_f / n_f (A_f =
/// |vector area|; a surfel: h^2/4 per corner). λ >= 0 (named parameter `lambda`) weighs the
/// part of the 1-forms that no constant gradient explains; the article requires only λ > 0
/// (λ = 0 leaves e.g. the checkerboard mode of a quad without energy). Default
/// alexa_wardetzky_default_lambda = 1; it matters only on non-triangular faces. Named
/// parameters: vertex_point_map, vertex_index_map, lambda (see the file comment).
/// Throws Input_error for an empty mesh, a degenerate face, a non-finite position, an isolated
/// vertex, a vertex_index_map that is not a bijection, or λ < 0.
template <class PolygonMesh, class NamedParameters = Named_parameters>
Polygonal_laplacian alexa_wardetzky_laplacian(const PolygonMesh& mesh, const NamedParameters& np = NamedParameters()) {
  const double lambda = internal::dlap_options(np).lambda_or(alexa_wardetzky_default_lambda);
  return internal::assemble_polygonal_laplacian(mesh, np, "L_QUAD (Alexa-Wardetzky)", lambda,
                                                internal::Alexa_wardetzky_kernel{lambda});
}

/// The polygonal Laplacian of de Goes, Butts and Desbrun (2020). Without a face_normal_map,
/// each face's normal is its own vector-area normal n_f = a_f / |a_f|. With a face_normal_map
/// (a readable property map from faces to vectors with x(), y(), z(); normalised here, e.g.
/// the II normals of a Digital_surface, surface.normal_map()), the corrected operator of Coeurjolly
/// and Lachaud (2022): per face (see internal::de_goes_face) the vertices are projected on the
/// plane orthogonal to u_f, then M_f = A_f U_f^T U_f + λ P_f^T P_f with A_f = |a_f · u_f|;
/// Q = -Σ_f d_f^T M_f d_f, D_ii = Σ_{f ∋ i} A_f / n_f (a surfel: μ(s)/4 per corner); u_f = n_f
/// gives the plain operator. λ >= 0 (`lambda`), default de_goes_default_lambda = 1 (de Goes et
/// al.'s value). Other named parameters: vertex_point_map, vertex_index_map.
/// Throws Input_error as alexa_wardetzky_laplacian, and for a zero, non-finite or in-plane u_f.
template <class PolygonMesh, class NamedParameters = Named_parameters>
Polygonal_laplacian de_goes_laplacian(const PolygonMesh& mesh, const NamedParameters& np = NamedParameters()) {
  const double lambda = internal::dlap_options(np).lambda_or(de_goes_default_lambda);
  const auto normals = CGAL::parameters::get_parameter(internal::cgal_parameters(np), CGAL::internal_np::face_normal);
  using Normals = std::remove_cv_t<std::remove_reference_t<decltype(normals)>>;
  if constexpr (std::is_same<Normals, CGAL::internal_np::Param_not_found>::value)
    return internal::assemble_polygonal_laplacian(mesh, np, "de Goes Laplacian", lambda, internal::De_goes_kernel{lambda});
  else
    return internal::assemble_polygonal_laplacian(mesh, np, "de Goes Laplacian (corrected normals)", lambda,
                                                  internal::Corrected_de_goes_kernel<Normals>{normals, lambda});
}

}  // namespace dlap

#endif
