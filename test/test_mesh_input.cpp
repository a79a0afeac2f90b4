// Tests of dlap/mesh_input.h: tref.off, repairs and rejections of read_closed_mesh, and
// Mesh_shape (inside test against an independent winding number, projection, normals,
// concurrent calls, throughput).
#include "dlap/mesh_input.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <Eigen/Geometry>
#include <CGAL/boost/graph/helpers.h>

#include "dlap/errors.h"

namespace fs = std::filesystem;
namespace PMP = CGAL::Polygon_mesh_processing;
using namespace dlap;

namespace {

const std::string tref = std::string(DLAP_DATA_DIR) + "/tref.off";

class Mesh_input : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dlap_test_mesh_input_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  fs::path dir_;
};

// The unit cube [0,1]^3, vertex x + 2y + 4z, quads counter-clockwise seen from outside.
const char* cube_points = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
const int cube_quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

std::string cube_off(int faces = 6, bool inward = false, double scale = 1, double shift = 0) {
  std::string s = "OFF\n8 " + std::to_string(faces) + " 0\n";
  for (int v = 0; v < 8; ++v)
    s += std::to_string(shift + scale * (v & 1)) + " " + std::to_string(shift + scale * ((v >> 1) & 1)) + " " +
         std::to_string(shift + scale * ((v >> 2) & 1)) + "\n";
  for (int f = 0; f < faces; ++f) {
    s += "4";
    for (int k = 0; k < 4; ++k) s += " " + std::to_string(cube_quads[f][inward ? 3 - k : k]);
    s += "\n";
  }
  return s;
}

/// Two cubes in one OFF: [0,2]^3 (outward) and [a,a+s]^3 (inward if `inner_inward`).
std::string two_cubes_off(double a, double s, bool second_inward) {
  std::string out = "OFF\n16 12 0\n";
  for (int c = 0; c < 2; ++c)
    for (int v = 0; v < 8; ++v) {
      const double lo = c == 0 ? 0 : a, sz = c == 0 ? 2 : s;
      out += std::to_string(lo + sz * (v & 1)) + " " + std::to_string(lo + sz * ((v >> 1) & 1)) + " " +
             std::to_string(lo + sz * ((v >> 2) & 1)) + "\n";
    }
  for (int c = 0; c < 2; ++c)
    for (int f = 0; f < 6; ++f) {
      out += "4";
      for (int k = 0; k < 4; ++k) out += " " + std::to_string(8 * c + cube_quads[f][c == 1 && second_inward ? 3 - k : k]);
      out += "\n";
    }
  return out;
}

template <class F>
void expect_input_error(F&& f, const std::string& path, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << path;
  } catch (const Input_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

/// Generalised winding number of a closed triangle mesh around p (sum of solid angles / 4 pi),
/// an inside test independent of CGAL's ray casting.
double winding_number(const Surface_mesh& m, const Eigen::Vector3d& p) {
  double total = 0;
  for (auto f : m.faces()) {
    Eigen::Vector3d v[3];
    int k = 0;
    for (auto u : CGAL::vertices_around_face(m.halfedge(f), m)) {
      const Point_3& q = m.point(u);
      v[k++] = Eigen::Vector3d(q.x(), q.y(), q.z()) - p;
    }
    const double la = v[0].norm(), lb = v[1].norm(), lc = v[2].norm();
    const double num = v[0].dot(v[1].cross(v[2]));
    const double den = la * lb * lc + v[0].dot(v[1]) * lc + v[0].dot(v[2]) * lb + v[1].dot(v[2]) * la;
    total += 2 * std::atan2(num, den);
  }
  return total / (4 * M_PI);
}

Eigen::Vector3d tref_tube_point() {
  // The centre of a cross-section ring of the tube (the 8 vertices shared by faces 0..7).
  const double ring[8][3] = {{4.35375, -1.08202, 1.25418},    {3.9607, -1.10742, 0.617722},
                             {4.07166, -1.40172, -0.0614581}, {4.62163, -1.79253, -0.385507},
                             {5.28845, -2.05092, -0.164601},  {5.68151, -2.02552, 0.471856},
                             {5.57054, -1.73122, 1.15104},    {5.02057, -1.34041, 1.47509}};
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& r : ring) c += Eigen::Vector3d(r[0], r[1], r[2]) / 8;
  return c;
}

}  // namespace

