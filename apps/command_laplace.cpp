// dlap laplace: apply a Laplace–Beltrami operator (L_h of METHOD §5 by default, or one of §6)
// to a function on ∂_h M, and compare with the true Δ_S u at ξ(site) when the surface is known.
#include <cmath>
#include <iostream>
#include <memory>
#include <variant>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dlap/shapes/ambient_functions.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/support/errors.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/operators/surface_operator.h"
#include "dlap/io/mesh_output.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/shapes/ground_truth.h"
#include "dlap/surface/surface_functions.h"
#include "inputs.h"
#include "reports.h"
#include "slabs.h"

namespace dlap::cli {
namespace {

struct Laplace_command {
  Input_options input;
  Output_options output;
  Heat_kernel_flags kernel;
  std::string function = "z";
  std::string normals = "ii";
  std::string normal_repair = "on";
  std::optional<double> radius_k;
  std::string operator_name = "lh";
  std::string method = "fast";
  Length_flag radius{"--r", 1};
  bool area_weighted = false;
  double tolerance = 1e-12;
  double cut_sigmas = 3;
  std::string cut_normalisation = "none";
  std::string extension;  // tube | ambient; empty: tube when the surface is known
  bool ascii = false;

  int run() const {
    // Parameters first, so that a bad flag fails before any heavy work.
    kernel.check();
    radius.check();
    if (method == "sparse" || operator_name.rfind("mesh", 0) == 0) heat_kernel_cutoff(1.0, tolerance);
    if (method != "fast" && operator_name != "lh")
      throw Input_error("--method " + method + " applies to --operator lh only");
    const bool kernel_operator = operator_name == "lh" || operator_name.rfind("mesh", 0) == 0;
    if (!kernel_operator) reject_flags(input, {"--t", "--c", "--alpha"}, "the heat-kernel time of lh, mesh, mesh-p");
    if (!(operator_name == "lh" && method == "fast"))
      reject_flags(input, {"--convolution"}, "it sets how lh --method fast runs");
    if (operator_name.rfind("rloc", 0) != 0) reject_flags(input, {"--r", "--area-weighted"}, "they set R-LOC (rloc, rloc-p)");
    if (method != "cut") reject_flags(input, {"--cut-sigmas", "--cut-normalisation"}, "they set lh --method cut");
    if (method == "cut") gaussian_cut_normalisation(cut_sigmas, Gaussian_cut_normalisation::none);  // checks k
    if (!(operator_name == "lh" && method == "sparse") && operator_name.rfind("mesh", 0) != 0)
      reject_flags(input, {"--tolerance"}, "the kernel tolerance of lh --method sparse, mesh and mesh-p");
    if (normals != "ii") reject_flags(input, {"--radius-k", "--normal-repair"}, "the II normals of --normals ii");
    std::unique_ptr<Ambient_function> u;
    try {
      u = make_ambient_function(function);
    } catch (const Input_error& e) {
      throw Input_error("--function " + function + ": not a built-in function (x y z x2 y2 z2 ex ey ez) nor a formula: " +
                        e.what());
    }
    require_ply_output(output.output, "L u, the truth and the error");

    const Progress progress(output.quiet);
    Loaded_input in = load_input(input, progress);
    const auto xi = in.projection();
    const std::string ext = extension.empty() ? (xi ? "tube" : "ambient") : extension;
    if (ext == "tube" && !xi)
      throw Input_error("--extension tube needs a known surface (implicit shape, formula or mesh input); use --extension ambient");
    if (normals == "true" && !xi)
      throw Input_error("--normals true needs a known surface (implicit shape, formula or mesh input)");
    Digital_surface surface(std::move(in.volume), surface_options(input));
    Surface_mesh& mesh = surface.mesh();  // carries the output face properties
    const std::size_t n = surface.number_of_surfels();
    progress.step("built the digital surface: " + std::to_string(n) + " surfels");
    const double h = surface.sampling_step();

    // μ = h^2 |n̂ · n_s| from the chosen normals (METHOD §3).
    nlohmann::json summary = {{"input", in.description}, {"h", h}, {"surfels", n}, {"function", u->name()},
                              {"normals", normals}, {"extension", ext}, {"method", method}};
    report_input_geometry(summary, in);
    const double length_scale = report_length_scale(summary, input, surface);
    const Normals_info info = estimate_chosen_normals(surface, normals, in, radius_k, length_scale, progress, normal_repair == "on");
    if (normals == "ii") summary["radius"] = info.radius;
    summary["area"] = info.area;
    report_normals(summary, surface);
    if (normals == "ii") report_radius(summary, "the II radius R", info.radius, surface);
    progress.step("estimated " + normals + " normals and the surfel measures");

    // The operator, timed from its construction to its result.
    const double start = progress.seconds();
    Surface_operator_parameters op;
    op.t = heat_kernel_time(h, kernel.kernel_parameters(h, length_scale));
    op.r = radius.text ? *radius.value(h) : rloc_radius(h, length_scale);
    op.method = method;
    op.tolerance = tolerance;
    op.cut_sigmas = cut_sigmas;
    op.cut_normalisation = gaussian_cut_normalisation_named(cut_normalisation);
    op.area_weighted = area_weighted;
    op.convolution = kernel.convolution_value();
    const Surface_operator L(operator_name, surface, xi, op);
    summary["operator"] = operator_name;
    add_report(summary, L.report());
    if (kernel_operator) report_heat_kernel_rule(summary, kernel);
    if (operator_name == "lh" || operator_name.rfind("mesh", 0) == 0) report_heat_kernel(summary, operator_name, op.t, h);
    if (operator_name.rfind("rloc", 0) == 0) report_radius(summary, "the R-LOC radius r", op.r, surface);
    progress.step("built " + operator_name + (L.on_pointels() ? " (at the pointels)" : ""));
    if (const Report::Value* convolution = L.report().find("convolution")) {
      const std::string name = std::get<std::string>(*convolution);  // full_lattice or banded
      const double estimate = std::get<double>(*L.report().find("convolution_estimated_seconds_" + name));
      progress.step("L_h's convolution: " + name + ", " + std::get<std::string>(*L.report().find("convolution_chosen_by")) +
                    " (estimated " + number_text(estimate) + " s)");
    }

    // f = u(ξ(site)) (tube extension, METHOD §4) or u(site), at the operator's sites.
    const Eigen::MatrixXd& sites = L.sites();
    Eigen::VectorXd f(sites.rows());
    for (Eigen::Index i = 0; i < sites.rows(); ++i) {
      const Eigen::Vector3d x = sites.row(i).transpose();
      f[i] = u->value(ext == "ambient" ? x : xi(x));
    }
    if (!f.allFinite()) throw Input_error("the function " + u->name() + " is not finite on every site");
    if (operator_name == "lh" && method == "dense" && n > 50000)
      progress.step("the dense method is O(n^2): " + std::to_string(double(n) * double(n)) + " pairs");
    const Eigen::VectorXd lu = L.apply(f);
    const double seconds = progress.seconds() - start;
    summary["seconds"] = seconds;
    summary["sites"] = L.on_pointels() ? "pointels" : "surfels";
    progress.step("applied " + operator_name + " in " + std::to_string(seconds) + " s");

    // Entry i is face i (surfel sites) or vertex i (pointel sites) of the PLY output.
    auto store = [&](const std::string& name, const Eigen::VectorXd& values) {
      if (L.on_pointels()) {
        auto map = mesh.add_property_map<Vertex_index, double>("v:" + name).first;
        for (Vertex_index v : mesh.vertices()) map[v] = values[Eigen::Index(std::size_t(v))];
      } else {
        auto map = mesh.add_property_map<Face_index, double>("f:" + name).first;
        for (Face_index face : mesh.faces()) map[face] = values[Eigen::Index(std::size_t(face))];
      }
    };
    store("f", f);
    store("lu", lu);
    // The truth Δ_S u(ξ(site)) (METHOD §4), known for implicit shapes.
    if (in.shape) {
      Eigen::VectorXd truth(sites.rows());
      for (Eigen::Index i = 0; i < sites.rows(); ++i)
        truth[i] = laplace_beltrami_at_projection(*in.shape, *u, sites.row(i).transpose());
      const Eigen::VectorXd error = (lu - truth).cwiseAbs();
      summary["linf"] = error.maxCoeff();
      summary["mean_error"] = error.mean();
      summary["truth_linf"] = truth.cwiseAbs().maxCoeff();
      store("truth", truth);
      store("error", error);
    }

    if (!output.output.empty()) {
      write_mesh(output.output, mesh, ascii, "dlap laplace (" + operator_name + ", " + u->name() + "): " + in.description);
      summary["output"] = output.output;
      progress.step("wrote " + output.output);
    }
    print_summary(summary, output);
    return 0;
  }
};

}  // namespace

Command add_laplace_command(CLI::App& app) {
  auto command = std::make_shared<Laplace_command>();
  CLI::App* sub = app.add_subcommand("laplace", "Apply the heat-kernel Laplace–Beltrami operator L_h to a function on ∂_h M");
  add_input_options(*sub, command->input);
  add_output_options(*sub, command->output, "write the surface (.ply: properties f lu [truth error] on the faces, or on the vertices for pointel operators)");
  add_brick_refusal(*sub, "the operators are applied to the whole surface at once (only dlap curvature computes slabs)");
  sub->add_flag("--ascii", command->ascii, "write ASCII PLY instead of binary")->group("Output");
  add_heat_kernel_options(*sub, command->kernel, "--c", "", "Operator");
  sub->add_option("--operator", command->operator_name, "the operator:" + registry_help(surface_operator_names(), surface_operator_description))
      ->check(CLI::IsMember(surface_operator_names()))->capture_default_str()->group("Operator");
  add_length_option(*sub, command->radius, "hat radius r of rloc, rloc-p (default L^(2/3) h^(1/3))", "Operator");
  sub->add_flag("--area-weighted", command->area_weighted, "rloc: area-weighted normalisation of Φ")->group("Operator");
  sub->add_option("--method", command->method, "lh: fast (exact separable convolution), dense (pairwise sum), sparse (truncated matrix), "
                                               "cut (the Gaussian cut at --cut-sigmas σ, matrix-free)")
      ->check(CLI::IsMember({"fast", "dense", "sparse", "cut"}))->capture_default_str()->group("Operator");
  sub->add_option("--cut-sigmas", command->cut_sigmas, "lh --method cut: drop the pairs farther apart than K σ, σ = sqrt(2t)")
      ->capture_default_str()->group("Operator");
  sub->add_option("--cut-normalisation", command->cut_normalisation,
                  "lh --method cut: the kept weights as they are (none), or renormalised by the planar Gaussian's kept "
                  "mass 1 - e^(-K^2/2) (mass) or kept second moment 1 - (1 + K^2/2) e^(-K^2/2) (moment: consistent)")
      ->check(CLI::IsMember({"none", "mass", "moment"}))->capture_default_str()->group("Operator");
  sub->add_option("--tolerance", command->tolerance, "lh sparse, mesh: relative kernel tolerance ε, cut-off sqrt(4 t ln(1/ε))")
      ->capture_default_str()->group("Operator");
  sub->add_option("--function", command->function, "u: z, x2, ex (also x y x2 y2 z2 ey ez) or a formula in x, y, z")
      ->capture_default_str()->group("Function");
  sub->add_option("--extension", command->extension,
                  "f = u(ξ(ṡ)) (tube) or u(ṡ) (ambient); default tube when the surface is known, else ambient")
      ->check(CLI::IsMember({"tube", "ambient"}))->group("Function");
  sub->add_option("--normals", command->normals, "normals of μ = h^2 |n · n_s|: ii, true (known surfaces) or trivial")
      ->check(CLI::IsMember({"ii", "true", "trivial"}))->capture_default_str()->group("Normals");
  sub->add_option("--radius-k", command->radius_k, "II normals' radius R = K L^(2/3) h^(1/3) (default K = 1.5)")->group("Normals");
  add_normal_repair_option(*sub, command->normal_repair, "Normals");
  return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

}  // namespace dlap::cli
