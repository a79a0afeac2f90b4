// Every mean-curvature estimator of dlap on a digital surface, chosen by name (METHOD §3, §7):
// `dlap curvature --estimator`, experiment E3 and the tests use this registry.
//
// Each estimator writes Ĥ (1/length, outward normals: H > 0 on a sphere) to a face property
// map and returns a Report of what it used (t, radius, neighbours, ...).
#ifndef DLAP_ESTIMATION_MEAN_CURVATURE_ESTIMATORS_H
#define DLAP_ESTIMATION_MEAN_CURVATURE_ESTIMATORS_H

#include <optional>
#include <string>
#include <vector>

#include "dlap/shapes/implicit_shapes.h"
#include "dlap/support/named_parameters.h"
#include "dlap/support/report.h"
#include "dlap/surface/digital_surface.h"

namespace dlap {

/// lh, ii, jet, rloc, cnc, icnc, in the order of the documentation.
const std::vector<std::string>& mean_curvature_estimator_names();
/// One sentence on the estimator `name` (empty for an unknown name).
std::string mean_curvature_estimator_description(const std::string& name);

/// Ĥ per surfel (face of the digital surface), in 1/length.
using Mean_curvature_map = Surface_mesh::Property_map<Face_index, double>;

/// lh: the kernel's coherence is measured by default when the cost model
/// (Heat_laplacian::plan()) expects its three more functions in lh's product to take at most
/// this many seconds on the project's 2-core machine; beyond, on request.
constexpr double kernel_coherence_budget_seconds = 10.0;

/// lh with sheet_kernel: the surfels whose kernel coherence is below this get the sum over
/// their own sheet; elsewhere Ĥ is L_h's own.
constexpr double sheet_kernel_coherence = 0.9;

/// Absent values take each estimator's default.
/// The rules (support/scale_rules.h) use L = `length_scale`, by default the surface's own
/// (Digital_surface::length_scale()); 1 gives the article's rules in the input's units.
struct Mean_curvature_parameters {
  std::optional<double> length_scale;  ///< L of the rules below (length)
  std::optional<double> t;             ///< lh: the heat-kernel time t (length²), else t = c L^(2-alpha) h^alpha
  std::optional<double> c;             ///< lh: the coefficient c of t (default 0.3)
  std::optional<double> alpha;         ///< lh: the exponent alpha of t (default 1/3)
  std::optional<Heat_kernel_evaluation> convolution;  ///< lh: how L_h is applied (default automatic)
  /// lh: whether to measure the kernel's normal coherence (heat_kernel_normal_coherence(), the
  /// normals in the same product as the coordinates): by default when the cost model expects
  /// at most kernel_coherence_budget_seconds more. The report then counts
  /// `incoherent_kernel_surfels` (coherence < 1/2).
  std::optional<bool> kernel_coherence;
  /// lh: receives the coherence per surfel when it is measured.
  std::optional<Mean_curvature_map> kernel_coherence_map;
  /// lh: at the surfels whose kernel coherence is below sheet_kernel_coherence, sum the kernel
  /// over the surfel's own sheet only (sheet_heat_laplacian.h: the surfels reached along the
  /// surface within the kernel's reach), leaving out a facing sheet. Default false (the
  /// article's L_h); true measures the coherence (kernel_coherence must not be false).
  std::optional<bool> sheet_kernel;
  std::optional<double> radius_k;      ///< ii: R = K L^(2/3) h^(1/3) (default K = 2)
  std::optional<double> radius;        ///< jet, cnc, icnc and rloc radius (default L^(2/3) h^(1/3))
  /// ii: Ĥ_II already computed with the II normals (estimate_ii_normals); without it, the
  /// estimator runs the II pass itself.
  std::optional<Mean_curvature_map> ii_mean_curvature;
};

/// Throws Input_error for an unknown estimator or a parameter that is not a positive finite
/// number (before any heavy work).
void check_mean_curvature_parameters(const std::string& estimator, const Mean_curvature_parameters& parameters);

/// Writes Ĥ of `estimator` to `H`. `surface` holds the orienting normals and the measures
/// (estimate_normals). Returns what the estimator used.
Report estimate_mean_curvature(const std::string& estimator, const Digital_surface& surface,
                               const Mean_curvature_parameters& parameters, Mean_curvature_map H);

/// The error of an estimate against the truth, in 1/length.
struct Mean_curvature_error {
  double linf = 0;  ///< max over the surfels of |Ĥ - H(ξ(ṡ))|
  double mean = 0;  ///< mean over the surfels of |Ĥ - H(ξ(ṡ))|
  double mean_abs_truth = 0;  ///< mean over the surfels of |H(ξ(ṡ))| (mean / mean_abs_truth: the relative error)
};
/// |Ĥ - H(ξ(ṡ))| over the surfels, against the true surface `shape`; writes H(ξ(ṡ)) and the
/// error to `truth` and `error` when given.
Mean_curvature_error mean_curvature_error(const Digital_surface& surface, const Implicit_shape& shape,
                                          Mean_curvature_map H, std::optional<Mean_curvature_map> truth = {},
                                          std::optional<Mean_curvature_map> error = {});

}  // namespace dlap

#endif
