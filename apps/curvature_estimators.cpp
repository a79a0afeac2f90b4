#include "curvature_estimators.h"

#include <algorithm>
#include <cmath>

#include "dlap/estimation/corrected_curvature.h"
#include "dlap/surface/surface_functions.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/support/errors.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/applications/mean_curvature.h"
#include "dlap/estimation/jet_curvature.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/operators/rloc_laplacian.h"

namespace dlap::cli {
namespace {

struct Estimator_entry {
  const char* name;
  const char* help;
};

const std::vector<Estimator_entry>& entries() {
  static const std::vector<Estimator_entry> list = {
      {"lh", "-1/2 n̂ · L_h x, L_h applied to the centroid coordinates (METHOD §7)"},
      {"ii", "Integral Invariants, from the volume of the ball of radius R (METHOD §3)"},
      {"jet", "jet fitting (CGAL Monge_via_jet_fitting, degree 2) on the centroids within R = h^(1/3)"},
      {"rloc", "-1/2 n̂ · L_R-LOC x on Γ (hat radius r = h^(1/3))"},
      {"cnc", "corrected normal current, constant II normals per surfel, ball R = h^(1/3)"},
      {"icnc", "corrected normal current, II normals interpolated from the pointels, ball R = h^(1/3)"},
  };
  return list;
}

Named_parameters radius_parameters(const Curvature_parameters& p) {
  return p.radius ? parameters::radius(*p.radius) : Named_parameters();
}

void check_positive(const std::optional<double>& v, const std::string& flag) {
  if (v && !(*v > 0 && std::isfinite(*v))) throw Input_error(flag + " must be a positive finite number");
}

}  // namespace

const std::vector<std::string>& curvature_estimator_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const auto& e : entries()) list.push_back(e.name);
    return list;
  }();
  return names;
}

std::string curvature_estimator_help() {
  std::string text;
  for (const auto& e : entries()) text += std::string("\n  ") + e.name + ": " + e.help;
  return text;
}

void add_curvature_options(CLI::App& command, Curvature_parameters& p) {
  auto* alpha = command.add_option("--alpha", p.alpha, "lh: exponent of t = c h^alpha (default 1/3)")->group("Estimator");
  auto* c = command.add_option("--c", p.c, "lh: coefficient of t = c h^alpha (default 0.5; best c grows like ρ^(3/2), ρ the smallest radius of curvature)")->group("Estimator");
  command.add_option("--t", p.t, "lh: absolute heat kernel time t")->excludes(alpha)->excludes(c)->group("Estimator");
  command.add_option("--radius-k", p.radius_k, "II radius R = K h^(1/3) of the normals and of ii (default K = 2)")
      ->group("Estimator");
  command.add_option("--radius", p.radius, "jet, cnc, icnc, rloc: neighbourhood radius (default h^(1/3))")
      ->group("Estimator");
}

void check_curvature_parameters(const std::string& estimator, const Curvature_parameters& p) {
  const auto& names = curvature_estimator_names();
  if (std::find(names.begin(), names.end(), estimator) == names.end())
    throw Input_error("unknown curvature estimator '" + estimator + "'");
  check_positive(p.t, "--t");
  check_positive(p.c, "--c");
  check_positive(p.alpha, "--alpha");
  check_positive(p.radius_k, "--radius-k");
  check_positive(p.radius, "--radius");
}

nlohmann::json estimate_mean_curvature(const std::string& estimator, const Digital_surface& surface,
                                       const Curvature_parameters& p, Curvature_map H) {
  nlohmann::json info = nlohmann::json::object();
  if (estimator == "lh") {
    // Curvature needs a wider kernel than Δ_S u (heat_mean_curvature_time: c = 0.5 by default).
    Named_parameters np;
    if (p.t) np = np.t(*p.t);
    if (p.c) np = np.t_coefficient(*p.c);
    if (p.alpha) np = np.alpha(*p.alpha);
    info["t"] = estimate_heat_laplacian_mean_curvature(surface, H, np);
  } else if (estimator == "jet") {
    const Jet_curvature_summary s = estimate_jet_mean_curvatures(surface, H, radius_parameters(p));
    info = {{"radius", s.radius}, {"min_neighbors", s.min_neighbors}, {"max_neighbors", s.max_neighbors},
            {"widened", s.widened}, {"failures", s.failures}};
  } else if (estimator == "cnc" || estimator == "icnc") {
    const Corrected_curvature_summary s = estimate_corrected_mean_curvatures(
        surface, H, estimator == "cnc" ? Corrected_normal_field::constant : Corrected_normal_field::interpolated,
        radius_parameters(p));
    info = {{"radius", s.radius}};
  } else if (estimator == "rloc") {
    const double r = p.radius ? *p.radius : rloc_radius(surface.h());
    const Rloc_laplacian L(make_dual_triangulation(surface), dlap::parameters::radius(r));
    mean_curvature_from_laplacian_of_embedding(surface, L.apply(centroid_coordinates(surface)), H);
    info = {{"r", r}};
  } else if (estimator == "ii") {
    const auto ii = surface.mesh().property_map<Face_index, double>(ii_mean_curvature_property);
    if (!ii.second) throw Error("curvature: Ĥ_II is missing");
    for (Face_index f : surface.mesh().faces()) H[f] = ii.first[f];
  }
  return info;
}

Curvature_error curvature_error(Digital_surface& surface, const Implicit_shape& shape, Curvature_map H, bool store) {
  const auto centroids = surface.centroid_map();
  Curvature_map truth, error;
  if (store) {
    truth = surface.mesh().add_property_map<Face_index, double>("f:truth").first;
    error = surface.mesh().add_property_map<Face_index, double>("f:error").first;
  }
  Curvature_error e;
  for (Face_index f : surface.mesh().faces()) {
    const Point_3& c = centroids[f];
    const double true_h = shape.mean_curvature(shape.project(Eigen::Vector3d(c.x(), c.y(), c.z())));
    const double d = std::abs(H[f] - true_h);
    e.linf = std::max(e.linf, d);
    e.mean += d;
    if (store) truth[f] = true_h, error[f] = d;
  }
  e.mean /= double(std::max<std::size_t>(1, surface.number_of_surfels()));
  return e;
}

}  // namespace dlap::cli
