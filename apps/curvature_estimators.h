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

/// Writes Ĥ to `H`. `surface` holds the orienting normals ("f:normal"), the measures ("f:mu")
/// and, for ii, Ĥ_II ("f:ii_mean_curvature"). Returns what the estimator used (t, radius...).
nlohmann::json estimate_mean_curvature(const std::string& estimator, Surface_mesh& surface, const Binary_volume<>& volume,
                                       double h, const Curvature_parameters& parameters, const Progress& progress,
                                       Curvature_map H);

struct Curvature_error {
  double linf = 0, mean = 0;
};
/// |Ĥ - H(ξ(ṡ))| over the surfels; with `store`, also face properties "f:truth" and "f:error".
Curvature_error curvature_error(Surface_mesh& surface, const Implicit_shape& shape, Curvature_map H, bool store);

}  // namespace dlap::cli

#endif
