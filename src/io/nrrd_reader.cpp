// NRRD (.nrrd, or a detached .nhdr header), read with teem's nrrd library, the format's
// reference implementation: every encoding it knows (raw, gzip, bzip2, ascii, hex) and
// detached data files. The geometry is `space directions` and `space origin` when the file
// has a space, else the per-axis `spacings`. Raw and gzip data attached to the header (the
// common case) are decoded here, streamed into the volume like a .vol payload: no buffer of
// the image's size, and teem's error path for a corrupt gzip stream (which leaks it) is
// never taken. Raw and gzip data in one detached file are streamed the same way.
#include <teem/nrrd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>

#include "volume_io_internal.h"

namespace dlap::volume_detail {
namespace {

std::mutex teem_mutex;  // biff keeps its messages in globals

/// teem's accumulated error message for the NRRD key (and clears it).
std::string teem_error() {
  char* err = biffGetDone(NRRD);
  std::string message = err ? err : "unknown error";
  std::free(err);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  // biff stacks one line per call level; the last line is the original cause.
  const std::size_t last = message.rfind('\n');
  return last == std::string::npos ? message : message.substr(last + 1);
}

Value_kind nrrd_kind_of(int type, std::size_t& bytes) {
  switch (type) {
    case nrrdTypeChar: bytes = 1; return Value_kind::signed_int;
    case nrrdTypeUChar: bytes = 1; return Value_kind::unsigned_int;
    case nrrdTypeShort: bytes = 2; return Value_kind::signed_int;
    case nrrdTypeUShort: bytes = 2; return Value_kind::unsigned_int;
    case nrrdTypeInt: bytes = 4; return Value_kind::signed_int;
    case nrrdTypeUInt: bytes = 4; return Value_kind::unsigned_int;
    case nrrdTypeLLong: bytes = 8; return Value_kind::signed_int;
    case nrrdTypeULLong: bytes = 8; return Value_kind::unsigned_int;
    case nrrdTypeFloat: bytes = 4; return Value_kind::floating;
    case nrrdTypeDouble: bytes = 8; return Value_kind::floating;
    default: bytes = 0; return Value_kind::unsigned_int;
  }
}

/// Where dlap streams the data from itself (raw and gzip encodings, attached or in one
/// detached file, no line or byte skip), or why teem reads it, or why it is refused.
struct Data_location {
  enum Kind { own, teem, refused } kind = teem;
  std::string file;       // own: the file holding the data
  long long offset = 0;   // own: where the data starts in it
  std::string reason;     // refused: why
};

Data_location data_location(const std::string& path, const std::string& encoding, const Nrrd_header_scan& scan) {
  const bool gzip = encoding == "gzip";
  if (encoding != "raw" && !gzip) return {};
  Data_location where;
  // teem's gzip decoder leaks its stream on a corrupt payload: it is never given gzip data.
  auto refuse_gzip = [&](const std::string& why) {
    if (gzip) where = {Data_location::refused, "", 0, why};
    return where;
  };
  if (scan.skips) return refuse_gzip("line skip and byte skip are not supported with gzip data");
  if (scan.data_files.empty()) {
    if (!scan.ended) return refuse_gzip("no blank line ends the header before the gzip data");
    return {Data_location::own, path, scan.data_offset, ""};
  }
  if (scan.data_files.size() > 1 || scan.data_list_or_pattern)
    return refuse_gzip("lists and patterns of gzip data files are not supported (one data file)");
  return {Data_location::own, scan.data_files.front(), 0, ""};
}

using Nrrd_ptr = std::unique_ptr<Nrrd, Nrrd* (*)(Nrrd*)>;
using Io_ptr = std::unique_ptr<NrrdIoState, NrrdIoState* (*)(NrrdIoState*)>;

}  // namespace

Binary_volume<> read_nrrd(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box) {
  // Every line teem will parse and every data file it will open, checked first.
  const Nrrd_header_scan scan = scan_nrrd_header(path);
  std::lock_guard<std::mutex> lock(teem_mutex);
  nrrdStateVerboseIO = 0;
  // The header first, without the data, so that the memory is checked before teem allocates.
  Nrrd_ptr header(nrrdNew(), nrrdNuke);
  Io_ptr io(nrrdIoStateNew(), nrrdIoStateNix);
  nrrdIoStateSet(io.get(), nrrdIoStateSkipData, AIR_TRUE);
  if (nrrdLoad(header.get(), path.c_str(), io.get())) fail(path, "not a readable NRRD file: " + teem_error());
  const Nrrd& h = *header;
  if (h.dim != 2 && h.dim != 3)
    fail(path, "a " + std::to_string(h.dim) + "-D NRRD: dlap reads 3-D (or 2-D) scalar images");
  std::array<int, 3> dims{1, 1, 1};
  for (unsigned a = 0; a < h.dim; ++a)
    dims[a] = checked_dimension(path, "sizes[" + std::to_string(a) + "]", (long long)h.axis[a].size);
  std::size_t bytes = 0;
  const Value_kind kind = nrrd_kind_of(h.type, bytes);
  if (bytes == 0) fail(path, "unsupported NRRD type (block): scalar integers and floats are read");

  Image_info local;
  Image_info& out = info ? *info : local;
  File_geometry g;
  if (h.spaceDim == 3) {
    for (unsigned a = 0; a < h.dim; ++a)
      for (int b = 0; b < 3; ++b) g.axis[a][b] = h.axis[a].spaceDirection[b];
    for (int b = 0; b < 3; ++b)
      if (!std::isnan(h.spaceOrigin[b])) g.origin[b] = h.spaceOrigin[b];
    out.geometry_source = "space directions";
    if (h.spaceUnits[0]) out.length_unit = h.spaceUnits[0];
  } else if (h.spaceDim == 0) {
    // teem's NaN spacing is "not given": all of them (voxel units) or none, not a mix that
    // would make the missing ones 1.
    unsigned given = 0;
    for (unsigned a = 0; a < h.dim; ++a)
      if (std::isfinite(h.axis[a].spacing)) {
        g.axis[a] = {0, 0, 0};
        g.axis[a][a] = h.axis[a].spacing;
        ++given;
      } else if (!std::isnan(h.axis[a].spacing)) {
        fail(path, "spacings: axis " + std::to_string(a) + " has the spacing " + number_text(h.axis[a].spacing));
      }
    if (given > 0 && given < h.dim)
      fail(path, "spacings: " + std::to_string(h.dim - given) + " of the " + std::to_string(h.dim) +
                     " axes have none (nan) while the others do: give every axis a spacing, or none");
    if (given > 0) out.geometry_source = "spacings";
  } else {
    fail(path, "a " + std::to_string(h.spaceDim) + "-D space: dlap reads images in 3-D space");
  }
  const Axis_map map = resolve_geometry(path, g, dims, out);
  const std::string encoding = io->encoding ? io->encoding->name : "?";

  const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  const Data_location where = data_location(path, encoding, scan);
  if (where.kind == Data_location::refused) fail(path, where.reason);
  // teem reads the data into a buffer of its own, except the raw and gzip payloads read here.
  check_volume_memory(path, dims, where.kind == Data_location::own ? 0.0 : double(bytes), box);
  if (where.kind == Data_location::own) {
    const bool big_endian = bytes > 1 && io->endian == airEndianBig;
    const std::uintmax_t size = regular_file_size(where.file);
    std::ifstream in;
    open_input(where.file, in);
    in.seekg(std::streamoff(where.offset));
    check_payload_fits(where.file, size > std::uintmax_t(where.offset) ? size - std::uintmax_t(where.offset) : 0,
                       double(count) * double(bytes), encoding == "gzip", dims_text(dims) + " voxels",
                       std::uintmax_t(where.offset), box);
    Volume_builder builder(path, dims, sel, map, box);  // the volume, once the payload can fill it
    const Word_decoder decode = pick_word_decoder(kind, bytes, big_endian);
    if (encoding == "gzip") {
      Zlib_source src(in, where.file);
      decode_payload(where.file, src, count, bytes, decode, builder);
    } else {
      File_source src(in, where.file);
      decode_payload(where.file, src, count, bytes, decode, builder);
    }
    return builder.finish("NRRD " + encoding, info);
  }
  Nrrd_ptr image(nrrdNew(), nrrdNuke);
  if (nrrdLoad(image.get(), path.c_str(), nullptr) || !image->data)
    fail(path, "cannot read the voxel data: " + teem_error());
  Volume_builder builder(path, dims, sel, map, box);
  const Word_decoder decode = pick_word_decoder(kind, bytes, host_big_endian());  // teem swaps to the host's order
  const unsigned char* data = static_cast<const unsigned char*>(image->data);
  for (std::size_t i = 0; i < count; ++i) builder.push(decode(data + i * bytes));
  return builder.finish("NRRD " + encoding, info);
}

}  // namespace dlap::volume_detail
