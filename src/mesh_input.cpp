// Closed meshes in (see include/dlap/mesh_input.h and doc/input_formats.md).
#include "dlap/mesh_input.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include "dlap/errors.h"

namespace dlap {
namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw Input_error(path + ": " + problem);
}

using Face = Surface_mesh::Face_index;
using Vertex = Surface_mesh::Vertex_index;

std::array<Vertex, 3> face_vertices(const Surface_mesh& m, Face f) {
  std::array<Vertex, 3> v{};
  int i = 0;
  for (Vertex u : CGAL::vertices_around_face(m.halfedge(f), m)) {
    if (i < 3) v[i] = u;
    ++i;
  }
  return v;
}

/// True when (a0, a1, a2) is not a cyclic rotation of (b0, b1, b2).
bool flipped(const std::array<Vertex, 3>& a, const std::array<Vertex, 3>& b) {
  for (int r = 0; r < 3; ++r)
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return false;
  return true;
}

/// Signed volume of the faces of component `c` (divergence theorem, relative to the origin).
std::vector<double> component_volumes(const Surface_mesh& m, const Surface_mesh::Property_map<Face, std::size_t>& comp,
                                      std::size_t n) {
  std::vector<double> vol(n, 0.0);
  const Point_3 o = CGAL::ORIGIN;
  for (Face f : m.faces()) {
    const auto v = face_vertices(m, f);
    vol[comp[f]] += CGAL::volume(o, m.point(v[0]), m.point(v[1]), m.point(v[2]));
  }
  return vol;
}

using Halfedge = Surface_mesh::Halfedge_index;

std::size_t count_border_edges(const Surface_mesh& m) {
  std::size_t n = 0;
  for (Halfedge h : m.halfedges())
    if (m.is_border(h)) ++n;
  return n;
}

/// The border loops of m, each as its vertices in the order of the border halfedges.
std::vector<std::vector<Vertex>> border_loops(const Surface_mesh& m) {
  std::vector<std::vector<Vertex>> loops;
  std::vector<bool> seen(m.number_of_halfedges(), false);
  for (Halfedge h : m.halfedges()) {
    if (!m.is_border(h) || seen[std::size_t(h)]) continue;
    std::vector<Vertex> loop;
    Halfedge g = h;
    do {
      seen[std::size_t(g)] = true;
      loop.push_back(m.source(g));
      g = m.next(g);
    } while (g != h && loop.size() <= m.number_of_halfedges());
    loops.push_back(std::move(loop));
  }
  return loops;
}

double dist(const Surface_mesh& m, Vertex a, Vertex b) { return std::sqrt(CGAL::squared_distance(m.point(a), m.point(b))); }

/// Largest distance from a vertex of `a` to the nearest vertex of `b`.
double directed_hausdorff(const Surface_mesh& m, const std::vector<Vertex>& a, const std::vector<Vertex>& b) {
  double worst = 0;
  for (Vertex u : a) {
    double best = std::numeric_limits<double>::infinity();
    for (Vertex v : b) best = std::min(best, dist(m, u, v));
    worst = std::max(worst, best);
  }
  return worst;
}

double mean_edge_length(const Surface_mesh& m, const std::vector<Vertex>& loop) {
  double sum = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) sum += dist(m, loop[i], loop[(i + 1) % loop.size()]);
  return sum / double(loop.size());
}

Vector_3 vector_area(const Surface_mesh& m, const std::vector<Vertex>& loop) {
  Vector_3 a(0, 0, 0);
  const Point_3& o = m.point(loop[0]);
  for (std::size_t i = 1; i + 1 < loop.size(); ++i)
    a = a + CGAL::cross_product(m.point(loop[i]) - o, m.point(loop[i + 1]) - o);
  return a;
}

