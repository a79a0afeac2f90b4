// Closed meshes in (see include/dlap/io/mesh_input.h and doc/input_formats.md).
#include "dlap/io/mesh_input.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include "dlap/support/errors.h"
#include "dlap/support/resources.h"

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

/// Faces whose three vertices are collinear (exact predicate).
std::size_t count_degenerate_faces(const Surface_mesh& m) {
  std::size_t n = 0;
  for (Face f : m.faces()) {
    const auto v = face_vertices(m, f);
    if (CGAL::collinear(m.point(v[0]), m.point(v[1]), m.point(v[2]))) ++n;
  }
  return n;
}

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

// ------------------------------------------------------------------ polygon soup parsers
// dlap parses OFF, PLY and OBJ itself, strictly, instead of CGAL::IO::read_polygon_soup.
// Fuzzing (fuzz/, doc/reliability.md) found that CGAL's readers trust the counts of a header
// (an OFF header "2000000000 2000000000 0" or a PLY face list of 4e9 entries allocates tens of
// GB from a file of a few bytes), read a PLY property declared before any element into an
// empty vector (a crash), cast out-of-range doubles to integers (undefined behaviour), and
// silently ignore data beyond the declared counts. These parsers check every count against
// the bytes left in the file before allocating, every index against the vertex count, every
// coordinate for finiteness, and name the line (text formats) or the element (binary PLY,
// binary OFF) of each problem.

struct Soup {
  std::vector<Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
};

/// A token as it may appear in a message: printable, at most 40 characters.
std::string shown(std::string_view t) {
  std::string s;
  for (char c : t.substr(0, 40)) s.push_back(std::isprint(static_cast<unsigned char>(c)) ? c : '?');
  if (t.size() > 40) s += "...";
  return s;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t b = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > b) tokens.push_back(line.substr(b, i - b));
  }
  return tokens;
}

enum class Number { ok, not_a_number, not_finite };

/// A real number token ("1", "-2.5e3", "nan", "inf"); a value that overflows is not finite.
Number parse_real(std::string_view t, double& value) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return Number::not_a_number;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ptr != t.data() + t.size()) return Number::not_a_number;
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: from_chars leaves value unchanged; strtod tells them apart.
    const double v = std::strtod(std::string(t).c_str(), nullptr);
    if (std::isfinite(v) && std::abs(v) < 1) {
      value = v;
      return Number::ok;
    }
    return Number::not_finite;
  }
  if (ec != std::errc()) return Number::not_a_number;
  return std::isfinite(value) ? Number::ok : Number::not_finite;
}

/// An integer token (decimal, optional sign).
bool parse_integer(std::string_view t, long long& value) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  return ec == std::errc() && ptr == t.data() + t.size();
}

/// The lines of a text file, with line numbers; '\r' before '\n' is dropped.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }
  std::size_t offset() const { return std::min(pos_, text_.size()); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0, number_ = 0;
};

std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

std::string at_line(std::size_t n) { return "line " + std::to_string(n) + ": "; }

// ------------------------------------------------------------------ OFF
/// Big-endian binary reader over the bytes of a file (binary OFF).
class Big_endian_bytes {
 public:
  Big_endian_bytes(std::string_view data, std::size_t pos) : data_(data), pos_(pos) {}
  std::size_t left() const { return data_.size() - pos_; }
  bool int32(std::int32_t& v) {
    std::uint32_t u;
    if (!word(u)) return false;
    v = static_cast<std::int32_t>(u);
    return true;
  }
  bool float32(double& v) {
    std::uint32_t u;
    if (!word(u)) return false;
    float f;
    std::memcpy(&f, &u, sizeof f);
    v = f;
    return true;
  }

 private:
  bool word(std::uint32_t& u) {
    if (left() < 4) return false;
    u = 0;
    for (int i = 0; i < 4; ++i) u = (u << 8) | static_cast<unsigned char>(data_[pos_ + i]);
    pos_ += 4;
    return true;
  }
  std::string_view data_;
  std::size_t pos_;
};

