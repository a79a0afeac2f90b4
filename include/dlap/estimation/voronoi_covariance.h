/// \file
/// Voronoi covariance measure (Mérigot, Ovsjanikov, Guibas 2011) of a point set: for each point
/// p, the covariance ∫ (x − p)(x − p)^T dx over its Voronoi cell intersected with a ball of
/// radius R around p. On a sampled surface the cells stretch along the normal, so the
/// covariance's main axis is the normal direction (estimate_vcm_normals).
///
/// The ball is the regular icosahedron of in-radius R (the 20 planes of CGAL's
/// Sphere_discretization, so that results compare with CGAL::compute_vcm), and each cell is
/// clipped here from the Delaunay neighbours' bisectors: CGAL 5.5 intersects those half-spaces
/// through its quickhull (ch_quickhull_face_graph), which reads and frees list nodes it already
/// freed on the cospherical centroids of digital surfaces.
#ifndef DLAP_VORONOI_COVARIANCE_H
#define DLAP_VORONOI_COVARIANCE_H

#include <array>
#include <vector>

#include "dlap/support/kernel.h"

namespace dlap {

/// ∫ (x − p)(x − p)^T dx as (xx, xy, xz, yy, yz, zz).
using Covariance_3 = std::array<double, 6>;

/// The covariance of {x : |x − p| ≤ |x − q| for every q in `others`} ∩ icosahedron(p, R):
/// `others` are the points whose bisectors may cut the cell (any superset of the Delaunay
/// neighbours of p gives the same result).
Covariance_3 clipped_ball_covariance(const Point_3& p, const std::vector<Point_3>& others, double R);

/// clipped_ball_covariance of every point with its Delaunay neighbours (CGAL's
/// Delaunay_triangulation_3, robust on degenerate input), in parallel; the result does not
/// depend on the thread count or the order of each point's neighbours. The points must be
/// distinct; throws Input_error otherwise.
std::vector<Covariance_3> voronoi_covariances(const std::vector<Point_3>& points, double R);

}  // namespace dlap

#endif
