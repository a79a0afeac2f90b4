/// \file
/// Named parameters for dlap's algorithms, in the spirit of CGAL's:
///
///     dlap::estimate_ii_normals(surface, normals, dlap::parameters::radius_k(3).parallel(false));
///     dlap::cotangent_laplacian(polyhedron, dlap::parameters::vertex_point_map(points).vertex_index_map(ids));
///
/// One value type carries every option; each function documents the ones it reads and their
/// defaults, and ignores the others. Unset options take the function's default.
///
/// Two kinds of options travel in the same object:
///  - dlap's numerical options (t, tolerance, lambda, ...), each a std::optional;
///  - property maps for the mesh-generic functions (vertex_point_map, vertex_index_map,
///    face_index_map, face_normal_map), kept in a CGAL named-parameter pack
///    (CGAL::Named_function_parameters, CGAL 5.5) so that CGAL's own helpers
///    (CGAL::parameters::get_parameter, choose_parameter, get_initialized_*_index_map) read them.
///
/// Named_parameters_t<CGAL_NP> is the type; adding a property map changes CGAL_NP (the map's type
/// is part of the pack), adding a numerical option does not. Named_parameters, the type with no
/// property map, is what the non-template functions take (`const Named_parameters&`), so they
/// are unchanged; the mesh-generic functions are templates on the parameter type and also accept
/// a plain CGAL pack (`CGAL::parameters::vertex_point_map(m)`, then with dlap's defaults).
#ifndef DLAP_NAMED_PARAMETERS_H
#define DLAP_NAMED_PARAMETERS_H

#include <CGAL/Named_function_parameters.h>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace dlap {

/// Ball of the Integral Invariants (METHOD §3).
enum class II_kernel {
  centroid,  ///< voxels whose centre is within R of the surfel centroid (METHOD §3, default)
  dgtal      ///< DGtal 2.1's: a digital ball on the inner and on the outer voxel, covariances averaged
};

/// The weights w_j of the average Φ of L_R-LOC (rloc_laplacian.h).
enum class Rloc_weights {
  uniform,  ///< Φ_ij = φ_i(v_j) / Σ_k φ_i(v_k) (default, the article's)
  area      ///< Φ_ij = φ_i(v_j) D_jj / Σ_k φ_i(v_k) D_kk
};

/// The two modes of CGAL's heat method (geodesics.h).
enum class Heat_method_mode {
  direct,             ///< CGAL::Heat_method_3::Direct: cotangent operators of the mesh as it is
  intrinsic_delaunay  ///< CGAL::Heat_method_3::Intrinsic_Delaunay: on the intrinsic Delaunay triangulation
};

/// How Heat_laplacian::apply evaluates L_h's convolution (heat_laplacian.h).
enum class Heat_kernel_evaluation {
  automatic,     ///< the cheapest of the others by Heat_laplacian::plan()'s cost model (default)
  full_lattice,  ///< over the whole bounding box of the surfels: no truncation, a GEMM per plane
  banded,        ///< within the reach sqrt(4 t ln(1/1e-16)) of the surfels: cost follows the kernel
  /// over the whole box like full_lattice, the y product through a factor G G^T of the y
  /// kernel matrix of rank r (pivoted Cholesky, every entry within 1e-15): cost follows r, small
  /// when the kernel is wide against the box
  low_rank
};

namespace internal {
// dlap's numerical options, apart from the CGAL pack so that adding a property map copies them as one.
struct Option_values {
  std::optional<double> length_scale, radius_k, radius, t, t_coefficient, alpha, tolerance, lambda;
  std::optional<II_kernel> ii_kernel;
  std::optional<bool> normal_repair;
  std::optional<Rloc_weights> rloc_weights;
  std::optional<Heat_method_mode> heat_method_mode;
  std::optional<Heat_kernel_evaluation> heat_kernel_evaluation;
  std::optional<int> neighbors;
  std::optional<bool> parallel;
  std::optional<std::function<bool(double)>> callback;
  std::optional<std::shared_ptr<const std::vector<double>>> curvature_radii;
};
}  // namespace internal

/// The options of dlap's algorithms (see named_parameters.h). For each numerical option `x`:
/// `x(value)` returns a copy with `x` set, `x_value()` the `std::optional` and
/// `x_or(fallback)` the value if set, else `fallback`. For each property map `m`: `m(map)`
/// returns a Named_parameters_t with the map added to the CGAL pack `cgal()`.
template <class CGAL_NP>
class Named_parameters_t {
 public:
  /// The CGAL named-parameter pack (property maps).
  using CGAL_parameters = CGAL_NP;

