// The mean-curvature estimators of `dlap curvature` and `dlap study curvature` (E3), chosen
// by name, with their command-line parameters.
#ifndef DLAP_APPS_CURVATURE_ESTIMATORS_H
#define DLAP_APPS_CURVATURE_ESTIMATORS_H

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dlap/volume/binary_volume.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/support/kernel.h"
#include "dlap/surface/digital_surface.h"
#include "inputs.h"

namespace dlap::cli {

struct Curvature_parameters {
  std::optional<double> t, c, alpha;  ///< lh: t, or t = c h^alpha (defaults c = 0.5, alpha = 1/3)
  std::optional<double> radius_k;     ///< II radius R = K h^(1/3) (default K = 2)
  std::optional<double> radius;       ///< jet, cnc, icnc and rloc radius (defaults: see --help)
};

const std::vector<std::string>& curvature_estimator_names();
std::string curvature_estimator_help();
void add_curvature_options(CLI::App& command, Curvature_parameters& parameters);
/// Throws Input_error for parameters that cannot be used (before any heavy work).
void check_curvature_parameters(const std::string& estimator, const Curvature_parameters& parameters);

using Curvature_map = Surface_mesh::Property_map<Face_index, double>;

/// The face property of the output meshes that holds Ĥ_II (it comes with the II normals).
inline constexpr const char* ii_mean_curvature_property = "f:ii_mean_curvature";

/// Writes Ĥ to `H`. `surface` holds the orienting normals and the measures (estimate_normals)
/// and, for ii, Ĥ_II (ii_mean_curvature_property). Returns what the estimator used (t, radius...).
nlohmann::json estimate_mean_curvature(const std::string& estimator, const Digital_surface& surface,
                                       const Curvature_parameters& parameters, Curvature_map H);

struct Curvature_error {
  double linf = 0, mean = 0;
};
/// |Ĥ - H(ξ(ṡ))| over the surfels; with `store`, also face properties "f:truth" and "f:error".
Curvature_error curvature_error(Digital_surface& surface, const Implicit_shape& shape, Curvature_map H, bool store);

}  // namespace dlap::cli

#endif
