// The command-line flags of the mean-curvature estimators (dlap curvature; the registry itself
// is the library's, dlap/estimation/mean_curvature_estimators.h).
#ifndef DLAP_APPS_CURVATURE_ESTIMATORS_H
#define DLAP_APPS_CURVATURE_ESTIMATORS_H

#include <CLI/CLI.hpp>

#include "dlap/estimation/mean_curvature_estimators.h"
#include "inputs.h"

namespace dlap::cli {

/// The estimators' flags as given: lengths stay text until the grid step is known.
struct Curvature_flags {
  Heat_kernel_flags kernel;  // lh: --t, --c, --alpha
  std::optional<double> radius_k;
  Length_flag radius{"--radius", 1};
  /// Throws Input_error for a bad value, before any heavy work.
  void check(const std::string& estimator) const;
  /// The parameters at grid step h with the length scale L.
  Mean_curvature_parameters resolve(double h, double L) const;
};

void add_curvature_options(CLI::App& command, Curvature_flags& flags);

}  // namespace dlap::cli

#endif
