#include "dlap/io/mesh_output.h"

#include <unistd.h>

#include <CGAL/IO/OFF.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "dlap/support/errors.h"

namespace dlap {
namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
  return true;
}
}  // namespace

std::string temporary_path_for(const std::string& path) {
  return path + ".tmp" + std::to_string(static_cast<long>(getpid()));
}

void commit_temporary(const std::string& temporary, const std::string& path) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw Input_error(path + ": cannot write the output file (" + reason + ")");
  }
}

void write_mesh(const std::string& path, const Surface_mesh& mesh, bool ascii_ply, const std::string& comment) {
  const bool ply = ends_with(path, ".ply");
  if (!ply && !ends_with(path, ".off"))
    throw Input_error(path + ": unknown output format (use a .off or .ply file name)");
  write_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw Input_error(path + ": cannot open the output file for writing");
    bool ok = false;
    if (ply) {
      CGAL::IO::set_mode(out, ascii_ply ? CGAL::IO::ASCII : CGAL::IO::BINARY);
      ok = CGAL::IO::write_PLY(out, mesh, comment, CGAL::parameters::stream_precision(17));
    } else {
      ok = CGAL::IO::write_OFF(out, mesh, CGAL::parameters::stream_precision(17));
    }
    out.flush();
    if (!ok || !out) throw Input_error(path + ": writing the mesh failed");
  });
}

}  // namespace dlap
