// OBJ (Wavefront): "v x y z" vertices and "f i j k ..." faces (i, i/t, i//n or i/t/n; 1-based,
// negative = relative to the last vertex); the other statements of the format are ignored,
// unknown ones rejected.
#include <algorithm>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_input_internal.h"

namespace dlap {
namespace internal {
namespace mesh_input {
namespace {

/// "v x y z" (more values are ignored): the point, numbered vertex_number in messages.
Point_3 parse_obj_vertex(const std::string& path, const std::string& where, const std::vector<std::string_view>& t,
                         std::size_t vertex_number) {
  if (t.size() < 4) fail(path, where + "a vertex needs three coordinates");
  double x[3];
  for (std::size_t a = 0; a < 3; ++a) {
    const Number r = parse_real(t[a + 1], x[a]);
    if (r == Number::not_a_number) fail(path, where + "'" + printable(t[a + 1]) + "' is not a number");
    if (r == Number::not_finite)
      fail(path, where + "vertex " + std::to_string(vertex_number) + " has the non-finite coordinate '" +
                     printable(t[a + 1]) + "'");
  }
  return {x[0], x[1], x[2]};
}

/// The largest positive vertex index of the faces and its line: checked against the number of
/// vertices at the end, since a face may come before its vertices.
struct Largest_index {
  std::size_t index = 0, line = 0;
};

/// "f v1 v2 ...": 0-based indices; relative ones resolved against the `n_points` read so far.
std::vector<std::size_t> parse_obj_face(const std::string& path, const std::string& where,
                                        const std::vector<std::string_view>& t, std::size_t n_points,
                                        std::size_t line, Largest_index& largest) {
  std::vector<std::size_t> polygon;
  polygon.reserve(t.size() - 1);
  for (std::size_t j = 1; j < t.size(); ++j) {
    const std::string_view v = t[j].substr(0, t[j].find('/'));  // i of i/t/n
    long long i = 0;
    if (!parse_integer(v, i)) fail(path, where + "'" + printable(t[j]) + "' is not a vertex reference");
    if (i == 0) fail(path, where + "vertex index 0 (OBJ indices start at 1)");
    if (i < 0) {
      if (-i > static_cast<long long>(n_points))
        fail(path, where + "the relative vertex index " + std::to_string(i) + " refers before the first vertex");
      polygon.push_back(n_points - std::size_t(-i));
    } else {
      if (std::size_t(i) > largest.index) largest = {std::size_t(i), line};
      polygon.push_back(std::size_t(i - 1));
    }
  }
  if (polygon.empty()) fail(path, where + "a face without vertices");
  return polygon;
}

bool is_ignored_obj_statement(std::string_view keyword) {
  static const char* const ignored[] = {
      "vt", "vn", "vp", "l", "p", "o", "g", "s", "mg", "usemtl", "mtllib", "bevel", "lod", "ctech", "c_interp",
      "usemap", "stech", "d_interp", "shadow_obj", "trace_obj", "cstype", "deg", "step", "bmat", "con", "curv",
      "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "bsp", "bzp", "cdc", "cdp", "res"};
  return std::find(std::begin(ignored), std::end(ignored), keyword) != std::end(ignored);
}

}  // namespace

Polygon_soup parse_obj(const std::string& path, std::string_view text) {
  Lines lines(text);
  std::string_view line;
  Polygon_soup soup;
  Largest_index largest;
  while (lines.next(line)) {
    const auto t = split(strip_comment(line));
    if (t.empty()) continue;
    const std::string where = at_line(lines.number());
    if (t[0] == "v")
      soup.points.push_back(parse_obj_vertex(path, where, t, soup.points.size()));
    else if (t[0] == "f")
      soup.polygons.push_back(parse_obj_face(path, where, t, soup.points.size(), lines.number(), largest));
    else if (!is_ignored_obj_statement(t[0]))
      fail(path, where + "unknown OBJ statement '" + printable(t[0]) + "'");
  }
  if (largest.index > soup.points.size())
    fail(path, at_line(largest.line) + "a face refers to vertex " + std::to_string(largest.index) +
                   ", but the file has " + std::to_string(soup.points.size()) + " vertices");
  return soup;
}

}  // namespace mesh_input
}  // namespace internal
}  // namespace dlap
