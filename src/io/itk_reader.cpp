// The optional ITK backend (CMake: DLAP_WITH_ITK, compiled only when ITK is found): DICOM
// series (a folder of one series' slices, ordered by GDCM from their positions) and single
// DICOM files through GDCM, and the formats dlap does not read itself (VTK legacy .vtk, GIPL,
// MRC). Only these ImageIOs are registered: ITK's NIfTI module would bring a second
// NIfTI library next to libnifti2, whose symbols have the same names.
#include <gdcmTrace.h>
#include <itkGDCMImageIO.h>
#include <itkGDCMImageIOFactory.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkGiplImageIOFactory.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageIOFactory.h>
#include <itkImageSeriesReader.h>
#include <itkMRCImageIOFactory.h>
#include <itkVTKImageIOFactory.h>

#include <filesystem>
#include <mutex>

#include "volume_io_internal.h"

namespace dlap::volume_detail {
namespace {

using Image = itk::Image<double, 3>;

// ITK and GDCM keep their factories and message settings in globals.
std::mutex& itk_mutex() {
  static std::mutex m;
  return m;
}

void set_up_itk() {
  static const bool done = [] {
    itk::Object::GlobalWarningDisplayOff();  // warnings would go to stderr; errors become Input_error
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
    gdcm::Trace::SetDebug(false);
    itk::GDCMImageIOFactory::RegisterOneFactory();
    itk::VTKImageIOFactory::RegisterOneFactory();
    itk::GiplImageIOFactory::RegisterOneFactory();
    itk::MRCImageIOFactory::RegisterOneFactory();
    return true;
  }();
  (void)done;
}

// The slices of the one DICOM series in `folder`, in GDCM's order (along the slice normal).
std::vector<std::string> series_files(const std::string& folder) {
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true);
  names->SetDirectory(folder);
  const std::vector<std::string>& uids = names->GetSeriesUIDs();
  if (uids.empty()) fail(folder, "no DICOM series in this folder");
  if (uids.size() > 1) {
    std::string list;
    for (std::size_t i = 0; i < uids.size() && i < 5; ++i) list += (i ? ", " : "") + uids[i];
    fail(folder, std::to_string(uids.size()) + " DICOM series in this folder (" + list + (uids.size() > 5 ? ", ..." : "") +
                     "): give the folder of one series");
  }
  return names->GetFileNames(uids[0]);
}

}  // namespace

bool itk_backend_available() { return true; }

Binary_volume<> read_itk(const std::string& path, const Voxel_selection& sel, Image_info* info,
                          const std::optional<Voxel_box>& box) {
  check_selection(path, sel);
  std::lock_guard<std::mutex> lock(itk_mutex());
  set_up_itk();
  try {
    const bool folder = std::filesystem::is_directory(path);
    const std::vector<std::string> files = folder ? series_files(path) : std::vector<std::string>{path};
    itk::ImageIOBase::Pointer io =
        folder || is_dicom(path) ? itk::ImageIOBase::Pointer(itk::GDCMImageIO::New())
                                 : itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::CommonEnums::IOFileMode::ReadMode);
    if (!io) fail(path, "unknown image format (the ITK backend reads DICOM, .vtk, .gipl and .mrc)");
    io->SetFileName(files[0]);
    io->ReadImageInformation();  // the header only: dimensions before any voxel is read
    if (io->GetNumberOfComponents() != 1)
      fail(path, std::to_string(io->GetNumberOfComponents()) + " components per voxel: dlap reads scalar images");
    const unsigned nd = io->GetNumberOfDimensions();
    if (nd < 2 || nd > 3) fail(path, std::to_string(nd) + "-D image: dlap reads 3-D volumes");
    std::array<int, 3> dims{1, 1, 1};
    for (unsigned a = 0; a < nd; ++a) dims[a] = checked_dimension(path, "dimension " + std::to_string(a), (long long)io->GetDimensions(a));
    if (folder) {
      if (dims[2] != 1) fail(path, "the series' files are volumes, not slices");
      dims[2] = checked_dimension(path, "number of slices", (long long)files.size());
    }
    check_volume_memory(path, dims, sizeof(double), box);  // ITK's buffer of doubles beside the volume

    Image::Pointer image;
    if (folder) {
      auto reader = itk::ImageSeriesReader<Image>::New();
      reader->SetImageIO(io);
      reader->SetFileNames(files);
      reader->Update();
      image = reader->GetOutput();
    } else {
      auto reader = itk::ImageFileReader<Image>::New();
      reader->SetImageIO(io);
      reader->SetFileName(path);
      reader->Update();
      image = reader->GetOutput();
    }
    const auto size = image->GetLargestPossibleRegion().GetSize();
    for (int a = 0; a < 3; ++a)
      if (static_cast<long long>(size[a]) != dims[a]) fail(path, "the voxel data does not match the header's dimensions");

    // world(i) = origin + D diag(spacing) i (ITK's convention; DICOM's patient frame in mm).
    File_geometry g;
    const auto& D = image->GetDirection();
    const auto& s = image->GetSpacing();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) g.axis[a][b] = s[a] * D(b, a);
      g.origin[a] = image->GetOrigin()[a];
    }
    Image_info local;
    Image_info& out = info ? *info : local;
    const Axis_map map = resolve_geometry(path, g, dims, out);
    const bool dicom = dynamic_cast<itk::GDCMImageIO*>(io.GetPointer()) != nullptr;
    out.geometry_source = dicom ? "DICOM (ITK)" : std::string(io->GetNameOfClass()) + " (ITK)";
    out.length_unit = dicom ? "mm" : "";

    Volume_builder builder(path, dims, sel, map, box);
    const double* data = image->GetBufferPointer();
    const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
    for (std::size_t i = 0; i < count; ++i) builder.push(data[i]);
    image = nullptr;  // ITK's buffer goes before the caller's next allocation
    return builder.finish(dicom ? (folder ? "DICOM series, " + std::to_string(files.size()) + " files" : "DICOM")
                                : std::string(io->GetNameOfClass()),
                          info);
  } catch (const itk::ExceptionObject& e) {
    fail(path, std::string("ITK: ") + e.GetDescription());
  }
}

}  // namespace dlap::volume_detail
