// Tests of polygonal_laplacians.h: L_QUAD (Alexa–Wardetzky) and de Goes et al.'s Laplacian,
// plain and with corrected normals. Reduction to L_COT on triangles, exactness on planar
// meshes, convergence on a quad sphere, structure of Q and D, corrected = face normals, the
// digital sphere with II normals (errors reported), and bad input.
#include "dlap/operators/polygonal_laplacians.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <random>

#include "dlap/operators/classical_laplacians.h"
#include "dlap/support/convergence.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"

namespace {

using namespace dlap;
using Sparse = Eigen::SparseMatrix<double>;

double max_abs(const Sparse& A) {
  double m = 0.0;
  for (int k = 0; k < A.outerSize(); ++k)
    for (Sparse::InnerIterator it(A, k); it; ++it) m = std::max(m, std::abs(it.value()));
  return m;
}
double max_abs_difference(const Sparse& A, const Sparse& B) { return max_abs(Sparse(A - B)); }

// Values of f(position) at the vertices.
template <class F>
Eigen::VectorXd on_vertices(const Surface_mesh& mesh, F f) {
  Eigen::VectorXd u(Eigen::Index(mesh.number_of_vertices()));
  for (Vertex_index v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    u[Eigen::Index(std::size_t(v))] = f(Eigen::Vector3d(p.x(), p.y(), p.z()));
  }
  return u;
}

// (N+1) x (M+1) vertices of steps (sx, sy) in the plane z = 0.3; interior vertices moved at
// random in the plane by up to `jitter` (the quads stay planar and convex for jitter < s/4).
struct Grid {
  Surface_mesh mesh;
  std::vector<Vertex_index> interior;
};
Grid quad_grid(int N, int M, double sx, double sy, double jitter = 0.0) {
  Grid g;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> shift(-jitter, jitter);
  std::vector<Vertex_index> v;
  for (int j = 0; j <= M; ++j)
    for (int i = 0; i <= N; ++i) {
      const bool inside = i > 0 && j > 0 && i < N && j < M;
      const double dx = inside ? shift(random) : 0.0, dy = inside ? shift(random) : 0.0;
      v.push_back(g.mesh.add_vertex(Point_3(i * sx + dx, j * sy + dy, 0.3)));
      if (inside) g.interior.push_back(v.back());
    }
  auto at = [&](int i, int j) { return v[std::size_t(j * (N + 1) + i)]; };
  for (int j = 0; j < M; ++j)
    for (int i = 0; i < N; ++i) g.mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return g;
}

// The cube [-1, 1]^3 with each face cut into N x N squares, vertices projected on the unit
// sphere: a closed quad mesh of non-planar quads.
Surface_mesh cube_sphere(int N) {
  Surface_mesh mesh;
  std::map<std::array<int, 3>, Vertex_index> vertex;
  auto get_vertex = [&](std::array<int, 3> q) {
    auto it = vertex.find(q);
    if (it != vertex.end()) return it->second;
    const Eigen::Vector3d p = (Eigen::Vector3d(q[0], q[1], q[2]) * (2.0 / N) - Eigen::Vector3d::Ones()).normalized();
    return vertex[q] = mesh.add_vertex(Point_3(p.x(), p.y(), p.z()));
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      const int b = (axis + 1) % 3, c = (axis + 2) % 3;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
          std::array<std::array<int, 3>, 4> corner;
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            corner[std::size_t(k)][std::size_t(axis)] = sign > 0 ? N : 0;
            corner[std::size_t(k)][std::size_t(b)] = i + di[k];
            corner[std::size_t(k)][std::size_t(c)] = j + dj[k];
          }
          // e_b x e_c = e_axis: counter-clockwise seen from outside on the + side.
          std::array<Vertex_index, 4> f;
          for (int k = 0; k < 4; ++k) f[std::size_t(k)] = get_vertex(corner[std::size_t(sign > 0 ? k : 3 - k)]);
          mesh.add_face(f[0], f[1], f[2], f[3]);
        }
    }
  return mesh;
}

