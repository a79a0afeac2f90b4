// CGAL's heat method and exact polyhedral geodesics for dlap (include/dlap/applications/geodesics.h).
// Kept in one translation unit: Heat_method_3 and Surface_mesh_shortest_path are heavy to compile.
#include "dlap/applications/geodesics.h"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <limits>
#include <string>

namespace dlap {

namespace {

void check_triangle_mesh(const Surface_mesh& mesh, const char* who) {
  if (mesh.is_empty() || mesh.number_of_faces() == 0) throw Input_error(std::string(who) + ": the mesh is empty");
  if (mesh.has_garbage()) throw Input_error(std::string(who) + ": the mesh has removed elements (collect_garbage() first)");
  if (!CGAL::is_triangle_mesh(mesh)) throw Input_error(std::string(who) + ": the mesh is not a triangle mesh (see triangulated_copy)");
}

void check_sources(const Surface_mesh& mesh, const std::vector<Vertex_index>& sources, const char* who) {
  if (sources.empty()) throw Input_error(std::string(who) + ": no source vertex");
  for (Vertex_index v : sources)
    if (std::size_t(v) >= mesh.number_of_vertices() || mesh.is_removed(v))
      throw Input_error(std::string(who) + ": the source is not a vertex of the mesh");
}

// A writable property map Vertex_index -> double into a vector (entry i for vertex i).
struct Distance_writer {
  using key_type = Vertex_index;
  using value_type = double;
  using reference = double;
  using category = boost::writable_property_map_tag;
  std::vector<double>* out;
};
void put(const Distance_writer& w, Vertex_index v, double value) { (*w.out)[std::size_t(v)] = value; }

}  // namespace

Surface_mesh triangulated_copy(const Surface_mesh& polygon_mesh) {
  if (polygon_mesh.is_empty()) throw Input_error("triangulated_copy: the mesh is empty");
  if (polygon_mesh.has_garbage()) throw Input_error("triangulated_copy: the mesh has removed elements");
  Surface_mesh copy;
  copy.reserve(polygon_mesh.number_of_vertices(), polygon_mesh.number_of_edges() + polygon_mesh.number_of_faces(),
               2 * polygon_mesh.number_of_faces());
  for (Vertex_index v : polygon_mesh.vertices()) copy.add_vertex(polygon_mesh.point(v));
  std::vector<Vertex_index> face;
  for (Surface_mesh::Face_index f : polygon_mesh.faces()) {
    face.clear();
    for (Vertex_index v : CGAL::vertices_around_face(polygon_mesh.halfedge(f), polygon_mesh)) face.push_back(Vertex_index(std::size_t(v)));
    if (copy.add_face(face) == Surface_mesh::null_face()) throw Input_error("triangulated_copy: the mesh is not a manifold polygon mesh");
  }
  if (!CGAL::Polygon_mesh_processing::triangulate_faces(copy)) throw Error("triangulated_copy: a face could not be triangulated");
  return copy;
}

struct internal::Heat_method_solver::Impl {
  using Direct = CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Surface_mesh, CGAL::Heat_method_3::Direct>;
  using Idt = CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Surface_mesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;
  const Surface_mesh& mesh;
  Heat_method_mode mode;
  std::unique_ptr<Direct> direct;
  std::unique_ptr<Idt> idt;

  Impl(const Surface_mesh& m, Heat_method_mode md) : mesh(m), mode(md) {
    if (mode == Heat_method_mode::direct)
      direct = std::make_unique<Direct>(mesh);
    else
      idt = std::make_unique<Idt>(mesh);
  }

  template <class Solver>
  std::vector<double> run(Solver& solver, const std::vector<Vertex_index>& sources) {
    solver.clear_sources();
    for (Vertex_index v : sources) solver.add_source(v);
    std::vector<double> d(mesh.number_of_vertices(), std::numeric_limits<double>::quiet_NaN());
    // Distances go through a vertex property map of the mesh's index.
    solver.estimate_geodesic_distances(Distance_writer{&d});
    return d;
  }
};

internal::Heat_method_solver::Heat_method_solver(const Surface_mesh& triangle_mesh, Heat_method_mode mode) {
  // No removed elements: CGAL's heat method sizes its matrices by num_vertices(), which counts
  // removed vertices too (their rows would stay empty); Heat_method_distances runs on a copy.
  check_triangle_mesh(triangle_mesh, "heat method");
  impl_ = std::make_unique<Impl>(triangle_mesh, mode);
}
internal::Heat_method_solver::~Heat_method_solver() = default;
internal::Heat_method_solver::Heat_method_solver(Heat_method_solver&&) noexcept = default;
internal::Heat_method_solver& internal::Heat_method_solver::operator=(Heat_method_solver&&) noexcept = default;

Heat_method_mode internal::Heat_method_solver::mode() const { return impl_->mode; }

std::vector<double> internal::Heat_method_solver::distances(const std::vector<Vertex_index>& sources) {
  check_sources(impl_->mesh, sources, "heat method");
  return impl_->direct ? impl_->run(*impl_->direct, sources) : impl_->run(*impl_->idt, sources);
}

std::vector<double> internal::exact_geodesic_distances(const Surface_mesh& triangle_mesh, Vertex_index source,
                                                       std::size_t max_vertices) {
  check_triangle_mesh(triangle_mesh, "exact geodesics");
  check_sources(triangle_mesh, {source}, "exact geodesics");
  if (triangle_mesh.number_of_vertices() > max_vertices)
    throw Input_error("exact geodesics: " + std::to_string(triangle_mesh.number_of_vertices()) +
                      " vertices; the exact method is quadratic in the worst case and is limited to " +
                      std::to_string(max_vertices) + " (use the heat method)");
  using Traits = CGAL::Surface_mesh_shortest_path_traits<Kernel, Surface_mesh>;
  CGAL::Surface_mesh_shortest_path<Traits> paths(triangle_mesh);
  paths.add_source_point(source);
  paths.build_sequence_tree();
  std::vector<double> d(triangle_mesh.number_of_vertices());
  for (Vertex_index v : triangle_mesh.vertices()) d[std::size_t(v)] = paths.shortest_distance_to_source_points(v).first;
  return d;
}

}  // namespace dlap
