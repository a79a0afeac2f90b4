// Named parameters for dlap's algorithms, in the spirit of CGAL's:
//
//   dlap::estimate_ii_normals(surface, volume, normals, dlap::parameters::radius_k(3).parallel(false));
//
// One value type carries every option; each function documents the ones it reads and their
// defaults, and ignores the others. Unset options take the function's default.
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

namespace parameters {
inline Named_parameters default_values() { return {}; }
inline Named_parameters radius_k(double k) { return Named_parameters().radius_k(k); }
inline Named_parameters radius(double r) { return Named_parameters().radius(r); }
inline Named_parameters ii_kernel(II_kernel kernel) { return Named_parameters().ii_kernel(kernel); }
inline Named_parameters t(double value) { return Named_parameters().t(value); }
inline Named_parameters t_coefficient(double c) { return Named_parameters().t_coefficient(c); }
inline Named_parameters alpha(double a) { return Named_parameters().alpha(a); }
inline Named_parameters tolerance(double epsilon) { return Named_parameters().tolerance(epsilon); }
inline Named_parameters neighbors(int k) { return Named_parameters().neighbors(k); }
inline Named_parameters parallel(bool on) { return Named_parameters().parallel(on); }
inline Named_parameters callback(std::function<bool(double)> f) { return Named_parameters().callback(std::move(f)); }
}  // namespace parameters

}  // namespace dlap

#endif
