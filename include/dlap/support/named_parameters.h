/// \file
/// Named parameters for dlap's algorithms, in the spirit of CGAL's:
///
///     dlap::estimate_ii_normals(surface, volume, normals, dlap::parameters::radius_k(3).parallel(false));
///
/// One value type carries every option; each function documents the ones it reads and their
/// defaults, and ignores the others. Unset options take the function's default.
#ifndef DLAP_NAMED_PARAMETERS_H
#define DLAP_NAMED_PARAMETERS_H

#include <functional>
#include <optional>

namespace dlap {

/// Ball of the Integral Invariants (METHOD §3).
enum class II_kernel {
  centroid,  ///< voxels whose centre is within R of the surfel centroid (METHOD §3, default)
  dgtal      ///< DGtal 2.1's: a digital ball on the inner and on the outer voxel, covariances averaged
};

/// The options of dlap's algorithms (see named_parameters.h). For each option `x`:
/// `x(value)` returns a copy with `x` set, `x_value()` the `std::optional` and
/// `x_or(fallback)` the value if set, else `fallback`.
class Named_parameters {
 public:
#define DLAP_NAMED_PARAMETER(type, name)                 \
  Named_parameters name(type value) const {              \
    Named_parameters copy = *this;                       \
    copy.name##_ = value;                                \
    return copy;                                         \
  }                                                      \
  const std::optional<type>& name##_value() const { return name##_; } \
  type name##_or(type fallback) const { return name##_ ? *name##_ : fallback; }

  /// Integral-invariant radius R = radius_k * h^(1/3) (METHOD §3).
  DLAP_NAMED_PARAMETER(double, radius_k)
  /// Absolute radius (overrides radius_k).
  DLAP_NAMED_PARAMETER(double, radius)
  /// Which II ball (II_kernel::centroid by default).
  DLAP_NAMED_PARAMETER(II_kernel, ii_kernel)
  /// Heat-kernel time t (absolute; overrides t_coefficient and alpha) (METHOD §5).
  DLAP_NAMED_PARAMETER(double, t)
  /// c of t = c h^alpha (default 0.1).
  DLAP_NAMED_PARAMETER(double, t_coefficient)
  /// alpha of t = c h^alpha (default 1/3).
  DLAP_NAMED_PARAMETER(double, alpha)
  /// Relative tolerance of truncated kernels: pairs farther than sqrt(4 t ln(1/epsilon)) are dropped.
  DLAP_NAMED_PARAMETER(double, tolerance)
  /// Number of neighbours for point-set estimators (jet fitting).
  DLAP_NAMED_PARAMETER(int, neighbors)
  /// Run on all cores (TBB).
  DLAP_NAMED_PARAMETER(bool, parallel)
  /// Progress callback: called with the fraction done; returning false cancels.
  DLAP_NAMED_PARAMETER(std::function<bool(double)>, callback)

#undef DLAP_NAMED_PARAMETER

 private:
  std::optional<double> radius_k_;
  std::optional<double> radius_;
  std::optional<II_kernel> ii_kernel_;
  std::optional<double> t_;
  std::optional<double> t_coefficient_;
  std::optional<double> alpha_;
  std::optional<double> tolerance_;
  std::optional<int> neighbors_;
  std::optional<bool> parallel_;
  std::optional<std::function<bool(double)>> callback_;
};

/// Free functions that start a Named_parameters chain, e.g. `parameters::radius_k(3).parallel(false)`.
namespace parameters {
/// No option set: every function uses its defaults.
inline Named_parameters default_values() { return {}; }
/// Only Named_parameters::radius_k set.
inline Named_parameters radius_k(double k) { return Named_parameters().radius_k(k); }
/// Only Named_parameters::radius set.
inline Named_parameters radius(double r) { return Named_parameters().radius(r); }
/// Only Named_parameters::ii_kernel set.
inline Named_parameters ii_kernel(II_kernel kernel) { return Named_parameters().ii_kernel(kernel); }
/// Only Named_parameters::t set.
inline Named_parameters t(double value) { return Named_parameters().t(value); }
/// Only Named_parameters::t_coefficient set.
inline Named_parameters t_coefficient(double c) { return Named_parameters().t_coefficient(c); }
/// Only Named_parameters::alpha set.
inline Named_parameters alpha(double a) { return Named_parameters().alpha(a); }
/// Only Named_parameters::tolerance set.
inline Named_parameters tolerance(double epsilon) { return Named_parameters().tolerance(epsilon); }
/// Only Named_parameters::neighbors set.
inline Named_parameters neighbors(int k) { return Named_parameters().neighbors(k); }
/// Only Named_parameters::parallel set.
inline Named_parameters parallel(bool on) { return Named_parameters().parallel(on); }
/// Only Named_parameters::callback set.
inline Named_parameters callback(std::function<bool(double)> f) { return Named_parameters().callback(std::move(f)); }
}  // namespace parameters

}  // namespace dlap

#endif
