/// \file
/// Corrected normal current curvature measures (METHOD §7; Lachaud, Romon, Thibert, "Corrected
/// curvature measures", DCG 2022; Lachaud, Romon, Thibert, Coeurjolly, "Interpolated corrected
/// curvature measures for polygonal surfaces", SGP 2020), with the II normals (or any estimated
/// normals) as the corrected normal field u on the digital surface ∂_h M.
///
/// A corrected normal current pairs each point x of the surface with a corrected unit normal
/// u(x). Its Lipschitz–Killing measures are, on a face parametrised by x(s, t) with u(s, t):
///
///     μ0 = ∫∫ < u | x_s × x_t > ds dt                      (corrected area),
///     μ1 = ∫∫ < u | u_s × x_t + x_s × u_t > ds dt          (twice the corrected mean curvature, ∫ 2H),
///
/// and, where u jumps across an edge [a, b] from u_f (face f, whose boundary runs a -> b
/// counter-clockwise) to u_g (the face across), the edge carries
///
///     μ1(e) = Ψ < b - a | k >,  k = u_f × u_g / |u_f × u_g|,  Ψ = angle(u_f, u_g)
///
/// (positive on a convex edge). The mean curvature at a surfel s is the ratio over the ball
/// B_R(ṡ):  Ĥ(s) = μ1(B_R(ṡ)) / (2 μ0(B_R(ṡ))). Normals must agree with the faces' orientation
/// (outward on a digital surface): flipping u alone makes μ0 < 0 (such balls are "degenerate").
///
/// Two corrected fields:
///  - CNC (constant): u = n̂(s) on each surfel. μ0(s) = h^2 <n̂(s) | n_s>, μ1 lives on the
///    linels; each linel's μ1(e) is given half to each of its two surfels (a shift of at most h/2,
///    below the O(h) blur of the ball weights), so that both measures are face maps.
///  - ICNC (interpolated): u at each pointel (mesh vertex) is the normalised mean of n̂ over its
///    incident surfels (as DGtal's SurfaceMesh::computeVertexNormalsFromFaceNormals; each face's
///    own normal at its vertices would give back the constant field, and u must be continuous
///    across the linels for μ1 to be a face density),
///    interpolated over each face: bilinearly on quads (x and u bilinear in (s, t); the integrals
///    are degree <= 2 in each variable, so a 2 x 2 Gauss rule is exact), linearly on triangles
///    (the edge-midpoint rule is exact). u is not renormalised inside the face (as in the paper).
///
/// Ball measure: μ(B_R(p)) = Σ_f w_f μ(f), with w_f an approximation of Area(f ∩ B) / Area(f)
/// (DGtal's): 1 if the farthest vertex of f is within R, 0 if the nearest of its vertices and
/// centroid is beyond R, linear in R between the two. The faces are reached by a breadth-first
/// walk across edges from s (the part of the ball's surface connected to s: thin parts of the
/// shape across the ball are left out).
///
/// Radius: R = radius, or radius_k L^(2/3) h^(1/3), radius_k = 1 (the scale of METHOD §3 with h
/// in units of the surface's length L = 3V/A; L = 1 gives h^(1/3)). The ratio's
/// error is about O(R) (curvature varying over the ball) + O(ε_n / R) (normal error ε_n, O(h^(2/3))
/// for II), balanced at R ~ h^(1/3). DGtal 2.1's examples comparing II and CNC
/// (curvature-comparator-ii-cnc-3d: `cnc_mr = 1.0 * sqrt(h)`; the CNC polyscope demo: "r-radius" 1,
/// "alpha" 0.5) use R = h^(1/2), i.e. parameters::radius(std::sqrt(h)). On the Goursat surface with
/// II normals of radius 3 h^(1/3), l∞ errors at h = 0.3, 0.2, 0.1: 0.083, 0.057, 0.027 with h^(1/3),
/// 0.096, 0.074, 0.030 with h^(1/2) (DGtal 2.1: 0.099, 0.082, 0.028).
#ifndef DLAP_CORRECTED_CURVATURE_H
#define DLAP_CORRECTED_CURVATURE_H

#include "dlap/support/parallel.h"

#include <CGAL/property_map.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dlap/internal/ball_sums.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/support/errors.h"
#include "dlap/support/kernel.h"
#include "dlap/support/named_parameters.h"

