// Tests of geodesics.h: CGAL's heat method (direct and intrinsic Delaunay) and exact
// polyhedral geodesics on the triangulated digital surface, Γ and Γ^P of the unit sphere,
// against the great-circle distance.
#include "dlap/applications/geodesics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "dlap/volume/digitization.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/shapes/implicit_shapes.h"

namespace {

using namespace dlap;

Eigen::Vector3d position(const Surface_mesh& mesh, Vertex_index v) {
  const Point_3& p = mesh.point(v);
  return Eigen::Vector3d(p.x(), p.y(), p.z());
}

// Great-circle distances from the direction of `source` to the direction of every vertex.
std::vector<double> great_circle_distances(const Surface_mesh& mesh, Vertex_index source) {
  std::vector<double> d(mesh.number_of_vertices());
  for (Vertex_index v : mesh.vertices()) d[std::size_t(v)] = great_circle_distance(position(mesh, v), position(mesh, source));
  return d;
}

// Distances into a vector through CGAL::make_property_map (entry size_t(v) for vertex v).
std::vector<double> heat_distances(const Surface_mesh& mesh, Vertex_index source,
                                   Heat_method_mode mode = Heat_method_mode::direct) {
  std::vector<double> d(mesh.number_of_vertices(), std::nan(""));
  heat_method_distances(mesh, source, CGAL::make_property_map(d), parameters::heat_method_mode(mode));
  return d;
}
std::vector<double> exact_distances(const Surface_mesh& mesh, Vertex_index source) {
  std::vector<double> d(mesh.number_of_vertices(), std::nan(""));
  exact_geodesic_distances(mesh, source, CGAL::make_property_map(d));
  return d;
}

struct Sphere_meshes {
  Digital_surface surface;
  Surface_mesh digital, gamma, gamma_p;
  explicit Sphere_meshes(double h) : surface(Digital_surface(gauss_digitize(Sphere_shape(), h))) {
    const Sphere_shape sphere;
    digital = triangulated_copy(surface.mesh());
    gamma = make_dual_triangulation(surface);
    gamma_p = make_projected_dual_triangulation(surface, [&](const Point_3& p) {
      const Eigen::Vector3d q = sphere.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
      return Point_3(q[0], q[1], q[2]);
    });
  }
};

// The mean edge length of a mesh: the heat method's distances are within about one edge.
double mean_edge_length(const Surface_mesh& mesh) {
  double sum = 0;
  for (auto e : mesh.edges()) sum += (position(mesh, mesh.vertex(e, 0)) - position(mesh, mesh.vertex(e, 1))).norm();
  return sum / double(mesh.number_of_edges());
}

TEST(Geodesics, TriangulatedCopyKeepsTheVertices) {
  const Sphere_meshes s(0.2);
  EXPECT_TRUE(CGAL::is_triangle_mesh(s.digital));
  EXPECT_EQ(s.digital.number_of_vertices(), s.surface.mesh().number_of_vertices());
  EXPECT_EQ(s.digital.number_of_faces(), 2 * s.surface.mesh().number_of_faces());
  for (Vertex_index v : s.surface.mesh().vertices()) EXPECT_EQ(s.digital.point(v), s.surface.mesh().point(v));
  EXPECT_EQ(long(num_vertices(s.digital)) - long(num_edges(s.digital)) + long(num_faces(s.digital)), 2);
}

TEST(Geodesics, HeatMethodOnProjectedGammaIsWithinFivePercent) {
  // Unit sphere, h = 0.05 (7542 surfels), source the vertex nearest the north pole; vertices
  // at a great-circle distance of at least 0.5 (10 h) from it. Measured (max / mean relative
  // error): direct 3.7% / 1.2%, intrinsic Delaunay 3.5% / 1.2%.
  const Sphere_meshes s(0.05);
  const Vertex_index source = nearest_vertex(s.gamma_p, Point_3(0, 0, 1));
  const std::vector<double> truth = great_circle_distances(s.gamma_p, source);
  for (Heat_method_mode mode : {Heat_method_mode::direct, Heat_method_mode::intrinsic_delaunay}) {
    Heat_method_distances heat(s.gamma_p, parameters::heat_method_mode(mode));
    EXPECT_EQ(heat.mode(), mode);
    std::vector<double> d(s.gamma_p.number_of_vertices(), std::nan(""));
    heat.distances(source, CGAL::make_property_map(d));
    EXPECT_NEAR(d[std::size_t(source)], 0.0, 1e-9);
    const Distance_error far = compare_distances(d, truth, 0.5);
    EXPECT_GT(far.points, s.gamma_p.number_of_vertices() * 8 / 10);
    EXPECT_LT(far.max_relative, 0.05);
    EXPECT_LT(far.mean_relative, 0.02);
    const Distance_error all = compare_distances(d, truth, 0.0);
    EXPECT_LT(all.max_absolute, 0.06);  // about h near the source, where the heat method smooths
    std::cout << "Gamma^P " << (mode == Heat_method_mode::direct ? "direct" : "intrinsic Delaunay")
              << ": d >= 0.5: max rel " << far.max_relative << ", mean rel " << far.mean_relative
              << "; all: max abs " << all.max_absolute << "\n";
  }
}

TEST(Geodesics, HeatMethodOnGammaAndOnTheDigitalSurface) {
  // Reported, loosely bounded: on Γ (centroids) about 3% mean; on the staircase ∂_h M the
  // polyhedral metric itself is not the sphere's (paths along the grid are longer: about
  // 17% mean, as the exact polyhedral distances confirm below).
  const Sphere_meshes s(0.05);
  struct Case {
    const char* name;
    const Surface_mesh* mesh;
    double mean_bound;
  };
  for (const Case& c : {Case{"Gamma", &s.gamma, 0.05}, Case{"digital surface", &s.digital, 0.25}}) {
    const Vertex_index source = nearest_vertex(*c.mesh, Point_3(0, 0, 1));
    const std::vector<double> truth = great_circle_distances(*c.mesh, source);
    for (Heat_method_mode mode : {Heat_method_mode::direct, Heat_method_mode::intrinsic_delaunay}) {
      const Distance_error e = compare_distances(heat_distances(*c.mesh, source, mode), truth, 0.5);
      std::cout << c.name << (mode == Heat_method_mode::direct ? " direct" : " intrinsic Delaunay")
                << ": d >= 0.5: max rel " << e.max_relative << ", mean rel " << e.mean_relative << "\n";
      EXPECT_LT(e.mean_relative, c.mean_bound) << c.name;
    }
  }
}

TEST(Geodesics, ExactPolyhedralDistances) {
  // h = 0.1 (1902 surfels): on Γ^P the exact polyhedral distance is within 0.2% of the great
  // circle; the heat method is within 6% of it (d >= 0.5); the staircase's is 10-25% longer.
  const Sphere_meshes s(0.1);
  const Vertex_index source = nearest_vertex(s.gamma_p, Point_3(0, 0, 1));
  const std::vector<double> exact = exact_distances(s.gamma_p, source);
  const std::vector<double> truth = great_circle_distances(s.gamma_p, source);
  EXPECT_EQ(exact[std::size_t(source)], 0.0);
  EXPECT_LT(compare_distances(exact, truth, 0.1).max_relative, 0.002);
  // Polyhedral distances are never shorter than the straight chord.
  for (Vertex_index v : s.gamma_p.vertices())
    EXPECT_GE(exact[std::size_t(v)] + 1e-12, (position(s.gamma_p, v) - position(s.gamma_p, source)).norm());
  const Distance_error heat = compare_distances(heat_distances(s.gamma_p, source), exact, 0.5);
  // Bound from the method, not from a measurement (5.7%): the heat step of time t = ē^2 (ē the
  // mean edge length, CGAL's choice) smooths distances over about sqrt(t) = ē (Crane et al.
  // 2013, §3.2), an absolute error of about ē at every distance, so relative error <= ē / 0.5.
  const double mean_edge = mean_edge_length(s.gamma_p);
  EXPECT_LT(heat.max_absolute, mean_edge);
  EXPECT_LT(heat.max_relative, mean_edge / 0.5);
  const Vertex_index corner = nearest_vertex(s.digital, Point_3(0, 0, 1));
  const Distance_error staircase =
      compare_distances(exact_distances(s.digital, corner), great_circle_distances(s.digital, corner), 0.5);
  std::cout << "exact on the digital surface, h = 0.1: max rel " << staircase.max_relative << ", mean rel "
            << staircase.mean_relative << "\n";
  EXPECT_GT(staircase.mean_relative, 0.05);
  EXPECT_LT(staircase.mean_relative, 0.2);
}

TEST(Geodesics, SeveralSourcesGiveTheNearest) {
  const Sphere_meshes s(0.1);
  const Vertex_index north = nearest_vertex(s.gamma_p, Point_3(0, 0, 1)), south = nearest_vertex(s.gamma_p, Point_3(0, 0, -1));
  Heat_method_distances heat(s.gamma_p);
  std::vector<double> both(s.gamma_p.number_of_vertices()), again(both.size());
  heat.distances({north, south}, CGAL::make_property_map(both));
  const std::vector<double> n = great_circle_distances(s.gamma_p, north), m = great_circle_distances(s.gamma_p, south);
  std::vector<double> nearest(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) nearest[i] = std::min(n[i], m[i]);
  // Within one edge at distance 0.5, as for one source (ExactAndHeatMethodOnTheSphere).
  EXPECT_LT(compare_distances(both, nearest, 0.5).max_relative, mean_edge_length(s.gamma_p) / 0.5);
  // The precomputation is reused: one source again gives the first answer.
  heat.distances(north, CGAL::make_property_map(again));
  EXPECT_EQ(again, heat_distances(s.gamma_p, north));
}

TEST(Geodesics, Errors) {
  const Sphere_meshes s(0.2);
  EXPECT_THROW(Heat_method_distances(s.surface.mesh()), Input_error);  // quads
  EXPECT_THROW(exact_distances(s.surface.mesh(), Vertex_index(0)), Input_error);
  const Surface_mesh empty;
  EXPECT_THROW(Heat_method_distances{empty}, Input_error);
  EXPECT_THROW(triangulated_copy(empty), Input_error);
  Heat_method_distances heat(s.gamma_p);
  std::vector<double> d(s.gamma_p.number_of_vertices());
  EXPECT_THROW(heat.distances(std::vector<Vertex_index>{}, CGAL::make_property_map(d)), Input_error);
  EXPECT_THROW(heat.distances(Vertex_index(Surface_mesh::size_type(s.gamma_p.number_of_vertices() + 5)), CGAL::make_property_map(d)),
               Input_error);
  EXPECT_THROW(exact_geodesic_distances(s.gamma_p, Vertex_index(0), CGAL::make_property_map(d), 10),
               Input_error);  // too large for the cap
  EXPECT_THROW(nearest_vertex(empty, Point_3(0, 0, 0)), Input_error);
}

}  // namespace
