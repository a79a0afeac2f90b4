// OFF (Geomview), ASCII and binary: keyword [ST][C][N][4][n]OFF, optional BINARY, then the
// counts "vertices faces [edges]" (nOFF: the dimension first, which must be 3), one vertex per
// line (x y z [w], then ignored normals, colours, texture coordinates), one face per line
// ("k i_1 ... i_k", then ignored colours). '#' starts a comment. Same layout as CGAL's reader.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_input_internal.h"

namespace dlap {
namespace internal {
namespace mesh_input {
namespace {

/// What the prefixes of the OFF keyword and the word after it declare.
struct Off_layout {
  bool textures = false;     // ST: texture coordinates after each vertex
  bool colors = false;       // C: a colour after each vertex
  bool normals = false;      // N: a normal after each vertex
  bool homogeneous = false;  // 4: x y z w
  bool dimensional = false;  // n: the dimension before the counts
  bool binary = false;       // "OFF BINARY"
  std::size_t coordinates() const { return homogeneous ? 4 : 3; }
};

/// Reads the keyword line; `tokens` keeps what follows the keyword on it (BINARY, counts).
Off_layout parse_off_keyword(const std::string& path, Lines& lines, std::vector<std::string_view>& tokens) {
  // The first line that is not blank or a comment holds the keyword.
  if (!lines.next_content(tokens)) fail(path, "not an OFF file (no OFF keyword)");
  const std::string_view keyword = tokens[0];
  std::size_t k = 0;
  // True (and consumed) when the keyword continues with p.
  const auto prefix = [&](std::string_view p) {
    if (keyword.substr(k, p.size()) != p) return false;
    k += p.size();
    return true;
  };
  Off_layout layout;
  layout.textures = prefix("ST");
  layout.colors = prefix("C");
  layout.normals = prefix("N");
  layout.homogeneous = prefix("4");
  layout.dimensional = prefix("n");
  if (keyword.substr(k) != "OFF")
    fail(path, "not an OFF file: the first word must be OFF (with optional prefixes ST, C, N, 4, n), not '" +
                   printable(keyword) + "'");
  tokens.erase(tokens.begin());
  layout.binary = !tokens.empty() && tokens[0] == "BINARY";
  return layout;
}

// ------------------------------------------------------------------ binary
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

/// The vertex of index i: coordinates, then the skipped normal and colour.
Point_3 read_binary_off_vertex(const std::string& path, Big_endian_bytes& in, const Off_layout& layout,
                               std::int32_t i, std::int32_t nv) {
  const std::size_t coords = layout.coordinates();
  double c[4] = {0, 0, 0, 1}, skip;
  bool ok = true;
  for (std::size_t a = 0; a < coords; ++a) ok = ok && in.float32(c[a]);
  for (std::size_t a = 0; layout.normals && a < coords; ++a) ok = ok && in.float32(skip);
  if (layout.colors) {
    std::int32_t n_colors = 0;
    ok = ok && in.int32(n_colors);
    if (ok && (n_colors < 0 || n_colors > 4))
      fail(path, "binary OFF: vertex " + std::to_string(i) + " has " + std::to_string(n_colors) +
                     " colour components (0 to 4)");
    for (std::int32_t a = 0; a < n_colors; ++a) ok = ok && in.float32(skip);
  }
  if (!ok) fail(path, "truncated binary OFF: the file ends in vertex " + std::to_string(i) + " of " + std::to_string(nv));
  if (layout.homogeneous && c[3] == 0) fail(path, "point " + std::to_string(i) + " has the homogeneous coordinate w = 0");
  const Point_3 p(c[0] / c[3], c[1] / c[3], c[2] / c[3]);
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
    fail(path, "point " + std::to_string(i) + " has a non-finite coordinate");
  return p;
}

/// The face of index f: "k i_1 ... i_k", then the skipped colour.
std::vector<std::size_t> read_binary_off_face(const std::string& path, Big_endian_bytes& in, std::int32_t f,
                                              std::int32_t nf, std::int32_t nv) {
  const auto truncated = [&] {
    fail(path, "truncated binary OFF: the file ends in face " + std::to_string(f) + " of " + std::to_string(nf));
  };
  std::int32_t n = 0;
  if (!in.int32(n)) truncated();
  if (n < 0 || double(n) * 4.0 > double(in.left()))
    fail(path, "binary OFF: face " + std::to_string(f) + " declares " + std::to_string(n) +
                   " vertices, more than the file holds");
  std::vector<std::size_t> polygon(static_cast<std::size_t>(n));
  for (std::int32_t j = 0; j < n; ++j) {
    std::int32_t index = 0;
    in.int32(index);  // cannot fail: the bytes were counted above
    if (index < 0 || index >= nv)
      fail(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) + ", but there are " +
                     std::to_string(nv) + " vertices (0 to " + std::to_string(nv - 1) + ")");
    polygon[std::size_t(j)] = std::size_t(index);
  }
  std::int32_t n_colors = 0;
  if (!in.int32(n_colors)) truncated();
  if (n_colors < 0 || n_colors > 4)
    fail(path, "binary OFF: face " + std::to_string(f) + " has " + std::to_string(n_colors) + " colour components (0 to 4)");
  double skip;
  for (std::int32_t a = 0; a < n_colors; ++a)
    if (!in.float32(skip)) truncated();
  return polygon;
}

/// The body of a binary OFF file, from the byte after the keyword line.
Polygon_soup parse_binary_off(const std::string& path, std::string_view text, std::size_t header_end,
                              const Off_layout& layout) {
  Big_endian_bytes in(text, header_end);
  std::int32_t nv = 0, nf = 0, ne = 0;
  if (!in.int32(nv) || !in.int32(nf) || !in.int32(ne)) fail(path, "truncated binary OFF: the counts are missing");
  if (nv < 0 || nf < 0 || ne < 0)
    fail(path, "binary OFF: negative count (" + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces, " +
                   std::to_string(ne) + " edges)");
  // Memory guard: 4 bytes per float of a vertex (and a colour count), 8 per face at least.
  const double needed =
      double(nv) * 4.0 * double(layout.coordinates() * (layout.normals ? 2 : 1) + (layout.colors ? 1 : 0)) +
      double(nf) * 8.0;
  if (needed > double(in.left()))
    fail(path, "truncated binary OFF: the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, at least " + std::to_string(std::uint64_t(needed)) + " bytes, but only " +
                   std::to_string(in.left()) + " bytes follow");
  Polygon_soup soup;
  soup.points.reserve(std::size_t(nv));
  for (std::int32_t i = 0; i < nv; ++i) soup.points.push_back(read_binary_off_vertex(path, in, layout, i, nv));
  soup.polygons.reserve(std::size_t(nf));
  for (std::int32_t f = 0; f < nf; ++f) soup.polygons.push_back(read_binary_off_face(path, in, f, nf, nv));
  if (in.left() > 0)
    fail(path, std::to_string(in.left()) + " bytes follow the " + std::to_string(nv) + " vertices and " +
                   std::to_string(nf) + " faces declared in the header (wrong counts?)");
  return soup;
}

// ------------------------------------------------------------------ ASCII
struct Off_counts {
  std::size_t vertices = 0, faces = 0;
};

/// The counts: the rest of the keyword line (`tokens`), or the next line that is not blank;
/// checked against the bytes left.
Off_counts parse_ascii_off_counts(const std::string& path, std::string_view text, Lines& lines,
                                  std::vector<std::string_view>& tokens, const Off_layout& layout) {
  if (tokens.empty() && !lines.next_content(tokens))
    fail(path, "truncated OFF file: the vertex and face counts are missing");
  const std::size_t counts_line = lines.number();
  const std::size_t n_counts = tokens.size() - (layout.dimensional ? 1 : 0);
  if (n_counts < 2 || n_counts > 3)
    fail(path, at_line(counts_line) + "expected the counts 'vertices faces edges'" +
                   std::string(layout.dimensional ? " after the dimension" : "") + ", found " +
                   std::to_string(tokens.size()) + " values");
  long long counts[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < tokens.size(); ++i)
    if (!parse_integer(tokens[i], counts[i]) || counts[i] < 0 || counts[i] > std::numeric_limits<std::int32_t>::max())
      fail(path, at_line(counts_line) + "the count '" + printable(tokens[i]) + "' is not an integer from 0 to 2^31 - 1");
  const long long* c = counts;
  if (layout.dimensional) {
    if (c[0] != 3) fail(path, at_line(counts_line) + "nOFF of dimension " + std::to_string(c[0]) + " is not supported (3 only)");
    ++c;
  }
  const Off_counts n{std::size_t(c[0]), std::size_t(c[1])};
  const std::size_t left = text.size() - lines.offset();
  // Each vertex line holds at least "x y z\n" (6 bytes), each face line "k\n" (2 bytes).
  const double needed = 6.0 * double(n.vertices) + 2.0 * double(n.faces) - 1.0;
  if (needed > double(left))
    fail(path, "truncated OFF file: the header declares " + std::to_string(n.vertices) + " vertices and " +
                   std::to_string(n.faces) + " faces, at least " + std::to_string(std::uint64_t(needed)) +
                   " bytes, but only " + std::to_string(left) + " bytes follow");
  return n;
}

/// The vertex of index i from the tokens of its line.
Point_3 parse_ascii_off_vertex(const std::string& path, const std::vector<std::string_view>& tokens,
                               const std::string& where, const Off_layout& layout) {
  const std::size_t coords = layout.coordinates();
  if (tokens.size() < coords)
    fail(path, where + " has " + std::to_string(tokens.size()) + " coordinates instead of " + std::to_string(coords));
  double x[4] = {0, 0, 0, 1};
  for (std::size_t a = 0; a < coords; ++a) {
    const Number r = parse_real(tokens[a], x[a]);
    if (r == Number::not_a_number) fail(path, where + ": '" + printable(tokens[a]) + "' is not a number");
    if (r == Number::not_finite) fail(path, where + " has the non-finite coordinate '" + printable(tokens[a]) + "'");
  }
  if (layout.homogeneous && x[3] == 0) fail(path, where + " has the homogeneous coordinate w = 0");
  const Point_3 p(x[0] / x[3], x[1] / x[3], x[2] / x[3]);
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
    fail(path, where + " has a non-finite coordinate (x / w overflows)");
  return p;
}

/// A face "k i_1 ... i_k" (what follows is ignored) from the tokens of its line.
std::vector<std::size_t> parse_ascii_off_face(const std::string& path, const std::vector<std::string_view>& tokens,
                                              const std::string& where, std::size_t nv) {
  long long n = 0;
  if (!parse_integer(tokens[0], n) || n < 0)
    fail(path, where + ": the vertex count '" + printable(tokens[0]) + "' is not a non-negative integer");
  if (std::size_t(n) > tokens.size() - 1)
    fail(path, where + " declares " + std::to_string(n) + " vertices but lists " + std::to_string(tokens.size() - 1));
  std::vector<std::size_t> polygon(static_cast<std::size_t>(n));
  for (std::size_t j = 0; j < std::size_t(n); ++j) {
    long long index = 0;
    if (!parse_integer(tokens[j + 1], index))
      fail(path, where + ": the vertex index '" + printable(tokens[j + 1]) + "' is not an integer");
    if (index < 0 || std::size_t(index) >= nv)
      fail(path, where + " refers to vertex " + std::to_string(index) + ", but there are " + std::to_string(nv) +
                     " vertices" + (nv > 0 ? " (0 to " + std::to_string(nv - 1) + ")" : std::string()));
    polygon[j] = std::size_t(index);
  }
  return polygon;
}

/// The body of an ASCII OFF file, after the keyword; `tokens` holds the rest of its line.
Polygon_soup parse_ascii_off(const std::string& path, std::string_view text, Lines& lines,
                             std::vector<std::string_view>& tokens, const Off_layout& layout) {
  const Off_counts n = parse_ascii_off_counts(path, text, lines, tokens, layout);
  Polygon_soup soup;
  soup.points.reserve(n.vertices);
  for (std::size_t i = 0; i < n.vertices; ++i) {
    if (!lines.next_content(tokens))
      fail(path, "truncated OFF file: the header declares " + std::to_string(n.vertices) +
                     " vertices, the file ends after " + std::to_string(i));
    soup.points.push_back(
        parse_ascii_off_vertex(path, tokens, at_line(lines.number()) + "vertex " + std::to_string(i), layout));
  }
  soup.polygons.reserve(n.faces);
  for (std::size_t f = 0; f < n.faces; ++f) {
    if (!lines.next_content(tokens))
      fail(path, "truncated OFF file: the header declares " + std::to_string(n.faces) + " faces, the file ends after " +
                     std::to_string(f));
    soup.polygons.push_back(
        parse_ascii_off_face(path, tokens, at_line(lines.number()) + "face " + std::to_string(f), n.vertices));
  }
  if (lines.next_content(tokens))
    fail(path, at_line(lines.number()) + "data after the " + std::to_string(n.vertices) + " vertices and " +
                   std::to_string(n.faces) + " faces declared in the header (wrong counts?)");
  return soup;
}

}  // namespace

Polygon_soup parse_off(const std::string& path, std::string_view text) {
  Lines lines(text);
  std::vector<std::string_view> tokens;
  const Off_layout layout = parse_off_keyword(path, lines, tokens);
  if (!layout.binary) return parse_ascii_off(path, text, lines, tokens, layout);
  if (tokens.size() > 1) fail(path, at_line(lines.number()) + "unexpected '" + printable(tokens[1]) + "' after BINARY");
  if (layout.textures || layout.dimensional)
    fail(path, "binary OFF with texture coordinates (ST) or a dimension (n) is not supported");
  return parse_binary_off(path, text, lines.offset(), layout);
}

}  // namespace mesh_input
}  // namespace internal
}  // namespace dlap
