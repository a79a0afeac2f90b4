// One PLY file of a digital surface computed slab by slab: see include/dlap/io/slab_ply.h.
#include "dlap/io/slab_ply.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "dlap/io/mesh_output.h"
#include "dlap/support/errors.h"

namespace dlap {
namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;
using Face_index = Surface_mesh::Face_index;
using Vertex_index = Surface_mesh::Vertex_index;

File open_file(const std::string& path, const char* mode) {
  File f(std::fopen(path.c_str(), mode), &std::fclose);
  if (!f) throw Input_error(path + ": cannot open (" + std::strerror(errno) + ")");
  return f;
}

void write_bytes(std::FILE* f, const void* data, std::size_t bytes, const std::string& what) {
  if (bytes > 0 && std::fwrite(data, 1, bytes, f) != bytes)
    throw Input_error(what + ": writing failed (" + std::strerror(errno) + "; is the disk full?)");
}

std::size_t scalar_bytes(const std::string& type) {
  static const std::map<std::string, std::size_t> sizes = {{"char", 1}, {"uchar", 1}, {"short", 2}, {"ushort", 2},
                                                           {"int", 4},  {"uint", 4},  {"float", 4}, {"double", 8}};
  const auto it = sizes.find(type);
  if (it == sizes.end()) throw Error("slab PLY: unexpected property type '" + type + "'");
  return it->second;
}

// The header with the numbers of its element lines blanked: what every slab must share.
std::string header_pattern(const std::string& header) {
  std::istringstream in(header);
  std::string line, pattern;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first, name;
    words >> first >> name;
    pattern += first == "element" ? "element " + name : line;
    pattern += '\n';
  }
  return pattern;
}

// The header of `pattern` with the element counts `vertices` and `faces`.
std::string header_with_counts(const std::string& pattern, std::uint64_t vertices, std::uint64_t faces) {
  std::istringstream in(pattern);
  std::string line, header;
  while (std::getline(in, line)) {
    if (line == "element vertex") line += " " + std::to_string(vertices);
    if (line == "element face") line += " " + std::to_string(faces);
    header += line + '\n';
  }
  return header;
}

}  // namespace

Scratch_file::Scratch_file(const std::string& near, const std::string& suffix) {
  const Interruption_deferral deferral;  // no signal between creating and registering
  path_ = temporary_path_for(near, suffix);
  guard_ = std::make_unique<Temporary_file_guard>(path_);
}

Scratch_file::~Scratch_file() { std::remove(path_.c_str()); }

Ply_slab_layout parse_ply_slab_header(const std::string& header) {
  Ply_slab_layout layout;
  layout.header = header;
  std::istringstream in(header);
  std::string line, element;
  bool binary = false, list = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      std::string format;
      words >> format;
      binary = format == "binary_little_endian";
    } else if (word == "element") {
      std::uint64_t count = 0;
      words >> element >> count;
      if (element != "vertex" && element != "face") throw Error("slab PLY: unexpected element '" + element + "'");
      if (element == "vertex") layout.slab_vertices = count;
    } else if (word == "property") {
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, index_type, name;
        words >> count_type >> index_type >> name;
        if (element != "face" || count_type != "uchar" || index_type != "int" || list)
          throw Error("slab PLY: unexpected list property '" + line + "'");
        layout.face_record += 1 + 4 * 4;
        list = true;
      } else {
        (element == "vertex" ? layout.vertex_record : layout.face_record) += scalar_bytes(type);
      }
    }
  }
  if (!binary || !list || layout.vertex_record == 0) throw Error("slab PLY: not a binary little-endian PLY of faces");
  return layout;
}

Ply_slab_part::Ply_slab_part(const Surface_mesh& mesh, std::size_t first_face, std::size_t end_face,
                             const std::string& comment, const std::string& near)
    : file_(near, ".ply") {
  const std::size_t faces = mesh.number_of_faces(), vertices = mesh.number_of_vertices();
  if (first_face > end_face || end_face > faces) throw Error("slab PLY: owned faces beyond the mesh");
  // The first face of each vertex: owned vertices are those whose first face is owned.
  std::vector<std::uint32_t> first(vertices, std::numeric_limits<std::uint32_t>::max());
  for (Face_index f : mesh.faces())
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      first[std::size_t(v)] = std::min(first[std::size_t(v)], std::uint32_t(std::size_t(f)));
  if (!std::is_sorted(first.begin(), first.end()))
    throw Error("slab PLY: the mesh's vertices are not numbered by their first face");
  const auto begin = std::lower_bound(first.begin(), first.end(), std::uint32_t(first_face));
  const auto end = std::lower_bound(first.begin(), first.end(), std::uint32_t(end_face));
  write_mesh(file_.path(), mesh, false, comment);

  std::ifstream in(file_.path(), std::ios::binary);
  std::string header, line;
  while (std::getline(in, line)) {
    header += line + '\n';
    if (line == "end_header") break;
  }
  if (!in) throw Error("slab PLY: " + file_.path() + " has no PLY header");
  header_bytes_ = header.size();
  layout_ = parse_ply_slab_header(header);
  if (layout_.slab_vertices != vertices) throw Error("slab PLY: the header's vertex count is not the mesh's");
  layout_.first_vertex = std::uint64_t(begin - first.begin());
  layout_.vertices = std::uint64_t(end - begin);
  layout_.first_face = first_face;
  layout_.faces = end_face - first_face;
}

