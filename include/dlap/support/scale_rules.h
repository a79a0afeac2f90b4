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

#include <algorithm>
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
  /// Local scales: ℓ(s) is at most this many radii of curvature ρ(s) (local_length_scale).
  static constexpr double local_length_curvature_radii = 1.0;
  /// Local scales: ℓ(s) takes the values L 2^(-j / steps), j = 0, 1, ... (a few radii, so that
  /// the II balls are summed per radius; ratios to L, so that they scale with the input).
  static constexpr int local_length_steps_per_octave = 4;
  /// Local scales: the radius of the neighbourhood that measures ρ(s) is at most this many grid
  /// steps (estimate_curvature_radii: its cost per surfel stays bounded on large shapes).
  static constexpr double curvature_radius_neighbourhood_steps = 8.0;
  /// Local scales: ℓ(s) is at most this many times κ̂ / |∇Ĥ| and this many times sqrt(κ̂ / |ΔĤ|),
  /// the lengths over which the mean curvature changes by the curvature's own size to first and
  /// second order (feature_radius).
  static constexpr double local_length_curvature_variation = 0.7;
  /// Local scales: the radius of the neighbourhood over which ∇Ĥ and ΔĤ are fitted, in grid
  /// steps (estimate_surface_derivatives in estimate_normals_at_local_scales).
  static constexpr double curvature_variation_neighbourhood_steps = 6.0;
  /// Local scales: the smallest ℓ(s), in grid steps (its II normal ball is 1.5 × 2^(2/3) ≈ 2.4
  /// steps, its corrected-curvature ball 1.6 steps).
  static constexpr double local_length_smallest_steps = 2.0;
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

/// The local length ℓ of a surfel whose radius of curvature is ρ (a length; infinity where flat),
/// on a grid of step h, for a shape of length L: L where a ρ >= L (a =
/// Scale_rule_defaults::local_length_curvature_radii), else the smallest L 2^(-j/4) (j = 1,
/// 2, ...) that is at least a ρ, and at least min(L, 2 h). Rounding up keeps the
/// shapes whose radius is about L (a sphere, whose ρ is within 5 % of L) at L exactly. A ball or kernel of the rules at ℓ then stays within the surfel's curvature
/// radius where L would not (small features of a large shape); elsewhere ℓ = L and the rules are
/// those of the global L. ρ, L and h scale alike, so ℓ scales with the input.
inline double local_length_scale(double L, double rho, double h) {
  require_positive(h, "the grid step h");
  require_positive(L, "the length scale L");
  const double limit = Scale_rule_defaults::local_length_curvature_radii * rho;
  if (!(limit < L)) return L;  // also ρ = infinity or NaN: no evidence of a smaller scale
  const double steps = Scale_rule_defaults::local_length_steps_per_octave;
  const double j = std::floor(steps * std::log2(L / limit) + 1e-9);
  const double smallest = std::min(L, Scale_rule_defaults::local_length_smallest_steps * h);
  return std::max(smallest, L * std::exp2(-j / steps));
}

/// The feature radius of a surfel: its radius of curvature ρ, or a shorter length where its mean
/// curvature H varies over one: min(ρ, a κ / |∇H|, a sqrt(κ / |ΔH|)) with κ = max(1 / ρ, 0.01 / L)
/// and a = Scale_rule_defaults::local_length_curvature_variation. A ball of radius R averages H
/// to H + R² ΔH / 8 (the gradient cancels on a symmetric ball, not on one cut by a neighbouring
/// feature), so a length well within these keeps the bias of the estimators small beside κ. On a
/// sphere H does not vary and the feature radius is ρ. κ is at least 0.01 / L (L the shape's
/// length) so that on a flat face (ρ = infinity) the round-off of a vanishing ∇H decides
/// nothing, while an Ĥ that a nearby rim makes vary still shrinks it. κ, ∇H and ΔH scale as
/// 1/length, 1/length², 1/length³: the result scales with the input.
inline double feature_radius(double rho, double gradient_norm, double laplacian, double L) {
  require_positive(L, "the length scale L");
  const double kappa = std::max(1.0 / rho, 0.01 / L), a = Scale_rule_defaults::local_length_curvature_variation;
  double radius = rho;
  if (gradient_norm > 0) radius = std::min(radius, a * kappa / gradient_norm);
  if (laplacian != 0) radius = std::min(radius, a * std::sqrt(kappa / std::abs(laplacian)));
  return radius;
}

/// The length of the rules at surfel i: local_length_scale(L, ρ(i), h) when `np` carries
/// curvature radii, else L = length_scale (default 1).
template <class NamedParameters>
double length_scale_at(const NamedParameters& np, double h, std::size_t i) {
  const double L = np.length_scale_or(1.0);
  const auto& radii = np.curvature_radii_value();
  if (!radii || !*radii) return L;
  if (i >= (*radii)->size()) throw Input_error("curvature radii: one per surfel is needed");
  return local_length_scale(L, (**radii)[i], h);
}

/// radius_or_rule() at surfel i: the absolute `radius` if set, else radius_k ℓ(i)^(2/3) h^(1/3).
template <class NamedParameters>
double radius_or_rule_at(const NamedParameters& np, double h, double default_k, std::size_t i) {
  return np.radius_value() ? *np.radius_value() : scaled_radius(np.radius_k_or(default_k), h, length_scale_at(np, h, i));
}

/// True when the radius rules of `np` differ per surfel (curvature radii given, no absolute radius).
template <class NamedParameters>
bool has_local_radii(const NamedParameters& np) {
  const auto& radii = np.curvature_radii_value();
  return !np.radius_value() && radii && *radii;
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
