// dlap spectrum: the first eigenpairs of a Laplace–Beltrami operator on ∂_h M (METHOD §5, §8
// E4): A φ = λ M φ for the `count` eigenvalues of smallest |λ|, with
//   lh     A = M L_h (symmetric form), M = diag(μ), on the surfels;
//   cot    L_COT on Γ (A = Q, M = D), vertex i = surfel i;
//   cot-p  L_COT on Γ^P (needs a known surface for ξ).
// The eigenfunctions go to the PLY output as face properties phi0, phi1, ... of the digital
// surface (face i = surfel i = vertex i of Γ, so every operator lives on the faces).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/support/errors.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/io/mesh_output.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/applications/spectrum.h"
#include "dlap/operators/classical_laplacians.h"
#include "inputs.h"
#include "reports.h"
#include "slabs.h"

namespace dlap::cli {
namespace {

struct Spectrum_command {
  Input_options input;
  Output_options output;
  int count = 16;
  std::string operator_name = "lh";
  Heat_kernel_flags kernel;
  std::string normals = "ii";
  std::string normal_repair = "on";
  std::optional<double> radius_k;
  std::string evaluation = "auto";
  double kernel_tolerance = 1e-12;
  std::string mode = "auto";
  int subspace = 0;
  int max_restarts = 1000;
  double tolerance = 1e-10;
  bool ascii = false;

  // The solver's options; Lanczos reports its products (or solves) on stderr every 2 seconds.
  Spectrum_options solver_options(const Progress& progress) const {
    Spectrum_options o;
    auto last = std::make_shared<double>(progress.seconds());
    o.on_operation = [&progress, last](long operations, const std::string& mode) {
      if (progress.seconds() - *last < 2.0) return;
      *last = progress.seconds();
      progress.step("Lanczos (" + mode + "): " + std::to_string(operations) +
                    (mode == "cholesky" ? " products with the operator so far" : " solves so far"));
    };
    o.count = count;
    o.subspace = subspace;
    o.max_restarts = max_restarts;
    o.tolerance = tolerance;
    o.mode = mode == "cholesky" ? Eigen_solver_mode::cholesky
                                : mode == "shift-invert" ? Eigen_solver_mode::shift_invert : Eigen_solver_mode::automatic;
    return o;
  }

  void check_flags() const {
    if (count < 1) throw Input_error("--count must be at least 1");
    if (operator_name == "lh") {
      kernel.check();
      if (evaluation != "exact") heat_kernel_cutoff(1.0, kernel_tolerance);
      if (evaluation == "exact" && mode == "shift-invert")
        throw Input_error("--mode shift-invert needs the truncated L_h matrix: add --evaluation sparse");
    } else if (kernel.given() || evaluation != "auto") {
      throw Input_error("--t, --c, --alpha and --evaluation apply to --operator lh only");
    }
    if (operator_name != "lh")
      reject_flags(input, {"--normals", "--radius-k", "--normal-repair"}, "the normals of μ, which only --operator lh uses");
    if (!(operator_name == "lh" && evaluation != "exact"))
      reject_flags(input, {"--kernel-tolerance"}, "the kernel tolerance of --operator lh --evaluation sparse or auto");
    if (normals != "ii") reject_flags(input, {"--radius-k", "--normal-repair"}, "the II normals of --normals ii");
    if (!(operator_name == "lh" && evaluation != "sparse"))
      reject_flags(input, {"--convolution"}, "it sets how the exact L_h of --operator lh runs");
    if (!(tolerance > 0 && tolerance < 1)) throw Input_error("--tolerance must lie in (0, 1)");
    if (max_restarts < 1) throw Input_error("--max-restarts must be at least 1");
    if (subspace < 0) throw Input_error("--subspace must be >= 0 (0: automatic)");
    require_ply_output(output.output, "the eigenfunctions");
  }

