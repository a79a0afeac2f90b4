// What every voxel-image reader of src/io shares: errors that name the file, the memory check,
// the volume being filled (selection, value range, axis remapping), payload byte sources
// (plain and zlib) and word decoding. Not installed: include/dlap/io/volume_io.h is the API.
#ifndef DLAP_SRC_IO_VOLUME_IO_INTERNAL_H
#define DLAP_SRC_IO_VOLUME_IO_INTERNAL_H

#include <zlib.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "dlap/io/volume_io.h"
#include "dlap/support/errors.h"  // number_text
#include "file_checks.h"          // fail

namespace dlap::volume_detail {

constexpr std::size_t chunk_bytes = std::size_t(1) << 16;  // a multiple of every word size

using io_detail::fail;
std::string dims_text(const std::array<int, 3>& d);
/// Size of a regular, readable file; Input_error otherwise.
std::uintmax_t regular_file_size(const std::string& path);
void open_input(const std::string& path, std::ifstream& in);
/// The first n bytes of a file (fewer when it is shorter), inflated when it is gzip data.
std::string leading_bytes(const std::string& path, std::size_t n);
/// Checks the memory of the volume (plus `extra_bytes_per_voxel` of reader buffers) before
/// anything large exists. Also guards the products below: after this, X * Y * Z * 8 fits.
/// With a box, the volume is the box: its voxels are counted, and the reader buffers are still
/// per voxel of the image.
void check_volume_memory(const std::string& path, const std::array<int, 3>& dims, double extra_bytes_per_voxel = 0,
                         const std::optional<Voxel_box>& box = std::nullopt);
/// Refuses, before the volume is allocated, a payload that cannot hold `needed` bytes:
/// `available` bytes of file, raw or (when `compressed`) deflated, which expands at most 1032
/// times. A compressed payload declaring more than 64 times its size (and over 64 MiB) is
/// inflated once first, counting, from byte `offset` of the file: so the memory for the volume
/// is taken only for data the file really holds (a 17 MB zlib bomb does not cost 17 GiB before
/// it is found truncated), whatever the memory limit.
/// For a box read (`box`), only a box larger than 64 Mi voxels is inflated first: the memory
/// taken before the data is found is the box's.
void check_payload_fits(const std::string& path, std::uintmax_t available, double needed, bool compressed,
                        const std::string& what, std::uintmax_t offset = 0,
                        const std::optional<Voxel_box>& box = std::nullopt);
/// Throws Input_error for an invalid selection (lower > upper, NaN, NaN label).
void check_selection(const std::string& path, const Voxel_selection& sel);
/// A dimension read from a header: positive and at most INT_MAX, else Input_error naming `field`.
int checked_dimension(const std::string& path, const std::string& field, long long value);

/// Where each axis of the file goes in the volume: file axis a becomes volume axis to[a],
/// reversed when flip[a]. The identity keeps the file's index order.
struct Axis_map {
  std::array<int, 3> to{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};
  bool identity() const { return to == std::array<int, 3>{0, 1, 2} && !flip[0] && !flip[1] && !flip[2]; }
};

/// The voxel-to-world geometry of a file: world(i) = origin + sum_a i_a * axis[a] for the file's
/// index i. Splits it into an Axis_map, the spacing and origin of the remapped volume, or, when
/// an axis is not along a world axis (oblique), into the identity map with spacing |axis[a]|.
struct File_geometry {
  std::array<std::array<double, 3>, 3> axis{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  std::array<double, 3> origin{0, 0, 0};
};
/// Fills info->spacing, info->origin, info->axis_aligned, info->largest_axis_angle and returns
/// the map to world axis order. Input_error for a zero, non-finite or degenerate axis.
Axis_map resolve_geometry(const std::string& path, const File_geometry& g, const std::array<int, 3>& file_dims,
                          Image_info& info);

/// `box`, when it lies inside an image of `dims` voxels (volume axes); Input_error otherwise.
Voxel_box checked_box(const std::string& path, const std::array<int, 3>& dims, const Voxel_box& box);

/// The volume being filled, one value at a time in the file's order (x fastest). With a box (in
/// the volume's axes, after the Axis_map), only the box's voxels are kept: the volume is the box,
/// at the whole image's lattice coordinates, and the values outside it are skipped (whole rows
/// and planes by values_to_skip(), which a reader passes over without decoding them).
class Volume_builder {
 public:
  Volume_builder(const std::string& path, const std::array<int, 3>& file_dims, const Voxel_selection& sel,
                 const Axis_map& map = {}, const std::optional<Voxel_box>& box = std::nullopt);
  void push(double value);
  std::size_t pushed() const { return next_; }
  /// The values from the next one on that lie outside the box: the rest of the current file
  /// row and the rows after it, or of the plane and the planes after it, when they are outside.
  /// 0 without a box, or when the next value's row is in the box.
  std::size_t values_to_skip() const;
  /// Passes over n values without reading them (those of the box among them stay outside).
  void skip(std::size_t n);
  /// Passes over the values before file voxel `at` (x, y, z of the file; not before the next).
  void skip_to(const std::array<long long, 3>& at) {
    skip(file_index(std::size_t(at[0]), std::size_t(at[1]), std::size_t(at[2])) - next_);
  }
  /// True when the box's last value (in file order) was pushed: the rest of the file is not needed.
  bool box_complete() const { return box_ && next_ > last_in_box_; }
  /// Whether a box is read.
  bool reads_box() const { return bool(box_); }
  /// How the box was read, for Image_info::box_reading (e.g. "by offset").
  void set_box_reading(const std::string& how) { box_reading_ = how; }
  /// Values pushed from now on are slope * v + inter (NIfTI's scl_slope, scl_inter).
  void set_linear_scaling(double slope, double inter) { slope_ = slope, inter_ = inter, scaled_ = true; }
  /// The volume in voxel units; fills info (format, dims, value range, selected count) without
  /// touching its geometry fields.
  Binary_volume<> finish(const std::string& format, Image_info* info);

