// Tests of the mesh-generic operators (issue #15, item 2): L_COT, L_COMBI, L_MESH, R-LOC, the
// polygonal Laplacians and the heat-method geodesics on
//  (a) a CGAL::Surface_mesh with removed, uncollected elements (a dummy triangle added first
//      and then removed: every real vertex, edge and face has an index 3 or 1 above its row,
//      so an operator that used size_t(v) as a row would write out of bounds or permute rows);
//  (b) the same geometry as a CGAL::Polyhedron_3;
//  (c) a plain Surface_mesh with a vertex_index_map (reversed rows) or a vertex_point_map;
// against the plain Surface_mesh (the independent reference: same geometry, no removed element),
// and analytic checks: L_COT, L_MESH, R-LOC and the polygonal Laplacians vanish on constants;
// L_COT, R-LOC and the polygonal Laplacians vanish on linear functions at interior vertices of
// a flat patch (exact for any planar mesh); L_COMBI has degree -4 on a closed surfel surface.
#include <gtest/gtest.h>

#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <CGAL/boost/graph/properties_Polyhedron_3.h>

#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "dlap/applications/geodesics.h"
#include "dlap/operators/classical_laplacians.h"
#include "dlap/operators/polygonal_laplacians.h"
#include "dlap/operators/rloc_laplacian.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/volume/digitization.h"

namespace {

using namespace dlap;
using Polyhedron = CGAL::Polyhedron_3<Kernel>;
using Dense = Eigen::MatrixXd;

// The vertices and faces of `mesh` added again in order by add_face, optionally after a dummy
// triangle that is then removed (Euler::remove_face also removes its three isolated vertices
// and edges): removed elements before every real one, not collected. Rebuilding a rebuilt mesh
// gives the same faces, each from the same vertex (add_face makes halfedge(f) end at the first),
// so a plain rebuilt mesh and its copy with removed elements do every sum in the same order.
Surface_mesh rebuilt(const Surface_mesh& mesh, bool with_removed) {
  Surface_mesh out;
  std::size_t offset = 0;
  Surface_mesh::Face_index dummy;
  if (with_removed) {
    const Vertex_index a = out.add_vertex(Point_3(9, 9, 9)), b = out.add_vertex(Point_3(9, 9, 8)),
                       c = out.add_vertex(Point_3(9, 8, 9));
    dummy = out.add_face(a, b, c);
    offset = 3;
  }
  for (Vertex_index v : mesh.vertices()) out.add_vertex(mesh.point(v));
  std::vector<Vertex_index> face;
  for (auto f : mesh.faces()) {
    face.clear();
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) face.push_back(Vertex_index(std::size_t(v) + offset));
    out.add_face(face);
  }
  if (with_removed) CGAL::Euler::remove_face(out.halfedge(dummy), out);
  return out;
}
Surface_mesh with_removed_elements(const Surface_mesh& plain) { return rebuilt(plain, true); }

Polyhedron as_polyhedron(const Surface_mesh& plain) {
  Polyhedron p;
  CGAL::copy_face_graph(plain, p);
  return p;
}

template <class Mesh>
Eigen::Vector3d position(const Mesh& mesh, typename boost::graph_traits<Mesh>::vertex_descriptor v) {
  const Point_3& p = get(get(CGAL::vertex_point, mesh), v);
  return Eigen::Vector3d(p.x(), p.y(), p.z());
}

// A point as a map key, to 1e-9 (sums of the same points in another order may differ in the last bit).
using Key = std::array<long long, 3>;
Key key_of(const Eigen::Vector3d& p) { return {std::llround(p.x() * 1e9), std::llround(p.y() * 1e9), std::llround(p.z() * 1e9)}; }

// For each row of `mesh` (its position in vertices(mesh), the default rows), the row of the
// vertex of `plain` at the same point: found by geometry, not by any index of the code.
template <class Mesh>
std::vector<Eigen::Index> vertex_rows_in_plain(const Mesh& mesh, const Surface_mesh& plain) {
  std::map<Key, Eigen::Index> at;
  for (Vertex_index v : plain.vertices()) at[key_of(position(plain, v))] = Eigen::Index(std::size_t(v));
  EXPECT_EQ(at.size(), plain.number_of_vertices());
  std::vector<Eigen::Index> rows;
  for (auto v : vertices(mesh)) rows.push_back(at.at(key_of(position(mesh, v))));
  EXPECT_EQ(rows.size(), plain.number_of_vertices());
  return rows;
}

