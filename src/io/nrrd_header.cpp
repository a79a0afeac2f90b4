// A NRRD header read line by line as teem reads it (lines end at \n, \r\n or a lone \r; the
// header ends at an empty line, or a line starting with a NUL byte, or the end of a detached
// header), so that nothing teem would crash on, block on, or give to sprintf reaches it.
#include <sys/stat.h>

#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dlap/support/printable.h"
#include "volume_io_internal.h"

namespace dlap::volume_detail {
namespace {

constexpr std::size_t max_field_line = 512;
constexpr std::size_t max_nrrd_header_bytes = std::size_t(16) << 20;
constexpr long long max_data_files = 65536;

std::string after_colon(const std::string& line) {
  std::size_t b = line.find(':') + 1, e = line.size();
  while (b < e && (line[b] == ' ' || line[b] == '\t')) ++b;
  while (e > b && (line[e - 1] == ' ' || line[e - 1] == '\t')) --e;
  return line.substr(b, e - b);
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

/// A `key:=value` line (teem stores it as it is, as it stores comments and `content`): ":="
/// before any ": ".
bool key_value_line(const std::string& line) {
  const std::size_t kv = line.find(":="), field = line.find(": ");
  return kv != std::string::npos && (field == std::string::npos || kv < field);
}

std::string resolved(const std::string& header, const std::string& name) {
  const std::filesystem::path p(name);
  return (p.is_absolute() ? p : std::filesystem::path(header).parent_path() / p).string();
}

long long integer(const std::string& header, const std::string& what, const std::string& text) {
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size())
    fail(header, "data file pattern: " + what + " '" + io_detail::printable(text) + "' is not an integer");
  return v;
}

/// The files of `data file: FORMAT MIN MAX STEP [SUBDIM]`. FORMAT holds one conversion
/// %[0][width]d (or i, u), which is filled here, not by a printf of the header's text.
std::vector<std::string> pattern_files(const std::string& header, const std::vector<std::string>& words) {
  const std::string& format = words[0];
  const std::size_t percent = format.find('%');
  std::size_t at = percent + 1;
  const bool zeros = at < format.size() && format[at] == '0';
  if (zeros) ++at;
  std::size_t width = 0, digits = 0;
  while (at < format.size() && std::isdigit(static_cast<unsigned char>(format[at])) && digits < 2)
    width = 10 * width + std::size_t(format[at++] - '0'), ++digits;
  const bool conversion = at < format.size() && (format[at] == 'd' || format[at] == 'i' || format[at] == 'u');
  if (!conversion || format.find('%', at) != std::string::npos)
    fail(header, "data file pattern '" + io_detail::printable(format) +
                     "' must hold exactly one integer conversion such as %03d");
  const long long first = integer(header, "MIN", words[1]), last = integer(header, "MAX", words[2]),
                  step = integer(header, "STEP", words[3]);
  if (step == 0 || (last - first) / step < 0)
    fail(header, "data file pattern: STEP " + words[3] + " does not lead from " + words[1] + " to " + words[2]);
  const long long count = (last - first) / step + 1;
  if (count > max_data_files)
    fail(header, "data file pattern names " + std::to_string(count) + " files (at most " +
                     std::to_string(max_data_files) + ")");
  std::vector<std::string> files;
  for (long long i = 0; i < count; ++i) {
    std::string n = std::to_string(first + i * step);
    const bool negative = n[0] == '-';
    if (negative) n.erase(0, 1);
    if (n.size() + (negative ? 1 : 0) < width) n.insert(0, width - n.size() - (negative ? 1 : 0), zeros ? '0' : ' ');
    if (negative) n.insert(zeros ? 0 : n.find_first_not_of(' '), 1, '-');
    files.push_back(resolved(header, format.substr(0, percent) + n + format.substr(at + 1)));
  }
  return files;
}

}  // namespace

void check_data_file(const std::string& header, const std::string& data_file) {
  struct stat st {};
  if (::stat(data_file.c_str(), &st) != 0)
    fail(header, "its data file " + printable_text(data_file) + " cannot be opened: " +
                     io_detail::missing_file_reason(data_file));
  if (!S_ISREG(st.st_mode))
    fail(header, "its data file " + printable_text(data_file) +
                     " is not a regular file (a folder, FIFO, socket or device): data files must be regular files");
}

Nrrd_header_scan scan_nrrd_header(const std::string& path) {
  regular_file_size(path);
  std::ifstream in;
  open_input(path, in);
  char magic[9] = {};
  in.read(magic, sizeof magic);
  // teem would also take plain text, PNM and VTK files for a NRRD (and leaks on some of them).
  const bool known = in.gcount() == 9 && std::string(magic, 7) == "NRRD000" && magic[7] >= '1' && magic[7] <= '5' &&
                     (magic[8] == '\n' || magic[8] == '\r');
  if (!known) fail(path, "not a NRRD file (its first line must be NRRD0001 ... NRRD0005)");
  if (magic[8] == '\r' && in.peek() == '\n') in.get();

  Nrrd_header_scan scan;
  bool dimension_seen = false, listing = false;
  std::string line, data_file;
  std::size_t header_bytes = 9;
  int line_number = 1;
  auto check_line = [&] {
    ++line_number;
    if (line.empty() || line[0] == '\0') {
      scan.ended = true;
      return;
    }
    const bool stored = line[0] == '#' || key_value_line(line) || starts_with(line, "content:");
    if (!stored && line.size() > max_field_line)
      fail(path, "header line " + std::to_string(line_number) + " is " + std::to_string(line.size()) +
                     " bytes long ('" + io_detail::printable(line) + "'): dlap reads NRRD field lines of at most " +
                     std::to_string(max_field_line) + " bytes");
    if (listing) {
      scan.data_files.push_back(resolved(path, line));
      if (static_cast<long long>(scan.data_files.size()) > max_data_files)
        fail(path, "data file LIST names more than " + std::to_string(max_data_files) + " files");
      return;
    }
    if (starts_with(line, "dimension:")) dimension_seen = true;
    // teem leaks when a per-axis field comes before `dimension` (the format requires this order).
    if (!dimension_seen)
      for (const char* field : {"sizes:", "spacings:", "thicknesses:", "axis mins:", "axismins:", "axis maxs:", "axismaxs:",
                                "centers:", "centerings:", "labels:", "units:", "kinds:", "space directions:"})
        if (starts_with(line, field))
          fail(path, std::string("the per-axis field '") + field +
                         "' comes before 'dimension:' (the format requires dimension first)");
    for (const char* key : {"line skip:", "lineskip:", "byte skip:", "byteskip:"})
      if (starts_with(line, key)) scan.skips = true;
    for (const char* key : {"data file:", "datafile:"})
      if (starts_with(line, key)) {
        if (!data_file.empty()) fail(path, "two 'data file' lines");
        data_file = after_colon(line);
        if (data_file.empty()) fail(path, "an empty 'data file' line");
        std::istringstream words_in(data_file);
        std::vector<std::string> words;
        for (std::string w; words_in >> w;) words.push_back(w);
        if (words[0] == "LIST" && words.size() <= 2) {
          listing = scan.data_list_or_pattern = true;
        } else if (words.size() == 1) {
          scan.data_files.push_back(resolved(path, data_file));
        } else if ((words.size() == 4 || words.size() == 5) && words[0].find('%') != std::string::npos) {
          scan.data_files = pattern_files(path, words);
          scan.data_list_or_pattern = true;
        } else {
          fail(path, "data file '" + io_detail::printable(data_file) +
                         "': one file name (without spaces), LIST, or FORMAT MIN MAX STEP [SUBDIM]");
        }
      }
  };
  for (int c; !scan.ended && (c = in.get()) != std::char_traits<char>::eof();) {
    if (++header_bytes > max_nrrd_header_bytes) fail(path, "a NRRD header longer than 16 MiB");
    if (c != '\n' && c != '\r') {
      line.push_back(char(c));
      continue;
    }
    if (c == '\r' && in.peek() == '\n') in.get(), ++header_bytes;
    check_line();
    line.clear();
  }
  if (!scan.ended && !line.empty()) check_line();  // a detached header's last line, without newline
  if (scan.ended) scan.data_offset = static_cast<long long>(in.tellg());
  if (listing && scan.data_files.empty()) fail(path, "data file LIST is followed by no file name");
  for (const std::string& file : scan.data_files) check_data_file(path, file);
  return scan;
}

}  // namespace dlap::volume_detail
