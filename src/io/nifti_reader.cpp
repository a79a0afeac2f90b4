// NIfTI-1 and NIfTI-2 images (.nii, .nii.gz), read with nifti2_io of libnifti2. The geometry
// is the sform when it is set, else the qform (which nifti2_io builds from pixdim when the
// file has none): both map voxel indices to world millimetres (RAS+).
#include <nifti2_io.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <fstream>
#include <mutex>

#include "volume_io_internal.h"

namespace dlap::volume_detail {
namespace {

std::mutex nifti_mutex;  // nifti2_io keeps its options (the debug level) in globals
constexpr int msb_first = 2;  // nifti_image::byteorder of big-endian files (nifti2_io's MSB_FIRST, private to it)

Value_kind nifti_kind_of(int datatype, std::size_t& bytes) {
  switch (datatype) {
    case DT_UINT8: bytes = 1; return Value_kind::unsigned_int;
    case DT_INT8: bytes = 1; return Value_kind::signed_int;
    case DT_UINT16: bytes = 2; return Value_kind::unsigned_int;
    case DT_INT16: bytes = 2; return Value_kind::signed_int;
    case DT_UINT32: bytes = 4; return Value_kind::unsigned_int;
    case DT_INT32: bytes = 4; return Value_kind::signed_int;
    case DT_UINT64: bytes = 8; return Value_kind::unsigned_int;
    case DT_INT64: bytes = 8; return Value_kind::signed_int;
    case DT_FLOAT32: bytes = 4; return Value_kind::floating;
    case DT_FLOAT64: bytes = 8; return Value_kind::floating;
    default: bytes = 0; return Value_kind::unsigned_int;
  }
}

std::string unit_of(int xyz_units) {
  switch (XYZT_TO_SPACE(xyz_units)) {
    case NIFTI_UNITS_METER: return "m";
    case NIFTI_UNITS_MM: return "mm";
    case NIFTI_UNITS_MICRON: return "um";
    default: return "";
  }
}

/// NIfTI-1 stores its geometry in single precision: 0.4 mm is 0.4000000059604645. The
/// shortest decimal that gives the same float is what the writer meant (0.4), and is what
/// areas and curvatures should be computed with.
double as_written(double stored) {
  const float f = float(stored);
  char text[32];
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, double(f));
    const double d = std::strtod(text, nullptr);
    if (float(d) == f) return d;
  }
  return stored;
}

}  // namespace