  int run() const {
    check_flags();  // before any heavy work
    const Progress progress(output.quiet);
    Loaded_input in = load_input(input, progress);
    const auto xi = in.projection();
    if (operator_name == "cot-p" && !xi)
      throw Input_error("--operator cot-p needs a known surface (implicit shape, formula or mesh input) for ξ");
    if (normals == "true" && !xi) throw Input_error("--normals true needs a known surface (implicit shape, formula or mesh input)");
    Digital_surface surface(std::move(in.volume), surface_options(input));
    Surface_mesh& mesh = surface.mesh();  // carries the eigenfunctions as face properties
    const std::size_t n = surface.number_of_surfels();
    progress.step("built the digital surface: " + std::to_string(n) + " surfels");
    if (std::size_t(count) >= n)
      throw Input_error("--count " + std::to_string(count) + ": the surface has " + std::to_string(n) +
                        " surfels, so at most " + std::to_string(n - 1) + " eigenpairs");
    const double h = surface.sampling_step();
    nlohmann::json summary = {{"input", in.description}, {"h", h}, {"surfels", n}, {"operator", operator_name}, {"count", count}};
    report_input_geometry(summary, in);
    const double L = report_length_scale(summary, input, surface);

    Eigenpairs e;
    double seconds = 0;
    try {
      if (operator_name == "lh") {
        const Normals_info info = estimate_chosen_normals(surface, normals, in, radius_k, L, progress, normal_repair == "on");
        if (normals == "ii") summary["radius"] = info.radius;
        summary["area"] = info.area;
        report_normals(summary, surface);
        if (normals == "ii") report_radius(summary, "the II radius R", info.radius, surface);
        summary["normals"] = normals;
        progress.step("estimated " + normals + " normals and the surfel measures");
        const double start = progress.seconds();
        const Heat_laplacian Lh(surface, kernel.kernel_parameters(h, L));
        summary["t"] = Lh.t();
        report_heat_kernel(summary, "lh", Lh.t(), h);
        report_heat_kernel_rule(summary, kernel);
        std::string used = evaluation, estimates;
        if (evaluation == "auto") {
          // The cheaper by the cost model; shift-invert needs the matrix.
          const Heat_laplacian_evaluation_choice choice = choose_heat_laplacian_evaluation(Lh, count, kernel_tolerance);
          const bool sparse = mode == "shift-invert" || choice.evaluation == Heat_laplacian_evaluation::sparse;
          used = sparse ? "sparse" : "exact";
          summary["evaluation_rule"] = "auto";
          summary["estimated_exact_seconds"] = choice.exact_seconds;
          if (std::isfinite(choice.sparse_seconds)) summary["estimated_sparse_seconds"] = choice.sparse_seconds;
          summary["estimated_nonzeros"] = choice.nonzeros;
          estimates = " (estimated: exact " + std::to_string(int(std::ceil(choice.exact_seconds))) + " s, sparse " +
                      (std::isfinite(choice.sparse_seconds) ? std::to_string(int(std::ceil(choice.sparse_seconds))) + " s"
                                                            : std::string("does not fit in memory")) +
                      ")";
        }
        summary["evaluation"] = used;
        if (used == "sparse") summary["kernel_tolerance"] = kernel_tolerance;
        if (used == "exact") {
          const Heat_laplacian_plan plan = Lh.plan(1);
          add_report(summary, plan.report());
          progress.step("L_h's product: " + plan.description());
        }
        progress.step("L_h: t = " + std::to_string(Lh.t()) + ", " + used + " evaluation" + estimates + "; Lanczos for " +
                      std::to_string(count) + " eigenpairs");
        e = heat_laplacian_eigenpairs(Lh, solver_options(progress),
                                      used == "sparse" ? Heat_laplacian_evaluation::sparse : Heat_laplacian_evaluation::exact,
                                      kernel_tolerance);
        seconds = progress.seconds() - start;
        summary["massless_surfels"] = e.massless;
        if (e.massless > 0)
          progress.step(std::to_string(e.massless) + " surfels of measure μ = 0 (II normal orthogonal to the surfel): "
                        "solved for from their own row of L_h");
      } else {
        const double start = progress.seconds();
        const Surface_mesh gamma =
            operator_name == "cot" ? make_dual_triangulation(surface) : make_projected_dual_triangulation(surface, [&](const Point_3& p) {
              const Eigen::Vector3d q = xi(Eigen::Vector3d(p.x(), p.y(), p.z()));
              return Point_3(q[0], q[1], q[2]);
            });
        progress.step("built " + std::string(operator_name == "cot" ? "Γ" : "Γ^P") + ": " +
                      std::to_string(gamma.number_of_faces()) + " triangles; Lanczos for " + std::to_string(count) +
                      " eigenpairs");
        e = cotangent_eigenpairs(gamma, solver_options(progress));
        seconds = progress.seconds() - start;
        Eigen::SparseMatrix<double> Q;
        Eigen::VectorXd D;
        cotangent_laplacian(gamma, Q, D);
        summary["area"] = D.sum();
      }
    } catch (const Error& error) {
      // No convergence is a matter of solver parameters the user can change: exit code 2.
      const std::string what = error.what();
      if (what.find("did not converge") != std::string::npos) throw Input_error(what);
      throw;
    }
    progress.step("solved in " + std::to_string(seconds) + " s (" + e.mode + ", " + std::to_string(e.operations) +
                  (e.mode == "cholesky" ? " products" : " solves") + ")");

    summary["seconds"] = seconds;
    summary["mode"] = e.mode;
    if (e.mode == "shift-invert") {
      summary["shift"] = e.shift;
      summary["factor_nonzeros"] = e.factor_nonzeros;
    }
    summary["restarts"] = e.restarts;
    summary["operations"] = e.operations;
    summary["residual"] = e.residual;
    summary["eigenvalues"] = std::vector<double>(e.values.data(), e.values.data() + e.values.size());
    // The unit sphere's (radius r) spectrum -l(l+1) / r^2, multiplicity 2l + 1, for comparison.
    if (const auto* sphere = dynamic_cast<const Sphere_shape*>(in.shape.get())) {
      std::vector<double> exact;
      for (int l = 0; int(exact.size()) < count; ++l)
        for (int m = 0; m < 2 * l + 1 && int(exact.size()) < count; ++m)
          exact.push_back(l == 0 ? 0.0 : -double(l) * double(l + 1) / (sphere->radius() * sphere->radius()));
      summary["sphere_eigenvalues"] = exact;
    }

    if (!output.output.empty()) {
      for (Eigen::Index k = 0; k < e.vectors.cols(); ++k) {
        auto map = mesh.add_property_map<Face_index, double>("f:phi" + std::to_string(k)).first;
        for (Face_index face : mesh.faces()) map[face] = e.vectors(Eigen::Index(std::size_t(face)), k);
      }
      // The eigenvalues travel with the eigenfunctions, in the PLY comment (17 digits).
      std::string values;
      for (Eigen::Index k = 0; k < e.values.size(); ++k) {
        char text[32];
        std::snprintf(text, sizeof text, " %.17g", e.values[k]);
        values += text;
      }
      write_mesh(output.output, mesh, ascii, "dlap spectrum (" + operator_name + ", " + std::to_string(count) +
                                                 " eigenfunctions phi0..): " + in.description +
                                                 "; eigenvalues lambda0.. (1/length^2):" + values);
      summary["output"] = output.output;
      progress.step("wrote " + output.output);
    }
    print_summary(summary, output);
    return 0;
  }
};

}  // namespace

Command add_spectrum_command(CLI::App& app) {
  auto command = std::make_shared<Spectrum_command>();
  CLI::App* sub = app.add_subcommand("spectrum", "First eigenpairs (smallest |λ|) of L_h or L_COT on ∂_h M: A φ = λ M φ");
  add_input_options(*sub, command->input);
  add_output_options(*sub, command->output,
                     "write the digital surface (.ply) with the eigenfunctions as face properties phi0, phi1, ... (and mu for lh)");
  add_brick_refusal(*sub, "eigenpairs, and the heat diffusion and distances computed from them, are global: they need the whole surface at once");
  sub->add_flag("--ascii", command->ascii, "write ASCII PLY instead of binary")->group("Output");
  sub->add_option("--count", command->count, "number of eigenpairs (smallest |λ| first)")->capture_default_str()->group("Spectrum");
  sub->add_option("--operator", command->operator_name, "lh (L_h, symmetric form), cot (L_COT on Γ) or cot-p (L_COT on Γ^P)")
      ->check(CLI::IsMember({"lh", "cot", "cot-p"}))->capture_default_str()->group("Spectrum");
  sub->add_option("--mode", command->mode,
                  "Spectra mode: auto, cholesky (Lanczos with products by A) or shift-invert (sparse LDLT of σM - A); "
                  "auto: cholesky for the exact L_h, shift-invert for sparse matrices whose factor is affordable")
      ->check(CLI::IsMember({"auto", "cholesky", "shift-invert"}))->capture_default_str()->group("Spectrum");
  sub->add_option("--subspace", command->subspace, "Krylov subspace dimension (0: max(2k + 20, 3k), k = count + extra)")
      ->capture_default_str()->group("Spectrum");
  sub->add_option("--max-restarts", command->max_restarts, "Lanczos restarts before giving up")->capture_default_str()->group("Spectrum");
  sub->add_option("--tolerance", command->tolerance, "relative tolerance of the Ritz values")->capture_default_str()->group("Spectrum");
  add_heat_kernel_options(*sub, command->kernel, "--c,--t-coefficient", "lh: ", "Operator");
  sub->add_option("--evaluation", command->evaluation,
                  "lh: auto (the cheaper by a cost model, doc/benchmarks.md), exact (separable convolution, no "
                  "truncation, no matrix) or sparse (truncated matrix)")
      ->check(CLI::IsMember({"auto", "exact", "sparse"}))->capture_default_str()->group("Operator");
  sub->add_option("--kernel-tolerance", command->kernel_tolerance, "lh sparse: relative kernel tolerance ε, cut-off sqrt(4 t ln(1/ε))")
      ->capture_default_str()->group("Operator");
  sub->add_option("--normals", command->normals, "lh: normals of μ = h^2 |n · n_s|: ii, true (known surfaces) or trivial")
      ->check(CLI::IsMember({"ii", "true", "trivial"}))->capture_default_str()->group("Normals");
  sub->add_option("--radius-k", command->radius_k, "lh: II normals' radius R = K L^(2/3) h^(1/3) (default K = 1.5)")->group("Normals");
  add_normal_repair_option(*sub, command->normal_repair, "Normals");
  return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

}  // namespace dlap::cli
