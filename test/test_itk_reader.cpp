// The optional ITK backend (built only when ITK is found): a DICOM series and a VTK file
// written here with ITK itself, read back by read_voxel_image and compared voxel for voxel
// with the ball they hold, with their spacing, origin and unit; and the errors of a folder
// with two series and of a folder with none.
#include <gtest/gtest.h>
#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkImageSeriesWriter.h>
#include <itkMetaDataObject.h>
#include <itkVTKImageIO.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dlap/io/volume_io.h"
#include "dlap/support/errors.h"

namespace {

namespace fs = std::filesystem;
using Volume = itk::Image<short, 3>;

// 12 x 10 x 8 voxels of 0.5 x 0.6 x 1.5 mm, origin (10, -20, 30); value 3 inside the
// ellipsoid |(i - 5.5) / 4.5, (j - 4.5) / 3.5, (k - 3.5) / 2.5| <= 1 (voxel indices), 0 outside.
constexpr int nx = 12, ny = 10, nz = 8;
bool inside(int i, int j, int k) {
  const double x = (i - 5.5) / 4.5, y = (j - 4.5) / 3.5, z = (k - 3.5) / 2.5;
  return x * x + y * y + z * z <= 1.0;
}

Volume::Pointer ball() {
  auto image = Volume::New();
  Volume::RegionType region;
  region.SetSize({{nx, ny, nz}});
  image->SetRegions(region);
  image->Allocate();
  const double spacing[3] = {0.5, 0.6, 1.5}, origin[3] = {10, -20, 30};
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) image->SetPixel({{i, j, k}}, inside(i, j, k) ? 3 : 0);
  return image;
}

// One file per slice, each with its position, in `folder`; `series` names the series.
void write_series(const fs::path& folder, const std::string& series, const std::string& prefix) {
  fs::create_directories(folder);
  const Volume::Pointer image = ball();
  auto io = itk::GDCMImageIO::New();
  io->KeepOriginalUIDOn();
  std::vector<std::string> names;
  std::vector<itk::MetaDataDictionary> dictionaries(nz);
  std::vector<itk::MetaDataDictionary*> pointers;
  for (int k = 0; k < nz; ++k) {
    itk::MetaDataDictionary& d = dictionaries[std::size_t(k)];
    auto set = [&](const std::string& tag, const std::string& value) { itk::EncapsulateMetaData<std::string>(d, tag, value); };
    set("0008|0060", "CT");
    set("0028|0004", "MONOCHROME2");
    set("0020|000d", "1.2.826.0.1.3680043.2.1125.1");  // study
    set("0020|000e", series);
    set("0020|0013", std::to_string(k + 1));
    set("0020|0032", "10\\-20\\" + std::to_string(30 + 1.5 * k));  // image position (patient)
    set("0020|0037", "1\\0\\0\\0\\1\\0");                         // row and column directions
    set("0028|0030", "0.6\\0.5");                                  // row spacing (y), column spacing (x)
    set("0018|0050", "1.5");
    pointers.push_back(&d);
    names.push_back((folder / (prefix + std::to_string(k) + ".dcm")).string());
  }
  auto writer = itk::ImageSeriesWriter<Volume, itk::Image<short, 2>>::New();
  writer->SetInput(image);
  writer->SetImageIO(io);
  writer->SetFileNames(names);
  writer->SetMetaDataDictionaryArray(&pointers);
  writer->Update();
}

class Itk_reader : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dlap_itk_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void expect_ball(const dlap::Binary_volume<>& v, const dlap::Image_info& info) {
    ASSERT_EQ(v.dims(), (std::array<int, 3>{nx, ny, nz}));
    std::size_t wrong = 0, count = 0;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          wrong += v.contains({i, j, k}) != inside(i, j, k);
          count += inside(i, j, k);
        }
    EXPECT_EQ(wrong, 0u);
    EXPECT_EQ(info.selected_voxels, count);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(info.spacing[std::size_t(a)], (std::array<double, 3>{0.5, 0.6, 1.5})[std::size_t(a)], 1e-6);
      EXPECT_NEAR(info.origin[std::size_t(a)], (std::array<double, 3>{10, -20, 30})[std::size_t(a)], 1e-6);
    }
    EXPECT_EQ(info.values, (std::vector<double>{0, 3}));
  }
  fs::path dir_;
};

TEST_F(Itk_reader, ADicomSeriesIsTheBallItHolds) {
  ASSERT_TRUE(dlap::reads_dicom());
  write_series(dir_ / "ct", "1.2.826.0.1.3680043.2.1125.2", "slice");
  dlap::Image_info info;
  const dlap::Binary_volume<> v = dlap::read_voxel_image((dir_ / "ct").string(), dlap::Voxel_selection{3}, &info);
  expect_ball(v, info);
  EXPECT_EQ(info.format, "DICOM series, 8 files");
  EXPECT_EQ(info.geometry_source, "DICOM (ITK)");
  EXPECT_EQ(info.length_unit, "mm");
}

TEST_F(Itk_reader, AVtkFileIsTheBallItHolds) {
  auto writer = itk::ImageFileWriter<Volume>::New();
  writer->SetInput(ball());
  writer->SetFileName((dir_ / "ball.vtk").string());
  writer->SetImageIO(itk::VTKImageIO::New());
  writer->Update();
  dlap::Image_info info;
  const dlap::Binary_volume<> v = dlap::read_voxel_image((dir_ / "ball.vtk").string(), dlap::Voxel_selection{3}, &info);
  expect_ball(v, info);
  EXPECT_EQ(info.length_unit, "");
}

TEST_F(Itk_reader, FoldersWithoutExactlyOneSeriesAreRefused) {
  write_series(dir_ / "two", "1.2.826.0.1.3680043.2.1125.3", "a");
  write_series(dir_ / "two", "1.2.826.0.1.3680043.2.1125.4", "b");
  try {
    dlap::read_voxel_image((dir_ / "two").string(), dlap::Voxel_selection{3});
    FAIL() << "two series were read as one";
  } catch (const dlap::Input_error& e) {
    EXPECT_NE(std::string(e.what()).find("2 DICOM series in this folder"), std::string::npos) << e.what();
  }
  // A file with the DICOM mark and nothing readable after it.
  fs::create_directories(dir_ / "broken");
  {
    std::ofstream f(dir_ / "broken" / "x.dcm", std::ios::binary);
    f << std::string(128, '\0') << "DICM" << "garbage";
  }
  EXPECT_THROW(dlap::read_voxel_image((dir_ / "broken" / "x.dcm").string(), dlap::Voxel_selection{1}), dlap::Input_error);
}

}  // namespace
