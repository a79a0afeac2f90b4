// Voxel images in (see include/dlap/io/volume_io.h and doc/input_formats.md): the DGtal
// formats, raw files, CGAL's ImageIO, and the choice of reader by file name. The other
// formats have a file each (nifti_reader.cpp, nrrd_reader.cpp, metaimage_reader.cpp,
// tiff_reader.cpp, hdf5_reader.cpp); what they share is in volume_payload.cpp.
#include "dlap/io/volume_io.h"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/ImageIO.h>

#include "dlap/support/errors.h"
#include "dlap/support/resources.h"
#include "file_checks.h"
#include "volume_io_internal.h"

namespace dlap {
namespace {

using namespace volume_detail;
using io_detail::Stderr_silenced;

constexpr std::size_t max_header_line = 4096;
constexpr int max_header_lines = 256;

// ------------------------------------------------------------------ DGtal .vol / .longvol
struct Vol_header {
  std::vector<std::pair<std::string, std::string>> fields;
  const std::string* find(const std::string& key) const {
    for (const auto& f : fields)
      if (f.first == key) return &f.second;
    return nullptr;
  }
};

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

Vol_header read_vol_header(std::istream& in, const std::string& path, const std::string& kind) {
  Vol_header header;
  const std::string not_vol = "not a DGtal ." + kind + " file (it must start with 'Key: value' header lines ended by a '.' line)";
  for (int line_number = 1;; ++line_number) {
    std::string line;
    bool newline = false;
    for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
      if (c == '\n') {
        newline = true;
        break;
      }
      if (line.size() == max_header_line) fail(path, line_number == 1 ? not_vol : "header line " + std::to_string(line_number) + " is too long");
      line.push_back(char(c));
    }
    if (!newline) {
      if (line_number == 1 && line.empty()) fail(path, "empty file");
      fail(path, line_number == 1 ? not_vol : "the header is not ended by a '.' line (end of file in the header)");
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == ".") break;
    const std::size_t colon = line.find(':');
    const bool printable =
        std::all_of(line.begin(), line.end(), [](char ch) { return std::isprint(static_cast<unsigned char>(ch)) || ch == '\t'; });
    if (colon == std::string::npos || colon == 0 || !printable || trim(line.substr(0, colon)).empty())
      fail(path, line_number == 1 ? not_vol
                                  : "header line " + std::to_string(line_number) + " is not 'Key: value' ('" +
                                        io_detail::printable(line) + "')");
    std::string key = trim(line.substr(0, colon)), value = trim(line.substr(colon + 1));
    if (header.find(key)) fail(path, "header field '" + key + "' appears twice");
    if (line_number > max_header_lines) fail(path, "more than " + std::to_string(max_header_lines) + " header lines");
    header.fields.emplace_back(std::move(key), std::move(value));
  }
  return header;
}

long long parse_integer(const std::string& path, const std::string& key, const std::string& value) {
  long long v = 0;
  const char* first = value.data();
  const char* last = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range)
    fail(path, "header field " + key + " = '" + value + "' overflows");
  if (ec != std::errc() || ptr != last || value.empty())
    fail(path, "header field " + key + " = '" + value + "' is not an integer");
  return v;
}

int parse_dimension(const std::string& path, const Vol_header& header, const std::string& key) {
  const std::string* value = header.find(key);
  if (!value) fail(path, "missing header field '" + key + "'");
  const long long v = parse_integer(path, key, *value);
  if (v <= 0) fail(path, "header field " + key + " = " + *value + " must be positive");
  if (v > std::numeric_limits<int>::max())
    fail(path, "header field " + key + " = " + *value + " overflows (largest dimension: " +
                   std::to_string(std::numeric_limits<int>::max()) + ")");
  return int(v);
}

