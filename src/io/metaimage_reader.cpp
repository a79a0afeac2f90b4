// MetaImage (.mha: header and data in one file; .mhd: header, data in ElementDataFile), the
// format of ITK's MetaIO, parsed here: it is a few "Key = Value" lines, and the only Debian
// library that reads it is ITK. Keys as MetaIO writes them; compared case-insensitively.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "volume_io_internal.h"

namespace dlap::volume_detail {
namespace {

constexpr std::size_t max_header_bytes = 1 << 16;

std::string lower_case(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string trimmed(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

struct Meta_header {
  std::vector<std::pair<std::string, std::string>> fields;  // key in lower case
  const std::string* find(const std::string& key) const {
    for (const auto& f : fields)
      if (f.first == key) return &f.second;
    return nullptr;
  }
};

/// Reads "Key = Value" lines up to and including ElementDataFile (which MetaIO writes last).
Meta_header read_header(std::istream& in, const std::string& path) {
  Meta_header h;
  std::size_t read = 0;
  for (int line_number = 1;; ++line_number) {
    std::string line;
    bool newline = false;
    for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
      if (++read > max_header_bytes) fail(path, "no ElementDataFile line in the first 64 KiB: not a MetaImage header");
      if (c == '\n') {
        newline = true;
        break;
      }
      line.push_back(char(c));
    }
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos || trimmed(line.substr(0, eq)).empty())
      fail(path, line_number == 1 && line.empty() && !newline
                     ? "empty file"
                     : "header line " + std::to_string(line_number) + " is not 'Key = Value' ('" + line.substr(0, 60) +
                           "'): not a MetaImage header");
    std::string key = lower_case(trimmed(line.substr(0, eq)));
    std::string value = trimmed(line.substr(eq + 1));
    if (h.find(key)) fail(path, "header field '" + trimmed(line.substr(0, eq)) + "' appears twice");
    h.fields.emplace_back(key, value);
    if (key == "elementdatafile") return h;
    if (!newline) fail(path, "the header ends without an ElementDataFile line");
  }
}

std::vector<double> numbers(const std::string& path, const std::string& key, const std::string& value, std::size_t n) {
  std::istringstream in(value);
  in.imbue(std::locale::classic());
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  if (!in.eof() || v.size() != n)
    fail(path, key + " = '" + value + "': expected " + std::to_string(n) + " number" + (n > 1 ? "s" : ""));
  for (double e : v)
    if (!std::isfinite(e)) fail(path, key + " = '" + value + "' is not finite");
  return v;
}

bool boolean(const std::string& path, const std::string& key, const std::string& value) {
  const std::string v = lower_case(value);
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  fail(path, key + " = '" + value + "': expected True or False");
}

struct Element_type {
  const char* name;
  Value_kind kind;
  std::size_t bytes;
};
constexpr Element_type element_types[] = {
    {"met_uchar", Value_kind::unsigned_int, 1},  {"met_char", Value_kind::signed_int, 1},
    {"met_ushort", Value_kind::unsigned_int, 2}, {"met_short", Value_kind::signed_int, 2},
    {"met_uint", Value_kind::unsigned_int, 4},   {"met_int", Value_kind::signed_int, 4},
    {"met_ulong", Value_kind::unsigned_int, 4},  {"met_long", Value_kind::signed_int, 4},
    {"met_ulong_long", Value_kind::unsigned_int, 8}, {"met_long_long", Value_kind::signed_int, 8},
    {"met_float", Value_kind::floating, 4},      {"met_double", Value_kind::floating, 8},
};

}  // namespace

Binary_volume<> read_metaimage(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box) {
  regular_file_size(path);
  std::ifstream in;
  open_input(path, in);
  const Meta_header h = read_header(in, path);
  auto required = [&](const std::string& key, const char* shown) -> const std::string& {
    const std::string* v = h.find(key);
    if (!v) fail(path, std::string("missing header field ") + shown);
    return *v;
  };
  if (const std::string* t = h.find("objecttype"); t && lower_case(*t) != "image")
    fail(path, "ObjectType = " + *t + ": only images are read");
  const std::vector<double> ndims = numbers(path, "NDims", required("ndims", "NDims"), 1);
  if (ndims[0] != 2 && ndims[0] != 3) fail(path, "NDims = " + required("ndims", "NDims") + ": 2-D or 3-D images only");
  const std::size_t n = std::size_t(ndims[0]);
  if (const std::string* c = h.find("elementnumberofchannels"); c && numbers(path, "ElementNumberOfChannels", *c, 1)[0] != 1)
    fail(path, "ElementNumberOfChannels = " + *c + ": vector images are not supported");

  const std::vector<double> size = numbers(path, "DimSize", required("dimsize", "DimSize"), n);
  std::array<int, 3> dims{1, 1, 1};
  for (std::size_t a = 0; a < n; ++a) {
    if (size[a] != std::floor(size[a])) fail(path, "DimSize = " + *h.find("dimsize") + " is not made of integers");
    dims[a] = checked_dimension(path, "DimSize[" + std::to_string(a) + "]", (long long)std::min(size[a], 1e18));
  }
  const std::string& type_name = required("elementtype", "ElementType");
  const Element_type* type = nullptr;
  for (const Element_type& t : element_types)
    if (lower_case(type_name) == t.name) type = &t;
  if (!type) fail(path, "ElementType = " + type_name + " is not supported (MET_UCHAR ... MET_DOUBLE, scalar)");

  bool big_endian = false;
  for (const char* key : {"binarydatabyteordermsb", "elementbyteordermsb"})
    if (const std::string* v = h.find(key)) big_endian = boolean(path, key, *v);
  bool compressed = false;
  if (const std::string* v = h.find("compresseddata")) compressed = boolean(path, "CompressedData", *v);
  if (const std::string* v = h.find("binarydata"); v && !boolean(path, "BinaryData", *v))
    fail(path, "BinaryData = False (ASCII voxel data) is not supported");

  // Geometry: spacing, offset and direction cosines (one row per voxel axis, MetaIO's order).
  Image_info local;
  Image_info& out = info ? *info : local;
  File_geometry g;
  std::vector<double> spacing(n, 1.0);
  const std::string* spacing_text = h.find("elementspacing");
  if (!spacing_text) spacing_text = h.find("elementsize");
  if (spacing_text) spacing = numbers(path, "ElementSpacing", *spacing_text, n);
  for (const char* key : {"offset", "position", "origin"})
    if (const std::string* v = h.find(key)) {
      const std::vector<double> o = numbers(path, key, *v, n);
      for (std::size_t a = 0; a < n; ++a) g.origin[a] = o[a];
    }
  std::vector<double> direction;
  for (const char* key : {"transformmatrix", "rotation", "orientation"})
    if (const std::string* v = h.find(key)) direction = numbers(path, key, *v, n * n);
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t b = 0; b < 3; ++b) {
      const double cosine = direction.empty() || a >= n || b >= n ? (a == b ? 1.0 : 0.0) : direction[a * n + b];
      g.axis[a][b] = cosine * (a < n ? spacing[a] : 1.0);
    }
  const Axis_map map = resolve_geometry(path, g, dims, out);
  if (spacing_text) out.geometry_source = "ElementSpacing";

