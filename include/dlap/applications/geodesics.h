/// \file
/// Geodesic distances on digital surfaces, an application of the Laplacians (METHOD §5, §8):
///  - Heat_method_distances: CGAL's heat method (Crane, Weischedel and Wardetzky 2013,
///    `Heat_method_3`): one implicit heat step (M + τ L_cot) u = δ_source with τ = (mean edge
///    length)^2, the normalised gradient X = -∇u / |∇u| per triangle, then the Poisson
///    problem L_cot φ = ∇·X; in the direct mode on the mesh as given, in the intrinsic Delaunay
///    mode on its intrinsic Delaunay triangulation (same vertices, edges flipped intrinsically
///    until every edge is locally Delaunay: the cotangent weights become non-negative, which
///    helps on the skinny triangles of Γ and of triangulated staircases);
///  - exact_geodesic_distances: CGAL's exact polyhedral geodesics (Surface_mesh_shortest_path,
///    the Xin–Wang window propagation): the true shortest paths on the polyhedron, O(n^2) in
///    the worst case, for meshes of a few thousand vertices;
///  - great_circle_distance and compare_distances: the reference on a sphere and the error.
///
/// The meshes are triangle meshes: the digital surface ∂_h M triangulated (triangulated_copy;
/// its vertices are the pointels), Γ or Γ^P (dual_triangulation.h; their vertices are the
/// surfels). The heat method and nearest_vertex take any CGAL FaceGraph (CGAL::Surface_mesh,
/// with or without removed elements, CGAL::Polyhedron_3, ...) with CGAL-style named parameters
/// (named_parameters.h): `vertex_point_map` (default get(CGAL::vertex_point, mesh)) and
/// `heat_method_mode` (Heat_method_mode, declared in named_parameters.h; default direct).
/// Distances are written into a vertex property map, like CGAL's VertexDistanceMap (a writable
/// property map vertex_descriptor -> double; for a Surface_mesh, e.g. a vertex property of the
/// mesh, or CGAL::make_property_map(vector) with vector.size() >= mesh.num_vertices()).
///
/// CGAL's code is compiled once, in src/applications/geodesics.cpp, for dlap::Surface_mesh:
/// Heat_method_3 and Surface_mesh_shortest_path are heavy to compile. The heat method on
/// another mesh, or on a Surface_mesh with removed elements or other positions, runs on a
/// compact Surface_mesh copy (same vertices in the order of their rows, same faces), whose
/// distances are then written back; on a plain Surface_mesh it runs on the mesh itself.
#ifndef DLAP_GEODESICS_H
#define DLAP_GEODESICS_H

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/property_map.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "dlap/internal/mesh_indices.h"
#include "dlap/support/errors.h"
#include "dlap/support/kernel.h"
#include "dlap/support/named_parameters.h"

namespace dlap {

using Vertex_index = Surface_mesh::Vertex_index;  // as in digital_surface.h (same type)

/// A triangle mesh with the vertices and faces of `polygon_mesh` (properties not copied), each
/// face triangulated by CGAL::Polygon_mesh_processing::triangulate_faces (a quad: along one
/// diagonal; no vertex is added, so vertex i of the copy is vertex i of the input). Throws
/// Input_error for an empty mesh or one with removed elements.
Surface_mesh triangulated_copy(const Surface_mesh& polygon_mesh);

namespace internal {
// CGAL's heat method on a dlap::Surface_mesh without removed elements, compiled in
// geodesics.cpp; distances() returns entry size_t(v) for vertex v. The mesh must outlive it.
class Heat_method_solver {
 public:
  Heat_method_solver(const Surface_mesh& triangle_mesh, Heat_method_mode mode);
  ~Heat_method_solver();
  Heat_method_solver(Heat_method_solver&&) noexcept;
  Heat_method_solver& operator=(Heat_method_solver&&) noexcept;
  std::vector<double> distances(const std::vector<Vertex_index>& sources);
  Heat_method_mode mode() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// CGAL::Surface_mesh_shortest_path on a dlap::Surface_mesh, entry size_t(v) for vertex v.
std::vector<double> exact_geodesic_distances(const Surface_mesh& triangle_mesh, Vertex_index source,
                                             std::size_t max_vertices);

// Whether `v` is a vertex of `mesh`: checked on a Surface_mesh, assumed elsewhere.
template <class PolygonMesh, class Vertex>
bool is_vertex_of(const PolygonMesh&, const Vertex&) { return true; }
inline bool is_vertex_of(const Surface_mesh& mesh, Vertex_index v) {
  return std::size_t(v) < mesh.num_vertices() && !mesh.is_removed(v);
}
}  // namespace internal

/// CGAL's heat method with its precomputation kept (the two sparse factorizations and the
/// time step): building it is the expensive part, each distances() call is two solves.
/// The mesh must outlive this object and stay unchanged. Named parameters: vertex_point_map,
/// heat_method_mode (see the file comment).
template <class TriangleMesh, class NamedParameters = Named_parameters>
class Heat_method_distances {
 public:
  /// The mesh's vertex type.
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;