// Γ of the digital unit ball at h = 0.2 with every vertex moved at random (as in
// test_classical_laplacians.cpp): a generic triangle mesh.
Surface_mesh random_triangle_mesh() {
  Surface_mesh mesh = make_dual_triangulation(Digital_surface(gauss_digitize(Sphere_shape(), 0.2)));
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  for (auto v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    mesh.point(v) = Point_3(p.x() + jitter(random), p.y() + jitter(random), p.z() + jitter(random));
  }
  return mesh;
}

// ∂_h M with every pointel moved to ξ(pointel).
Surface_mesh project_pointels(Surface_mesh mesh, const Implicit_shape& shape) {
  for (Vertex_index v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    const Eigen::Vector3d q = shape.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
    mesh.point(v) = Point_3(q.x(), q.y(), q.z());
  }
  return mesh;
}

// Normalised vector area of each face (the face's own normal for de Goes et al.).
Surface_mesh::Property_map<Face_index, Vector_3> add_vector_area_normals(Surface_mesh& mesh) {
  auto normals = mesh.add_property_map<Face_index, Vector_3>("f:vector_area_normal").first;
  for (Face_index f : mesh.faces()) {
    Vector_3 a(0, 0, 0);
    const auto h = mesh.halfedge(f);
    for (auto g : CGAL::halfedges_around_face(h, mesh))
      a = a + CGAL::cross_product(mesh.point(mesh.source(g)) - CGAL::ORIGIN, mesh.point(mesh.target(g)) - CGAL::ORIGIN);
    normals[f] = a / std::sqrt(a.squared_length());
  }
  return normals;
}

// ---------------------------------------------------------------- triangles: L_COT

TEST(PolygonalLaplacians, ReduceToTheCotanLaplacianOnTriangles) {
  const Surface_mesh mesh = random_triangle_mesh();
  Sparse Q;
  Eigen::VectorXd D;
  cotangent_laplacian(mesh, Q, D);
  const Sparse L = cotangent_laplacian(mesh);
  for (double lambda : {1.0, 3.0}) {  // λ plays no role on triangles
    for (const Polygonal_laplacian& P :
         {alexa_wardetzky_laplacian(mesh, parameters::lambda(lambda)), de_goes_laplacian(mesh, parameters::lambda(lambda))}) {
      EXPECT_LT(max_abs_difference(P.Q, Q), 1e-12 * max_abs(Q));
      EXPECT_LT((P.D - D).cwiseAbs().maxCoeff(), 1e-14 * D.maxCoeff());
      EXPECT_LT(max_abs_difference(P.laplacian(), L), 1e-12 * max_abs(L));
    }
  }
}

// ---------------------------------------------------------------- planar meshes

TEST(PolygonalLaplacians, ExactOnARegularPlanarGrid) {
  const Grid g = quad_grid(8, 6, 0.25, 0.4);
  const auto linear = on_vertices(g.mesh, [](const Eigen::Vector3d& p) { return 2 * p.x() - p.y() + 0.5; });
  const auto x2 = on_vertices(g.mesh, [](const Eigen::Vector3d& p) { return p.x() * p.x(); });
  const auto r2 = on_vertices(g.mesh, [](const Eigen::Vector3d& p) { return p.x() * p.x() + p.y() * p.y(); });
  for (double lambda : {1.0, 0.3}) {
    for (const Polygonal_laplacian& P :
         {alexa_wardetzky_laplacian(g.mesh, parameters::lambda(lambda)), de_goes_laplacian(g.mesh, parameters::lambda(lambda))}) {
      const Sparse L = P.laplacian();
      const Eigen::VectorXd a = L * linear, b = L * x2, c = L * r2;
      for (Vertex_index v : g.interior) {
        const Eigen::Index i = Eigen::Index(std::size_t(v));
        EXPECT_NEAR(a[i], 0.0, 1e-12);  // linear precision
        EXPECT_NEAR(b[i], 2.0, 1e-12);  // Δ x^2 = 2 on the regular grid
        EXPECT_NEAR(c[i], 4.0, 1e-12);
      }
      EXPECT_NEAR(P.D.sum(), 8 * 0.25 * 6 * 0.4, 1e-12);  // the D_ii add up to the area
    }
  }
}

