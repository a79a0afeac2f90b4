// Jet-fitting curvatures (METHOD §7) on surfel centroids: CGAL's Monge_via_jet_fitting, kept in
// this translation unit because its headers (and CGAL's SVD traits) are slow to compile.
#include "dlap/estimation/jet_curvature.h"

#include <CGAL/Monge_via_jet_fitting.h>
#include "dlap/support/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "dlap/support/errors.h"
#include "dlap/internal/cell_grid.h"

namespace dlap {

double jet_radius(double h, const Named_parameters& np) {
  if (!(h > 0) || !std::isfinite(h)) throw Input_error("jet fitting: the grid step h must be a positive finite number");
  const double k = np.radius_k_or(Scale_rule_defaults::radius_k);
  if (!np.radius_value() && (!(k > 0) || !std::isfinite(k)))
    throw Input_error("jet fitting: radius_k must be a positive finite number");
  const double R = radius_or_rule(np, h, Scale_rule_defaults::radius_k);
  if (!(R > 0) || !std::isfinite(R)) throw Input_error("jet fitting: the radius must be a positive finite number");
  return R;
}

namespace {

struct Jet_result {
  double k1 = 0, k2 = 0;
  Vector_3 d1{0, 0, 0}, d2{0, 0, 0};
  std::size_t used = 0;
  bool widened = false, failed = false;
};

Jet_curvature_summary fit_all(const Digital_surface& surface, const Named_parameters& np,
                              const Jet_fitting_options& options, std::vector<Jet_result>& results) {
  const auto centroids = surface.centroid_map();
  const std::size_t n = surface.number_of_surfels();
  if (n == 0) throw Input_error("jet fitting: the digital surface is empty");
  const auto normals = surface.normal_map();
  const double h = surface.sampling_step();
  if (options.degree < 1 || options.degree > 4 || options.monge_degree < 2 || options.monge_degree > options.degree)
    throw Input_error("jet fitting: the degrees must satisfy 2 <= monge_degree <= degree <= 4");
  const Named_parameters scaled = with_length_scale_of(surface, np);
  const double R = jet_radius(h, scaled);  // the largest: with local scales each surfel has its own, below it
  std::vector<double> radius(n, R);
  if (has_local_radii(scaled))
    for (std::size_t i = 0; i < n; ++i) radius[i] = radius_or_rule_at(scaled, h, Scale_rule_defaults::radius_k, i);
  const int cap = np.neighbors_or(0);
  const std::size_t coefficients = std::size_t((options.degree + 1) * (options.degree + 2) / 2);
  if (cap != 0 && std::size_t(cap) < coefficients)
    throw Input_error("jet fitting: neighbors must be 0 (no cap) or at least " + std::to_string(coefficients) +
                      " for a jet of degree " + std::to_string(options.degree));
  // Wanted at least: twice the number of unknowns, so that the fit is overdetermined.
  const std::size_t wanted = 2 * coefficients;

  std::vector<Point_3> points(n);
  for (std::size_t i = 0; i < n; ++i) points[i] = centroids[Face_index(Surface_mesh::size_type(i))];
  auto cell_of = [R](const Point_3& p) {
    return internal::Cell_grid::Cell{long(std::floor(p.x() / R)), long(std::floor(p.y() / R)), long(std::floor(p.z() / R))};
  };
  const internal::Cell_grid grid(n, [&](std::size_t i) { return cell_of(points[i]); });

  results.assign(n, Jet_result{});
  using Fitting = CGAL::Monge_via_jet_fitting<Kernel>;
  auto fit_range = [&](std::size_t first, std::size_t last) {
    std::vector<std::pair<double, std::size_t>> candidates, others;
    std::vector<Point_3> fit_points;
    for (std::size_t i = first; i < last; ++i) {
      const Point_3& p = points[i];
      // The centroids within the surfel's radius, and (only if they are too few) the others of
      // the 27 cells.
      candidates.clear();
      others.clear();
      const double r2 = radius[i] * radius[i];
      grid.for_each_around(cell_of(p), [&](std::size_t j) {
        if (j == i) return;
        const double d2 = CGAL::squared_distance(p, points[j]);
        (d2 <= r2 ? candidates : others).emplace_back(d2, j);
      });
      Jet_result& r = results[i];
      std::size_t take = candidates.size();
      if (take + 1 < wanted) {
        r.widened = true;
        std::sort(others.begin(), others.end());
        candidates.insert(candidates.end(), others.begin(), others.begin() + std::ptrdiff_t(std::min(others.size(), wanted - 1 - take)));
        take = candidates.size();
      }
      // Sorted by (distance, index) only when the nearest are to be kept: the grid's order is
      // already deterministic.
      if (cap > 0 && take + 1 > std::size_t(cap)) {
        std::nth_element(candidates.begin(), candidates.begin() + (cap - 1), candidates.end());
        take = std::size_t(cap) - 1;
      }
      if (take + 1 < coefficients) {
        r.failed = true;
        continue;
      }
      fit_points.clear();
      fit_points.push_back(p);  // CGAL takes the first point as the origin of the fit
      for (std::size_t k = 0; k < take; ++k) fit_points.push_back(points[candidates[k].second]);
      r.used = fit_points.size();
      Fitting fitting;
      Fitting::Monge_form monge = fitting(fit_points.begin(), fit_points.end(), std::size_t(options.degree),
                                          std::size_t(options.monge_degree));
      const Vector_3 nf = get(normals, Face_index(Surface_mesh::size_type(i)));
      monge.comply_wrt_given_normal(nf);
      const double kmax = monge.principal_curvatures(0), kmin = monge.principal_curvatures(1);
      if (!std::isfinite(kmax) || !std::isfinite(kmin)) {
        r.failed = true;
        continue;
      }
      // CGAL's curvatures are those of the height over the tangent plane along n̂: a sphere with
      // outward n̂ bends away from n̂ (negative). METHOD's are the opposites, and -kmax <= -kmin.
      r.k1 = -kmax;
      r.k2 = -kmin;
      r.d1 = monge.maximal_principal_direction();
      r.d2 = monge.minimal_principal_direction();
    }
  };
  if (np.parallel_or(true))
    internal::parallel_for_ranges(n, 64, [&](std::size_t range_begin, std::size_t range_end) { fit_range(range_begin, range_end); });
  else
    fit_range(0, n);

  Jet_curvature_summary summary;
  summary.radius = R;
  summary.min_neighbors = n;
  for (const Jet_result& r : results) {
    if (r.failed) {
      ++summary.failures;
      continue;
    }
    summary.widened += r.widened ? 1 : 0;
    summary.min_neighbors = std::min(summary.min_neighbors, r.used);
    summary.max_neighbors = std::max(summary.max_neighbors, r.used);
  }
  if (summary.failures == n) summary.min_neighbors = 0;
  return summary;
}

}  // namespace

Jet_curvature_summary estimate_jet_mean_curvatures(const Digital_surface& surface,
                                                   Surface_mesh::Property_map<Face_index, double> mean_curvatures,
                                                   const Named_parameters& np, const Jet_fitting_options& options) {
  if (!mean_curvatures) throw Input_error("jet fitting: the output map is not valid");
  std::vector<Jet_result> results;
  const Jet_curvature_summary summary = fit_all(surface, np, options, results);
  for (std::size_t i = 0; i < results.size(); ++i)
    mean_curvatures[Face_index(Surface_mesh::size_type(i))] = 0.5 * (results[i].k1 + results[i].k2);
  return summary;
}

Jet_curvature_summary estimate_jet_principal_curvatures(const Digital_surface& surface,
                                                        Surface_mesh::Property_map<Face_index, double> k1,
                                                        Surface_mesh::Property_map<Face_index, double> k2,
                                                        Surface_mesh::Property_map<Face_index, Vector_3> d1,
                                                        Surface_mesh::Property_map<Face_index, Vector_3> d2,
                                                        const Named_parameters& np, const Jet_fitting_options& options) {
  if (!k1 || !k2 || !d1 || !d2) throw Input_error("jet fitting: an output map is not valid");
  std::vector<Jet_result> results;
  const Jet_curvature_summary summary = fit_all(surface, np, options, results);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Face_index f(static_cast<Surface_mesh::size_type>(i));
    k1[f] = results[i].k1;
    k2[f] = results[i].k2;
    d1[f] = results[i].d1;
    d2[f] = results[i].d2;
  }
  return summary;
}

}  // namespace dlap