/// OFF (Geomview): keyword [ST][C][N][4][n]OFF, optional BINARY, then the counts
/// "vertices faces [edges]" (nOFF: the dimension first, which must be 3), one vertex per line
/// (x y z [w], then ignored normals, colours, texture coordinates), one face per line
/// ("k i_1 ... i_k", then ignored colours). '#' starts a comment. Same layout as CGAL's reader.
Soup parse_off(const std::string& path, std::string_view text) {
  Lines lines(text);
  std::string_view line;
  // The first line that is not blank or a comment holds the keyword.
  std::vector<std::string_view> tokens;
  while (tokens.empty()) {
    if (!lines.next(line)) fail(path, "not an OFF file (no OFF keyword)");
    tokens = split(strip_comment(line));
  }
  const std::string_view keyword = tokens[0];
  std::size_t k = 0;
  const auto prefix = [&](std::string_view p) {
    if (keyword.substr(k, p.size()) == p) k += p.size();
  };
  prefix("ST");
  const bool textures = k == 2;
  std::size_t before = k;
  prefix("C");
  const bool colors = k > before;
  before = k;
  prefix("N");
  const bool normals = k > before;
  before = k;
  prefix("4");
  const bool homogeneous = k > before;
  before = k;
  prefix("n");
  const bool dimensional = k > before;
  if (keyword.substr(k) != "OFF")
    fail(path, "not an OFF file: the first word must be OFF (with optional prefixes ST, C, N, 4, n), not '" +
                   shown(keyword) + "'");
  tokens.erase(tokens.begin());
  const bool binary = !tokens.empty() && tokens[0] == "BINARY";
  const std::size_t header_end = lines.offset();

  if (binary) {
    if (tokens.size() > 1) fail(path, at_line(lines.number()) + "unexpected '" + shown(tokens[1]) + "' after BINARY");
    if (textures || dimensional)
      fail(path, "binary OFF with texture coordinates (ST) or a dimension (n) is not supported");
    Big_endian_bytes in(text, header_end);
    std::int32_t nv = 0, nf = 0, ne = 0;
    if (!in.int32(nv) || !in.int32(nf) || !in.int32(ne)) fail(path, "truncated binary OFF: the counts are missing");
    if (nv < 0 || nf < 0 || ne < 0)
      fail(path, "binary OFF: negative count (" + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces, " +
                     std::to_string(ne) + " edges)");
    const std::size_t coords = homogeneous ? 4 : 3;
    const double needed = double(nv) * 4.0 * double(coords * (normals ? 2 : 1) + (colors ? 1 : 0)) + double(nf) * 8.0;
    if (needed > double(in.left()))
      fail(path, "truncated binary OFF: the header declares " + std::to_string(nv) + " vertices and " +
                     std::to_string(nf) + " faces, at least " + std::to_string(std::uint64_t(needed)) +
                     " bytes, but only " + std::to_string(in.left()) + " bytes follow");
    Soup soup;
    soup.points.reserve(std::size_t(nv));
    for (std::int32_t i = 0; i < nv; ++i) {
      double c[4] = {0, 0, 0, 1}, skip;
      bool ok = true;
      for (std::size_t a = 0; a < coords; ++a) ok = ok && in.float32(c[a]);
      for (std::size_t a = 0; normals && a < coords; ++a) ok = ok && in.float32(skip);
      std::int32_t n_colors = 0;
      if (colors) {
        ok = ok && in.int32(n_colors);
        if (ok && (n_colors < 0 || n_colors > 4))
          fail(path, "binary OFF: vertex " + std::to_string(i) + " has " + std::to_string(n_colors) +
                         " colour components (0 to 4)");
        for (std::int32_t a = 0; a < n_colors; ++a) ok = ok && in.float32(skip);
      }
      if (!ok) fail(path, "truncated binary OFF: the file ends in vertex " + std::to_string(i) + " of " + std::to_string(nv));
      if (homogeneous && c[3] == 0) fail(path, "point " + std::to_string(i) + " has the homogeneous coordinate w = 0");
      const Point_3 p(c[0] / c[3], c[1] / c[3], c[2] / c[3]);
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
        fail(path, "point " + std::to_string(i) + " has a non-finite coordinate");
      soup.points.push_back(p);
    }
    soup.polygons.reserve(std::size_t(nf));
    for (std::int32_t f = 0; f < nf; ++f) {
      std::int32_t n = 0;
      if (!in.int32(n)) fail(path, "truncated binary OFF: the file ends in face " + std::to_string(f) + " of " + std::to_string(nf));
      if (n < 0 || double(n) * 4.0 > double(in.left()))
        fail(path, "binary OFF: face " + std::to_string(f) + " declares " + std::to_string(n) +
                       " vertices, more than the file holds");
      std::vector<std::size_t> polygon(static_cast<std::size_t>(n));
      for (std::int32_t j = 0; j < n; ++j) {
        std::int32_t index = 0;
        in.int32(index);
        if (index < 0 || index >= nv)
          fail(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) + ", but there are " +
                         std::to_string(nv) + " vertices (0 to " + std::to_string(nv - 1) + ")");
        polygon[std::size_t(j)] = std::size_t(index);
      }
      std::int32_t n_colors = 0;
      if (!in.int32(n_colors)) fail(path, "truncated binary OFF: the file ends in face " + std::to_string(f) + " of " + std::to_string(nf));
      if (n_colors < 0 || n_colors > 4)
        fail(path, "binary OFF: face " + std::to_string(f) + " has " + std::to_string(n_colors) + " colour components (0 to 4)");
      double skip;
      for (std::int32_t a = 0; a < n_colors; ++a)
        if (!in.float32(skip)) fail(path, "truncated binary OFF: the file ends in face " + std::to_string(f) + " of " + std::to_string(nf));
      soup.polygons.push_back(std::move(polygon));
    }
    if (in.left() > 0)
      fail(path, std::to_string(in.left()) + " bytes follow the " + std::to_string(nv) + " vertices and " +
                     std::to_string(nf) + " faces declared in the header (wrong counts?)");
    return soup;
  }

  // ASCII. The counts: the rest of the keyword line, or the next line that is not blank.
  std::size_t counts_line = lines.number();
  while (tokens.empty()) {
    if (!lines.next(line)) fail(path, "truncated OFF file: the vertex and face counts are missing");
    tokens = split(strip_comment(line));
    counts_line = lines.number();
  }
  const std::size_t n_counts = tokens.size() - (dimensional ? 1 : 0);
  if (n_counts < 2 || n_counts > 3)
    fail(path, at_line(counts_line) + "expected the counts 'vertices faces edges'" +
                   std::string(dimensional ? " after the dimension" : "") + ", found " + std::to_string(tokens.size()) +
                   " values");
  long long counts[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < tokens.size(); ++i)
    if (!parse_integer(tokens[i], counts[i]) || counts[i] < 0 || counts[i] > std::numeric_limits<std::int32_t>::max())
      fail(path, at_line(counts_line) + "the count '" + shown(tokens[i]) + "' is not an integer from 0 to 2^31 - 1");
  const long long* c = counts;
  if (dimensional) {
    if (c[0] != 3) fail(path, at_line(counts_line) + "nOFF of dimension " + std::to_string(c[0]) + " is not supported (3 only)");
    ++c;
  }
  const std::size_t nv = std::size_t(c[0]), nf = std::size_t(c[1]);
  const std::size_t left = text.size() - lines.offset();
  // Each vertex line holds at least "x y z\n" (6 bytes), each face line "k\n" (2 bytes).
  const double needed = 6.0 * double(nv) + 2.0 * double(nf) - 1.0;
  if (needed > double(left))
    fail(path, "truncated OFF file: the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, at least " + std::to_string(std::uint64_t(needed)) + " bytes, but only " +
                   std::to_string(left) + " bytes follow");
  // Next line that holds something (not blank, not only a comment).
  const auto next_content = [&](std::vector<std::string_view>& t) {
    t.clear();
    while (t.empty()) {
      if (!lines.next(line)) return false;
      t = split(strip_comment(line));
    }
    return true;
  };
  Soup soup;
  soup.points.reserve(nv);
  const std::size_t coords = homogeneous ? 4 : 3;
  for (std::size_t i = 0; i < nv; ++i) {
    if (!next_content(tokens))
      fail(path, "truncated OFF file: the header declares " + std::to_string(nv) + " vertices, the file ends after " +
                     std::to_string(i));
    const std::string where = at_line(lines.number()) + "vertex " + std::to_string(i);
    if (tokens.size() < coords)
      fail(path, where + " has " + std::to_string(tokens.size()) + " coordinates instead of " + std::to_string(coords));
    double x[4] = {0, 0, 0, 1};
    for (std::size_t a = 0; a < coords; ++a) {
      const Number r = parse_real(tokens[a], x[a]);
      if (r == Number::not_a_number) fail(path, where + ": '" + shown(tokens[a]) + "' is not a number");
      if (r == Number::not_finite) fail(path, where + " has the non-finite coordinate '" + shown(tokens[a]) + "'");
    }
    if (homogeneous && x[3] == 0) fail(path, where + " has the homogeneous coordinate w = 0");
    const Point_3 p(x[0] / x[3], x[1] / x[3], x[2] / x[3]);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      fail(path, where + " has a non-finite coordinate (x / w overflows)");
    soup.points.push_back(p);
  }
  soup.polygons.reserve(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!next_content(tokens))
      fail(path, "truncated OFF file: the header declares " + std::to_string(nf) + " faces, the file ends after " +
                     std::to_string(f));
    const std::string where = at_line(lines.number()) + "face " + std::to_string(f);
    long long n = 0;
    if (!parse_integer(tokens[0], n) || n < 0)
      fail(path, where + ": the vertex count '" + shown(tokens[0]) + "' is not a non-negative integer");
    if (std::size_t(n) > tokens.size() - 1)
      fail(path, where + " declares " + std::to_string(n) + " vertices but lists " + std::to_string(tokens.size() - 1));
    std::vector<std::size_t> polygon(static_cast<std::size_t>(n));
    for (std::size_t j = 0; j < std::size_t(n); ++j) {
      long long index = 0;
      if (!parse_integer(tokens[j + 1], index))
        fail(path, where + ": the vertex index '" + shown(tokens[j + 1]) + "' is not an integer");
      if (index < 0 || std::size_t(index) >= nv)
        fail(path, where + " refers to vertex " + std::to_string(index) + ", but there are " + std::to_string(nv) +
                       " vertices" + (nv > 0 ? " (0 to " + std::to_string(nv - 1) + ")" : std::string()));
      polygon[j] = std::size_t(index);
    }
    soup.polygons.push_back(std::move(polygon));
  }
  if (next_content(tokens))
    fail(path, at_line(lines.number()) + "data after the " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces declared in the header (wrong counts?)");
  return soup;
}