// ------------------------------------------------------------------ tref.off
TEST(Mesh_input_tref, welds_bridges_the_seam_and_is_a_closed_outward_torus) {
  Mesh_repair_report report;
  const Surface_mesh m = read_closed_mesh(tref, &report);
  EXPECT_EQ(report.input_points, 1280u);
  EXPECT_EQ(report.input_polygons, 320u);
  // 1280 points weld to 328 (Python, exact equality): the tube's end ring (8 vertices) is
  // rotated against its start ring, so 16 border edges stay after welding; they are two loops
  // around the same circle, zipped by 16 triangles. 320 quads -> 640 triangles, + 16.
  EXPECT_EQ(report.output_vertices, 328u);
  EXPECT_EQ(report.output_faces, 656u);
  EXPECT_EQ(report.bridged_seams, 1u);
  EXPECT_TRUE(CGAL::is_closed(m));
  EXPECT_TRUE(CGAL::is_triangle_mesh(m));
  const long chi = long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
  EXPECT_EQ(chi, 0);  // a torus
  EXPECT_GT(PMP::volume(m), 0.0);
  std::cout << "tref.off: " << report.output_vertices << " vertices, " << m.number_of_edges() << " edges, "
            << report.output_faces << " faces, volume " << PMP::volume(m) << ", reoriented "
            << report.reoriented << "\n";

  const Mesh_shape shape(m);
  EXPECT_TRUE(shape.contains(tref_tube_point()));
  EXPECT_TRUE(shape.contains({5.2, 0.0, 0.0}));  // the centre of the seam ring
  EXPECT_FALSE(shape.contains({100, 100, 100}));
  EXPECT_FALSE(shape.contains({0, 0, 0}));
  EXPECT_FALSE(shape.contains({std::nan(""), 0, 0}));
  const Bounding_box box = shape.bounding_box();
  EXPECT_TRUE(box.is_valid());
  EXPECT_NEAR(box.min.x(), -5.30025, 1e-9);
  EXPECT_NEAR(box.max.x(), 6.14215, 1e-9);
}

TEST(Mesh_input_tref, contains_agrees_with_the_winding_number) {
  const Mesh_shape shape(read_closed_mesh(tref));
  const Bounding_box box = shape.bounding_box();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int inside = 0, checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d p = box.min + (box.max - box.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const double w = winding_number(shape.mesh(), p);
    if (std::abs(w - 0.5) < 0.2) continue;  // on the surface up to rounding: undecided
    ++checked;
    EXPECT_EQ(shape.contains(p), w > 0.5) << p.transpose() << " winding " << w;
    inside += w > 0.5;
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(checked, 2900);
}

TEST(Mesh_input_tref, project_and_outward_normal) {
  const Mesh_shape shape(read_closed_mesh(tref));
  const Surface_mesh& m = shape.mesh();
  int n = 0;
  for (auto f : m.faces()) {
    if (n++ == 200) break;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      const Point_3& q = m.point(v);
      c += Eigen::Vector3d(q.x(), q.y(), q.z()) / 3;
    }
    const Eigen::Vector3d nf = shape.normal(c);
    EXPECT_NEAR(nf.norm(), 1.0, 1e-12);
    const Eigen::Vector3d out = c + 0.01 * nf, in = c - 0.01 * nf;
    EXPECT_FALSE(shape.contains(out)) << c.transpose();
    EXPECT_TRUE(shape.contains(in)) << c.transpose();
    EXPECT_LT((shape.project(out) - c).norm(), 0.0100001);
    EXPECT_GT(shape.normal(out).dot(nf), 0.5);
    EXPECT_TRUE(shape.contains(shape.project(out)) || (shape.project(out) - c).norm() < 1e-9);
  }
}

