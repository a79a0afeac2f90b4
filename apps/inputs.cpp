#include "inputs.h"
#include "reports.h"

#include <atomic>
#include <iostream>
#include <memory>

#include "dlap/volume/digitization.h"
#include "dlap/volume/resampling.h"
#include "dlap/support/errors.h"
#include "dlap/io/volume_io.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/operators/heat_laplacian.h"

namespace dlap::cli {

namespace {
std::vector<const Input_options*>& registered_inputs() {
  static std::vector<const Input_options*> all;
  return all;
}
}  // namespace

void forget_registered_inputs() { registered_inputs().clear(); }

const Input_options* each_label_request() {
  for (const Input_options* o : registered_inputs())
    if (o->command && o->command->parsed() && o->each_label) return o;
  return nullptr;
}

void add_input_options(CLI::App& command, Input_options& o) {
  o.command = &command;
  registered_inputs().push_back(&o);
  auto* shape = command.add_option("--shape", o.shape, "built-in implicit shape")
                    ->check(CLI::IsMember({"sphere", "ellipsoid", "torus", "goursat"}))
                    ->group("Input");
  command.add_option("--center", o.center, "centre of the shape")->expected(3)->delimiter(',')->group("Input")
      ->default_str("0,0,0");
  command.add_option("--sphere-radius", o.radius, "sphere radius")->capture_default_str()->group("Input");
  command.add_option("--semi-axes", o.semi_axes, "ellipsoid semi-axes a,b,c")->expected(3)->delimiter(',')
      ->default_str("1,0.8,0.6")->group("Input");
  command.add_option("--major-radius", o.major_radius, "torus major radius R")->capture_default_str()->group("Input");
  command.add_option("--minor-radius", o.minor_radius, "torus minor radius r")->capture_default_str()->group("Input");
  command.add_option("--goursat", o.goursat, "Goursat coefficients a,b,c of a(x^4+y^4+z^4)+b(x^2+y^2+z^2)+c")
      ->expected(3)->delimiter(',')->default_str("0.03,-2,-8")->group("Input");
  auto* formula = command.add_option("--formula", o.formula, "implicit function F(x,y,z), inside where F <= 0 (muParser syntax)")
                      ->group("Input");
  command.add_option("--bbox", o.bbox, "box of the formula's shape: xmin,ymin,zmin,xmax,ymax,zmax (searched if absent)")
      ->expected(6)->delimiter(',')->group("Input");
  auto* input = command.add_option("--input", o.input,
                                   "voxel image (.nii .nii.gz .nrrd .nhdr .mha .mhd .tif .tiff, a folder or 'pattern*' of "
                                   "TIFF slices, FILE.h5:/DATASET, .vol .longvol .inr .inr.gz, raw with --raw-dims) or "
                                   "closed mesh (.off .ply .obj)")
                    ->group("Input");
  shape->excludes(formula)->excludes(input);
  formula->excludes(input);
  command.add_option("--lower", o.lower, "image: smallest voxel value in the object")->capture_default_str()->group("Image");
  command.add_option("--upper", o.upper, "image: largest voxel value in the object (default: no limit)")->group("Image");
  auto* label = command.add_option("--label", o.labels, "image: the voxels of this value (a label of a segmentation)")
                    ->expected(1)->group("Image");
  auto* labels = command.add_option("--labels", o.labels, "image: the voxels of any of these values: L1,L2,...")
                     ->delimiter(',')->group("Image");
  label->excludes(labels);
  auto* each = command.add_flag("--each-label", o.each_label,
                                "image: run once per nonzero label; outputs are named FILE_labelL.EXT, --json prints one "
                                "object per line")
                   ->group("Image");
  each->excludes(label)->excludes(labels);
  command.add_option("--spacing", o.spacing,
                     "voxel size S or SX,SY,SZ: of an image, replacing the file's (default: the file's, else 1 = voxel "
                     "units); of the digitization of a shape, formula or mesh (anisotropic voxels; instead of --h)")
      ->expected(1, 3)->delimiter(',')->group("Image");
  command.add_flag("--resample", o.resample,
                   "image: interpolate anisotropic voxels to cubes of the smallest voxel size instead of working "
                   "on the anisotropic lattice (trilinear "
                   "interpolation of the object, reported in the summary)")
      ->group("Image");
  command.add_option("--origin", o.origin, "image: position X,Y,Z of the centre of the first voxel (default: the file's, else 0)")
      ->expected(3)->delimiter(',')->group("Image");
  command.add_option("--raw-dims", o.raw_dims, "raw image: dimensions X,Y,Z")->expected(3)->delimiter(',')->group("Image");
  command.add_option("--raw-type", o.raw_type, "raw image: value type")
      ->check(CLI::IsMember({"uint8", "uint16", "int16", "uint32", "int32", "float32", "float64"}))
      ->capture_default_str()->group("Image");
  command.add_flag("--big-endian", o.big_endian, "raw image: big-endian values")->group("Image");
  command.add_option("--h", o.h,
                     "grid step (implicit shapes: default 0.1; meshes: default longest side / 64; images: "
                     "the same as --spacing H)")
      ->group("Input");
  command.add_option("--adjacency", o.adjacency, "digital topology of the inside: 6 (default) or 18")
      ->check(CLI::IsMember({6, 18}))->group("Input");
  command.add_option("--length-scale", o.length_scale,
                     "L of the default radii R = k L^(2/3) h^(1/3) and times t = c L^(2-alpha) h^alpha: auto (3V/A of the "
                     "voxel set, the radius for a ball; dlap normals and the cnc, icnc, ii and jet estimators with their II "
                     "normals then use at each surfel the length min(L, rho) of its radius of curvature rho, measured "
                     "on the normals: local scales), global (3V/A for the whole surface), article (1: the article's rules in the input's "
                     "units) or a length (NUMBER in the input's units, NUMBERvox in voxels)")
      ->capture_default_str()->group("Parameters");
}

std::optional<double> Length_flag::value(double h) const {
  if (!text) return std::nullopt;
  const std::string& s = *text;
  const std::string unit = this->unit();
  const bool voxels = s.size() > unit.size() && s.compare(s.size() - unit.size(), unit.size(), unit) == 0;
  const std::string number = voxels ? s.substr(0, s.size() - unit.size()) : s;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const char* kind = power == 1 ? "a length" : "a length squared";
  if (used == 0 || used != number.size() || !(v > 0) || !std::isfinite(v))
    throw Input_error(std::string(flag) + " " + s + ": expected " + kind + ", a positive number in the input's units or NUMBER" +
                      unit + " in voxels (e.g. 6" + unit + ")");
  return voxels ? v * std::pow(h, power) : v;
}

CLI::Option* add_length_option(CLI::App& command, Length_flag& flag, const std::string& help, const std::string& group) {
  return command.add_option(flag.flag, flag.text, help + " (in the input's units, or NUMBER" + flag.unit() + " in voxels)")
      ->group(group);
}

void Heat_kernel_flags::check() const {
  t.check();
  heat_kernel_time(1.0, kernel_parameters(1.0, 1.0));  // c <= 0, alpha <= 0, non-finite
}

Heat_kernel_evaluation Heat_kernel_flags::convolution_value() const {
  if (convolution == "full-lattice") return Heat_kernel_evaluation::full_lattice;
  if (convolution == "banded") return Heat_kernel_evaluation::banded;
  if (convolution == "low-rank") return Heat_kernel_evaluation::low_rank;
  return Heat_kernel_evaluation::automatic;
}

Named_parameters Heat_kernel_flags::kernel_parameters(double h, double L) const {
  Named_parameters np = parameters::length_scale(L).heat_kernel_evaluation(convolution_value());
  if (t.text) np = np.t(*t.value(h));
  if (c) np = np.t_coefficient(*c);
  if (alpha) np = np.alpha(*alpha);
  return np;
}

void add_heat_kernel_options(CLI::App& command, Heat_kernel_flags& f, const std::string& c_names, const std::string& prefix,
                             const std::string& group) {
  auto* alpha = command.add_option("--alpha", f.alpha, prefix + "exponent alpha of t = c L^(2-alpha) h^alpha (default 1/3)")->group(group);
  auto* c = command.add_option(c_names, f.c, prefix + "coefficient c of t = c L^(2-alpha) h^alpha (default 0.3)")->group(group);
  add_length_option(command, f.t, prefix + "heat kernel time t, a length squared (instead of c and alpha)", group)
      ->excludes(alpha)->excludes(c);
  command
      .add_option("--convolution", f.convolution,
                  prefix + "how L_h's separable convolution runs: auto (the cheapest by the cost model), full-lattice "
                           "(the surfels' whole bounding box, no truncation), banded (within the reach "
                           "sqrt(4 t ln 1e16) of the surfels) or low-rank (the whole box, the y product through a "
                           "rank-r factor of the y kernel, for kernels wide against the box); all equal to round-off")
      ->check(CLI::IsMember({"auto", "full-lattice", "banded", "low-rank"}))
      ->group(group);
}

std::string length_scale_rule(const Input_options& o) {
  return o.length_scale == "auto" || o.length_scale == "global" || o.length_scale == "article" ? o.length_scale : "given";
}

bool local_scales(const Input_options& o) { return length_scale_rule(o) == "auto"; }

double chosen_length_scale(const Input_options& o, const Digital_surface& surface) {
  return chosen_length_scale(o, surface.length_scale(), surface.sampling_step());
}

double chosen_length_scale(const Input_options& o, double measured, double h) {
  const std::string rule = length_scale_rule(o);
  if (rule == "auto" || rule == "global") return measured;
  if (rule == "article") return 1.0;
  return *Length_flag{"--length-scale", 1, o.length_scale}.value(h);
}

void add_normal_repair_option(CLI::App& command, std::string& repair, const std::string& group) {
  command
      .add_option("--normal-repair", repair,
                  "II normals: where the ball of radius R holds more than the surfel's own sheet (a part or a gap "
                  "thinner than R), estimate again with smaller balls down to " +
                      number_text(Scale_rule_defaults::ii_smallest_radius_steps) + " voxels (on), or keep R's estimate (off)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str()
      ->group(group);
}

Normals_info estimate_chosen_normals(Digital_surface& surface, const std::string& normals, const Loaded_input& in,
                                     const std::optional<double>& radius_k, double length_scale, const Progress& progress,
                                     bool repair) {
  if (normals == "ii") {
    Named_parameters ii = parameters::length_scale(length_scale).normal_repair(repair);
    if (radius_k) ii = ii.radius_k(*radius_k);
    return estimate_normals(surface, Normal_estimator::ii, ii.callback(progress.percent("II normals")));
  }
  if (normals == "true") {
    if (in.shape) return set_true_normals(surface, *in.shape);
    if (in.mesh) return set_true_normals(surface, *in.mesh);
    throw Input_error("--normals true needs a known surface (implicit shape, formula or mesh input)");
  }
  return estimate_normals(surface, Normal_estimator::trivial);
}

void require_ply_output(const std::string& output, const std::string& what) {
  const std::string suffix = ".ply";
  if (!output.empty() && (output.size() < suffix.size() || output.compare(output.size() - suffix.size(), suffix.size(), suffix) != 0))
    throw Input_error("cannot write " + output + ": " + what + " are written as PLY properties; give a .ply file");
}

Digital_surface_options surface_options(const Input_options& options) {
  Digital_surface_options s;
  s.adjacency = options.adjacency == 18 ? Adjacency::interior_18 : Adjacency::interior_6;
  return s;
}

void reject_flags(const Input_options& o, const std::vector<const char*>& flags, const std::string& why) {
  for (const char* flag : flags)
    if (o.command && o.command->count(flag) > 0) throw Input_error(std::string(flag) + " does not apply here: " + why);
}

namespace {

bool has_suffix(std::string s, const std::string& suffix) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_mesh_file(const std::string& path) {
  return has_suffix(path, ".off") || has_suffix(path, ".ply") || has_suffix(path, ".obj");
}

Raw_type raw_type_of(const std::string& name) {
  if (name == "uint8") return Raw_type::uint8;
  if (name == "uint16") return Raw_type::uint16;
  if (name == "int16") return Raw_type::int16;
  if (name == "uint32") return Raw_type::uint32;
  if (name == "int32") return Raw_type::int32;
  if (name == "float32") return Raw_type::float32;
  return Raw_type::float64;
}

void check_step(double h) {
  if (!(h > 0.0) || !std::isfinite(h)) throw Input_error("--h must be a positive finite number");
}

std::string shorten(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

void check_input_kind(const Input_options& o) {
  if (o.shape.empty() && o.formula.empty() && o.input.empty()) {
    if (o.command) std::cout << o.command->help();
    throw Input_error("no input: give --input FILE (a voxel image or a closed mesh), --shape NAME (sphere, "
                      "ellipsoid, torus, goursat) or --formula F (see the flags above)");
  }
  const bool image = !o.input.empty() && !is_mesh_file(o.input);
  if (!image)
    reject_flags(o, {"--lower", "--upper", "--label", "--labels", "--each-label", "--origin", "--resample"},
                 "it applies to a voxel image (--input with an image file)");
  if (!o.labels.empty() || o.each_label)
    reject_flags(o, {"--lower", "--upper"}, "--label/--labels/--each-label select the voxels already");
  if (o.spacing.size() == 2) throw Input_error("--spacing: give one voxel size S or three, SX,SY,SZ");
  if (o.h && !o.spacing.empty()) throw Input_error("--h and --spacing both give the voxel size: give one");
  if (!image || o.raw_dims.empty())
    reject_flags(o, {"--raw-dims", "--raw-type", "--big-endian"}, "it describes a raw image (--input FILE --raw-dims X,Y,Z)");
  if (o.formula.empty()) reject_flags(o, {"--bbox"}, "it bounds a --formula shape");
  if (o.shape != "sphere") reject_flags(o, {"--sphere-radius"}, "it is the radius of --shape sphere");
  if (o.shape != "ellipsoid") reject_flags(o, {"--semi-axes"}, "they are the semi-axes of --shape ellipsoid");
  if (o.shape != "torus") reject_flags(o, {"--major-radius", "--minor-radius"}, "it is a radius of --shape torus");
  if (o.shape != "goursat") reject_flags(o, {"--goursat"}, "they are the coefficients of --shape goursat");
  if (o.shape.empty() || o.shape == "goursat") reject_flags(o, {"--center"}, "it is the centre of --shape sphere, ellipsoid or torus");
}

/// The image of --input (or the box `box` of it): a raw file with --raw-dims, else by its name
/// (read_voxel_image).
Binary_volume<> read_image(const Input_options& o, const Voxel_selection& selection, Image_info& info,
                           const std::optional<Voxel_box>& box = std::nullopt) {
  if (!o.raw_dims.empty())
    return read_raw_volume(o.input, {o.raw_dims[0], o.raw_dims[1], o.raw_dims[2]}, raw_type_of(o.raw_type), o.big_endian,
                           selection, &info, box);
  return read_voxel_image(o.input, selection, &info, box);
}

Voxel_selection selection_of(const Input_options& o) { return Voxel_selection{o.lower, o.upper, o.labels}; }

[[noreturn]] void throw_nothing_selected(const Input_options& o, const Image_info& info) {
  throw Input_error(o.input + ": no voxel has a value in " + selection_of(o).describe() + " (the image's values range over [" +
                    shorten(info.min_value) + ", " + shorten(info.max_value) + "]; choose --lower/--upper or --label)");
}

std::string image_description(const Input_options& o, const Image_info& info) {
  return "image " + o.input + " (" + info.format + ")" + (o.labels.empty() ? "" : ", " + selection_of(o).describe());
}

std::string size_text(const std::array<double, 3>& s) {
  if (s[0] == s[1] && s[1] == s[2]) return shorten(s[0]);
  return shorten(s[0]) + " x " + shorten(s[1]) + " x " + shorten(s[2]);
}

/// The voxel size given by --spacing, else h in every direction (h checked by check_step).
std::array<double, 3> digitization_spacing(const Input_options& o, double h) {
  if (o.spacing.empty()) return {h, h, h};
  for (double s : o.spacing)
    if (!(s > 0) || !std::isfinite(s)) throw Input_error("--spacing: a voxel size must be a positive finite number");
  if (o.spacing.size() == 1) return {o.spacing[0], o.spacing[0], o.spacing[0]};
  return {o.spacing[0], o.spacing[1], o.spacing[2]};
}

/// Puts an image read in voxel units at its physical place: the voxel size and origin of the
/// flags, else of the file. Anisotropic voxels stay as they are (the digital surface, μ and the
/// estimators work on that lattice) unless --resample asks for cubes; oblique grids are refused
/// with what to do instead.
void place_image(Loaded_input& in, const Input_options& o, const Image_info& info, const Progress& progress) {
  std::array<double, 3> spacing = info.spacing;
  std::string source = info.geometry_source.empty() ? "none in the file: voxel units" : "the file's " + info.geometry_source;
  if (o.h || !o.spacing.empty()) {
    spacing = digitization_spacing(o, o.h ? *o.h : 1.0);
    source = o.h ? "--h" : "--spacing";
  } else if (!info.axis_aligned) {
    throw Input_error(o.input + ": the voxel axes are oblique (" + shorten(info.largest_axis_angle) +
                      " degrees from the world axes, " + info.geometry_source +
                      "); dlap needs axis-aligned voxels: resample the image, or give --spacing (and --origin) to "
                      "work in the voxel grid's own frame");
  }
  const double smallest = std::min({spacing[0], spacing[1], spacing[2]});
  const double largest = std::max({spacing[0], spacing[1], spacing[2]});
  const bool anisotropic = largest > smallest * (1 + 1e-6);
  if (!anisotropic) reject_flags(o, {"--resample"}, "the voxels are cubes already (" + size_text(spacing) + ")");
  std::array<double, 3> origin = info.axis_aligned ? info.origin : std::array<double, 3>{0, 0, 0};
  if (!o.origin.empty()) origin = {o.origin[0], o.origin[1], o.origin[2]};
  in.length_unit = source == "--h" || source == "--spacing" ? "" : info.length_unit;
  const std::string unit = in.length_unit.empty() ? "" : " " + in.length_unit;
  progress.step("voxel size " + size_text(spacing) + unit + " (" + source + ")");
  if (anisotropic && o.resample) {
    in.volume = resample_to_cubes(in.volume, spacing, smallest, origin);
    in.resampled_from = {spacing[0], spacing[1], spacing[2]};
    const std::array<int, 3>& d = in.volume.dims();
    progress.step("resampled to cubes of " + shorten(smallest) + unit + " (trilinear interpolation of the object): " +
                  std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]) + ", " +
                  std::to_string(in.volume.count()) + " voxels inside");
    return;
  }
  in.volume.set_geometry(spacing, origin);
}

}  // namespace

std::optional<Image_boxes> open_image_boxes(const Input_options& o) {
  check_input_kind(o);
  if (o.input.empty() || is_mesh_file(o.input) || o.resample) return std::nullopt;
  Image_boxes boxes;
  boxes.options = &o;
  Image_info info;
  boxes.first.volume = read_image(o, selection_of(o), info, Voxel_box{{0, 0, 0}, {1, 1, 1}});
  if (info.box_reading.rfind("the whole image", 0) == 0) return std::nullopt;
  boxes.dims = info.image_dims;
  boxes.reading = info.box_reading;
  place_image(boxes.first, o, info, Progress(true));
  boxes.first.description = image_description(o, info);
  return boxes;
}

Binary_volume<> Image_boxes::read(const Voxel_box& box) const {
  Image_info info;
  Binary_volume<> v = read_image(*options, selection_of(*options), info, box);
  reading = info.box_reading;
  v.set_geometry(first.volume.spacing(), first.volume.origin());
  return v;
}

std::vector<double> image_labels(const Input_options& o) {
  check_input_kind(o);
  Image_info info;
  read_image(o, {}, info);
  if (info.values.empty())
    throw Input_error(o.input + ": --each-label needs a label image (integer values, at most " +
                      std::to_string(Image_info::max_listed_values) + " distinct ones); its values range over [" +
                      shorten(info.min_value) + ", " + shorten(info.max_value) + "]: use --lower/--upper");
  std::vector<double> labels;
  for (double v : info.values)
    if (v != 0) labels.push_back(v);
  if (labels.empty()) throw Input_error(o.input + ": --each-label: the image holds no nonzero label");
  return labels;
}

void report_input_geometry(nlohmann::json& summary, const Loaded_input& in) {
  summary["length_unit"] = in.length_unit.empty() ? "unknown" : in.length_unit;
  const std::array<double, 3>& s = in.volume.spacing();
  summary["spacing"] = {s[0], s[1], s[2]};
  if (!in.resampled_from.empty()) {
    summary["resampled_from"] = in.resampled_from;
    add_warning(summary, "the image's anisotropic voxels (" +
                             size_text({in.resampled_from[0], in.resampled_from[1], in.resampled_from[2]}) +
                             ") were resampled to cubes of side h by trilinear interpolation of the object "
                             "(--resample): a cross-check; without it dlap works on the anisotropic voxels "
                             "themselves, which keep the area better (doc/benchmarks.md)");
  }
}

std::function<Eigen::Vector3d(const Eigen::Vector3d&)> Loaded_input::projection() const {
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

Loaded_input load_input(const Input_options& o, const Progress& progress) {
  check_input_kind(o);
  if (length_scale_rule(o) == "given") Length_flag{"--length-scale", 1, o.length_scale}.check();
  Loaded_input in;
  if (o.h) check_step(*o.h);
  if (!o.input.empty()) {
    if (is_mesh_file(o.input)) {
      Mesh_repair_report report;
      Surface_mesh mesh = read_closed_mesh(o.input, &report);
      progress.step("read " + o.input + ": " + std::to_string(report.output_faces) + " triangles");
      in.mesh = std::make_shared<const Mesh_shape>(std::move(mesh));
      const Bounding_box box = in.mesh->bounding_box();
      const double h = o.h ? *o.h : default_mesh_step(box);
      check_step(h);
      in.volume = gauss_digitize(*in.mesh, digitization_spacing(o, h));
      in.description = "mesh " + o.input;
    } else {
      Image_info info;
      in.volume = read_image(o, selection_of(o), info);
      progress.step("read " + o.input + ": " + std::to_string(info.dims[0]) + " x " + std::to_string(info.dims[1]) +
                    " x " + std::to_string(info.dims[2]) + ", " + std::to_string(info.selected_voxels) +
                    " voxels selected");
      if (info.selected_voxels == 0) throw_nothing_selected(o, info);
      place_image(in, o, info, progress);
      in.description = image_description(o, info);
    }
    return in;
  }
  if (!o.formula.empty()) {
    std::optional<Bounding_box> box;
    if (!o.bbox.empty()) {
      Bounding_box b;
      b.min = Eigen::Vector3d(o.bbox[0], o.bbox[1], o.bbox[2]);
      b.max = Eigen::Vector3d(o.bbox[3], o.bbox[4], o.bbox[5]);
      box = b;
    }
    in.shape = std::make_shared<const Formula_shape>(o.formula, box);
    in.description = "formula " + o.formula;
  } else {
    const std::string& name = o.shape;
    std::vector<double> params(o.center.begin(), o.center.end());
    if (name == "sphere") params.push_back(o.radius);
    if (name == "ellipsoid") params.insert(params.end(), o.semi_axes.begin(), o.semi_axes.end());
    if (name == "torus") params.insert(params.end(), {o.major_radius, o.minor_radius});
    if (name == "goursat") params = o.goursat;
    in.shape = make_shape(name, params);
    in.description = name;
    if (name == "sphere") in.description += " radius " + shorten(o.radius);
  }
  const double h = o.h ? *o.h : default_shape_step;
  in.volume = gauss_digitize(*in.shape, digitization_spacing(o, h));
  progress.step("digitized " + in.description + " at h = " + size_text(in.volume.spacing()) + ": " +
                std::to_string(in.volume.dims()[0]) +
                " x " + std::to_string(in.volume.dims()[1]) + " x " + std::to_string(in.volume.dims()[2]) + " voxels");
  return in;
}

}  // namespace dlap::cli