// The same for faces, by their vertex sums.
template <class Mesh>
std::vector<Eigen::Index> face_rows_in_plain(const Mesh& mesh, const Surface_mesh& plain) {
  auto key = [](const auto& m, auto f) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (auto v : CGAL::vertices_around_face(halfedge(f, m), m)) s += position(m, v);
    return key_of(s);
  };
  std::map<Key, Eigen::Index> at;
  for (auto f : plain.faces()) at[key(plain, f)] = Eigen::Index(std::size_t(f));
  EXPECT_EQ(at.size(), plain.number_of_faces());
  std::vector<Eigen::Index> rows;
  for (auto f : faces(mesh)) rows.push_back(at.at(key(mesh, f)));
  EXPECT_EQ(rows.size(), plain.number_of_faces());
  return rows;
}

// max |A(i, j) - B(p_i, p_j)|: A on the rows of another mesh, B on the plain one.
double permuted_difference(const Dense& A, const Dense& B, const std::vector<Eigen::Index>& p) {
  EXPECT_EQ(A.rows(), B.rows());
  double worst = 0;
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < A.cols(); ++j)
      worst = std::max(worst, std::abs(A(i, j) - B(p[std::size_t(i)], A.cols() == B.cols() && A.cols() == A.rows() ? p[std::size_t(j)] : j)));
  return worst;
}
double permuted_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<Eigen::Index>& p) {
  return permuted_difference(Dense(a), Dense(b), p);
}

// The coordinates of the vertices, row by row (default rows).
template <class Mesh>
Dense coordinates(const Mesh& mesh) {
  Dense x(Eigen::Index(internal::vertex_count(mesh)), 3);
  Eigen::Index i = 0;
  for (auto v : vertices(mesh)) x.row(i++) = position(mesh, v).transpose();
  return x;
}

// Γ of the digital unit ball at h = 0.2: a closed, generic triangle mesh, rebuilt (see rebuilt).
Surface_mesh closed_triangle_mesh() {
  return rebuilt(make_dual_triangulation(Digital_surface(gauss_digitize(Sphere_shape(), 0.2))), false);
}
// ∂_h M of the digital unit ball at h = 0.25: closed, quads, rebuilt.
Surface_mesh closed_quad_mesh() { return rebuilt(Digital_surface(gauss_digitize(Sphere_shape(), 0.25)).mesh(), false); }

// A flat (z = 0.3) N x N grid of squares of side s, interior vertices moved at random in the
// plane; quads, or each square split along one diagonal. `interior` gets their rows.
Surface_mesh flat_patch(bool triangles, std::vector<Eigen::Index>& interior) {
  const int N = 10;
  const double s = 0.1;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> shift(-0.025, 0.025);
  Surface_mesh mesh;
  std::vector<Vertex_index> v;
  interior.clear();
  for (int j = 0; j <= N; ++j)
    for (int i = 0; i <= N; ++i) {
      const bool inside = i > 0 && j > 0 && i < N && j < N;
      const double dx = inside ? shift(random) : 0.0, dy = inside ? shift(random) : 0.0;
      v.push_back(mesh.add_vertex(Point_3(i * s + dx, j * s + dy, 0.3)));
      if (inside) interior.push_back(Eigen::Index(std::size_t(v.back())));
    }
  auto at = [&](int i, int j) { return v[std::size_t(j * (N + 1) + i)]; };
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      if (triangles) {
        mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        mesh.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      } else {
        mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
    }
  return mesh;
}

TEST(GenericMeshFunctions, RemovedElementsAreNotRows) {
  const Surface_mesh plain = closed_triangle_mesh();
  const Surface_mesh removed = with_removed_elements(plain);
  ASSERT_TRUE(removed.has_garbage());
  ASSERT_EQ(removed.number_of_vertices(), plain.number_of_vertices());
  ASSERT_EQ(removed.number_of_removed_vertices(), 3u);
  ASSERT_EQ(removed.number_of_removed_faces(), 1u);
  // With the garbage first, vertex v of `removed` is row size_t(v) - 3: a row is never size_t(v).
  const std::vector<Eigen::Index> p = vertex_rows_in_plain(removed, plain);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(p[i], Eigen::Index(i));
}

