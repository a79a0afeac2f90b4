// dlap normals: estimate normals, surfel measures μ and Ĥ_II on the digital surface.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/support/errors.h"
#include "dlap/io/mesh_output.h"
#include "dlap/estimation/local_scales.h"
#include "dlap/estimation/normal_estimation.h"
#include "inputs.h"
#include "reports.h"
#include "slabs.h"

namespace dlap::cli {
namespace {

struct Normals_command {
  Input_options input;
  Output_options output;
  std::string estimator = "ii";
  std::optional<double> radius_k;
  Length_flag radius{"--radius", 1};
  std::string kernel = "centroid";
  std::string normal_repair = "on";
  std::optional<int> neighbors;

  // At grid step h with the length scale L.
  Named_parameters parameters(double h, double L) const {
    Named_parameters np = parameters::length_scale(L);
    if (radius_k) np = np.radius_k(*radius_k);
    if (radius.text) np = np.radius(*radius.value(h));
    if (neighbors) np = np.neighbors(*neighbors);
    return np.ii_kernel(kernel == "dgtal" ? II_kernel::dgtal : II_kernel::centroid).normal_repair(normal_repair == "on");
  }

  int run() const {
    require_ply_output(output.output, "the normals");
    radius.check();
    if (estimator != "ii") reject_flags(input, {"--kernel", "--normal-repair"}, "the ball of --estimator ii");
    if (kernel == "dgtal") reject_flags(input, {"--normal-repair"}, "--kernel dgtal is DGtal's estimator as it is, without repair");
    if (estimator != "jet") reject_flags(input, {"--neighbors"}, "the neighbourhood of --estimator jet");
    if (estimator != "ii" && estimator != "vcm") reject_flags(input, {"--radius-k"}, "the radius rule of ii and vcm");
    if (estimator == "trivial" || estimator == "true") reject_flags(input, {"--radius"}, "the radius of ii, vcm and jet");
    const Progress progress(output.quiet);
    Loaded_input in = load_input(input, progress);
    Digital_surface surface(std::move(in.volume), surface_options(input));
    Surface_mesh& mesh = surface.mesh();  // carries the output face properties
    progress.step("built the digital surface: " + std::to_string(surface.number_of_surfels()) + " surfels");
    const double h = surface.sampling_step();
    nlohmann::json summary = {{"input", in.description}, {"h", h}, {"surfels", surface.number_of_surfels()},
                              {"estimator", estimator}};
    report_input_geometry(summary, in);
    const double start = progress.seconds();
    const Named_parameters np = parameters(h, report_length_scale(summary, input, surface));
    auto ii_curvature = mesh.add_property_map<Face_index, double>("f:ii_mean_curvature").first;
    auto estimated = mesh.add_property_map<Face_index, Vector_3>("f:estimated_normal").first;
    Normals_info info{estimator, 0.0, 0, 0.0, 0};
    II_summary ii;
    const bool local = estimator == "ii" && kernel == "centroid" && local_scales(input) && !radius.text;
    if (local) {
      // The normals at local scales go straight into the surface, Ĥ_II at each surfel's ball.
      std::vector<double> ii_values;
      info = estimate_normals_at_local_scales(surface, np.callback(progress.percent("II normals")), 1, &ii_values);
      for (std::size_t i = 0; i < ii_values.size(); ++i) ii_curvature[Digital_surface::face(i)] = ii_values[i];
      summary["radius"] = info.radius;
      summary["kernel"] = kernel;
      summary["fallbacks"] = info.fallbacks;
    } else if (estimator == "ii") {
      ii = estimate_ii_normals(surface, estimated, ii_curvature, np.callback(progress.percent("II normals")));
      info = ii_normals_info(ii);
      summary["radius"] = ii.radius;
      summary["kernel"] = kernel;
      summary["fallbacks"] = ii.fallbacks;
    } else {
      mesh.remove_property_map(ii_curvature);
      if (estimator == "trivial") {
        estimate_trivial_normals(surface, estimated);
      } else if (estimator == "true") {
        if (in.shape)
          estimate_true_normals(surface, *in.shape, estimated, np);
        else if (in.mesh)
          estimate_true_normals(surface, *in.mesh, estimated, np);
        else
          throw Input_error("--estimator true needs a known surface (implicit shape, formula or mesh input)");
      } else if (estimator == "jet") {
        estimate_jet_normals(surface, estimated, np);
      } else {
        estimate_vcm_normals(surface, estimated, np);
        info.radius = ii_radius(h, np);
        summary["radius"] = info.radius;
      }
    }
    const double seconds = progress.seconds() - start;
    progress.step("estimated " + estimator + " normals in " + std::to_string(seconds) + " s");
    if (!local) surface.set_normals(estimated, info);
    mesh.remove_property_map(estimated);
    if (estimator == "ii") {
      if (!local) record_normal_repairs(surface, ii);
      add_normal_repair_properties(surface);
    }
    const auto normals = surface.normal_map();
    summary["area"] = surface.normals_info().area;
    summary["seconds"] = seconds;
    report_normals(summary, surface);
    if (info.radius > 0) report_radius(summary, "the " + estimator + " radius R", info.radius, surface);

    // Angle to the true normal at the projection of the centroid, when the surface is known.
    const auto xi = in.projection();
    if (xi) {
      const auto centroids = surface.centroid_map();
      auto error = mesh.add_property_map<Face_index, double>("f:angle_error").first;
      double sum = 0, worst = 0;
      for (Face_index f : mesh.faces()) {
        const Point_3& c = centroids[f];
        const Eigen::Vector3d p = xi(Eigen::Vector3d(c.x(), c.y(), c.z()));
        const Eigen::Vector3d truth = in.shape ? in.shape->normal(p) : in.mesh->normal(p);
        const Vector_3& n = normals[f];
        const double angle = std::acos(std::clamp(n.x() * truth[0] + n.y() * truth[1] + n.z() * truth[2], -1.0, 1.0));
        error[f] = angle;
        sum += angle;
        worst = std::max(worst, angle);
      }
      summary["mean_angle_error"] = sum / double(mesh.number_of_faces());
      summary["max_angle_error"] = worst;
    }

    if (!output.output.empty()) {
      // Plain numeric face properties for PLY readers.
      auto nx = mesh.add_property_map<Face_index, double>("f:nx").first;
      auto ny = mesh.add_property_map<Face_index, double>("f:ny").first;
      auto nz = mesh.add_property_map<Face_index, double>("f:nz").first;
      for (Face_index f : mesh.faces()) nx[f] = normals[f].x(), ny[f] = normals[f].y(), nz[f] = normals[f].z();
      write_mesh(output.output, mesh, false, "dlap normals (" + estimator + "): " + in.description);
      summary["output"] = output.output;
      progress.step("wrote " + output.output);
    }
    print_summary(summary, output);
    return 0;
  }
};

}  // namespace

Command add_normals_command(CLI::App& app) {
  auto command = std::make_shared<Normals_command>();
  CLI::App* sub = app.add_subcommand("normals", "Estimate normals, surfel measures μ and the II mean curvature on ∂_h M");
  add_input_options(*sub, command->input);
  add_output_options(*sub, command->output, "write the surface (.ply: face properties nx ny nz mu [ii_mean_curvature normal_repair normal_radius angle_error])");
  add_brick_refusal(*sub, "the normals are computed on the whole surface at once (only dlap curvature computes slabs)");
  sub->add_option("--estimator", command->estimator, "normal estimator")
      ->check(CLI::IsMember({"ii", "trivial", "true", "jet", "vcm"}))->capture_default_str()->group("Estimator");
  auto* k = sub->add_option("--radius-k", command->radius_k, "II / VCM radius R = K L^(2/3) h^(1/3) (default K = 1.5 for II, 2 for VCM)")->group("Estimator");
  auto* r = add_length_option(*sub, command->radius, "absolute radius R (II, VCM; jet: neighbourhood radius)", "Estimator");
  k->excludes(r);
  sub->add_option("--kernel", command->kernel, "II ball: centroid (METHOD §3) or dgtal (DGtal 2.1's)")
      ->check(CLI::IsMember({"centroid", "dgtal"}))->capture_default_str()->group("Estimator");
  add_normal_repair_option(*sub, command->normal_repair, "Estimator");
  sub->add_option("--neighbors", command->neighbors, "jet: number of nearest centroids (default 48)")->group("Estimator");
  return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

}  // namespace dlap::cli
