// The mean-curvature registry (see mean_curvature_estimators.h): the one file that includes
// every estimator header.
#include "dlap/estimation/mean_curvature_estimators.h"

#include <algorithm>
#include <cmath>

#include "dlap/applications/mean_curvature.h"
#include "dlap/estimation/corrected_curvature.h"
#include "dlap/estimation/jet_curvature.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/operators/rloc_laplacian.h"
#include "dlap/operators/sheet_heat_laplacian.h"
#include "dlap/support/errors.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/surface/surface_functions.h"

namespace dlap {
namespace {

struct Estimator_entry {
  const char* name;
  const char* description;
};

const std::vector<Estimator_entry>& entries() {
  static const std::vector<Estimator_entry> list = {
      {"lh", "-1/2 n̂ · L_h x, L_h applied to the centroid coordinates (METHOD §7)"},
      {"ii", "Integral Invariants, from the volume of the ball of radius R (METHOD §3)"},
      {"jet", "jet fitting (CGAL Monge_via_jet_fitting, degree 2) on the centroids within R = L^(2/3) h^(1/3)"},
      {"rloc", "-1/2 n̂ · L_R-LOC x on Γ (hat radius r = L^(2/3) h^(1/3))"},
      {"cnc", "corrected normal current, constant II normals per surfel, ball R = L^(2/3) h^(1/3)"},
      {"icnc", "corrected normal current, II normals interpolated from the pointels, ball R = L^(2/3) h^(1/3)"},
  };
  return list;
}

// L: the given one, else the surface's own.
double length_scale(const Digital_surface& surface, const Mean_curvature_parameters& p) {
  return p.length_scale ? *p.length_scale : surface.length_scale();
}

// With the surface's curvature radii (local scales), which the II pass of ii would not take by
// itself (estimate_ii_normals reads only those it is given); the feature radii for the corrected
// curvatures (with_feature_scales_of).
Named_parameters scale_parameters(const Digital_surface& surface, const Mean_curvature_parameters& p, bool feature = false) {
  const auto& radii = feature && surface.feature_radii() ? surface.feature_radii() : surface.curvature_radii();
  return parameters::length_scale(length_scale(surface, p)).curvature_radii(radii);
}

Named_parameters radius_parameters(const Digital_surface& surface, const Mean_curvature_parameters& p, bool feature = false) {
  const Named_parameters np = scale_parameters(surface, p, feature);
  return p.radius ? np.radius(*p.radius) : np;
}

void check_positive(const std::optional<double>& v, const std::string& name) {
  if (v && !(*v > 0 && std::isfinite(*v))) throw Input_error(name + " must be a positive finite number");
}

// Ĥ = -1/2 n̂ · L_h^sheet x at the surfels of coherence below sheet_kernel_coherence.
Report sheet_kernel_estimate(const Digital_surface& surface, double t, const Eigen::VectorXd& coherence,
                             Mean_curvature_map H) {
  std::vector<std::size_t> rows;
  for (Eigen::Index i = 0; i < coherence.size(); ++i)
    if (coherence[i] < sheet_kernel_coherence) rows.push_back(std::size_t(i));
  Sheet_rows_summary s;
  const Eigen::MatrixXd lx = sheet_restricted_heat_laplacian_rows(surface, t, rows, centroid_coordinates(surface), {}, &s);
  const auto normals = surface.normal_map();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Vector_3& n = normals[Digital_surface::face(rows[k])];
    const Eigen::Index r = Eigen::Index(k);
    H[Digital_surface::face(rows[k])] = -0.5 * (n.x() * lx(r, 0) + n.y() * lx(r, 1) + n.z() * lx(r, 2));
  }
  return Report()
      .set("sheet_kernel_surfels", rows.size())
      .set("sheet_kernel_reach", s.reach)
      .set("sheet_kernel_least_reached", s.least_reached)
      .set("sheet_kernel_most_reached", s.most_reached);
}

Report heat_laplacian_estimate(const Digital_surface& surface, const Mean_curvature_parameters& p,
                               Mean_curvature_map H) {
  Named_parameters np = scale_parameters(surface, p);
  if (p.t) np = np.t(*p.t);
  if (p.c) np = np.t_coefficient(*p.c);
  if (p.alpha) np = np.alpha(*p.alpha);
  if (p.convolution) np = np.heat_kernel_evaluation(*p.convolution);
  const Heat_laplacian L(surface, np);
  // The coherence check adds the three normal coordinates to lh's product: by default when the
  // cost model expects them to take at most kernel_coherence_budget_seconds.
  const Heat_laplacian_plan alone = L.plan(3), checked = L.plan(6);
  const double extra = checked.seconds() - alone.seconds();
  const bool sheet = p.sheet_kernel.value_or(false);
  if (sheet && p.kernel_coherence == false)
    throw Input_error("lh: the sheet kernel is summed where the kernel's coherence is low: it cannot be left unmeasured");
  const bool coherence = sheet || p.kernel_coherence.value_or(extra <= kernel_coherence_budget_seconds);
  Report report = Report().set("t", L.t()).merge((coherence ? checked : alone).report());
  report.set("kernel_coherence_checked", coherence).set("kernel_coherence_estimated_seconds", extra);
  if (!coherence) {
    estimate_heat_laplacian_mean_curvature(surface, L, H);
    return report;
  }
  const Eigen::MatrixXd normals = estimated_normal_coordinates(surface);
  Eigen::MatrixXd f(normals.rows(), 6);
  f << centroid_coordinates(surface), normals;
  Eigen::VectorXd row_sums;
  const Eigen::MatrixXd lf = L.apply(f, row_sums);
  mean_curvature_from_laplacian_of_embedding(surface, Eigen::MatrixXd(lf.leftCols(3)), H);
  const Eigen::VectorXd c = kernel_coherence_from(normals, lf.rightCols(3), row_sums, L.normalization());
  std::size_t incoherent = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i) incoherent += c[i] < least_kernel_coherence;
  if (p.kernel_coherence_map)
    for (Face_index face : surface.mesh().faces()) (*p.kernel_coherence_map)[face] = c[Eigen::Index(std::size_t(face))];
  report.set("incoherent_kernel_surfels", incoherent).set("min_kernel_coherence", c.size() ? c.minCoeff() : 1.0);
  report.set("sheet_kernel", sheet);
  if (sheet) report.merge(sheet_kernel_estimate(surface, L.t(), c, H));
  return report;
}

