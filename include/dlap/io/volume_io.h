/// \file
/// Voxel images in: the sets D_h(M) of METHOD §1 given as images instead of implicit shapes.
///
/// An image is a box of X x Y x Z values, x fastest. A voxel belongs to the object when its
/// value lies in the closed range of a Voxel_selection. The result is a Binary_volume in voxel
/// units: lower corner (0, 0, 0), dims = image dims, h = 1, origin = 0. The voxel size stored in
/// the file goes to Image_info::spacing; the caller rescales (for instance h = spacing[0]).
///
/// Formats (doc/input_formats.md has the details):
///
///     .vol      DGtal/simplevol 8-bit volume, versions 2 (raw payload) and 3 (zlib payload),
///               and the older version-less layout;
///     .longvol  DGtal 64-bit volume (little-endian words), versions 2 and 3;
///     anything else goes to CGAL's ImageIO (what CGAL::Image_3 reads): Inrimage .inr / .inr.gz,
///               Analyze .hdr/.img, GIS .dim/.ima, ... Scalar images only.
///     Headerless raw files: read_raw_volume() with explicit dims and type.
///
/// Errors: a malformed, truncated or unsupported file throws Input_error with the file name in
/// its message; a header whose dimensions need more memory than allowed throws Resource_error
/// before anything large is allocated.
#ifndef DLAP_VOLUME_IO_H
#define DLAP_VOLUME_IO_H

#include <array>
#include <cstddef>
#include <limits>
#include <string>

#include "dlap/volume/binary_volume.h"

namespace dlap {

/// The voxels of the object: those whose value v satisfies lower <= v <= upper.
/// The default (v >= 1) selects the nonzero labels of an 8-bit image. A threshold is
/// {t, inf}; a single label L is {L, L}.
struct Voxel_selection {
  double lower = 1;                                        ///< smallest selected value
  double upper = std::numeric_limits<double>::infinity();  ///< largest selected value
};

/// What was found in the file (filled when a pointer is passed to a reader).
struct Image_info {
  /// "vol v3", "vol v2", "vol v1" (version-less), "longvol v2", "longvol v3",
  /// "raw <type> <endianness>", or "ImageIO <format name>" (e.g. "ImageIO Inrimage").
  std::string format;
  std::array<int, 3> dims{0, 0, 0};  ///< X, Y, Z
  /// Voxel size written in the file (1, 1, 1 for .vol, .longvol and raw files, which store none).
  std::array<double, 3> spacing{1.0, 1.0, 1.0};
  /// @{
  /// Smallest and largest voxel value of the whole image.
  double min_value = 0, max_value = 0;
  /// @}
  /// Number of voxels selected into the object.
  std::size_t selected_voxels = 0;
};

/// Reads a voxel image, choosing the format by the file extension (see the top of this file).
/// Throws Input_error (bad file, bad selection) or Resource_error (too large for memory).
Binary_volume<> read_voxel_image(const std::string& path, const Voxel_selection& sel = {},
                                 Image_info* info = nullptr);

/// Value type of a headerless raw volume.
enum class Raw_type { uint8, uint16, int16, uint32, int32, float32, float64 };

/// Reads a headerless raw volume of dims[0] x dims[1] x dims[2] values of `type`, x fastest.
/// The file size must be exactly the product times the value size. Non-finite float values
/// are rejected (Input_error).
Binary_volume<> read_raw_volume(const std::string& path, std::array<int, 3> dims, Raw_type type,
                                bool big_endian, const Voxel_selection& sel = {},
                                Image_info* info = nullptr);

/// Writes `v` as a DGtal .vol file, inside voxels as 255 and outside as 0; version 2 stores
/// the payload raw, version 3 zlib-compressed. The header's Center-X/Y/Z follow DGtal's
/// convention (lower + (dims - 1) / 2); readers here ignore them. Throws Input_error for an
/// empty volume, a version other than 2 or 3, or a file that cannot be written.
void write_vol(const std::string& path, const Binary_volume<>& v, int version = 3);

}  // namespace dlap

#endif
