// Private to src/io (not installed): the parts of read_closed_mesh() (dlap/io/mesh_input.h)
// that its files share. mesh_input.cpp reads the file and runs the steps; off_reader.cpp,
// ply_reader.cpp and obj_reader.cpp parse; mesh_text.cpp tokenizes the text formats;
// polygon_triangulation.cpp and mesh_repair.cpp make the soup a closed, outward mesh.
#ifndef DLAP_SRC_IO_MESH_INPUT_INTERNAL_H
#define DLAP_SRC_IO_MESH_INPUT_INTERNAL_H

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "dlap/io/mesh_input.h"
#include "file_checks.h"
#include "dlap/support/kernel.h"

namespace dlap {
namespace internal {
namespace mesh_input {

// ------------------------------------------------------------------ the parsers
// dlap parses OFF, PLY and OBJ itself, strictly, instead of CGAL::IO::read_polygon_soup.
// Fuzzing (fuzz/, doc/reliability.md) found that CGAL's readers trust the counts of a header
// (an OFF header "2000000000 2000000000 0" or a PLY face list of 4e9 entries allocates tens of
// GB from a file of a few bytes), read a PLY property declared before any element into an
// empty vector (a crash), cast out-of-range doubles to integers (undefined behaviour), and
// silently ignore data beyond the declared counts. These parsers check every count against
// the bytes left in the file before allocating, every index against the vertex count, every
// coordinate for finiteness, and name the line (text formats) or the element (binary PLY,
// binary OFF) of each problem.

/// What a parser returns: points, and polygons as indices into them.
struct Polygon_soup {
  std::vector<Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
};

using io_detail::fail;  // Input_error("<path>: <problem>")

/// OFF, ASCII or binary (off_reader.cpp).
Polygon_soup parse_off(const std::string& path, std::string_view text);
/// PLY, ASCII or binary (ply_reader.cpp).
Polygon_soup parse_ply(const std::string& path, std::string_view text);
/// OBJ (obj_reader.cpp).
Polygon_soup parse_obj(const std::string& path, std::string_view text);

// ------------------------------------------------------------------ tokens of the text formats
// (mesh_text.cpp)

using io_detail::printable;

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

/// The whitespace-separated tokens of a line.
std::vector<std::string_view> split(std::string_view line);

enum class Number { ok, not_a_number, not_finite };

/// A real number token ("1", "-2.5e3", "nan", "inf"); a value that overflows is not finite.
Number parse_real(std::string_view token, double& value);

/// An integer token (decimal, optional sign).
bool parse_integer(std::string_view token, long long& value);

/// The line up to a '#' comment.
inline std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

/// "line N: ", the prefix of a message about a text file.
inline std::string at_line(std::size_t n) { return "line " + std::to_string(n) + ": "; }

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
  /// The tokens of the next line that holds something (not blank, not only a comment);
  /// false at the end of the text.
  bool next_content(std::vector<std::string_view>& tokens) {
    tokens.clear();
    std::string_view line;
    while (tokens.empty()) {
      if (!next(line)) return false;
      tokens = split(strip_comment(line));
    }
    return true;
  }
  /// The number of the last line read (1-based).
  std::size_t number() const { return number_; }
  /// The offset of the first byte not read.
  std::size_t offset() const { return std::min(pos_, text_.size()); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0, number_ = 0;
};

// ------------------------------------------------------------------ repair (polygon_triangulation.cpp)

/// Replaces every polygon of 5 or more vertices by its triangles; Input_error if one is not
/// simple in its projection along its normal.
void triangulate_large_polygons(const std::string& path, const std::vector<Point_3>& points,
                                std::vector<std::vector<std::size_t>>& polygons);

// ------------------------------------------------------------------ repair (mesh_repair.cpp)

using Face = Surface_mesh::Face_index;
using Vertex = Surface_mesh::Vertex_index;

/// The first three vertices of face f.
std::array<Vertex, 3> face_vertices(const Surface_mesh& mesh, Face f);

/// The signed volume bounded by the triangles of the mesh (divergence theorem).
double signed_volume(const Surface_mesh& mesh);

/// Faces whose three vertices are collinear (exact predicate).
std::size_t count_degenerate_faces(const Surface_mesh& mesh);

/// Welds, drops degenerate polygons, orients and triangulates the large polygons of the soup
/// so that it forms a 2-manifold polygon mesh; Input_error when it cannot.
void repair_polygon_soup(const std::string& path, Polygon_soup& soup);

/// Zips the seams of the mesh (see bridge_seams in mesh_repair.cpp); Input_error if border
/// edges remain. Updates report.bridged_seams.
void close_borders(const std::string& path, Surface_mesh& mesh, Mesh_repair_report& report);

/// Removes zero-area triangles; Input_error if that fails or opens the mesh. Updates
/// report.removed_degenerate_faces.
void remove_degenerate_faces(const std::string& path, Surface_mesh& mesh, Mesh_repair_report& report);

/// Orients the closed mesh so that its normals point outward; Input_error if it bounds no
/// volume. Updates report.reoriented.
void orient_outward(const std::string& path, Surface_mesh& mesh, Mesh_repair_report& report);

}  // namespace mesh_input
}  // namespace internal
}  // namespace dlap

#endif