// L_COT, L_MESH, R-LOC on a mesh with removed elements and on a Polyhedron_3, against the plain
// Surface_mesh. With removed elements the mesh is built by the same add_face calls in the same
// order, so every sum is done in the same order: equal to the last bit. The Polyhedron_3 (a
// copy) may start its faces at other halfedges and list its edges in another order, which
// changes the order of the sums: equal to rounding.
template <class Mesh>
void expect_triangle_operators_match(const Mesh& mesh, const Surface_mesh& plain, double tolerance) {
  const std::vector<Eigen::Index> p = vertex_rows_in_plain(mesh, plain);
  const Dense x = coordinates(mesh), x_plain = coordinates(plain);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(x.rows());

  Eigen::SparseMatrix<double> Q, Q_plain;
  Eigen::VectorXd D, D_plain;
  cotangent_laplacian(mesh, Q, D);
  cotangent_laplacian(plain, Q_plain, D_plain);
  EXPECT_LE(permuted_difference(Dense(Q), Dense(Q_plain), p), tolerance * Dense(Q_plain).cwiseAbs().maxCoeff());
  EXPECT_LE(permuted_difference(D, D_plain, p), tolerance * D_plain.maxCoeff());
  EXPECT_LT((Q * ones).cwiseAbs().maxCoeff(), 1e-12);  // L_COT 1 = 0
  EXPECT_LE(permuted_difference(Dense(cotangent_laplacian(mesh)), Dense(cotangent_laplacian(plain)), p),
            tolerance * 100 * Dense(cotangent_laplacian(plain)).cwiseAbs().maxCoeff());

  const Named_parameters kernel = parameters::t(0.05).tolerance(1e-8);
  const Dense Lx = mesh_heat_laplacian(mesh, kernel).apply(x), Lx_plain = mesh_heat_laplacian(plain, kernel).apply(x_plain);
  EXPECT_LE(permuted_difference(Lx, Lx_plain, p), tolerance * 100 * Lx_plain.cwiseAbs().maxCoeff());
  EXPECT_LT(mesh_heat_laplacian(mesh, kernel).apply(Dense(ones)).cwiseAbs().maxCoeff(), 1e-12);  // L_MESH 1 = 0

  for (Rloc_weights w : {Rloc_weights::uniform, Rloc_weights::area}) {
    const Named_parameters rloc = parameters::radius(0.5).rloc_weights(w);
    const Dense Rx = Rloc_laplacian(mesh, rloc).apply(x), Rx_plain = Rloc_laplacian(plain, rloc).apply(x_plain);
    EXPECT_LE(permuted_difference(Rx, Rx_plain, p), tolerance * 100 * Rx_plain.cwiseAbs().maxCoeff());
    EXPECT_LT(Rloc_laplacian(mesh, rloc).apply(Dense(ones)).cwiseAbs().maxCoeff(), 1e-10);  // R-LOC 1 = 0
  }
}

TEST(GenericMeshFunctions, TriangleOperatorsWithRemovedElements) {
  const Surface_mesh plain = closed_triangle_mesh();
  expect_triangle_operators_match(with_removed_elements(plain), plain, 0.0);
}

TEST(GenericMeshFunctions, TriangleOperatorsOnAPolyhedron) {
  const Surface_mesh plain = closed_triangle_mesh();
  expect_triangle_operators_match(as_polyhedron(plain), plain, 1e-13);
}

