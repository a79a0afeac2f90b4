// Tests of dlap/io/mesh_input.h: tref.off, repairs and rejections of read_closed_mesh, and
// Mesh_shape (inside test against an independent winding number, projection, normals,
// concurrent calls, throughput).
#include "dlap/io/mesh_input.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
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

#include "dlap/support/errors.h"
#include "dlap/support/resources.h"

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
  // Vertex 7 is on line 10 (after the keyword and the counts).
  expect_input_error([&] { read_closed_mesh(nan); }, nan, "line 10: vertex 7 has the non-finite coordinate 'nan'");
  std::string inf_text = cube_off();
  inf_text.replace(inf_text.find("1.000000 1.000000 1.000000"), 8, "1e999");
  const std::string inf = write("inf.off", inf_text);
  // 1e999 overflows a double: not finite, not "not a number".
  expect_input_error([&] { read_closed_mesh(inf); }, inf, "line 10: vertex 7 has the non-finite coordinate '1e999'");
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
  expect_input_error([&] { read_closed_mesh(garbage); }, garbage, "not an OFF file");
  const std::string ext = write("cube.xyz", cube_off());
  expect_input_error([&] { read_closed_mesh(ext); }, ext, "cannot read the mesh");
  const std::string missing = (dir_ / "missing.off").string();
  expect_input_error([&] { read_closed_mesh(missing); }, missing, "no such file");
  const std::string bad_index = write("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  expect_input_error([&] { read_closed_mesh(bad_index); }, bad_index,
                     "line 6: face 0 refers to vertex 7, but there are 3 vertices (0 to 2)");
  // Finite coordinates whose volume overflows: said so, not "volume -nan".
  const std::string huge = write("huge.off", "OFF\n4 4 0\n0 0 0\n1e300 0 0\n0 1e300 0\n0 0 1e300\n"
                                             "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  expect_input_error([&] { read_closed_mesh(huge); }, huge,
                     "coordinates up to 1e+300 are too large: the enclosed volume overflows double precision");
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

// ------------------------------------------------------------------ strict parsing (issue 8)
// Every reader rejects truncated files, wrong magic or header, counts that overflow, sizes that
// disagree with the data, NaN and infinities, with a message naming the file and the problem.

struct Bad_case {
  std::string name, content, message;
};

/// Writes each case and expects Input_error naming the file and containing the message.
void expect_rejections(const fs::path& dir, const std::vector<Bad_case>& cases) {
  for (const Bad_case& c : cases) {
    const std::string path = (dir / c.name).string();
    {
      std::ofstream out(path, std::ios::binary);
      out.write(c.content.data(), std::streamsize(c.content.size()));
    }
    SCOPED_TRACE(c.name);
    expect_input_error([&] { read_closed_mesh(path); }, path, c.message);
  }
}

std::string be32(std::int32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = char((std::uint32_t(v) >> (8 * (3 - i))) & 0xff);
  return s;
}
std::string be_float(float f) {
  std::int32_t v;
  std::memcpy(&v, &f, 4);
  return be32(v);
}

/// A binary OFF tetrahedron (big-endian, as the format says).
std::string binary_off_tetra(std::int32_t nv = 4, std::int32_t nf = 4) {
  std::string s = "OFF BINARY\n" + be32(nv) + be32(nf) + be32(0);
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& q : p)
    for (float c : q) s += be_float(c);
  const int t[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (const auto& f : t) s += be32(3) + be32(f[0]) + be32(f[1]) + be32(f[2]) + be32(0);
  return s;
}

const char* tetra_ply_header =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
const char* tetra_ply_body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
const char* tetra_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

/// A prism over the polygon (x_i, y_i), z in [0, 1], caps as single polygons.
std::string prism_off(const std::vector<std::array<double, 2>>& base) {
  const std::size_t n = base.size();
  std::string s = "OFF\n" + std::to_string(2 * n) + " " + std::to_string(n + 2) + " 0\n";
  for (int z = 0; z < 2; ++z)
    for (const auto& b : base) s += std::to_string(b[0]) + " " + std::to_string(b[1]) + " " + std::to_string(z) + "\n";
  s += std::to_string(n);
  for (std::size_t i = n; i-- > 0;) s += " " + std::to_string(i);
  s += "\n" + std::to_string(n);
  for (std::size_t i = 0; i < n; ++i) s += " " + std::to_string(n + i);
  s += "\n";
  for (std::size_t i = 0; i < n; ++i)
    s += "4 " + std::to_string(i) + " " + std::to_string((i + 1) % n) + " " + std::to_string(n + (i + 1) % n) + " " +
         std::to_string(n + i) + "\n";
  return s;
}


