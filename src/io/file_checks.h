// For the readers' messages (internal to src/io): why a path cannot be opened, and file
// content made safe to print.
#ifndef DLAP_IO_FILE_CHECKS_H
#define DLAP_IO_FILE_CHECKS_H

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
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

/// Sends stderr to a scratch file while it lives: the libraries that print their own
/// diagnostics ("_readAnalyzeHeader: error ...", libnifti2's "** ERROR") would print them
/// before and beside dlap's message. Taken under the reader's mutex; the tool's other output
/// is not written meanwhile. Not in a sanitizer build: a report from inside the library must
/// be seen.
class Stderr_silenced {
 public:
  Stderr_silenced() {
#if defined(__SANITIZE_ADDRESS__)
    return;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    return;
#endif
#endif
    std::fflush(stderr);
    scratch_ = std::tmpfile();
    saved_ = scratch_ ? ::dup(2) : -1;
    if (saved_ >= 0) ::dup2(::fileno(scratch_), 2);
  }
  ~Stderr_silenced() {
    std::fflush(stderr);
    if (saved_ >= 0) ::dup2(saved_, 2), ::close(saved_);
    if (scratch_) std::fclose(scratch_);
  }
  Stderr_silenced(const Stderr_silenced&) = delete;
  Stderr_silenced& operator=(const Stderr_silenced&) = delete;

 private:
  std::FILE* scratch_ = nullptr;
  int saved_ = -1;
};

}  // namespace dlap::io_detail

#endif
