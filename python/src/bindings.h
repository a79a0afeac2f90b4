// The Python module dlap (pybind11): what its source files share. Each file binds one stage
// of the pipeline: surface.cpp (inputs and the digital surface), estimation.cpp (normals,
// measures, curvature), operators.cpp (L_h and the classical Laplacians), applications.cpp
// (spectra, diffusion, geodesics); module.cpp ties them together and maps the errors.
#ifndef DLAP_PYTHON_BINDINGS_H
#define DLAP_PYTHON_BINDINGS_H

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dlap/io/mesh_input.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/support/named_parameters.h"
#include "dlap/support/report.h"
#include "dlap/surface/digital_surface.h"

namespace dlap::python {

namespace py = pybind11;

/// DigitalSurface of Python: the digital surface with what made it (the true surface of a
/// shape, formula or mesh input, for true normals and the projected operators) and the length
/// scale L chosen for the default radii and times (support/scale_rules.h).
struct Surface {
  Digital_surface surface;
  std::shared_ptr<const Implicit_shape> shape;  // shape and formula inputs
  std::shared_ptr<const Mesh_shape> mesh;       // mesh inputs
  std::string description;                      // e.g. "sphere", "image bunny-64.vol (vol)"
  std::string length_unit;                      // the file's unit ("mm", ...), empty when unknown
  std::optional<double> length_scale;           // L given (empty: the surface's own, 3V/A)
  std::string length_scale_rule = "auto";       // auto (local scales), global, article or given
  /// True when the II normals are estimated at local scales (the rule "auto").
  bool local_scales() const { return length_scale_rule == "auto"; }
  mutable std::recursive_mutex mutex;           // see Surface_lock
  mutable std::atomic<int> locks_held{0};       // Surface_locks taken outside progress callbacks

  /// `np` with L when one was chosen (the library's default is the surface's own L).
  Named_parameters with_length_scale(Named_parameters np) const {
    if (length_scale && !np.length_scale_value()) np = np.length_scale(*length_scale);
    return np;
  }
  /// L as the estimators use it.
  double used_length_scale() const { return length_scale ? *length_scale : surface.length_scale(); }
  /// ξ, the projection onto the true surface; empty for images.
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> projection() const;
  /// II normals with the defaults when no normals were estimated yet (every operator and
  /// curvature estimator needs μ and orienting normals), at one L or, `local` (the estimators
  /// that read balls, under the rule "auto"), at local scales; `progress` as Python_progress.
  void ensure_normals(const py::object& progress, bool local = false);
};

/// How many Python progress callbacks run on this thread now (Python_progress::check).
int& progress_callbacks_running();

/// Serializes the methods of one DigitalSurface across Python threads (they release the GIL
/// while they compute, and estimators add face properties to the mesh). Taken with the GIL
/// released, so that a thread waiting for it never blocks one that needs the GIL; recursive, for
/// methods that call others. A progress callback that calls a method of a surface whose
/// computation is running (the one it reports, or another one) gets a RuntimeError: on the
/// computing thread it would change the surface under the computation, on another it would
/// wait for a computation that waits for it.
class Surface_lock {
 public:
  explicit Surface_lock(const Surface& s) : s_(s), in_callback_(progress_callbacks_running() > 0) {
    if (in_callback_ && s.locks_held.load() > 0)
      throw std::runtime_error(
          "DigitalSurface: a progress callback called a method of a surface whose computation is still running "
          "(the one it reports?); call it after that computation returns");
    {
      py::gil_scoped_release release;
      lock_ = std::unique_lock<std::recursive_mutex>(s.mutex);
    }
    if (!in_callback_) s.locks_held.fetch_add(1);
  }
  ~Surface_lock() {
    if (!in_callback_) s_.locks_held.fetch_sub(1);
  }
  Surface_lock(const Surface_lock&) = delete;
  Surface_lock& operator=(const Surface_lock&) = delete;