TEST(PolygonalLaplacians, LinearPrecisionOnAnIrregularPlanarMesh) {
  const Grid g = quad_grid(9, 9, 0.2, 0.2, 0.045);
  const auto linear = on_vertices(g.mesh, [](const Eigen::Vector3d& p) { return 2 * p.x() - 3 * p.y() + 0.5; });
  const auto x2 = on_vertices(g.mesh, [](const Eigen::Vector3d& p) { return p.x() * p.x(); });
  for (const Polygonal_laplacian& P : {alexa_wardetzky_laplacian(g.mesh), de_goes_laplacian(g.mesh)}) {
    const Eigen::VectorXd a = P.laplacian() * linear, b = P.laplacian() * x2;
    double worst = 0.0;
    for (Vertex_index v : g.interior) {
      EXPECT_NEAR(a[Eigen::Index(std::size_t(v))], 0.0, 1e-11);
      worst = std::max(worst, std::abs(b[Eigen::Index(std::size_t(v))] - 2.0));
    }
    // Not second-order exact on irregular quads: L x^2 differs from 2 (not a claim, a record).
    std::cout << "irregular planar quads: max |L x^2 - 2| at interior vertices " << worst << "\n";
  }
}

// On one polygon and u = g·x with g orthogonal to the face's normal n_f, -u^T Q u is the exact
// Dirichlet energy A_f |g|^2, planar or not, for 3 to 12 vertices (more than 8 takes the
// unbounded path). With a corrected normal u_f: the same with A_f = |a_f·u_f| and g ⊥ u_f.
TEST(PolygonalLaplacians, ExactDirichletEnergyOfLinearFunctionsOnOnePolygon) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);
  for (int n = 3; n <= 12; ++n)
    for (bool planar : {true, false}) {
      Surface_mesh polygon;
      std::vector<Vertex_index> corners;
      for (int i = 0; i < n; ++i) {
        const double t = 2 * M_PI * i / n, r = 1 + noise(random);
        corners.push_back(
            polygon.add_vertex(Point_3(r * std::cos(t), 0.7 * r * std::sin(t), planar ? 0.0 : 2 * noise(random))));
      }
      ASSERT_TRUE(polygon.add_face(corners) != Surface_mesh::null_face());
      const Face_index f = *polygon.faces().begin();
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      for (int i = 0; i < n; ++i) {
        const Point_3 &p = polygon.point(corners[std::size_t(i)]), &q = polygon.point(corners[std::size_t((i + 1) % n)]);
        a += Eigen::Vector3d(p.x(), p.y(), p.z()).cross(Eigen::Vector3d(q.x(), q.y(), q.z())) / 2;
      }
      const Eigen::Vector3d normal = a.normalized();
      Eigen::Vector3d corrected = normal + Eigen::Vector3d(noise(random), noise(random), noise(random)) * 3;
      corrected.normalize();
      auto normals = polygon.add_property_map<Face_index, Vector_3>("f:u").first;
      normals[f] = Vector_3(corrected.x(), corrected.y(), corrected.z());
      auto energy = [&](const Polygonal_laplacian& P, const Eigen::Vector3d& g) {
        const auto u = on_vertices(polygon, [&](const Eigen::Vector3d& x) { return g.dot(x); });
        return -u.dot(P.Q * u);
      };
      const Eigen::Vector3d g(0.3, -1.2, 0.8);
      const Eigen::Vector3d g_face = g - g.dot(normal) * normal, g_corrected = g - g.dot(corrected) * corrected;
      const double A = a.norm(), A_corrected = std::abs(a.dot(corrected));
      SCOPED_TRACE("n = " + std::to_string(n) + (planar ? ", planar" : ", not planar"));
      for (double lambda : {1.0, 2.5}) {
        const Polygonal_laplacian aw = alexa_wardetzky_laplacian(polygon, parameters::lambda(lambda)),
                                  dg = de_goes_laplacian(polygon, parameters::lambda(lambda));
        const Polygonal_laplacian dgc = de_goes_laplacian(polygon, parameters::face_normal_map(normals).lambda(lambda));
        EXPECT_NEAR(energy(aw, g_face), A * g_face.squaredNorm(), 1e-12 * A * g.squaredNorm());
        EXPECT_NEAR(energy(dg, g_face), A * g_face.squaredNorm(), 1e-12 * A * g.squaredNorm());
        EXPECT_NEAR(energy(dgc, g_corrected), A_corrected * g_corrected.squaredNorm(), 1e-12 * A * g.squaredNorm());
        EXPECT_NEAR(aw.D.sum(), A, 1e-14 * A);
        EXPECT_NEAR(dgc.D.sum(), A_corrected, 1e-14 * A);
      }
    }
}