Binary_volume<> read_dgtal_volume(const std::string& path, bool longvol, const Voxel_selection& sel, Image_info* info,
                                  const std::optional<Voxel_box>& box) {
  const std::string kind = longvol ? "longvol" : "vol";
  const std::uintmax_t file_size = regular_file_size(path);
  std::ifstream in;
  open_input(path, in);
  const Vol_header header = read_vol_header(in, path, kind);

  const std::array<int, 3> dims{parse_dimension(path, header, "X"), parse_dimension(path, header, "Y"),
                                parse_dimension(path, header, "Z")};
  int version = 1;  // the version-less layout: a binary block of the three sizes before the payload
  if (const std::string* v = header.find("Version")) {
    if (*v == "2")
      version = 2;
    else if (*v == "3")
      version = 3;
    else
      fail(path, "unsupported Version '" + *v + "' (supported: 2, 3, or none)");
  }
  if (!longvol) {
    if (const std::string* s = header.find("Voxel-Size")) {
      if (parse_integer(path, "Voxel-Size", *s) != 1)
        fail(path, "Voxel-Size " + *s + " is not supported (a .vol voxel is one byte; use .longvol for 64-bit values)");
    }
  }

  const std::size_t word = longvol ? 8 : 1;

  if (version == 1) {
    unsigned char block[13];
    in.read(reinterpret_cast<char*>(block), sizeof block);
    if (in.gcount() != std::streamsize(sizeof block))
      fail(path, "truncated file: the binary size block of a version-less ." + kind + " is missing");
    std::array<int, 3> raw{};
    for (int a = 0; a < 3; ++a) {
      std::uint32_t u = 0;
      for (int i = 0; i < 4; ++i) u |= std::uint32_t(block[4 * a + i]) << (8 * i);
      raw[a] = static_cast<std::int32_t>(u);
    }
    if (raw != dims)
      fail(path, "the binary size block (" + dims_text(raw) + ") disagrees with the header (" + dims_text(dims) + ")");
    if (block[12] != '\n') fail(path, "malformed version-less header: no newline after the binary size block");
  }

  // The payload is checked against the file before the volume is allocated (after the memory
  // check, which also bounds the products). Deflate expands at most 1032 times: a stream too
  // short for the declared voxels is rejected too (a 100-byte file must not cost gigabytes).
  check_volume_memory(path, dims, 0, box);
  const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  const std::uintmax_t offset = static_cast<std::uintmax_t>(in.tellg());
  const std::uintmax_t available = file_size >= offset ? file_size - offset : 0;
  const std::uintmax_t needed = std::uintmax_t(count) * word;
  if (version == 3) {
    check_payload_fits(path, available, double(needed), true, dims_text(dims) + " voxels", offset, box);
  } else {
    if (available < needed)
      fail(path, "truncated payload: " + std::to_string(available) + " bytes of voxel data instead of the " +
                     std::to_string(needed) + " declared (" + dims_text(dims) + " voxels of " + std::to_string(word) +
                     (word > 1 ? " bytes)" : " byte)"));
    if (available > needed)
      fail(path, "payload longer than declared: " + std::to_string(available - needed) +
                     " bytes follow the declared " + dims_text(dims) + " voxels (wrong dimensions?)");
  }
  Volume_builder builder(path, dims, sel, {}, box);
  const Word_decoder decode = longvol ? &decode_word<std::uint64_t, false> : &decode_word<std::uint8_t, false>;
  if (version == 3) {
    Zlib_source src(in, path);
    decode_payload(path, src, count, word, decode, builder);
  } else {
    File_source src(in, path);
    decode_payload(path, src, count, word, decode, builder);
  }
  return builder.finish(kind + " v" + std::to_string(version), info);
}

// ------------------------------------------------------------------ CGAL ImageIO
std::mutex imageio_mutex;  // ImageIO keeps its list of formats in unsynchronised globals

template <class T>
double native_word(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return double(v);
}

