// Mesh_shape (include/dlap/io/mesh_input.h): a closed triangle mesh as a shape to digitize and
// as ground truth.
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include "dlap/io/mesh_input.h"
#include "dlap/support/errors.h"
#include "mesh_input_internal.h"

namespace dlap {

struct Mesh_shape::Impl {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Surface_mesh>;
  using Traits = CGAL::AABB_traits<Kernel, Primitive>;
  using Tree = CGAL::AABB_tree<Traits>;
  using Side = CGAL::Side_of_triangle_mesh<Surface_mesh, Kernel, CGAL::Default, Tree>;

  Surface_mesh mesh;
  Tree tree;
  std::unique_ptr<Side> side;
  std::vector<Eigen::Vector3d> face_normals;  // by face index
  Bounding_box box;

  explicit Impl(Surface_mesh m) : mesh(std::move(m)) {
    check_mesh();
    box.min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    box.max = -box.min;
    for (Surface_mesh::Vertex_index v : mesh.vertices()) {
      const Point_3& p = mesh.point(v);
      const Eigen::Vector3d q(p.x(), p.y(), p.z());
      if (!q.allFinite()) throw Input_error("Mesh_shape: a vertex has a non-finite coordinate");
      box.min = box.min.cwiseMin(q);
      box.max = box.max.cwiseMax(q);
    }
    const double volume = internal::mesh_input::signed_volume(mesh);
    if (!(volume > 0))
      throw Input_error("Mesh_shape: the mesh is inward oriented or bounds no volume (signed volume " +
                        std::to_string(volume) + "); read_closed_mesh() orients it outward");
    face_normals.resize(mesh.number_of_faces());
    for (Surface_mesh::Face_index f : mesh.faces()) {
      const Vector_3 n = CGAL::Polygon_mesh_processing::compute_face_normal(f, mesh);
      face_normals[std::size_t(f)] = Eigen::Vector3d(n.x(), n.y(), n.z());
    }
    // Everything the const queries need is built here, so that they never build lazily.
    tree.insert(faces(mesh).first, faces(mesh).second, mesh);
    tree.build();
    tree.accelerate_distance_queries();
    side = std::make_unique<Side>(tree);
  }

  /// Input_error unless the mesh is a non-empty closed triangle mesh without zero-area faces.
  void check_mesh() {
    if (mesh.number_of_faces() == 0) throw Input_error("Mesh_shape: the mesh is empty");
    if (mesh.has_garbage()) mesh.collect_garbage();
    if (!CGAL::is_triangle_mesh(mesh)) throw Input_error("Mesh_shape: the mesh is not a triangle mesh");
    if (!CGAL::is_closed(mesh)) throw Input_error("Mesh_shape: the mesh is not closed");
    // A point on a zero-area face makes CGAL's inside test loop forever.
    if (const std::size_t degenerate = internal::mesh_input::count_degenerate_faces(mesh))
      throw Input_error("Mesh_shape: the mesh has " + std::to_string(degenerate) +
                        " degenerate faces (three collinear vertices); read_closed_mesh() removes them");
  }
};

Mesh_shape::Mesh_shape(Surface_mesh closed_triangle_mesh)
    : impl_(std::make_shared<const Impl>(std::move(closed_triangle_mesh))) {}

Bounding_box Mesh_shape::bounding_box() const { return impl_->box; }

bool Mesh_shape::contains(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return false;
  return (*impl_->side)(Point_3(p.x(), p.y(), p.z())) != CGAL::ON_UNBOUNDED_SIDE;
}

Eigen::Vector3d Mesh_shape::project(const Eigen::Vector3d& x) const {
  const Point_3 q = impl_->tree.closest_point(Point_3(x.x(), x.y(), x.z()));
  return {q.x(), q.y(), q.z()};
}

Eigen::Vector3d Mesh_shape::normal(const Eigen::Vector3d& x) const {
  const auto hit = impl_->tree.closest_point_and_primitive(Point_3(x.x(), x.y(), x.z()));
  return impl_->face_normals[std::size_t(hit.second)];
}

const Surface_mesh& Mesh_shape::mesh() const { return impl_->mesh; }

}  // namespace dlap
