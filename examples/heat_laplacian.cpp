// Tutorial 3: the heat-kernel Laplace–Beltrami operator L_h (METHOD §5).
//
// Digitize the unit sphere, estimate II normals and the surfel measures μ, build L_h with
// t = 0.1 h^(1/3), apply it to u = z extended by u(ξ(ṡ)) and compare with Δ_S z = -2z.
//
//   usage: heat_laplacian   (no data needed)
#include <dlap/surface/digital_surface.h>
#include <dlap/volume/digitization.h>
#include <dlap/operators/heat_laplacian.h>
#include <dlap/estimation/normal_estimation.h>
#include <dlap/surface/surface_functions.h>

#include <iostream>

int main() {
  const double h = 0.05;
  const dlap::Sphere_shape sphere;  // F = |p|^2 - 1

  // 1. The digital surface ∂_h M: face i is surfel i.
  dlap::Digital_surface surface(dlap::gauss_digitize(sphere, h));

  //! [normals]
  // 2. II normals (R = 1.5 L^(2/3) h^(1/3)) and μ(s) = h^2 |n̂ · n_s|, kept in the surface.
  const dlap::Normals_info normals = dlap::estimate_normals(surface, dlap::Normal_estimator::ii);
  const double area = normals.area;
  //! [normals]

  //! [heat_laplacian]
  // 3. L_h with t = c L^(2-alpha) h^alpha, L = 3V/A (about 1 here); c = 0.1 (default 0.3), alpha = 1/3.
  const dlap::Heat_laplacian L(surface, dlap::parameters::t_coefficient(0.1).alpha(1.0 / 3.0));

  // 4. f = z(ξ(ṡ)) (tube extension), L_h f (exact fast evaluation), truth Δ_S z = -2z at ξ(ṡ).
  const auto z = dlap::make_ambient_function("z");
  const Eigen::VectorXd f = dlap::tube_extension(surface, sphere, *z);
  const Eigen::VectorXd lh = L.apply(f);
  //! [heat_laplacian]
  const Eigen::VectorXd truth = dlap::true_laplace_beltrami(surface, sphere, *z);
  const double linf = (lh - truth).cwiseAbs().maxCoeff();

  std::cout << "unit sphere at h = " << h << ": " << L.size() << " surfels, area " << area << " (4π = 12.566)\n"
            << "L_h with t = " << L.t() << ": l∞ error of L_h z against -2z: " << linf << "\n";
  return linf < 0.2 ? 0 : 1;
}
