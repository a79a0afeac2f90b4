// The NIfTI-1 and NIfTI-2 headers checked field by field before libnifti2 reads them:
// libnifti2 trusts dim[0] as the length of its 8-entry arrays (a crafted dim[0] smashes its
// stack), multiplies the dimensions without overflow checks, reads a vox_offset below the
// header as voxels, and prints its own errors. Only a header that passes here reaches it.
// The Analyze 7.5 header (NIfTI-1's 348-byte ancestor, read by CGAL ImageIO) likewise.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "volume_io_internal.h"

namespace dlap::volume_detail {
namespace {

constexpr std::int32_t nifti1_size = 348, nifti2_size = 540;

/// Fields of a header stored in either byte order.
class Header_fields {
 public:
  Header_fields(const std::string& bytes, bool swapped) : bytes_(bytes), swapped_(swapped) {}
  template <class T>
  T at(std::size_t offset) const {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes_.data() + offset, sizeof(T));
    if (swapped_)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  std::string text(std::size_t offset, std::size_t n) const { return bytes_.substr(offset, n); }

 private:
  const std::string& bytes_;
  bool swapped_;
};

std::int32_t swapped32(std::int32_t v) {
  const std::uint32_t u = std::uint32_t(v);
  return std::int32_t((u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24));
}

/// Integers as integers (a byte offset of 2^40 is 1099511627776, not 1.09951e+12).
std::string number(double v) {
  return std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9e15 ? std::to_string(static_cast<long long>(v))
                                                                        : number_text(v);
}

/// The layout of one version: where each checked field is and how wide.
struct Layout {
  int version;
  std::size_t size, magic_at, magic_size, dim_at, pixdim_at, vox_offset_at, qform_at, sform_at, quatern_at, srow_at;
  bool wide;  // NIfTI-2: 64-bit dims and offsets, double reals, 32-bit codes
  const char* single_magic;
  const char* pair_magic;
};
constexpr Layout nifti1{1, 348, 344, 4, 40, 76, 108, 252, 254, 256, 280, false, "n+1\0", "ni1\0"};
constexpr Layout nifti2{2, 540, 4, 8, 16, 104, 168, 344, 348, 352, 400, true, "n+2\0\r\n\032\n", "ni2\0\r\n\032\n"};

void check_fields(const std::string& path, const Header_fields& f, const Layout& l, std::uintmax_t file_size,
                  bool compressed) {
  const std::string name = "NIfTI-" + std::to_string(l.version);
  const std::string magic = f.text(l.magic_at, l.magic_size);
  const bool single = magic == std::string(l.single_magic, l.magic_size);
  if (!single && magic != std::string(l.pair_magic, l.magic_size))
    fail(path, "not a " + name + " file: its magic is '" + io_detail::printable(magic.substr(0, 3)) + "' (expected '" +
                   std::string(l.single_magic, 3) + "')");
  auto dim = [&](int i) -> long long { return l.wide ? f.at<std::int64_t>(l.dim_at + 8 * i) : f.at<std::int16_t>(l.dim_at + 2 * i); };
  auto real = [&](std::size_t offset, int i) -> double {
    return l.wide ? f.at<double>(offset + 8 * i) : double(f.at<float>(offset + 4 * i));
  };
  const long long rank = dim(0);
  if (rank < 1 || rank > 7)
    fail(path, name + " header: dim[0] = " + std::to_string(rank) + " (the number of dimensions must be 1 to 7)");
  std::array<int, 3> dims{1, 1, 1};
  for (int i = 1; i <= rank; ++i) {
    const long long d = dim(i);
    const std::string field = "dim[" + std::to_string(i) + "]";
    if (d <= 0 || d > std::numeric_limits<int>::max())
      fail(path, name + " header: " + field + " = " + std::to_string(d) + " (a dimension must be 1 to " +
                     std::to_string(std::numeric_limits<int>::max()) + ")");
    if (i > 3 && d > 1)
      fail(path, "a " + std::to_string(rank) + "-D image (" + field + " = " + std::to_string(d) +
                     "): dlap reads one 3-D volume; extract it first");
    if (i <= 3) dims[i - 1] = int(d);
  }
  for (int i = 0; i <= std::min<long long>(rank, 3); ++i)
    if (!std::isfinite(real(l.pixdim_at, i)))
      fail(path, name + " header: pixdim[" + std::to_string(i) + "] = " + number(real(l.pixdim_at, i)) +
                     " is not a finite voxel size");
  const int qform = l.wide ? f.at<std::int32_t>(l.qform_at) : f.at<std::int16_t>(l.qform_at);
  const int sform = l.wide ? f.at<std::int32_t>(l.sform_at) : f.at<std::int16_t>(l.sform_at);
  if (qform > 0)
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(real(l.quatern_at, i)))
        fail(path, name + " header: the qform (quatern_b ... qoffset_z) holds " + number(real(l.quatern_at, i)));
  if (sform > 0)
    for (int i = 0; i < 12; ++i)
      if (!std::isfinite(real(l.srow_at, i)))
        fail(path, name + " header: the sform (srow_x, srow_y, srow_z) holds " + number(real(l.srow_at, i)));
  // The image's size is checked against the memory limit before libnifti2 multiplies it out.
  check_volume_memory(path, dims);
  const double offset = l.wide ? double(f.at<std::int64_t>(l.vox_offset_at)) : double(f.at<float>(l.vox_offset_at));
  if (single) {
    const double least = double(l.size + 4);  // the header and its 4-byte extension flag
    if (!(offset >= least) || offset != std::floor(offset) || offset > 9e15)
      fail(path, name + " header: vox_offset = " + number(offset) + " (the voxels of a single file start at byte " +
                     number(least) + " or later, after the header)");
    if (!compressed && offset > double(file_size))
      fail(path, "truncated file: vox_offset = " + number(offset) + " lies beyond its " + std::to_string(file_size) +
                     " bytes");
  }
}

/// The byte order of a header whose first field, sizeof_hdr, is one of `sizes`: true when
/// swapped, false when native; nullopt when it is none of them.
std::optional<bool> swapped_for(const std::string& bytes, std::initializer_list<std::int32_t> sizes) {
  if (bytes.size() < 4) return std::nullopt;
  std::int32_t size;
  std::memcpy(&size, bytes.data(), 4);
  for (std::int32_t s : sizes)
    if (size == s) return false;
  for (std::int32_t s : sizes)
    if (swapped32(size) == s) return true;
  return std::nullopt;
}

}  // namespace

