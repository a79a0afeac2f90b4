// Built instead of itk_reader.cpp when ITK is not found (or DLAP_WITH_ITK is off): the formats
// that need it are refused with how to get them.
#include "volume_io_internal.h"

namespace dlap::volume_detail {

bool itk_backend_available() { return false; }

Binary_volume<> read_itk(const std::string& path, const Voxel_selection&, Image_info*, const std::optional<Voxel_box>&) {
  fail(path, std::string(is_dicom(path) ? "DICOM" : "this format") +
                 " is read through ITK, and this dlap was built without it: install libinsighttoolkit5-dev and "
                 "rebuild (CMake option DLAP_WITH_ITK, on when ITK is found), or convert the image to NIfTI or NRRD "
                 "(e.g. with dcm2niix or 3D Slicer)");
}

}  // namespace dlap::volume_detail
