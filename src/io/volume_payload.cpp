// The shared parts of the voxel-image readers (src/io/volume_io_internal.h): payloads are
// decoded in chunks straight into the Binary_volume, so no buffer of the size of the image is
// needed, and the only large allocation (the volume) is checked against the memory limit first.
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>
#include <fstream>

#include "dlap/support/errors.h"
#include "dlap/support/resources.h"
#include "file_checks.h"
#include "volume_io_internal.h"

namespace dlap {

bool Voxel_selection::selects(double v) const {
  if (labels.empty()) return lower <= v && v <= upper;
  return std::find(labels.begin(), labels.end(), v) != labels.end();
}

std::string Voxel_selection::describe() const {
  if (labels.empty()) return "[" + number_text(lower) + ", " + number_text(upper) + "]";
  std::string s = labels.size() == 1 ? "label " : "labels ";
  for (std::size_t i = 0; i < labels.size(); ++i) s += (i ? ", " : "") + number_text(labels[i]);
  return s;
}

namespace volume_detail {

std::string dims_text(const std::array<int, 3>& d) {
  return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}

void check_selection(const std::string& path, const Voxel_selection& sel) {
  if (std::isnan(sel.lower) || std::isnan(sel.upper) || sel.lower > sel.upper)
    fail(path, "invalid voxel selection [" + std::to_string(sel.lower) + ", " + std::to_string(sel.upper) +
                   "] (need lower <= upper, no NaN)");
  for (double label : sel.labels)
    if (!std::isfinite(label)) fail(path, "invalid label " + std::to_string(label) + " in the voxel selection");
}

std::uintmax_t regular_file_size(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail(path, "cannot open: " + io_detail::missing_file_reason(path));
  if (!fs::is_regular_file(st)) fail(path, "cannot open: not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot open: " + ec.message());
  return size;
}

std::string leading_bytes(const std::string& path, std::size_t n) {
  gzFile file = ::gzopen(path.c_str(), "rb");
  if (!file) fail(path, std::string("cannot open for reading: ") + std::strerror(errno));
  std::string bytes(n, '\0');
  const int got = ::gzread(file, bytes.data(), unsigned(n));
  int status = Z_OK;
  const std::string reason = ::gzerror(file, &status);
  ::gzclose(file);
  if (got < 0 || status != Z_OK)  // Z_BUF_ERROR: the stream is cut before the bytes asked for
    fail(path, "unreadable or corrupt gzip data (" + reason + ")");
  bytes.resize(std::size_t(got));
  return bytes;
}

void open_input(const std::string& path, std::ifstream& in) {
  in.open(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open for reading: ") + std::strerror(errno));
}

namespace {
double voxel_count(const std::array<int, 3>& dims) { return double(dims[0]) * double(dims[1]) * double(dims[2]); }
}  // namespace

void check_volume_memory(const std::string& path, const std::array<int, 3>& dims, double extra_bytes_per_voxel,
                         const std::optional<Voxel_box>& box) {
  const double voxels = voxel_count(dims);
  const double kept = box ? voxel_count(box->dims) : voxels;
  check_memory(kept * Binary_volume<>::memory_bytes({1, 1, 1}) + voxels * extra_bytes_per_voxel,
               path + ": a voxel image of " + dims_text(dims) + " voxels" +
                   (box ? " (a box of " + dims_text(box->dims) + " of it)" : std::string()));
}

namespace {
// Inflates the zlib or gzip stream at `offset` of the file until `needed` bytes came out (the
// reader then checks its end); Zlib_source throws if it ends or breaks first.
void inflate_counting(const std::string& path, std::uintmax_t offset, double needed) {
  std::ifstream in;
  open_input(path, in);
  in.seekg(std::streamoff(offset));
  Zlib_source src(in, path);
  std::vector<unsigned char> buffer(std::size_t(1) << 20);
  double total = 0;
  while (total < needed) {
    const std::size_t want = std::size_t(std::min(double(buffer.size()), needed - total));
    const std::size_t got = src.read(buffer.data(), want);
    if (got == 0) break;
    total += double(got);
  }
  if (total < needed)
    fail(path, "truncated compressed payload: the stream holds " + std::to_string(std::uintmax_t(total)) +
                   " bytes, not the " + std::to_string(std::uintmax_t(needed)) + " declared");
}
}  // namespace

void check_payload_fits(const std::string& path, std::uintmax_t available, double needed, bool compressed,
                        const std::string& what, std::uintmax_t offset, const std::optional<Voxel_box>& box) {
  if (!compressed && double(available) < needed)
    fail(path, "truncated payload: " + std::to_string(available) + " bytes of voxel data instead of the " +
                   std::to_string(std::uintmax_t(needed)) + " of " + what);
  if (compressed && double(available) * 1032.0 + 64.0 < needed)
    fail(path, "truncated compressed payload: " + std::to_string(available) + " bytes of compressed data cannot hold the " +
                   std::to_string(std::uintmax_t(needed)) + " bytes of " + what + " (deflate expands at most 1032 times)");
  const double kept = box ? voxel_count(box->dims) : needed;
  if (compressed && needed > 64.0 * double(available) && kept > 64.0 * 1024 * 1024) inflate_counting(path, offset, needed);
}

int checked_dimension(const std::string& path, const std::string& field, long long value) {
  if (value <= 0) fail(path, field + " = " + std::to_string(value) + " must be positive");
  if (value > std::numeric_limits<int>::max())
    fail(path, field + " = " + std::to_string(value) + " overflows (largest dimension: " +
                   std::to_string(std::numeric_limits<int>::max()) + ")");
  return int(value);
}

bool host_big_endian() {
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

bool has_suffix_nocase(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) !=
        std::tolower(static_cast<unsigned char>(suffix[i])))
      return false;
  return true;
}

// ------------------------------------------------------------------ geometry
Axis_map resolve_geometry(const std::string& path, const File_geometry& g, const std::array<int, 3>& file_dims,
                          Image_info& info) {
  constexpr double pi = 3.14159265358979323846;
  Axis_map map;
  std::array<double, 3> length{};
  std::array<bool, 3> used{false, false, false};
  bool aligned = true;
  double largest_angle = 0;
  for (int a = 0; a < 3; ++a) {
    const auto& v = g.axis[a];
    length[a] = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(length[a] > 0) || !std::isfinite(length[a]))
      fail(path, "voxel axis " + std::to_string(a) + " has length " + number_text(length[a]) +
                     " (the voxel size must be positive and finite)");
    int best = 0;
    for (int b = 1; b < 3; ++b)
      if (std::abs(v[b]) > std::abs(v[best])) best = b;
    const double angle = std::acos(std::min(1.0, std::abs(v[best]) / length[a])) * 180.0 / pi;
    largest_angle = std::max(largest_angle, angle);
    if (used[best]) aligned = false;  // two voxel axes along one world axis: degenerate or oblique
    used[best] = true;
    map.to[a] = best;
    map.flip[a] = v[best] < 0;
  }
  for (double o : g.origin)
    if (!std::isfinite(o)) fail(path, "the origin is not finite");
  // Round-off of a stored rotation matrix is about 1e-7 in single precision: 1e-4 degrees.
  if (largest_angle > 1e-4) aligned = false;
  info.largest_axis_angle = largest_angle;
  info.axis_aligned = aligned;
  if (!aligned) {
    info.spacing = length;
    info.origin = {0, 0, 0};
    return Axis_map{};
  }
  for (int a = 0; a < 3; ++a) {
    const int b = map.to[a];
    info.spacing[b] = length[a];
    // The volume's first voxel along b is the file's last one along a when the axis is flipped.
    info.origin[b] = g.origin[b] + (map.flip[a] ? -length[a] * double(file_dims[a] - 1) : 0.0);
  }
  return map;
}

// ------------------------------------------------------------------ the volume being filled
namespace {
std::array<int, 3> mapped_dims(const std::array<int, 3>& file_dims, const Axis_map& map) {
  std::array<int, 3> d{};
  for (int a = 0; a < 3; ++a) d[map.to[a]] = file_dims[a];
  return d;
}
}  // namespace

Voxel_box checked_box(const std::string& path, const std::array<int, 3>& dims, const Voxel_box& box) {
  for (int a = 0; a < 3; ++a)
    if (box.lower[a] < 0 || box.dims[a] <= 0 || box.lower[a] + box.dims[a] > dims[a])
      fail(path, "the box [" + std::to_string(box.lower[a]) + ", " + std::to_string(box.lower[a] + box.dims[a]) +
                     ") along axis " + "xyz"[a] + " is not inside the image's [0, " + std::to_string(dims[a]) + ")");
  return box;
}

Volume_builder::Volume_builder(const std::string& path, const std::array<int, 3>& file_dims,
                               const Voxel_selection& sel, const Axis_map& map, const std::optional<Voxel_box>& box)
    : path_(path), sel_(sel), map_(map), file_dims_(file_dims),
      box_(box ? std::optional<Voxel_box>(checked_box(path, mapped_dims(file_dims, map), *box)) : std::nullopt),
      volume_(box_ ? Lattice_point{int(box_->lower[0]), int(box_->lower[1]), int(box_->lower[2])} : Lattice_point{0, 0, 0},
              box_ ? box_->dims : mapped_dims(file_dims, map), 1.0) {
  const std::array<int, 3>& d = volume_.dims();
  const std::array<std::size_t, 3> volume_stride{1, std::size_t(d[0]), std::size_t(d[0]) * std::size_t(d[1])};
  for (int a = 0; a < 3; ++a) stride_[a] = volume_stride[map_.to[a]];
  if (box_) {
    // The box's last voxel in file order: its largest file coordinate along every axis.
    std::array<std::size_t, 3> last{};
    for (int a = 0; a < 3; ++a) {
      const int v = map_.to[a];
      last[a] = std::size_t(map_.flip[a] ? file_dims_[a] - 1 - box_->lower[v] : box_->lower[v] + box_->dims[v] - 1);
    }
    last_in_box_ = file_index(last[0], last[1], last[2]);
  }
}

bool Volume_builder::in_box(int a, int i) const {
  const int v = map_.to[a];
  const long long c = map_.flip[a] ? file_dims_[a] - 1 - i : i;
  return c >= box_->lower[v] && c < box_->lower[v] + box_->dims[v];
}

std::size_t Volume_builder::target_index() const {
  std::size_t index = 0;
  for (int a = 0; a < 3; ++a) {
    long long i = map_.flip[a] ? file_dims_[a] - 1 - at_[a] : at_[a];
    if (box_) i -= box_->lower[map_.to[a]];
    index += std::size_t(i) * stride_[a];
  }
  return index;
}

std::size_t Volume_builder::values_to_skip() const {
  if (!box_ || at_[2] >= file_dims_[2]) return 0;
  const std::size_t row = std::size_t(file_dims_[0]), plane = row * std::size_t(file_dims_[1]);
  if (!in_box(2, at_[2])) {
    int z = at_[2] + 1;
    while (z < file_dims_[2] && !in_box(2, z)) ++z;
    return plane * std::size_t(z - at_[2]) - (std::size_t(at_[1]) * row + std::size_t(at_[0]));
  }
  if (!in_box(1, at_[1])) {
    int y = at_[1] + 1;
    while (y < file_dims_[1] && !in_box(1, y)) ++y;
    return row * std::size_t(y - at_[1]) - std::size_t(at_[0]);
  }
  return 0;
}

void Volume_builder::skip(std::size_t n) {
  next_ += n;
  const std::size_t row = std::size_t(file_dims_[0]), plane = row * std::size_t(file_dims_[1]);
  std::size_t index = file_index(std::size_t(at_[0]), std::size_t(at_[1]), std::size_t(at_[2])) + n;
  at_[2] = int(index / plane);
  index %= plane;
  at_[1] = int(index / row);
  at_[0] = int(index % row);
}

void Volume_builder::advance() {
  ++next_;
  if (++at_[0] == file_dims_[0]) {
    at_[0] = 0;
    if (++at_[1] == file_dims_[1]) {
      at_[1] = 0;
      ++at_[2];
    }
  }
}

void Volume_builder::note_value(double value) {
  // Label images come in long runs of one value: the last one is checked first.
  if (!listing_values_ || value == last_value_) return;
  last_value_ = value;
  if (value != std::floor(value)) {
    listing_values_ = false;
    values_.clear();
    return;
  }
  const auto at = std::lower_bound(values_.begin(), values_.end(), value);
  if (at != values_.end() && *at == value) return;
  if (values_.size() == Image_info::max_listed_values) {
    listing_values_ = false;
    values_.clear();
    return;
  }
  values_.insert(at, value);
}

void Volume_builder::push(double stored) {
  if (box_ && !(in_box(0, at_[0]) && in_box(1, at_[1]) && in_box(2, at_[2]))) return advance();
  const double value = scaled_ ? slope_ * stored + inter_ : stored;
  if (!std::isfinite(value))
    fail(path_, "voxel (" + std::to_string(at_[0]) + ", " + std::to_string(at_[1]) + ", " + std::to_string(at_[2]) +
                    ") has the non-finite value " + std::to_string(value));
  min_ = std::min(min_, value);
  max_ = std::max(max_, value);
  note_value(value);
  if (sel_.selects(value)) {
    volume_.set_at(map_.identity() && !box_ ? next_ : target_index(), true);
    ++selected_;
  }
  advance();
}

Binary_volume<> Volume_builder::finish(const std::string& format, Image_info* info) {
  if (info) {
    info->format = format;
    info->dims = volume_.dims();
    info->image_dims = mapped_dims(file_dims_, map_);
    info->box_reading = box_ ? box_reading_ : std::string();
    info->min_value = min_;
    info->max_value = max_;
    info->selected_voxels = selected_;
    info->values = values_;
  }
  return std::move(volume_);
}

// ------------------------------------------------------------------ payload byte sources
std::size_t File_source::read(unsigned char* out, std::size_t n) {
  in_.read(reinterpret_cast<char*>(out), std::streamsize(n));
  return std::size_t(in_.gcount());
}

std::size_t Byte_source::skip(std::size_t n) {
  std::vector<unsigned char> dropped(std::min(n, chunk_bytes));
  std::size_t done = 0;
  while (done < n) {
    const std::size_t got = read(dropped.data(), std::min(dropped.size(), n - done));
    done += got;
    if (got == 0) break;
  }
  return done;
}

std::size_t File_source::skip(std::size_t n) {
  // Readers check the payload's size before reading, so the seek stays inside the file.
  const std::streampos here = in_.tellg();
  in_.seekg(std::streamoff(n), std::ios::cur);
  if (!in_ || here == std::streampos(-1)) fail(path_, "cannot seek in the payload");
  return n;
}

void File_source::expect_end() {
  std::size_t extra = 0;
  char buffer[4096];
  while (in_.read(buffer, sizeof buffer), in_.gcount() > 0) extra += std::size_t(in_.gcount());
  if (extra > 0)
    fail(path_, "payload longer than declared: " + std::to_string(extra) +
                    " bytes follow the declared voxels (wrong dimensions?)");
}

// ------------------------------------------------------------------ words
namespace {
template <class T>
Word_decoder decoder_of(bool big_endian) {
  return big_endian ? &decode_word<T, true> : &decode_word<T, false>;
}
}  // namespace

Word_decoder pick_word_decoder(Value_kind kind, std::size_t bytes, bool big_endian) {
  switch (kind) {
    case Value_kind::unsigned_int:
      if (bytes == 1) return decoder_of<std::uint8_t>(big_endian);
      if (bytes == 2) return decoder_of<std::uint16_t>(big_endian);
      if (bytes == 4) return decoder_of<std::uint32_t>(big_endian);
      if (bytes == 8) return decoder_of<std::uint64_t>(big_endian);
      break;
    case Value_kind::signed_int:
      if (bytes == 1) return decoder_of<std::int8_t>(big_endian);
      if (bytes == 2) return decoder_of<std::int16_t>(big_endian);
      if (bytes == 4) return decoder_of<std::int32_t>(big_endian);
      if (bytes == 8) return decoder_of<std::int64_t>(big_endian);
      break;
    case Value_kind::floating:
      if (bytes == 4) return decoder_of<float>(big_endian);
      if (bytes == 8) return decoder_of<double>(big_endian);
      break;
  }
  return nullptr;
}

void decode_payload(const std::string& path, Byte_source& src, std::size_t count, std::size_t word_size,
                    Word_decoder decode, Volume_builder& builder, bool check_end) {
  std::vector<unsigned char> buffer(chunk_bytes);
  const std::size_t total = count * word_size;  // fits: check_volume_memory was called
  std::size_t done = 0;
  auto truncated = [&] {
    fail(path, "truncated payload: " + std::to_string(done) + " bytes of voxel data instead of the " +
                   std::to_string(total) + " declared (" + std::to_string(count) + " voxels of " +
                   std::to_string(word_size) + " byte" + (word_size > 1 ? "s" : "") + ")");
  };
  while (done < total) {
    // A box read stops after the box's last voxel: the rest of the file is not read.
    if (builder.box_complete()) break;
    if (const std::size_t skipped = builder.values_to_skip(); skipped > 0) {
      const std::size_t got = src.skip(skipped * word_size);
      done += got;
      if (got < skipped * word_size) truncated();
      builder.skip(skipped);
      continue;
    }
    const std::size_t want = std::min(chunk_bytes, total - done);
    const std::size_t got = src.read(buffer.data(), want);
    const std::size_t words = got / word_size;
    for (std::size_t w = 0; w < words; ++w) builder.push(decode(buffer.data() + w * word_size));
    done += got;
    if (got < want) truncated();
  }
  if (builder.reads_box()) builder.set_box_reading(src.box_reading());
  if (check_end && !builder.box_complete()) src.expect_end();
}

}  // namespace volume_detail
}  // namespace dlap