// L_COMBI and the polygonal Laplacians on the quads of the digital surface.
template <class Mesh>
void expect_polygon_operators_match(const Mesh& mesh, const Surface_mesh& plain, double tolerance) {
  const std::vector<Eigen::Index> p = vertex_rows_in_plain(mesh, plain), pf = face_rows_in_plain(mesh, plain);
  const Dense combi = Dense(combinatorial_laplacian(mesh)), combi_plain = Dense(combinatorial_laplacian(plain));
  EXPECT_EQ(permuted_difference(combi, combi_plain, pf), 0.0);  // integers
  EXPECT_EQ((combi.diagonal().array() + 4.0).abs().maxCoeff(), 0.0);  // 4 neighbours per surfel
  EXPECT_EQ(combi.rowwise().sum().cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(Eigen::Index(internal::vertex_count(mesh)));
  for (int op = 0; op < 2; ++op) {
    const Polygonal_laplacian P = op == 0 ? alexa_wardetzky_laplacian(mesh) : de_goes_laplacian(mesh),
                              P_plain = op == 0 ? alexa_wardetzky_laplacian(plain) : de_goes_laplacian(plain);
    EXPECT_LE(permuted_difference(Dense(P.Q), Dense(P_plain.Q), p), tolerance * Dense(P_plain.Q).cwiseAbs().maxCoeff()) << op;
    EXPECT_LE(permuted_difference(P.D, P_plain.D, p), tolerance * P_plain.D.maxCoeff()) << op;
    EXPECT_LT((P.Q * ones).cwiseAbs().maxCoeff(), 1e-12) << op;
  }
}

TEST(GenericMeshFunctions, PolygonOperatorsWithRemovedElements) {
  const Surface_mesh plain = closed_quad_mesh();
  expect_polygon_operators_match(with_removed_elements(plain), plain, 0.0);
}

TEST(GenericMeshFunctions, PolygonOperatorsOnAPolyhedron) {
  const Surface_mesh plain = closed_quad_mesh();
  // The polygonal assembly sums each entry over its faces in faces(mesh) order, the same in the
  // copy; only the per-face matrices can differ, by the starting vertex of each face.
  expect_polygon_operators_match(as_polyhedron(plain), plain, 1e-13);
}

// Linear precision on a flat patch, whatever the mesh type: L_COT and the polygonal Laplacians
// of u = 1 + 2x - 3y vanish at every interior vertex (the cotangent formula and the two
// polygonal constructions are exact on linear functions over planar meshes), and so does
// R-LOC at the interior vertices farther than r from the border (Φ averages zeros there).
template <class Mesh>
void expect_linear_precision(const Mesh& mesh, const Surface_mesh& plain, const std::vector<Eigen::Index>& interior,
                             bool triangles) {
  const std::vector<Eigen::Index> p = vertex_rows_in_plain(mesh, plain);
  std::vector<Eigen::Index> plain_to_mesh(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) plain_to_mesh[std::size_t(p[i])] = Eigen::Index(i);
  const Dense x = coordinates(mesh);
  const Eigen::VectorXd u = (1 + 2 * x.col(0).array() - 3 * x.col(1).array()).matrix();
  if (triangles) {
    const Eigen::VectorXd Lu = cotangent_laplacian(mesh) * u;
    const double r = 0.25;
    const Eigen::VectorXd Ru = Rloc_laplacian(mesh, parameters::radius(r)).apply(Dense(u));
    int far = 0;
    for (Eigen::Index k : interior) {
      const Eigen::Index i = plain_to_mesh[std::size_t(k)];
      EXPECT_NEAR(Lu[i], 0.0, 1e-11);
      // Farther than r from the border: every vertex of the cap is interior, where L_COT u = 0.
      if (std::min({x(i, 0), x(i, 1), 1.0 - x(i, 0), 1.0 - x(i, 1)}) > r) {
        EXPECT_NEAR(Ru[i], 0.0, 1e-11);
        ++far;
      }
    }
    EXPECT_EQ(far, 25);  // x, y in 0.3 .. 0.7 (jitter 0.025 < 0.05)
  } else {
    for (const Polygonal_laplacian& P : {alexa_wardetzky_laplacian(mesh), de_goes_laplacian(mesh)}) {
      const Eigen::VectorXd Lu = P.laplacian() * u;
      for (Eigen::Index k : interior) EXPECT_NEAR(Lu[plain_to_mesh[std::size_t(k)]], 0.0, 1e-11);
    }
  }
}

TEST(GenericMeshFunctions, LinearPrecisionOnAFlatPatch) {
  for (bool triangles : {true, false}) {
    std::vector<Eigen::Index> interior;
    const Surface_mesh plain = flat_patch(triangles, interior);
    ASSERT_EQ(interior.size(), 81u);
    expect_linear_precision(plain, plain, interior, triangles);
    expect_linear_precision(with_removed_elements(plain), plain, interior, triangles);
    expect_linear_precision(as_polyhedron(plain), plain, interior, triangles);
  }
}

// Named parameters that carry property maps: rows from a vertex_index_map (here reversed) are
// the plain rows permuted; positions from a vertex_point_map (here scaled by 2) scale L_COT by
// 1/4 (the cotangents are scale-free, D scales by 4), the polygonal Laplacians likewise, and a
// face_normal_map equal to the faces' own normals gives plain de Goes.
TEST(GenericMeshFunctions, PropertyMapsInTheNamedParameters) {
  Surface_mesh plain = closed_triangle_mesh();
  const std::size_t n = plain.number_of_vertices();
  auto reversed = plain.add_property_map<Vertex_index, std::size_t>("v:reversed", 0).first;
  auto doubled = plain.add_property_map<Vertex_index, Point_3>("v:doubled").first;
  for (Vertex_index v : plain.vertices()) {
    reversed[v] = n - 1 - std::size_t(v);
    doubled[v] = Point_3(2 * plain.point(v).x(), 2 * plain.point(v).y(), 2 * plain.point(v).z());
  }
  std::vector<Eigen::Index> reverse(n);
  for (std::size_t i = 0; i < n; ++i) reverse[i] = Eigen::Index(n - 1 - i);
  const Dense L = Dense(cotangent_laplacian(plain));
  EXPECT_EQ(permuted_difference(Dense(cotangent_laplacian(plain, parameters::vertex_index_map(reversed))), L, reverse), 0.0);
  EXPECT_LT((Dense(cotangent_laplacian(plain, parameters::vertex_point_map(doubled))) - L / 4).cwiseAbs().maxCoeff(),
            1e-12 * L.cwiseAbs().maxCoeff());
  // A plain CGAL pack works too.
  EXPECT_EQ((Dense(cotangent_laplacian(plain, CGAL::parameters::vertex_point_map(doubled))) -
             Dense(cotangent_laplacian(plain, parameters::vertex_point_map(doubled))))
                .cwiseAbs()
                .maxCoeff(),
            0.0);
  const Dense x = coordinates(plain);
  const Dense R = Rloc_laplacian(plain, parameters::radius(0.5)).apply(x);
  const Dense R_reversed = Rloc_laplacian(plain, parameters::radius(0.5).vertex_index_map(reversed)).apply(x.colwise().reverse());
  // Within a grid cell R-LOC sums in row order, reversed here: equal to rounding.
  EXPECT_LT(permuted_difference(R_reversed, R, reverse), 1e-12 * R.cwiseAbs().maxCoeff());

  Surface_mesh quads = closed_quad_mesh();
  auto own = quads.add_property_map<Face_index, Vector_3>("f:own").first;
  auto big = quads.add_property_map<Vertex_index, Point_3>("v:big").first;
  for (auto f : quads.faces()) {
    const auto h = quads.halfedge(f);
    own[f] = CGAL::cross_product(quads.point(quads.target(h)) - quads.point(quads.source(h)),
                                 quads.point(quads.target(quads.next(h))) - quads.point(quads.target(h)));
  }
  for (Vertex_index v : quads.vertices()) big[v] = Point_3(2 * quads.point(v).x(), 2 * quads.point(v).y(), 2 * quads.point(v).z());
  const Polygonal_laplacian dg = de_goes_laplacian(quads), dg_own = de_goes_laplacian(quads, parameters::face_normal_map(own));
  EXPECT_LT((Dense(dg_own.Q) - Dense(dg.Q)).cwiseAbs().maxCoeff(), 1e-12);  // surfels are planar: u_f = n_f
  const Polygonal_laplacian aw = alexa_wardetzky_laplacian(quads), aw_big = alexa_wardetzky_laplacian(quads, parameters::vertex_point_map(big));
  EXPECT_LT((Dense(aw_big.Q) - Dense(aw.Q)).cwiseAbs().maxCoeff(), 1e-12);  // Q is scale-free in 2D
  EXPECT_LT((aw_big.D - 4 * aw.D).cwiseAbs().maxCoeff(), 1e-12);
}

// The heat method on the three meshes gives the same distances, written into a vertex property
// map; analytic check: 0 at the source, and within ē / 0.5 relative of the great circle at
// distance >= 0.5 (the heat step smooths over about sqrt(t) = ē, the mean edge length).
template <class Mesh>
std::vector<double> heat_distances_in_plain_rows(const Mesh& mesh, const Surface_mesh& plain, Heat_method_mode mode) {
  const std::vector<Eigen::Index> p = vertex_rows_in_plain(mesh, plain);
  auto d = get(CGAL::dynamic_vertex_property_t<double>(), mesh);  // a writable vertex map of any mesh
  const auto source = nearest_vertex(mesh, Point_3(0, 0, 2));
  heat_method_distances(mesh, source, d, parameters::heat_method_mode(mode));
  std::vector<double> out(p.size());
  std::size_t i = 0;
  for (auto v : vertices(mesh)) out[std::size_t(p[i++])] = get(d, v);
  return out;
}

TEST(GenericMeshFunctions, HeatMethodGeodesics) {
  Surface_mesh plain = closed_triangle_mesh();
  const Surface_mesh removed = with_removed_elements(plain);
  const Polyhedron polyhedron = as_polyhedron(plain);
  double mean_edge = 0;
  for (auto e : plain.edges()) mean_edge += std::sqrt(CGAL::squared_distance(plain.point(plain.vertex(e, 0)), plain.point(plain.vertex(e, 1))));
  mean_edge /= double(plain.number_of_edges());
  for (Heat_method_mode mode : {Heat_method_mode::direct, Heat_method_mode::intrinsic_delaunay}) {
    // The reference: a vertex property map of the plain mesh.
    auto reference_map = plain.add_property_map<Vertex_index, double>("v:d", -1.0).first;
    const Vertex_index source = nearest_vertex(plain, Point_3(0, 0, 2));
    heat_method_distances(plain, source, reference_map, parameters::heat_method_mode(mode));
    std::vector<double> reference(plain.number_of_vertices());
    for (Vertex_index v : plain.vertices()) reference[std::size_t(v)] = reference_map[v];
    plain.remove_property_map(reference_map);
    EXPECT_EQ(reference[std::size_t(source)], 0.0);
    std::vector<double> truth(reference.size());
    for (Vertex_index v : plain.vertices())
      truth[std::size_t(v)] = great_circle_distance(position(plain, v), position(plain, source));
    EXPECT_LT(compare_distances(reference, truth, 0.5).max_relative, mean_edge / 0.5);

    for (const std::vector<double>& d : {heat_distances_in_plain_rows(removed, plain, mode),
                                         heat_distances_in_plain_rows(polyhedron, plain, mode)}) {
      ASSERT_EQ(d.size(), reference.size());
      for (std::size_t i = 0; i < d.size(); ++i) EXPECT_NEAR(d[i], reference[i], 1e-9) << i;
    }
  }
}

TEST(GenericMeshFunctions, BadIndexMapsAndMissingOptionsAreRejected) {
  Surface_mesh plain = closed_triangle_mesh();
  auto twice = plain.add_property_map<Vertex_index, std::size_t>("v:twice", 0).first;
  for (Vertex_index v : plain.vertices()) twice[v] = std::size_t(v) / 2;  // not injective
  EXPECT_THROW(cotangent_laplacian(plain, parameters::vertex_index_map(twice)), Input_error);
  EXPECT_THROW(Rloc_laplacian(plain, parameters::radius(0.5).vertex_index_map(twice)), Input_error);
  EXPECT_THROW(mesh_heat_laplacian(plain, parameters::tolerance(1e-6)), Input_error);  // no t
  EXPECT_THROW(Rloc_laplacian(plain, parameters::default_values()), Input_error);      // no radius
  Surface_mesh quads = Digital_surface(gauss_digitize(Sphere_shape(), 0.5)).mesh();
  auto faces_twice = quads.add_property_map<Face_index, int>("f:twice", 0).first;
  EXPECT_THROW(combinatorial_laplacian(quads, parameters::face_index_map(faces_twice)), Input_error);
  EXPECT_THROW(Heat_method_distances(as_polyhedron(quads)), Input_error);  // not triangles
}

}  // namespace