/// Closes seams: two border loops that run along the same curve in opposite directions (each
/// vertex of one within one mean edge length of the other) are joined by a strip of
/// triangles, zipping the loops with the shorter diagonal at each step. This happens to swept
/// tubes whose end ring is rotated with respect to the start ring (tref.off). Loops without
/// such a partner are left alone. Returns the number of seams closed.
std::size_t bridge_seams(Surface_mesh& m) {
  std::vector<std::vector<Vertex>> loops = border_loops(m);
  std::vector<bool> used(loops.size(), false);
  std::size_t bridged = 0;
  for (std::size_t p = 0; p < loops.size(); ++p) {
    if (used[p] || loops[p].size() < 3) continue;
    std::size_t partner = loops.size();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t q = p + 1; q < loops.size(); ++q) {
      if (used[q] || loops[q].size() < 3) continue;
      const double h = std::max(directed_hausdorff(m, loops[p], loops[q]), directed_hausdorff(m, loops[q], loops[p]));
      const double tolerance = std::min(mean_edge_length(m, loops[p]), mean_edge_length(m, loops[q]));
      if (h <= tolerance && h < best && vector_area(m, loops[p]) * vector_area(m, loops[q]) < 0) {
        best = h;
        partner = q;
      }
    }
    if (partner == loops.size()) continue;
    const std::vector<Vertex>& a = loops[p];
    // b: the partner loop reversed, so that it runs along a.
    std::vector<Vertex> b(loops[partner].rbegin(), loops[partner].rend());
    std::size_t shift = 0;
    for (std::size_t j = 1; j < b.size(); ++j)
      if (dist(m, a[0], b[j]) < dist(m, a[0], b[shift])) shift = j;
    std::rotate(b.begin(), b.begin() + std::ptrdiff_t(shift), b.end());
    const std::size_t na = a.size(), nb = b.size();
    std::size_t i = 0, j = 0;
    bool ok = true;
    while (ok && (i < na || j < nb)) {
      const Vertex ai = a[i % na], ai1 = a[(i + 1) % na], bj = b[j % nb], bj1 = b[(j + 1) % nb];
      const bool advance_a = j == nb || (i < na && dist(m, ai1, bj) <= dist(m, ai, bj1));
      // (a_i, a_i+1, b_j) uses the border halfedge a_i -> a_i+1; (b_j+1, b_j, a_i) uses b_j+1 -> b_j.
      const Face f = advance_a ? m.add_face(ai, ai1, bj) : m.add_face(bj1, bj, ai);
      ok = f != Surface_mesh::null_face();
      (advance_a ? i : j) += 1;
    }
    used[p] = used[partner] = true;
    if (ok) ++bridged;
  }
  return bridged;
}

}  // namespace

