// TIFF images with libtiff: one multi-page file (TIFF or BigTIFF, page k = slice z = k), or a
// stack of 2-D files (one page each). Stripped and tiled pages, any compression libtiff
// decodes, 8/16/32/64-bit integers and 32/64-bit floats, one sample per pixel. TIFF stores no
// voxel size a volume can trust (XResolution is a print density): the geometry is left unset.
#include <tiffio.h>

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>

#include "volume_io_internal.h"

namespace dlap::volume_detail {
namespace {

std::mutex tiff_mutex;        // libtiff's handlers are process-wide
std::string tiff_last_error;  // written by the handler below, under tiff_mutex

void record_error(const char* module, const char* format, va_list args) {
  char buffer[512];
  std::vsnprintf(buffer, sizeof buffer, format, args);
  tiff_last_error = std::string(module ? module : "libtiff") + ": " + buffer;
}

/// Installs silent handlers for the lifetime of a read (libtiff prints to stderr otherwise).
class Quiet_tiff {
 public:
  Quiet_tiff() : lock_(tiff_mutex) {
    tiff_last_error.clear();
    previous_error_ = TIFFSetErrorHandler(record_error);
    previous_warning_ = TIFFSetWarningHandler(nullptr);
  }
  ~Quiet_tiff() {
    TIFFSetErrorHandler(previous_error_);
    TIFFSetWarningHandler(previous_warning_);
  }
  Quiet_tiff(const Quiet_tiff&) = delete;
  Quiet_tiff& operator=(const Quiet_tiff&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
  TIFFErrorHandler previous_error_, previous_warning_;
};

std::string because() { return tiff_last_error.empty() ? std::string() : " (" + tiff_last_error + ")"; }

using Tiff_ptr = std::unique_ptr<TIFF, void (*)(TIFF*)>;

Tiff_ptr open_tiff(const std::string& path) {
  regular_file_size(path);
  Tiff_ptr tif(TIFFOpen(path.c_str(), "r"), [](TIFF* t) { TIFFClose(t); });
  if (!tif) fail(path, "not a readable TIFF file" + because());
  return tif;
}

/// The layout of one page, as every page of a volume must share it.
struct Page_format {
  std::uint32_t width = 0, height = 0;
  std::uint16_t bits = 0, sample_format = SAMPLEFORMAT_UINT;
  bool operator==(const Page_format& o) const {
    return width == o.width && height == o.height && bits == o.bits && sample_format == o.sample_format;
  }
  std::string describe() const {
    const char* kind = sample_format == SAMPLEFORMAT_IEEEFP ? "float" : sample_format == SAMPLEFORMAT_INT ? "int" : "uint";
    return std::to_string(width) + " x " + std::to_string(height) + " " + kind + std::to_string(bits);
  }
};

Page_format page_format(TIFF* tif, const std::string& where) {
  Page_format f;
  std::uint16_t samples = 1, planar = PLANARCONFIG_CONTIG;
  if (!TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &f.width) || !TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &f.height))
    fail(where, "no image width or length" + because());
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &f.bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &f.sample_format);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
  if (samples != 1) fail(where, std::to_string(samples) + " samples per pixel: only grey-level (scalar) images are read");
  if (f.width == 0 || f.height == 0) fail(where, "empty page");
  if (f.bits != 8 && f.bits != 16 && f.bits != 32 && f.bits != 64)
    fail(where, std::to_string(f.bits) + " bits per sample: 8, 16, 32 or 64 are read");
  if (f.sample_format != SAMPLEFORMAT_UINT && f.sample_format != SAMPLEFORMAT_INT && f.sample_format != SAMPLEFORMAT_IEEEFP)
    fail(where, "unsupported sample format " + std::to_string(f.sample_format) + " (complex or void)");
  if (f.sample_format == SAMPLEFORMAT_IEEEFP && f.bits < 32) fail(where, std::to_string(f.bits) + "-bit floats are not read");
  return f;
}

/// The bytes read_page() holds for one page (the page and, when tiled, one tile), per voxel of
/// a volume of `pages` such pages: the reader's buffers for check_volume_memory.
double page_buffer_bytes_per_voxel(TIFF* tif, const Page_format& f, std::size_t pages) {
  const double pixels = double(f.width) * double(f.height);
  const double buffers = pixels * double(f.bits / 8) + (TIFFIsTiled(tif) ? double(TIFFTileSize64(tif)) : 0.0);
  return buffers / (pixels * double(pages));
}

