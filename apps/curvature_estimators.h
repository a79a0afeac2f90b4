// The command-line flags of the mean-curvature estimators (dlap curvature; the registry itself
// is the library's, dlap/estimation/mean_curvature_estimators.h).
#ifndef DLAP_APPS_CURVATURE_ESTIMATORS_H
#define DLAP_APPS_CURVATURE_ESTIMATORS_H

#include <CLI/CLI.hpp>

#include "dlap/estimation/mean_curvature_estimators.h"

namespace dlap::cli {

void add_curvature_options(CLI::App& command, Mean_curvature_parameters& parameters);

}  // namespace dlap::cli

#endif