// ------------------------------------------------------------------ PLY
enum class Ply_type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool ply_type_of(std::string_view name, Ply_type& t) {
  static const std::pair<const char*, Ply_type> names[] = {
      {"char", Ply_type::int8},     {"int8", Ply_type::int8},       {"uchar", Ply_type::uint8},
      {"uint8", Ply_type::uint8},   {"short", Ply_type::int16},     {"int16", Ply_type::int16},
      {"ushort", Ply_type::uint16}, {"uint16", Ply_type::uint16},   {"int", Ply_type::int32},
      {"int32", Ply_type::int32},   {"uint", Ply_type::uint32},     {"uint32", Ply_type::uint32},
      {"float", Ply_type::float32}, {"float32", Ply_type::float32}, {"double", Ply_type::float64},
      {"float64", Ply_type::float64}};
  for (const auto& [n, type] : names)
    if (name == n) {
      t = type;
      return true;
    }
  return false;
}

std::size_t ply_size(Ply_type t) {
  switch (t) {
    case Ply_type::int8: case Ply_type::uint8: return 1;
    case Ply_type::int16: case Ply_type::uint16: return 2;
    case Ply_type::int32: case Ply_type::uint32: case Ply_type::float32: return 4;
    case Ply_type::float64: return 8;
  }
  return 1;
}

