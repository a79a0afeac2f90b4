#include "dlap/io/mesh_output.h"

#include <sys/stat.h>
#include <unistd.h>

#include <CGAL/IO/OFF.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "dlap/support/errors.h"

namespace dlap {
namespace {
using Vertex_index = Surface_mesh::Vertex_index;
using Face_index = Surface_mesh::Face_index;

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
  return true;
}

// A file never holds NaN or infinity: a value that is not finite is an error of the computation
// before it (an underflowing kernel, a degenerate estimate), reported instead of written.
template <class Index, class Range>
void check_finite_values(const Surface_mesh& mesh, const Range& elements, const std::string& prefix, const std::string& path) {
  for (const std::string& name : mesh.template properties<Index>()) {
    if (name.rfind(prefix, 0) != 0) continue;
    const auto [values, found] = mesh.template property_map<Index, double>(name);
    if (!found) continue;
    std::size_t bad = 0;
    for (Index i : elements) bad += std::isfinite(values[i]) ? 0 : 1;
    if (bad > 0)
      throw Input_error(path + ": not written: " + std::to_string(bad) + " values of '" + name.substr(prefix.size()) +
                        "' are not finite (NaN or infinite)");
  }
}

// The process's umask, read without changing it (umask(2) would race with other threads).
mode_t current_umask() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::strtoul(line.c_str() + 6, nullptr, 8));
  return 022;
}
}  // namespace

// Created here by mkstemp in the destination's folder: an unpredictable name, opened with
// O_EXCL, so a file or link planted under any name is never written through; the name keeps
// at most 200 bytes of the target's, so that it stays within NAME_MAX (255) for any valid name.
std::string temporary_path_for(const std::string& path, const std::string& suffix) {
  const std::filesystem::path target(path);
  std::string base = target.filename().string();
  if (base.size() > 200) base.resize(200);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string pattern = (folder / (base + ".tmpXXXXXX" + suffix)).string();
  const int fd = ::mkstemps(pattern.data(), int(suffix.size()));
  if (fd < 0) throw Input_error(path + ": cannot create the output file (" + std::strerror(errno) + ")");
  ::close(fd);
  return pattern;
}

void commit_temporary(const std::string& temporary, const std::string& path) {
  // The output gets the mode of the file it replaces, else the usual 0666 & ~umask (mkstemp
  // created the temporary 0600).
  struct stat existing {};
  const mode_t mode = ::stat(path.c_str(), &existing) == 0 ? (existing.st_mode & 07777) : (0666 & ~current_umask());
  ::chmod(temporary.c_str(), mode);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw Input_error(path + ": cannot write the output file (" + reason + ")");
  }
}

void Output_batch::write_mesh(const std::string& path, const Surface_mesh& mesh, bool ascii_ply, const std::string& comment) {
  const bool ply = ends_with(path, ".ply");
  if (!ply && !ends_with(path, ".off"))
    throw Input_error(path + ": unknown output format (use a .off or .ply file name)");
  for (Vertex_index v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Input_error(path + ": not written: a vertex has a non-finite coordinate");
  }
  if (ply) {
    check_finite_values<Vertex_index>(mesh, mesh.vertices(), "v:", path);
    check_finite_values<Face_index>(mesh, mesh.faces(), "f:", path);
  }
  write(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw Input_error(path + ": cannot open the output file for writing");
    errno = 0;  // the system's reason when a write fails (a full disk, a file size limit)
    bool ok = false;
    if (ply) {
      CGAL::IO::set_mode(out, ascii_ply ? CGAL::IO::ASCII : CGAL::IO::BINARY);
      ok = CGAL::IO::write_PLY(out, mesh, comment, CGAL::parameters::stream_precision(17));
    } else {
      ok = CGAL::IO::write_OFF(out, mesh, CGAL::parameters::stream_precision(17));
    }
    out.flush();
    if (!ok || !out)
      throw Input_error(path + ": writing the mesh failed" + (errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : ""));
  });
}

void write_mesh(const std::string& path, const Surface_mesh& mesh, bool ascii_ply, const std::string& comment) {
  Output_batch batch;
  batch.write_mesh(path, mesh, ascii_ply, comment);
  batch.commit();
}

Output_batch::~Output_batch() {
  for (const Pending& p : pending_) std::remove(p.temporary.c_str());
}

Output_batch::Pending Output_batch::create_temporary(const std::string& path) const {
  struct stat target {};
  const bool exists = ::stat(path.c_str(), &target) == 0;
  for (const Pending& p : pending_) {
    struct stat other {};
    const bool same_file = exists && ::stat(p.path.c_str(), &other) == 0 && other.st_dev == target.st_dev &&
                           other.st_ino == target.st_ino;
    if (p.path == path || same_file || std::filesystem::weakly_canonical(p.path) == std::filesystem::weakly_canonical(path))
      throw Input_error(path + ": given as two outputs of one run");
  }
  const Interruption_deferral deferral;  // no signal between creating and registering
  Pending pending;
  pending.temporary = temporary_path_for(path);
  pending.path = path;
  pending.guard = std::make_unique<Temporary_file_guard>(pending.temporary);
  return pending;
}

void Output_batch::commit() {
  const Interruption_deferral deferral;  // an interruption now would leave some outputs and not others
  std::size_t done = 0;
  try {
    for (; done < pending_.size(); ++done) commit_temporary(pending_[done].temporary, pending_[done].path);
  } catch (...) {
    pending_.erase(pending_.begin(), pending_.begin() + std::ptrdiff_t(done + 1));  // renamed, or removed
    throw;
  }
  pending_.clear();
}

}  // namespace dlap
