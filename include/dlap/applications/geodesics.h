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
/// surfels). Distances are returned per vertex, entry i for vertex i.
///
/// The CGAL code is compiled once, in src/geodesics.cpp: Heat_method_3 and
/// Surface_mesh_shortest_path are heavy to compile.
#ifndef DLAP_GEODESICS_H
#define DLAP_GEODESICS_H

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

#include "dlap/support/errors.h"
#include "dlap/support/kernel.h"

namespace dlap {

using Vertex_index = Surface_mesh::Vertex_index;  // as in digital_surface.h (same type)

/// The two modes of CGAL's heat method.
enum class Heat_method_mode {
  direct,             ///< CGAL::Heat_method_3::Direct: cotangent operators of the mesh as it is
  intrinsic_delaunay  ///< CGAL::Heat_method_3::Intrinsic_Delaunay: on the intrinsic Delaunay triangulation
};

/// A triangle mesh with the vertices and faces of `polygon_mesh` (properties not copied), each
/// face triangulated by CGAL::Polygon_mesh_processing::triangulate_faces (a quad: along one
/// diagonal; no vertex is added, so vertex i of the copy is vertex i of the input). Throws
/// Input_error for an empty mesh or one with removed elements.
Surface_mesh triangulated_copy(const Surface_mesh& polygon_mesh);

/// CGAL's heat method with its precomputation kept (the two sparse factorizations and the
/// time step): building it is the expensive part, each distances() call is two solves.
/// The mesh must outlive this object and stay unchanged.
class Heat_method_distances {
 public:
  /// Throws Input_error when `triangle_mesh` is not a non-empty triangle mesh without removed elements.
  explicit Heat_method_distances(const Surface_mesh& triangle_mesh, Heat_method_mode mode = Heat_method_mode::direct);
  ~Heat_method_distances();
  /// Movable, not copyable.
  Heat_method_distances(Heat_method_distances&&) noexcept;
  /// Movable, not copyable.
  Heat_method_distances& operator=(Heat_method_distances&&) noexcept;

  /// Geodesic distances from the set `sources` (vertices of the mesh) to every vertex.
  std::vector<double> distances(const std::vector<Vertex_index>& sources);
  /// Geodesic distances from the single vertex `source`.
  std::vector<double> distances(Vertex_index source) { return distances(std::vector<Vertex_index>{source}); }
  /// The heat-method variant in use.
  Heat_method_mode mode() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot heat-method distances from `source`.
std::vector<double> heat_method_distances(const Surface_mesh& triangle_mesh, Vertex_index source,
                                          Heat_method_mode mode = Heat_method_mode::direct);

/// Exact geodesic distances on the polyhedral surface from `source` to every vertex
/// (CGAL::Surface_mesh_shortest_path). Quadratic in the worst case: refuses meshes of more
/// than `max_vertices` vertices (Input_error).
std::vector<double> exact_geodesic_distances(const Surface_mesh& triangle_mesh, Vertex_index source,
                                             std::size_t max_vertices = 50000);

/// The vertex of `mesh` nearest to `p` (a source "at the north pole").
Vertex_index nearest_vertex(const Surface_mesh& mesh, const Point_3& p);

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