Binary_volume<> read_nifti(const std::string& path, const Voxel_selection& sel, Image_info* info,
                           const std::optional<Voxel_box>& box) {
  const std::uintmax_t file_size = regular_file_size(path);
  check_nifti_header(path, file_size);
  std::lock_guard<std::mutex> lock(nifti_mutex);
  nifti_set_debug_level(0);  // its messages would go to stderr; the Input_error says it instead
  using Image = std::unique_ptr<nifti_image, void (*)(nifti_image*)>;
  Image nim(nullptr, [](nifti_image* p) { nifti_image_free(p); });
  {
    const io_detail::Stderr_silenced silenced;  // some of its errors ignore the debug level
    nim.reset(nifti_image_read(path.c_str(), 0));
  }
  if (!nim) fail(path, "not a readable NIfTI-1 or NIfTI-2 file (bad magic, header or size)");
  for (int d = 4; d <= 7; ++d)
    if (nim->dim[d] > 1)
      fail(path, "a " + std::to_string(nim->ndim) + "-D image (dim[" + std::to_string(d) + "] = " +
                     std::to_string(nim->dim[d]) + "): dlap reads one 3-D volume; extract it first");
  const std::array<int, 3> dims{checked_dimension(path, "dim[1]", nim->nx), checked_dimension(path, "dim[2]", nim->ny),
                                checked_dimension(path, "dim[3]", nim->nz)};
  std::size_t bytes = 0;
  const Value_kind kind = nifti_kind_of(nim->datatype, bytes);
  if (bytes == 0 || std::size_t(nim->nbyper) != bytes)
    fail(path, std::string("unsupported datatype ") + nifti_datatype_string(nim->datatype) +
                   " (scalar integers and floats are read; RGB and complex are not)");
  const double needed = double(nim->nvox) * double(bytes);
  // One file: its payload is decoded here; nifti2_io reads a header and image pair into a
  // buffer of its own.
  const bool single_file = nim->fname && nim->iname && std::string(nim->fname) == nim->iname && nim->iname_offset >= 0;
  const bool gz = has_suffix_nocase(path, ".gz");  // the offset is then in the inflated stream
  check_volume_memory(path, dims, single_file ? 0.0 : double(bytes), box);
  if (single_file) {
    const std::uintmax_t offset = gz ? 0 : std::uintmax_t(nim->iname_offset);
    check_payload_fits(path, file_size > offset ? file_size - offset : 0, needed, gz, dims_text(dims) + " voxels", 0, box);
  }

  File_geometry g;
  const nifti_dmat44& m = nim->sform_code > 0 ? nim->sto_xyz : nim->qto_xyz;
  const bool single_precision = nim->nifti_type != NIFTI_FTYPE_NIFTI2_1 && nim->nifti_type != NIFTI_FTYPE_NIFTI2_2;
  auto field = [&](double v) { return single_precision ? as_written(v) : v; };
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) g.axis[a][b] = field(m.m[b][a]);
    g.origin[a] = field(m.m[a][3]);
  }
  Image_info local;
  Image_info& out = info ? *info : local;
  const Axis_map map = resolve_geometry(path, g, dims, out);
  out.geometry_source = nim->sform_code > 0 ? "sform" : nim->qform_code > 0 ? "qform" : "pixdim";
  out.length_unit = unit_of(nim->xyz_units);

  // Values are the stored ones scaled by scl_slope, scl_inter when the slope is set (NIfTI §scl).
  const bool scaled = nim->scl_slope != 0 && std::isfinite(nim->scl_slope) && std::isfinite(nim->scl_inter) &&
                      !(nim->scl_slope == 1 && nim->scl_inter == 0);
  Volume_builder builder(path, dims, sel, map, box);
  if (scaled) builder.set_linear_scaling(nim->scl_slope, nim->scl_inter);
  const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  if (single_file) {
    // In the file's byte order (a box by offset, or streamed through zlib), with no buffer of
    // the whole image.
    std::ifstream in;
    open_input(path, in);
    const Word_decoder decode = pick_word_decoder(kind, bytes, nim->byteorder == msb_first);
    if (gz) {
      Zlib_source src(in, path);
      if (src.skip(std::size_t(nim->iname_offset)) < std::size_t(nim->iname_offset))
        fail(path, "truncated file: the stream ends before the voxel data");
      decode_payload(path, src, count, bytes, decode, builder, false);
      if (!builder.box_complete()) src.expect_nothing_after_stream();
    } else {
      in.seekg(std::streamoff(nim->iname_offset));
      File_source src(in, path);
      decode_payload(path, src, count, bytes, decode, builder, false);
    }
  } else {
    int loaded = 0;
    {
      const io_detail::Stderr_silenced silenced;
      loaded = nifti_image_load(nim.get());
    }
    if (loaded < 0 || !nim->data) fail(path, "truncated or unreadable voxel data");
    // nifti_image_load swaps the data to the host's byte order.
    const Word_decoder decode = pick_word_decoder(kind, bytes, host_big_endian());
    const unsigned char* data = static_cast<const unsigned char*>(nim->data);
    for (std::size_t i = 0; i < count; ++i) builder.push(decode(data + i * bytes));
  }
  return builder.finish(nim->nifti_type == NIFTI_FTYPE_NIFTI2_1 || nim->nifti_type == NIFTI_FTYPE_NIFTI2_2 ? "NIfTI-2"
                                                                                                           : "NIfTI-1",
                        info);
}

}  // namespace dlap::volume_detail