// The top face of a digitized box: ∂_h M is flat there, a regular grid of step h.
TEST(PolygonalLaplacians, ExactOnTheFlatTopOfADigitalBox) {
  const double h = 0.1;
  Binary_volume<> box({-1, -1, -1}, {12, 10, 6}, h, {0.05, -0.2, 0.1});
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 10; ++x) box.set({x, y, z}, true);
  Digital_surface s = Digital_surface(box);
  const auto trivial = s.trivial_normal_map();
  // Pointels whose every surfel is a top surfel (+z).
  std::vector<Vertex_index> top;
  for (Vertex_index v : s.mesh().vertices()) {
    bool flat = true;
    for (Face_index f : CGAL::faces_around_target(s.mesh().halfedge(v), s.mesh())) flat = flat && trivial[f].z() > 0.5;
    if (flat) top.push_back(v);
  }
  ASSERT_EQ(top.size(), std::size_t(9 * 7));
  const auto linear = on_vertices(s.mesh(), [](const Eigen::Vector3d& p) { return p.x() - 2 * p.y() + 3 * p.z(); });
  const auto x2 = on_vertices(s.mesh(), [](const Eigen::Vector3d& p) { return p.x() * p.x(); });
  const auto y2 = on_vertices(s.mesh(), [](const Eigen::Vector3d& p) { return p.y() * p.y(); });
  for (const Polygonal_laplacian& P :
       {alexa_wardetzky_laplacian(s.mesh()), de_goes_laplacian(s.mesh()), de_goes_laplacian(s.mesh(), parameters::face_normal_map(trivial))}) {
    const Sparse L = P.laplacian();
    const Eigen::VectorXd a = L * linear, b = L * x2, c = L * y2;
    for (Vertex_index v : top) {
      const Eigen::Index i = Eigen::Index(std::size_t(v));
      EXPECT_NEAR(a[i], 0.0, 1e-10);
      EXPECT_NEAR(b[i], 2.0, 1e-10);
      EXPECT_NEAR(c[i], 2.0, 1e-10);
    }
    // Every surfel has area h^2, shared by its four pointels.
    EXPECT_NEAR(P.D.sum(), double(s.mesh().number_of_faces()) * h * h, 1e-12);
  }
}

// ---------------------------------------------------------------- a quad sphere