namespace dlap {

/// Which corrected normal field (see the file comment).
enum class Corrected_normal_field {
  constant,     ///< CNC: u = n̂ on each face, μ1 on the edges
  interpolated  ///< ICNC: u interpolated from vertex normals (normalised means of n̂)
};

/// What estimate_corrected_mean_curvatures() did.
struct Corrected_curvature_summary {
  double radius = 0.0;          ///< R used (with local scales: R of L, the largest)
  double least_radius = 0.0;    ///< the smallest ball's radius (R without local scales)
  std::size_t min_faces = 0;    ///< fewest faces with w_f > 0 in a ball
  std::size_t max_faces = 0;    ///< most faces with w_f > 0 in a ball
  std::size_t degenerate = 0;   ///< balls with μ0 <= 0 (normals opposite to the faces): Ĥ = 0
  /// Balls with 0 < μ0 < corrected_curvature_small_area π R²: too little surface for the ratio
  /// μ1 / (2 μ0) to mean anything (a smooth surface through the centre has μ0 ≈ π R², exactly
  /// on a sphere): Ĥ = 0 there, not a huge value.
  std::size_t small_area = 0;
};

/// The fraction of π R² below which a ball's μ0 is too small to trust (see small_area).
constexpr double corrected_curvature_small_area = 0.05;

/// The measuring radius for step h: `radius` (absolute) or radius_k L^(2/3) h^(1/3)
/// (radius_k = 1; L = length_scale, default 1: the article's rule; the estimators pass the
/// surface's L). Throws Input_error if h, L or R is not a positive finite number.
inline double corrected_curvature_radius(double h, const Named_parameters& np = {}) {
  if (!(h > 0) || !std::isfinite(h)) throw Input_error("corrected curvature: the grid step h must be a positive finite number");
  const double k = np.radius_k_or(Scale_rule_defaults::radius_k);
  if (!np.radius_value() && (!(k > 0) || !std::isfinite(k)))
    throw Input_error("corrected curvature: radius_k must be a positive finite number");
  const double R = radius_or_rule(np, h, Scale_rule_defaults::radius_k);
  if (!(R > 0) || !std::isfinite(R)) throw Input_error("corrected curvature: the radius must be a positive finite number");
  return R;
}

namespace internal {

inline void check_measure_input(const Surface_mesh& mesh, const char* what) {
  if (mesh.number_of_faces() == 0) throw Input_error(std::string(what) + ": the surface is empty");
  if (mesh.has_garbage()) throw Input_error(std::string(what) + ": the mesh has removed elements; collect_garbage() first");
}

// The unit normal of a face from a normal map, checked (a zero or non-finite normal has no meaning
// as a corrected normal).
template <class NormalMap>
Eigen::Vector3d corrected_normal(const NormalMap& normals, Face_index f) {
  Eigen::Vector3d u = to_eigen(Vector_3(get(normals, f)));
  const double length = u.norm();
  if (!(length > 0) || !std::isfinite(length))
    throw Input_error("corrected curvature: face " + std::to_string(std::size_t(f)) + " has a zero or non-finite normal");
  return u / length;
}

// μ0 and μ1 densities of a face parametrised by x(s, t), u(s, t) at one point (file comment).
inline void add_densities(const Eigen::Vector3d& u, const Eigen::Vector3d& us, const Eigen::Vector3d& ut,
                          const Eigen::Vector3d& xs, const Eigen::Vector3d& xt, double weight, double& mu0, double& mu1) {
  mu0 += weight * u.dot(xs.cross(xt));
  mu1 += weight * u.dot(us.cross(xt) + xs.cross(ut));
}

// ICNC measures of a triangle (u linear) or a quad (x and u bilinear), vertices counter-clockwise.
inline void interpolated_face_measures(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& u,
                                       double& mu0, double& mu1) {
  mu0 = mu1 = 0.0;
  if (x.size() == 3) {
    // x = x0 + s (x1 - x0) + t (x2 - x0): constant derivatives, integrands of degree 1; the
    // edge midpoints (weights 1/6 on the reference triangle of area 1/2) are exact.
    const Eigen::Vector3d xs = x[1] - x[0], xt = x[2] - x[0], us = u[1] - u[0], ut = u[2] - u[0];
    const double st[3][2] = {{0.5, 0.0}, {0.5, 0.5}, {0.0, 0.5}};
    for (const auto& q : st) add_densities(u[0] + q[0] * us + q[1] * ut, us, ut, xs, xt, 1.0 / 6.0, mu0, mu1);
    return;
  }
  // Bilinear patch over [0,1]^2, corners 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1).
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  for (double s : g)
    for (double t : g) {
      auto at = [&](const std::vector<Eigen::Vector3d>& v) {
        return Eigen::Vector3d((1 - s) * (1 - t) * v[0] + s * (1 - t) * v[1] + s * t * v[2] + (1 - s) * t * v[3]);
      };
      auto d_s = [&](const std::vector<Eigen::Vector3d>& v) { return Eigen::Vector3d((1 - t) * (v[1] - v[0]) + t * (v[2] - v[3])); };
      auto d_t = [&](const std::vector<Eigen::Vector3d>& v) { return Eigen::Vector3d((1 - s) * (v[3] - v[0]) + s * (v[2] - v[1])); };
      add_densities(at(u), d_s(u), d_t(u), d_s(x), d_t(x), 0.25, mu0, mu1);
    }
}

}  // namespace internal

/// CNC measures (constant corrected normal u = n̂ per face) into the face maps `mu0` and `mu1`
/// (Face_index -> double): μ0(f) = < n̂(f) | vector area of f > (h^2 <n̂ | n_s> on a surfel),
/// μ1(f) = half the sum of μ1(e) over the edges of f. Any polygon faces.
/// Throws Input_error for an empty mesh or a zero normal.
template <class NormalMap, class Mu0Map, class Mu1Map>
void compute_constant_corrected_measures(const Surface_mesh& mesh, const NormalMap& normals, Mu0Map mu0, Mu1Map mu1) {
  internal::check_measure_input(mesh, "CNC measures");
  const std::size_t n = mesh.number_of_faces();
  std::vector<Eigen::Vector3d> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = internal::corrected_normal(normals, Face_index(Surface_mesh::size_type(i)));
  internal::parallel_for_each_index(n, [&](std::size_t i) {
    const Face_index f(static_cast<Surface_mesh::size_type>(i));
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    double m1 = 0.0;
    for (auto hh : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const Eigen::Vector3d a = internal::to_eigen(mesh.point(mesh.source(hh))), b = internal::to_eigen(mesh.point(mesh.target(hh)));
      area += 0.5 * a.cross(b);
      const Face_index g = mesh.face(mesh.opposite(hh));
      if (g == Surface_mesh::null_face()) continue;  // border edge: no jump of u to measure
      const Eigen::Vector3d axis = u[i].cross(u[std::size_t(g)]);
      const double sine = axis.norm();
      if (!(sine > 0)) continue;
      const double angle = std::atan2(sine, u[i].dot(u[std::size_t(g)]));
      m1 += 0.5 * angle * (b - a).dot(axis) / sine;  // half of μ1(e) to each side
    }
    put(mu0, f, u[i].dot(area));
    put(mu1, f, m1);
  });
}

/// ICNC measures into `mu0`, `mu1`: u at each vertex is the normalised mean of `normals` over the
/// faces around it, interpolated over the faces (file comment). Triangles and quads.
/// Throws Input_error for an empty mesh, a zero normal or a face of another degree.
template <class NormalMap, class Mu0Map, class Mu1Map>
void compute_interpolated_corrected_measures(const Surface_mesh& mesh, const NormalMap& normals, Mu0Map mu0, Mu1Map mu1) {
  internal::check_measure_input(mesh, "ICNC measures");
  const std::size_t n = mesh.number_of_faces();
  std::vector<Eigen::Vector3d> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = internal::corrected_normal(normals, Face_index(Surface_mesh::size_type(i)));
  std::vector<Eigen::Vector3d> vertex_u(mesh.number_of_vertices(), Eigen::Vector3d::Zero());
  for (Vertex_index v : mesh.vertices()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (Face_index f : CGAL::faces_around_target(mesh.halfedge(v), mesh))
      if (f != Surface_mesh::null_face()) sum += u[std::size_t(f)];
    const double length = sum.norm();
    vertex_u[std::size_t(v)] = length > 0 ? Eigen::Vector3d(sum / length) : sum;
  }
  for (Face_index f : mesh.faces()) {
    const std::size_t degree = CGAL::halfedges_around_face(mesh.halfedge(f), mesh).size();
    if (degree != 3 && degree != 4)
      throw Input_error("ICNC measures: face " + std::to_string(std::size_t(f)) + " has " + std::to_string(degree) +
                        " vertices; only triangles and quads are supported");
  }
  internal::parallel_for_ranges(n, 1024, [&](std::size_t range_begin, std::size_t range_end) {
    std::vector<Eigen::Vector3d> x, uv;
    for (std::size_t i = range_begin; i < range_end; ++i) {
      const Face_index f(static_cast<Surface_mesh::size_type>(i));
      x.clear();
      uv.clear();
      for (auto hh : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
        x.push_back(internal::to_eigen(mesh.point(mesh.source(hh))));
        uv.push_back(vertex_u[std::size_t(mesh.source(hh))]);
      }
      double m0, m1;
      internal::interpolated_face_measures(x, uv, m0, m1);
      put(mu0, f, m0);
      put(mu1, f, m1);
    }
  });
}

/// Ĥ(s) = μ1(B_R(ṡ)) / (2 μ0(B_R(ṡ))) for every surfel s of a digital surface, from face
/// measures `mu0`, `mu1` (Face_index -> double), with the ball weights of the file comment.
/// R from corrected_curvature_radius(h, np), or with curvature radii (the surface's, after
/// estimate_normals_at_local_scales(), or the named parameter's) each surfel's own, the rule's
/// at its local length ℓ(s) (scale_rules.h). Parallel (parallel = true), deterministic.
/// Named parameters: radius, radius_k, parallel. Throws Input_error for a bad radius, an
/// empty surface or non-finite measures.
template <class Mu0Map, class Mu1Map, class CurvatureMap>
Corrected_curvature_summary estimate_mean_curvatures_from_measures(const Digital_surface& surface, const Mu0Map& mu0,
                                                                   const Mu1Map& mu1, CurvatureMap mean_curvatures,
                                                                   const Named_parameters& np = {}) {
  const Surface_mesh& mesh = surface.mesh();
  internal::check_measure_input(mesh, "corrected curvature");
  Corrected_curvature_summary summary;
  const Named_parameters scaled = with_feature_scales_of(surface, np);
  const double h = surface.sampling_step();
  const double R = corrected_curvature_radius(h, scaled);
  summary.radius = R;
  const std::size_t n = mesh.number_of_faces();
  // Each surfel's ball: R, or that of its local length ℓ(s) (Named_parameters::curvature_radii).
  std::vector<double> ball_radius(n, R);
  if (has_local_radii(scaled))
    for (std::size_t i = 0; i < n; ++i) ball_radius[i] = radius_or_rule_at(scaled, h, Scale_rule_defaults::radius_k, i);
  summary.least_radius = *std::min_element(ball_radius.begin(), ball_radius.end());
  std::vector<double> m0(n), m1(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Face_index f(static_cast<Surface_mesh::size_type>(i));
    m0[i] = get(mu0, f);
    m1[i] = get(mu1, f);
    if (!std::isfinite(m0[i]) || !std::isfinite(m1[i]))
      throw Input_error("corrected curvature: face " + std::to_string(i) + " has a non-finite measure");
  }
  double mean_radius = 0.0;
  for (const double r : ball_radius) mean_radius += r / double(n);
  const internal::Ball_sums balls(surface, m0, m1, mean_radius);
  std::vector<double>().swap(m0), std::vector<double>().swap(m1);

  std::vector<double> result(n, 0.0);
  std::vector<std::uint32_t> faces_in(n, 0);
  std::vector<char> degenerate(n, 0);
  internal::Per_thread<internal::Surface_walk> walks;
  auto measure_range = [&](std::size_t begin, std::size_t end) {
    internal::Surface_walk& walk = walks.local();
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t s = balls.order()[k];
      const double r = ball_radius[s];
      const internal::Ball_sums::Sums sums = balls.at(k, r, walk);
      faces_in[s] = std::uint32_t(sums.faces);
      if (sums.m0 >= corrected_curvature_small_area * M_PI * r * r)
        result[s] = sums.m1 / (2.0 * sums.m0);
      else
        degenerate[s] = sums.m0 > 0.0 ? 2 : 1;
    }
  };
  if (np.parallel_or(true))
    internal::parallel_for_ranges(n, 256, [&](std::size_t r_begin, std::size_t r_end) { measure_range(r_begin, r_end); });
  else
    measure_range(0, n);
  summary.min_faces = n;
  for (std::size_t i = 0; i < n; ++i) {
    put(mean_curvatures, Face_index(Surface_mesh::size_type(i)), result[i]);
    summary.min_faces = std::min<std::size_t>(summary.min_faces, faces_in[i]);
    summary.max_faces = std::max<std::size_t>(summary.max_faces, faces_in[i]);
    summary.degenerate += degenerate[i] == 1 ? 1 : 0;
    summary.small_area += degenerate[i] == 2 ? 1 : 0;
  }
  return summary;
}

/// One call on a digital surface: the CNC or ICNC measures of the surface's estimated normals
/// (estimate_normals() first) and Ĥ into `mean_curvatures`. The measures are kept in this
/// function (nothing is added to the surface). Named parameters as
/// estimate_mean_curvatures_from_measures().
template <class CurvatureMap>
Corrected_curvature_summary estimate_corrected_mean_curvatures(const Digital_surface& surface, CurvatureMap mean_curvatures,
                                                               Corrected_normal_field field = Corrected_normal_field::constant,
                                                               const Named_parameters& np = {}) {
  const std::size_t n = surface.number_of_surfels();
  std::vector<double> mu0_values(n, 0.0), mu1_values(n, 0.0);
  const auto mu0 = CGAL::make_property_map(mu0_values), mu1 = CGAL::make_property_map(mu1_values);
  if (field == Corrected_normal_field::constant)
    compute_constant_corrected_measures(surface.mesh(), surface.normal_map(), mu0, mu1);
  else
    compute_interpolated_corrected_measures(surface.mesh(), surface.normal_map(), mu0, mu1);
  return estimate_mean_curvatures_from_measures(surface, mu0, mu1, mean_curvatures, np);
}

}  // namespace dlap

#endif
