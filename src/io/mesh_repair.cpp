// The repair steps of read_closed_mesh(): from a polygon soup to a closed, outward-oriented
// triangle mesh without zero-area faces.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/boost/graph/helpers.h>

#include "dlap/support/errors.h"
#include "mesh_input_internal.h"

namespace dlap {
namespace internal {
namespace mesh_input {
namespace PMP = CGAL::Polygon_mesh_processing;

using Halfedge = Surface_mesh::Halfedge_index;

std::array<Vertex, 3> face_vertices(const Surface_mesh& mesh, Face f) {
  std::array<Vertex, 3> v{};
  int i = 0;
  for (Vertex u : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
    if (i < 3) v[i] = u;
    ++i;
  }
  return v;
}

double signed_volume(const Surface_mesh& mesh) {
  double volume = 0;
  const Point_3 o = CGAL::ORIGIN;
  for (Face f : mesh.faces()) {
    const auto v = face_vertices(mesh, f);
    volume += CGAL::volume(o, mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]));
  }
  return volume;
}

std::size_t count_degenerate_faces(const Surface_mesh& mesh) {
  std::size_t n = 0;
  for (Face f : mesh.faces()) {
    const auto v = face_vertices(mesh, f);
    if (CGAL::collinear(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]))) ++n;
  }
  return n;
}

void repair_polygon_soup(const std::string& path, Polygon_soup& soup) {
  // Weld duplicated points, drop degenerate and duplicated polygons and isolated points.
  PMP::repair_polygon_soup(soup.points, soup.polygons);
  if (soup.polygons.empty()) fail(path, "empty mesh (every polygon is degenerate)");
  // Orient the polygons consistently; false when non-manifold edges or vertices had to be split.
  if (!PMP::orient_polygon_soup(soup.points, soup.polygons))
    fail(path, "the polygons cannot be oriented consistently (non-manifold edges or vertices)");
  if (!PMP::is_polygon_soup_a_polygon_mesh(soup.polygons)) fail(path, "the polygons do not form a 2-manifold surface");
  triangulate_large_polygons(path, soup.points, soup.polygons);
  if (!PMP::is_polygon_soup_a_polygon_mesh(soup.polygons)) fail(path, "the polygons do not form a 2-manifold surface");
}

// ------------------------------------------------------------------ seams
namespace {

std::size_t count_border_edges(const Surface_mesh& mesh) {
  std::size_t n = 0;
  for (Halfedge h : mesh.halfedges())
    if (mesh.is_border(h)) ++n;
  return n;
}

/// The border loops of the mesh, each as its vertices in the order of the border halfedges.
std::vector<std::vector<Vertex>> border_loops(const Surface_mesh& mesh) {
  std::vector<std::vector<Vertex>> loops;
  std::vector<bool> seen(mesh.number_of_halfedges(), false);
  for (Halfedge h : mesh.halfedges()) {
    if (!mesh.is_border(h) || seen[std::size_t(h)]) continue;
    std::vector<Vertex> loop;
    Halfedge g = h;
    do {
      seen[std::size_t(g)] = true;
      loop.push_back(mesh.source(g));
      g = mesh.next(g);
    } while (g != h && loop.size() <= mesh.number_of_halfedges());
    loops.push_back(std::move(loop));
  }
  return loops;
}

double distance(const Surface_mesh& mesh, Vertex a, Vertex b) {
  return std::sqrt(CGAL::squared_distance(mesh.point(a), mesh.point(b)));
}

/// Largest distance from a vertex of `a` to the nearest vertex of `b`.
double directed_hausdorff(const Surface_mesh& mesh, const std::vector<Vertex>& a, const std::vector<Vertex>& b) {
  double worst = 0;
  for (Vertex u : a) {
    double best = std::numeric_limits<double>::infinity();
    for (Vertex v : b) best = std::min(best, distance(mesh, u, v));
    worst = std::max(worst, best);
  }
  return worst;
}

double mean_edge_length(const Surface_mesh& mesh, const std::vector<Vertex>& loop) {
  double sum = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) sum += distance(mesh, loop[i], loop[(i + 1) % loop.size()]);
  return sum / double(loop.size());
}

Vector_3 vector_area(const Surface_mesh& mesh, const std::vector<Vertex>& loop) {
  Vector_3 a(0, 0, 0);
  const Point_3& o = mesh.point(loop[0]);
  for (std::size_t i = 1; i + 1 < loop.size(); ++i)
    a = a + CGAL::cross_product(mesh.point(loop[i]) - o, mesh.point(loop[i + 1]) - o);
  return a;
}

/// The loop after p that runs along loop p in the opposite direction (every vertex of each
/// within one mean edge length of the other), the closest such; loops.size() if none.
std::size_t seam_partner(const Surface_mesh& mesh, const std::vector<std::vector<Vertex>>& loops,
                         const std::vector<bool>& used, std::size_t p) {
  std::size_t partner = loops.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t q = p + 1; q < loops.size(); ++q) {
    if (used[q] || loops[q].size() < 3) continue;
    const double h = std::max(directed_hausdorff(mesh, loops[p], loops[q]), directed_hausdorff(mesh, loops[q], loops[p]));
    const double tolerance = std::min(mean_edge_length(mesh, loops[p]), mean_edge_length(mesh, loops[q]));
    if (h <= tolerance && h < best && vector_area(mesh, loops[p]) * vector_area(mesh, loops[q]) < 0) {
      best = h;
      partner = q;
    }
  }
  return partner;
}

