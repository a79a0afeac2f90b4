/// \file
/// Writing meshes: OFF, and PLY with every scalar vertex/face property of the mesh.
#ifndef DLAP_MESH_OUTPUT_H
#define DLAP_MESH_OUTPUT_H

#include <cstdio>
#include <string>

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
/// is removed if `writer` throws, and by the SIGINT/SIGTERM handler of dlap/support/interrupt.h
/// (when installed) if the process is interrupted meanwhile.
template <class Writer>
void write_atomically(const std::string& path, Writer writer);

/// Creates the temporary of write_atomically for `path` (same directory, an unpredictable name
/// made by mkstemp) and returns its name. Throws Input_error when the folder is not writable.
std::string temporary_path_for(const std::string& path);

/// Gives `temporary` the mode of the file at `path` (else 0666 minus the umask) and renames it
/// to `path`; removes it and throws Input_error when the rename fails.
void commit_temporary(const std::string& temporary, const std::string& path);

template <class Writer>
void write_atomically(const std::string& path, Writer writer) {
  const std::string temporary = temporary_path_for(path);
  const Temporary_file_guard guard(temporary);  // before the file exists
  try {
    writer(temporary);
  } catch (...) {
    std::remove(temporary.c_str());
    throw;
  }
  commit_temporary(temporary, path);
}

}  // namespace dlap

#endif
