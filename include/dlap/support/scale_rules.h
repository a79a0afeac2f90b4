// The default radii and heat-kernel times of every estimator and operator, in one place.
//
// The article's rules R = k h^(1/3) and t = c h^alpha are asymptotic rules for a shape of unit
// size: h^(1/3) is not a length. Measuring h in units of a length L of the shape makes them
// dimensionally consistent:
//
//     R = k L^(2/3) h^(1/3)        t = c L^(2-alpha) h^alpha
//
// so that scaling the input by s (the voxel size of an image, the coordinates of a mesh)
// scales h, L, every R by s and t by s^2, and every result exactly like the input: lengths by
// s, areas by s^2, H by 1/s, eigenvalues by 1/s^2. With L = 1 they are the article's rules in
// the input's units (experiments E1-E4 use that). By default L is measured on the data
// (Digital_surface::length_scale(): 3V/A, the radius for a ball), so a sphere of radius 20
// voxels gets the radii that the unit sphere gets at h = 1/20.
#ifndef DLAP_SUPPORT_SCALE_RULES_H
#define DLAP_SUPPORT_SCALE_RULES_H

#include <cmath>
#include <cstddef>
#include <string>

#include "dlap/support/errors.h"

namespace dlap {

/// The default constants of the rules (doc/manual.md, "Choosing parameters for your data").
struct Scale_rule_defaults {
  static constexpr double ii_normal_radius_k = 1.5;  ///< II normals: R = 1.5 L^(2/3) h^(1/3)
  static constexpr double ii_radius_k = 2.0;      ///< Ĥ_II, II principal curvatures, VCM: R = 2 L^(2/3) h^(1/3)
  static constexpr double radius_k = 1.0;         ///< CNC, ICNC, jet, R-LOC: R = L^(2/3) h^(1/3)
  static constexpr double t_coefficient = 0.3;    ///< L_h: t = 0.3 L^(5/3) h^(1/3)
  static constexpr double alpha = 1.0 / 3.0;      ///< L_h: the exponent of h in t
  /// The smallest ball of the II normals' repair, in grid steps: a surfel whose ball of radius R
  /// sees more than its own sheet (a part or a gap thinner than R) is estimated with balls
  /// R / √2, R / 2, ... down to this radius (estimate_ii_normals).
  static constexpr double ii_smallest_radius_steps = 1.5;
};

/// Throws Input_error unless `value` (named `what`) is a positive finite number.
inline void require_positive(double value, const std::string& what) {
  if (!(value > 0) || !std::isfinite(value)) throw Input_error(what + " must be a positive finite number");
}

/// k L^(2/3) h^(1/3) (h, L lengths; k dimensionless).
inline double scaled_radius(double k, double h, double L) {
  require_positive(h, "the grid step h");
  require_positive(L, "the length scale L");
  require_positive(k, "the radius coefficient k");
  return k * std::cbrt(L * L * h);
}

/// c L^(2-alpha) h^alpha (a length²; h, L lengths; c, alpha dimensionless).
inline double scaled_time(double c, double alpha, double h, double L) {
  require_positive(h, "the grid step h");
  require_positive(L, "the length scale L");
  require_positive(c, "the coefficient c of t = c L^(2-alpha) h^alpha");
  require_positive(alpha, "alpha of t = c L^(2-alpha) h^alpha");
  return c * L * L * std::pow(h / L, alpha);
}

/// The absolute `radius` of the named parameters `np` if set, else radius_k L^(2/3) h^(1/3)
/// with radius_k = `default_k` and L = length_scale (default 1: the article's rule).
template <class NamedParameters>
double radius_or_rule(const NamedParameters& np, double h, double default_k) {
  return np.radius_value() ? *np.radius_value() : scaled_radius(np.radius_k_or(default_k), h, np.length_scale_or(1.0));
}

/// The radius of L_R-LOC in the §6 comparisons, r = L^(2/3) h^(1/3) (L = 1: the article's
/// h^(1/3)). Throws Input_error unless h > 0 and L > 0 are finite.
inline double rloc_radius(double h, double L = 1.0) {
  if (!(h > 0) || !std::isfinite(h)) throw Input_error("L_R-LOC: the grid step h must be a positive finite number");
  return scaled_radius(Scale_rule_defaults::radius_k, h, L);
}

/// 3V/A of a voxel set of `voxels` voxels of side h whose boundary has `surfels` surfels, with
/// the area A estimated as (2/3) surfels h² (over all directions n, the digital area
/// overestimates the true one by the mean of |n|_1, 3/2): r for a ball of radius r, 1.5 r for
/// a long cylinder of radius r, 1.5 d for a thin plate of thickness d.
inline double volume_to_area_length(std::size_t voxels, std::size_t surfels, double h) {
  require_positive(h, "the grid step h");
  if (surfels == 0) throw Input_error("the length scale of an empty surface is undefined");
  return 4.5 * double(voxels) * h / double(surfels);
}

}  // namespace dlap

#endif
