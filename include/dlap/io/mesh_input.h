/// \file
/// Closed meshes in: a triangle mesh bounding a volume, read from OFF, PLY or OBJ, repaired
/// into a closed, outward-oriented triangle mesh, and wrapped as a shape to digitize
/// (METHOD §1) and as ground truth (closest point and normal, METHOD §4).
#ifndef DLAP_MESH_INPUT_H
#define DLAP_MESH_INPUT_H

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dlap/volume/bounding_box.h"
#include "dlap/support/kernel.h"

namespace dlap {

/// What read_closed_mesh() found and did.
struct Mesh_repair_report {
  /// @{
  std::size_t input_points = 0, input_polygons = 0;   ///< as read from the file
  /// @}
  /// @{
  std::size_t output_vertices = 0, output_faces = 0;  ///< of the closed triangle mesh returned
  /// @}
  bool reoriented = false;                            ///< the faces were flipped to face outward
  std::size_t bridged_seams = 0;                      ///< pairs of border loops zipped together
  std::size_t removed_degenerate_faces = 0;           ///< zero-area triangles removed
};

/// Reads a polygon soup (OFF, PLY or OBJ, by extension) and makes it a closed triangle mesh
/// bounding a volume.
///
/// Parsing is dlap's own and strict (not CGAL::IO::read_polygon_soup, whose readers fuzzing
/// showed to trust header counts, crash on some malformed PLY headers and ignore trailing
/// data):
///  - OFF, ASCII and binary: [ST][C][N][4][n]OFF (colours, normals and texture coordinates are
///    skipped; binary files without the ST and n prefixes);
///  - PLY, ASCII and binary: x, y, z of the "vertex" element and the vertex_indices (or
///    vertex_index) list of the "face" element; other elements and properties are skipped;
///  - OBJ: "v" and "f" statements (i, i/t, i//n, i/t/n, negative relative indices); the other
///    statements of the format (vt, vn, g, o, s, usemtl, ...) are ignored, unknown ones rejected.
///
/// Every count of a header is checked against the bytes left in the file before anything is
/// allocated, every index against the number of vertices, and every coordinate for
/// finiteness; data beyond the declared counts is an error.
///
/// Then: duplicated points are welded and degenerate polygons dropped (PMP::repair_polygon_soup),
/// polygons oriented consistently (PMP::orient_polygon_soup), polygons of 5 or more vertices
/// triangulated (a constrained Delaunay triangulation of the polygon projected along the
/// dominant axis of its normal; a polygon that is not simple in that projection is rejected),
/// the mesh built and its quadrilaterals split (PMP::triangulate_faces), seams closed (two border loops
/// running along the same curve, each vertex of one within one mean edge length of the other,
/// are zipped by a strip of triangles: swept tubes such as tref.off end that way), zero-area
/// triangles removed (PMP::remove_degenerate_faces; the mesh is rejected if some remain or it
/// opens), and oriented so that its normals point outward (positive volume; for several components
/// PMP::orient_to_bound_a_volume).
///
/// Throws Input_error naming the file (and the line, for text formats) for: an unreadable or
/// empty file, an unknown extension, a wrong magic word or header, a count that overflows or
/// exceeds what the file holds (truncated file), data after the declared elements, a
/// non-numeric or non-finite coordinate, an index out of range, polygons that cannot be
/// oriented consistently (non-manifold), a polygon that cannot be triangulated, degenerate
/// faces that cannot be removed, or a mesh that is not closed ("<file>: mesh is not closed (N border edges)"). Throws Resource_error when
/// the file is too large for the memory limit (dlap/support/resources.h).
Surface_mesh read_closed_mesh(const std::string& path, Mesh_repair_report* report = nullptr);

/// The repair of read_closed_mesh() on a polygon soup in memory (points, and polygons as
/// indices into them, e.g. from numpy arrays): checks, welding, orientation, triangulation,
/// seam closing, outward orientation. `name` stands for the file in the error messages. Throws
/// as read_closed_mesh().
Surface_mesh make_closed_mesh(std::vector<Point_3> points, std::vector<std::vector<std::size_t>> polygons,
                              const std::string& name = "the mesh", Mesh_repair_report* report = nullptr);

/// The default voxel size of a mesh input (dlap's tool and Python module): the longest side of
/// its bounding box / 64, so that a mesh in any unit gets the same voxels.
inline double default_mesh_step(const Bounding_box& box) { return box.extent().maxCoeff() / 64.0; }

/// A closed triangle mesh as a shape: inside test, closest point, normal.
///
/// The AABB tree (with its closest-point search structure) and the face normals are built in
/// the constructor, and nothing is built lazily afterwards: every const member may be called
/// concurrently from several threads. Copies share the same immutable data.
class Mesh_shape {
 public:
  /// Throws Input_error if the mesh is empty, not a triangle mesh, not closed, has a
  /// degenerate (zero-area) face, a non-finite vertex, or bounds no volume.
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
  /// The closed triangle mesh.
  const Surface_mesh& mesh() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace dlap

#endif
