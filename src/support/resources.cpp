#include "dlap/support/resources.h"

#include <sys/resource.h>
#include <unistd.h>  // defines __GLIBC__ on glibc systems, before the test below
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dlap/support/errors.h"

namespace dlap {
namespace {
std::size_t g_memory_limit = 0;  // 0: use the default

// Strict: a number (digits, optionally a fraction or an exponent) and an optional unit, K, M,
// G or T (powers of 1024, also written KB/KiB ...; case-insensitive), nothing else; at least one
// byte and at most 2^62. Anything else is an error, not the default.
std::size_t parse_size(const std::string& text) {
  auto fail = [&]() -> std::size_t {
    throw Input_error("DLAP_MEMORY_LIMIT=" + text + ": not a memory size: give bytes or a number with K, M, G or T "
                      "(powers of 1024), e.g. 512M or 8G");
  };
  const char* begin = text.c_str();
  if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '.')) return fail();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  std::string unit(end);
  for (char& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1;
  const std::string units = "KMGT";
  if (!unit.empty() && unit != "B") {
    const std::size_t power = units.find(unit[0]);
    if (power == std::string::npos) return fail();
    const std::string rest = unit.substr(1);
    if (!rest.empty() && rest != "B" && rest != "IB") return fail();
    scale = std::pow(1024.0, double(power + 1));
  }
  const double bytes = value * scale;
  if (!std::isfinite(bytes) || bytes < 1 || bytes > 4.6e18) return fail();
  return static_cast<std::size_t>(bytes);
}

// The memory this process may use: physical memory, the cgroup's limit (v2 memory.max, v1
// memory.limit_in_bytes) and RLIMIT_AS, whichever is smallest (0 when none is known).
std::size_t available_memory_bytes() {
  std::size_t available = physical_memory_bytes();
  auto lower = [&](double bytes) {
    if (bytes > 0 && std::isfinite(bytes) && (available == 0 || bytes < double(available))) available = std::size_t(bytes);
  };
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    if (FILE* f = std::fopen(path, "r")) {
      char line[64] = {0};
      if (std::fgets(line, sizeof line, f)) lower(std::strtod(line, nullptr));  // "max" reads as 0: no limit
      std::fclose(f);
    }
  }
  struct rlimit address_space {};
  if (getrlimit(RLIMIT_AS, &address_space) == 0 && address_space.rlim_cur != RLIM_INFINITY) lower(double(address_space.rlim_cur));
  return available;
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
  if (const char* env = std::getenv("DLAP_MEMORY_LIMIT")) return parse_size(env);
  static const std::size_t available = available_memory_bytes();
  return available == 0 ? std::size_t(8) << 30 : available / 4 * 3;
}

void set_memory_limit_bytes(std::size_t bytes) { g_memory_limit = bytes; }

std::size_t memory_in_use_bytes() {
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long long total = 0, resident = 0;
  const bool read = std::fscanf(f, "%llu %llu", &total, &resident) == 2;
  std::fclose(f);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  return read && page_size > 0 ? std::size_t(resident) * std::size_t(page_size) : 0;
}

void release_free_memory() {
#if defined(__GLIBC__)
  ::malloc_trim(0);
#endif
}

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
  const double in_use = static_cast<double>(memory_in_use_bytes());
  if (!(bytes + in_use <= limit)) {  // also catches NaN and infinity
    std::string message = what + " needs " + format_bytes(bytes) +
                          (in_use > 0 && bytes <= limit ? " besides the " + format_bytes(in_use) + " in use" : "") +
                          ", more than the memory limit of " + format_bytes(limit) + " (set DLAP_MEMORY_LIMIT to change it)";
    if (!hint.empty()) message += "; " + hint;
    throw Resource_error(message);
  }
}

}  // namespace dlap
