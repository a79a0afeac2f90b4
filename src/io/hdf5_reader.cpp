// 3-D datasets of HDF5 files (libhdf5, C API). The dataset is read slab by slab along z into a
// buffer of doubles (HDF5 converts every integer and float type), so that the memory used
// beyond the volume is one slab, and a sub-box reads only its hyperslab of the file.
#include <hdf5.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <mutex>
#include <vector>

#include "volume_io_internal.h"

namespace dlap {

using namespace volume_detail;

namespace {

std::mutex hdf5_mutex;  // the error-printing switch is process-wide

/// Turns HDF5's automatic error printing off for the lifetime of a read.
class Quiet_hdf5 {
 public:
  Quiet_hdf5() : lock_(hdf5_mutex) {
    // libhdf5's own clean-up at exit prints "HDF5: infinite loop closing library" after a
    // corrupt file; the process's end frees its memory anyway. Only before its first call.
    static const bool no_atexit = H5dont_atexit() >= 0;
    (void)no_atexit;
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Quiet_hdf5() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  Quiet_hdf5(const Quiet_hdf5&) = delete;
  Quiet_hdf5& operator=(const Quiet_hdf5&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

/// An HDF5 identifier closed by `close` at the end of its scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  auto* names = static_cast<std::vector<std::string>*>(out);
  names->push_back(name);
  return names->size() >= 12 ? 1 : 0;
}

std::string root_names(hid_t file) {
  std::vector<std::string> names;
  H5Literate(file, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
  if (names.empty()) return "the file's root holds nothing";
  std::string s = "the file's root holds: ";
  for (std::size_t i = 0; i < names.size() && i < 11; ++i) s += (i ? ", /" : "/") + names[i];
  return s + (names.size() > 11 ? ", ..." : "");
}

/// A 3-value attribute of the dataset, in the dataset's (z, y, x) order; empty when absent.
std::vector<double> triple_attribute(hid_t dataset, const char* name, const std::string& where) {
  if (H5Aexists(dataset, name) <= 0) return {};
  Handle attribute(H5Aopen(dataset, name, H5P_DEFAULT), H5Aclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (!attribute.valid() || !space.valid() || H5Sget_simple_extent_npoints(space.get()) != 3)
    fail(where, std::string("attribute ") + name + " must hold 3 numbers (z, y, x)");
  std::vector<double> v(3);
  if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, v.data()) < 0)
    fail(where, std::string("attribute ") + name + " is not numeric");
  for (double e : v)
    if (!(e > 0) || !std::isfinite(e)) fail(where, std::string("attribute ") + name + " holds a non-positive size");
  return v;
}

std::string type_name(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t bits = 8 * H5Tget_size(type);
  if (cls == H5T_FLOAT) return "float" + std::to_string(bits);
  return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
}

Binary_volume<> read_hdf5(const std::string& path, const std::string& dataset, const Voxel_selection& sel,
                          Image_info* info, const std::optional<Voxel_box>& box, bool metadata_only);

/// libhdf5 1.10 trusts the sizes in a file's metadata: a crafted one makes it copy into the
/// NULL a failed allocation gave it (a SIGSEGV inside H5Lexists). The read is therefore done
/// first in a child process up to its voxels (read_hdf5's metadata_only), and a file whose
/// child dies is refused. The voxels are read in this process (their B-tree and chunks are not
/// probed).
void probe_metadata_in_a_child(const std::string& path, const std::string& dataset, const Voxel_selection& sel,
                               const std::optional<Voxel_box>& box) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return;  // no child to spare: read as without the probe
  if (pid == 0) {
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}) ::signal(s, SIG_DFL);  // the parent cleans up
    const int null = ::open("/dev/null", O_WRONLY);  // what a crash prints (a sanitizer's report) is not ours
    if (null >= 0) ::dup2(null, 2);
    try {
      read_hdf5(path, dataset, sel, nullptr, box, true);
    } catch (...) {  // the read in this process says it again
    }
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  // A crash ends the child by its signal, or (under a sanitizer, which catches it) by exit 1.
  if (WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) != 0))
    fail(path, "libhdf5 crashed reading this file's metadata (" +
                   (WIFSIGNALED(status) ? std::string(::strsignal(WTERMSIG(status)))
                                        : "exit " + std::to_string(WEXITSTATUS(status))) +
                   "): a corrupt or crafted file, refused");
}