 private:
  std::size_t target_index() const;
  /// The position in the file's order (x fastest) of file voxel (x, y, z).
  std::size_t file_index(std::size_t x, std::size_t y, std::size_t z) const {
    return x + std::size_t(file_dims_[0]) * (y + std::size_t(file_dims_[1]) * z);
  }
  bool in_box(int file_axis, int file_coordinate) const;
  void advance();
  std::string path_;
  Voxel_selection sel_;
  Axis_map map_;
  std::array<int, 3> file_dims_;
  std::optional<Voxel_box> box_;
  std::size_t last_in_box_ = 0;  // file index of the box's last voxel
  std::string box_reading_ = "the whole image decoded, the box kept";
  std::array<std::size_t, 3> stride_{};  // volume index step per file axis
  Binary_volume<> volume_;
  std::array<int, 3> at_{0, 0, 0};  // file index of the next value
  void note_value(double value);
  std::vector<double> values_;  // distinct integer values seen, sorted, until too many
  bool listing_values_ = true;
  double last_value_ = std::numeric_limits<double>::quiet_NaN();
  std::size_t next_ = 0, selected_ = 0;
  double slope_ = 1, inter_ = 0;
  bool scaled_ = false;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
};

/// A stream of payload bytes.
class Byte_source {
 public:
  virtual ~Byte_source() = default;
  /// Fills up to n bytes; returns fewer only when the data ends.
  virtual std::size_t read(unsigned char* out, std::size_t n) = 0;
  /// Called after the declared payload was read: Input_error if more data follows.
  virtual void expect_end() = 0;
  /// Passes over n bytes; returns fewer only when the data ends. Reads and drops them unless
  /// the source can seek.
  virtual std::size_t skip(std::size_t n);
  /// How a box is read from this source (Image_info::box_reading).
  virtual const char* box_reading() const { return "streamed from the start, the box kept"; }
};

class File_source final : public Byte_source {
 public:
  File_source(std::istream& in, const std::string& path) : in_(in), path_(path) {}
  std::size_t read(unsigned char* out, std::size_t n) override;
  void expect_end() override;
  /// Seeks: only the box's rows are read from the file.
  std::size_t skip(std::size_t n) override;
  const char* box_reading() const override { return "by offset (only the box's rows)"; }