Binary_volume<> read_with_imageio(const std::string& path, const Voxel_selection& sel, Image_info* info,
                                  const std::optional<Voxel_box>& box) {
  regular_file_size(path);
  // ImageIO reads a 4-byte magic number without checking that it got 4 bytes (an uninitialised
  // read on shorter files): those are refused first, gzip files by their decompressed content.
  const std::string head = leading_bytes(path, analyze_header_size);
  if (head.size() < 4) fail(path, "too short to be an image");
  check_analyze_header(path, head);
  std::lock_guard<std::mutex> lock(imageio_mutex);
  int error = ImageIO_NO_ERROR;
  std::unique_ptr<_image, void (*)(_image*)> im(nullptr, [](_image* p) { ::_freeImage(p); });
  {
    const Stderr_silenced silenced;
    im.reset(::_readImageHeaderAndGetError(path.c_str(), &error));
  }
  if (!im) {
    if (error == ImageIO_OPENING) fail(path, "cannot open");
    if (error == ImageIO_UNKNOWN_TYPE)
      fail(path, "unknown image format (neither .vol, .longvol nor a format of CGAL's ImageIO such as .inr, "
                 ".inr.gz, .hdr/.img, .dim/.ima; headerless raw data needs its dimensions and value type: "
                 "--raw-dims X,Y,Z --raw-type T with the dlap tool, read_raw_volume() in C++)");
    fail(path, "malformed image header");
  }
  const std::string format = std::string("ImageIO ") + (im->imageFormat ? im->imageFormat->realName : "?");
  const std::size_t max_dim = std::size_t(std::numeric_limits<int>::max());
  if (im->xdim == 0 || im->ydim == 0 || im->zdim == 0 || im->xdim > max_dim || im->ydim > max_dim || im->zdim > max_dim)
    fail(path, "invalid image dimensions " + std::to_string(static_cast<long long>(im->xdim)) + " x " +
                   std::to_string(static_cast<long long>(im->ydim)) + " x " + std::to_string(static_cast<long long>(im->zdim)));
  if (im->vdim != 1) fail(path, "vector images are not supported (" + std::to_string(im->vdim) + " values per voxel)");
  const std::array<int, 3> dims{int(im->xdim), int(im->ydim), int(im->zdim)};
  const std::size_t w = im->wdim;
  Word_decoder decode = nullptr;
  if (im->wordKind == WK_FLOAT) {
    if (w == 4) decode = &native_word<float>;
    if (w == 8) decode = &native_word<double>;
  } else if (im->wordKind == WK_FIXED && im->sign == SGN_SIGNED) {
    if (w == 1) decode = &native_word<std::int8_t>;
    if (w == 2) decode = &native_word<std::int16_t>;
    if (w == 4) decode = &native_word<std::int32_t>;
    if (w == 8) decode = &native_word<std::int64_t>;
  } else if (im->wordKind == WK_FIXED) {
    if (w == 1) decode = &native_word<std::uint8_t>;
    if (w == 2) decode = &native_word<std::uint16_t>;
    if (w == 4) decode = &native_word<std::uint32_t>;
    if (w == 8) decode = &native_word<std::uint64_t>;
  }
  if (!decode) fail(path, "unsupported voxel type (" + std::to_string(8 * w) + "-bit words of unknown kind)");
  // ImageIO reads the payload into a buffer of its own: count it with the volume.
  check_volume_memory(path, dims, double(w), box);

  if (im->openMode != OM_CLOSE) {
    int read = 0;
    {
      const Stderr_silenced silenced;
      read = ::_readImageData(im.get());
    }
    if (read < 0) fail(path, "truncated or unreadable image data");
    ::ImageIO_close(im.get());
  }
  if (!im->data) fail(path, "no image data");
  const std::array<double, 3> spacing{im->vx, im->vy, im->vz};
  for (double s : spacing)
    if (!(s > 0) || !std::isfinite(s)) fail(path, "invalid voxel size " + std::to_string(s));

  Volume_builder builder(path, dims, sel, {}, box);
  const unsigned char* data = static_cast<const unsigned char*>(im->data);
  const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  for (std::size_t i = 0; i < count; ++i) builder.push(decode(data + i * w));
  if (info) {
    info->spacing = spacing;
    // Inrimage writes VX/VY/VZ always (1 by default): only a value other than 1 is a size.
    if (spacing != std::array<double, 3>{1.0, 1.0, 1.0}) info->geometry_source = "VX/VY/VZ";
  }
  return builder.finish(format, info);
}

/// Position of the ':' of "FILE.h5:/DATASET" (also .hdf5, .he5), or npos.
std::size_t hdf5_separator(const std::string& path) {
  for (const char* ext : {".h5:", ".hdf5:", ".he5:"}) {
    const std::string e = ext;
    for (std::size_t at = 0; at + e.size() <= path.size(); ++at)
      if (has_suffix_nocase(path.substr(0, at + e.size()), e)) return at + e.size() - 1;
  }
  return std::string::npos;
}

const char* raw_type_name(Raw_type t) {
  switch (t) {
    case Raw_type::uint8: return "uint8";
    case Raw_type::uint16: return "uint16";
    case Raw_type::int16: return "int16";
    case Raw_type::uint32: return "uint32";
    case Raw_type::int32: return "int32";
    case Raw_type::float32: return "float32";
    case Raw_type::float64: return "float64";
  }
  return "?";
}

template <class T>
Word_decoder pick_decoder(bool big_endian) {
  return big_endian ? &decode_word<T, true> : &decode_word<T, false>;
}

}  // namespace

bool reads_dicom() { return itk_backend_available(); }

