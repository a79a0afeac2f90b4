// Progress and timing lines on stderr, "[dlap   1.23 s] what", for long computations (the
// tool and the experiments use it; a program of yours may too).
#ifndef DLAP_SUPPORT_PROGRESS_H
#define DLAP_SUPPORT_PROGRESS_H

#include <chrono>
#include <functional>
#include <string>

namespace dlap {

/// Timed progress lines on stderr.
class Progress {
 public:
  /// `quiet`: print nothing (the timing still runs).
  explicit Progress(bool quiet) : quiet_(quiet), start_(std::chrono::steady_clock::now()) {}
  /// Seconds since construction.
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  /// Prints "[dlap SECONDS s] what" unless quiet.
  void step(const std::string& what) const;
  /// A callback for long algorithms (named parameter `callback`): prints "what: 10%",
  /// "what: 20%", ... on stderr; never cancels. Safe to call from worker threads; it refers
  /// to this Progress, which must outlive it.
  std::function<bool(double)> percent(const std::string& what) const;

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace dlap

#endif
