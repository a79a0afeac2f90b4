// PLY (Stanford), ASCII and binary: the "vertex" element's x, y, z properties and the "face"
// element's vertex_indices (or vertex_index) list; every other element and property is read
// and ignored.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mesh_input_internal.h"

namespace dlap {
namespace internal {
namespace mesh_input {
namespace {

enum class Ply_type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };
enum class Ply_format { ascii, binary_little_endian, binary_big_endian };

bool ply_type_of(std::string_view name, Ply_type& t) {
  static const std::pair<const char*, Ply_type> names[] = {
      {"char", Ply_type::int8},     {"int8", Ply_type::int8},       {"uchar", Ply_type::uint8},
      {"uint8", Ply_type::uint8},   {"short", Ply_type::int16},     {"int16", Ply_type::int16},
      {"ushort", Ply_type::uint16}, {"uint16", Ply_type::uint16},   {"int", Ply_type::int32},
      {"int32", Ply_type::int32},   {"uint", Ply_type::uint32},     {"uint32", Ply_type::uint32},
      {"float", Ply_type::float32}, {"float32", Ply_type::float32}, {"double", Ply_type::float64},
      {"float64", Ply_type::float64}};
  for (const auto& [n, type] : names)
    if (name == n) {
      t = type;
      return true;
    }
  return false;
}

std::size_t ply_size(Ply_type t) {
  switch (t) {
    case Ply_type::int8: case Ply_type::uint8: return 1;
    case Ply_type::int16: case Ply_type::uint16: return 2;
    case Ply_type::int32: case Ply_type::uint32: case Ply_type::float32: return 4;
    case Ply_type::float64: return 8;
  }
  return 1;
}

bool ply_is_integer(Ply_type t) { return t != Ply_type::float32 && t != Ply_type::float64; }

std::string ply_type_name(Ply_type t) {
  switch (t) {
    case Ply_type::int8: return "int8";
    case Ply_type::uint8: return "uint8";
    case Ply_type::int16: return "int16";
    case Ply_type::uint16: return "uint16";
    case Ply_type::int32: return "int32";
    case Ply_type::uint32: return "uint32";
    case Ply_type::float32: return "float32";
    case Ply_type::float64: return "float64";
  }
  return "?";
}

bool ply_in_range(Ply_type t, long long v) {
  switch (t) {
    case Ply_type::int8: return v >= -128 && v <= 127;
    case Ply_type::uint8: return v >= 0 && v <= 255;
    case Ply_type::int16: return v >= -32768 && v <= 32767;
    case Ply_type::uint16: return v >= 0 && v <= 65535;
    case Ply_type::int32: return v >= -2147483648LL && v <= 2147483647LL;
    case Ply_type::uint32: return v >= 0 && v <= 4294967295LL;
    default: return true;
  }
}

struct Ply_property {
  std::string name;
  bool list = false;
  Ply_type count_type = Ply_type::uint8, type = Ply_type::float32;
};

struct Ply_element {
  std::string name;
  std::size_t count = 0;
  std::vector<Ply_property> properties;
  std::size_t line = 0;  // of its declaration
};

/// Reads the values of a PLY body, ASCII or binary, in order.
class Ply_values {
 public:
  Ply_values(const std::string& path, std::string_view body, Ply_format format, std::size_t first_line)
      : path_(path), body_(body), format_(format), line_(first_line) {}

  /// The next value as a double; false at the end of the data. Integer types are range-checked
  /// (ASCII); `finite` is false for a float that is NaN or infinite.
  bool next(Ply_type t, double& value, bool& finite) {
    return format_ == Ply_format::ascii ? next_text(t, value, finite) : next_binary(t, value, finite);
  }

  /// Bytes not read yet.
  std::size_t left() const { return body_.size() - pos_; }
  /// True when only whitespace is left (ASCII) or nothing (binary).
  bool at_end() {
    if (format_ == Ply_format::ascii) skip_space();
    return pos_ == body_.size();
  }
  /// "line N: " for ASCII, nothing for binary: the prefix of a message about the last value.
  std::string where() const { return format_ == Ply_format::ascii ? at_line(line_) : std::string(); }

