// Closed meshes in: a triangle mesh bounding a volume, read from OFF, PLY or OBJ, repaired
// into a closed, outward-oriented triangle mesh, and wrapped as a shape to digitize
// (METHOD §1) and as ground truth (closest point and normal, METHOD §4).
#ifndef DLAP_MESH_INPUT_H
#define DLAP_MESH_INPUT_H

#include <cstddef>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "dlap/bounding_box.h"
#include "dlap/kernel.h"

namespace dlap {

/// What read_closed_mesh() found and did.
struct Mesh_repair_report {
  std::size_t input_points = 0, input_polygons = 0;   ///< as read from the file
  std::size_t output_vertices = 0, output_faces = 0;  ///< of the closed triangle mesh returned
  bool reoriented = false;                            ///< the faces were flipped to face outward
  std::size_t bridged_seams = 0;                      ///< pairs of border loops zipped together
};

/// Reads a polygon soup (OFF, PLY or OBJ, by extension, through CGAL::IO::read_polygon_soup)
/// and makes it a closed triangle mesh bounding a volume: duplicated points are welded and
/// degenerate polygons dropped (PMP::repair_polygon_soup), polygons oriented consistently
/// (PMP::orient_polygon_soup), the mesh built and triangulated, seams closed (two border loops
/// running along the same curve, each vertex of one within one mean edge length of the other,
/// are zipped by a strip of triangles: swept tubes such as tref.off end that way), and oriented so that its
/// normals point outward (positive volume; for several components
/// PMP::orient_to_bound_a_volume). Throws Input_error naming the file for an unreadable or
/// empty file, non-finite coordinates, polygons that cannot be oriented consistently
/// (non-manifold), or a mesh that is not closed ("<file>: mesh is not closed (N border edges)").
Surface_mesh read_closed_mesh(const std::string& path, Mesh_repair_report* report = nullptr);

/// A closed triangle mesh as a shape: inside test, closest point, normal.
///
/// The AABB tree (with its closest-point search structure) and the face normals are built in
/// the constructor, and nothing is built lazily afterwards: every const member may be called
/// concurrently from several threads. Copies share the same immutable data.
class Mesh_shape {
 public:
  /// Throws Input_error if the mesh is empty, not a triangle mesh or not closed.
  explicit Mesh_shape(Surface_mesh closed_triangle_mesh);

  /// The box of the vertices.
  Bounding_box bounding_box() const;
  /// True inside the bounded volume or on the surface (CGAL::Side_of_triangle_mesh);
  /// false for non-finite points.
  bool contains(const Eigen::Vector3d& p) const;
  /// Closest point of the surface to x.
  Eigen::Vector3d project(const Eigen::Vector3d& x) const;
  /// Outward unit normal of the face closest to x.
  Eigen::Vector3d normal(const Eigen::Vector3d& x) const;
  const Surface_mesh& mesh() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace dlap

#endif
