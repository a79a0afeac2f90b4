#include "dlap/support/progress.h"

#include "dlap/support/printable.h"

#include <atomic>
#include <cstdio>
#include <memory>

namespace dlap {

void Progress::step(const std::string& what) const {
  if (quiet_) return;
  std::fprintf(stderr, "[dlap %7.2f s] %s\n", seconds(), printable_text(what).c_str());
}

std::function<bool(double)> Progress::percent(const std::string& what) const {
  if (quiet_) return [](double) { return true; };
  // Called from worker threads: the last printed decile is shared.
  auto last = std::make_shared<std::atomic<int>>(0);
  return [this, what, last](double fraction) {
    const int decile = int(fraction * 10.0);
    int seen = last->load();
    while (decile > seen) {
      if (last->compare_exchange_weak(seen, decile)) {
        step(what + ": " + std::to_string(10 * decile) + "%");
        break;
      }
    }
    return true;
  };
}

}  // namespace dlap
