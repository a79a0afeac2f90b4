/// \file
/// Jet-fitting curvatures on the digital surface (METHOD §7): CGAL's Monge_via_jet_fitting
/// (Cazals and Pouget 2005) on the surfel centroids within a radius R of each centroid ṡ,
/// oriented by the estimated normals n̂.
///
/// Conventions (METHOD): principal curvatures k1 <= k2, H = (k1 + k2) / 2, positive on a
/// sphere with the outward normal (CGAL's Monge coefficients are taken w.r.t. n̂, where a
/// sphere has negative ones: we return their opposites). The directions d1, d2 are unit
/// tangent vectors of k1, k2.
///
/// Accuracy: at the default R = h^(1/3) the fit is dominated by the O(h) staircase of the
/// centroids (amplified by about 1 / R^2): on the Goursat surface the l∞ error of H is 2.5, 2.5,
/// 1.3 at h = 0.3, 0.2, 0.1 (mean 0.29, 0.22, 0.096). Wider balls are far better but cost
/// (R/h)^2 points per fit: radius_k = 3 gives l∞ 0.069, 0.068 at h = 0.3, 0.2 (mean 0.013, 0.009).
///
/// Compiled in src/jet_curvature.cpp (CGAL's jet fitting headers are slow to compile); this
/// header only declares.
#ifndef DLAP_JET_CURVATURE_H
#define DLAP_JET_CURVATURE_H

#include <cstddef>

#include "dlap/surface/digital_surface.h"
#include "dlap/support/kernel.h"
#include "dlap/support/named_parameters.h"

namespace dlap {

/// Degrees of the fit (CGAL's d and d').
struct Jet_fitting_options {
  /// Degree d of the fitted jet (2 to 4 here). Default 2: the centroids deviate from the surface
  /// by O(h) (the staircase), and a least-squares fit amplifies that by about 1 / R^2 in the
  /// second derivatives; a quartic amplifies it more for the same points and, on a symmetric
  /// neighbourhood, only removes an O(R^2) bias already below that noise. Measured l∞ errors of H
  /// with R = h^(1/3), degree 2 vs 4: sphere of radius 2 at h = 0.1, 0.40 vs 1.47; Goursat at
  /// h = 0.3, 2.5 vs 4.2 (mean 0.29 vs 0.52).
  int degree = 2;
  /// Degree d' of the Monge form (2 <= d' <= d); only d' = 2 (curvatures) is used here.
  int monge_degree = 2;
};

/// What estimate_jet_mean_curvatures() or estimate_jet_principal_curvatures() did.
struct Jet_curvature_summary {
  double radius = 0.0;           ///< R used
  std::size_t min_neighbors = 0;  ///< fewest centroids in a fit (ṡ included)
  std::size_t max_neighbors = 0;  ///< most centroids in a fit
  std::size_t widened = 0;        ///< fits with too few centroids within R: the nearest ones were used
  std::size_t failures = 0;       ///< fits impossible (too few centroids at all, or not finite): H = k = 0
};

/// The jet-fitting radius for step h: `radius` (absolute) or radius_k L^(2/3) h^(1/3),
/// radius_k = 1, L = length_scale (default 1 here; the estimators pass the surface's L;
/// METHOD §7: R = h^(1/3) at L = 1). Throws Input_error if h or R is not a positive finite number.
double jet_radius(double h, const Named_parameters& np = {});

/// Ĥ_jet into `mean_curvatures` for every surfel. For surfel s, the fit uses ṡ first (the Monge
/// form is computed at its projection on the jet) and every other centroid within R of ṡ; if
/// there are fewer than twice the jet's coefficients ((d+1)(d+2)/2), the nearest centroids up to
/// that number (among those at most about 3.5 R away: the 27 grid cells of side R around ṡ) are
/// used instead (counted in `widened`). `neighbors` (named parameter), if given, caps a fit to the
/// nearest `neighbors` centroids (ṡ included). With curvature radii (the surface's, after
/// estimate_normals_at_local_scales(), or the named parameter's), R is each surfel's own, the
/// rule's at its local length ℓ(s) (scale_rules.h). The Monge normal is oriented along the surface's estimated n̂(s) (estimate_normals() first).
/// Parallel with TBB (parallel = true); the result does not depend on the number of threads.
/// Cost: one least-squares fit of about 1.5 π (R/h)^2 points per surfel (R = h^(1/3): 100 points
/// at h = 0.1, 2,200 at h = 0.01). Named parameters: radius, radius_k, neighbors, parallel.
/// Throws Input_error for a surface without normals, an empty surface, invalid maps, a bad
/// radius, degree or neighbour cap.
Jet_curvature_summary estimate_jet_mean_curvatures(const Digital_surface& surface,
                                                   Surface_mesh::Property_map<Face_index, double> mean_curvatures,
                                                   const Named_parameters& np = {},
                                                   const Jet_fitting_options& options = {});

/// The same fit, returning the principal curvatures k1 <= k2 and their unit directions d1, d2
/// (k1 = -k_max, k2 = -k_min of CGAL's Monge form w.r.t. n̂). H = (k1 + k2) / 2 is what
/// estimate_jet_mean_curvatures() writes.
Jet_curvature_summary estimate_jet_principal_curvatures(const Digital_surface& surface,
                                                        Surface_mesh::Property_map<Face_index, double> k1,
                                                        Surface_mesh::Property_map<Face_index, double> k2,
                                                        Surface_mesh::Property_map<Face_index, Vector_3> d1,
                                                        Surface_mesh::Property_map<Face_index, Vector_3> d2,
                                                        const Named_parameters& np = {},
                                                        const Jet_fitting_options& options = {});

}  // namespace dlap

#endif
