// What each fuzz target does with one input, shared by the libFuzzer programs of fuzz/ and by
// test/test_fuzz_regressions.cpp (which replays the saved crashing inputs through the very
// same code in the normal test suite).
//
// Every function feeds the bytes through the project's reader, exactly as the dlap tool would,
// and swallows only the expected rejections (dlap::Input_error, dlap::Resource_error). Any other
// exception escapes (libFuzzer reports it as a crash), and memory errors are caught by the
// sanitizers the fuzzers are built with.
//
// The readers take file names, so the bytes are written to a per-process scratch file whose
// suffix selects the format. A small memory limit (4 MiB more than in use) makes a header that declares a
// large image fail fast with Resource_error instead of allocating it.
#ifndef DLAP_FUZZ_TARGETS_H
#define DLAP_FUZZ_TARGETS_H

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <CGAL/boost/graph/helpers.h>

#include "dlap/volume/digitization.h"
#include "dlap/support/errors.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/io/mesh_input.h"
#include "dlap/support/resources.h"
#include "dlap/io/volume_io.h"

namespace dlap_fuzz {

/// Memory the fuzzed readers may take beyond what the process holds when they start (the limit
/// bounds the process's resident memory, which includes the fuzzer's own).
constexpr std::size_t memory_limit = std::size_t(4) << 20;

/// A per-process scratch folder, removed at exit.
class Scratch_dir {
 public:
  Scratch_dir() {
    namespace fs = std::filesystem;
    const char* env = std::getenv("DLAP_FUZZ_SCRATCH");
    path_ = env && *env ? fs::path(env) : fs::temp_directory_path();
    path_ /= "dlap_fuzz_" + std::to_string(static_cast<long>(::getpid()));
    fs::create_directories(path_);
  }
  ~Scratch_dir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  Scratch_dir(const Scratch_dir&) = delete;
  Scratch_dir& operator=(const Scratch_dir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Writes the bytes to `<tmp>/dlap_fuzz_<pid>/input<suffix>` and returns that path.
inline std::string scratch_file(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
  static const Scratch_dir dir;
  const std::string path = (dir.path() / ("input" + suffix)).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  out.close();
  return path;
}

/// Runs f, swallowing the expected rejections. Returns true when f succeeded.
template <class F>
bool expect_success_or_rejection(F&& f) {
  struct Limit {
    Limit() { dlap::set_memory_limit_bytes(dlap::memory_in_use_bytes() + memory_limit); }
    ~Limit() { dlap::set_memory_limit_bytes(0); }  // back to the default
  } limit;
  try {
    f();
    return true;
  } catch (const dlap::Input_error&) {
  } catch (const dlap::Resource_error&) {
  }
  return false;
}

/// A broken invariant: not an expected rejection, so it escapes (a crash for libFuzzer, a
/// failure for the regression test).
struct Invariant_broken : std::logic_error {
  using std::logic_error::logic_error;
};

/// Checks that hold for every volume a reader returns.
inline void check_volume(const dlap::Binary_volume<>& v, const dlap::Image_info& info) {
  if (v.dims() != info.dims || v.count() != info.selected_voxels || !(info.min_value <= info.max_value))
    throw Invariant_broken("volume and Image_info disagree");
}

// ------------------------------------------------------------------ .vol and .longvol
inline void run_vol(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_file(data, size, ".vol");
  expect_success_or_rejection([&] {
    dlap::Image_info info;
    check_volume(dlap::read_voxel_image(path, {}, &info), info);
  });
}

inline void run_longvol(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_file(data, size, ".longvol");
  expect_success_or_rejection([&] {
    dlap::Image_info info;
    check_volume(dlap::read_voxel_image(path, {1, 1e18}, &info), info);
  });
}

// ------------------------------------------------------------------ NIfTI, NRRD, MetaImage, TIFF
/// The file as the tool reads it; the selection is the default (nonzero values) or, for one
/// input in two (by size), the labels 1 and 2 (the other branch of Volume_builder).
/// `dataset`, when given, is appended to the path (an HDF5 file's FILE:/DATASET).
inline void run_image(const std::uint8_t* data, std::size_t size, const std::string& suffix,
                      const std::string& dataset = "") {
  const std::string path = scratch_file(data, size, suffix) + dataset;
  expect_success_or_rejection([&] {
    dlap::Image_info info;
    const dlap::Voxel_selection sel = size % 2 ? dlap::Voxel_selection::labels_of({1, 2}) : dlap::Voxel_selection{};
    check_volume(dlap::read_voxel_image(path, sel, &info), info);
    for (double s : info.spacing)
      if (!(s > 0) || !std::isfinite(s)) throw Invariant_broken("a voxel size that is not positive and finite");
  });
}

// ------------------------------------------------------------------ raw
/// The first 6 bytes are the "header" the caller would give: value type, flags, the three
/// dimensions (1..32) and a threshold; the rest is the file. Flag bit 0: big-endian; bit 1:
/// the z dimension is derived from the payload size (so that many inputs have a consistent
/// size and reach the decoder); bit 2: the dimension bytes are taken as they are (0..255,
/// 0 is invalid).
inline void run_raw(const std::uint8_t* data, std::size_t size) {
  if (size < 6) return;
  static constexpr dlap::Raw_type types[] = {dlap::Raw_type::uint8,  dlap::Raw_type::uint16,  dlap::Raw_type::int16,
                                             dlap::Raw_type::uint32, dlap::Raw_type::int32,   dlap::Raw_type::float32,
                                             dlap::Raw_type::float64};
  static constexpr std::size_t word_sizes[] = {1, 2, 2, 4, 4, 4, 8};
  const std::size_t t = data[0] % 7;
  const bool big_endian = data[1] & 1, derive_z = data[1] & 2, as_is = data[1] & 4;
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) dims[a] = as_is ? int(data[2 + a]) : 1 + data[2 + a] % 32;
  const std::size_t payload = size - 6;
  if (derive_z && dims[0] > 0 && dims[1] > 0)
    dims[2] = int(std::min<std::size_t>(payload / (word_sizes[t] * std::size_t(dims[0]) * std::size_t(dims[1])), 1 << 20));
  const dlap::Voxel_selection sel{double(int(data[5]) - 128), std::numeric_limits<double>::infinity()};
  const std::string path = scratch_file(data + 6, payload, ".raw");
  expect_success_or_rejection([&] {
    dlap::Image_info info;
    check_volume(dlap::read_raw_volume(path, dims, types[t], big_endian, sel, &info), info);
  });
}

// ------------------------------------------------------------------ closed meshes
/// read_closed_mesh, then Mesh_shape and a Gauss digitization on a grid of about 8^3 voxels
/// (the path of `dlap ... --input mesh.off`).
inline void run_mesh(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
  const std::string path = scratch_file(data, size, suffix);
  expect_success_or_rejection([&] {
    dlap::Mesh_repair_report report;
    dlap::Surface_mesh mesh = dlap::read_closed_mesh(path, &report);
    if (report.output_faces != mesh.number_of_faces() || !CGAL::is_closed(mesh) || !CGAL::is_triangle_mesh(mesh))
      throw Invariant_broken("read_closed_mesh returned a mesh that is not a closed triangle mesh");
    const dlap::Mesh_shape shape(std::move(mesh));
    const double extent = shape.bounding_box().extent().maxCoeff();
    dlap::Digitization_options options;
    options.parallel = false;
    const dlap::Binary_volume<> v = dlap::gauss_digitize(shape, extent / 8, options);
    (void)v;
  });
}

// ------------------------------------------------------------------ formulas
/// The bytes are the formula text (at most 256 bytes). It is parsed and evaluated with its
/// derivatives at a few points (Formula_function); for one input in four (by size) it is also
/// made a Formula_shape in the box [-2, 2]^3 and digitized at h = 0.5, as `dlap --formula F
/// --bbox ...` does (the box search without --bbox samples up to 21 x 65^3 points: too slow
/// for fuzzing).
inline void run_formula(const std::uint8_t* data, std::size_t size) {
  if (size > 256) return;
  const std::string text(reinterpret_cast<const char*>(data), size);
  expect_success_or_rejection([&] {
    const dlap::Formula_function f(text);
    const Eigen::Vector3d points[] = {{0, 0, 0}, {1, -0.5, 0.25}, {-1e3, 2e-3, 7}, {1e300, -1e300, 0}};
    double value;
    Eigen::Vector3d g;
    Eigen::Matrix3d h;
    for (const Eigen::Vector3d& p : points) {
      (void)f.value(p);
      f.value_gradient_hessian(p, value, g, h);
      (void)f.rough_gradient(p);
    }
    if (size % 4 != 0) return;
    dlap::Bounding_box box;
    box.min = Eigen::Vector3d::Constant(-2);
    box.max = Eigen::Vector3d::Constant(2);
    const dlap::Formula_shape shape(text, box);
    dlap::Digitization_options options;
    options.parallel = false;
    const dlap::Binary_volume<> v = dlap::gauss_digitize(shape, 0.5, options);
    (void)v;
    (void)shape.normal({0.5, 0.5, 0.5});
    (void)shape.mean_curvature({0.5, 0.5, 0.5});
  });
}

/// The targets by name (the folder names of fuzz/corpus/ and test/fuzz_regressions/).
inline bool run_by_name(const std::string& target, const std::uint8_t* data, std::size_t size) {
  if (target == "vol") run_vol(data, size);
  else if (target == "longvol") run_longvol(data, size);
  else if (target == "raw") run_raw(data, size);
  else if (target == "off") run_mesh(data, size, ".off");
  else if (target == "ply") run_mesh(data, size, ".ply");
  else if (target == "obj") run_mesh(data, size, ".obj");
  else if (target == "formula") run_formula(data, size);
  else if (target == "nii") run_image(data, size, ".nii");
  else if (target == "niigz") run_image(data, size, ".nii.gz");
  else if (target == "nrrd") run_image(data, size, ".nrrd");
  else if (target == "mha") run_image(data, size, ".mha");
  else if (target == "tif") run_image(data, size, ".tif");
  else if (target == "inr") run_image(data, size, ".inr");
  else if (target == "inrgz") run_image(data, size, ".inr.gz");
  else if (target == "hdr") run_image(data, size, ".hdr");
  else if (target == "hdf5") run_image(data, size, ".h5", ":/volume");
  else return false;
  return true;
}

}  // namespace dlap_fuzz

#endif
