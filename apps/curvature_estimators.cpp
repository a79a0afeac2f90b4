#include "curvature_estimators.h"

#include "dlap/support/scale_rules.h"

namespace dlap::cli {

void add_curvature_options(CLI::App& command, Curvature_flags& f) {
  Mean_curvature_parameters& p = f.numbers;
  auto* alpha = command.add_option("--alpha", p.alpha, "lh: exponent alpha of t = c L^(2-alpha) h^alpha (default 1/3)")->group("Estimator");
  auto* c = command.add_option("--c", p.c, "lh: coefficient c of t = c L^(2-alpha) h^alpha (default 0.3)")->group("Estimator");
  add_length_option(command, f.t, "lh: heat kernel time t, a length squared (instead of c and alpha)", "Estimator")
      ->excludes(alpha)->excludes(c);
  command.add_option("--radius-k", p.radius_k, "II radius R = K L^(2/3) h^(1/3) of the normals and of ii (default K = 1.5 for the normals, 2 for ii)")
      ->group("Estimator");
  add_length_option(command, f.radius, "jet, cnc, icnc, rloc: neighbourhood radius (default L^(2/3) h^(1/3))", "Estimator");
}

void Curvature_flags::check(const std::string& estimator) const {
  t.check();
  radius.check();
  check_mean_curvature_parameters(estimator, numbers);
}

Mean_curvature_parameters Curvature_flags::resolve(double h, double L) const {
  Mean_curvature_parameters p = numbers;
  p.t = t.value(h);
  p.radius = radius.value(h);
  p.length_scale = L;
  return p;
}

}  // namespace dlap::cli