std::vector<std::string> analyze_image_files(const std::string& path) {
  const bool gz = has_suffix_nocase(path, ".hdr.gz");
  if (!gz && !has_suffix_nocase(path, ".hdr")) return {};
  const std::string stem = path.substr(0, path.size() - (gz ? 7 : 4));
  return {stem + ".img", stem + ".img.gz"};
}

void check_analyze_header(const std::string& path, const std::string& head) {
  const std::vector<std::string> images = analyze_image_files(path);
  const std::optional<bool> swapped = swapped_for(head, {std::int32_t(analyze_header_size)});
  if (!swapped) {
    if (!images.empty()) {
      std::int32_t size = 0;
      std::memcpy(&size, head.data(), std::min<std::size_t>(4, head.size()));
      fail(path, "not an Analyze header: sizeof_hdr is " + std::to_string(size) + " (348 expected)");
    }
    return;  // another format of ImageIO's
  }
  if (head.size() < analyze_header_size)
    fail(path, "truncated Analyze header: " + std::to_string(head.size()) + " of its 348 bytes");
  const Header_fields f(head, *swapped);
  for (int i = 1; i <= 3; ++i)
    if (const std::int16_t d = f.at<std::int16_t>(40 + 2 * std::size_t(i)); d < 1)
      fail(path, "Analyze header: dim[" + std::to_string(i) + "] = " + std::to_string(d) + " (a dimension must be positive)");
  // ImageIO sprintf()s `orient` into room for two characters.
  const int orient = f.at<signed char>(252);
  if (orient < -9 || orient > 99)
    fail(path, "Analyze header: orient = " + std::to_string(orient) + " (the orientation code is 0 to 5)");
  // ... and strlen()s these text fields.
  const std::pair<const char*, std::size_t> texts[] = {{"descrip", 148}, {"originator", 253}, {"generated", 263},
                                                       {"scannum", 273}, {"patient_id", 283}, {"exp_date", 293},
                                                       {"exp_time", 303}};
  for (const auto& [name, at] : texts)
    if (head.find('\0', at) == std::string::npos)
      fail(path, std::string("Analyze header: the text field ") + name + " has no end (no NUL byte before the header's end)");
  for (const std::string& image : images) {
    std::error_code ec;
    if (std::filesystem::exists(image, ec)) check_data_file(path, image);
  }
}

void check_nifti_header(const std::string& path, std::uintmax_t file_size) {
  const bool compressed = has_suffix_nocase(path, ".gz");
  const std::string bytes = leading_bytes(path, nifti2_size);
  if (bytes.size() < 4) fail(path, "too short to be a NIfTI file (" + std::to_string(bytes.size()) + " bytes)");
  const std::optional<bool> swapped = swapped_for(bytes, {nifti1_size, nifti2_size});
  std::int32_t size;
  std::memcpy(&size, bytes.data(), 4);
  if (!swapped) fail(path, "not a NIfTI file: sizeof_hdr is " + std::to_string(size) + " (348 for NIfTI-1, 540 for NIfTI-2)");
  if (*swapped) size = swapped32(size);
  const Layout& layout = size == nifti1_size ? nifti1 : nifti2;
  if (bytes.size() < layout.size)
    fail(path, "truncated NIfTI-" + std::to_string(layout.version) + " header: " + std::to_string(bytes.size()) + " of " +
                   std::to_string(layout.size) + " bytes");
  check_fields(path, Header_fields(bytes, *swapped), layout, file_size, compressed);
}

}  // namespace dlap::volume_detail