// The 8 cube corners are 3-valent: there, as for L_COT at irregular vertices, the error does
// not vanish (1.18, 1.27, 1.30, ... for u = z). Over the 4-valent vertices the l_inf error
// decreases like N^-1 (its maximum sits near the cube's edges, where the grid bends), the
// mean error like N^-1.75.
TEST(PolygonalLaplacians, ConvergeOnAQuadSphere) {
  std::vector<double> step;
  std::array<std::vector<double>, 2> linf, mean;  // L_QUAD, de Goes
  for (int N : {8, 16, 32, 64}) {
    const Surface_mesh mesh = cube_sphere(N);
    ASSERT_TRUE(CGAL::is_closed(mesh));
    ASSERT_EQ(euler_characteristic(mesh), 2);
    const auto z = on_vertices(mesh, [](const Eigen::Vector3d& p) { return p.z(); });
    step.push_back(2.0 / N);
    const std::array<Polygonal_laplacian, 2> operators{alexa_wardetzky_laplacian(mesh), de_goes_laplacian(mesh)};
    for (std::size_t k = 0; k < 2; ++k) {
      const Eigen::VectorXd error = (operators[k].laplacian() * z + 2 * z).cwiseAbs();
      double regular = 0.0, corner = 0.0;
      for (Vertex_index v : mesh.vertices()) {
        double& worst = mesh.degree(v) == 4 ? regular : corner;
        worst = std::max(worst, error[Eigen::Index(std::size_t(v))]);
      }
      linf[k].push_back(regular);
      mean[k].push_back(error.mean());
      std::cout << "quad sphere N = " << N << ", " << (k == 0 ? "L_QUAD " : "de Goes") << ": |L z + 2z| l_inf " << regular
                << " (4-valent vertices), " << corner << " (3-valent corners), mean " << error.mean() << "\n";
      if (linf[k].size() > 1) {
        EXPECT_LT(linf[k].back(), 0.6 * linf[k][linf[k].size() - 2]);
        EXPECT_LT(mean[k].back(), 0.4 * mean[k][mean[k].size() - 2]);
      }
    }
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const double rate = fitted_rate(step, linf[k]), rate_mean = fitted_rate(step, mean[k]);
    std::cout << (k == 0 ? "L_QUAD " : "de Goes") << " fitted rates: l_inf " << rate << ", mean " << rate_mean << "\n";
    EXPECT_GT(rate, 0.8);
    EXPECT_GT(rate_mean, 1.5);
  }
}

// ---------------------------------------------------------------- structure of Q and D

void expect_structure(const Polygonal_laplacian& P, const std::string& what) {
  SCOPED_TRACE(what);
  const double scale = max_abs(P.Q);
  EXPECT_EQ(max_abs_difference(P.Q, Sparse(P.Q.transpose())), 0.0);  // symmetric, bitwise
  EXPECT_LT((P.Q * Eigen::VectorXd::Ones(P.Q.cols())).cwiseAbs().maxCoeff(), 1e-13 * scale);  // Q 1 = 0
  EXPECT_GT(P.D.minCoeff(), 0.0);
  std::mt19937 random(11);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 5; ++trial) {  // negative semi-definite
    Eigen::VectorXd u(P.Q.cols());
    for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = normal(random);
    EXPECT_LT(u.dot(P.Q * u), 0.0);
  }
}

TEST(PolygonalLaplacians, StiffnessIsSymmetricWithZeroRowSumsAndPositiveMass) {
  const Sphere_shape sphere;
  const double h = 0.1;
  const auto volume = gauss_digitize(sphere, h);
  Digital_surface s = Digital_surface(volume);
  const double area = estimate_normals(s).area;
  const auto normals = s.normal_map();
  const Surface_mesh projected = project_pointels(s.mesh(), sphere);
  const double surfels_area = double(s.mesh().number_of_faces()) * h * h;

  const Polygonal_laplacian aw = alexa_wardetzky_laplacian(s.mesh());
  expect_structure(aw, "L_QUAD on the digital surface");
  EXPECT_NEAR(aw.D.sum(), surfels_area, 1e-12 * surfels_area);
  expect_structure(alexa_wardetzky_laplacian(projected), "L_QUAD on the projected pointels");
  expect_structure(de_goes_laplacian(s.mesh()), "de Goes on the digital surface");
  expect_structure(de_goes_laplacian(projected), "de Goes on the projected pointels");
  const Polygonal_laplacian ii = de_goes_laplacian(s.mesh(), parameters::face_normal_map(normals));
  expect_structure(ii, "de Goes with II normals");
  // The corrected areas are the surfel measures μ(s) of METHOD §3.
  EXPECT_NEAR(ii.D.sum(), area, 1e-12 * area);
}

// ---------------------------------------------------------------- corrected normals

