/// \file
/// Convergence rates of the experiments: err ~ h^γ fitted in log-log (METHOD §8).
#ifndef DLAP_CONVERGENCE_H
#define DLAP_CONVERGENCE_H

#include <algorithm>
#include <cmath>
#include <vector>

namespace dlap {

/// Least-squares slope γ of log err against log h (NaN with fewer than two distinct h).
inline double fitted_rate(const std::vector<double>& h, const std::vector<double>& err) {
  const std::size_t n = std::min(h.size(), err.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += std::log(h[i]), my += std::log(err[i]);
  mx /= double(n), my /= double(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log(h[i]) - mx;
    sxy += dx * (std::log(err[i]) - my);
    sxx += dx * dx;
  }
  return n >= 2 && sxx > 0 ? sxy / sxx : std::nan("");
}

}  // namespace dlap

#endif
