// Tutorial 7: geodesic distances on a digital surface, two ways (METHOD §5, §8).
//
// On the digitized unit sphere, from the surfel nearest the north pole:
//  - CGAL's heat method (Crane, Weischedel, Wardetzky 2013) on Γ, the triangulated centroids;
//  - heat diffusion with L_h, turned into distances by Varadhan's formula d² = lim_{T→0} -4T log u_T.
// Both are compared with the exact great-circle distance. The heat method only uses the
// direction of ∇u; Varadhan's formula needs the heat kernel's tail, so it is the rougher one.
//
//   usage: geodesics_vs_diffusion   (no data needed)
#include <dlap/surface/digital_surface.h>
#include <dlap/volume/digitization.h>
#include <dlap/surface/dual_triangulation.h>
#include <dlap/applications/geodesics.h>
#include <dlap/applications/heat_diffusion.h>
#include <dlap/operators/heat_laplacian.h>
#include <dlap/shapes/implicit_shapes.h>
#include <dlap/estimation/normal_estimation.h>
#include <dlap/surface/surface_functions.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  const double h = 0.05;
  const dlap::Sphere_shape sphere;
  dlap::Digital_surface surface(dlap::gauss_digitize(sphere, h));
  dlap::estimate_normals(surface, dlap::Normal_estimator::ii);

  // Γ rather than the staircase, whose shortest paths are 11-15% too long (doc/e4.md). Vertex i of
  // Γ is the centroid of surfel i: both methods give one distance per surfel.
  const dlap::Surface_mesh gamma = dlap::make_dual_triangulation(surface);
  const dlap::Vertex_index source = dlap::nearest_vertex(gamma, dlap::Point_3(0, 0, 1));
  const Eigen::Index n = Eigen::Index(surface.number_of_surfels()), s = Eigen::Index(std::size_t(source));
  const Eigen::MatrixXd x = dlap::centroid_coordinates(surface);
  std::vector<double> truth(std::size_t(n), 0.0);
  for (Eigen::Index i = 0; i < n; ++i) truth[std::size_t(i)] = dlap::great_circle_distance(x.row(i), x.row(s));

  //! [geodesics]
  // One heat step, the normalised gradient, then a Poisson problem, all with Γ's cotangent
  // operators (the direct mode; Heat_method_distances keeps the factorizations for more sources).
  std::vector<double> heat_method(gamma.number_of_vertices());  // entry i for vertex i
  dlap::heat_method_distances(gamma, source, CGAL::make_property_map(heat_method));
  //! [geodesics]

  //! [diffusion]
  // L_h with a narrow kernel, t = 0.1 L h (L = 3V/A = 1 for the unit sphere); a unit heat at the source diffused to T = 0.2 by 40
  // implicit Euler steps (matrix-free CG). T ≫ t: L_h damps the source's spike only as exp(-T/t).
  const dlap::Heat_laplacian L(surface, dlap::parameters::t_coefficient(0.1).alpha(1.0));
  const double T = 0.2;
  const int steps = 40;
  const dlap::Heat_diffusion diffusion(L, T / steps, 1e-8);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  u[s] = 1.0 / L.measures()[s];
  u = diffusion.steps(u, steps);
  // Varadhan: u_T ≈ exp(-d²/4T) / (4πT); dividing by u_T(source) cancels the constant factor.
  std::vector<double> varadhan(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    varadhan[std::size_t(i)] = std::sqrt(std::max(0.0, 4 * T * std::log(u[s] / u[i])));
  //! [diffusion]

  // Relative errors where the great-circle distance is at least 0.5 (10 h).
  const dlap::Distance_error a = dlap::compare_distances(heat_method, truth, 0.5);
  const dlap::Distance_error b = dlap::compare_distances(varadhan, truth, 0.5);
  std::printf("unit sphere at h = %.2f: %ld surfels; relative error against the great circle where d >= 0.5:\n"
              "  CGAL heat method on Γ:               mean %5.2f%%, max %5.2f%%\n"
              "  L_h diffusion to T = %.1f + Varadhan: mean %5.2f%%, max %5.2f%%  (t = %.3f; heat drift %.0e)\n",
              h, long(n), 100 * a.mean_relative, 100 * a.max_relative, T, 100 * b.mean_relative, 100 * b.max_relative,
              L.t(), diffusion.heat(u) - 1);
  // Measured: 2.63% / 4.01% (heat method), 3.79% / 17.2% (Varadhan, the largest at the antipode).
  const bool ok = a.mean_relative < 0.035 && a.max_relative < 0.05 && b.mean_relative < 0.05 && b.max_relative < 0.22 &&
                  std::abs(diffusion.heat(u) - 1) < 1e-8;
  std::printf("%s\n", ok ? "ok" : "FAILED: a distance is off");
  return ok ? 0 : 1;
}