  /// No option set. Only for a pack that is default constructible (the one of Named_parameters).
  Named_parameters_t() = default;
  /// The numerical options `values` with the property maps `cgal`.
  Named_parameters_t(const internal::Option_values& values, const CGAL_NP& cgal) : values_(values), cgal_(cgal) {}

#define DLAP_NAMED_PARAMETER(type, name)                               \
  Named_parameters_t name(type value) const {                          \
    Named_parameters_t copy = *this;                                   \
    copy.values_.name = value;                                         \
    return copy;                                                       \
  }                                                                    \
  const std::optional<type>& name##_value() const { return values_.name; } \
  type name##_or(type fallback) const { return values_.name ? *values_.name : fallback; }

  /// The shape's length L of the default rules (scale_rules.h: R = k L^(2/3) h^(1/3),
  /// t = c L^(2-alpha) h^alpha). Default: Digital_surface::length_scale(), measured on the
  /// data; 1 gives the article's rules in the input's units.
  DLAP_NAMED_PARAMETER(double, length_scale)
  /// Integral-invariant radius R = radius_k L^(2/3) h^(1/3) (METHOD §3).
  DLAP_NAMED_PARAMETER(double, radius_k)
  /// Absolute radius: of the Integral Invariants (overrides radius_k), of L_R-LOC's average.
  DLAP_NAMED_PARAMETER(double, radius)
  /// Which II ball (II_kernel::centroid by default).
  DLAP_NAMED_PARAMETER(II_kernel, ii_kernel)
  /// Repair the II normals that a ball of radius R cannot give (thin parts, facing sheets) with
  /// smaller balls (estimate_ii_normals; default true).
  DLAP_NAMED_PARAMETER(bool, normal_repair)
  /// Heat-kernel time t (absolute; overrides t_coefficient and alpha) (METHOD §5).
  DLAP_NAMED_PARAMETER(double, t)
  /// c of t = c L^(2-alpha) h^alpha.
  DLAP_NAMED_PARAMETER(double, t_coefficient)
  /// alpha of t = c L^(2-alpha) h^alpha (default 1/3).
  DLAP_NAMED_PARAMETER(double, alpha)
  /// Relative tolerance of truncated kernels: pairs farther than sqrt(4 t ln(1/epsilon)) are dropped.
  DLAP_NAMED_PARAMETER(double, tolerance)
  /// λ of the polygonal Laplacians (polygonal_laplacians.h): the weight of the stabilising term.
  DLAP_NAMED_PARAMETER(double, lambda)
  /// The weights of L_R-LOC's average (Rloc_weights::uniform by default).
  DLAP_NAMED_PARAMETER(Rloc_weights, rloc_weights)
  /// The variant of CGAL's heat method (Heat_method_mode::direct by default).
  DLAP_NAMED_PARAMETER(Heat_method_mode, heat_method_mode)
  /// How L_h's apply() runs (Heat_kernel_evaluation::automatic by default).
  DLAP_NAMED_PARAMETER(Heat_kernel_evaluation, heat_kernel_evaluation)
  /// Number of neighbours for point-set estimators (jet fitting).
  DLAP_NAMED_PARAMETER(int, neighbors)
  /// Run on all cores (TBB).
  DLAP_NAMED_PARAMETER(bool, parallel)
  /// Progress callback: called with the fraction done; returning false cancels.
  DLAP_NAMED_PARAMETER(std::function<bool(double)>, callback)
  /// Radii of curvature ρ(s), one per surfel (surfel order, lengths; infinity where flat):
  /// with them the radius rules use each surfel's local length ℓ(s) = local_length_scale(L,
  /// ρ(s), h) instead of L (scale_rules.h). Default: the surface's own
  /// (Digital_surface::curvature_radii(), set by estimate_normals_at_local_scales()), else none.
  DLAP_NAMED_PARAMETER(std::shared_ptr<const std::vector<double>>, curvature_radii)

#undef DLAP_NAMED_PARAMETER

  /// Vertex positions: a readable property map from vertex descriptors to points
  /// (default: get(CGAL::vertex_point, mesh)).
  template <class Map>
  auto vertex_point_map(const Map& map) const {
    return with(cgal_.vertex_point_map(map));
  }
  /// Row of each vertex in the matrices: a readable property map from vertex descriptors to
  /// integers that is a bijection onto 0..num_vertices(mesh)-1 (default: the position in vertices(mesh)).
  template <class Map>
  auto vertex_index_map(const Map& map) const {
    return with(cgal_.vertex_index_map(map));
  }
  /// Row of each face (L_COMBI): as vertex_index_map, for faces (default: the position in faces(mesh)).
  template <class Map>
  auto face_index_map(const Map& map) const {
    return with(cgal_.face_index_map(map));
  }
  /// A normal per face: a readable property map from face descriptors to vectors (de Goes's corrected normals).
  template <class Map>
  auto face_normal_map(const Map& map) const {
    return with(cgal_.face_normal_map(map));
  }

