/// \file
/// Voxel images in: the sets D_h(M) of METHOD §1 given as images instead of implicit shapes.
///
/// An image is a box of X x Y x Z values, x fastest. A voxel belongs to the object when its
/// value is selected by a Voxel_selection (a closed range, or a list of labels). The result is
/// a Binary_volume in voxel units: lower corner (0, 0, 0), dims = image dims, h = 1, origin 0.
/// The geometry stored in the file (voxel size, origin, orientation) goes to Image_info; the
/// caller puts the volume at its physical scale (Binary_volume::set_geometry).
///
/// Formats, chosen by the file name (doc/input_formats.md has the details):
///
///     .nii .nii.gz  NIfTI-1 and NIfTI-2 (nifti2_io of libnifti2);
///     .nrrd .nhdr   NRRD, every encoding teem reads (raw, gzip, bzip2, ascii, hex);
///     .mha .mhd     MetaImage, raw or zlib-compressed, local or separate data file;
///     .tif .tiff    multi-page TIFF and BigTIFF (libtiff), one page per z slice; a folder of
///                   2-D TIFF slices, or a pattern with '*', is a stack in name order;
///     FILE.h5:/DATASET (also .hdf5, .he5): a 3-D dataset of an HDF5 file (libhdf5);
///     .vol      DGtal/simplevol 8-bit volume, versions 2 (raw payload) and 3 (zlib payload),
///               and the older version-less layout;
///     .longvol  DGtal 64-bit volume (little-endian words), versions 2 and 3;
///     DICOM     a folder of one DICOM series, or a DICOM file (.dcm or the "DICM" mark), and
///               .vtk .gipl .mrc: through ITK, when dlap is built with it (reads_dicom());
///               otherwise an Input_error that says how to get it;
///     anything else goes to CGAL's ImageIO (what CGAL::Image_3 reads): Inrimage .inr / .inr.gz,
///               Analyze .hdr/.img, GIS .dim/.ima, ... Scalar images only.
///     Headerless raw files: read_raw_volume() with explicit dims and type.
///
/// Errors: a malformed, truncated or unsupported file throws Input_error with the file name in
/// its message; a header whose dimensions need more memory than allowed throws Resource_error
/// before anything large is allocated. The libraries' own messages never reach stderr: they
/// are part of the Input_error instead.
#ifndef DLAP_VOLUME_IO_H
#define DLAP_VOLUME_IO_H

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dlap/volume/binary_volume.h"