  /// Throws Input_error when `mesh` is not a non-empty triangle mesh.
  explicit Heat_method_distances(const TriangleMesh& mesh, const NamedParameters& np = NamedParameters())
      : mesh_(&mesh), rows_(internal::vertex_rows(mesh, Named_parameters(), "heat method")) {
    if (internal::vertex_count(mesh) == 0 || internal::face_count(mesh) == 0) throw Input_error("heat method: the mesh is empty");
    if (!CGAL::is_triangle_mesh(mesh)) throw Input_error("heat method: the mesh is not a triangle mesh (see triangulated_copy)");
    const Heat_method_mode mode = internal::dlap_options(np).heat_method_mode_or(Heat_method_mode::direct);
    using CGAL_NP = std::remove_cv_t<std::remove_reference_t<decltype(internal::cgal_parameters(np))>>;
    if constexpr (std::is_same<TriangleMesh, Surface_mesh>::value &&
                  CGAL::parameters::is_default_parameter<CGAL_NP, CGAL::internal_np::vertex_point_t>::value) {
      if (!mesh.has_garbage()) {  // the mesh itself: its rows are size_t(v)
        solver_ = std::make_unique<internal::Heat_method_solver>(mesh, mode);
        return;
      }
    }
    // A compact copy: vertex k of the copy is the vertex of row k (its position in vertices(mesh)).
    const auto vpm = internal::vertex_point_map(mesh, np);
    const std::size_t n = internal::vertex_count(mesh);
    std::vector<Point_3> points(n);
    for (vertex_descriptor v : vertices(mesh)) {
      const Eigen::Vector3d p = internal::to_vector3d(get(vpm, v));
      points[get(rows_, v)] = Point_3(p.x(), p.y(), p.z());
    }
    copy_ = std::make_unique<Surface_mesh>();
    copy_->reserve(n, internal::edge_count(mesh), internal::face_count(mesh));
    for (const Point_3& p : points) copy_->add_vertex(p);
    std::vector<Vertex_index> face;
    for (auto f : faces(mesh)) {
      face.clear();
      for (vertex_descriptor v : CGAL::vertices_around_face(halfedge(f, mesh), mesh)) face.push_back(Vertex_index(get(rows_, v)));
      if (copy_->add_face(face) == Surface_mesh::null_face()) throw Input_error("heat method: the mesh is not a manifold triangle mesh");
    }
    solver_ = std::make_unique<internal::Heat_method_solver>(*copy_, mode);
  }

  /// Geodesic distances from the set `sources` (vertices of the mesh) to every vertex, into
  /// `distances` (a writable vertex property map to double). Throws Input_error for no source
  /// or, on a Surface_mesh, a source that is not a vertex of the mesh.
  template <class VertexDistanceMap>
  void distances(const std::vector<vertex_descriptor>& sources, VertexDistanceMap distances) {
    if (sources.empty()) throw Input_error("heat method: no source vertex");
    std::vector<Vertex_index> rows;
    for (vertex_descriptor s : sources) {
      if (!internal::is_vertex_of(*mesh_, s)) throw Input_error("heat method: the source is not a vertex of the mesh");
      rows.push_back(Vertex_index(get(rows_, s)));
    }
    const std::vector<double> d = solver_->distances(rows);
    for (vertex_descriptor v : vertices(*mesh_)) put(distances, v, d[get(rows_, v)]);
  }
  /// Geodesic distances from the single vertex `source`, into `distances`.
  template <class VertexDistanceMap>
  void distances(vertex_descriptor source, VertexDistanceMap distances) {
    this->distances(std::vector<vertex_descriptor>{source}, distances);
  }
  /// The heat-method variant in use.
  Heat_method_mode mode() const { return solver_->mode(); }