 private:
  std::istream& in_;
  std::string path_;
};

/// Places in a deflate stream where inflating can start again: after a deflate block, with the
/// 32 KiB of output before it (the technique of zlib's examples/zran.c). Built while a stream
/// is inflated in order and kept for the process, one index per file and stream, so that a
/// later box read of the same file starts at the last place before its box rather than at the
/// stream's start: the slabs of a .nii.gz read one after the other inflate the file about once.
struct Inflate_index;
/// Drops every index (bench/bench_box_reads.cpp: box reads as without them).
void forget_inflate_indexes();

/// Inflates a zlib (or gzip) stream read from `in` (positioned at the stream's start).
class Zlib_source final : public Byte_source {
 public:
  Zlib_source(std::istream& in, const std::string& path);
  ~Zlib_source() override;
  Zlib_source(const Zlib_source&) = delete;
  Zlib_source& operator=(const Zlib_source&) = delete;
  std::size_t read(unsigned char* out, std::size_t n) override;
  void expect_end() override;
  /// Inflates what the stream holds after the declared payload (which a format may allow, as
  /// NIfTI does), then Input_error if bytes follow the stream's end in the file.
  void expect_nothing_after_stream();
  /// Starts at the file's last indexed place before the skipped bytes' end, when there is one.
  std::size_t skip(std::size_t n) override;
  const char* box_reading() const override;