std::vector<std::string> voxel_image_files(const std::string& path) {
  std::vector<std::string> files{path};
  try {
    if (const std::size_t h5 = hdf5_separator(path); h5 != std::string::npos) return {path.substr(0, h5)};
    std::error_code ec;
    if (path.find('*') != std::string::npos || std::filesystem::is_directory(path, ec)) return tiff_slices(path);
    if (has_suffix_nocase(path, ".nrrd") || has_suffix_nocase(path, ".nhdr")) {
      const Nrrd_header_scan scan = scan_nrrd_header(path);
      files.insert(files.end(), scan.data_files.begin(), scan.data_files.end());
    } else if (has_suffix_nocase(path, ".mha") || has_suffix_nocase(path, ".mhd")) {
      if (std::string data = metaimage_data_file(path); !data.empty()) files.push_back(data);
    } else {
      for (const std::string& image : analyze_image_files(path)) files.push_back(image);
    }
  } catch (const Input_error&) {
  }
  return files;
}

Binary_volume<> read_voxel_image(const std::string& path, const Voxel_selection& sel, Image_info* info,
                                 const std::optional<Voxel_box>& box) {
  check_selection(path, sel);
  Image_info scratch;
  if (!info) info = &scratch;
  *info = Image_info{};
  const std::size_t h5 = hdf5_separator(path);
  if (h5 != std::string::npos) return read_hdf5_volume(path.substr(0, h5), path.substr(h5 + 1), sel, info, box);
  if (path.find('*') != std::string::npos) return read_tiff_stack(tiff_slices(path), sel, info, box);
  if (has_suffix_nocase(path, ".longvol")) return read_dgtal_volume(path, true, sel, info, box);
  if (has_suffix_nocase(path, ".vol")) return read_dgtal_volume(path, false, sel, info, box);
  if (has_suffix_nocase(path, ".nii") || has_suffix_nocase(path, ".nii.gz")) return read_nifti(path, sel, info, box);
  if (has_suffix_nocase(path, ".nrrd") || has_suffix_nocase(path, ".nhdr")) return read_nrrd(path, sel, info, box);
  if (has_suffix_nocase(path, ".mha") || has_suffix_nocase(path, ".mhd")) return read_metaimage(path, sel, info, box);
  if (has_suffix_nocase(path, ".tif") || has_suffix_nocase(path, ".tiff")) return read_tiff(path, sel, info, box);
  if (has_suffix_nocase(path, ".h5") || has_suffix_nocase(path, ".hdf5") || has_suffix_nocase(path, ".he5"))
    fail(path, "an HDF5 file holds many datasets: name one as FILE:/DATASET (e.g. " + path + ":/volume)");
  if (has_suffix_nocase(path, ".raw"))
    fail(path, "a raw file has no header: give its dimensions and value type (--raw-dims X,Y,Z --raw-type T with "
               "the dlap tool, read_raw_volume() in C++)");
  if (is_dicom(path)) return read_itk(path, sel, info, box);
  if (std::filesystem::is_directory(path)) return read_tiff_stack(tiff_slices(path), sel, info, box);
  for (const char* suffix : {".vtk", ".gipl", ".gipl.gz", ".mrc"})
    if (has_suffix_nocase(path, suffix)) return read_itk(path, sel, info, box);
  return read_with_imageio(path, sel, info, box);
}

namespace volume_detail {

bool is_dicom(const std::string& path) {
  auto dicom_file = [](const std::filesystem::path& p) {
    if (has_suffix_nocase(p.string(), ".dcm")) return true;
    std::ifstream in(p, std::ios::binary);
    char magic[132] = {};
    return in.read(magic, sizeof magic) && std::memcmp(magic + 128, "DICM", 4) == 0;
  };
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return std::filesystem::is_regular_file(path, ec) && dicom_file(path);
  int looked = 0;  // the first few files say what the folder holds
  for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    if (dicom_file(entry.path())) return true;
    if (++looked == 8) break;
  }
  return false;
}

}  // namespace volume_detail

