#include "curvature_estimators.h"

namespace dlap::cli {

void add_curvature_options(CLI::App& command, Mean_curvature_parameters& p) {
  auto* alpha = command.add_option("--alpha", p.alpha, "lh: exponent of t = c h^alpha (default 1/3)")->group("Estimator");
  auto* c = command.add_option("--c", p.c, "lh: coefficient of t = c h^alpha (default 0.5; best c grows like ρ^(3/2), ρ the smallest radius of curvature)")->group("Estimator");
  command.add_option("--t", p.t, "lh: absolute heat kernel time t")->excludes(alpha)->excludes(c)->group("Estimator");
  command.add_option("--radius-k", p.radius_k, "II radius R = K h^(1/3) of the normals and of ii (default K = 2)")
      ->group("Estimator");
  command.add_option("--radius", p.radius, "jet, cnc, icnc, rloc: neighbourhood radius (default h^(1/3))")
      ->group("Estimator");
}

}  // namespace dlap::cli
