// DigitalSurface: from a numpy volume, a shape, a formula, an image or mesh file, or mesh
// arrays; its geometry as arrays; writing it with per-surfel values.
#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <limits>

#include "bindings.h"
#include "dlap/io/mesh_output.h"
#include "dlap/io/volume_io.h"
#include "dlap/volume/digitization.h"

namespace dlap::python {

std::function<Eigen::Vector3d(const Eigen::Vector3d&)> Surface::projection() const {
  if (shape) {
    auto s = shape;
    return [s](const Eigen::Vector3d& x) { return s->project(x); };
  }
  if (mesh) {
    auto m = mesh;
    return [m](const Eigen::Vector3d& x) { return m->project(x); };
  }
  return {};
}

namespace {

using Surface_ptr = std::shared_ptr<Surface>;

std::array<double, 3> spacing_of(const py::object& spacing, const std::string& what) {
  std::array<double, 3> s{};
  if (py::isinstance<py::float_>(spacing) || py::isinstance<py::int_>(spacing)) {
    s.fill(spacing.cast<double>());
  } else {
    const std::vector<double> v = spacing.cast<std::vector<double>>();
    if (v.size() != 3) throw Input_error(what + ": give one voxel size or three (sx, sy, sz)");
    std::copy(v.begin(), v.end(), s.begin());
  }
  for (double x : s)
    if (!(x > 0) || !std::isfinite(x)) throw Input_error(what + ": a voxel size must be a positive finite number");
  return s;
}

std::array<double, 3> point_of(const py::object& point, const std::string& what) {
  const std::vector<double> v = point.cast<std::vector<double>>();
  if (v.size() != 3) throw Input_error(what + ": give three coordinates (x, y, z)");
  for (double x : v)
    if (!std::isfinite(x)) throw Input_error(what + ": coordinates must be finite");
  return {v[0], v[1], v[2]};
}

/// The voxel size of a digitized input: `spacing` when given, else h (default `default_h`).
std::array<double, 3> digitization_spacing(const py::object& h, const py::object& spacing, double default_h) {
  if (!h.is_none() && !spacing.is_none()) throw Input_error("h and spacing both give the voxel size: give one");
  if (!spacing.is_none()) return spacing_of(spacing, "spacing");
  const double step = h.is_none() ? default_h : h.cast<double>();
  if (!(step > 0) || !std::isfinite(step)) throw Input_error("h must be a positive finite number");
  return {step, step, step};
}

Adjacency adjacency_of(int adjacency) {
  if (adjacency == 6) return Adjacency::interior_6;
  if (adjacency == 18) return Adjacency::interior_18;
  throw Input_error("adjacency must be 6 (6-connected inside, the default) or 18");
}

/// L of the default radii and times: "auto" (the surface's 3V/A, with local scales), "global"
/// (3V/A for the whole surface), "article" (1: the article's rules in the input's units) or a length.
void choose_length_scale(Surface& s, const py::object& length_scale) {
  if (py::isinstance<py::str>(length_scale)) {
    const std::string rule = length_scale.cast<std::string>();
    if (rule == "auto") return;
    if (rule == "global") {
      s.length_scale_rule = "global";
      return;
    }
    if (rule != "article") throw Input_error("length_scale must be 'auto', 'global', 'article' or a length; got '" + rule + "'");
    s.length_scale = 1.0;
    s.length_scale_rule = "article";
    return;
  }
  const double L = length_scale.cast<double>();
  if (!(L > 0) || !std::isfinite(L)) throw Input_error("length_scale must be a positive finite length");
  s.length_scale = L;
  s.length_scale_rule = "given";
}

Surface_ptr make_surface(Binary_volume<> volume, int adjacency, const py::object& length_scale, std::string description) {
  auto s = std::make_shared<Surface>();
  Digital_surface_options options;
  options.adjacency = adjacency_of(adjacency);
  {
    py::gil_scoped_release release;
    s->surface = Digital_surface(std::move(volume), options);
  }
  s->description = std::move(description);
  choose_length_scale(*s, length_scale);
  return s;
}

Voxel_selection selection_of(double lower, double upper, const std::optional<std::vector<double>>& labels) {
  if (labels) return Voxel_selection::labels_of(*labels);
  return Voxel_selection(lower, upper);
}

// A numpy array indexed [x, y, z] into a binary volume: voxel (i, j, k) is inside when its
// value is selected. Any strides; the GIL is released while it is read.
template <class T>
Binary_volume<> volume_from(const py::array& array, const std::array<double, 3>& spacing,
                            const std::array<double, 3>& origin, const Voxel_selection& selection) {
  const auto typed = py::array_t<T>::ensure(array);
  if (!typed) throw Input_error("volume: cannot read the array as " + std::string(py::str(py::dtype::of<T>())));
  auto r = typed.template unchecked<3>();
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) {
    if (r.shape(a) < 1 || r.shape(a) > INT_MAX / 2) throw Input_error("volume: every dimension must be between 1 and 2^30");
    dims[a] = int(r.shape(a));
  }
  Binary_volume<> volume({0, 0, 0}, dims, spacing, origin);
  std::size_t selected = 0;
  {
    py::gil_scoped_release release;
    const std::size_t nx = std::size_t(dims[0]), ny = std::size_t(dims[1]);
    for (py::ssize_t i = 0; i < r.shape(0); ++i)
      for (py::ssize_t j = 0; j < r.shape(1); ++j)
        for (py::ssize_t k = 0; k < r.shape(2); ++k)
          if (selection.selects(double(r(i, j, k)))) {
            volume.set_at(std::size_t(i) + nx * (std::size_t(j) + ny * std::size_t(k)), true);
            ++selected;
          }
  }
  if (selected == 0) throw Input_error("volume: no voxel has a value in " + selection.describe());
  return volume;
}

Binary_volume<> volume_from_array(const py::array& array, const std::array<double, 3>& spacing,
                                  const std::array<double, 3>& origin, const Voxel_selection& selection) {
  if (array.ndim() != 3)
    throw Input_error("volume must be a 3-D array indexed [x, y, z]; got " + std::to_string(array.ndim()) + " dimensions");
  const char kind = array.dtype().kind();
  const py::ssize_t size = array.dtype().itemsize();
  if (kind == 'b') return volume_from<bool>(array, spacing, origin, selection);
  if (kind == 'u' && size == 1) return volume_from<std::uint8_t>(array, spacing, origin, selection);
  if (kind == 'u' && size == 2) return volume_from<std::uint16_t>(array, spacing, origin, selection);
  if (kind == 'u' && size == 4) return volume_from<std::uint32_t>(array, spacing, origin, selection);
  if (kind == 'u' && size == 8) return volume_from<std::uint64_t>(array, spacing, origin, selection);
  if (kind == 'i' && size == 1) return volume_from<std::int8_t>(array, spacing, origin, selection);
  if (kind == 'i' && size == 2) return volume_from<std::int16_t>(array, spacing, origin, selection);
  if (kind == 'i' && size == 4) return volume_from<std::int32_t>(array, spacing, origin, selection);
  if (kind == 'i' && size == 8) return volume_from<std::int64_t>(array, spacing, origin, selection);
  if (kind == 'f' && size == 4) return volume_from<float>(array, spacing, origin, selection);
  if (kind == 'f' && size == 8) return volume_from<double>(array, spacing, origin, selection);
  throw Input_error("volume: dtype " + std::string(py::str(array.dtype())) +
                    " is not supported (bool, integers, float32 or float64)");
}

bool is_mesh_file(std::string path) {
  for (char& c : path) c = char(std::tolower(static_cast<unsigned char>(c)));
  for (const char* suffix : {".off", ".ply", ".obj"})
    if (path.size() >= 4 && path.compare(path.size() - 4, 4, suffix) == 0) return true;
  return false;
}

// The surface of a shape's Gauss digitization (GIL released); the caller records the shape.
template <class Shape>
Surface_ptr digitized_surface(const Shape& shape, const std::array<double, 3>& spacing, int adjacency,
                              const py::object& length_scale, const std::string& description) {
  Binary_volume<> volume;
  {
    py::gil_scoped_release release;
    volume = gauss_digitize(shape, spacing);
  }
  return make_surface(std::move(volume), adjacency, length_scale, description);
}

Surface_ptr from_implicit_shape(std::shared_ptr<const Implicit_shape> shape, const py::object& h, const py::object& spacing,
                                int adjacency, const py::object& length_scale, const std::string& description) {
  Surface_ptr surface = digitized_surface(*shape, digitization_spacing(h, spacing, default_shape_step), adjacency,
                                          length_scale, description);
  surface->shape = std::move(shape);
  return surface;
}

Surface_ptr from_closed_mesh(Surface_mesh closed, const py::object& h, const py::object& spacing, int adjacency,
                             const py::object& length_scale, const std::string& description) {
  auto shape = std::make_shared<const Mesh_shape>(std::move(closed));
  Surface_ptr surface = digitized_surface(*shape, digitization_spacing(h, spacing, default_mesh_step(shape->bounding_box())),
                                          adjacency, length_scale, description);
  surface->mesh = std::move(shape);
  return surface;
}

// box=((x, y, z), (nx, ny, nz)): the first voxel and the voxel counts of a box of the image.
std::optional<Voxel_box> box_of(const py::object& box) {
  if (box.is_none()) return std::nullopt;
  const auto parts = py::cast<std::vector<std::vector<long long>>>(box);
  if (parts.size() != 2 || parts[0].size() != 3 || parts[1].size() != 3)
    throw Input_error("box: expected ((x, y, z), (nx, ny, nz)), the first voxel and the voxel counts");
  Voxel_box b;
  for (int a = 0; a < 3; ++a) {
    if (parts[1][a] <= 0 || parts[1][a] > std::numeric_limits<int>::max())
      throw Input_error("box: the voxel counts must be positive");
    b.lower[a] = parts[0][a];
    b.dims[a] = int(parts[1][a]);
  }
  return b;
}

Surface_ptr from_image_file(const std::string& path, const py::object& h, const py::object& spacing,
                            const py::object& origin, const Voxel_selection& selection, int adjacency,
                            const py::object& length_scale, const py::object& box) {
  Image_info info;
  Binary_volume<> volume;
  const std::optional<Voxel_box> part = box_of(box);
  {
    py::gil_scoped_release release;
    volume = read_voxel_image(path, selection, &info, part);
  }
  if (info.selected_voxels == 0)
    throw Input_error(path + ": no voxel has a value in " + selection.describe() + " (the image's values range over [" +
                      std::to_string(info.min_value) + ", " + std::to_string(info.max_value) + "])");
  std::array<double, 3> s = info.spacing;
  const bool given = !h.is_none() || !spacing.is_none();
  if (given) s = digitization_spacing(h, spacing, 1.0);
  if (!given && !info.axis_aligned)
    throw Input_error(path + ": the voxel axes are oblique (" + std::to_string(info.largest_axis_angle) +
                      " degrees from the world axes); dlap needs axis-aligned voxels: resample the image, or give "
                      "spacing (and origin) to work in the voxel grid's own frame");
  std::array<double, 3> o = info.axis_aligned ? info.origin : std::array<double, 3>{0, 0, 0};
  if (!origin.is_none()) o = point_of(origin, "origin");
  volume.set_geometry(s, o);
  Surface_ptr surface = make_surface(std::move(volume), adjacency, length_scale, "image " + path + " (" + info.format + ")");
  if (!given) surface->length_unit = info.length_unit;
  return surface;
}

py::array_t<double> centroids_of(const Surface& s) {
  const Surface_lock lock(s);
  return per_surfel_xyz(s.surface, s.surface.centroid_map());
}

py::array_t<double> vertices_of(const Surface& s) {
  const Surface_lock lock(s);
  return vertex_array(s.surface.mesh());
}

py::array_t<std::int64_t> faces_of(const Surface& s) {
  const Surface_lock lock(s);
  return face_array(s.surface.mesh(), 4);
}

py::array_t<std::int64_t> surfels_of(const Surface& s) {
  const Surface_lock lock(s);
  const std::size_t n = s.surface.number_of_surfels();
  py::array_t<std::int64_t> out({py::ssize_t(n), py::ssize_t(5)});
  auto w = out.mutable_unchecked<2>();
  const auto cells = s.surface.surfel_map();
  for (std::size_t i = 0; i < n; ++i) {
    const Surfel& c = cells[Digital_surface::face(i)];
    const py::ssize_t r = py::ssize_t(i);
    w(r, 0) = c.voxel[0], w(r, 1) = c.voxel[1], w(r, 2) = c.voxel[2], w(r, 3) = c.axis, w(r, 4) = c.sign;
  }
  return out;
}

bool is_property_name(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Writes the quads with the values as face properties (one column: NAME; k columns: NAME_0 ...).
void write_surface(Surface& s, const std::string& path, bool ascii, const std::string& comment, const py::kwargs& values) {
  const Surface_lock lock(s);
  Surface_mesh& mesh = s.surface.mesh();
  std::string lower = path;
  for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
  const bool ply = lower.size() >= 4 && lower.compare(lower.size() - 4, 4, ".ply") == 0;
  if (!ply && values.size() > 0)
    throw Input_error("cannot write " + path + ": per-surfel values are written as PLY face properties; give a .ply file");
  std::vector<Surface_mesh::Property_map<Face_index, double>> added;
  auto add = [&](const std::string& name, const Eigen::VectorXd& column) {
    const auto [map, created] = mesh.add_property_map<Face_index, double>("f:" + name);
    if (!created) throw Input_error("write: the value name '" + name + "' is taken (the surface writes it already)");
    added.push_back(map);
    for (Face_index f : mesh.faces()) map[f] = column[Eigen::Index(std::size_t(f))];
  };
  try {
    for (auto item : values) {
      const std::string name = py::str(item.first);
      if (!is_property_name(name)) throw Input_error("write: '" + name + "' is not a valid property name");
      const auto array = py::array_t<double, py::array::forcecast>::ensure(item.second);
      if (!array) throw Input_error("write: " + name + " is not an array of numbers");
      const Eigen::MatrixXd m = matrix_of(array, s.surface.number_of_surfels(), "write: " + name);
      if (m.cols() == 1)
        add(name, m.col(0));
      else
        for (Eigen::Index j = 0; j < m.cols(); ++j) add(name + "_" + std::to_string(j), m.col(j));
    }
    {
      py::gil_scoped_release release;
      write_mesh(path, mesh, ascii, comment.empty() ? "dlap (Python): " + s.description : comment);
    }
  } catch (...) {
    for (auto& map : added) mesh.remove_property_map(map);
    throw;
  }
  for (auto& map : added) mesh.remove_property_map(map);
}

constexpr double infinity = std::numeric_limits<double>::infinity();

}  // namespace

Surface_class bind_surface(py::module_& m) {
  Surface_class c(m, "DigitalSurface", R"doc(
The digital surface ∂_h M of a voxel set: one quad per surfel (face i = surfel i), in the
physical units of the input (lengths in the unit of the voxel size, areas in its square).

Construct it from a numpy volume, or with from_shape, from_formula, from_file, from_mesh.
The estimators and operators read what they need from it; normals() stores the normals and
the measures μ that the operators use (II normals with the defaults when none were chosen).
)doc");
  c.def(py::init([](const py::array& volume, const py::object& spacing, const py::object& origin, double lower,
                    double upper, std::optional<std::vector<double>> labels, int adjacency, const py::object& length_scale) {
          const Voxel_selection selection = selection_of(lower, upper, labels);
          return make_surface(volume_from_array(volume, spacing_of(spacing, "spacing"), point_of(origin, "origin"), selection),
                              adjacency, length_scale, "numpy volume");
        }),
        py::arg("volume"), py::arg("spacing") = 1.0, py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("lower") = 1.0, py::arg("upper") = infinity, py::arg("labels") = py::none(), py::arg("adjacency") = 6,
        py::arg("length_scale") = "auto", R"doc(
The surface of the voxels of `volume` (a 3-D numpy array indexed [x, y, z]; bool, integer or
float; any strides) whose value v is selected: lower <= v <= upper (default v >= 1: True, or the
nonzero labels of a uint8 image), or v in `labels` when given.

spacing: voxel size (one number, or (sx, sy, sz) for anisotropic voxels), a length.
origin: position of the centre of voxel [0, 0, 0].
adjacency: 6 (6-connected inside, 18-connected outside; default) or 18.
length_scale: L of the default radii and times: 'auto' (3V/A of the shape; the II normals and the
cnc, icnc, ii and jet balls then use at each surfel min(L, ρ), ρ its radius of curvature: local scales),
'global' (3V/A for the whole surface), 'article' (1, the article's rules in the input's units) or a
length.
)doc");
  c.def_static("from_shape",
               [](const std::string& name, const py::object& h, const std::vector<double>& params, const py::object& spacing,
                  int adjacency, const py::object& length_scale) {
                 return from_implicit_shape(make_shape(name, params), h, spacing, adjacency, length_scale, name);
               },
               py::arg("name"), py::arg("h") = py::none(), py::arg("params") = std::vector<double>{},
               py::arg("spacing") = py::none(), py::arg("adjacency") = 6, py::arg("length_scale") = "auto", R"doc(
Gauss digitization of a built-in shape at voxel size h (default 0.1), or `spacing` (sx, sy, sz).

name and params: 'sphere' [] (unit ball), [r] or [cx, cy, cz, r]; 'ellipsoid' [a, b, c] or
[cx, cy, cz, a, b, c]; 'torus' [R, r] or [cx, cy, cz, R, r]; 'goursat' [] or [a, b, c].
The true surface is known: normals('true'), the projected operators and errors use it.
)doc");
  c.def_static("from_formula",
               [](const std::string& formula, const py::object& h, const std::optional<std::vector<double>>& bbox,
                  const py::object& spacing, int adjacency, const py::object& length_scale) {
                 std::optional<Bounding_box> box;
                 if (bbox) {
                   if (bbox->size() != 6) throw Input_error("bbox: give (xmin, ymin, zmin, xmax, ymax, zmax)");
                   Bounding_box b;
                   b.min = Eigen::Vector3d((*bbox)[0], (*bbox)[1], (*bbox)[2]);
                   b.max = Eigen::Vector3d((*bbox)[3], (*bbox)[4], (*bbox)[5]);
                   box = b;
                 }
                 return from_implicit_shape(std::make_shared<const Formula_shape>(formula, box), h, spacing, adjacency,
                                            length_scale, "formula " + formula);
               },
               py::arg("formula"), py::arg("h") = py::none(), py::arg("bbox") = py::none(), py::arg("spacing") = py::none(),
               py::arg("adjacency") = 6, py::arg("length_scale") = "auto", R"doc(
Gauss digitization of {F <= 0} for a formula F in x, y, z (muParser syntax, e.g.
'x^4+y^4+z^4-1') at voxel size h (default 0.1). bbox: (xmin, ymin, zmin, xmax, ymax, zmax),
found by sampling when absent.
)doc");
  c.def_static("from_file",
               [](const std::string& path, const py::object& h, const py::object& spacing, const py::object& origin,
                  double lower, double upper, std::optional<std::vector<double>> labels, int adjacency,
                  const py::object& length_scale, const py::object& box) {
                 if (is_mesh_file(path)) {
                   if (!origin.is_none() || lower != 1.0 || upper != infinity || labels || !box.is_none())
                     throw Input_error("origin, lower, upper, labels and box apply to voxel images, not to the mesh " + path);
                   Surface_mesh closed;
                   {
                     py::gil_scoped_release release;
                     closed = read_closed_mesh(path);
                   }
                   return from_closed_mesh(std::move(closed), h, spacing, adjacency, length_scale, "mesh " + path);
                 }
                 return from_image_file(path, h, spacing, origin, selection_of(lower, upper, labels), adjacency, length_scale,
                                        box);
               },
               py::arg("path"), py::arg("h") = py::none(), py::arg("spacing") = py::none(), py::arg("origin") = py::none(),
               py::arg("lower") = 1.0, py::arg("upper") = infinity, py::arg("labels") = py::none(), py::arg("adjacency") = 6,
               py::arg("length_scale") = "auto", py::arg("box") = py::none(), R"doc(
A voxel image (.vol .pgm3d .nii .nii.gz .nrrd .nhdr .mha .mhd .tif .h5 ...: the formats of
`dlap --help`) or a closed mesh (.off .ply .obj, digitized at h, default: the longest side of its
box / 64). Images keep the file's voxel size and origin (its unit: length_unit) unless h or
spacing is given; voxels are selected as in DigitalSurface(): lower <= v <= upper, or v in labels.
box=((x, y, z), (nx, ny, nz)) reads only that box of an image (voxel indices along the world's
x, y, z): the surface of the box's voxels, at their places in the whole image; only the box's part
of the file is read where the format allows (raw payloads, TIFF pages, HDF5 hyperslabs).
)doc");
  c.def_static("from_mesh",
               [](const py::array_t<double, py::array::forcecast>& vertices, const py::array_t<std::int64_t, py::array::forcecast>& faces,
                  const py::object& h, const py::object& spacing, int adjacency, const py::object& length_scale) {
                 if (vertices.ndim() != 2 || vertices.shape(1) != 3) throw Input_error("vertices must have shape (nv, 3)");
                 if (faces.ndim() != 2 || faces.shape(1) < 3) throw Input_error("faces must have shape (nf, k), k >= 3 vertex indices");
                 std::vector<Point_3> points;
                 auto v = vertices.unchecked<2>();
                 for (py::ssize_t i = 0; i < v.shape(0); ++i) points.emplace_back(v(i, 0), v(i, 1), v(i, 2));
                 std::vector<std::vector<std::size_t>> polygons(std::size_t(faces.shape(0)));
                 auto f = faces.unchecked<2>();
                 for (py::ssize_t i = 0; i < f.shape(0); ++i)
                   for (py::ssize_t j = 0; j < f.shape(1); ++j) {
                     if (f(i, j) < 0) throw Input_error("faces: index " + std::to_string(f(i, j)) + " is negative");
                     polygons[std::size_t(i)].push_back(std::size_t(f(i, j)));
                   }
                 Surface_mesh closed;
                 {
                   py::gil_scoped_release release;
                   closed = make_closed_mesh(std::move(points), std::move(polygons), "the mesh arrays");
                 }
                 return from_closed_mesh(std::move(closed), h, spacing, adjacency, length_scale, "mesh arrays");
               },
               py::arg("vertices"), py::arg("faces"), py::arg("h") = py::none(), py::arg("spacing") = py::none(),
               py::arg("adjacency") = 6, py::arg("length_scale") = "auto", R"doc(
Gauss digitization of the volume bounded by a closed mesh: vertices (nv, 3) float, faces
(nf, k) vertex indices (triangles, quads, ...), repaired as mesh files are (welding,
orientation, seams). h: voxel size (default: the longest side of the box / 64).
)doc");

  c.def_property_readonly("number_of_surfels", [](const Surface& s) { return s.surface.number_of_surfels(); },
                          "Number of surfels n (faces of the quad mesh).");
  c.def("__len__", [](const Surface& s) { return s.surface.number_of_surfels(); });
  c.def_property_readonly("vertices", &vertices_of, "Pointel positions (nv, 3) float64 (a pointel shared by "
                                                     "separate umbrellas is several vertices).");
  c.def_property_readonly("faces", &faces_of, "The quads (n, 4) int64, counter-clockwise seen from outside.");
  c.def_property_readonly("surfels", &surfels_of,
                          "Surfel i as (x, y, z, axis, sign) int64 (n, 5): the inside voxel [x, y, z] and the "
                          "face toward voxel + sign e_axis.");
  c.def("centroids", &centroids_of, "Surfel centroids ṡ (n, 3) float64.");
  c.def_property_readonly("h", [](const Surface& s) { return s.surface.sampling_step(); },
                          "The grid step h of the rules: the voxel size (the largest one for anisotropic voxels).");
  c.def_property_readonly("spacing", [](const Surface& s) { return s.surface.grid().spacing; }, "Voxel sizes (sx, sy, sz).");
  c.def_property_readonly("origin", [](const Surface& s) { return s.surface.grid().origin; },
                          "Position of the centre of voxel [0, 0, 0].");
  c.def_property_readonly("length_scale", &Surface::used_length_scale,
                          "L of the default radii and times (a length; 3V/A for 'auto').");
  c.def_property_readonly("length_scale_rule", [](const Surface& s) { return s.length_scale_rule; },
                          "'auto', 'global', 'article' or 'given'.");
  c.def_property_readonly("digital_area", [](const Surface& s) { return s.surface.digital_area(); },
                          "Σ of the surfels' areas (a staircase area, larger than the true area).");
  c.def_property_readonly("description", [](const Surface& s) { return s.description; });
  c.def_property_readonly("length_unit", [](const Surface& s) { return s.length_unit; },
                          "The unit a file names for its voxel size ('mm', ...); '' when unknown.");
  c.def_property_readonly("has_true_surface", [](const Surface& s) { return bool(s.shape || s.mesh); },
                          "True for shape, formula and mesh inputs (true normals, projected operators).");
  c.def_property_readonly("euler_characteristic", [](const Surface& s) { return euler_characteristic(s.surface.mesh()); });
  c.def("write", &write_surface, py::arg("path"), py::arg("ascii") = false, py::arg("comment") = "", R"doc(
Writes the quads to `path` (.ply or .off), atomically. Keyword arguments are per-surfel values,
shape (n,) or (n, k), written as PLY face properties (k columns: NAME_0 ... NAME_k-1), e.g.
s.write('out.ply', H=H, phi=vectors[:, :4]). The measures μ are written as 'mu' once normals exist.
)doc");
  c.def("__repr__", [](const Surface& s) {
    const auto& sp = s.surface.grid().spacing;
    return "<dlap.DigitalSurface " + s.description + ": " + std::to_string(s.surface.number_of_surfels()) +
           " surfels, voxel size " + std::to_string(sp[0]) + " x " + std::to_string(sp[1]) + " x " + std::to_string(sp[2]) + ">";
  });
  return c;
}

}  // namespace dlap::python
