// Voronoi cells clipped to a polyhedral ball and their covariances (voronoi_covariance.h).
#include "dlap/estimation/voronoi_covariance.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "dlap/support/errors.h"
#include "dlap/support/parallel.h"

namespace dlap {
namespace {

using Vec = Eigen::Vector3d;
using Face = std::vector<Vec>;       // a convex polygon, vertices in order
using Polytope = std::vector<Face>;  // a convex polytope containing the origin, by its faces

// The 20 face normals of the icosahedron: the vertices of a dodecahedron (as in CGAL's
// Sphere_discretization with N = 20).
std::vector<Vec> icosahedron_normals() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0, s = 1.0 / std::sqrt(3.0);
  std::vector<Vec> normals;
  for (double x : {-s, s})
    for (double y : {-s, s})
      for (double z : {-s, s}) normals.emplace_back(x, y, z);
  for (double a : {-s / phi, s / phi})
    for (double b : {-s * phi, s * phi}) {
      normals.emplace_back(0, a, b);
      normals.emplace_back(a, b, 0);
      normals.emplace_back(b, 0, a);
    }
  return normals;
}

// The polygon of `points` (all on the plane of normal n), in angular order around their mean;
// near-duplicates (points of the cut met from both faces of an edge) are dropped.
Face ordered_polygon(std::vector<Vec> points, const Vec& n, double eps) {
  Vec mean = Vec::Zero();
  for (const Vec& p : points) mean += p;
  mean /= double(points.size());
  const Vec u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<std::pair<double, Vec>> by_angle;
  for (const Vec& p : points) by_angle.emplace_back(std::atan2((p - mean).dot(v), (p - mean).dot(u)), p);
  std::sort(by_angle.begin(), by_angle.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Face polygon;
  for (const auto& [angle, p] : by_angle)
    if (polygon.empty() || (p - polygon.back()).norm() > eps) polygon.push_back(p);
  while (polygon.size() > 1 && (polygon.front() - polygon.back()).norm() <= eps) polygon.pop_back();
  return polygon;
}

// Keeps the part of `polytope` where n · x ≤ d (n a unit vector); vertices within eps of the
// plane count as on it.
void clip(Polytope& polytope, const Vec& n, double d, double eps) {
  bool cuts = false;
  for (const Face& face : polytope)
    for (const Vec& x : face) cuts = cuts || n.dot(x) - d > eps;
  if (!cuts) return;
  Polytope kept;
  std::vector<Vec> cap;
  for (const Face& face : polytope) {
    Face out;
    for (std::size_t i = 0; i < face.size(); ++i) {
      const Vec& a = face[i];
      const Vec& b = face[(i + 1) % face.size()];
      const double da = n.dot(a) - d, db = n.dot(b) - d;
      if (da <= eps) out.push_back(a);
      if (std::abs(da) <= eps) cap.push_back(a);
      if ((da < -eps && db > eps) || (da > eps && db < -eps)) {
        const Vec x = a + (b - a) * (da / (da - db));
        out.push_back(x);
        cap.push_back(x);
      }
    }
    if (out.size() >= 3) kept.push_back(std::move(out));
  }
  if (cap.size() >= 3) {
    Face polygon = ordered_polygon(std::move(cap), n, eps);
    if (polygon.size() >= 3) kept.push_back(std::move(polygon));
  }
  polytope = std::move(kept);
}

// The icosahedron of in-radius R around the origin: a cube holding it, clipped by its planes.
Polytope icosahedron(double R) {
  const double a = 2 * R;  // the icosahedron's circumradius is 1.258 R
  const Vec corner[8] = {{-a, -a, -a}, {a, -a, -a}, {a, a, -a}, {-a, a, -a},
                         {-a, -a, a},  {a, -a, a},  {a, a, a},  {-a, a, a}};
  Polytope cube = {{corner[0], corner[3], corner[2], corner[1]}, {corner[4], corner[5], corner[6], corner[7]},
                   {corner[0], corner[1], corner[5], corner[4]}, {corner[2], corner[3], corner[7], corner[6]},
                   {corner[1], corner[2], corner[6], corner[5]}, {corner[0], corner[4], corner[7], corner[3]}};
  for (const Vec& n : icosahedron_normals()) clip(cube, n, R, 1e-12 * R);
  return cube;
}

// ∫ x x^T over the polytope: the tetrahedra from the origin to a fan of each face, each
// ∫ = |det(a, b, c)| / 120 (a a^T + b b^T + c c^T + s s^T) with s = a + b + c.
Covariance_3 covariance_of(const Polytope& polytope) {
  Covariance_3 sum{0, 0, 0, 0, 0, 0};
  for (const Face& face : polytope)
    for (std::size_t i = 1; i + 1 < face.size(); ++i) {
      const Vec &a = face[0], &b = face[i], &c = face[i + 1];
      const double w = std::abs(a.dot(b.cross(c))) / 120.0;
      const Vec s = a + b + c;
      const Vec* v[4] = {&a, &b, &c, &s};
      for (const Vec* x : v) {
        sum[0] += w * (*x)[0] * (*x)[0];
        sum[1] += w * (*x)[0] * (*x)[1];
        sum[2] += w * (*x)[0] * (*x)[2];
        sum[3] += w * (*x)[1] * (*x)[1];
        sum[4] += w * (*x)[1] * (*x)[2];
        sum[5] += w * (*x)[2] * (*x)[2];
      }
    }
  return sum;
}

Covariance_3 clipped_covariance(Polytope cell, const Point_3& p, const std::vector<Point_3>& others, double R) {
  const double reach = 2 * 1.2585 * R;  // bisectors of points farther than twice the circumradius miss it
  for (const Point_3& q : others) {
    const Vec offset(q.x() - p.x(), q.y() - p.y(), q.z() - p.z());
    const double distance = offset.norm();
    if (distance >= reach) continue;
    if (!(distance > 0)) throw Input_error("the Voronoi covariance needs distinct points");
    clip(cell, offset / distance, distance / 2, 1e-12 * R);
  }
  return covariance_of(cell);
}

}  // namespace

Covariance_3 clipped_ball_covariance(const Point_3& p, const std::vector<Point_3>& others, double R) {
  if (!(R > 0) || !std::isfinite(R)) throw Input_error("the Voronoi covariance radius must be positive and finite");
  return clipped_covariance(icosahedron(R), p, others, R);
}

std::vector<Covariance_3> voronoi_covariances(const std::vector<Point_3>& points, double R) {
  if (!(R > 0) || !std::isfinite(R)) throw Input_error("the Voronoi covariance radius must be positive and finite");
  using Vertex_base = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, Kernel>;
  using Data_structure = CGAL::Triangulation_data_structure_3<Vertex_base>;
  using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Data_structure>;
  std::vector<std::pair<Point_3, std::size_t>> indexed;
  indexed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) indexed.emplace_back(points[i], i);
  const Delaunay delaunay(indexed.begin(), indexed.end());
  if (delaunay.number_of_vertices() != points.size())
    throw Input_error("the Voronoi covariance needs distinct points");

  // Each point's Delaunay neighbours, in index order (the clipping order sets the last bits).
  std::vector<std::vector<std::size_t>> neighbours(points.size());
  for (auto e = delaunay.finite_edges_begin(); e != delaunay.finite_edges_end(); ++e) {
    const std::size_t a = e->first->vertex(e->second)->info(), b = e->first->vertex(e->third)->info();
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  }
  const Polytope ball = icosahedron(R);
  std::vector<Covariance_3> covariances(points.size());
  internal::parallel_for_ranges(points.size(), 256, [&](std::size_t begin, std::size_t end) {
    std::vector<Point_3> others;
    for (std::size_t i = begin; i < end; ++i) {
      std::sort(neighbours[i].begin(), neighbours[i].end());
      others.clear();
      for (std::size_t j : neighbours[i]) others.push_back(points[j]);
      covariances[i] = clipped_covariance(ball, points[i], others, R);
    }
  });
  return covariances;
}

}  // namespace dlap
