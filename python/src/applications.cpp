// Spectra, heat diffusion and geodesic distances of a DigitalSurface, with the defaults of
// `dlap spectrum` (16 eigenpairs, evaluation by the library's cost model).
#include <cmath>
#include <limits>

#include "bindings.h"
#include "dlap/applications/geodesics.h"
#include "dlap/applications/heat_diffusion.h"
#include "dlap/applications/spectrum.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/surface/dual_triangulation.h"

namespace dlap::python {

namespace {

py::tuple eigenpairs(const Heat_laplacian& L, int count, const std::string& evaluation, const std::string& mode,
                     double tolerance, double kernel_tolerance, bool return_report, const py::object& callback) {
  if (count < 1) throw Input_error("count must be at least 1");
  if (std::size_t(count) >= L.size())
    throw Input_error("count " + std::to_string(count) + ": the surface has " + std::to_string(L.size()) +
                      " surfels; ask for fewer eigenpairs");
  if (evaluation != "auto" && evaluation != "exact" && evaluation != "sparse")
    throw Input_error("evaluation must be 'auto', 'exact' or 'sparse'");
  if (mode != "automatic" && mode != "cholesky" && mode != "shift-invert")
    throw Input_error("mode must be 'automatic', 'cholesky' or 'shift-invert'");
  if (evaluation == "exact" && mode == "shift-invert")
    throw Input_error("mode 'shift-invert' needs the truncated L_h matrix: use evaluation='sparse'");
  if (evaluation != "exact") heat_kernel_cutoff(1.0, kernel_tolerance);  // checks the tolerance
  Spectrum_options options;
  options.count = count;
  options.tolerance = tolerance;
  options.mode = mode == "cholesky" ? Eigen_solver_mode::cholesky
                 : mode == "shift-invert" ? Eigen_solver_mode::shift_invert
                                          : Eigen_solver_mode::automatic;
  Python_progress progress(callback);
  options.on_operation = [&progress](long operations, const std::string& used) {
    progress.report("Lanczos (" + used + "): " + std::to_string(operations) + " operations",
                    std::numeric_limits<double>::quiet_NaN());
  };
  std::string used = evaluation;
  Heat_laplacian_evaluation_choice choice;
  if (evaluation == "auto") {
    choice = choose_heat_laplacian_evaluation(L, count, kernel_tolerance);
    used = mode == "shift-invert" || choice.evaluation == Heat_laplacian_evaluation::sparse ? "sparse" : "exact";
  }
  const Eigenpairs e = run_released(progress, [&] {
    return heat_laplacian_eigenpairs(L, options, used == "sparse" ? Heat_laplacian_evaluation::sparse : Heat_laplacian_evaluation::exact,
                                     kernel_tolerance);
  });
  if (!return_report) return py::make_tuple(e.values, e.vectors);
  py::dict report;
  report["t"] = L.t(), report["evaluation"] = used, report["mode"] = e.mode, report["restarts"] = e.restarts;
  report["operations"] = e.operations, report["residual"] = e.residual, report["massless"] = e.massless;
  if (evaluation == "auto") {
    report["estimated_exact_seconds"] = choice.exact_seconds;
    report["estimated_sparse_seconds"] = choice.sparse_seconds;
  }
  return py::make_tuple(e.values, e.vectors, report);
}

}  // namespace

void bind_applications(py::module_& m, Surface_class& c) {
  auto lh = py::class_<Heat_laplacian, std::shared_ptr<Heat_laplacian>>(m.attr("HeatLaplacian"));
  static const char* eigen_doc = R"doc(
The `count` eigenpairs of smallest |λ| of L_h φ = λ φ (A φ = λ M φ with A = M L_h symmetric):
(values (count,) in 1 / length², eigenvectors (n, count), M-orthonormal). Defaults of `dlap
spectrum`: evaluation 'auto' (exact product or truncated matrix, by the library's cost model),
mode 'automatic'. progress: callable(what, fraction) after each Lanczos operation (fraction NaN);
Ctrl-C stops it (KeyboardInterrupt). return_report=True adds a dict (evaluation, mode, residual, ...).
)doc";
  lh.def("eigenpairs", &eigenpairs, py::arg("count") = 16, py::arg("evaluation") = "auto", py::arg("mode") = "automatic",
         py::arg("tolerance") = 1e-10, py::arg("kernel_tolerance") = 1e-12, py::arg("return_report") = false,
         py::arg("progress") = py::none(), eigen_doc);
  c.def(
      "eigenpairs",
      [](Surface& s, int count, std::optional<double> t, std::optional<double> c_, std::optional<double> alpha,
         const std::string& evaluation, const std::string& mode, double tolerance, double kernel_tolerance,
         bool return_report, const py::object& progress) {
        const Surface_lock lock(s);
        py::object L = py::cast(s).attr("heat_laplacian")(t, c_, alpha, progress);
        return eigenpairs(L.cast<const Heat_laplacian&>(), count, evaluation, mode, tolerance, kernel_tolerance, return_report,
                          progress);
      },
      py::arg("count") = 16, py::arg("t") = py::none(), py::arg("c") = py::none(), py::arg("alpha") = py::none(),
      py::arg("evaluation") = "auto", py::arg("mode") = "automatic", py::arg("tolerance") = 1e-10,
      py::arg("kernel_tolerance") = 1e-12, py::arg("return_report") = false, py::arg("progress") = py::none(),
      "heat_laplacian(t, c, alpha).eigenpairs(count, ...): see HeatLaplacian.eigenpairs.");

  lh.def(
      "diffuse",
      [](const Heat_laplacian& L, const py::array_t<double, py::array::forcecast>& u, double tau, int steps) {
        if (steps < 1) throw Input_error("steps must be at least 1");
        Eigen::MatrixXd values = matrix_of(u, L.size(), "u");
        Eigen::MatrixXd out;
        {
          py::gil_scoped_release release;
          const Heat_diffusion diffusion(L, tau);
          out = diffusion.steps(values, steps);
        }
        return shaped_like(std::move(out), u);
      },
      py::arg("u"), py::arg("tau"), py::arg("steps") = 1, R"doc(
Heat diffusion ∂u/∂τ = L_h u by `steps` implicit Euler steps of τ (a length squared times the
time unit of L_h: t's), u of shape (n,) or (n, k). Heat Σ μ u is conserved.
)doc");

  c.def(
      "geodesic_distances",
      [](const Surface& s, const std::vector<std::int64_t>& sources, const std::string& mode) {
        const Surface_lock lock(s);
        if (sources.empty()) throw Input_error("geodesic_distances: give at least one source surfel");
        if (mode != "direct" && mode != "intrinsic") throw Input_error("mode must be 'direct' or 'intrinsic'");
        const std::size_t n = s.surface.number_of_surfels();
        std::vector<Vertex_index> vertices;
        for (std::int64_t i : sources) {
          if (i < 0 || std::size_t(i) >= n)
            throw Input_error("geodesic_distances: source " + std::to_string(i) + " is not a surfel (0.." + std::to_string(n - 1) + ")");
          vertices.push_back(Vertex_index(std::uint32_t(i)));
        }
        std::vector<double> distance(n);
        {
          py::gil_scoped_release release;
          const Surface_mesh gamma = make_dual_triangulation(s.surface);
          Heat_method_distances<Surface_mesh> solver(
              gamma, parameters::heat_method_mode(mode == "direct" ? Heat_method_mode::direct : Heat_method_mode::intrinsic_delaunay));
          solver.distances(vertices, CGAL::make_property_map(distance));
        }
        return py::array_t<double>(py::ssize_t(n), distance.data());
      },
      py::arg("sources"), py::arg("mode") = "direct", R"doc(
Geodesic distances (n,) from the source surfels (indices) to every surfel, in the input's
length unit, by CGAL's heat method on Γ (vertex i = surfel i); mode 'intrinsic' runs it on the
intrinsic Delaunay triangulation of Γ.
)doc");
}

}  // namespace dlap::python