 private:
  const TriangleMesh* mesh_;
  decltype(internal::vertex_rows(std::declval<const TriangleMesh&>(), Named_parameters(), std::string())) rows_;
  std::unique_ptr<Surface_mesh> copy_;  // null when the heat method runs on the mesh itself
  std::unique_ptr<internal::Heat_method_solver> solver_;
};

/// One-shot heat-method distances from `source` into `distances` (a writable vertex property
/// map to double), with the named parameters of Heat_method_distances.
template <class TriangleMesh, class VertexDistanceMap, class NamedParameters = Named_parameters>
void heat_method_distances(const TriangleMesh& mesh,
                           typename boost::graph_traits<TriangleMesh>::vertex_descriptor source,
                           VertexDistanceMap distances, const NamedParameters& np = NamedParameters()) {
  Heat_method_distances<TriangleMesh, NamedParameters> solver(mesh, np);
  solver.distances(source, distances);
}

/// Exact geodesic distances on the polyhedral surface from `source` to every vertex
/// (CGAL::Surface_mesh_shortest_path), into `distances` (a writable vertex property map to
/// double). A Surface_mesh without removed elements only. Quadratic in the worst case:
/// refuses meshes of more than `max_vertices` vertices (Input_error).
template <class VertexDistanceMap>
void exact_geodesic_distances(const Surface_mesh& triangle_mesh, Vertex_index source, VertexDistanceMap distances,
                              std::size_t max_vertices = 50000) {
  const std::vector<double> d = internal::exact_geodesic_distances(triangle_mesh, source, max_vertices);
  for (Vertex_index v : triangle_mesh.vertices()) put(distances, v, d[std::size_t(v)]);
}

/// The vertex of `mesh` nearest to `p` (a source "at the north pole"), with the positions of
/// the named parameter vertex_point_map. Throws Input_error for a mesh without vertices.
template <class PolygonMesh, class NamedParameters = Named_parameters>
typename boost::graph_traits<PolygonMesh>::vertex_descriptor nearest_vertex(const PolygonMesh& mesh, const Point_3& p,
                                                                            const NamedParameters& np = NamedParameters()) {
  if (internal::vertex_count(mesh) == 0) throw Input_error("nearest_vertex: the mesh is empty");
  const auto vpm = internal::vertex_point_map(mesh, np);
  auto best = *vertices(mesh).begin();
  double best_d = std::numeric_limits<double>::infinity();
  for (auto v : vertices(mesh)) {
    const Eigen::Vector3d q = internal::to_vector3d(get(vpm, v));
    const double d = CGAL::squared_distance(Point_3(q.x(), q.y(), q.z()), p);
    if (d < best_d) best_d = d, best = v;
  }
  return best;
}

/// The great-circle distance between the directions of p and q from the centre c, times the
/// radius r (the geodesic distance on the sphere between the radial projections of p, q).
inline double great_circle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                    const Eigen::Vector3d& c = Eigen::Vector3d::Zero(), double r = 1.0) {
  const Eigen::Vector3d a = (p - c).normalized(), b = (q - c).normalized();
  return r * std::atan2(a.cross(b).norm(), a.dot(b));  // accurate near 0 and near π, unlike acos
}

/// Errors of computed distances against a reference, over the vertices whose reference
/// distance is at least `min_distance` (away from the source, where the relative error of
/// every smoothed method blows up).
struct Distance_error {
  /// @{
  /// Largest and mean relative error, largest and mean absolute error.
  double max_relative = 0, mean_relative = 0, max_absolute = 0, mean_absolute = 0;
  /// @}
  std::size_t points = 0;  ///< number of vertices compared
};

/// The Distance_error of `computed` against `reference`, over the vertices at distance at
/// least `min_distance`. Throws Input_error when the two vectors differ in size.
inline Distance_error compare_distances(const std::vector<double>& computed, const std::vector<double>& reference,
                                        double min_distance) {
  if (computed.size() != reference.size()) throw Input_error("compare_distances: the two vectors differ in size");
  Distance_error e;
  for (std::size_t i = 0; i < computed.size(); ++i) {
    if (!(reference[i] >= min_distance) || !(reference[i] > 0)) continue;
    const double a = std::abs(computed[i] - reference[i]);
    e.max_absolute = std::max(e.max_absolute, a);
    e.mean_absolute += a;
    e.max_relative = std::max(e.max_relative, a / reference[i]);
    e.mean_relative += a / reference[i];
    ++e.points;
  }
  if (e.points) e.mean_absolute /= double(e.points), e.mean_relative /= double(e.points);
  return e;
}

}  // namespace dlap

#endif
