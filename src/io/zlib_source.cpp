// Compressed payloads (src/io/volume_io_internal.h): a zlib or gzip stream inflated in chunks,
// and an index of places where inflating can start again, so that boxes of one compressed file
// read one after the other (the slabs of dlap curvature) do not inflate it from the start each.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <tuple>

#include "dlap/support/errors.h"
#include "volume_io_internal.h"

namespace dlap::volume_detail {

constexpr std::size_t window_bytes = 32768;  // deflate's largest distance back

struct Inflate_point {
  std::uint64_t out = 0;  // bytes of output before the place
  std::uint64_t in = 0;   // bytes of the stream before the place's first whole byte
  int bits = 0;           // bits of the byte before `in` that the place still needs (0 to 7)
  std::vector<unsigned char> window;  // the output's last bytes before the place (up to 32 KiB)
};

struct Inflate_index {
  std::mutex mutex;
  std::vector<Inflate_point> points;  // by increasing out
  std::uint64_t span = std::uint64_t(1) << 20;  // output between places (doubled past 1024 places)
};

namespace {

// One index per (file, stream start, size, modification time): a file changed on disk gets a new one.
using Index_key = std::tuple<std::string, std::uint64_t, std::uintmax_t, long long>;

std::mutex& index_mutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<Index_key, std::shared_ptr<Inflate_index>>& indexes() {
  static std::map<Index_key, std::shared_ptr<Inflate_index>> all;
  return all;
}

std::shared_ptr<Inflate_index> index_of(const std::string& path, std::uint64_t start) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return nullptr;
  const auto time = fs::last_write_time(path, ec);
  if (ec) return nullptr;
  const std::lock_guard<std::mutex> lock(index_mutex());
  std::map<Index_key, std::shared_ptr<Inflate_index>>& all = indexes();
  std::shared_ptr<Inflate_index>& index =
      all[{fs::absolute(path, ec).string(), start, size, (long long)time.time_since_epoch().count()}];
  if (!index) index = std::make_shared<Inflate_index>();
  std::shared_ptr<Inflate_index> kept = index;
  // At most 16 files' indexes (32 MiB each at most): the others, unless in use, go.
  for (auto i = all.begin(); all.size() > 16 && i != all.end();)
    i = i->second.use_count() == 1 ? all.erase(i) : std::next(i);
  return kept;
}

}  // namespace

void forget_inflate_indexes() {
  const std::lock_guard<std::mutex> lock(index_mutex());
  indexes().clear();
}

Zlib_source::Zlib_source(std::istream& in, const std::string& path) : in_(in), path_(path), input_(chunk_bytes) {
  std::memset(&zs_, 0, sizeof zs_);
  if (inflateInit2(&zs_, 15 + 32) != Z_OK) fail(path_, "cannot initialise zlib");
  const std::streampos here = in_.tellg();
  if (here != std::streampos(-1)) {
    stream_start_ = std::uint64_t(std::streamoff(here));
    index_ = index_of(path_, stream_start_);
  }
}

Zlib_source::~Zlib_source() { inflateEnd(&zs_); }

void Zlib_source::note_place() {
  // After a block that is not the last one: a place where inflating can start again.
  if (!index_ || !(zs_.data_type & 128) || (zs_.data_type & 64)) return;
  const std::lock_guard<std::mutex> lock(index_->mutex);
  std::vector<Inflate_point>& points = index_->points;
  const std::uint64_t last = points.empty() ? 0 : points.back().out;
  if (out_ < last + index_->span) return;
  Inflate_point p;
  p.out = out_;
  p.in = input_start_ + std::uint64_t(zs_.next_in - input_.data());
  p.bits = zs_.data_type & 7;
  p.window.resize(window_bytes);
  uInt length = uInt(window_bytes);
  if (inflateGetDictionary(&zs_, p.window.data(), &length) != Z_OK) return;
  p.window.resize(length);
  points.push_back(std::move(p));
  if (points.size() > 1024) {  // at most 1024 places (32 MiB): every other one, twice the span
    std::vector<Inflate_point> kept;
    for (std::size_t i = 1; i < points.size(); i += 2) kept.push_back(std::move(points[i]));
    points = std::move(kept);
    index_->span *= 2;
  }
}

