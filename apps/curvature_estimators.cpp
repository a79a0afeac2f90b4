#include "curvature_estimators.h"

namespace dlap::cli {

void add_curvature_options(CLI::App& command, Curvature_flags& f) {
  add_heat_kernel_options(command, f.kernel, "--c", "lh: ", "Estimator");
  command.add_option("--radius-k", f.radius_k, "II radius R = K L^(2/3) h^(1/3) of the normals and of ii (default K = 1.5 for the normals, 2 for ii)")
      ->group("Estimator");
  add_length_option(command, f.radius, "jet, cnc, icnc, rloc: neighbourhood radius (default L^(2/3) h^(1/3))", "Estimator");
}

void Curvature_flags::check(const std::string& estimator) const {
  // resolve() parses --t and --radius (throwing for bad text); the registry checks the numbers.
  check_mean_curvature_parameters(estimator, resolve(1.0, 1.0));
}

Mean_curvature_parameters Curvature_flags::resolve(double h, double L) const {
  Mean_curvature_parameters p;
  p.length_scale = L;
  p.t = kernel.t.value(h);
  p.c = kernel.c;
  p.alpha = kernel.alpha;
  p.convolution = kernel.convolution_value();
  p.radius_k = radius_k;
  p.radius = radius.value(h);
  return p;
}

}  // namespace dlap::cli