TEST(PolygonalLaplacians, CorrectedWithTheFaceNormalsIsPlainDeGoes) {
  const Sphere_shape sphere;
  Digital_surface s = Digital_surface(gauss_digitize(sphere, 0.1));
  {  // ∂_h M: planar surfels, whose normals are the trivial normals
    const Polygonal_laplacian plain = de_goes_laplacian(s.mesh()), corrected =
                                                                     de_goes_laplacian(s.mesh(), parameters::face_normal_map(s.trivial_normal_map()));
    EXPECT_LT(max_abs_difference(plain.Q, corrected.Q), 1e-13 * max_abs(plain.Q));
    EXPECT_LT((plain.D - corrected.D).cwiseAbs().maxCoeff(), 1e-15);
  }
  {  // projected pointels: non-planar quads, corrected normal = normalised vector area
    Surface_mesh projected = project_pointels(s.mesh(), sphere);
    const auto normals = add_vector_area_normals(projected);
    const Polygonal_laplacian plain = de_goes_laplacian(projected);
    const Polygonal_laplacian corrected = de_goes_laplacian(projected, parameters::face_normal_map(normals));
    EXPECT_LT(max_abs_difference(plain.Q, corrected.Q), 1e-12 * max_abs(plain.Q));
    EXPECT_LT((plain.D - corrected.D).cwiseAbs().maxCoeff(), 1e-12 * plain.D.maxCoeff());
    // The orientation of u_f does not matter: -u_f gives the same operator.
    auto flipped = projected.add_property_map<Face_index, Vector_3>("f:flipped").first;
    for (Face_index f : projected.faces()) flipped[f] = -normals[f];
    EXPECT_LT(max_abs_difference(plain.Q, de_goes_laplacian(projected, parameters::face_normal_map(flipped)).Q),
              1e-12 * max_abs(plain.Q));
  }
}

// ---------------------------------------------------------------- the digital sphere

// Errors of L ũ against Δ_S u at ξ(pointel), ũ(p) = u(ξ(p)) (METHOD §4, §6), for u = z.
struct Errors {
  double linf, mean;
};
Errors pointel_errors(const Polygonal_laplacian& P, const Surface_mesh& digital_surface, const Sphere_shape& sphere) {
  const auto u = on_vertices(digital_surface, [&](const Eigen::Vector3d& p) { return sphere.project(p).z(); });
  const Eigen::VectorXd error = (P.laplacian() * u + 2 * u).cwiseAbs();  // Δ_S z = -2 z on the unit sphere
  return {error.maxCoeff(), error.mean()};
}

TEST(PolygonalLaplacians, DigitalSphereErrorsWithIINormals) {
  const Sphere_shape sphere;
  std::vector<double> hs, mean_ii, mean_quad_projected;
  for (double h : {0.1, 0.05, 0.025}) {
    const auto volume = gauss_digitize(sphere, h);
    Digital_surface s = Digital_surface(volume);
    estimate_normals(s);
    const auto normals = s.normal_map();
    const Surface_mesh projected = project_pointels(s.mesh(), sphere);
    const Errors quad = pointel_errors(alexa_wardetzky_laplacian(s.mesh()), s.mesh(), sphere);
    const Errors quad_p = pointel_errors(alexa_wardetzky_laplacian(projected), s.mesh(), sphere);
    const Errors dg = pointel_errors(de_goes_laplacian(s.mesh()), s.mesh(), sphere);
    const Errors dg_p = pointel_errors(de_goes_laplacian(projected), s.mesh(), sphere);
    const Errors dg_ii = pointel_errors(de_goes_laplacian(s.mesh(), parameters::face_normal_map(normals)), s.mesh(), sphere);
    std::cout << "digital sphere h = " << h << " (" << s.mesh().number_of_vertices() << " pointels), u = z, l_inf / mean:"
              << "\n  L_QUAD on ∂_h M           " << quad.linf << " / " << quad.mean
              << "\n  L_QUAD on ξ(pointels)     " << quad_p.linf << " / " << quad_p.mean
              << "\n  de Goes on ∂_h M          " << dg.linf << " / " << dg.mean
              << "\n  de Goes on ξ(pointels)    " << dg_p.linf << " / " << dg_p.mean
              << "\n  de Goes, II normals       " << dg_ii.linf << " / " << dg_ii.mean << "\n";
    for (const Errors& e : {quad, quad_p, dg, dg_p, dg_ii}) {
      EXPECT_TRUE(std::isfinite(e.linf));
      EXPECT_TRUE(std::isfinite(e.mean));
    }
    hs.push_back(h);
    mean_ii.push_back(dg_ii.mean);
    mean_quad_projected.push_back(quad_p.mean);
  }
  std::cout << "fitted rate of the mean error: de Goes + II " << fitted_rate(hs, mean_ii) << ", L_QUAD on ξ(pointels) "
            << fitted_rate(hs, mean_quad_projected) << "\n";
}

