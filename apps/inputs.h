// Input flags shared by every dlap subcommand: where the voxel set comes from (an implicit
// shape, a formula, a voxel image or a closed mesh) and at which step h.
#ifndef DLAP_APPS_INPUTS_H
#define DLAP_APPS_INPUTS_H

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dlap/volume/binary_volume.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/support/named_parameters.h"
#include "dlap/io/mesh_input.h"
#include "dlap/io/volume_io.h"
#include "dlap/support/progress.h"

namespace dlap::cli {

struct Input_options {
  std::string shape;  // sphere, ellipsoid, torus, goursat (default: sphere when nothing else is given)
  std::vector<double> center{0.0, 0.0, 0.0};
  double radius = 1.0;
  std::vector<double> semi_axes{1.0, 0.8, 0.6};
  double major_radius = 1.0, minor_radius = 0.4;
  std::vector<double> goursat{0.03, -2.0, -8.0};
  std::string formula;
  std::vector<double> bbox;  // xmin ymin zmin xmax ymax zmax
  std::string input;
  double lower = 1.0, upper = std::numeric_limits<double>::infinity();
  std::vector<double> labels;    // --label / --labels: the union of these values
  bool each_label = false;       // --each-label: the command once per nonzero label (main.cpp)
  bool resample = false;         // --resample: anisotropic voxels interpolated to cubes
  std::vector<double> spacing;   // --spacing: 1 or 3 voxel sizes (images)
  std::vector<double> origin;    // --origin: centre of voxel (0, 0, 0) (images)
  std::vector<int> raw_dims;
  std::string raw_type = "uint8";
  bool big_endian = false;
  std::optional<double> h;  // absent: the input's default
  int adjacency = 6;
  std::string length_scale = "auto";  // L of the default radii and times: auto, article or a length
  const CLI::App* command = nullptr;  // the subcommand these flags belong to (for --help, flag counts)
};

void add_input_options(CLI::App& command, Input_options& options);

/// The input flags of the subcommand the command line chose, when they ask for --each-label
/// (main.cpp then runs the command once per label); nullptr otherwise.
const Input_options* each_label_request();
/// Forgets the input flags registered so far (before a command line is parsed anew).
void forget_registered_inputs();

/// The nonzero labels of the image of `options` (its distinct values but 0). Throws
/// Input_error when the image is not a label image (non-integer values, or more than
/// Image_info::max_listed_values distinct values) or has no nonzero label.
std::vector<double> image_labels(const Input_options& options);

/// A length (power 1) or an area, such as t (power 2), given on the command line as NUMBER (in
/// the input's units) or NUMBERvox (power 1) / NUMBERvox2 (power 2): in voxels of side h (the
/// largest voxel size for anisotropic voxels: the h of the rules).
struct Length_flag {
  Length_flag(const char* name, int exponent, std::optional<std::string> given = {})
      : flag(name), power(exponent), text(std::move(given)) {}
  const char* flag;
  int power = 1;
  std::optional<std::string> text;
  /// The unit suffix: vox (power 1) or vox2 (power 2).
  std::string unit() const { return power == 1 ? "vox" : "vox2"; }
  /// The value in the input's units; empty when the flag is absent. Throws Input_error naming
  /// the flag for anything but a positive finite number with an optional unit.
  std::optional<double> value(double h) const;
  /// Throws as value(), before the grid step is known.
  void check() const { value(1.0); }
};
/// Adds `flag.flag` to `command` in `group`; the help gets the unit syntax appended.
CLI::Option* add_length_option(CLI::App& command, Length_flag& flag, const std::string& help, const std::string& group);

/// The heat-kernel time flags of L_h, shared by dlap laplace and dlap spectrum: --t (a length
/// squared), or --c and --alpha of t = c L^(2-alpha) h^alpha.
struct Heat_kernel_flags {
  std::optional<double> alpha, c;
  Length_flag t{"--t", 2};
  std::string convolution = "auto";  // --convolution: auto, full-lattice or banded
  /// Whether any of the three was given.
  bool given() const { return t.text || c || alpha; }
  /// --convolution as the library's value.
  Heat_kernel_evaluation convolution_value() const;
  /// Throws Input_error for a bad value, before any heavy work.
  void check() const;
  /// The named parameters of heat_kernel_time() at grid step h with the length scale L.
  Named_parameters kernel_parameters(double h, double L) const;
};
/// Adds --alpha, `c_names` (--c, with aliases), --t and --convolution to `command` in `group`;
/// every help starts with `prefix` (e.g. "lh: ").
void add_heat_kernel_options(CLI::App& command, Heat_kernel_flags& flags, const std::string& c_names,
                             const std::string& prefix, const std::string& group);

/// How --length-scale chose L: "auto", "global", "article" or "given".
std::string length_scale_rule(const Input_options& options);
/// True for --length-scale auto: dlap normals, and cnc, icnc, ii and jet with their II normals, at local scales.
bool local_scales(const Input_options& options);

/// The L of the default radii and times (support/scale_rules.h) chosen by --length-scale:
/// auto (the default) and global: surface.length_scale() (3V/A, measured); article: 1 (the article's
/// rules R = k h^(1/3), t = c h^alpha in the input's units); else a length (NUMBER or NUMBERvox).
double chosen_length_scale(const Input_options& options, const Digital_surface& surface);
/// chosen_length_scale with the measured 3V/A given (`measured`, at grid step h): for a
/// surface computed in slabs, whose L is the whole volume's.
double chosen_length_scale(const Input_options& options, double measured, double h);

/// The loaded input: the voxel set and, when known, the true surface.
struct Loaded_input {
  Binary_volume<> volume;
  std::string description;  // e.g. "sphere", "formula x^2+y^2+z^2-1", "image bunny-64.vol"
  std::shared_ptr<const Implicit_shape> shape;  // implicit inputs
  std::shared_ptr<const Mesh_shape> mesh;       // mesh inputs
  /// Unit of the input's lengths when the file names one ("mm", "um", ...); empty otherwise.
  std::string length_unit;
  /// The file's voxel sizes when the image was resampled to cubes (--resample); empty otherwise.
  std::vector<double> resampled_from;
  /// ξ, when the true surface is known (implicit shape or mesh); empty for images.
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> projection() const;
};

/// Throws Input_error naming the first of `flags` given to `options.command`: "FLAG does not
/// apply here: WHY". A flag that would be ignored is an error, not a silent no-op.
void reject_flags(const Input_options& options, const std::vector<const char*>& flags, const std::string& why);

/// Throws Input_error when `output` is not a .ply file: the values of a command (normals, Lu,
/// Ĥ, eigenfunctions) are PLY properties, and no other format written holds them.
void require_ply_output(const std::string& output, const std::string& what);

/// Throws Input_error/Resource_error for bad flags or inputs, and Input_error after printing the
/// command's help when no input is given (no --input, --shape or --formula), or when a flag of
/// another kind of input is given (e.g. --sphere-radius with --shape torus, --lower with a mesh).
Loaded_input load_input(const Input_options& options, const Progress& progress);

/// A voxel image read box by box (dlap curvature in slabs, issue #20), never held whole: its
/// first voxel, placed at the image's geometry, stands for the input (description, unit, voxel
/// size), and any box of it is read from the file at that geometry.
struct Image_boxes {
  Loaded_input first;           ///< the image's first voxel, at the image's geometry
  std::array<int, 3> dims{};    ///< voxels of the whole image
  /// How a box is read (Image_info::box_reading): as the last read() did.
  mutable std::string reading;
  const Input_options* options = nullptr;
  /// The voxels of `box` (lattice coordinates of the whole image), at the image's geometry.
  Binary_volume<> read(const Voxel_box& box) const;
};

/// The image of `options` opened for box reads: nullopt when the input is not a voxel image file,
/// when --resample asks for the whole image, or when its format is read by a library that decodes
/// the whole image for any box (then the whole image is read once instead). Throws as load_input.
std::optional<Image_boxes> open_image_boxes(const Input_options& options);

Digital_surface_options surface_options(const Input_options& options);

/// Records the input's "length_unit" in a command's summary ("unknown" when no file says it):
/// every length of the summary is in that unit, every area in its square; and, for an image
/// resampled to cubes (--resample), "resampled_from" (the file's voxel sizes) and a warning.
void report_input_geometry(nlohmann::json& summary, const Loaded_input& in);

/// --normal-repair on|off (default on) into `repair`, in the group `group`: whether the II
/// normals repair the surfels whose ball holds more than their own sheet (estimate_ii_normals).
void add_normal_repair_option(CLI::App& command, std::string& repair, const std::string& group);

/// The normals of --normals ii|true|trivial (ii with R = K L^(2/3) h^(1/3), K = `radius_k` or
/// 1.5, L = `length_scale`, repaired as `repair` says, with progress), stored in `surface` with
/// the measures μ (and the II repairs). Throws Input_error for true normals of an input without
/// a known surface.
Normals_info estimate_chosen_normals(Digital_surface& surface, const std::string& normals, const Loaded_input& in,
                                     const std::optional<double>& radius_k, double length_scale, const Progress& progress,
                                     bool repair = true);

}  // namespace dlap::cli

#endif
