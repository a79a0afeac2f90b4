// dlap curvature: mean curvature of ∂_h M (METHOD §7) by one of several estimators, written
// as a face property of a PLY surface; compared with the true H(ξ(ṡ)) for implicit shapes.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "curvature_estimators.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/support/errors.h"
#include "dlap/io/mesh_output.h"
#include "dlap/estimation/normal_estimation.h"
#include "inputs.h"

namespace dlap::cli {
namespace {

struct Curvature_command {
  Input_options input;
  Output_options output;
  Curvature_parameters parameters;
  std::string estimator = "lh";
  std::string normals = "ii";
  bool ascii = false;

  int run() const {
    check_curvature_parameters(estimator, parameters);
    if (!output.output.empty() && !ends_with(output.output, ".ply") && !ends_with(output.output, ".off"))
      throw Input_error("cannot write " + output.output + ": the output must be a .ply file (or .off, geometry only)");
    const Progress progress(output.quiet || output.json);
    const Loaded_input in = load_input(input, progress);
    if (normals == "true" && !in.shape && !in.mesh)
      throw Input_error("--normals true needs a known surface (implicit shape, formula or mesh input)");
    Digital_surface surface = make_digital_surface(in.volume, surface_options(input));
    Surface_mesh& mesh = surface.mesh;
    const std::size_t n = mesh.number_of_faces();
    progress.step("built the digital surface: " + std::to_string(n) + " surfels");
    const double h = in.volume.h();
    nlohmann::json summary = {{"input", in.description}, {"h", h}, {"surfels", n}, {"estimator", estimator},
                              {"normals", normals}};
    if (!in.shape && !in.mesh)
      summary["units"] = "1/length, with lengths in units of h = " + std::to_string(h) +
                         " per voxel (--h sets the voxel size; default 1: curvature per voxel)";

    // The normals orient every estimator (and give μ for lh); II normals come with Ĥ_II.
    const double start = progress.seconds();
    auto normal_map = mesh.add_property_map<Face_index, Vector_3>(property_names::normal).first;
    auto ii_map = mesh.add_property_map<Face_index, double>(property_names::ii_mean_curvature).first;
    if (normals == "ii" || estimator == "ii") {
      Named_parameters ii;
      if (parameters.radius_k) ii = ii.radius_k(*parameters.radius_k);
      // Ĥ_II needs the II covariance, also when other normals orient the other estimators.
      auto target = normals == "ii" ? normal_map : mesh.add_property_map<Face_index, Vector_3>("f:ii_normal").first;
      const II_summary s = estimate_ii_normals(mesh, in.volume, target, ii_map, ii.callback(progress.percent("II normals")));
      summary["ii_radius"] = s.radius;
    }
    if (normals == "true") {
      if (in.shape)
        estimate_true_normals(mesh, *in.shape, normal_map);
      else
        estimate_true_normals(mesh, *in.mesh, normal_map);
    } else if (normals == "trivial") {
      estimate_trivial_normals(mesh, normal_map);
    }
    auto mu = mesh.add_property_map<Face_index, double>(property_names::measure).first;
    compute_surfel_measures(mesh, h, normal_map, mu);
    progress.step("estimated " + normals + " normals and the surfel measures");

    auto H = mesh.add_property_map<Face_index, double>("f:mean_curvature").first;
    const nlohmann::json info = estimate_mean_curvature(estimator, mesh, in.volume, h, parameters, progress, H);
    for (const auto& [key, value] : info.items()) summary[key] = value;
    const double seconds = progress.seconds() - start;
    summary["seconds"] = seconds;
    progress.step("estimated the mean curvature (" + estimator + ") in " + std::to_string(seconds) + " s");

    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Face_index f : mesh.faces()) {
      if (!std::isfinite(H[f])) throw Error("the " + estimator + " estimate is not finite at surfel " + std::to_string(std::size_t(f)));
      lo = std::min(lo, H[f]), hi = std::max(hi, H[f]);
    }
    summary["min"] = lo;
    summary["max"] = hi;
    if (in.shape) {
      const Curvature_error e = curvature_error(mesh, *in.shape, H, true);
      summary["linf"] = e.linf;
      summary["mean_error"] = e.mean;
    }
    if (estimator != "ii" && normals == "ii") {
      // Ĥ_II comes for free with the II normals: keep it in the output for comparison.
    } else {
      mesh.remove_property_map(ii_map);
    }
    if (!output.output.empty()) {
      write_mesh(output.output, mesh, ascii, "dlap curvature (" + estimator + "): " + in.description);
      summary["output"] = output.output;
      progress.step("wrote " + output.output);
    }
    print_summary(summary, output);
    return 0;
  }

  static bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  }
};

}  // namespace

Command add_curvature_command(CLI::App& app) {
  auto command = std::make_shared<Curvature_command>();
  CLI::App* sub = app.add_subcommand("curvature", "Estimate the mean curvature H of ∂_h M (METHOD §7)");
  add_input_options(*sub, command->input);
  add_output_options(*sub, command->output,
                     "write the surface (.ply: face properties mean_curvature [ii_mean_curvature truth error])");
  sub->add_flag("--ascii", command->ascii, "write ASCII PLY instead of binary")->group("Output");
  sub->add_option("--estimator", command->estimator, "the estimator:" + curvature_estimator_help())
      ->check(CLI::IsMember(curvature_estimator_names()))->capture_default_str()->group("Estimator");
  sub->add_option("--normals", command->normals, "normals that orient the estimate (and give μ for lh): ii, true, trivial")
      ->check(CLI::IsMember({"ii", "true", "trivial"}))->capture_default_str()->group("Estimator");
  add_curvature_options(*sub, command->parameters);
  return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

}  // namespace dlap::cli