/// The read, with hdf5_mutex held (Quiet_hdf5); with `metadata_only`, it stops before the
/// volume is allocated.
Binary_volume<> read_hdf5(const std::string& path, const std::string& dataset, const Voxel_selection& sel,
                          Image_info* info, const std::optional<Voxel_box>& box, bool metadata_only) {
  const std::string where = path + ":" + dataset;
  if (H5Fis_hdf5(path.c_str()) <= 0) fail(path, "not an HDF5 file");
  // Closing the file closes whatever the library still holds of it (on a corrupt file some of
  // its objects stay open otherwise, and their memory with them, read after read).
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!access.valid() || H5Pset_fclose_degree(access.get(), H5F_CLOSE_STRONG) < 0) fail(path, "cannot set up HDF5");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.get()), H5Fclose);
  if (!file.valid()) fail(path, "cannot open as an HDF5 file");
  if (dataset.empty() || dataset[0] != '/') fail(where, "the dataset must be an absolute path such as /volume");
  if (H5Lexists(file.get(), dataset.c_str(), H5P_DEFAULT) <= 0)
    fail(where, "no such dataset (" + root_names(file.get()) + ")");
  Handle ds(H5Dopen2(file.get(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail(where, "not a dataset (a group?)");
  Handle type(H5Dget_type(ds.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) fail(where, "not a dataset of integers or floats");
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != 3 && rank != 2) fail(where, "a " + std::to_string(rank) + "-D dataset: dlap reads 3-D (or 2-D) datasets");
  hsize_t extent[3] = {1, 1, 1};
  H5Sget_simple_extent_dims(space.get(), extent + (3 - rank), nullptr);
  // C order: the last dimension is x.
  const std::array<long long, 3> full{(long long)extent[2], (long long)extent[1], (long long)extent[0]};
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) dims[a] = checked_dimension(where, "dataset dimension " + std::to_string(a), full[a]);
  const Voxel_box b = box ? checked_box(where, dims, *box) : Voxel_box{{0, 0, 0}, dims};
  // A slab is a chunk's thickness along z when the dataset is chunked (each chunk is then
  // decompressed once), else about 16 MiB of doubles.
  const std::size_t slice = std::size_t(b.dims[0]) * std::size_t(b.dims[1]);
  hsize_t slab = std::max<hsize_t>(1, hsize_t((std::size_t(1) << 21) / std::max<std::size_t>(slice, 1)));
  Handle plist(H5Dget_create_plist(ds.get()), H5Pclose);
  if (H5Pget_layout(plist.get()) == H5D_CHUNKED) {
    hsize_t chunk[3] = {1, 1, 1};
    if (H5Pget_chunk(plist.get(), rank, chunk + (3 - rank)) == rank) slab = std::max<hsize_t>(1, chunk[0]);
  }
  slab = std::min<hsize_t>(slab, hsize_t(b.dims[2]));
  check_volume_memory(where, b.dims, 8.0 * double(slab) / double(b.dims[2]));
  Image_info local;
  Image_info& out = info ? *info : local;
  out = Image_info{};
  std::vector<double> size = triple_attribute(ds.get(), "element_size_um", where);
  if (!size.empty()) {
    out.geometry_source = "element_size_um";
    out.length_unit = "um";
  } else if (!(size = triple_attribute(ds.get(), "spacing", where)).empty()) {
    out.geometry_source = "spacing";
  }
  if (!size.empty()) out.spacing = {size[2], size[1], size[0]};
  if (metadata_only) return {};
  Volume_builder builder(where, dims, sel, {}, box);
  builder.set_box_reading("by hyperslab");
  std::vector<double> buffer(std::size_t(slab) * slice);
  for (hsize_t z = 0; z < hsize_t(b.dims[2]); z += slab) {
    const hsize_t n = std::min<hsize_t>(slab, hsize_t(b.dims[2]) - z);
    const hsize_t start[3] = {hsize_t(b.lower[2]) + z, hsize_t(b.lower[1]), hsize_t(b.lower[0])};
    const hsize_t count[3] = {n, hsize_t(b.dims[1]), hsize_t(b.dims[0])};
    Handle file_space(H5Dget_space(ds.get()), H5Sclose);
    if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start + (3 - rank), nullptr, count + (3 - rank), nullptr) < 0)
      fail(where, "cannot select the hyperslab at z = " + std::to_string(start[0]));
    Handle memory_space(H5Screate_simple(rank, count + (3 - rank), nullptr), H5Sclose);
    if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT, buffer.data()) < 0)
      fail(where, "cannot read the voxels of slices " + std::to_string(start[0]) + " to " +
                      std::to_string(start[0] + n - 1) + " (truncated or corrupt file?)");
    // Row by row into the builder, at the rows' places in the dataset.
    const double* value = buffer.data();
    for (hsize_t k = 0; k < n; ++k)
      for (int y = 0; y < b.dims[1]; ++y) {
        builder.skip_to({b.lower[0], b.lower[1] + y, (long long)(start[0] + k)});
        for (int x = 0; x < b.dims[0]; ++x) builder.push(*value++);
      }
  }
  return builder.finish("HDF5 " + type_name(type.get()), &out);
}

}  // namespace

Binary_volume<> read_hdf5_volume(const std::string& path, const std::string& dataset, const Voxel_selection& sel,
                                 Image_info* info, const std::optional<Voxel_box>& box) {
  check_selection(path + ":" + dataset, sel);
  regular_file_size(path);
  Quiet_hdf5 quiet;
  probe_metadata_in_a_child(path, dataset, sel, box);
  return read_hdf5(path, dataset, sel, info, box, false);
}

}  // namespace dlap