Binary_volume<> read_raw_volume(const std::string& path, std::array<int, 3> dims, Raw_type type, bool big_endian,
                                const Voxel_selection& sel, Image_info* info, const std::optional<Voxel_box>& box) {
  check_selection(path, sel);
  for (int a = 0; a < 3; ++a)
    if (dims[a] <= 0) fail(path, "raw volume dimensions must be positive (got " + dims_text(dims) + ")");
  Word_decoder decode = nullptr;
  std::size_t word = 0;
  switch (type) {
    case Raw_type::uint8: decode = pick_decoder<std::uint8_t>(big_endian); word = 1; break;
    case Raw_type::uint16: decode = pick_decoder<std::uint16_t>(big_endian); word = 2; break;
    case Raw_type::int16: decode = pick_decoder<std::int16_t>(big_endian); word = 2; break;
    case Raw_type::uint32: decode = pick_decoder<std::uint32_t>(big_endian); word = 4; break;
    case Raw_type::int32: decode = pick_decoder<std::int32_t>(big_endian); word = 4; break;
    case Raw_type::float32: decode = pick_decoder<float>(big_endian); word = 4; break;
    case Raw_type::float64: decode = pick_decoder<double>(big_endian); word = 8; break;
  }
  if (!decode) fail(path, "unknown raw value type");
  const std::uintmax_t file_size = regular_file_size(path);
  check_volume_memory(path, dims, 0, box);
  const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  const std::uintmax_t needed = std::uintmax_t(count) * word;
  const std::string what = dims_text(dims) + " " + raw_type_name(type) + " values (" + std::to_string(needed) + " bytes)";
  if (file_size < needed)
    fail(path, "truncated raw volume: " + std::to_string(file_size) + " bytes for " + what);
  if (file_size > needed)
    fail(path, "raw volume longer than declared: " + std::to_string(file_size) + " bytes for " + what +
                   " (wrong dimensions or type?)");
  std::ifstream in;
  open_input(path, in);
  Volume_builder builder(path, dims, sel, {}, box);
  File_source src(in, path);
  decode_payload(path, src, count, word, decode, builder);
  if (info) *info = Image_info{};
  return builder.finish(std::string("raw ") + raw_type_name(type) + (word == 1 ? "" : big_endian ? " big-endian" : " little-endian"),
                        info);
}

void write_vol(const std::string& path, const Binary_volume<>& v, int version) {
  if (version != 2 && version != 3)
    throw Input_error(path + ": write_vol: unsupported .vol version " + std::to_string(version) + " (2 or 3)");
  if (v.size() == 0) throw Input_error(path + ": write_vol: the volume is empty");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Input_error(path + ": cannot open for writing: " + std::strerror(errno));
  const std::array<int, 3>& d = v.dims();
  const Lattice_point& lo = v.lower();
  out << "Center-X: " << lo[0] + (d[0] - 1) / 2 << "\n"
      << "Center-Y: " << lo[1] + (d[1] - 1) / 2 << "\n"
      << "Center-Z: " << lo[2] + (d[2] - 1) / 2 << "\n"
      << "X: " << d[0] << "\n"
      << "Y: " << d[1] << "\n"
      << "Z: " << d[2] << "\n"
      << "Voxel-Size: 1\n"
      << "Alpha-Color: 0\n"
      << "Voxel-Endian: 0\n"
      << "Int-Endian: 0123\n"
      << "Version: " << version << "\n"
      << ".\n";

  std::vector<unsigned char> chunk(chunk_bytes), packed(chunk_bytes);
  z_stream zs;
  std::memset(&zs, 0, sizeof zs);
  if (version == 3 && deflateInit(&zs, Z_DEFAULT_COMPRESSION) != Z_OK)
    throw Input_error(path + ": cannot initialise zlib");
  struct Deflate_end {
    z_stream* zs;
    bool active;
    ~Deflate_end() {
      if (active) deflateEnd(zs);
    }
  } guard{&zs, version == 3};

  const std::size_t total = v.size();
  for (std::size_t done = 0; done < total || version == 3;) {
    const std::size_t n = std::min(chunk_bytes, total - done);
    for (std::size_t i = 0; i < n; ++i) chunk[i] = v.at(done + i) ? 255 : 0;
    done += n;
    if (version == 2) {
      out.write(reinterpret_cast<const char*>(chunk.data()), std::streamsize(n));
      continue;
    }
    const bool last = done == total;
    zs.next_in = chunk.data();
    zs.avail_in = static_cast<uInt>(n);
    int r;
    do {
      zs.next_out = packed.data();
      zs.avail_out = static_cast<uInt>(packed.size());
      r = deflate(&zs, last ? Z_FINISH : Z_NO_FLUSH);
      if (r == Z_STREAM_ERROR) throw Input_error(path + ": zlib compression failed");
      out.write(reinterpret_cast<const char*>(packed.data()), std::streamsize(packed.size() - zs.avail_out));
    } while (zs.avail_out == 0 || (last && r != Z_STREAM_END));
    if (last) break;
  }
  out.close();
  if (!out) throw Input_error(path + ": write failed");
}

}  // namespace dlap
