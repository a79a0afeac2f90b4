// Closed meshes in (see include/dlap/io/mesh_input.h and doc/input_formats.md): reads the
// file, parses it (off_reader.cpp, ply_reader.cpp, obj_reader.cpp) and repairs the soup into a
// closed, outward-oriented triangle mesh (mesh_repair.cpp).
#include "dlap/io/mesh_input.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>

#include "dlap/support/resources.h"
#include "file_checks.h"
#include "mesh_input_internal.h"

namespace dlap {
namespace internal {
namespace mesh_input {
namespace {

bool has_extension(const std::string& path, const std::string& ext) {
  if (path.size() < ext.size()) return false;
  for (std::size_t i = 0; i < ext.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) != ext[i]) return false;
  return true;
}

/// The size of the file; Input_error if it is missing, not a regular file, unreadable or empty.
std::uintmax_t readable_file_size(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "cannot open: " + io_detail::missing_file_reason(path));
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "cannot open: not a regular file");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) fail(path, "cannot open for reading");
  if (probe.peek() == std::char_traits<char>::eof()) fail(path, "empty file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot open: " + ec.message());
  return size;
}

/// Reads the file (checked against the memory limit with the soup it will become) and parses it.
Polygon_soup read_polygon_soup(const std::string& path, std::uintmax_t file_size) {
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

/// What every parser guarantees, checked once more before CGAL sees the soup.
void check_polygon_soup(const std::string& path, const Polygon_soup& soup) {
  if (soup.points.empty() || soup.polygons.empty()) fail(path, "empty mesh (no points or no polygons)");
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const Point_3& p = soup.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      fail(path, "point " + std::to_string(i) + " has a non-finite coordinate");
  }
  for (std::size_t k = 0; k < soup.polygons.size(); ++k)
    for (std::size_t i : soup.polygons[k])
      if (i >= soup.points.size())
        fail(path, "polygon " + std::to_string(k) + " refers to point " + std::to_string(i) + " of " +
                       std::to_string(soup.points.size()));
}

}  // namespace
}  // namespace mesh_input
}  // namespace internal

namespace {

Surface_mesh repair_into_closed_mesh(const std::string& path, internal::mesh_input::Polygon_soup soup,
                                     Mesh_repair_report* report) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  using namespace internal::mesh_input;
  Mesh_repair_report rep;
  rep.input_points = soup.points.size();
  rep.input_polygons = soup.polygons.size();
  check_polygon_soup(path, soup);
  repair_polygon_soup(path, soup);

  Surface_mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.polygons, mesh);
  if (!PMP::triangulate_faces(mesh)) fail(path, "some faces could not be triangulated");
  close_borders(path, mesh, rep);
  remove_degenerate_faces(path, mesh, rep);
  orient_outward(path, mesh, rep);

  rep.output_vertices = mesh.number_of_vertices();
  rep.output_faces = mesh.number_of_faces();
  if (report) *report = rep;
  return mesh;
}

}  // namespace

Surface_mesh read_closed_mesh(const std::string& path, Mesh_repair_report* report) {
  using namespace internal::mesh_input;
  return repair_into_closed_mesh(path, read_polygon_soup(path, readable_file_size(path)), report);
}

Surface_mesh make_closed_mesh(std::vector<Point_3> points, std::vector<std::vector<std::size_t>> polygons,
                              const std::string& name, Mesh_repair_report* report) {
  // The soup is copied into the repair's own type; the memory check covers both.
  check_memory(2.0 * (double(points.size()) * 24.0 + double(polygons.size()) * 64.0), name + ": a polygon soup");
  internal::mesh_input::Polygon_soup soup{std::move(points), std::move(polygons)};
  return repair_into_closed_mesh(name, std::move(soup), report);
}

}  // namespace dlap
