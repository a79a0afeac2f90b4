#include "reports.h"

#include "dlap/estimation/mean_curvature_estimators.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

namespace dlap::cli {

double report_length_scale(nlohmann::json& summary, const Input_options& options, const Digital_surface& surface) {
  return report_length_scale(summary, options, surface.length_scale(), surface.sampling_step());
}

double report_length_scale(nlohmann::json& summary, const Input_options& options, double measured, double h) {
  const double L = chosen_length_scale(options, measured, h);
  summary["length_scale"] = L;
  summary["length_scale_rule"] = length_scale_rule(options);
  return L;
}

void report_heat_kernel_rule(nlohmann::json& summary, const Heat_kernel_flags& flags) {
  if (flags.t.text) return;
  summary["alpha"] = flags.alpha ? *flags.alpha : Scale_rule_defaults::alpha;
  summary["c"] = flags.c ? *flags.c : Scale_rule_defaults::t_coefficient;
}
namespace {

std::string format(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

std::string percent_of(std::size_t count, std::size_t total) {
  return format(100.0 * double(count) / double(std::max<std::size_t>(1, total))) + " %";
}

}  // namespace

double largest_extent(const Digital_surface& surface) {
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<double>::infinity(), hi[k] = -lo[k];
  for (Vertex_index v : surface.mesh().vertices()) {
    const Point_3& p = surface.mesh().point(v);
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] - lo[k]);
  return extent;
}

void print_warnings(const nlohmann::json& summary) {
  if (!summary.contains("warnings")) return;
  for (const auto& warning : summary["warnings"]) std::cerr << "dlap: warning: " << warning.get<std::string>() << std::endl;
}

void add_warning(nlohmann::json& summary, const std::string& message) {
  if (!summary.contains("warnings")) summary["warnings"] = nlohmann::json::array();
  summary["warnings"].push_back(message);
}

void report_normals(nlohmann::json& summary, const Digital_surface& surface) {
  const Normals_info& info = surface.normals_info();
  report_normal_counts(summary, info, surface.number_of_surfels());
  report_local_lengths(summary, info, surface.sampling_step(), surface.number_of_surfels());
}

void report_local_lengths(nlohmann::json& summary, const Normals_info& info, double h, std::size_t n) {
  if (info.local_scale_passes == 0) return;
  summary["local_length_scales"] = {{"least", info.least_local_length},
                                    {"median", info.median_local_length},
                                    {"largest", info.largest_local_length},
                                    {"least_voxels", info.least_local_length / h},
                                    {"median_voxels", info.median_local_length / h},
                                    {"largest_voxels", info.largest_local_length / h},
                                    {"reduced_surfels", info.reduced_local_length},
                                    {"at_smallest_surfels", info.smallest_local_length},
                                    {"passes", info.local_scale_passes}};
  if (info.smallest_local_length > 0)
    add_warning(summary, std::to_string(info.smallest_local_length) + " surfels (" + percent_of(info.smallest_local_length, n) +
                             ") have a feature radius (their radius of curvature, or the length over which their mean curvature varies) below " +
                             format(Scale_rule_defaults::local_length_smallest_steps) + " grid steps: their local length is held at " +
                             format(Scale_rule_defaults::local_length_smallest_steps) + " grid steps");
}

void report_normal_counts(nlohmann::json& summary, const Normals_info& info, std::size_t n) {
  summary["normal_fallbacks"] = info.fallbacks;
  summary["massless_surfels"] = info.massless;
  const bool ii = info.estimator == "ii";
  if (ii)
    summary["normal_repairs"] = {{"smaller_ball", info.repaired},
                                 {"oriented_by_trivial", info.oriented_by_trivial},
                                 {"trivial_normal", info.fallbacks},
                                 {"smallest_radius", info.smallest_radius}};
  if (info.repaired > 0)
    add_warning(summary, std::to_string(info.repaired) + " surfels (" + percent_of(info.repaired, n) + "): the II ball of radius " +
                             format(info.radius) + " held more than their own sheet (a part or a gap thinner than it); "
                             "their normals came from smaller balls, down to " + format(info.smallest_radius) +
                             " (face properties normal_repair = 1, normal_radius)");
  if (info.oriented_by_trivial > 0)
    add_warning(summary, std::to_string(info.oriented_by_trivial) + " surfels (" + percent_of(info.oriented_by_trivial, n) +
                             "): no II ball down to " + format(info.smallest_radius) +
                             " oriented their normal clearly; it came from the largest ball with a clear direction, turned towards the surfel's own (normal_repair = 2)");
  if (info.fallbacks > 0)
    add_warning(summary, std::to_string(info.fallbacks) + " surfels (" + percent_of(info.fallbacks, n) + ") got their trivial normal: the " +
                             info.estimator + " estimate was degenerate there (radius " + format(info.radius) +
                             (ii && info.smallest_radius < info.radius ? " down to " + format(info.smallest_radius) : std::string()) +
                             (ii ? "; normal_repair = 3)" : ")"));
  if (info.massless > 0)
    add_warning(summary, std::to_string(info.massless) + " surfels (" + percent_of(info.massless, n) +
                             ") have μ = 0 (estimated normal orthogonal to the surfel): they carry no area");
}

void add_normal_repair_properties(Digital_surface& surface) {
  const std::vector<std::uint8_t>& repairs = surface.normal_repairs();
  if (repairs.empty()) return;
  const std::vector<double>& radii = surface.normal_radii();
  Surface_mesh& mesh = surface.mesh();
  auto code = mesh.add_property_map<Face_index, double>("f:normal_repair").first;  // doubles, as every face value
  auto radius = mesh.add_property_map<Face_index, double>("f:normal_radius").first;
  for (std::size_t i = 0; i < repairs.size(); ++i) {
    code[Digital_surface::face(i)] = double(repairs[i]);
    radius[Digital_surface::face(i)] = radii[i];
  }
}

void report_kernel_coherence(nlohmann::json& summary, std::size_t surfels, const std::string& asked) {
  if (!summary.value("kernel_coherence_checked", false)) {
    if (asked == "auto")
      add_warning(summary, "lh: the kernel's coherence was not checked (estimated " +
                               format(summary["kernel_coherence_estimated_seconds"].get<double>()) + " s more, above " +
                               format(kernel_coherence_budget_seconds) +
                               " s): facing sheets within the kernel are not detected; --kernel-coherence on checks them");
    return;
  }
  const auto incoherent = summary["incoherent_kernel_surfels"].get<std::size_t>();
  if (summary.value("sheet_kernel", false)) {
    const auto restricted = summary["sheet_kernel_surfels"].get<std::size_t>();
    if (restricted > 0)
      add_warning(summary, "lh: at " + std::to_string(restricted) + " surfels (" + percent_of(restricted, surfels) +
                               ") the heat kernel's normal coherence is below " + format(sheet_kernel_coherence) +
                               " (facing sheets, or a kernel wider than the curvature radius): Ĥ there sums the kernel "
                               "over the surfel's own sheet only (--sheet-kernel on)");
    return;
  }
  if (incoherent > 0)
    add_warning(summary, "lh: at " + std::to_string(incoherent) + " surfels (" + percent_of(incoherent, surfels) +
                             ") the heat kernel mixes facing sheets or is wider than the curvature radius (normal "
                             "coherence < 1/2, face property kernel_coherence): Ĥ there reflects the part's thickness "
                             "more than its curvature; a smaller --t, or --estimator icnc");
}

void report_heat_kernel(nlohmann::json& summary, const std::string& what, double t, double h) {
  const double sigma = std::sqrt(2.0 * t);
  if (sigma < 1.5 * h)
    add_warning(summary, what + ": the heat kernel σ = √(2t) = " + format(sigma) + " is " + format(sigma / h) +
                             " grid steps (below 1.5): it sees the staircase more than the surface; a larger t (t ≥ " +
                             format(1.125 * h * h) + ") smooths it");
}

void report_radius(nlohmann::json& summary, const std::string& what, double radius, const Digital_surface& surface) {
  report_radius(summary, what, radius, surface.sampling_step(), largest_extent(surface));
}

void report_radius(nlohmann::json& summary, const std::string& what, double radius, double h, double extent) {
  if (radius < 2.0 * h)
    add_warning(summary, what + " " + format(radius) + " is " + format(radius / h) +
                             " grid steps (below 2): too few surfels to average the staircase");
  if (radius > 0.5 * extent)
    add_warning(summary, what + " " + format(radius) + " is more than half the object's largest extent (" +
                             format(extent) + "): the neighbourhood holds the whole object");
}

}  // namespace dlap::cli