 private:
  const Surface& s_;
  bool in_callback_;  // taken by a method a progress callback called (its nested locks too)
  std::unique_lock<std::recursive_mutex> lock_;
};

/// A Python progress callback `progress(what, fraction)` and Ctrl-C, for dlap's long
/// computations that run with the GIL released. callback() gives the library's callback (named
/// parameter `callback`): it takes the GIL, calls the Python callback (when given), checks for
/// signals, and cancels the computation when the callback raised or Ctrl-C was pressed;
/// rethrow() then raises that Python exception (KeyboardInterrupt for Ctrl-C).
class Python_progress {
 public:
  explicit Python_progress(py::object callback) : callback_(std::move(callback)) {}
  Python_progress(const Python_progress&) = delete;
  Python_progress& operator=(const Python_progress&) = delete;
  /// The library callback for the stage `what`; returns false to cancel. Any thread.
  std::function<bool(double)> callback(std::string what);
  /// Reports `what` at `fraction` (NaN: unknown) and checks for Ctrl-C; throws Cancelled
  /// when the computation must stop. Any thread, GIL released.
  void report(const std::string& what, double fraction);
  /// Whether a Python exception stopped the computation.
  bool cancelled() const { return cancelled_; }
  /// Raises the stored Python exception (call with the GIL held) when cancelled.
  void rethrow_if_cancelled();

  /// Thrown through the library by report() to stop a computation that has no callback of its own.
  struct Cancelled {};

 private:
  bool check(const std::string& what, double fraction);  // with the GIL

  py::object callback_;
  std::atomic<bool> cancelled_{false};
  std::unique_ptr<py::error_already_set> error_;
};

/// Runs `work` with the GIL released and the progress bridge: cancellation by the library
/// (an Error after a false callback) or by Cancelled becomes the Python exception that caused it.
template <class Work>
auto run_released(Python_progress& progress, Work&& work) -> decltype(work()) {
  try {
    py::gil_scoped_release release;
    return work();
  } catch (const Python_progress::Cancelled&) {
    progress.rethrow_if_cancelled();
    throw;
  } catch (const Error&) {
    progress.rethrow_if_cancelled();
    throw;
  }
}

/// A Report as a dict (values: bool, int, float or str).
py::dict to_dict(const Report& report);

/// One value per surfel as a float64 array of shape (n,) (a copy of the face property).
template <class Map>
py::array_t<double> per_surfel(const Digital_surface& surface, const Map& map) {
  const std::size_t n = surface.number_of_surfels();
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  auto w = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < n; ++i) w(static_cast<py::ssize_t>(i)) = map[Digital_surface::face(i)];
  return out;
}

/// Three coordinates per surfel, shape (n, 3) float64, from a face map of Point_3 or Vector_3.
template <class Map>
py::array_t<double> per_surfel_xyz(const Digital_surface& surface, const Map& map) {
  const std::size_t n = surface.number_of_surfels();
  py::array_t<double> out({py::ssize_t(n), py::ssize_t(3)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = map[Digital_surface::face(i)];
    w(py::ssize_t(i), 0) = p.x(), w(py::ssize_t(i), 1) = p.y(), w(py::ssize_t(i), 2) = p.z();
  }
  return out;
}

/// The vertex positions of a mesh without removed elements, (nv, 3) float64 (row i: vertex i).
py::array_t<double> vertex_array(const Surface_mesh& mesh);
/// Its faces as vertex indices, (nf, corners) int64 (every face has `corners` vertices).
py::array_t<std::int64_t> face_array(const Surface_mesh& mesh, int corners);

/// A float64 array of shape (n,) or (n, k) as an n x k matrix; ValueError naming `what` for
/// another first dimension or more than two dimensions.
Eigen::MatrixXd matrix_of(const py::array_t<double, py::array::forcecast>& values, std::size_t n, const std::string& what);
/// `m` (n x k) back in the shape of `like`: (n,) when `like` had one dimension.
py::array shaped_like(Eigen::MatrixXd m, const py::array& like);

/// The Python class DigitalSurface; each bind_* adds its stage's methods.
using Surface_class = py::class_<Surface, std::shared_ptr<Surface>>;
Surface_class bind_surface(py::module_& m);
void bind_estimation(py::module_& m, Surface_class& c);
void bind_operators(py::module_& m, Surface_class& c);
void bind_applications(py::module_& m, Surface_class& c);

}  // namespace dlap::python

#endif
