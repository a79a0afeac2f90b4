// For the readers' messages (internal to src/io): why a path cannot be opened, and file
// content made safe to print.
#ifndef DLAP_IO_FILE_CHECKS_H
#define DLAP_IO_FILE_CHECKS_H

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <string>
#include <string_view>

#include "dlap/support/errors.h"

namespace dlap::io_detail {

/// Throws Input_error("<path>: <problem>"): every reader's message names its file.
[[noreturn]] inline void fail(const std::string& path, const std::string& problem) {
  throw Input_error(path + ": " + problem);
}

/// "no such file" when nothing is there; else the system's reason (a symbolic link loop, a
/// folder without permission, a name too long), which a bare "no such file" would hide.
inline std::string missing_file_reason(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 || errno == ENOENT || errno == ENOTDIR) return "no such file";
  return std::strerror(errno);
}

/// A token as it may appear in a message: printable characters only (a header's escape
/// sequences would drive the user's terminal), at most 40 of them.
inline std::string printable(std::string_view token) {
  std::string s;
  for (char c : token.substr(0, 40)) s.push_back(std::isprint(static_cast<unsigned char>(c)) ? c : '?');
  if (token.size() > 40) s += "...";
  return s;
}

}  // namespace dlap::io_detail

#endif