namespace dlap {

/// The voxels of the object: those whose value v satisfies lower <= v <= upper, or, when
/// `labels` is not empty, those whose value is one of the labels (the range is then unused).
/// The default (v >= 1) selects the nonzero labels of an 8-bit image. A threshold is
/// {t, inf}; a single label L is {L, L}; the union of labels 1, 3, 5 is labels_of({1, 3, 5}).
struct Voxel_selection {
  /// The values in [lower, upper], or, when `labels` is not empty, the values listed.
  Voxel_selection(double lower = 1, double upper = std::numeric_limits<double>::infinity(),
                  std::vector<double> labels = {})
      : lower(lower), upper(upper), labels(std::move(labels)) {}
  /// The voxels whose value is one of `labels`.
  static Voxel_selection labels_of(std::vector<double> labels) {
    return Voxel_selection(1, std::numeric_limits<double>::infinity(), std::move(labels));
  }
  double lower;                ///< smallest selected value
  double upper;                ///< largest selected value
  std::vector<double> labels;  ///< selected values (empty: the range)
  /// Whether a voxel of value v is in the object.
  bool selects(double v) const;
  /// "[lower, upper]" or "labels 1, 3, 5", for messages.
  std::string describe() const;
};

/// A box of voxels of an image, in the axes of the volume a reader returns (the world's x, y, z
/// after the file's axis permutations and flips): `lower` (first voxel) and `dims`.
struct Voxel_box {
  std::array<long long, 3> lower{0, 0, 0};  ///< first voxel of the box (x, y, z)
  std::array<int, 3> dims{0, 0, 0};         ///< voxels of the box along x, y, z
};

/// What was found in the file (filled when a pointer is passed to a reader).
struct Image_info {
  /// "vol v3", "vol v2", "vol v1" (version-less), "longvol v2", "longvol v3",
  /// "raw <type> <endianness>", "NIfTI-1", "NIfTI-2", "NRRD <encoding>", "MetaImage",
  /// "TIFF", "TIFF stack", "HDF5 <type>" or "ImageIO <format name>" (e.g. "ImageIO Inrimage").
  std::string format;
  std::array<int, 3> dims{0, 0, 0};  ///< X, Y, Z of the returned volume (the box's, for a box read)
  std::array<int, 3> image_dims{0, 0, 0};  ///< X, Y, Z of the whole image (in the volume's axes)
  /// For a box read, how the box was read: "by offset (only the box's rows)", "by page (only
  /// the box's pages)", "by hyperslab", "streamed from the start, the box kept" (compressed
  /// payloads), or "the whole image decoded, the box kept" (formats read by a library that
  /// loads the whole image: ImageIO, ITK, NIfTI pairs, NRRD's other encodings). Empty otherwise.
  std::string box_reading;
  /// Voxel size along the volume's x, y, z, in `length_unit`; (1, 1, 1) when the file
  /// stores none (`geometry_source` is then empty).
  std::array<double, 3> spacing{1.0, 1.0, 1.0};
  /// World position of the centre of voxel (0, 0, 0) of the returned volume, in `length_unit`.
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  /// The header fields the geometry came from (e.g. "sform", "qform", "pixdim",
  /// "space directions", "ElementSpacing", "VX/VY/VZ", "element_size_um"); empty when the file
  /// stores no voxel size.
  std::string geometry_source;
  /// Unit of the lengths written in the file ("mm", "um", "m", ...); empty when it says none.
  std::string length_unit;
  /// False when a voxel axis of the file is not along a world axis (an oblique sform or
  /// space directions): the volume then keeps the file's index order, `spacing` holds the
  /// lengths of the voxel axes and `origin` is 0. Axis permutations and flips are applied:
  /// the volume's axes are the world's x, y, z, increasing.
  bool axis_aligned = true;
  /// Largest angle (degrees) between a voxel axis of the file and the world axis it was mapped to.
  double largest_axis_angle = 0;
  /// @{
  /// Smallest and largest voxel value of the whole image (of the box, for a box read; so are
  /// selected_voxels and values).
  double min_value = 0, max_value = 0;
  /// @}
  /// Number of voxels selected into the object.
  std::size_t selected_voxels = 0;
  /// The distinct values of the image in increasing order, when it has at most
  /// `max_listed_values` of them, all integers (a label image); empty otherwise.
  std::vector<double> values;
  /// The most distinct values `values` lists.
  static constexpr std::size_t max_listed_values = 4096;
};

/// Reads a voxel image, choosing the format by the file name (see the top of this file), or only
/// the box `box` of it: the volume is then the box, with the whole image's lattice coordinates
/// (its lower corner is box.lower: voxel z of the box read is voxel z of the whole read), and
/// only the box's voxels are stored. Where the format allows, only the box's part of the file is
/// read (Image_info::box_reading says how); a box read checks the file up to the box's last voxel.
/// Throws Input_error (bad file, bad selection, a box not inside the image) or Resource_error
/// (too large for memory).
Binary_volume<> read_voxel_image(const std::string& path, const Voxel_selection& sel = {},
                                 Image_info* info = nullptr, const std::optional<Voxel_box>& box = std::nullopt);

/// The files read_voxel_image(path) reads: `path` and the data files its header names (a NRRD's
/// data files, a MetaImage's ElementDataFile, an Analyze header's .img), the slices of a TIFF
/// stack, the HDF5 file of FILE:/DATASET. A program that writes files refuses to write over
/// any of them. A header that cannot be read gives `path` alone (reading it fails anyway).
std::vector<std::string> voxel_image_files(const std::string& path);

/// True when dlap was built with its optional ITK backend (CMake DLAP_WITH_ITK, on when ITK
/// is found): DICOM series and files, .vtk, .gipl and .mrc.
bool reads_dicom();

/// Reads the 3-D dataset `dataset` (e.g. "/volume/data") of the HDF5 file `path`, or only the
/// sub-box `box` of it (as read_voxel_image): only that box is read from the file (by
/// hyperslab, z slab by z slab).
/// The dataset's last dimension is x (C order, as h5py and numpy write them). The voxel size
/// comes from a 3-value attribute `element_size_um` (z, y, x; micrometres) or `spacing`
/// (z, y, x; no unit) of the dataset, when present. Throws as read_voxel_image.
Binary_volume<> read_hdf5_volume(const std::string& path, const std::string& dataset, const Voxel_selection& sel = {},
                                 Image_info* info = nullptr, const std::optional<Voxel_box>& box = std::nullopt);

/// Reads 2-D TIFF slices (one page each, the same size and type), slice k at z = k.
/// With a box, only the slices in it are read.
Binary_volume<> read_tiff_stack(const std::vector<std::string>& slices, const Voxel_selection& sel = {},
                                Image_info* info = nullptr, const std::optional<Voxel_box>& box = std::nullopt);

/// Value type of a headerless raw volume.
enum class Raw_type { uint8, uint16, int16, uint32, int32, float32, float64 };

/// Reads a headerless raw volume of dims[0] x dims[1] x dims[2] values of `type`, x fastest.
/// The file size must be exactly the product times the value size. Non-finite float values
/// are rejected (Input_error). With a box, only its rows are read (as read_voxel_image).
Binary_volume<> read_raw_volume(const std::string& path, std::array<int, 3> dims, Raw_type type,
                                bool big_endian, const Voxel_selection& sel = {},
                                Image_info* info = nullptr, const std::optional<Voxel_box>& box = std::nullopt);

/// Writes `v` as a DGtal .vol file, inside voxels as 255 and outside as 0; version 2 stores
/// the payload raw, version 3 zlib-compressed. The header's Center-X/Y/Z follow DGtal's
/// convention (lower + (dims - 1) / 2); readers here ignore them. Throws Input_error for an
/// empty volume, a version other than 2 or 3, or a file that cannot be written.
void write_vol(const std::string& path, const Binary_volume<>& v, int version = 3);

}  // namespace dlap

#endif