Surface_mesh read_closed_mesh(const std::string& path, Mesh_repair_report* report) {
  {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) fail(path, "cannot open: no such file");
    if (!std::filesystem::is_regular_file(path, ec)) fail(path, "cannot open: not a regular file");
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail(path, "cannot open for reading");
    if (probe.peek() == std::char_traits<char>::eof()) fail(path, "empty file");
  }

  std::vector<Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons);
  } catch (const std::exception& e) {
    fail(path, std::string("cannot read the mesh (") + e.what() + ")");
  }
  if (!ok) fail(path, "cannot read the mesh (not .off, .ply or .obj, or malformed: bad syntax, bad indices, or non-numeric coordinates such as nan or inf)");
  Mesh_repair_report rep;
  rep.input_points = points.size();
  rep.input_polygons = polygons.size();
  if (points.empty() || polygons.empty()) fail(path, "empty mesh (no points or no polygons)");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point_3& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      fail(path, "point " + std::to_string(i) + " has a non-finite coordinate");
  }
  for (std::size_t k = 0; k < polygons.size(); ++k)
    for (std::size_t i : polygons[k])
      if (i >= points.size())
        fail(path, "polygon " + std::to_string(k) + " refers to point " + std::to_string(i) + " of " +
                       std::to_string(points.size()));

  // Weld duplicated points, drop degenerate and duplicated polygons and isolated points.
  PMP::repair_polygon_soup(points, polygons);
  if (polygons.empty()) fail(path, "empty mesh (every polygon is degenerate)");
  // Orient the polygons consistently; false when non-manifold edges or vertices had to be split.
  if (!PMP::orient_polygon_soup(points, polygons))
    fail(path, "the polygons cannot be oriented consistently (non-manifold edges or vertices)");
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    fail(path, "the polygons do not form a 2-manifold surface");

  Surface_mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (!PMP::triangulate_faces(mesh)) fail(path, "some faces could not be triangulated");

  const std::size_t border_edges = count_border_edges(mesh);
  if (border_edges > 0) {
    rep.bridged_seams = bridge_seams(mesh);
    if (count_border_edges(mesh) > 0)
      fail(path, "mesh is not closed (" + std::to_string(border_edges) + " border edges)");
  }

  // Outward orientation. One component: a negative volume means inward. Several components:
  // orient_to_bound_a_volume also handles nested ones (cavities face inward).
  auto comp = mesh.add_property_map<Face, std::size_t>("f:dlap_component", 0).first;
  const std::size_t n_components = PMP::connected_components(mesh, comp);
  if (n_components == 1) {
    const double v = component_volumes(mesh, comp, 1)[0];
    if (!(std::abs(v) > 0) || !std::isfinite(v)) fail(path, "the mesh bounds no volume (volume " + std::to_string(v) + ")");
    if (v < 0) {
      PMP::reverse_face_orientations(mesh);
      rep.reoriented = true;
    }
  } else {
    std::vector<std::array<Vertex, 3>> before;
    before.reserve(mesh.number_of_faces());
    for (Face f : mesh.faces()) before.push_back(face_vertices(mesh, f));
    PMP::orient_to_bound_a_volume(mesh);
    std::size_t i = 0;
    for (Face f : mesh.faces())
      if (flipped(before[i++], face_vertices(mesh, f))) rep.reoriented = true;
  }
  mesh.remove_property_map(comp);

  rep.output_vertices = mesh.number_of_vertices();
  rep.output_faces = mesh.number_of_faces();
  if (report) *report = rep;
  return mesh;
}

// ------------------------------------------------------------------ Mesh_shape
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
    if (mesh.number_of_faces() == 0) throw Input_error("Mesh_shape: the mesh is empty");
    if (mesh.has_garbage()) mesh.collect_garbage();
    if (!CGAL::is_triangle_mesh(mesh)) throw Input_error("Mesh_shape: the mesh is not a triangle mesh");
    if (!CGAL::is_closed(mesh)) throw Input_error("Mesh_shape: the mesh is not closed");
    box.min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    box.max = -box.min;
    for (Vertex v : mesh.vertices()) {
      const Point_3& p = mesh.point(v);
      const Eigen::Vector3d q(p.x(), p.y(), p.z());
      if (!q.allFinite()) throw Input_error("Mesh_shape: a vertex has a non-finite coordinate");
      box.min = box.min.cwiseMin(q);
      box.max = box.max.cwiseMax(q);
    }
    double volume = 0;
    const Point_3 o = CGAL::ORIGIN;
    for (Face f : mesh.faces()) {
      const auto v = face_vertices(mesh, f);
      volume += CGAL::volume(o, mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]));
    }
    if (!(volume > 0))
      throw Input_error("Mesh_shape: the mesh is inward oriented or bounds no volume (signed volume " +
                        std::to_string(volume) + "); read_closed_mesh() orients it outward");
    face_normals.resize(mesh.number_of_faces());
    for (Face f : mesh.faces()) {
      const Vector_3 n = PMP::compute_face_normal(f, mesh);
      face_normals[std::size_t(f)] = Eigen::Vector3d(n.x(), n.y(), n.z());
    }
    // Everything the const queries need is built here, so that they never build lazily.
    tree.insert(faces(mesh).first, faces(mesh).second, mesh);
    tree.build();
    tree.accelerate_distance_queries();
    side = std::make_unique<Side>(tree);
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
