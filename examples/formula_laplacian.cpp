// Tutorial 5: L_h on a shape given by a formula, checked against the exact Laplace–Beltrami value.
//
// A bumpy sphere typed as a muParser formula is digitized at two steps h; L_h (METHOD §5) is
// applied to an ambient function u restricted to the surface and compared with Δ_S u, which
// METHOD §4 computes from the formula's derivatives. The cotangent Laplacian on Γ (the centroids
// of the staircase, triangulated) gets the same values: its error grows as h decreases.
//
//   usage: formula_laplacian   (no data needed)
#include <dlap/operators/classical_laplacians.h>
#include <dlap/surface/digital_surface.h>
#include <dlap/volume/digitization.h>
#include <dlap/surface/dual_triangulation.h>
#include <dlap/operators/heat_laplacian.h>
#include <dlap/estimation/normal_estimation.h>
#include <dlap/surface/surface_functions.h>

#include <cstdio>

int main() {
  //! [formula_shape]
  // F < 0 inside. The bounding box is found by sampling F; the normal, the mean curvature and
  // the closest point ξ needed by the ground truth come from numerical derivatives of F.
  const dlap::Formula_shape shape("x^2 + y^2 + z^2 - 1 + 0.1*sin(3*x)*sin(3*y)");
  const auto u = dlap::make_ambient_function("x*y + z^2");  // u: any formula in x, y, z
  //! [formula_shape]

  double linf[2] = {0, 0}, mean = 0, cot_linf = 0;
  for (int k = 0; k < 2; ++k) {
    const double h = k == 0 ? 0.1 : 0.05;
    dlap::Digital_surface surface(dlap::gauss_digitize(shape, h));
    dlap::estimate_normals(surface, dlap::Normal_estimator::ii);
    // t = 0.1 L h (L = 3V/A, about 1 here): the kernel's bias, which grows with t and with the bumps' curvature, shrinks with h.
    const dlap::Heat_laplacian L(surface, dlap::parameters::t_coefficient(0.1).alpha(1.0));

    //! [truth]
    // ũ(s) = u(ξ(ṡ)) on the surfels; the truth Δ_S u = Δu - nᵀ(Hess u) n - 2H ∇u·n at ξ(ṡ).
    const Eigen::VectorXd f = dlap::tube_extension(surface, shape, *u);
    const Eigen::VectorXd truth = dlap::true_laplace_beltrami(surface, shape, *u);
    const Eigen::VectorXd error = (L.apply(f) - truth).cwiseAbs();
    linf[k] = error.maxCoeff();
    mean = error.mean();
    //! [truth]

    //! [cotangent]
    // L_COT = D^-1 Q on Γ, whose vertex i is the centroid of surfel i: the same unknowns as L_h.
    const dlap::Surface_mesh gamma = dlap::make_dual_triangulation(surface);
    const Eigen::SparseMatrix<double> cot = dlap::cotangent_laplacian(gamma);
    cot_linf = (cot * f - truth).cwiseAbs().maxCoeff();
    //! [cotangent]

    std::printf("h = %.2f: %5zu surfels, max |Δ_S u| = %.2f; L_h (t = %.3f) error l∞ %.3f, mean %.4f;"
                " L_COT on Γ error l∞ %.1f\n",
                h, L.size(), truth.cwiseAbs().maxCoeff(), L.t(), linf[k], mean, cot_linf);
  }
  // Measured at h = 0.05: l∞ 0.49, mean 0.054 (0.91 and 0.11 at h = 0.1); L_COT: 22.
  const bool ok = linf[1] < 0.6 && mean < 0.07 && linf[1] < 0.75 * linf[0] && cot_linf > 10 * linf[1];
  std::printf("%s\n", ok ? "L_h converges; L_COT on the staircase does not" : "FAILED: L_h is off");
  return ok ? 0 : 1;
}