bool ply_is_integer(Ply_type t) { return t != Ply_type::float32 && t != Ply_type::float64; }

struct Ply_property {
  std::string name;
  bool list = false;
  Ply_type count_type = Ply_type::uint8, type = Ply_type::float32;
};

struct Ply_element {
  std::string name;
  std::size_t count = 0;
  std::vector<Ply_property> properties;
  std::size_t line = 0;
};

/// Reads the values of a PLY body, ASCII or binary, in order.
class Ply_values {
 public:
  Ply_values(const std::string& path, std::string_view body, int format)
      : path_(path), body_(body), format_(format) {}

  /// The next value as a double; false at the end of the data. Integer types are range-checked
  /// (ASCII); `finite` is false for a float that is NaN or infinite.
  bool next(Ply_type t, double& value, bool& finite) {
    finite = true;
    if (format_ == 0) {
      std::string_view token;
      if (!next_token(token)) return false;
      if (ply_is_integer(t)) {
        long long v = 0;
        if (!parse_integer(token, v) || !in_range(t, v))
          fail(path_, at_line(line_) + "'" + shown(token) + "' is not a valid " + type_name(t) + " value");
        value = double(v);
      } else {
        const Number r = parse_real(token, value);
        if (r == Number::not_a_number) fail(path_, at_line(line_) + "'" + shown(token) + "' is not a number");
        finite = r == Number::ok;
      }
      return true;
    }
    const std::size_t n = ply_size(t);
    if (body_.size() - pos_ < n) return false;
    unsigned char b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < n; ++i)
      b[i] = static_cast<unsigned char>(body_[pos_ + (format_ == 1 ? i : n - 1 - i)]);  // little-endian order
    pos_ += n;
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < n; ++i) u |= std::uint64_t(b[i]) << (8 * i);
    switch (t) {
      case Ply_type::int8: value = double(static_cast<std::int8_t>(u)); break;
      case Ply_type::uint8: value = double(u); break;
      case Ply_type::int16: value = double(static_cast<std::int16_t>(u)); break;
      case Ply_type::uint16: value = double(u); break;
      case Ply_type::int32: value = double(static_cast<std::int32_t>(u)); break;
      case Ply_type::uint32: value = double(u); break;
      case Ply_type::float32: {
        const std::uint32_t u32 = static_cast<std::uint32_t>(u);
        float f;
        std::memcpy(&f, &u32, sizeof f);
        value = f;
        break;
      }
      case Ply_type::float64: std::memcpy(&value, &u, sizeof value); break;
    }
    finite = std::isfinite(value);
    return true;
  }

  /// Bytes not read yet.
  std::size_t left() const { return body_.size() - pos_; }
  /// True when only whitespace is left (ASCII) or nothing (binary).
  bool at_end() {
    if (format_ != 0) return pos_ == body_.size();
    skip_space();
    return pos_ == body_.size();
  }
  std::size_t line() const { return line_; }
  void set_first_line(std::size_t line) { line_ = line; }

  static std::string type_name(Ply_type t) {
    switch (t) {
      case Ply_type::int8: return "int8";
      case Ply_type::uint8: return "uint8";
      case Ply_type::int16: return "int16";
      case Ply_type::uint16: return "uint16";
      case Ply_type::int32: return "int32";
      case Ply_type::uint32: return "uint32";
      case Ply_type::float32: return "float32";
      case Ply_type::float64: return "float64";
    }
    return "?";
  }

 private:
  static bool in_range(Ply_type t, long long v) {
    switch (t) {
      case Ply_type::int8: return v >= -128 && v <= 127;
      case Ply_type::uint8: return v >= 0 && v <= 255;
      case Ply_type::int16: return v >= -32768 && v <= 32767;
      case Ply_type::uint16: return v >= 0 && v <= 65535;
      case Ply_type::int32: return v >= -2147483648LL && v <= 2147483647LL;
      case Ply_type::uint32: return v >= 0 && v <= 4294967295LL;
      default: return true;
    }
  }
  void skip_space() {
    while (pos_ < body_.size() && is_space(body_[pos_])) {
      if (body_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  bool next_token(std::string_view& token) {
    skip_space();
    if (pos_ == body_.size()) return false;
    const std::size_t b = pos_;
    while (pos_ < body_.size() && !is_space(body_[pos_])) ++pos_;
    token = body_.substr(b, pos_ - b);
    return true;
  }

  const std::string& path_;
  std::string_view body_;
  int format_;  // 0 ascii, 1 binary little-endian, 2 binary big-endian
  std::size_t pos_ = 0, line_ = 1;
};

/// PLY (Stanford): the "vertex" element's x, y, z properties and the "face" element's
/// vertex_indices (or vertex_index) list; every other element and property is read and ignored.
Soup parse_ply(const std::string& path, std::string_view text) {
  Lines lines(text);
  std::string_view line;
  if (!lines.next(line) || split(line).empty() || split(line)[0] != "ply" || split(line).size() != 1)
    fail(path, "not a PLY file: the first line must be 'ply'");
  int format = -1;
  if (lines.next(line)) {
    const auto t = split(line);
    if (t.size() == 3 && t[0] == "format") {
      if (t[1] == "ascii") format = 0;
      if (t[1] == "binary_little_endian") format = 1;
      if (t[1] == "binary_big_endian") format = 2;
    }
  }
  if (format < 0)
    fail(path, at_line(2) + "expected 'format ascii 1.0', 'format binary_little_endian 1.0' or "
                            "'format binary_big_endian 1.0'");
  std::vector<Ply_element> elements;
  bool ended = false;
  while (!ended && lines.next(line)) {
    const auto t = split(line);
    const std::string where = at_line(lines.number());
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") {
      ended = true;
    } else if (t[0] == "element") {
      long long count = 0;
      if (t.size() != 3 || !parse_integer(t[2], count) || count < 0)
        fail(path, where + "expected 'element NAME COUNT' with a non-negative integer COUNT");
      elements.push_back({std::string(t[1]), std::size_t(count), {}, lines.number()});
    } else if (t[0] == "property") {
      if (elements.empty()) fail(path, where + "a property comes before any element");
      Ply_property p;
      if (t.size() == 5 && t[1] == "list") {
        p.list = true;
        if (!ply_type_of(t[2], p.count_type) || !ply_is_integer(p.count_type))
          fail(path, where + "the count type of a list must be an integer type, not '" + shown(t[2]) + "'");
        if (!ply_type_of(t[3], p.type)) fail(path, where + "unknown property type '" + shown(t[3]) + "'");
        p.name = std::string(t[4]);
      } else if (t.size() == 3 && t[1] != "list") {
        if (!ply_type_of(t[1], p.type)) fail(path, where + "unknown property type '" + shown(t[1]) + "'");
        p.name = std::string(t[2]);
      } else {
        fail(path, where + "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      fail(path, where + "unknown PLY header keyword '" + shown(t[0]) + "'");
    }
  }
  if (!ended) fail(path, "the PLY header has no end_header line (truncated file?)");

  const Ply_element* vertex = nullptr;
  const Ply_element* face = nullptr;
  int xyz[3] = {-1, -1, -1}, indices = -1;
  for (const Ply_element& e : elements) {
    if (e.count > 0 && e.properties.empty())
      fail(path, at_line(e.line) + "element '" + shown(e.name) + "' has no properties");
    if (e.name == "vertex" && !vertex) {
      vertex = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        for (int a = 0; a < 3; ++a)
          if (e.properties[i].name == std::string(1, char('x' + a)) && !e.properties[i].list) xyz[a] = int(i);
    }
    if (e.name == "face" && !face) {
      face = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if ((e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index") &&
            e.properties[i].list && indices < 0)
          indices = int(i);
    }
  }
  if (!vertex || xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
    fail(path, "the PLY header declares no 'vertex' element with properties x, y and z");
  if (!face || indices < 0) fail(path, "the PLY header declares no 'face' element with a vertex_indices list");
  if (!ply_is_integer(face->properties[std::size_t(indices)].type))
    fail(path, "the face vertex_indices list must have an integer type");

  const std::string_view body = text.substr(lines.offset());
  // Memory guard: every row needs at least a byte per scalar and per list count (binary), or
  // two characters per value (ASCII).
  for (const Ply_element& e : elements) {
    double row = 0;
    for (const Ply_property& p : e.properties) row += format == 0 ? 2.0 : double(ply_size(p.list ? p.count_type : p.type));
    if (double(e.count) * row > double(body.size()) + 1.0)
      fail(path, "truncated PLY file: the header declares " + std::to_string(e.count) + " '" + shown(e.name) +
                     "' elements, at least " + std::to_string(std::uint64_t(double(e.count) * row)) + " bytes, but only " +
                     std::to_string(body.size()) + " bytes follow the header");
  }

  Ply_values values(path, body, format);
  values.set_first_line(lines.number() + 1);
  Soup soup;
  soup.points.reserve(vertex->count);
  soup.polygons.reserve(face->count);
  for (const Ply_element& e : elements) {
    const bool is_vertex = &e == vertex, is_face = &e == face;
    for (std::size_t r = 0; r < e.count; ++r) {
      double x[3] = {0, 0, 0};
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const Ply_property& p = e.properties[i];
        const auto truncated = [&] {
          fail(path, "truncated PLY file: the data ends in '" + shown(e.name) + "' element " + std::to_string(r) +
                         " of " + std::to_string(e.count));
        };
        double v = 0;
        bool finite = true;
        if (!p.list) {
          if (!values.next(p.type, v, finite)) truncated();
          for (int a = 0; a < 3; ++a)
            if (is_vertex && int(i) == xyz[a]) {
              if (!finite)
                fail(path, (format == 0 ? at_line(values.line()) : std::string()) + "point " + std::to_string(r) +
                               " has a non-finite coordinate (" + char('x' + a) + " = " + std::to_string(v) + ")");
              x[a] = v;
            }
          continue;
        }
        if (!values.next(p.count_type, v, finite)) truncated();
        if (v < 0 || v * double(format == 0 ? 2 : ply_size(p.type)) > double(values.left()) + 1.0)
          fail(path, (format == 0 ? at_line(values.line()) : std::string()) + "'" + shown(e.name) + "' element " +
                         std::to_string(r) + ": a list of " + std::to_string(std::int64_t(v)) +
                         " values runs past the end of the file");
        const std::size_t n = std::size_t(v);
        std::vector<std::size_t> polygon;
        if (is_face && int(i) == indices) polygon.reserve(n);
        for (std::size_t j = 0; j < n; ++j) {
          if (!values.next(p.type, v, finite)) truncated();
          if (is_face && int(i) == indices) {
            if (!(v >= 0 && v < double(vertex->count)))
              fail(path, (format == 0 ? at_line(values.line()) : std::string()) + "face " + std::to_string(r) +
                             " refers to vertex " + std::to_string(std::int64_t(v)) + ", but there are " +
                             std::to_string(vertex->count) + " vertices");
            polygon.push_back(std::size_t(v));
          }
        }
        if (is_face && int(i) == indices) soup.polygons.push_back(std::move(polygon));
      }
      if (is_vertex) soup.points.emplace_back(x[0], x[1], x[2]);
    }
  }
  if (!values.at_end())
    fail(path, (format == 0 ? at_line(values.line()) + "data after the elements declared in the header"
                            : std::to_string(values.left()) + " bytes follow the elements declared in the header") +
                   " (wrong counts?)");
  return soup;
}

// ------------------------------------------------------------------ OBJ
/// OBJ (Wavefront): "v x y z" vertices and "f i j k ..." faces (i, i/t, i//n or i/t/n; 1-based,
/// negative = relative to the last vertex); the other statements are ignored.
Soup parse_obj(const std::string& path, std::string_view text) {
  static const char* const ignored[] = {
      "vt", "vn", "vp", "l", "p", "o", "g", "s", "mg", "usemtl", "mtllib", "bevel", "lod", "ctech", "c_interp",
      "usemap", "stech", "d_interp", "shadow_obj", "trace_obj", "cstype", "deg", "step", "bmat", "con", "curv",
      "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "bsp", "bzp", "cdc", "cdp", "res"};
  Lines lines(text);
  std::string_view line;
  Soup soup;
  std::size_t max_index = 0, max_index_line = 0;
  while (lines.next(line)) {
    const auto t = split(strip_comment(line));
    if (t.empty()) continue;
    const std::string where = at_line(lines.number());
    if (t[0] == "v") {
      if (t.size() < 4) fail(path, where + "a vertex needs three coordinates");
      double x[3];
      for (int a = 0; a < 3; ++a) {
        const Number r = parse_real(t[std::size_t(a) + 1], x[a]);
        if (r == Number::not_a_number) fail(path, where + "'" + shown(t[std::size_t(a) + 1]) + "' is not a number");
        if (r == Number::not_finite)
          fail(path, where + "vertex " + std::to_string(soup.points.size()) + " has the non-finite coordinate '" +
                         shown(t[std::size_t(a) + 1]) + "'");
      }
      soup.points.emplace_back(x[0], x[1], x[2]);
    } else if (t[0] == "f") {
      std::vector<std::size_t> polygon;
      polygon.reserve(t.size() - 1);
      for (std::size_t j = 1; j < t.size(); ++j) {
        const std::string_view v = t[j].substr(0, t[j].find('/'));
        long long i = 0;
        if (!parse_integer(v, i)) fail(path, where + "'" + shown(t[j]) + "' is not a vertex reference");
        if (i == 0) fail(path, where + "vertex index 0 (OBJ indices start at 1)");
        if (i < 0) {
          if (-i > static_cast<long long>(soup.points.size()))
            fail(path, where + "the relative vertex index " + std::to_string(i) + " refers before the first vertex");
          polygon.push_back(soup.points.size() - std::size_t(-i));
        } else {
          if (std::size_t(i) > max_index) {
            max_index = std::size_t(i);
            max_index_line = lines.number();
          }
          polygon.push_back(std::size_t(i - 1));
        }
      }
      if (polygon.empty()) fail(path, where + "a face without vertices");
      soup.polygons.push_back(std::move(polygon));
    } else if (std::find(std::begin(ignored), std::end(ignored), t[0]) == std::end(ignored)) {
      fail(path, where + "unknown OBJ statement '" + shown(t[0]) + "'");
    }
  }
  if (max_index > soup.points.size())
    fail(path, at_line(max_index_line) + "a face refers to vertex " + std::to_string(max_index) + ", but the file has " +
                   std::to_string(soup.points.size()) + " vertices");
  return soup;
}

bool has_extension(const std::string& path, const std::string& ext) {
  if (path.size() < ext.size()) return false;
  for (std::size_t i = 0; i < ext.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) != ext[i]) return false;
  return true;
}

/// Reads the file (checked against the memory limit with the soup it will become) and parses it.
Soup read_polygon_soup(const std::string& path, std::uintmax_t file_size) {
  const bool off = has_extension(path, ".off"), ply = has_extension(path, ".ply"), obj = has_extension(path, ".obj");
  if (!off && !ply && !obj) fail(path, "cannot read the mesh: unknown file extension (use .off, .ply or .obj)");
  // The soup takes at most about 6 times the bytes of the file (a 13-byte binary PLY triangle
  // becomes a 3-index vector of about 64 bytes with its allocation).
  check_memory(7.0 * double(file_size), path + ": reading a mesh file of " + format_bytes(double(file_size)));
  std::string text(static_cast<std::size_t>(file_size), '\0');
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot open for reading");
    in.read(text.data(), std::streamsize(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
  }
  if (off) return parse_off(path, text);
  if (ply) return parse_ply(path, text);
  return parse_obj(path, text);
}

// ------------------------------------------------------------------ polygons of 5+ vertices
// CGAL's triangulate_faces triangulates such a face by a constrained Delaunay triangulation of
// the face projected on its plane, and crashes (fuzzing found it; an assertion without NDEBUG)
// when the projected polygon is not simple: crossing constraints create vertices it cannot map
// back. Here the polygon is projected along the dominant axis of its Newell normal and
// triangulated by a CDT that refuses crossing constraints; a polygon that is not simple in that
// projection is rejected. Quadrilaterals are left to triangulate_faces (a diagonal split).
struct Cdt_vertex_info {
  std::size_t index = std::numeric_limits<std::size_t>::max();
};
struct Cdt_face_info {
  int nesting = -1;
};
using Cdt_vb = CGAL::Triangulation_vertex_base_with_info_2<Cdt_vertex_info, Kernel>;
using Cdt_fb = CGAL::Constrained_triangulation_face_base_2<Kernel, CGAL::Triangulation_face_base_with_info_2<Cdt_face_info, Kernel>>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<Cdt_vb, Cdt_fb>,
                                                       CGAL::No_constraint_intersection_tag>;

/// Triangles (indices into `poly`) of the simple polygon `poly`, oriented like it; false if the
/// polygon is not simple in the projection, or has no area.
bool triangulate_polygon(const std::vector<Point_3>& points, const std::vector<std::size_t>& poly,
                         std::vector<std::array<std::size_t, 3>>& triangles) {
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
  if (!(std::abs(n[axis]) > 0) || !std::isfinite(n[axis])) return false;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  Cdt cdt;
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
  if (constrained != k) return false;  // a vertex lies on another edge
  // Nesting level of each face: the fewest constrained edges crossed from the infinite face
  // (0-1 breadth-first search); odd levels are inside.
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

/// Replaces every polygon of 5 or more vertices by its triangles; Input_error if one is not simple.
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

}  // namespace

Surface_mesh read_closed_mesh(const std::string& path, Mesh_repair_report* report) {
  std::uintmax_t file_size = 0;
  {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) fail(path, "cannot open: no such file");
    if (!std::filesystem::is_regular_file(path, ec)) fail(path, "cannot open: not a regular file");
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail(path, "cannot open for reading");
    if (probe.peek() == std::char_traits<char>::eof()) fail(path, "empty file");
    file_size = std::filesystem::file_size(path, ec);
    if (ec) fail(path, "cannot open: " + ec.message());
  }

  Soup soup = read_polygon_soup(path, file_size);
  std::vector<Point_3>& points = soup.points;
  std::vector<std::vector<std::size_t>>& polygons = soup.polygons;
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
  triangulate_large_polygons(path, points, polygons);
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

  // Zero-area triangles (three collinear vertices) have no normal, and CGAL's inside test
  // (Side_of_triangle_mesh) loops forever on a point lying on one (fuzzing found it): remove
  // them (PMP::remove_degenerate_faces, edge collapses and flips) or reject the mesh.
  if (const std::size_t degenerate = count_degenerate_faces(mesh)) {
    const bool removed = PMP::remove_degenerate_faces(mesh);
    if (mesh.has_garbage()) mesh.collect_garbage();
    if (!removed || mesh.is_empty() || count_degenerate_faces(mesh) > 0 || !CGAL::is_triangle_mesh(mesh) ||
        count_border_edges(mesh) > 0)
      fail(path, std::to_string(degenerate) +
                     " degenerate faces (three collinear vertices, no area) that cannot be removed without opening "
                     "the mesh");
    rep.removed_degenerate_faces = degenerate;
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
    // A point on a zero-area face makes CGAL's inside test loop forever.
    if (const std::size_t degenerate = count_degenerate_faces(mesh))
      throw Input_error("Mesh_shape: the mesh has " + std::to_string(degenerate) +
                        " degenerate faces (three collinear vertices); read_closed_mesh() removes them");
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
