// Normals, measures and mean curvature of a DigitalSurface: the library's estimators and its
// registry of mean-curvature estimators, with the CLI's defaults (the library's own).
#include <cmath>
#include <utility>

#include "bindings.h"
#include "dlap/estimation/mean_curvature_estimators.h"
#include "dlap/estimation/local_scales.h"
#include "dlap/estimation/normal_estimation.h"

namespace dlap::python {

namespace {

void warn(const std::string& message) {
  if (PyErr_WarnEx(PyExc_UserWarning, message.c_str(), 2) != 0) throw py::error_already_set();
}

/// Warnings for what the normals could not do well: II repairs and fallbacks, massless surfels.
void warn_about(const Normals_info& info, std::size_t n) {
  const std::string of_n = " of " + std::to_string(n) + " surfels";
  if (info.repaired > 0)
    warn(std::to_string(info.repaired) + of_n + ": the II ball of radius " + number_text(info.radius) +
         " held more than their own sheet (a part or a gap thinner than it); their normals came from smaller balls, "
         "down to " + number_text(info.smallest_radius) + " (normal_repairs() == 1, normal_radii())");
  if (info.oriented_by_trivial > 0)
    warn(std::to_string(info.oriented_by_trivial) + of_n + ": no II ball down to " + number_text(info.smallest_radius) +
         " oriented their normal clearly; it came from the largest ball with a clear direction, turned towards the surfel's own (normal_repairs() == 2)");
  if (info.fallbacks > 0)
    warn(std::to_string(info.fallbacks) + of_n + " kept their trivial normal (" + info.estimator +
         ": the covariance had no clear smallest direction" + (info.estimator == "ii" ? "; normal_repairs() == 3)" : ")"));
  if (info.massless > 0)
    warn(std::to_string(info.massless) + " surfels have measure 0 (estimated normal orthogonal to the surfel's)");
  if (info.smallest_local_length > 0)
    warn(std::to_string(info.smallest_local_length) + of_n +
         " have a feature radius (their radius of curvature, or the length over which their mean curvature varies) below " +
         number_text(Scale_rule_defaults::local_length_smallest_steps) + " grid steps: their local length is held at " +
         number_text(Scale_rule_defaults::local_length_smallest_steps) + " grid steps (local_length_scales())");
}

Normals_info estimate(Surface& s, const std::string& estimator, const std::optional<double>& radius,
                      const std::optional<double>& radius_k, const std::optional<int>& neighbors, const py::object& callback,
                      const std::optional<bool>& repair = std::nullopt, const std::optional<bool>& local_scales = std::nullopt) {
  if (estimator != "ii" && local_scales) throw Input_error("local_scales applies to the ii normals");
  if (local_scales.value_or(false) && radius) throw Input_error("local_scales chooses the radius per surfel: give radius_k, not radius");
  if (estimator != "ii" && estimator != "vcm" && radius_k) throw Input_error("radius_k applies to the ii and vcm normals");
  if (estimator != "ii" && repair) throw Input_error("normal_repair applies to the ii normals");
  if ((estimator == "trivial" || estimator == "true") && radius) throw Input_error("radius applies to the ii, vcm and jet normals");
  if (estimator != "jet" && neighbors) throw Input_error("neighbors applies to the jet normals");
  Named_parameters np = s.with_length_scale(Named_parameters());
  if (radius) np = np.radius(*radius);
  if (radius_k) np = np.radius_k(*radius_k);
  if (neighbors) np = np.neighbors(*neighbors);
  if (repair) np = np.normal_repair(*repair);
  Python_progress progress(callback);
  Normals_info info;
  if (estimator == "true") {
    if (!s.shape && !s.mesh) throw Input_error("true normals need a known surface (from_shape, from_formula, a mesh)");
    info = run_released(progress, [&] {
      return s.shape ? set_true_normals(s.surface, *s.shape, np) : set_true_normals(s.surface, *s.mesh, np);
    });
  } else {
    Normal_estimator e;
    if (estimator == "ii")
      e = Normal_estimator::ii, np = np.callback(progress.callback("II normals"));
    else if (estimator == "trivial")
      e = Normal_estimator::trivial;
    else if (estimator == "jet")
      e = Normal_estimator::jet;
    else if (estimator == "vcm")
      e = Normal_estimator::vcm;
    else
      throw Input_error("unknown normal estimator '" + estimator + "' (ii, trivial, jet, vcm, true)");
    if (estimator == "ii" && !radius && local_scales.value_or(s.local_scales()))
      info = run_released(progress, [&] { return estimate_normals_at_local_scales(s.surface, np); });
    else
      info = run_released(progress, [&] { return estimate_normals(s.surface, e, np); });
  }
  warn_about(info, s.surface.number_of_surfels());
  return info;
}

py::object mean_curvature(Surface& s, const std::string& estimator, const std::optional<double>& t,
                          const std::optional<double>& c, const std::optional<double>& alpha,
                          const std::optional<double>& radius, const std::optional<double>& radius_k, bool return_report,
                          const py::object& callback, const std::optional<bool>& kernel_coherence,
                          const std::optional<bool>& sheet_kernel) {
  const Surface_lock lock(s);
  Mean_curvature_parameters p;
  p.length_scale = s.length_scale;
  p.t = t, p.c = c, p.alpha = alpha, p.radius = radius, p.radius_k = radius_k, p.kernel_coherence = kernel_coherence;
  p.sheet_kernel = sheet_kernel;
  // A parameter the estimator does not read is an error, as in the CLI.
  if (estimator != "lh" && (t || c || alpha || kernel_coherence || sheet_kernel))
    throw Input_error("t, c, alpha, kernel_coherence and sheet_kernel apply to the lh estimator");
  if (estimator != "ii" && radius_k) throw Input_error("radius_k applies to the ii estimator");
  if ((estimator == "lh" || estimator == "ii") && radius) throw Input_error("radius applies to jet, rloc, cnc and icnc");
  check_mean_curvature_parameters(estimator, p);
  s.ensure_normals(callback, estimator == "cnc" || estimator == "icnc" || estimator == "ii" || estimator == "jet");
  Surface_mesh& mesh = s.surface.mesh();
  auto H = mesh.add_property_map<Face_index, double>("dlap:python_mean_curvature", 0.0).first;
  Python_progress progress(callback);
  Report report;
  try {
    report = run_released(progress, [&] { return estimate_mean_curvature(estimator, s.surface, p, H); });
  } catch (...) {
    mesh.remove_property_map(H);
    throw;
  }
  py::array_t<double> values = per_surfel(s.surface, H);
  mesh.remove_property_map(H);
  if (const Report::Value* small = report.find("small_area_balls"))
    if (std::holds_alternative<long long>(*small) && std::get<long long>(*small) > 0)
      warn(std::to_string(std::get<long long>(*small)) + " surfels have a ball of too small area μ0 for " + estimator +
           ": their H is set to 0");
  // The balls against the staircase, as `dlap curvature` checks them.
  const double h = s.surface.sampling_step();
  for (const auto& [key, what] : {std::pair<const char*, std::string>{"radius", "the " + estimator + " radius"},
                                  {"r", "the " + estimator + " radius"},
                                  {"least_radius", "the smallest " + estimator + " radius (local scales)"}})
    if (const Report::Value* r = report.find(key); r && std::holds_alternative<double>(*r) && std::get<double>(*r) < 2.0 * h)
      warn(what + " " + number_text(std::get<double>(*r)) + " is " +
           number_text(std::get<double>(*r) / h) + " grid steps (below 2): too few surfels to average the staircase");
  const Report::Value* restricted = report.find("sheet_kernel_surfels");
  if (restricted && std::holds_alternative<long long>(*restricted) && std::get<long long>(*restricted) > 0)
    warn(std::to_string(std::get<long long>(*restricted)) + " surfels: the heat kernel's normal coherence is below " +
         number_text(sheet_kernel_coherence) + " (facing sheets, or a kernel wider than the curvature radius): H there "
         "sums the kernel over the surfel's own sheet only (sheet_kernel=True)");
  else if (const Report::Value* incoherent = report.find("incoherent_kernel_surfels"))
    if (std::holds_alternative<long long>(*incoherent) && std::get<long long>(*incoherent) > 0)
      warn(std::to_string(std::get<long long>(*incoherent)) +
           " surfels: the heat kernel mixes facing sheets or is wider than the curvature radius (normal coherence < 1/2): "
           "H there reflects the part's thickness more than its curvature (a smaller t, or estimator='icnc')");
  if (!return_report) return values;
  return py::make_tuple(values, to_dict(report));
}

/// A per-surfel record as a numpy array (n,), or None when it is empty.
template <class T>
py::object array_or_none(const std::vector<T>& values) {
  if (values.empty()) return py::none();
  py::array_t<T> out(py::ssize_t(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return std::move(out);
}

}  // namespace

void Surface::ensure_normals(const py::object& progress, bool local) {
  if (!surface.has_normals()) estimate(*this, "ii", {}, {}, {}, progress, std::nullopt, local && local_scales());
}

void bind_estimation(py::module_& m, Surface_class& c) {
  c.def(
      "normals",
      [](Surface& s, const std::string& estimator, std::optional<double> radius, std::optional<double> radius_k,
         std::optional<int> neighbors, const py::object& progress, std::optional<bool> normal_repair,
         std::optional<bool> local_scales) {
        const Surface_lock lock(s);
        estimate(s, estimator, radius, radius_k, neighbors, progress, normal_repair, local_scales);
        return per_surfel_xyz(s.surface, s.surface.normal_map());
      },
      py::arg("estimator") = "ii", py::arg("radius") = py::none(), py::arg("radius_k") = py::none(),
      py::arg("neighbors") = py::none(), py::arg("progress") = py::none(), py::arg("normal_repair") = py::none(),
      py::arg("local_scales") = py::none(), R"doc(
Estimates unit normals (n, 3), keeps them in the surface with the measures μ = a(s) |n̂ · n_s|
that the operators use, and returns them.

estimator: 'ii' (Integral Invariants, the default), 'trivial' (the surfel's own), 'jet' (CGAL jet
fitting), 'vcm' (Voronoi covariance measure) or 'true' (the known surface's, at its closest point).
radius (a length): of ii, vcm, jet; default R = K L^(2/3) h^(1/3) with K = radius_k (1.5 for ii).
neighbors: jet's neighbour count. progress: callable(what, fraction) for the II pass.
normal_repair (ii, default True): where the ball of radius R holds more than the surfel's own
sheet (a part or a gap thinner than R: no clear smallest direction, or an orientation that
disagrees with the surfel's side), estimate again with balls R/√2, R/2, ... down to 1.5 voxels;
normal_repairs() and normal_radii() say, per surfel, what was done and with which ball.
local_scales (ii; default True for the length-scale rule 'auto', without radius; the normals that
mean_curvature('cnc'|'icnc'|'ii'|'jet') estimates when none are set use them too, those of the
operators and of lh and rloc one L, as in the CLI): measures a
feature radius ρ per surfel on the normals (the radius of curvature ρ̂, or 0.7 κ̂/|∇Ĥ| or
0.7 sqrt(κ̂/|ΔĤ|) where shorter: κ̂ = 1/ρ̂, Ĥ cnc's estimate) and estimates them again with each
surfel's length ℓ = min(L, ρ) (rounded up to L 2^(-j/4), at least 2 voxels); cnc and icnc use
the balls of ℓ too, ii and jet those of ρ̂ alone (smaller balls make them worse).
feature_radii(), curvature_radii() and local_length_scales() give ρ, ρ̂ and ℓ;
normals_info the distribution of ℓ.
Ctrl-C stops the II pass (KeyboardInterrupt). Warns about repairs, fallbacks and massless surfels.
)doc");
  c.def(
      "normal_repairs",
      [](Surface& s) {
        const Surface_lock lock(s);
        return array_or_none(s.surface.normal_repairs());
      },
      "Per surfel (n,) uint8, how its II normal was obtained: 0 the ball of radius R, 1 a smaller ball, 2 the "
      "direction of the largest ball with a clear one, turned towards the surfel's own normal, 3 the surfel's own "
      "normal; None when the current normals are not II normals.");
  c.def(
      "normal_radii",
      [](Surface& s) {
        const Surface_lock lock(s);
        return array_or_none(s.surface.normal_radii());
      },
      "Per surfel (n,), the radius of the ball its II normal came from (a length; 0 where it is the surfel's own "
      "normal); None when the current normals are not II normals.");
  c.def(
      "curvature_radii",
      [](Surface& s) -> py::object {
        const Surface_lock lock(s);
        if (!s.surface.curvature_radii()) return py::none();
        return array_or_none(*s.surface.curvature_radii());
      },
      "Per surfel (n,), the radius of curvature ρ̂ measured on the normals before their local scales (a length; "
      "inf where flat): the ρ of ii's and jet's local lengths; None unless normals(local_scales=True).");
  c.def(
      "feature_radii",
      [](Surface& s) -> py::object {
        const Surface_lock lock(s);
        if (!s.surface.feature_radii()) return py::none();
        return array_or_none(*s.surface.feature_radii());
      },
      "Per surfel (n,), the feature radius ρ the current normals were estimated with, and cnc's and icnc's balls "
      "(a length: the radius of curvature, or the length over which the mean curvature varies where shorter); "
      "local_length_scales() is its ℓ; inf where flat). None unless normals(local_scales=True).");
  c.def(
      "local_length_scales",
      [](Surface& s) {
        const Surface_lock lock(s);
        return array_or_none(local_length_scales(s.surface, s.with_length_scale(Named_parameters())));
      },
      "Per surfel (n,), the length ℓ of the normals' and cnc's and icnc's radius rules (a length): min(L, ρ), ρ the "
      "feature radius, in steps of 2^(1/4) with local scales, the length scale L everywhere otherwise.");
  c.def(
      "measures",
      [](Surface& s) {
        const Surface_lock lock(s);
        s.ensure_normals(py::none());
        return per_surfel(s.surface, s.surface.measure_map());
      },
      "The surfel measures μ (n,), areas in the input's units squared, from the current normals "
      "(II normals with the defaults when none were estimated).");
  c.def_property_readonly(
      "normals_info",
      [](const Surface& s) -> py::object {
        const Surface_lock lock(s);
        if (!s.surface.has_normals()) return py::none();
        const Normals_info& i = s.surface.normals_info();
        py::dict d;
        d["estimator"] = i.estimator, d["radius"] = i.radius, d["fallbacks"] = i.fallbacks;
        d["area"] = i.area, d["massless"] = i.massless;
        if (i.estimator == "ii")
          d["repaired"] = i.repaired, d["oriented_by_trivial"] = i.oriented_by_trivial, d["smallest_radius"] = i.smallest_radius;
        if (i.local_scale_passes > 0) {
          d["local_scale_passes"] = i.local_scale_passes, d["least_local_length"] = i.least_local_length;
          d["median_local_length"] = i.median_local_length, d["largest_local_length"] = i.largest_local_length;
          d["reduced_local_length"] = i.reduced_local_length, d["smallest_local_length"] = i.smallest_local_length;
        }
        return d;
      },
      "What produced the current normals (estimator, radius, fallbacks, area = Σ μ, massless; for ii also repaired, "
      "oriented_by_trivial and smallest_radius: see normals()), or None.");
  c.def("mean_curvature", &mean_curvature, py::arg("estimator") = "icnc", py::arg("t") = py::none(),
        py::arg("c") = py::none(), py::arg("alpha") = py::none(), py::arg("radius") = py::none(),
        py::arg("radius_k") = py::none(), py::arg("return_report") = false, py::arg("progress") = py::none(),
        py::arg("kernel_coherence") = py::none(), py::arg("sheet_kernel") = py::none(), R"doc(
Mean curvature Ĥ per surfel (n,), in 1 / the input's length unit, positive on a sphere.

estimator: 'icnc' (interpolated corrected normal current, the default), 'cnc' (its constant
field), 'lh' (-1/2 n̂ · L_h x, the article's), 'ii' (Integral Invariants), 'jet' (CGAL jet
fitting), 'rloc' (R-LOC on Γ). Defaults as in
`dlap curvature`: t = c L^(2-α) h^α (c = 0.3, α = 1/3), radius L^(2/3) h^(1/3), ii radius
K = 2. The current normals orient it (II normals first when none). return_report=True returns
(H, dict of what the estimator used). kernel_coherence (lh): measure the kernel's normal
coherence in the same product (True), skip it (False), or by default when the cost model
expects at most 10 s more; surfels below 1/2 are counted in the report
(incoherent_kernel_surfels) and warned about (kernel_coherence() gives the values).
sheet_kernel (lh): True sums the kernel over each surfel's own sheet (the surfels reached along
the surface within the kernel's reach) where its coherence is below 0.9, leaving out the facing
sheet of a thin part or gap; L_h's own Ĥ elsewhere (reported: sheet_kernel_surfels).
)doc");
  m.def("mean_curvature_estimators", &mean_curvature_estimator_names, "The estimator names of mean_curvature().");
}

}  // namespace dlap::python