/// Every strip or tile of the current page lies inside the file, and an uncompressed page has
/// the bytes its pixels need: a header cannot make the reader take memory for data the file
/// does not hold (a 134-byte file claiming an 8000 x 8000 page of doubles).
void check_page_data(TIFF* tif, const Page_format& f, const std::string& where, std::uintmax_t file_size) {
  const bool tiled = TIFFIsTiled(tif);
  const std::uint32_t n = tiled ? TIFFNumberOfTiles(tif) : TIFFNumberOfStrips(tif);
  std::uint64_t* offsets = nullptr;
  std::uint64_t* counts = nullptr;
  if (!TIFFGetField(tif, tiled ? TIFFTAG_TILEOFFSETS : TIFFTAG_STRIPOFFSETS, &offsets) ||
      !TIFFGetField(tif, tiled ? TIFFTAG_TILEBYTECOUNTS : TIFFTAG_STRIPBYTECOUNTS, &counts) || !offsets || !counts || n == 0)
    fail(where, std::string("no ") + (tiled ? "tile" : "strip") + " offsets or byte counts" + because());
  std::uint64_t total = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (counts[i] > file_size || offsets[i] > file_size - counts[i])
      fail(where, std::string("truncated or corrupt file: ") + (tiled ? "tile " : "strip ") + std::to_string(i) + "'s " +
                      std::to_string(counts[i]) + " bytes at byte " + std::to_string(offsets[i]) + " lie beyond its " +
                      std::to_string(file_size) + " bytes");
    total += counts[i];
  }
  std::uint16_t compression = COMPRESSION_NONE;
  TIFFGetFieldDefaulted(tif, TIFFTAG_COMPRESSION, &compression);
  const std::uint64_t needed = std::uint64_t(f.width) * f.height * (f.bits / 8);
  if (compression == COMPRESSION_NONE && total < needed)
    fail(where, "truncated page: " + std::to_string(total) + " bytes of pixel data for the " + std::to_string(needed) +
                    " its " + f.describe() + " pixels need");
}

/// The number of pages; Input_error when the chain of pages breaks (a cut file), which
/// libtiff reports only to its error handler.
std::size_t page_count(TIFF* tif, const std::string& path) {
  tiff_last_error.clear();
  const std::size_t pages = TIFFNumberOfDirectories(tif);
  if (!tiff_last_error.empty())
    fail(path, "the chain of pages breaks after page " + std::to_string(pages) + ": truncated or corrupt file" + because());
  return pages;
}

Word_decoder decoder_of(const Page_format& f) {
  const Value_kind kind = f.sample_format == SAMPLEFORMAT_IEEEFP ? Value_kind::floating
                          : f.sample_format == SAMPLEFORMAT_INT  ? Value_kind::signed_int
                                                                 : Value_kind::unsigned_int;
  return pick_word_decoder(kind, f.bits / 8, host_big_endian());  // libtiff swaps to the host's order
}

/// Decodes the current page of `tif` into `page` (width x height words, rows top to bottom).
void read_page(TIFF* tif, const Page_format& f, const std::string& where, std::vector<unsigned char>& page) {
  const std::size_t word = f.bits / 8, row_bytes = std::size_t(f.width) * word;
  page.resize(row_bytes * f.height);
  if (TIFFIsTiled(tif)) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(tif, TIFFTAG_TILELENGTH, &th);
    if (tw == 0 || th == 0) fail(where, "tiled page without a tile size");
    std::vector<unsigned char> tile(TIFFTileSize(tif));
    if (tile.size() < std::size_t(tw) * th * word) fail(where, "inconsistent tile size");
    for (std::uint32_t y = 0; y < f.height; y += th)
      for (std::uint32_t x = 0; x < f.width; x += tw) {
        if (TIFFReadTile(tif, tile.data(), x, y, 0, 0) < 0) fail(where, "unreadable tile" + because());
        const std::uint32_t w = std::min(tw, f.width - x), hgt = std::min(th, f.height - y);
        for (std::uint32_t r = 0; r < hgt; ++r)
          std::copy_n(tile.data() + std::size_t(r) * tw * word, std::size_t(w) * word,
                      page.data() + (std::size_t(y + r) * f.width + x) * word);
      }
  } else {
    if (std::size_t(TIFFScanlineSize(tif)) != row_bytes) fail(where, "inconsistent scanline size");
    for (std::uint32_t y = 0; y < f.height; ++y)
      if (TIFFReadScanline(tif, page.data() + std::size_t(y) * row_bytes, y, 0) < 0)
        fail(where, "unreadable row " + std::to_string(y) + because());
  }
}

void push_page(const std::vector<unsigned char>& page, const Page_format& f, Volume_builder& builder) {
  const Word_decoder decode = decoder_of(f);
  const std::size_t word = f.bits / 8, count = std::size_t(f.width) * f.height;
  for (std::size_t i = 0; i < count; ++i) builder.push(decode(page.data() + i * word));
}

/// Natural order: runs of digits compare as numbers (slice2 < slice10).
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

}  // namespace

