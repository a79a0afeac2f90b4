// Polygons of 5 or more vertices. CGAL's triangulate_faces triangulates such a face by a
// constrained Delaunay triangulation of the face projected on its plane, and crashes (fuzzing
// found it; an assertion without NDEBUG) when the projected polygon is not simple: crossing
// constraints create vertices it cannot map back. Here the polygon is projected along the
// dominant axis of its Newell normal and triangulated by a CDT that refuses crossing
// constraints; a polygon that is not simple in that projection is rejected. Quadrilaterals are
// left to triangulate_faces (a diagonal split).
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "mesh_input_internal.h"

namespace dlap {
namespace internal {
namespace mesh_input {
namespace {

struct Cdt_vertex_info {
  std::size_t index = std::numeric_limits<std::size_t>::max();  // in the polygon
};
struct Cdt_face_info {
  int nesting = -1;  // constrained edges crossed from the infinite face; -1 not reached yet
};
using Cdt_vb = CGAL::Triangulation_vertex_base_with_info_2<Cdt_vertex_info, Kernel>;
using Cdt_fb = CGAL::Constrained_triangulation_face_base_2<Kernel, CGAL::Triangulation_face_base_with_info_2<Cdt_face_info, Kernel>>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<Cdt_vb, Cdt_fb>,
                                                       CGAL::No_constraint_intersection_tag>;

/// The axis (0, 1, 2) of the largest component of the Newell normal of the polygon; -1 when
/// the normal is zero or not finite (no area).
int dominant_normal_axis(const std::vector<Point_3>& points, const std::vector<std::size_t>& poly) {
  const std::size_t k = poly.size();
  double n[3] = {0, 0, 0};
  for (std::size_t i = 0; i < k; ++i) {
    const Point_3& p = points[poly[i]];
    const Point_3& q = points[poly[(i + 1) % k]];
    n[0] += (p.y() - q.y()) * (p.z() + q.z());
    n[1] += (p.z() - q.z()) * (p.x() + q.x());
    n[2] += (p.x() - q.x()) * (p.y() + q.y());
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(n[a]) > std::abs(n[axis])) axis = a;
  if (!(std::abs(n[axis]) > 0) || !std::isfinite(n[axis])) return -1;
  return axis;
}

/// Inserts the polygon, projected along `axis`, with its edges as constraints; false when two
/// vertices project to one point, edges cross, or a vertex lies on another edge.
bool insert_polygon(Cdt& cdt, const std::vector<Point_3>& points, const std::vector<std::size_t>& poly, int axis) {
  const std::size_t k = poly.size();
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  std::vector<Cdt::Vertex_handle> handles(k);
  for (std::size_t i = 0; i < k; ++i) {
    const Point_3& p = points[poly[i]];
    handles[i] = cdt.insert(Kernel::Point_2(p[u], p[v]));
    if (handles[i]->info().index != std::numeric_limits<std::size_t>::max()) return false;  // two vertices project to one point
    handles[i]->info().index = i;
  }
  try {
    for (std::size_t i = 0; i < k; ++i) cdt.insert_constraint(handles[i], handles[(i + 1) % k]);
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    return false;
  }
  std::size_t constrained = 0;
  for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) constrained += cdt.is_constrained(*e);
  return constrained == k;  // more: a vertex lies on another edge and split it
}

/// Nesting level of each face: the fewest constrained edges crossed from the infinite face
/// (0-1 breadth-first search); odd levels are inside.
void mark_nesting_levels(Cdt& cdt) {
  std::deque<Cdt::Face_handle> queue{cdt.infinite_face()};
  cdt.infinite_face()->info().nesting = 0;
  while (!queue.empty()) {
    const Cdt::Face_handle f = queue.front();
    queue.pop_front();
    for (int i = 0; i < 3; ++i) {
      const Cdt::Face_handle g = f->neighbor(i);
      const bool crossing = cdt.is_constrained({f, i});
      const int level = f->info().nesting + (crossing ? 1 : 0);
      if (g->info().nesting >= 0 && g->info().nesting <= level) continue;
      g->info().nesting = level;
      if (crossing)
        queue.push_back(g);
      else
        queue.push_front(g);
    }
  }
}

/// Triangles (indices into `poly`) of the simple polygon `poly`, oriented like it; false if the
/// polygon is not simple in the projection, or has no area.
bool triangulate_polygon(const std::vector<Point_3>& points, const std::vector<std::size_t>& poly,
                         std::vector<std::array<std::size_t, 3>>& triangles) {
  const std::size_t k = poly.size();
  const int axis = dominant_normal_axis(points, poly);
  if (axis < 0) return false;
  Cdt cdt;
  if (!insert_polygon(cdt, points, poly, axis)) return false;
  mark_nesting_levels(cdt);
  triangles.clear();
  int orientation = 0;  // +1: the polygon runs like the counter-clockwise faces of the CDT
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().nesting % 2 != 1) continue;
    if (f->info().nesting != 1) return false;
    std::array<std::size_t, 3> t{f->vertex(0)->info().index, f->vertex(1)->info().index, f->vertex(2)->info().index};
    for (int i = 0; i < 3 && orientation == 0; ++i)
      if (cdt.is_constrained({f, i})) {
        const std::size_t a = f->vertex(Cdt::ccw(i))->info().index, b = f->vertex(Cdt::cw(i))->info().index;
        orientation = b == (a + 1) % k ? 1 : -1;
      }
    triangles.push_back(t);
  }
  if (triangles.size() != k - 2 || orientation == 0) return false;
  for (auto& t : triangles) {
    if (orientation < 0) std::swap(t[1], t[2]);
    for (std::size_t& i : t) i = poly[i];
  }
  return true;
}

}  // namespace

void triangulate_large_polygons(const std::string& path, const std::vector<Point_3>& points,
                                std::vector<std::vector<std::size_t>>& polygons) {
  if (std::none_of(polygons.begin(), polygons.end(), [](const auto& p) { return p.size() >= 5; })) return;
  std::vector<std::vector<std::size_t>> out;
  out.reserve(polygons.size());
  std::vector<std::array<std::size_t, 3>> triangles;
  for (std::size_t k = 0; k < polygons.size(); ++k) {
    if (polygons[k].size() < 5) {
      out.push_back(std::move(polygons[k]));
      continue;
    }
    if (!triangulate_polygon(points, polygons[k], triangles))
      fail(path, "polygon " + std::to_string(k) + " (" + std::to_string(polygons[k].size()) +
                     " vertices) cannot be triangulated: seen along its normal it is not a simple polygon (its edges "
                     "cross or touch, or it has no area)");
    for (const auto& t : triangles) out.push_back({t[0], t[1], t[2]});
  }
  polygons = std::move(out);
}

}  // namespace mesh_input
}  // namespace internal
}  // namespace dlap