/// Joins loop a to loop `partner` by a strip of triangles, taking the shorter diagonal at each
/// step; false if a triangle could not be added (the mesh would become non-manifold).
bool zip_loops(Surface_mesh& mesh, const std::vector<Vertex>& a, const std::vector<Vertex>& partner) {
  // b: the partner loop reversed, so that it runs along a, starting at the vertex nearest a[0].
  std::vector<Vertex> b(partner.rbegin(), partner.rend());
  std::size_t shift = 0;
  for (std::size_t j = 1; j < b.size(); ++j)
    if (distance(mesh, a[0], b[j]) < distance(mesh, a[0], b[shift])) shift = j;
  std::rotate(b.begin(), b.begin() + std::ptrdiff_t(shift), b.end());
  const std::size_t na = a.size(), nb = b.size();
  std::size_t i = 0, j = 0;
  bool ok = true;
  while (ok && (i < na || j < nb)) {
    const Vertex ai = a[i % na], ai1 = a[(i + 1) % na], bj = b[j % nb], bj1 = b[(j + 1) % nb];
    const bool advance_a = j == nb || (i < na && distance(mesh, ai1, bj) <= distance(mesh, ai, bj1));
    // (a_i, a_i+1, b_j) uses the border halfedge a_i -> a_i+1; (b_j+1, b_j, a_i) uses b_j+1 -> b_j.
    const Face f = advance_a ? mesh.add_face(ai, ai1, bj) : mesh.add_face(bj1, bj, ai);
    ok = f != Surface_mesh::null_face();
    (advance_a ? i : j) += 1;
  }
  return ok;
}

/// Closes seams: two border loops that run along the same curve in opposite directions are
/// zipped together. This happens to swept tubes whose end ring is rotated with respect to the
/// start ring (tref.off). Loops without such a partner are left alone. Returns the number of
/// seams closed.
std::size_t bridge_seams(Surface_mesh& mesh) {
  const std::vector<std::vector<Vertex>> loops = border_loops(mesh);
  std::vector<bool> used(loops.size(), false);
  std::size_t bridged = 0;
  for (std::size_t p = 0; p < loops.size(); ++p) {
    if (used[p] || loops[p].size() < 3) continue;
    const std::size_t partner = seam_partner(mesh, loops, used, p);
    if (partner == loops.size()) continue;
    const bool zipped = zip_loops(mesh, loops[p], loops[partner]);
    used[p] = used[partner] = true;
    if (zipped) ++bridged;
  }
  return bridged;
}

/// True when (a0, a1, a2) is not a cyclic rotation of (b0, b1, b2).
bool flipped(const std::array<Vertex, 3>& a, const std::array<Vertex, 3>& b) {
  for (int r = 0; r < 3; ++r)
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return false;
  return true;
}

}  // namespace

void close_borders(const std::string& path, Surface_mesh& mesh, Mesh_repair_report& report) {
  const std::size_t border_edges = count_border_edges(mesh);
  if (border_edges == 0) return;
  report.bridged_seams = bridge_seams(mesh);
  if (count_border_edges(mesh) > 0)
    fail(path, "mesh is not closed (" + std::to_string(border_edges) + " border edges)");
}

void remove_degenerate_faces(const std::string& path, Surface_mesh& mesh, Mesh_repair_report& report) {
  // Zero-area triangles (three collinear vertices) have no normal, and CGAL's inside test
  // (Side_of_triangle_mesh) loops forever on a point lying on one (fuzzing found it): remove
  // them (PMP::remove_degenerate_faces, edge collapses and flips) or reject the mesh.
  const std::size_t degenerate = count_degenerate_faces(mesh);
  if (degenerate == 0) return;
  const bool removed = PMP::remove_degenerate_faces(mesh);
  if (mesh.has_garbage()) mesh.collect_garbage();
  if (!removed || mesh.is_empty() || count_degenerate_faces(mesh) > 0 || !CGAL::is_triangle_mesh(mesh) ||
      count_border_edges(mesh) > 0)
    fail(path, std::to_string(degenerate) +
                   " degenerate faces (three collinear vertices, no area) that cannot be removed without opening "
                   "the mesh");
  report.removed_degenerate_faces = degenerate;
}

void orient_outward(const std::string& path, Surface_mesh& mesh, Mesh_repair_report& report) {
  // One component: a negative volume means inward. Several components:
  // orient_to_bound_a_volume also handles nested ones (cavities face inward).
  auto component = mesh.add_property_map<Face, std::size_t>("f:dlap_component", 0).first;
  const std::size_t n_components = PMP::connected_components(mesh, component);
  mesh.remove_property_map(component);
  if (n_components == 1) {
    const double v = signed_volume(mesh);
    if (!std::isfinite(v)) {
      double largest = 0;
      for (auto vertex : mesh.vertices())
        for (int a = 0; a < 3; ++a) largest = std::max(largest, std::abs(mesh.point(vertex)[a]));
      fail(path, "coordinates up to " + number_text(largest) +
                     " are too large: the enclosed volume overflows double precision; rescale the mesh");
    }
    if (!(std::abs(v) > 0)) fail(path, "the mesh bounds no volume (volume " + number_text(v) + ")");
    if (v < 0) {
      PMP::reverse_face_orientations(mesh);
      report.reoriented = true;
    }
    return;
  }
  std::vector<std::array<Vertex, 3>> before;
  before.reserve(mesh.number_of_faces());
  for (Face f : mesh.faces()) before.push_back(face_vertices(mesh, f));
  PMP::orient_to_bound_a_volume(mesh);
  std::size_t i = 0;
  for (Face f : mesh.faces())
    if (flipped(before[i++], face_vertices(mesh, f))) report.reoriented = true;
}

}  // namespace mesh_input
}  // namespace internal
}  // namespace dlap
