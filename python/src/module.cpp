// The module _dlap (imported by the package dlap): error mapping, the progress bridge and the
// array helpers the bindings share.
#include <cmath>
#include <limits>

#include "bindings.h"
#include "dlap/support/errors.h"

namespace dlap::python {

std::function<bool(double)> Python_progress::callback(std::string what) {
  return [this, what = std::move(what)](double fraction) {
    if (cancelled_) return false;
    py::gil_scoped_acquire acquire;
    return check(what, fraction);
  };
}

void Python_progress::report(const std::string& what, double fraction) {
  if (!cancelled_) {
    py::gil_scoped_acquire acquire;
    if (check(what, fraction)) return;
  }
  throw Cancelled{};
}

int& progress_callbacks_running() {
  thread_local int running = 0;
  return running;
}

bool Python_progress::check(const std::string& what, double fraction) {
  if (cancelled_) return false;
  try {
    // Ctrl-C: Python's handler only sets a flag; running it here raises KeyboardInterrupt.
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (callback_ && !callback_.is_none()) {
      struct Running {
        Running() { ++progress_callbacks_running(); }
        ~Running() { --progress_callbacks_running(); }
      } running;
      callback_(what, fraction);
    }
    return true;
  } catch (py::error_already_set& e) {
    if (!cancelled_.exchange(true)) error_ = std::make_unique<py::error_already_set>(std::move(e));
    return false;
  }
}

void Python_progress::rethrow_if_cancelled() {
  if (!cancelled_ || !error_) return;
  std::unique_ptr<py::error_already_set> error = std::move(error_);
  throw std::move(*error);
}

py::array_t<double> vertex_array(const Surface_mesh& mesh) {
  py::array_t<double> out({py::ssize_t(mesh.number_of_vertices()), py::ssize_t(3)});
  auto w = out.mutable_unchecked<2>();
  for (Vertex_index v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    const py::ssize_t i = py::ssize_t(std::size_t(v));
    w(i, 0) = p.x(), w(i, 1) = p.y(), w(i, 2) = p.z();
  }
  return out;
}

py::array_t<std::int64_t> face_array(const Surface_mesh& mesh, int corners) {
  py::array_t<std::int64_t> out({py::ssize_t(mesh.number_of_faces()), py::ssize_t(corners)});
  auto w = out.mutable_unchecked<2>();
  for (Face_index f : mesh.faces()) {
    int j = 0;
    for (Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) w(py::ssize_t(std::size_t(f)), j++) = std::int64_t(std::size_t(v));
  }
  return out;
}

py::dict to_dict(const Report& report) {
  py::dict d;
  for (const Report::Entry& e : report.entries())
    std::visit([&](const auto& v) { d[py::str(e.first)] = py::cast(v); }, e.second);
  return d;
}

Eigen::MatrixXd matrix_of(const py::array_t<double, py::array::forcecast>& values, std::size_t n, const std::string& what) {
  if (values.ndim() != 1 && values.ndim() != 2)
    throw Input_error(what + " must have shape (" + std::to_string(n) + ",) or (" + std::to_string(n) + ", k); got " +
                      std::to_string(values.ndim()) + " dimensions");
  if (std::size_t(values.shape(0)) != n)
    throw Input_error(what + " must have " + std::to_string(n) + " rows (one per site); got " +
                      std::to_string(values.shape(0)));
  const py::ssize_t k = values.ndim() == 2 ? values.shape(1) : 1;
  if (k < 1) throw Input_error(what + " has no column");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k));
  if (values.ndim() == 1) {
    auto r = values.unchecked<1>();
    for (py::ssize_t i = 0; i < py::ssize_t(n); ++i) m(i, 0) = r(i);
  } else {
    auto r = values.unchecked<2>();
    for (py::ssize_t i = 0; i < py::ssize_t(n); ++i)
      for (py::ssize_t j = 0; j < k; ++j) m(i, j) = r(i, j);
  }
  if (!m.allFinite()) throw Input_error(what + " has a NaN or infinite value");
  return m;
}

py::array shaped_like(Eigen::MatrixXd m, const py::array& like) {
  if (like.ndim() == 1) {
    Eigen::VectorXd v = m.col(0);
    return py::cast(std::move(v));
  }
  return py::cast(std::move(m));
}

}  // namespace dlap::python

PYBIND11_MODULE(_dlap, m) {
  namespace py = pybind11;
  using namespace dlap::python;
  m.doc() = "dlap's compiled core; use the package dlap (see help(dlap)).";
  m.attr("__version__") = DLAP_VERSION_STRING;
  // dlap's errors: InputError is a ValueError (bad input or parameter), ResourceError a
  // MemoryError (the memory limit, DLAP_MEMORY_LIMIT), Error a RuntimeError (the rest).
  static py::exception<dlap::Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<dlap::Input_error> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<dlap::Resource_error> resource_error(m, "ResourceError", PyExc_MemoryError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const dlap::Input_error& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const dlap::Resource_error& e) {
      PyErr_SetString(resource_error.ptr(), e.what());
    } catch (const dlap::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
  Surface_class surface = bind_surface(m);
  bind_estimation(m, surface);
  bind_operators(m, surface);
  bind_applications(m, surface);
  // Shown as dlap.X (the package re-exports them), not dlap._dlap.X.
  for (const char* name : {"Error", "InputError", "ResourceError", "DigitalSurface", "HeatLaplacian", "SurfaceOperator"})
    m.attr(name).attr("__module__") = "dlap";
}
