/// \file
/// Writing meshes: OFF, and PLY with every scalar vertex/face property of the mesh.
#ifndef DLAP_MESH_OUTPUT_H
#define DLAP_MESH_OUTPUT_H

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "dlap/support/interrupt.h"
#include "dlap/support/kernel.h"

namespace dlap {

/// Writes `mesh` to `path`, in the format given by its suffix:
///  - `.off`: ASCII OFF (geometry only);
///  - `.ply`: binary little-endian PLY (`ascii_ply` for ASCII), with every Surface_mesh
///    property of a plain numeric type whose name starts with "v:" or "f:" written as a
///    vertex or face property without the prefix (e.g. "f:mean_curvature" becomes the face
///    property "mean_curvature"), readable by MeshLab and ParaView.
///
/// The file is written to a temporary next to `path` and renamed at the end, so an error or
/// an interruption never leaves a partial file. Throws Input_error for an unknown suffix,
/// an unwritable path, or a value that is not finite (a NaN or infinite coordinate or property:
/// nothing is written).
void write_mesh(const std::string& path, const Surface_mesh& mesh, bool ascii_ply = false,
                const std::string& comment = "");

/// Writes a file atomically: `writer(temporary_path)` then rename to `path`; the temporary
/// is removed if `writer` throws, and by the signal handler of dlap/support/interrupt.h
/// (when installed) if the process is interrupted meanwhile.
template <class Writer>
void write_atomically(const std::string& path, Writer writer);

/// Several output files that appear together or not at all (every output of one dlap
/// command): each write goes to its own temporary at once, commit() renames them all (with
/// interruptions deferred meanwhile: dlap/support/interrupt.h), and the destructor removes every temporary
/// not committed, so an error or an interruption before commit() leaves none of the files and
/// keeps whatever was there before.
class Output_batch {
 public:
  Output_batch() = default;
  Output_batch(const Output_batch&) = delete;
  Output_batch& operator=(const Output_batch&) = delete;
  ~Output_batch();

  /// `writer(temporary_path)` writes the content of `path`; throws Input_error when `path` is
  /// already in the batch (by name or as the same file).
  template <class Writer>
  void write(const std::string& path, Writer writer);
  /// write_mesh's file, in the batch.
  void write_mesh(const std::string& path, const Surface_mesh& mesh, bool ascii_ply = false,
                  const std::string& comment = "");
  /// Renames every temporary to its path, in the order written; a rename that fails (rare:
  /// the temporaries are in the destinations' folders) throws Input_error, and the files
  /// not yet renamed are removed.
  void commit();

 private:
  struct Pending {
    std::string temporary, path;
    std::unique_ptr<Temporary_file_guard> guard;
  };
  // The temporary for a new output, created and registered for the signal handler with
  // interruptions deferred, so that no signal falls between the two.
  Pending create_temporary(const std::string& path) const;
  std::vector<Pending> pending_;
};

/// Creates the temporary of write_atomically for `path` (same directory, an unpredictable name
/// made by mkstemp, ending in `suffix`) and returns its name. Throws Input_error when the folder
/// is not writable.
std::string temporary_path_for(const std::string& path, const std::string& suffix = "");

/// Gives `temporary` the mode of the file at `path` (else 0666 minus the umask) and renames it
/// to `path`; removes it and throws Input_error when the rename fails.
void commit_temporary(const std::string& temporary, const std::string& path);

template <class Writer>
void Output_batch::write(const std::string& path, Writer writer) {
  Pending pending = create_temporary(path);
  try {
    writer(pending.temporary);
  } catch (...) {
    std::remove(pending.temporary.c_str());
    throw;
  }
  pending_.push_back(std::move(pending));
}

template <class Writer>
void write_atomically(const std::string& path, Writer writer) {
  Output_batch batch;
  batch.write(path, writer);
  batch.commit();
}

}  // namespace dlap

#endif
