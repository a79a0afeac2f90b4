#include "dlap/support/resources.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dlap/support/errors.h"

namespace dlap {
namespace {
std::size_t g_memory_limit = 0;  // 0: use the default

std::size_t parse_size(const char* text) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || !(value > 0)) return 0;
  double scale = 1;
  switch (*end) {
    case 'k': case 'K': scale = 1024.0; break;
    case 'm': case 'M': scale = 1024.0 * 1024.0; break;
    case 'g': case 'G': scale = 1024.0 * 1024.0 * 1024.0; break;
    default: break;
  }
  return static_cast<std::size_t>(value * scale);
}
}  // namespace

std::size_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return 0;
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page_size);
}

std::size_t memory_limit_bytes() {
  if (g_memory_limit != 0) return g_memory_limit;
  if (const char* env = std::getenv("DLAP_MEMORY_LIMIT")) {
    if (const std::size_t parsed = parse_size(env)) return parsed;
  }
  const std::size_t physical = physical_memory_bytes();
  return physical == 0 ? std::size_t(8) << 30 : physical / 4 * 3;
}

void set_memory_limit_bytes(std::size_t bytes) { g_memory_limit = bytes; }

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.1f %s", bytes, units[u]);
  return buffer;
}

void check_memory(double bytes, const std::string& what, const std::string& hint) {
  const double limit = static_cast<double>(memory_limit_bytes());
  if (!(bytes <= limit)) {  // also catches NaN and infinity
    std::string message = what + " needs " + format_bytes(bytes) + ", more than the memory limit of " +
                          format_bytes(limit) + " (set DLAP_MEMORY_LIMIT to change it)";
    if (!hint.empty()) message += "; " + hint;
    throw Resource_error(message);
  }
}

}  // namespace dlap