Report jet_estimate(const Digital_surface& surface, const Mean_curvature_parameters& p, Mean_curvature_map H) {
  const Jet_curvature_summary s = estimate_jet_mean_curvatures(surface, H, radius_parameters(surface, p));
  return Report()
      .set("radius", s.radius)
      .set("min_neighbors", s.min_neighbors)
      .set("max_neighbors", s.max_neighbors)
      .set("widened", s.widened)
      .set("failures", s.failures);
}

Report rloc_estimate(const Digital_surface& surface, const Mean_curvature_parameters& p, Mean_curvature_map H) {
  const double r = p.radius ? *p.radius : rloc_radius(surface.sampling_step(), length_scale(surface, p));
  const Rloc_laplacian L(make_dual_triangulation(surface), parameters::radius(r));
  mean_curvature_from_laplacian_of_embedding(surface, L.apply(centroid_coordinates(surface)), H);
  return Report().set("r", r);
}

Report ii_estimate(const Digital_surface& surface, const Mean_curvature_parameters& p, Mean_curvature_map H) {
  if (p.ii_mean_curvature) {
    for (Face_index f : surface.mesh().faces()) H[f] = (*p.ii_mean_curvature)[f];
    return {};
  }
  // The II pass gives the normals with Ĥ_II; the normals are dropped (the surface keeps its own).
  std::vector<Vector_3> normals(surface.number_of_surfels());
  // Ĥ_II's own ball, K = 2 by default (the normals' pass uses 1.5).
  const II_summary s = estimate_ii_normals(surface, CGAL::make_property_map(normals), H,
                                           scale_parameters(surface, p).radius_k(p.radius_k ? *p.radius_k : Scale_rule_defaults::ii_radius_k));
  return Report().set("radius", s.radius).set("fallbacks", s.fallbacks);
}

}  // namespace

const std::vector<std::string>& mean_curvature_estimator_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const auto& e : entries()) list.push_back(e.name);
    return list;
  }();
  return names;
}

std::string mean_curvature_estimator_description(const std::string& name) {
  for (const auto& e : entries())
    if (name == e.name) return e.description;
  return {};
}

void check_mean_curvature_parameters(const std::string& estimator, const Mean_curvature_parameters& p) {
  const auto& names = mean_curvature_estimator_names();
  if (std::find(names.begin(), names.end(), estimator) == names.end())
    throw Input_error("unknown curvature estimator '" + estimator + "'");
  check_positive(p.length_scale, "the length scale L");
  check_positive(p.t, "--t");
  check_positive(p.c, "--c");
  check_positive(p.alpha, "--alpha");
  check_positive(p.radius_k, "--radius-k");
  check_positive(p.radius, "--radius");
}

Report estimate_mean_curvature(const std::string& estimator, const Digital_surface& surface,
                               const Mean_curvature_parameters& p, Mean_curvature_map H) {
  check_mean_curvature_parameters(estimator, p);
  if (estimator == "lh") return heat_laplacian_estimate(surface, p, H);
  if (estimator == "jet") return jet_estimate(surface, p, H);
  if (estimator == "rloc") return rloc_estimate(surface, p, H);
  if (estimator == "ii") return ii_estimate(surface, p, H);
  const Corrected_normal_field field =
      estimator == "cnc" ? Corrected_normal_field::constant : Corrected_normal_field::interpolated;
  const Corrected_curvature_summary s = estimate_corrected_mean_curvatures(surface, H, field, radius_parameters(surface, p, true));
  Report report = Report().set("radius", s.radius).set("degenerate_balls", s.degenerate).set("small_area_balls", s.small_area);
  if (s.least_radius < s.radius) report.set("least_radius", s.least_radius);  // local scales
  return report;
}

Mean_curvature_error mean_curvature_error(const Digital_surface& surface, const Implicit_shape& shape,
                                          Mean_curvature_map H, std::optional<Mean_curvature_map> truth,
                                          std::optional<Mean_curvature_map> error) {
  const auto centroids = surface.centroid_map();
  Mean_curvature_error e;
  for (Face_index f : surface.mesh().faces()) {
    const Point_3& c = centroids[f];
    const double true_h = shape.mean_curvature(shape.project(Eigen::Vector3d(c.x(), c.y(), c.z())));
    const double d = std::abs(H[f] - true_h);
    e.linf = std::max(e.linf, d);
    e.mean += d;
    e.mean_abs_truth += std::abs(true_h);
    if (truth) (*truth)[f] = true_h;
    if (error) (*error)[f] = d;
  }
  e.mean /= double(std::max<std::size_t>(1, surface.number_of_surfels()));
  e.mean_abs_truth /= double(std::max<std::size_t>(1, surface.number_of_surfels()));
  return e;
}

}  // namespace dlap