TEST_F(Mesh_input, off_rejects_every_malformed_file_with_a_precise_message) {
  const std::string cube = cube_off();
  std::string short_faces = cube.substr(0, cube.rfind("4 0 4 6 2"));
  std::string nan_cube = cube, inf_cube = cube, huge_cube = cube, word_cube = cube;
  nan_cube.replace(nan_cube.find("1.000000 1.000000 1.000000"), 8, "nan");
  inf_cube.replace(inf_cube.find("1.000000 1.000000 1.000000"), 8, "-inf");
  huge_cube.replace(huge_cube.find("1.000000 1.000000 1.000000"), 8, "1e999");
  word_cube.replace(word_cube.find("1.000000 1.000000 1.000000"), 8, "one");
  expect_rejections(dir_, {
      {"magic.off", "OOF\n8 6 0\n" + cube.substr(cube.find("0.000000")), "not an OFF file: the first word must be OFF"},
      {"nocounts.off", "OFF\n", "the vertex and face counts are missing"},
      {"fewcounts.off", "OFF\n8\n0 0 0\n", "expected the counts 'vertices faces edges'"},
      {"overflow.off", "OFF\n99999999999 6 0\n0 0 0\n", "the count '99999999999' is not an integer from 0 to 2^31 - 1"},
      {"negative.off", "OFF\n-8 6 0\n0 0 0\n", "the count '-8' is not an integer"},
      {"huge.off", "OFF\n2000000000 2000000000 0\n0 0 0\n", "truncated OFF file: the header declares 2000000000 vertices"},
      {"cut_vertices.off", cube.substr(0, cube.find("0.000000 1.000000 1.000000")), "truncated OFF file"},
      {"cut_faces.off", short_faces, "the header declares 6 faces, the file ends after 4"},
      {"more.off", cube + "3 0 1 2\n", "data after the 8 vertices and 6 faces declared in the header"},
      {"nan.off", nan_cube, "vertex 7 has the non-finite coordinate 'nan'"},
      {"inf.off", inf_cube, "vertex 7 has the non-finite coordinate '-inf'"},
      {"overflowing_coordinate.off", huge_cube, "vertex 7 has the non-finite coordinate '1e999'"},
      {"word.off", word_cube, "line 10: vertex 7: 'one' is not a number"},
      {"two_coords.off", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "vertex 0 has 2 coordinates instead of 3"},
      {"w0.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 0\n0 1 0 1\n3 0 1 2\n", "vertex 1 has the homogeneous coordinate w = 0"},
      {"long_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n", "face 0 declares 4000000000 vertices but lists 3"},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n", "face 0 refers to vertex 9, but there are 3 vertices"},
      {"negative_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "face 0 refers to vertex -1"},
      {"real_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", "the vertex index '1.5' is not an integer"},
      {"count_word.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\nthree 0 1 2\n", "the vertex count 'three' is not a non-negative integer"},
      {"dim.off", "nOFF\n4 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "nOFF of dimension 4 is not supported"},
      {"binary_cut.off", binary_off_tetra().substr(0, 60), "truncated binary OFF"},
      {"binary_counts.off", binary_off_tetra(-4, 4), "binary OFF: negative count"},
      {"binary_huge.off", binary_off_tetra(4, 2000000000), "truncated binary OFF: the header declares 4 vertices and 2000000000 faces"},
      {"binary_trailing.off", binary_off_tetra() + "xyz", "3 bytes follow the 4 vertices and 4 faces declared in the header"},
  });
}

TEST_F(Mesh_input, off_variants_comments_colours_and_binary_are_read) {
  // Comments, the counts on the keyword line, colours after the coordinates and the indices.
  const std::string coff =
      "# made by hand\nCOFF 4 4 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255 # red\n0 1 0 0 0 255 255\n\n0 0 1 520 9 9 1\n"
      "3 0 2 1 0.5 0.5 0.5\n3 0 1 3\n# a comment between faces\n3 1 2 3 1 0 0\n3 0 3 2\n";
  Mesh_repair_report r;
  EXPECT_NEAR(PMP::volume(read_closed_mesh(write("colours.off", coff), &r)), 1.0 / 6, 1e-12);
  EXPECT_EQ(r.input_points, 4u);
  // Homogeneous coordinates: (2, 0, 0, 2) is (1, 0, 0).
  const std::string hom = "4OFF\n4 4 0\n0 0 0 1\n2 0 0 2\n0 3 0 3\n0 0 0.5 0.5\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  EXPECT_NEAR(PMP::volume(read_closed_mesh(write("hom.off", hom))), 1.0 / 6, 1e-12);
  // Binary OFF.
  const std::string path = (dir_ / "binary.off").string();
  {
    const std::string b = binary_off_tetra();
    std::ofstream(path, std::ios::binary).write(b.data(), std::streamsize(b.size()));
  }
  EXPECT_NEAR(PMP::volume(read_closed_mesh(path)), 1.0 / 6, 1e-7);
}

TEST_F(Mesh_input, ply_rejects_every_malformed_file_with_a_precise_message) {
  const std::string h = tetra_ply_header, body = tetra_ply_body;
  std::string nan_body = body, inf_body = body, big_body = body;
  nan_body.replace(nan_body.find("0 0 1"), 5, "0 0 nan");
  inf_body.replace(inf_body.find("0 0 1"), 5, "inf 0 1");
  big_body.replace(big_body.find("3 0 3 2"), 7, "300 0 3 2");
  std::string word_body = body;
  word_body.replace(word_body.find("0 1 0"), 5, "0 one 0");
  std::string swapped = h;
  swapped.replace(swapped.find("element vertex 4\n"), 17, "");
  swapped.insert(swapped.find("format ascii 1.0\n") + 17, "property float w\nelement vertex 4\n");
  // Binary little-endian: floats, then uchar count + int indices.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& q : p) bin.append(reinterpret_cast<const char*>(q), sizeof q);
  const int t[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (const auto& f : t) {
    bin.push_back(char(3));
    bin.append(reinterpret_cast<const char*>(f), sizeof f);
  }
  std::string bin_list = bin;
  bin_list[bin_list.size() - 13] = char(255);  // the last face claims 255 indices
  expect_rejections(dir_, {
      {"magic.ply", "plx\n" + h.substr(4) + body, "not a PLY file: the first line must be 'ply'"},
      {"format.ply", "ply\nformat text 1.0\n" + h.substr(h.find("element")) + body, "line 2: expected 'format ascii 1.0'"},
      {"noend.ply", h.substr(0, h.find("end_header")), "the PLY header has no end_header line"},
      {"before.ply", swapped + body, "line 3: a property comes before any element"},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty flot x\nend_header\n", "unknown property type 'flot'"},
      {"listtype.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n3 0 1 2\n",
       "the count type of a list must be an integer type, not 'float'"},
      {"keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 4\nend_header\n", "unknown PLY header keyword 'elemnt'"},
      {"count.ply", "ply\nformat ascii 1.0\nelement vertex -4\nend_header\n", "expected 'element NAME COUNT'"},
      {"huge.ply", "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n",
       "truncated PLY file: the header declares 4000000000 'vertex' elements"},
      {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", "no 'vertex' element with properties x, y and z"},
      {"noface.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n",
       "no 'face' element with a vertex_indices list"},
      {"cut.ply", h + body.substr(0, body.find("3 1 2 3")), "the data ends in 'face' element 2 of 4"},
      {"more.ply", h + body + "3 0 1 2\n", "data after the elements declared in the header"},
      {"nan.ply", h + nan_body, "line 13: point 3 has a non-finite coordinate (z = nan)"},
      {"inf.ply", h + inf_body, "point 3 has a non-finite coordinate (x = inf)"},
      {"uchar.ply", h + big_body, "'300' is not a valid uint8 value"},
      {"word.ply", h + word_body, "line 12: 'one' is not a number"},
      {"index.ply", h + body.substr(0, body.rfind("3 0 3 2")) + "3 0 3 7\n", "face 3 refers to vertex 7, but there are 4 vertices"},
      {"list.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n",
       "a list of 4000000000 values runs past the end of the file"},
      {"binary_cut.ply", bin.substr(0, bin.size() - 13), "the data ends in 'face' element 3 of 4"},
      {"binary_cut_list.ply", bin.substr(0, bin.size() - 5), "'face' element 3: a list of 3 values runs past the end"},
      {"binary_more.ply", bin + "x", "1 bytes follow the elements declared in the header"},
      {"binary_list.ply", bin_list, "a list of 255 values runs past the end of the file"},
  });
}

TEST_F(Mesh_input, ply_with_extra_elements_and_properties_is_read) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment extra properties and elements\nobj_info none\nelement vertex 4\n"
      "property double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty float quality\n"
      "element face 4\nproperty uchar flags\nproperty list uint8 uint32 vertex_index\nelement edge 1\n"
      "property int vertex1\nproperty int vertex2\nend_header\n"
      "0 0 0 255 nan\n1 0 0 0 0.5\n0 1 0 7 1\n0 0 1 9 inf\n0 3 0 2 1\n1 3 0 1 3\n0 3 1 2 3\n0 3 0 3 2\n0 1\n";
  EXPECT_NEAR(PMP::volume(read_closed_mesh(write("extra.ply", ply))), 1.0 / 6, 1e-12);
}

TEST_F(Mesh_input, obj_rejects_every_malformed_file_with_a_precise_message) {
  const std::string obj = tetra_obj;
  std::string nan_obj = obj, inf_obj = obj;
  nan_obj.replace(nan_obj.find("v 0 0 1"), 7, "v 0 0 nan");
  inf_obj.replace(inf_obj.find("v 0 0 1"), 7, "v 0 1e999 1");
  expect_rejections(dir_, {
      {"nan.obj", nan_obj, "line 4: vertex 3 has the non-finite coordinate 'nan'"},
      {"inf.obj", inf_obj, "line 4: vertex 3 has the non-finite coordinate '1e999'"},
      {"word.obj", "v 0 zero 0\n", "line 1: 'zero' is not a number"},
      {"short.obj", "v 0 0\n", "line 1: a vertex needs three coordinates"},
      {"zero.obj", obj + "f 0 1 2\n", "line 9: vertex index 0 (OBJ indices start at 1)"},
      {"range.obj", obj + "f 1 2 9\n", "line 9: a face refers to vertex 9, but the file has 4 vertices"},
      {"relative.obj", obj + "f -1 -2 -5\n", "the relative vertex index -5 refers before the first vertex"},
      {"token.obj", obj + "f 1 x 3\n", "'x' is not a vertex reference"},
      {"overflow.obj", obj + "f 1 2 99999999999999999999\n", "'99999999999999999999' is not a vertex reference"},
      {"empty_face.obj", obj + "f\n", "a face without vertices"},
      {"statement.obj", "this is not a mesh\n", "line 1: unknown OBJ statement 'this'"},
      {"binary.obj", std::string("\x89PNG\r\n\x1a\n", 8), "unknown OBJ statement '?PNG'"},
  });
  // Tolerated: other statements, comments, texture and normal references, relative indices.
  const std::string rich = "# tetra\nmtllib a.mtl\no tetra\ng g1\nv 0 0 0\nv 1 0 0 1\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n"
                           "usemtl m\ns off\nf 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\nf -3 -2 -1 # relative\nf 1/1 4/1 3/1\n";
  EXPECT_NEAR(PMP::volume(read_closed_mesh(write("rich.obj", rich))), 1.0 / 6, 1e-12);
}

TEST_F(Mesh_input, polygons_of_five_or_more_vertices_are_triangulated_or_rejected) {
  // A pentagonal prism (pentagon caps): 2 x 3 + 5 x 2 triangles, volume = area of the pentagon.
  std::vector<std::array<double, 2>> pentagon;
  for (int i = 0; i < 5; ++i) pentagon.push_back({std::cos(2 * M_PI * i / 5), std::sin(2 * M_PI * i / 5)});
  Mesh_repair_report r;
  const Surface_mesh prism = read_closed_mesh(write("prism.off", prism_off(pentagon)), &r);
  EXPECT_EQ(r.output_faces, 16u);
  EXPECT_NEAR(PMP::volume(prism), 2.5 * std::sin(2 * M_PI / 5), 1e-5);
  // A non-convex cap: an L-shaped hexagon of area 3.
  const Surface_mesh l = read_closed_mesh(write("l.off", prism_off({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}})));
  EXPECT_NEAR(PMP::volume(l), 3.0, 1e-5);
  EXPECT_TRUE(CGAL::is_closed(l));
  // A self-intersecting pentagon (found by the fuzzer: CGAL's triangulate_faces crashed on it).
  const std::string star = write("star.off", "OFF\n5 1 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n0 1 1\n5 0 2 3 1 4\n");
  expect_input_error([&] { read_closed_mesh(star); }, star, "polygon 0 (5 vertices) cannot be triangulated");
  // A pentagon whose vertex lies on another of its edges (it touches itself).
  const std::string touch = write("touch.off", "OFF\n5 1 0\n0 0 0\n2 0 0\n1 0 0\n1 1 0\n0 1 0\n5 0 1 2 3 4\n");
  expect_input_error([&] { read_closed_mesh(touch); }, touch, "cannot be triangulated");
}

TEST_F(Mesh_input, file_too_large_for_the_memory_limit_is_a_resource_error) {
  const std::string path = write("cube.off", cube_off());
  set_memory_limit_bytes(100);
  try {
    read_closed_mesh(path);
    ADD_FAILURE() << "no Resource_error";
  } catch (const Resource_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
  }
  set_memory_limit_bytes(0);
  EXPECT_NO_THROW(read_closed_mesh(path));
}

TEST_F(Mesh_input, zero_area_faces_are_removed_or_rejected) {
  // A tetrahedron whose edge (a, b) carries a point m and a zero-area triangle (b, a, m).
  const std::string path = write("sliver.off",
                                 "OFF\n5 6 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.5 0 0\n"
                                 "3 2 1 4\n3 0 2 4\n3 0 1 3\n3 1 2 3\n3 0 3 2\n3 1 0 4\n");
  Mesh_repair_report r;
  const Surface_mesh m = read_closed_mesh(path, &r);
  EXPECT_EQ(r.removed_degenerate_faces, 1u);
  EXPECT_NEAR(PMP::volume(m), 1.0 / 6, 1e-12);
  EXPECT_TRUE(CGAL::is_closed(m));
  const Mesh_shape shape(m);
  EXPECT_TRUE(shape.contains({0.5, 0, 0}));  // on the former sliver: a point of the surface
  // Mesh_shape refuses a mesh with a zero-area face (CGAL's inside test can loop on it).
  Surface_mesh sliver;
  std::vector<Surface_mesh::Vertex_index> v;
  for (const auto& p : {Point_3(0, 0, 0), Point_3(1, 0, 0), Point_3(0, 1, 0), Point_3(0, 0, 1), Point_3(0.5, 0, 0)})
    v.push_back(sliver.add_vertex(p));
  for (const auto& f : std::vector<std::array<int, 3>>{{2, 1, 4}, {0, 2, 4}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}, {1, 0, 4}})
    ASSERT_NE(sliver.add_face(v[f[0]], v[f[1]], v[f[2]]), Surface_mesh::null_face());
  ASSERT_TRUE(CGAL::is_closed(sliver));
  try {
    Mesh_shape{sliver};
    ADD_FAILURE() << "no Input_error";
  } catch (const Input_error& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate faces"), std::string::npos) << e.what();
  }
}

// make_closed_mesh: the repair of a file on polygons given in memory (the Python module's
// from_mesh): the inward cube is reoriented into the file's closed cube; bad indices and open
// soups are refused with the given name.
TEST(Mesh_input_arrays, repairs_like_the_file_reader) {
  std::vector<Point_3> points;
  for (int v = 0; v < 8; ++v) points.emplace_back(v & 1, (v >> 1) & 1, (v >> 2) & 1);
  std::vector<std::vector<std::size_t>> inward;
  for (const auto& q : cube_quads) inward.push_back({std::size_t(q[3]), std::size_t(q[2]), std::size_t(q[1]), std::size_t(q[0])});
  Mesh_repair_report report;
  const Surface_mesh m = make_closed_mesh(points, inward, "cube arrays", &report);
  EXPECT_TRUE(report.reoriented);
  EXPECT_EQ(report.output_vertices, 8u);
  EXPECT_EQ(report.output_faces, 12u);
  EXPECT_NEAR(PMP::volume(m), 1.0, 1e-12);
  std::vector<std::vector<std::size_t>> bad = inward;
  bad[0][0] = 8;
  EXPECT_THROW(
      {
        try {
          make_closed_mesh(points, bad, "cube arrays");
        } catch (const Input_error& e) {
          EXPECT_NE(std::string(e.what()).find("cube arrays: polygon 0 refers to point 8 of 8"), std::string::npos) << e.what();
          throw;
        }
      },
      Input_error);
  inward.pop_back();
  EXPECT_THROW(make_closed_mesh(points, inward, "open cube"), Input_error);
}

}  // namespace
