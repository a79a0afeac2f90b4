/// \file
/// One PLY file of a digital surface computed slab by slab (issue #20): the same bytes as
/// write_mesh() writes for the surface of the whole volume.
///
/// A slab is a brick spanning the volume's x and y (make_slabs in dlap/volume/bricks.h). Faces
/// are numbered in the order of their inside voxel, z slowest, so a slab's owned surfels are a
/// run of the whole surface's faces, in the same order; vertices are numbered by the first face
/// that meets them, so the vertices whose first face is owned (the slab's owned vertices) are a
/// run too, and the other vertices of owned faces are the last ones owned by the slabs below.
/// Writing, for every slab in order, its owned vertices, then, for every slab, its owned faces
/// with their vertex numbers shifted by the vertices written before, gives the whole surface's
/// file. Each slab's records are CGAL's own (write_PLY of the slab's mesh), so the header, the
/// properties and the bytes are those of write_mesh.
#ifndef DLAP_IO_SLAB_PLY_H
#define DLAP_IO_SLAB_PLY_H

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "dlap/support/interrupt.h"
#include "dlap/support/kernel.h"

namespace dlap {

/// A file of one's own next to an output, removed when the object dies (and on a signal, by
/// the handlers of dlap/support/interrupt.h).
class Scratch_file {
 public:
  /// Creates an empty scratch file in the folder of `near`, its name ending in `suffix`.
  explicit Scratch_file(const std::string& near, const std::string& suffix = "");
  ~Scratch_file();
  Scratch_file(const Scratch_file&) = delete;
  Scratch_file& operator=(const Scratch_file&) = delete;
  /// Its path.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<Temporary_file_guard> guard_;
};

/// Where a slab's owned records lie: its binary PLY header (with the slab's own counts), the
/// sizes of one vertex and one face record, and the owned runs.
struct Ply_slab_layout {
  std::string header;                 ///< the slab mesh's header, "ply" to "end_header\n"
  std::uint64_t vertex_record = 0;    ///< bytes of one vertex record
  std::uint64_t face_record = 0;      ///< bytes of one face record (a quad: 1 + 4 x 4 bytes, then the properties)
  std::uint64_t first_vertex = 0;     ///< the first owned vertex, in the slab's numbering
  std::uint64_t vertices = 0;         ///< owned vertices
  std::uint64_t first_face = 0;       ///< the first owned face, in the slab's numbering
  std::uint64_t faces = 0;            ///< owned faces
  std::uint64_t slab_vertices = 0;    ///< vertices of the slab's mesh
  /// Bytes of the owned records (vertices, then faces).
  std::uint64_t owned_bytes() const { return vertices * vertex_record + faces * face_record; }
};

/// A slab's surface written by CGAL to a scratch file, with the layout of its owned records.
class Ply_slab_part {
 public:
  /// Writes `mesh` (the slab's surface, with the properties to output; faces [first_face,
  /// end_face) owned) as binary PLY with `comment` next to `near`, and finds its owned vertices.
  /// Throws Input_error for a value that is not finite (write_mesh's rule), Error when the
  /// mesh is not a quad mesh numbered as Digital_surface numbers it.
  Ply_slab_part(const Surface_mesh& mesh, std::size_t first_face, std::size_t end_face, const std::string& comment,
                const std::string& near);
  /// The layout.
  const Ply_slab_layout& layout() const { return layout_; }
  /// A reader of the owned records in order (vertices, then faces): each call `read(buffer,
  /// bytes)` fills the buffer with the next bytes (Ply_slab_writer::append's source).
  std::function<void(char*, std::size_t)> owned_reader() const;

 private:
  Scratch_file file_;
  std::uint64_t header_bytes_ = 0;
  Ply_slab_layout layout_;
};

/// Parses a binary little-endian PLY header of quads as CGAL writes them (elements vertex and
/// face only, scalar properties, the face list "uchar int"): fills header, vertex_record,
/// face_record and slab_vertices of a layout. Throws Error otherwise.
Ply_slab_layout parse_ply_slab_header(const std::string& header);

/// The single PLY file assembled from slab parts given in slab order.
class Ply_slab_writer {
 public:
  /// The file to write (nothing appears there before commit()).
  explicit Ply_slab_writer(std::string path);
  /// Appends the next slab's owned records, read by `read(buffer, bytes)` (vertices, then
  /// faces, as Ply_slab_part::owned_reader gives them). Throws Error when the slab's header
  /// differs from the first one's (other than in the counts) or a face refers to a vertex
  /// before the first one written (a halo too thin).
  void append(const Ply_slab_layout& layout, const std::function<void(char*, std::size_t)>& read);
  /// append() of a part of this process.
  void append(const Ply_slab_part& part);
  /// Writes the file: the header with the totals, the vertices, the faces (atomically, as
  /// write_mesh). Throws Error when no slab was appended.
  void commit();
  /// Vertices appended so far.
  std::uint64_t vertices() const { return vertices_; }
  /// Faces appended so far.
  std::uint64_t faces() const { return faces_; }

 private:
  std::string path_;
  Scratch_file vertex_file_, face_file_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> vertex_out_, face_out_;
  std::string header_pattern_;  // the first header with its counts blanked
  std::uint64_t vertices_ = 0, faces_ = 0;
};

}  // namespace dlap

#endif