std::vector<std::string> tiff_slices(const std::string& folder_or_pattern) {
  std::vector<std::string> files;
  if (std::filesystem::is_directory(folder_or_pattern)) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder_or_pattern, ec)) {
      const std::string name = entry.path().string();
      if (entry.is_regular_file() && (has_suffix_nocase(name, ".tif") || has_suffix_nocase(name, ".tiff")))
        files.push_back(name);
    }
    if (ec) fail(folder_or_pattern, "cannot list the folder: " + ec.message());
    if (files.empty()) fail(folder_or_pattern, "the folder holds no .tif or .tiff file");
  } else {
    glob_t matches{};
    const int r = glob(folder_or_pattern.c_str(), 0, nullptr, &matches);
    for (std::size_t i = 0; r == 0 && i < matches.gl_pathc; ++i) files.push_back(matches.gl_pathv[i]);
    globfree(&matches);
    if (files.empty()) fail(folder_or_pattern, "the pattern matches no file");
  }
  std::sort(files.begin(), files.end(), natural_less);
  return files;
}

// True (and the page passed over) when the builder's box leaves out the whole next page.
static bool skip_page(Volume_builder& builder, const Page_format& f) {
  const std::size_t page = std::size_t(f.width) * f.height;
  if (builder.values_to_skip() < page) return false;
  builder.skip(page);
  return true;
}

Binary_volume<> read_tiff(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box) {
  Quiet_tiff quiet;
  const std::uintmax_t file_size = regular_file_size(path);
  Tiff_ptr tif = open_tiff(path);
  const Page_format f = page_format(tif.get(), path + " page 0");
  const std::size_t pages = page_count(tif.get(), path);
  if (!TIFFSetDirectory(tif.get(), 0)) fail(path + " page 0", "cannot be read" + because());
  const std::array<int, 3> dims{checked_dimension(path, "image width", f.width),
                                checked_dimension(path, "image length", f.height),
                                checked_dimension(path, "number of pages", (long long)pages)};
  check_volume_memory(path, dims, page_buffer_bytes_per_voxel(tif.get(), f, pages), box);
  Volume_builder builder(path, dims, sel, {}, box);
  builder.set_box_reading("by page (only the box's pages)");
  std::vector<unsigned char> page;
  for (std::size_t k = 0; k < pages && !builder.box_complete(); ++k) {
    const std::string where = path + " page " + std::to_string(k);
    if (!TIFFSetDirectory(tif.get(), tdir_t(k))) fail(where, "cannot be read" + because());
    const Page_format fk = page_format(tif.get(), where);
    if (!(fk == f)) fail(where, "is " + fk.describe() + ", page 0 is " + f.describe() + ": every page must match");
    if (skip_page(builder, f)) continue;
    check_page_data(tif.get(), f, where, file_size);
    read_page(tif.get(), f, where, page);
    push_page(page, f, builder);
  }
  return builder.finish(pages > 1 ? "TIFF multi-page" : "TIFF", info);
}

}  // namespace dlap::volume_detail

namespace dlap {

using namespace volume_detail;

Binary_volume<> read_tiff_stack(const std::vector<std::string>& slices, const Voxel_selection& sel, Image_info* info,
                                const std::optional<Voxel_box>& box) {
  if (slices.empty()) throw Input_error("read_tiff_stack: no slice given");
  const std::string& first = slices.front();
  check_selection(first, sel);
  Quiet_tiff quiet;
  Page_format f;
  std::unique_ptr<Volume_builder> builder;
  std::vector<unsigned char> page;
  for (std::size_t k = 0; k < slices.size(); ++k) {
    const std::uintmax_t file_size = regular_file_size(slices[k]);
    Tiff_ptr tif = open_tiff(slices[k]);
    const Page_format fk = page_format(tif.get(), slices[k]);
    if (const std::size_t pages = page_count(tif.get(), slices[k]); pages != 1)
      fail(slices[k], "a stack slice must have one page (it has " + std::to_string(pages) + ")");
    if (!TIFFSetDirectory(tif.get(), 0)) fail(slices[k], "cannot be read" + because());
    if (k == 0) {
      f = fk;
      const std::array<int, 3> dims{checked_dimension(first, "image width", f.width),
                                    checked_dimension(first, "image length", f.height),
                                    checked_dimension(first, "number of slices", (long long)slices.size())};
      check_volume_memory(first, dims, page_buffer_bytes_per_voxel(tif.get(), f, slices.size()), box);
      builder = std::make_unique<Volume_builder>(first, dims, sel, Axis_map{}, box);
      builder->set_box_reading("by slice (only the box's slices)");
    } else if (!(fk == f)) {
      fail(slices[k], "is " + fk.describe() + ", the first slice " + first + " is " + f.describe() +
                          ": every slice must match");
    }
    if (builder->box_complete()) break;
    if (skip_page(*builder, f)) continue;
    check_page_data(tif.get(), f, slices[k], file_size);
    read_page(tif.get(), f, slices[k], page);
    push_page(page, f, *builder);
  }
  Image_info local;
  Binary_volume<> v = builder->finish("TIFF stack", info ? info : &local);
  return v;
}

}  // namespace dlap