 private:
  void note_place();
  void jump_to(std::size_t point);
  std::istream& in_;
  std::string path_;
  std::vector<unsigned char> input_;
  z_stream zs_;
  bool stream_end_ = false, input_eof_ = false, jumped_ = false;
  std::uint64_t stream_start_ = 0;  // byte of the file where the stream starts
  std::uint64_t input_start_ = 0;   // byte of the stream where input_ starts
  std::uint64_t out_ = 0;           // bytes of output so far
  std::shared_ptr<Inflate_index> index_;
};

/// Decodes one word of T stored little- or big-endian into a double.
template <class T, bool Big_endian>
double decode_word(const unsigned char* p) {
  constexpr std::size_t n = sizeof(T);
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < n; ++i) bits |= std::uint64_t(p[Big_endian ? n - 1 - i : i]) << (8 * i);
  if constexpr (std::is_same_v<T, float>) {
    const std::uint32_t b32 = static_cast<std::uint32_t>(bits);
    float f;
    std::memcpy(&f, &b32, sizeof f);
    return f;
  } else if constexpr (std::is_same_v<T, double>) {
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  } else if constexpr (std::is_signed_v<T>) {
    using U = std::make_unsigned_t<T>;
    return double(static_cast<T>(static_cast<U>(bits)));
  } else {
    return double(static_cast<T>(bits));
  }
}

using Word_decoder = double (*)(const unsigned char*);

/// A scalar value type of a file: its size and decoder, by kind and byte order.
enum class Value_kind { unsigned_int, signed_int, floating };
/// The decoder of `bytes`-byte words of `kind` (nullptr when unsupported: 1/2/4/8-byte
/// integers, 4/8-byte floats are).
Word_decoder pick_word_decoder(Value_kind kind, std::size_t bytes, bool big_endian);

/// Decodes `count` words of `word_size` bytes from `src` into `builder`; Input_error when the
/// data ends early or (`check_end`) continues past the declared words. Passes over the rows and
/// planes outside the builder's box, and stops after its last voxel.
void decode_payload(const std::string& path, Byte_source& src, std::size_t count, std::size_t word_size,
                    Word_decoder decode, Volume_builder& builder, bool check_end = true);

/// Whether this machine stores words most significant byte first (the libraries that convert
/// to the host's order then need the host's decoder).
bool host_big_endian();

/// Case-insensitive suffix test.
bool has_suffix_nocase(const std::string& s, const std::string& suffix);

/// Refuses a NIfTI-1 or NIfTI-2 header that libnifti2 must not be given (nifti_header.cpp):
/// dim[0] outside 1..7, a dimension outside 1..INT_MAX, a 4-D image, non-finite pixdim, qform
/// or sform, a single file's vox_offset inside its header or beyond its end, an image larger
/// than the memory limit (Resource_error).
void check_nifti_header(const std::string& path, std::uintmax_t file_size);

/// The size of an Analyze 7.5 header (and of NIfTI-1's, which extends it).
constexpr std::size_t analyze_header_size = 348;
/// Refuses, given the first analyze_header_size bytes `head` of a file ImageIO will read, an
/// Analyze header ImageIO must not be given (nifti_header.cpp): ImageIO takes any file whose
/// sizeof_hdr is 348 for one, whatever its name, reads the 348 bytes without checking that the
/// file holds them, sprintf()s `orient` into room for two characters and strlen()s text fields
/// that need not end in the header. A .hdr name must hold such a header, and its .img beside it
/// (when there) must be a regular file.
void check_analyze_header(const std::string& path, const std::string& head);
/// The image files ImageIO opens beside an Analyze header FILE.hdr (or FILE.hdr.gz):
/// FILE.img and FILE.img.gz; none for another name.
std::vector<std::string> analyze_image_files(const std::string& path);

/// What a NRRD header holds that must be known before teem reads it (nrrd_header.cpp).
struct Nrrd_header_scan {
  std::vector<std::string> data_files;  // detached data, resolved against the header's folder
  bool data_list_or_pattern = false;    // `data file: LIST` or `data file: FORMAT MIN MAX STEP`
  bool skips = false;                   // line skip or byte skip
  bool ended = false;                   // a blank line ends the header (attached data follows it)
  long long data_offset = 0;            // the byte after that blank line
};
/// Reads the header of a .nrrd or .nhdr as teem will, and refuses what teem must not be given:
/// no NRRD magic, a per-axis field before `dimension`, a field line over 512 bytes (teem formats
/// its messages into 1 KB buffers; comments, `content` and `key:=value` lines are stored, not
/// formatted),
/// a data file that is missing or not a regular file (a FIFO would block), a data file pattern
/// with anything but one integer conversion (teem gives it to sprintf), a list or pattern of
/// more than 65536 files.
Nrrd_header_scan scan_nrrd_header(const std::string& path);
/// A data file named by a header: a regular file (so that opening it cannot block or read a
/// device), else Input_error naming both.
void check_data_file(const std::string& header, const std::string& data_file);

/// The ElementDataFile of a MetaImage header, resolved against its folder; "" for LOCAL.
std::string metaimage_data_file(const std::string& path);

// The readers of the other files of src/io, chosen by read_voxel_image.
Binary_volume<> read_nifti(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box);
Binary_volume<> read_metaimage(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box);
Binary_volume<> read_nrrd(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box);
Binary_volume<> read_tiff(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box);
/// The slices of a TIFF stack given as a folder (its .tif/.tiff files) or a pattern with '*'
/// (the files it matches), in natural name order (slice2 before slice10).
std::vector<std::string> tiff_slices(const std::string& folder_or_pattern);

/// Whether dlap was built with the ITK backend (itk_reader.cpp).
bool itk_backend_available();
/// Through ITK: a folder of one DICOM series, a DICOM file, .vtk, .gipl, .mrc. Built
/// without ITK, an Input_error that says how to get it.
Binary_volume<> read_itk(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box);
/// A DICOM file (.dcm or "DICM" at byte 128), or a folder holding one.
bool is_dicom(const std::string& path);

}  // namespace dlap::volume_detail

#endif