std::function<void(char*, std::size_t)> Ply_slab_part::owned_reader() const {
  // Reads the owned vertex records, then the owned face records, as asked.
  struct Reader {
    std::shared_ptr<std::FILE> in;
    std::string path;
    std::uint64_t faces_at, vertex_left;
    bool at_faces = false;
    void operator()(char* buffer, std::size_t bytes) {
      for (std::size_t filled = 0; filled < bytes;) {
        if (vertex_left == 0 && !at_faces) {
          if (std::fseek(in.get(), long(faces_at), SEEK_SET) != 0) throw Error("slab PLY: cannot seek in " + path);
          at_faces = true;
        }
        const std::size_t n = at_faces ? bytes - filled : std::size_t(std::min<std::uint64_t>(bytes - filled, vertex_left));
        if (std::fread(buffer + filled, 1, n, in.get()) != n) throw Error("slab PLY: " + path + " is shorter than its header says");
        filled += n;
        if (!at_faces) vertex_left -= n;
      }
    }
  };
  std::shared_ptr<std::FILE> in(open_file(file_.path(), "rb").release(), &std::fclose);
  std::FILE* f = in.get();
  Reader reader{in, file_.path(),
                header_bytes_ + layout_.slab_vertices * layout_.vertex_record + layout_.first_face * layout_.face_record,
                layout_.vertices * layout_.vertex_record};
  if (std::fseek(f, long(header_bytes_ + layout_.first_vertex * layout_.vertex_record), SEEK_SET) != 0)
    throw Error("slab PLY: cannot seek in " + file_.path());
  return reader;
}

Ply_slab_writer::Ply_slab_writer(std::string path)
    : path_(std::move(path)),
      vertex_file_(path_),
      face_file_(path_),
      vertex_out_(open_file(vertex_file_.path(), "wb")),
      face_out_(open_file(face_file_.path(), "wb")) {}

void Ply_slab_writer::append(const Ply_slab_layout& layout, const std::function<void(char*, std::size_t)>& read) {
  const std::string pattern = header_pattern(layout.header);
  if (header_pattern_.empty()) header_pattern_ = pattern;
  if (pattern != header_pattern_) throw Error("slab PLY: a slab's properties differ from the first slab's");
  constexpr std::uint64_t max_index = std::uint64_t(std::numeric_limits<std::int32_t>::max());
  if (vertices_ + layout.vertices > max_index)
    throw Error("slab PLY: more than 2^31 - 1 vertices, beyond PLY's int vertex indices");
  std::vector<char> buffer(std::size_t(1) << 23);
  const std::uint64_t vertex_step = buffer.size() / layout.vertex_record * layout.vertex_record;
  for (std::uint64_t left = layout.vertices * layout.vertex_record; left > 0;) {
    const std::size_t n = std::size_t(std::min(vertex_step, left));
    read(buffer.data(), n);
    write_bytes(vertex_out_.get(), buffer.data(), n, path_);
    left -= n;
  }
  // Faces: slab vertex v becomes vertices_ + (v - first_vertex); a vertex below the slab's
  // first owned one is one of the last written (owned by the slabs below).
  const std::int64_t shift = std::int64_t(vertices_) - std::int64_t(layout.first_vertex);
  const std::int64_t end = std::int64_t(vertices_ + layout.vertices);
  const std::uint64_t face_step = buffer.size() / layout.face_record * layout.face_record;
  for (std::uint64_t left = layout.faces * layout.face_record; left > 0;) {
    const std::size_t n = std::size_t(std::min(face_step, left));
    read(buffer.data(), n);
    for (std::size_t at = 0; at < n; at += layout.face_record) {
      char* record = buffer.data() + at;
      if (static_cast<unsigned char>(record[0]) != 4) throw Error("slab PLY: a face is not a quad");
      for (int k = 0; k < 4; ++k) {
        std::int32_t index;
        std::memcpy(&index, record + 1 + 4 * k, 4);
        const std::int64_t global = std::int64_t(index) + shift;
        if (global < 0 || global >= end)
          throw Error("slab PLY: a face refers to a vertex beyond the slabs written (halo too thin)");
        index = std::int32_t(global);
        std::memcpy(record + 1 + 4 * k, &index, 4);
      }
    }
    write_bytes(face_out_.get(), buffer.data(), n, path_);
    left -= n;
  }
  vertices_ += layout.vertices;
  faces_ += layout.faces;
}

void Ply_slab_writer::append(const Ply_slab_part& part) { append(part.layout(), part.owned_reader()); }

void Ply_slab_writer::commit() {
  if (header_pattern_.empty()) throw Error("slab PLY: no slab was written");
  if (std::fflush(vertex_out_.get()) != 0 || std::fflush(face_out_.get()) != 0)
    throw Input_error(path_ + ": writing failed (" + std::strerror(errno) + "; is the disk full?)");
  const std::string header = header_with_counts(header_pattern_, vertices_, faces_);
  write_atomically(path_, [&](const std::string& temporary) {
    const File out = open_file(temporary, "wb");
    write_bytes(out.get(), header.data(), header.size(), path_);
    std::vector<char> buffer(std::size_t(1) << 23);
    for (const std::string* part : {&vertex_file_.path(), &face_file_.path()}) {
      const File in = open_file(*part, "rb");
      for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), in.get())) > 0;)
        write_bytes(out.get(), buffer.data(), n, path_);
    }
    if (std::fflush(out.get()) != 0) throw Input_error(path_ + ": writing failed (" + std::strerror(errno) + ")");
  });
}

}  // namespace dlap