 private:
  bool next_text(Ply_type t, double& value, bool& finite) {
    finite = true;
    std::string_view token;
    if (!next_token(token)) return false;
    if (ply_is_integer(t)) {
      long long v = 0;
      if (!parse_integer(token, v) || !ply_in_range(t, v))
        fail(path_, at_line(line_) + "'" + printable(token) + "' is not a valid " + ply_type_name(t) + " value");
      value = double(v);
    } else {
      const Number r = parse_real(token, value);
      if (r == Number::not_a_number) fail(path_, at_line(line_) + "'" + printable(token) + "' is not a number");
      finite = r == Number::ok;
    }
    return true;
  }
  bool next_binary(Ply_type t, double& value, bool& finite) {
    const std::size_t n = ply_size(t);
    if (body_.size() - pos_ < n) return false;
    std::uint64_t u = 0;  // the n bytes, least significant first
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t byte = format_ == Ply_format::binary_little_endian ? i : n - 1 - i;
      u |= std::uint64_t(static_cast<unsigned char>(body_[pos_ + byte])) << (8 * i);
    }
    pos_ += n;
    switch (t) {
      case Ply_type::int8: value = double(static_cast<std::int8_t>(u)); break;
      case Ply_type::uint8: value = double(u); break;
      case Ply_type::int16: value = double(static_cast<std::int16_t>(u)); break;
      case Ply_type::uint16: value = double(u); break;
      case Ply_type::int32: value = double(static_cast<std::int32_t>(u)); break;
      case Ply_type::uint32: value = double(u); break;
      case Ply_type::float32: {
        const std::uint32_t u32 = static_cast<std::uint32_t>(u);
        float f;
        std::memcpy(&f, &u32, sizeof f);
        value = f;
        break;
      }
      case Ply_type::float64: std::memcpy(&value, &u, sizeof value); break;
    }
    finite = std::isfinite(value);
    return true;
  }
  void skip_space() {
    while (pos_ < body_.size() && is_space(body_[pos_])) {
      if (body_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  bool next_token(std::string_view& token) {
    skip_space();
    if (pos_ == body_.size()) return false;
    const std::size_t begin = pos_;
    while (pos_ < body_.size() && !is_space(body_[pos_])) ++pos_;
    token = body_.substr(begin, pos_ - begin);
    return true;
  }

  const std::string& path_;
  std::string_view body_;
  Ply_format format_;
  std::size_t pos_ = 0, line_;
};

// ------------------------------------------------------------------ header
/// Lines 1 and 2: "ply" and "format FORMAT 1.0".
Ply_format parse_ply_magic_and_format(const std::string& path, Lines& lines) {
  std::string_view line;
  if (!lines.next(line) || split(line).empty() || split(line)[0] != "ply" || split(line).size() != 1)
    fail(path, "not a PLY file: the first line must be 'ply'");
  if (lines.next(line)) {
    const auto t = split(line);
    if (t.size() == 3 && t[0] == "format") {
      if (t[1] == "ascii") return Ply_format::ascii;
      if (t[1] == "binary_little_endian") return Ply_format::binary_little_endian;
      if (t[1] == "binary_big_endian") return Ply_format::binary_big_endian;
    }
  }
  fail(path, at_line(2) + "expected 'format ascii 1.0', 'format binary_little_endian 1.0' or "
                          "'format binary_big_endian 1.0'");
}

/// "property TYPE NAME" or "property list COUNT_TYPE TYPE NAME", as tokens.
Ply_property parse_ply_property(const std::string& path, const std::string& where,
                                const std::vector<std::string_view>& t) {
  Ply_property p;
  if (t.size() == 5 && t[1] == "list") {
    p.list = true;
    if (!ply_type_of(t[2], p.count_type) || !ply_is_integer(p.count_type))
      fail(path, where + "the count type of a list must be an integer type, not '" + printable(t[2]) + "'");
    if (!ply_type_of(t[3], p.type)) fail(path, where + "unknown property type '" + printable(t[3]) + "'");
    p.name = std::string(t[4]);
  } else if (t.size() == 3 && t[1] != "list") {
    if (!ply_type_of(t[1], p.type)) fail(path, where + "unknown property type '" + printable(t[1]) + "'");
    p.name = std::string(t[2]);
  } else {
    fail(path, where + "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
  }
  return p;
}

/// The elements declared from line 3 to end_header.
std::vector<Ply_element> parse_ply_elements(const std::string& path, Lines& lines) {
  std::vector<Ply_element> elements;
  std::string_view line;
  while (lines.next(line)) {
    const auto t = split(line);
    const std::string where = at_line(lines.number());
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") return elements;
    if (t[0] == "element") {
      long long count = 0;
      if (t.size() != 3 || !parse_integer(t[2], count) || count < 0)
        fail(path, where + "expected 'element NAME COUNT' with a non-negative integer COUNT");
      elements.push_back({std::string(t[1]), std::size_t(count), {}, lines.number()});
    } else if (t[0] == "property") {
      if (elements.empty()) fail(path, where + "a property comes before any element");
      elements.back().properties.push_back(parse_ply_property(path, where, t));
    } else {
      fail(path, where + "unknown PLY header keyword '" + printable(t[0]) + "'");
    }
  }
  fail(path, "the PLY header has no end_header line (truncated file?)");
}

/// Where the soup is in the elements: the first "vertex" element and its x, y, z properties,
/// the first "face" element and its vertex_indices list (indices into properties).
struct Ply_layout {
  const Ply_element* vertex = nullptr;
  const Ply_element* face = nullptr;
  int xyz[3] = {-1, -1, -1};
  int indices = -1;
};

Ply_layout find_ply_layout(const std::string& path, const std::vector<Ply_element>& elements) {
  Ply_layout layout;
  for (const Ply_element& e : elements) {
    if (e.count > 0 && e.properties.empty())
      fail(path, at_line(e.line) + "element '" + printable(e.name) + "' has no properties");
    if (e.name == "vertex" && !layout.vertex) {
      layout.vertex = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        for (int a = 0; a < 3; ++a)
          if (e.properties[i].name == std::string(1, char('x' + a)) && !e.properties[i].list) layout.xyz[a] = int(i);
    }
    if (e.name == "face" && !layout.face) {
      layout.face = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if ((e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index") &&
            e.properties[i].list && layout.indices < 0)
          layout.indices = int(i);
    }
  }
  if (!layout.vertex || layout.xyz[0] < 0 || layout.xyz[1] < 0 || layout.xyz[2] < 0)
    fail(path, "the PLY header declares no 'vertex' element with properties x, y and z");
  if (!layout.face || layout.indices < 0)
    fail(path, "the PLY header declares no 'face' element with a vertex_indices list");
  if (!ply_is_integer(layout.face->properties[std::size_t(layout.indices)].type))
    fail(path, "the face vertex_indices list must have an integer type");
  return layout;
}

/// Memory guard, before anything is allocated: every row needs at least a byte per scalar and
/// per list count (binary), or two characters per value (ASCII).
void check_ply_counts(const std::string& path, const std::vector<Ply_element>& elements, Ply_format format,
                      std::size_t body_size) {
  for (const Ply_element& e : elements) {
    double row = 0;
    for (const Ply_property& p : e.properties)
      row += format == Ply_format::ascii ? 2.0 : double(ply_size(p.list ? p.count_type : p.type));
    if (double(e.count) * row > double(body_size) + 1.0)
      fail(path, "truncated PLY file: the header declares " + std::to_string(e.count) + " '" + printable(e.name) +
                     "' elements, at least " + std::to_string(std::uint64_t(double(e.count) * row)) +
                     " bytes, but only " + std::to_string(body_size) + " bytes follow the header");
  }
}

// ------------------------------------------------------------------ body
/// Reads the rows of the elements in order, keeping the points and polygons of the layout.
class Ply_body_reader {
 public:
  Ply_body_reader(const std::string& path, const Ply_layout& layout, Ply_values& values, Ply_format format)
      : path_(path), layout_(layout), values_(values), format_(format) {}

  Polygon_soup read(const std::vector<Ply_element>& elements) {
    Polygon_soup soup;
    soup.points.reserve(layout_.vertex->count);
    soup.polygons.reserve(layout_.face->count);
    for (const Ply_element& e : elements)
      for (std::size_t r = 0; r < e.count; ++r) read_row(e, r, soup);
    return soup;
  }

 private:
  void read_row(const Ply_element& e, std::size_t r, Polygon_soup& soup) {
    const bool is_vertex = &e == layout_.vertex, is_face = &e == layout_.face;
    double x[3] = {0, 0, 0};
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Ply_property& p = e.properties[i];
      if (!p.list) {
        const int a = is_vertex ? coordinate_of(i) : -1;
        const double v = read_scalar(p, e, r, a);
        if (a >= 0) x[a] = v;
      } else if (is_face && int(i) == layout_.indices) {
        soup.polygons.push_back(read_list(p, e, r, true));
      } else {
        read_list(p, e, r, false);
      }
    }
    if (is_vertex) soup.points.emplace_back(x[0], x[1], x[2]);
  }

  /// 0, 1, 2 when property i of the vertex element is x, y, z; -1 otherwise.
  int coordinate_of(std::size_t i) const {
    for (int a = 0; a < 3; ++a)
      if (int(i) == layout_.xyz[a]) return a;
    return -1;
  }

  [[noreturn]] void truncated(const Ply_element& e, std::size_t r) const {
    fail(path_, "truncated PLY file: the data ends in '" + printable(e.name) + "' element " + std::to_string(r) +
                    " of " + std::to_string(e.count));
  }

  /// A scalar property; `coordinate` (0, 1, 2 for x, y, z of a point) must be finite.
  double read_scalar(const Ply_property& p, const Ply_element& e, std::size_t r, int coordinate) {
    double v = 0;
    bool finite = true;
    if (!values_.next(p.type, v, finite)) truncated(e, r);
    if (coordinate >= 0 && !finite)
      fail(path_, values_.where() + "point " + std::to_string(r) + " has a non-finite coordinate (" +
                      char('x' + coordinate) + " = " + std::to_string(v) + ")");
    return v;
  }

  /// A list property; its values are vertex indices (checked, returned) when `is_indices`.
  std::vector<std::size_t> read_list(const Ply_property& p, const Ply_element& e, std::size_t r, bool is_indices) {
    double v = 0;
    bool finite = true;
    if (!values_.next(p.count_type, v, finite)) truncated(e, r);
    const double bytes_per_value = format_ == Ply_format::ascii ? 2.0 : double(ply_size(p.type));
    if (v < 0 || v * bytes_per_value > double(values_.left()) + 1.0)
      fail(path_, values_.where() + "'" + printable(e.name) + "' element " + std::to_string(r) + ": a list of " +
                      std::to_string(std::int64_t(v)) + " values runs past the end of the file");
    const std::size_t n = std::size_t(v);
    std::vector<std::size_t> polygon;
    if (is_indices) polygon.reserve(n);
    for (std::size_t j = 0; j < n; ++j) {
      if (!values_.next(p.type, v, finite)) truncated(e, r);
      if (!is_indices) continue;
      if (!(v >= 0 && v < double(layout_.vertex->count)))
        fail(path_, values_.where() + "face " + std::to_string(r) + " refers to vertex " +
                        std::to_string(std::int64_t(v)) + ", but there are " +
                        std::to_string(layout_.vertex->count) + " vertices");
      polygon.push_back(std::size_t(v));
    }
    return polygon;
  }

  const std::string& path_;
  const Ply_layout& layout_;
  Ply_values& values_;
  Ply_format format_;
};

}  // namespace

Polygon_soup parse_ply(const std::string& path, std::string_view text) {
  Lines lines(text);
  const Ply_format format = parse_ply_magic_and_format(path, lines);
  const std::vector<Ply_element> elements = parse_ply_elements(path, lines);
  const Ply_layout layout = find_ply_layout(path, elements);
  const std::string_view body = text.substr(lines.offset());
  check_ply_counts(path, elements, format, body.size());
  Ply_values values(path, body, format, lines.number() + 1);
  Polygon_soup soup = Ply_body_reader(path, layout, values, format).read(elements);
  if (!values.at_end())
    fail(path, (format == Ply_format::ascii
                    ? values.where() + "data after the elements declared in the header"
                    : std::to_string(values.left()) + " bytes follow the elements declared in the header") +
                   " (wrong counts?)");
  return soup;
}

}  // namespace mesh_input
}  // namespace internal
}  // namespace dlap