// ---------------------------------------------------------------- bad input

TEST(PolygonalLaplacians, RejectBadInput) {
  const Surface_mesh empty;
  EXPECT_THROW(alexa_wardetzky_laplacian(empty), Input_error);
  EXPECT_THROW(de_goes_laplacian(empty), Input_error);

  Surface_mesh isolated = quad_grid(2, 2, 1.0, 1.0).mesh;
  isolated.add_vertex(Point_3(5, 5, 5));
  EXPECT_THROW(alexa_wardetzky_laplacian(isolated), Input_error);
  EXPECT_THROW(de_goes_laplacian(isolated), Input_error);

  // A quad whose four vertices lie on a line.
  Surface_mesh flat;
  {
    const auto a = flat.add_vertex(Point_3(0, 0, 0)), b = flat.add_vertex(Point_3(1, 0, 0)),
               c = flat.add_vertex(Point_3(2, 0, 0)), d = flat.add_vertex(Point_3(3, 0, 0));
    flat.add_face(a, b, c, d);
  }
  try {
    alexa_wardetzky_laplacian(flat);
    ADD_FAILURE() << "no exception for a degenerate face";
  } catch (const Input_error& e) {
    EXPECT_NE(std::string(e.what()).find("face 0 (in faces(mesh) order) is degenerate"), std::string::npos) << e.what();
  }
  EXPECT_THROW(de_goes_laplacian(flat), Input_error);

  Surface_mesh grid = quad_grid(2, 2, 1.0, 1.0).mesh;
  EXPECT_THROW(alexa_wardetzky_laplacian(grid, parameters::lambda(-1.0)), Input_error);
  EXPECT_THROW(de_goes_laplacian(grid, parameters::lambda(std::nan(""))), Input_error);
  // Rows given by a vertex_index_map must be a bijection onto 0..n-1: all 0, or 1..n, is not.
  auto ids = grid.add_property_map<Vertex_index, std::size_t>("v:id", 0).first;
  EXPECT_THROW(alexa_wardetzky_laplacian(grid, parameters::vertex_index_map(ids)), Input_error);
  for (Vertex_index v : grid.vertices()) ids[v] = std::size_t(v) + 1;
  EXPECT_THROW(de_goes_laplacian(grid, parameters::vertex_index_map(ids)), Input_error);
  auto normals = grid.add_property_map<Face_index, Vector_3>("f:n", Vector_3(0, 0, 1)).first;
  EXPECT_NO_THROW(de_goes_laplacian(grid, parameters::face_normal_map(normals)));
  normals[Face_index(2)] = Vector_3(1, 0, 0);  // in the plane of the face
  try {
    de_goes_laplacian(grid, parameters::face_normal_map(normals));
    ADD_FAILURE() << "no exception for a corrected normal in the face's plane";
  } catch (const Input_error& e) {
    EXPECT_NE(std::string(e.what()).find("face 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lies in the face's plane"), std::string::npos) << e.what();
  }
  normals[Face_index(2)] = Vector_3(0, 0, 0);
  EXPECT_THROW(de_goes_laplacian(grid, parameters::face_normal_map(normals)), Input_error);
  normals[Face_index(2)] = Vector_3(0, 0, 1);
  grid.point(Vertex_index(4)) = Point_3(std::nan(""), 0, 0);
  EXPECT_THROW(alexa_wardetzky_laplacian(grid), Input_error);
  EXPECT_THROW(de_goes_laplacian(grid, parameters::face_normal_map(normals)), Input_error);
}

}  // namespace
