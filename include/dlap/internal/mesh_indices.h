// Implementation detail of the mesh-generic operators (classical_laplacians.h,
// polygonal_laplacians.h, rloc_laplacian.h, geodesics.h): the row of each vertex or face, and
// the vertex positions, read from CGAL-style named parameters.
//
// Rows are the vertex_index_map / face_index_map of the named parameters when given (checked to
// be a bijection onto 0..n-1), else the position in vertices(mesh) / faces(mesh); n is the
// number of elements in vertices(mesh) / faces(mesh). Neither CGAL's num_vertices(mesh) nor
// get_initialized_vertex_index_map: on a CGAL::Surface_mesh with removed, uncollected elements
// num_vertices() counts the removed ones too (it bounds the indices) and the index map is
// size_t(v), valid in CGAL's sense but with gaps, i.e. empty rows for removed vertices. For a
// Surface_mesh without removed elements the position is size_t(v), the rows dlap always used.
#ifndef DLAP_INTERNAL_MESH_INDICES_H
#define DLAP_INTERNAL_MESH_INDICES_H

#include <CGAL/Dynamic_property_map.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/number_utils.h>

#include <Eigen/Core>
#include <cstddef>
#include <iterator>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "dlap/support/errors.h"
#include "dlap/support/named_parameters.h"

namespace dlap {
namespace internal {

template <class P>
Eigen::Vector3d to_vector3d(const P& p) {
  return Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
}
inline Eigen::Vector3d to_vector3d(const Eigen::Vector3d& p) { return p; }

// The vertex positions of `np` (vertex_point_map), else get(CGAL::vertex_point, mesh).
template <class PolygonMesh, class NamedParameters>
auto vertex_point_map(const PolygonMesh& mesh, const NamedParameters& np) {
  return CGAL::parameters::choose_parameter(
      CGAL::parameters::get_parameter(cgal_parameters(np), CGAL::internal_np::vertex_point),
      CGAL::get_const_property_map(CGAL::vertex_point, mesh));
}

// Row storage for any mesh: a dynamic property map of the mesh.
template <class PolygonMesh, class Key, class DynamicTag>
struct Row_storage {
  static auto make(const PolygonMesh& mesh, std::size_t) { return get(DynamicTag(), mesh); }
};
// For a Surface_mesh: a vector indexed by size_t(key), removed elements included.
template <class Key>
struct Surface_mesh_rows {
  using key_type = Key;
  using value_type = std::size_t;
  using reference = std::size_t&;
  using category = boost::read_write_property_map_tag;
  std::shared_ptr<std::vector<std::size_t>> rows;
  friend std::size_t& get(const Surface_mesh_rows& m, const Key& k) { return (*m.rows)[std::size_t(k)]; }
  friend void put(const Surface_mesh_rows& m, const Key& k, std::size_t row) { (*m.rows)[std::size_t(k)] = row; }
};
template <class Point, class Key, class DynamicTag>
struct Row_storage<CGAL::Surface_mesh<Point>, Key, DynamicTag> {
  static Surface_mesh_rows<Key> make(const CGAL::Surface_mesh<Point>&, std::size_t capacity) {
    return {std::make_shared<std::vector<std::size_t>>(capacity, std::size_t(0))};
  }
};

// The number of vertices / faces / edges in vertices(mesh) / faces(mesh) / edges(mesh).
template <class PolygonMesh>
std::size_t vertex_count(const PolygonMesh& mesh) {
  return std::size_t(std::distance(vertices(mesh).begin(), vertices(mesh).end()));
}
template <class Point>
std::size_t vertex_count(const CGAL::Surface_mesh<Point>& mesh) { return std::size_t(mesh.number_of_vertices()); }
template <class PolygonMesh>
std::size_t face_count(const PolygonMesh& mesh) {
  return std::size_t(std::distance(faces(mesh).begin(), faces(mesh).end()));
}
template <class Point>
std::size_t face_count(const CGAL::Surface_mesh<Point>& mesh) { return std::size_t(mesh.number_of_faces()); }
template <class PolygonMesh>
std::size_t edge_count(const PolygonMesh& mesh) {
  return std::size_t(std::distance(edges(mesh).begin(), edges(mesh).end()));
}
template <class Point>
std::size_t edge_count(const CGAL::Surface_mesh<Point>& mesh) { return std::size_t(mesh.number_of_edges()); }

// Storage bounds: num_vertices() / num_faces() count removed elements of a Surface_mesh too.
template <class PolygonMesh>
std::size_t vertex_capacity(const PolygonMesh& mesh) { return vertex_count(mesh); }
template <class Point>
std::size_t vertex_capacity(const CGAL::Surface_mesh<Point>& mesh) { return std::size_t(mesh.num_vertices()); }
template <class PolygonMesh>
std::size_t face_capacity(const PolygonMesh& mesh) { return face_count(mesh); }
template <class Point>
std::size_t face_capacity(const CGAL::Surface_mesh<Point>& mesh) { return std::size_t(mesh.num_faces()); }

template <class T>
bool is_negative(T value) {
  if constexpr (std::is_signed<T>::value) return value < 0;
  else return false;
}

// Fills `rows` over `range` (n elements) from `user` (an index map, or Param_not_found: positions).
template <class Rows, class Range, class UserMap>
void fill_rows(Rows& rows, const Range& range, std::size_t n, const UserMap& user, const std::string& who,
               const char* what) {
  if constexpr (std::is_same<UserMap, CGAL::internal_np::Param_not_found>::value) {
    std::size_t i = 0;
    for (auto d : range) put(rows, d, i++);
  } else {
    std::vector<bool> seen(n, false);
    for (auto d : range) {
      const auto id = get(user, d);
      if (is_negative(id) || std::size_t(id) >= n || seen[std::size_t(id)])
        throw Input_error(who + ": the " + what + "_index_map is not a bijection onto 0.." + std::to_string(n) + "-1");
      seen[std::size_t(id)] = true;
      put(rows, d, std::size_t(id));
    }
  }
}

// The row of each vertex: a readable property map vertex_descriptor -> std::size_t.
template <class PolygonMesh, class NamedParameters>
auto vertex_rows(const PolygonMesh& mesh, const NamedParameters& np, const std::string& who) {
  using Vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  auto rows = Row_storage<PolygonMesh, Vertex, CGAL::dynamic_vertex_property_t<std::size_t>>::make(mesh, vertex_capacity(mesh));
  fill_rows(rows, vertices(mesh), vertex_count(mesh),
            CGAL::parameters::get_parameter(cgal_parameters(np), CGAL::internal_np::vertex_index), who, "vertex");
  return rows;
}

// The row of each face: a readable property map face_descriptor -> std::size_t.
template <class PolygonMesh, class NamedParameters>
auto face_rows(const PolygonMesh& mesh, const NamedParameters& np, const std::string& who) {
  using Face = typename boost::graph_traits<PolygonMesh>::face_descriptor;
  auto rows = Row_storage<PolygonMesh, Face, CGAL::dynamic_face_property_t<std::size_t>>::make(mesh, face_capacity(mesh));
  fill_rows(rows, faces(mesh), face_count(mesh),
            CGAL::parameters::get_parameter(cgal_parameters(np), CGAL::internal_np::face_index), who, "face");
  return rows;
}

}  // namespace internal
}  // namespace dlap

#endif