  // The data: LOCAL (after the header) or a file next to the header.
  const std::string& data_file = h.find("elementdatafile") ? *h.find("elementdatafile") : std::string();
  std::ifstream separate;
  std::istream* data = &in;
  std::string data_path = path;
  std::uintmax_t data_size = regular_file_size(path);
  if (lower_case(data_file) != "local") {
    if (lower_case(data_file) == "list" || data_file.find('%') != std::string::npos || data_file.find(' ') != std::string::npos)
      fail(path, "ElementDataFile = " + data_file + ": slice lists and patterns are not supported (one data file only)");
    data_path = (std::filesystem::path(path).parent_path() / data_file).string();
    check_data_file(path, data_path);
    data_size = regular_file_size(data_path);
    open_input(data_path, separate);
    data = &separate;
    if (const std::string* v = h.find("headersize")) {
      const double skip = numbers(path, "HeaderSize", *v, 1)[0];
      if (skip == -1) {
        fail(path, "HeaderSize = -1 (data at the end of the file) is not supported");
      } else if (skip > 0) {
        separate.seekg(std::streamoff(skip));
      }
    }
  }
  check_volume_memory(path, dims, 0, box);
  const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  const std::streamoff at = data->tellg();
  const std::uintmax_t available = at >= 0 && std::uintmax_t(at) <= data_size ? data_size - std::uintmax_t(at) : 0;
  check_payload_fits(data_path, available, double(count) * double(type->bytes), compressed,
                     dims_text(dims) + " " + type_name + " voxels", std::uintmax_t(std::max<std::streamoff>(at, 0)), box);
  Volume_builder builder(data_path, dims, sel, map, box);
  const Word_decoder decode = pick_word_decoder(type->kind, type->bytes, big_endian);
  if (compressed) {
    Zlib_source src(*data, data_path);
    decode_payload(data_path, src, count, type->bytes, decode, builder);
  } else {
    File_source src(*data, data_path);
    decode_payload(data_path, src, count, type->bytes, decode, builder);
  }
  return builder.finish(std::string("MetaImage") + (compressed ? " zlib" : ""), info);
}

std::string metaimage_data_file(const std::string& path) {
  std::ifstream in;
  open_input(path, in);
  const Meta_header h = read_header(in, path);
  const std::string* data_file = h.find("elementdatafile");
  if (!data_file || lower_case(*data_file) == "local") return "";
  return (std::filesystem::path(path).parent_path() / *data_file).string();
}

}  // namespace dlap::volume_detail
