/// \file
/// Local scales: a radius of curvature per surfel, measured on the surface's normals, and the II
/// normals estimated at each surfel's own length ℓ(s) instead of one L for the whole shape.
///
/// The rules R = k L^(2/3) h^(1/3) of scale_rules.h take one length L = 3V/A. A large shape
/// with small features (the Goursat surface's necks, a scan's ridges) then gets balls wider
/// than its curvature radius there, and the normals, hence every estimator that reads them, are
/// smoothed across the feature. estimate_normals_at_local_scales() measures a feature radius
/// ρ(s) on the normals (their radius of curvature, shorter where the mean curvature varies over
/// a shorter length: the Goursat surface's bulges, where H peaks, have a wide radius of curvature
/// but a narrow peak), re-estimates the normals with ℓ(s) = local_length_scale(L, ρ(s), h), and
/// keeps ρ in the surface (Digital_surface::feature_radii()) with the radius of curvature ρ̂
/// (Digital_surface::curvature_radii()): cnc and icnc then use the balls of ℓ(ρ), ii and jet
/// those of ℓ(ρ̂).
///
/// The thickness of a part does not enter ℓ: cnc's and icnc's balls follow the surface (a
/// facing sheet is never reached), and the II normals' repair already shrinks a ball that sees
/// it; shrinking a ball to the thickness of a 3-voxel shell makes cnc worse and does not rescue
/// ii or jet (doc/benchmarks.md, "Local scales"). L_h's t and R-LOC's radius keep L.
#ifndef DLAP_LOCAL_SCALES_H
#define DLAP_LOCAL_SCALES_H

#include <cstddef>
#include <map>
#include <vector>

#include "dlap/surface/digital_surface.h"
#include "dlap/support/named_parameters.h"

namespace dlap {

/// The radius of curvature ρ̂(s) = 1 / κ̂(s) of every surfel (surfel order, lengths), from the
/// surface's normals n̂ (estimate_normals() first):
///
///     κ̂(s)² = Σ_p |n̂(p) - n̂(s)|² / Σ_p |P_s (ṗ - ṡ)|²,
///
/// over the surfels p reached from s along the surface (faces sharing an edge) with ṗ within
/// r(s) of ṡ, P_s the projection orthogonal to n̂(s), and r(s) the corrected-curvature radius
/// L(s)^(2/3) h^(1/3) at the length the named parameters give s (length_scale_at: ℓ(s) when
/// they carry curvature_radii, else L, the surface's by default), at most 8 grid steps
/// (Scale_rule_defaults::curvature_radius_neighbourhood_steps). On a smooth surface κ̂² is
/// (κ1² + κ2²) / 2 to first order: 1/r on a sphere of radius r. Infinity where the normals do
/// not vary (a plane) or fewer than 3 surfels are reached. Parallel (parallel = true).
std::vector<double> estimate_curvature_radii(const Digital_surface& surface, const Named_parameters& np = {});

/// The tangential gradient's norm |∇f| (1/length × f's unit) and the Laplacian Δf (1/length²)
/// of a per-surfel field f (surfel order), from f ≈ c + g · x + xᵀ Q x / 2 fitted by least
/// squares over the surfels p reached from s along the surface (faces sharing an edge) with ṗ
/// within `radius` of ṡ, x = P_s (ṗ − ṡ) in a basis of the plane orthogonal to n̂(s) (the
/// surface's normals: estimate_normals() first); Δf = tr Q. On a sphere of radius r and f = g · x
/// (linear in space) they are |g| sin θ and −2 |g| cos θ / r (θ between g and the normal).
/// `known`, when given, says which surfels' values to fit (the walk crosses the others). 0 where
/// fewer than 12 values are fitted. Parallel (parallel = true).
struct Surface_derivatives {
  std::vector<double> gradient_norm;  ///< |∇f| per surfel (f's unit per length)
  std::vector<double> laplacian;      ///< Δf per surfel (f's unit per length²)
};
/// The fit of Surface_derivatives: f's values `field` (surfel order), within `radius` (a
/// length) of each surfel, those marked in `known` only when it is given.
Surface_derivatives estimate_surface_derivatives(const Digital_surface& surface, const std::vector<double>& field, double radius,
                                                 const Named_parameters& np = {}, const std::vector<char>* known = nullptr);

/// II normals at local scales: the II normals at L (estimate_normals()), then, `passes` times
/// (default 1), the feature radius ρ(s) = feature_radius(ρ̂(s), |∇Ĥ(s)|, ΔĤ(s), L) of the current
/// normals (the smaller of it and the previous pass's; ρ̂ from estimate_curvature_radii(), Ĥ
/// their cnc estimate at the current lengths, its derivatives from estimate_surface_derivatives()
/// within 6 grid steps) and the II normals again with the ball of ℓ(s) = local_length_scale(L, ρ(s), h) at the surfels
/// whose ℓ changed (with the repair of estimate_ii_normals); a pass that changes no ℓ ends them. Stores the normals, their measures, ρ̂
/// (Digital_surface::curvature_radii(), the smallest over the passes: the ℓ of ii and jet) and ρ
/// (Digital_surface::feature_radii(): the ℓ of the normals, cnc and icnc) in the surface; the returned Normals_info (also
/// surface.normals_info()) gives the passes and the distribution of ℓ. Named parameters as
/// estimate_ii_normals (an absolute radius is refused: it leaves nothing to choose per surfel).
/// `ii_mean_curvatures`, when given, receives Ĥ_II of each surfel's final ball (surfel order).
Normals_info estimate_normals_at_local_scales(Digital_surface& surface, const Named_parameters& np = {},
                                              std::size_t passes = 1, std::vector<double>* ii_mean_curvatures = nullptr);

/// ℓ(s) of every surfel (surfel order, lengths): local_length_scale(L, ρ(s), h) with the
/// surface's feature radii (those of its normals, cnc and icnc; its curvature radii when it has
/// no feature radii) and L = length_scale (default the surface's), L everywhere when the surface
/// has neither.
std::vector<double> local_length_scales(const Digital_surface& surface, const Named_parameters& np = {});

/// The distribution of ℓ into `info` (least, median, largest, reduced and smallest local length,
/// as estimate_normals_at_local_scales() reports it) from the number of surfels at each ℓ (a few
/// values: L 2^(−j/4) and 2 grid steps), so that parts of a surface (slabs) add up to the whole.
/// L: the length scale, h: the grid step. An empty count leaves `info` as it is.
void set_local_length_distribution(Normals_info& info, const std::map<double, std::size_t>& surfels_at_length, double L,
                                   double h);

}  // namespace dlap

#endif