std::size_t Zlib_source::read(unsigned char* out, std::size_t n) {
  zs_.next_out = out;
  zs_.avail_out = static_cast<uInt>(n);
  while (zs_.avail_out > 0 && !stream_end_) {
    if (zs_.avail_in == 0 && !input_eof_) {
      input_start_ += std::uint64_t(zs_.next_in ? zs_.next_in - input_.data() : 0);
      in_.read(reinterpret_cast<char*>(input_.data()), std::streamsize(input_.size()));
      zs_.next_in = input_.data();
      zs_.avail_in = static_cast<uInt>(in_.gcount());
      if (zs_.avail_in == 0) input_eof_ = true;
    }
    const uInt in_before = zs_.avail_in, out_before = zs_.avail_out;
    const int r = inflate(&zs_, Z_BLOCK);  // returns at the end of each block: its places
    out_ += out_before - zs_.avail_out;
    if (r == Z_STREAM_END) {
      stream_end_ = true;
    } else if (r == Z_NEED_DICT || r == Z_DATA_ERROR || r == Z_STREAM_ERROR) {
      fail(path_, std::string("corrupt zlib stream in the payload (") + (zs_.msg ? zs_.msg : "bad data") + ")");
    } else if (r == Z_MEM_ERROR) {
      throw Resource_error(path_ + ": zlib ran out of memory");
    } else if (zs_.avail_in == in_before && zs_.avail_out == out_before && input_eof_) {
      // Z_BUF_ERROR (or no progress) with the input exhausted: the stream was cut.
      fail(path_, "truncated compressed payload: the zlib stream ends before its end marker after " +
                      std::to_string(out_) + " decompressed bytes");
    } else {
      note_place();
    }
  }
  return n - zs_.avail_out;
}

void Zlib_source::jump_to(std::size_t i) {
  Inflate_point p;
  {
    const std::lock_guard<std::mutex> lock(index_->mutex);
    p = index_->points[i];
  }
  // A raw deflate stream from the place on, primed with the bits of its first byte and the
  // window of output before it.
  inflateEnd(&zs_);
  std::memset(&zs_, 0, sizeof zs_);
  if (inflateInit2(&zs_, -15) != Z_OK) fail(path_, "cannot initialise zlib");
  in_.clear();
  in_.seekg(std::streamoff(stream_start_ + p.in - (p.bits ? 1 : 0)));
  if (p.bits) {
    const int byte = in_.get();
    if (byte == std::char_traits<char>::eof()) fail(path_, "cannot seek in the compressed payload");
    inflatePrime(&zs_, p.bits, byte >> (8 - p.bits));
  }
  if (!in_ || inflateSetDictionary(&zs_, p.window.data(), uInt(p.window.size())) != Z_OK)
    fail(path_, "cannot restart the compressed payload at byte " + std::to_string(p.out) + " of its output");
  input_start_ = p.in;
  out_ = p.out;
  stream_end_ = input_eof_ = false;
  jumped_ = true;
}

std::size_t Zlib_source::skip(std::size_t n) {
  const std::uint64_t target = out_ + n;
  if (index_) {
    std::size_t best = std::size_t(-1);
    {
      const std::lock_guard<std::mutex> lock(index_->mutex);
      const std::vector<Inflate_point>& points = index_->points;
      // The last place at or before the target, if it saves more than a window's inflating.
      auto after = std::upper_bound(points.begin(), points.end(), target,
                                    [](std::uint64_t t, const Inflate_point& p) { return t < p.out; });
      if (after != points.begin() && std::prev(after)->out > out_ + window_bytes)
        best = std::size_t(std::prev(after) - points.begin());
    }
    if (best != std::size_t(-1)) jump_to(best);
  }
  const std::size_t before = std::size_t(target - out_);
  return n - before + Byte_source::skip(before);
}

const char* Zlib_source::box_reading() const {
  return jumped_ ? "inflated from the file's last indexed place before the box, the box kept"
                 : "streamed from the start, the box kept";
}

void Zlib_source::expect_end() {
  unsigned char probe;
  if (!stream_end_ && read(&probe, 1) == 1)
    fail(path_, "payload longer than declared: the zlib stream holds more bytes than the declared voxels "
                "(wrong dimensions?)");
  expect_nothing_after_stream();
}

void Zlib_source::expect_nothing_after_stream() {
  std::vector<unsigned char> rest(chunk_bytes);
  while (!stream_end_ && read(rest.data(), rest.size()) == rest.size()) {
  }
  // A stream restarted at an indexed place is raw deflate: its gzip trailer follows it.
  if (jumped_) return;
  std::size_t trailing = zs_.avail_in;
  char buffer[4096];
  while (in_.read(buffer, sizeof buffer), in_.gcount() > 0) trailing += std::size_t(in_.gcount());
  if (trailing > 0) fail(path_, std::to_string(trailing) + " bytes of unexpected data follow the zlib stream");
}

}  // namespace dlap::volume_detail