TEST(Mesh_input_tref, concurrent_calls_agree_with_sequential_ones) {
  const Mesh_shape shape(read_closed_mesh(tref));
  const Bounding_box box = shape.bounding_box();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> points(20000);
  for (auto& p : points) p = box.min + (box.max - box.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  std::vector<char> expected(points.size());
  std::vector<Eigen::Vector3d> expected_proj(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    expected[i] = shape.contains(points[i]);
    expected_proj[i] = shape.project(points[i]);
  }
  const Mesh_shape copy = shape;  // copies share the immutable trees
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      const Mesh_shape& s = t % 2 ? copy : shape;
      for (std::size_t k = 0; k < points.size(); ++k) {
        const std::size_t i = (k * 7919 + std::size_t(t) * 1237) % points.size();
        if (s.contains(points[i]) != bool(expected[i])) ++mismatches;
        if (k % 8 == 0 && s.project(points[i]) != expected_proj[i]) ++mismatches;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(Mesh_input_tref, contains_throughput) {
  const Mesh_shape shape(read_closed_mesh(tref));
  const Bounding_box box = shape.bounding_box();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> points(200000);
  for (auto& p : points) p = box.min + (box.max - box.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  std::size_t inside = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& p : points) inside += shape.contains(p);
  const double s1 = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const unsigned nt = std::max(2u, std::thread::hardware_concurrency());
  std::vector<std::thread> threads;
  const auto t1 = std::chrono::steady_clock::now();
  for (unsigned t = 0; t < nt; ++t)
    threads.emplace_back([&, t] {
      std::size_t local = 0;
      for (std::size_t i = t; i < points.size(); i += nt) local += shape.contains(points[i]);
      (void)local;
    });
  for (auto& th : threads) th.join();
  const double s2 = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::cout << "tref.off contains(): " << points.size() / s1 << " calls/s on 1 thread, " << points.size() / s2
            << " calls/s on " << nt << " threads (" << inside << " of " << points.size()
            << " bounding-box points inside)\n";
  RecordProperty("contains_per_second_1_thread", std::to_string(points.size() / s1));
  EXPECT_GT(inside, 0u);
}

// ------------------------------------------------------------------ repairs
TEST_F(Mesh_input, cube_in_off_obj_and_ply) {
  Mesh_repair_report r;
  const Surface_mesh m = read_closed_mesh(write("cube.off", cube_off()), &r);
  EXPECT_EQ(r.output_vertices, 8u);
  EXPECT_EQ(r.output_faces, 12u);
  EXPECT_FALSE(r.reoriented);
  EXPECT_EQ(r.bridged_seams, 0u);
  EXPECT_NEAR(PMP::volume(m), 1.0, 1e-12);

  std::string obj;
  for (int v = 0; v < 8; ++v) obj += "v " + std::to_string(v & 1) + " " + std::to_string((v >> 1) & 1) + " " + std::to_string((v >> 2) & 1) + "\n";
  for (const auto& q : cube_quads) obj += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " + std::to_string(q[2] + 1) + " " + std::to_string(q[3] + 1) + "\n";
  EXPECT_NEAR(PMP::volume(read_closed_mesh(write("cube.obj", obj))), 1.0, 1e-12);

  std::string ply = "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\nproperty double z\n"
                    "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  ply += cube_points;
  for (const auto& q : cube_quads) ply += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " + std::to_string(q[3]) + "\n";
  EXPECT_NEAR(PMP::volume(read_closed_mesh(write("cube.ply", ply))), 1.0, 1e-12);
}

TEST_F(Mesh_input, inward_cube_is_reoriented) {
  Mesh_repair_report r;
  const Surface_mesh m = read_closed_mesh(write("inward.off", cube_off(6, true)), &r);
  EXPECT_TRUE(r.reoriented);
  EXPECT_NEAR(PMP::volume(m), 1.0, 1e-12);
  const Mesh_shape shape(m);
  EXPECT_TRUE(shape.contains({0.5, 0.5, 0.5}));
  EXPECT_TRUE(shape.contains({0.5, 0.5, 1.0}));  // on the boundary: inside
  EXPECT_FALSE(shape.contains({0.5, 0.5, 1.0 + 1e-12}));
  EXPECT_TRUE((shape.project({0.5, 0.5, 2}) - Eigen::Vector3d(0.5, 0.5, 1)).norm() < 1e-12);
  EXPECT_TRUE((shape.normal({0.5, 0.5, 2}) - Eigen::Vector3d(0, 0, 1)).norm() < 1e-12);
  EXPECT_TRUE((shape.normal({-3, 0.5, 0.5}) - Eigen::Vector3d(-1, 0, 0)).norm() < 1e-12);
}

TEST_F(Mesh_input, unwelded_cube_is_welded) {
  std::string s = "OFF\n24 6 0\n";
  const double p[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  for (const auto& q : cube_quads)
    for (int k = 0; k < 4; ++k)
      s += std::to_string(p[q[k]][0]) + " " + std::to_string(p[q[k]][1]) + " " + std::to_string(p[q[k]][2]) + "\n";
  for (int f = 0; f < 6; ++f) s += "4 " + std::to_string(4 * f) + " " + std::to_string(4 * f + 1) + " " + std::to_string(4 * f + 2) + " " + std::to_string(4 * f + 3) + "\n";
  Mesh_repair_report r;
  const Surface_mesh m = read_closed_mesh(write("soup.off", s), &r);
  EXPECT_EQ(r.input_points, 24u);
  EXPECT_EQ(r.output_vertices, 8u);
  EXPECT_NEAR(PMP::volume(m), 1.0, 1e-12);
}

TEST_F(Mesh_input, several_components_bound_a_volume) {
  // Two disjoint cubes, the second inward: both end up outward.
  Mesh_repair_report r;
  Surface_mesh m = read_closed_mesh(write("two.off", two_cubes_off(5, 1, true)), &r);
  EXPECT_TRUE(r.reoriented);
  EXPECT_NEAR(PMP::volume(m), 9.0, 1e-12);
  // A cavity: a unit cube inside [0,2]^3, both given outward: the cavity is turned inward.
  m = read_closed_mesh(write("cavity.off", two_cubes_off(0.5, 1, false)), &r);
  EXPECT_TRUE(r.reoriented);
  EXPECT_NEAR(PMP::volume(m), 7.0, 1e-12);
  const Mesh_shape shape(m);
  EXPECT_FALSE(shape.contains({1, 1, 1}));
  EXPECT_TRUE(shape.contains({0.25, 1, 1}));
}

// ------------------------------------------------------------------ rejections
TEST_F(Mesh_input, open_mesh_is_rejected) {
  const std::string path = write("open.off", cube_off(5));
  expect_input_error([&] { read_closed_mesh(path); }, path, "mesh is not closed (4 border edges)");
}

TEST_F(Mesh_input, empty_and_bad_files_are_rejected) {
  const std::string empty = write("empty.off", "");
  expect_input_error([&] { read_closed_mesh(empty); }, empty, "empty file");
  const std::string none = write("none.off", "OFF\n0 0 0\n");
  expect_input_error([&] { read_closed_mesh(none); }, none, "empty mesh");
  std::string nan_text = cube_off();
  nan_text.replace(nan_text.find("1.000000 1.000000 1.000000"), 8, "nan");
  const std::string nan = write("nan.off", nan_text);
  expect_input_error([&] { read_closed_mesh(nan); }, nan, "");
  std::string inf_text = cube_off();
  inf_text.replace(inf_text.find("1.000000 1.000000 1.000000"), 8, "1e999");
  const std::string inf = write("inf.off", inf_text);
  expect_input_error([&] { read_closed_mesh(inf); }, inf, "");
  // A binary PLY carries the NaN through the parser: rejected by the finiteness check.
  {
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nanf("")}};
    for (const auto& p : xyz) ply.append(reinterpret_cast<const char*>(p), sizeof p);
    const int tris[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    for (const auto& t : tris) {
      ply.push_back(char(3));
      ply.append(reinterpret_cast<const char*>(t), sizeof t);
    }
    const std::string path = (dir_ / "nan.ply").string();
    std::ofstream(path, std::ios::binary) << ply;
    expect_input_error([&] { read_closed_mesh(path); }, path, "point 3 has a non-finite coordinate");
  }
  const std::string garbage = write("garbage.off", "this is not a mesh\n");
  expect_input_error([&] { read_closed_mesh(garbage); }, garbage, "cannot read the mesh");
  const std::string ext = write("cube.xyz", cube_off());
  expect_input_error([&] { read_closed_mesh(ext); }, ext, "cannot read the mesh");
  const std::string missing = (dir_ / "missing.off").string();
  expect_input_error([&] { read_closed_mesh(missing); }, missing, "no such file");
  const std::string bad_index = write("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  expect_input_error([&] { read_closed_mesh(bad_index); }, bad_index, "");
}

TEST_F(Mesh_input, non_manifold_soup_cannot_be_oriented) {
  // A tetrahedron plus a fifth triangle on its edge (0, 1): three faces on one edge.
  const std::string path =
      write("fin.off", "OFF\n5 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.5 -1 0.5\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n3 0 1 4\n");
  expect_input_error([&] { read_closed_mesh(path); }, path, "cannot be oriented consistently");
}

TEST(Mesh_shape_input, rejects_empty_and_open_meshes) {
  EXPECT_THROW(Mesh_shape{Surface_mesh{}}, Input_error);
  Surface_mesh tri;
  tri.add_face(tri.add_vertex({0, 0, 0}), tri.add_vertex({1, 0, 0}), tri.add_vertex({0, 1, 0}));
  EXPECT_THROW(Mesh_shape{tri}, Input_error);
}