  /// The CGAL named-parameter pack with the property maps.
  const CGAL_NP& cgal() const { return cgal_; }
  /// The numerical options alone, for the functions that take `const Named_parameters&`.
  Named_parameters_t<CGAL::parameters::Default_named_parameters> options() const {
    return {values_, CGAL::parameters::default_values()};
  }

 private:
  // The same numerical options with another CGAL pack.
  template <class Other>
  Named_parameters_t<Other> with(const Other& cgal) const {
    return {values_, cgal};
  }

  internal::Option_values values_;
  CGAL_NP cgal_;
};

/// The options without property maps: what the non-template functions take.
using Named_parameters = Named_parameters_t<CGAL::parameters::Default_named_parameters>;

namespace internal {
// The CGAL pack and dlap's options of the `np` of a mesh-generic function: a Named_parameters_t,
// or a plain CGAL pack (no dlap option set). Nothing else: a number passed where the named
// parameters go (an old positional call) does not compile.
template <class T, class Tag, class Base>
const CGAL::Named_function_parameters<T, Tag, Base>& cgal_parameters(const CGAL::Named_function_parameters<T, Tag, Base>& np) {
  return np;
}
template <class CGAL_NP>
const CGAL_NP& cgal_parameters(const Named_parameters_t<CGAL_NP>& np) {
  return np.cgal();
}
template <class T, class Tag, class Base>
Named_parameters dlap_options(const CGAL::Named_function_parameters<T, Tag, Base>&) {
  return {};
}
template <class CGAL_NP>
Named_parameters dlap_options(const Named_parameters_t<CGAL_NP>& np) {
  return np.options();
}
}  // namespace internal

/// Free functions that start a Named_parameters chain, e.g. `parameters::radius_k(3).parallel(false)`.
namespace parameters {
/// No option set: every function uses its defaults.
inline Named_parameters default_values() { return {}; }
/// Only Named_parameters::length_scale set.
inline Named_parameters length_scale(double L) { return Named_parameters().length_scale(L); }
/// Only Named_parameters::radius_k set.
inline Named_parameters radius_k(double k) { return Named_parameters().radius_k(k); }
/// Only Named_parameters::radius set.
inline Named_parameters radius(double r) { return Named_parameters().radius(r); }
/// Only Named_parameters::ii_kernel set.
inline Named_parameters ii_kernel(II_kernel kernel) { return Named_parameters().ii_kernel(kernel); }
/// Only Named_parameters::normal_repair set.
inline Named_parameters normal_repair(bool repair) { return Named_parameters().normal_repair(repair); }
/// Only Named_parameters::t set.
inline Named_parameters t(double value) { return Named_parameters().t(value); }
/// Only Named_parameters::t_coefficient set.
inline Named_parameters t_coefficient(double c) { return Named_parameters().t_coefficient(c); }
/// Only Named_parameters::alpha set.
inline Named_parameters alpha(double a) { return Named_parameters().alpha(a); }
/// Only Named_parameters::tolerance set.
inline Named_parameters tolerance(double epsilon) { return Named_parameters().tolerance(epsilon); }
/// Only Named_parameters::lambda set.
inline Named_parameters lambda(double value) { return Named_parameters().lambda(value); }
/// Only Named_parameters::rloc_weights set.
inline Named_parameters rloc_weights(Rloc_weights w) { return Named_parameters().rloc_weights(w); }
/// Only Named_parameters::heat_method_mode set.
inline Named_parameters heat_method_mode(Heat_method_mode mode) { return Named_parameters().heat_method_mode(mode); }
/// Only Named_parameters::neighbors set.
inline Named_parameters neighbors(int k) { return Named_parameters().neighbors(k); }
/// Only Named_parameters::parallel set.
inline Named_parameters parallel(bool on) { return Named_parameters().parallel(on); }
/// Only Named_parameters::callback set.
inline Named_parameters callback(std::function<bool(double)> f) { return Named_parameters().callback(std::move(f)); }
/// Only the vertex_point_map set.
template <class Map>
auto vertex_point_map(const Map& map) { return Named_parameters().vertex_point_map(map); }
/// Only the vertex_index_map set.
template <class Map>
auto vertex_index_map(const Map& map) { return Named_parameters().vertex_index_map(map); }
/// Only the face_index_map set.
template <class Map>
auto face_index_map(const Map& map) { return Named_parameters().face_index_map(map); }
/// Only the face_normal_map set.
template <class Map>
auto face_normal_map(const Map& map) { return Named_parameters().face_normal_map(map); }
}  // namespace parameters

}  // namespace dlap

#endif
