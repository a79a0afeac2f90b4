// Tests of the image formats of dlap/io/volume_io.h beyond DGtal's: NIfTI-1/2, NRRD, MetaImage,
// TIFF (multi-page and stacks), HDF5, and the geometry they carry (voxel size, origin, axis
// flips and permutations). Each file is written here, by hand from the format's specification
// or with the format's own library, from one voxel set; every reader must give that set back.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <nifti2_io.h>
#include <tiffio.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "dlap/io/volume_io.h"
#include "dlap/support/errors.h"
#include "dlap/support/resources.h"
#include "image_writers.h"

namespace fs = std::filesystem;
using namespace dlap;
using test::gzip;
using test::Sform;
using test::write_file;
using test::Dims;

namespace {

constexpr int X = 13, Y = 11, Z = 9;  // distinct sizes: a swapped axis shows

/// The test image: 0 outside, label 1 in a ball, label 2 in a small cube, label 3 at one voxel
/// (an asymmetric marker that shows flips).
std::uint8_t value_at(int x, int y, int z) {
  if (x == 1 && y == 2 && z == 3) return 3;
  if (x >= 9 && x <= 10 && y >= 7 && y <= 8 && z >= 5 && z <= 6) return 2;
  const double dx = x - 5.5, dy = y - 5.0, dz = z - 4.0;
  return dx * dx + dy * dy + dz * dz <= 3.2 * 3.2 ? 1 : 0;
}

std::vector<std::uint8_t> image_bytes() {
  std::vector<std::uint8_t> v;
  for (int z = 0; z < Z; ++z)
    for (int y = 0; y < Y; ++y)
      for (int x = 0; x < X; ++x) v.push_back(value_at(x, y, z));
  return v;
}

std::size_t count_value_at_least(std::uint8_t t) {
  std::size_t n = 0;
  for (std::uint8_t v : image_bytes()) n += v >= t;
  return n;
}

/// The volume must hold exactly the voxels of value >= 1 at their file position.
void expect_image(const Binary_volume<>& v) {
  ASSERT_EQ(v.dims(), (std::array<int, 3>{X, Y, Z}));
  std::size_t wrong = 0;
  for (int z = 0; z < Z; ++z)
    for (int y = 0; y < Y; ++y)
      for (int x = 0; x < X; ++x) wrong += v.contains({x, y, z}) != (value_at(x, y, z) >= 1);
  EXPECT_EQ(wrong, 0u);
}

const Dims dims{X, Y, Z};

std::string payload() {
  const std::vector<std::uint8_t> v = image_bytes();
  return std::string(v.begin(), v.end());
}

std::string nifti1_bytes(std::array<float, 3> pixdim, const Sform* sform = nullptr, char units = 2) {
  return test::nifti1_bytes(dims, payload(), pixdim, sform, units);
}
std::string nrrd_bytes(const std::string& encoding, const std::string& geometry) {
  return test::nrrd_bytes(dims, payload(), encoding, geometry);
}
std::string metaimage_header(const std::string& extra, const std::string& data_file) {
  return test::metaimage_header(dims, extra, data_file);
}
std::string multipage_tiff_bytes() { return test::multipage_tiff_bytes(dims, payload()); }

class Image_formats : public test::Test_with_folder {
 protected:
  Image_formats() : Test_with_folder("test_image_formats") {}
};

// ------------------------------------------------------------------ one voxel set, every format
TEST_F(Image_formats, EveryFormatWrittenFromItsSpecificationGivesTheSameVoxels) {
  write_file(file("ball.raw"), payload());
  write_file(file("ball.nii"), nifti1_bytes({1, 1, 1}));
  write_file(file("ball.nii.gz"), gzip(nifti1_bytes({1, 1, 1})));
  write_file(file("ball.nrrd"), nrrd_bytes("raw", ""));
  write_file(file("ball_gzip.nrrd"), nrrd_bytes("gzip", ""));
  write_file(file("ball.mha"), metaimage_header("", "LOCAL") + payload());
  write_file(file("ball.mhd"), metaimage_header("", "ball.data"));
  write_file(file("ball.data"), payload());
  write_file(file("ball_zlib.mha"), metaimage_header("CompressedData = True\n", "LOCAL") + gzip(payload()));
  write_file(file("ball.tif"), multipage_tiff_bytes());
  const std::size_t expected = count_value_at_least(1);

  Image_info raw_info;
  expect_image(read_raw_volume(file("ball.raw"), {X, Y, Z}, Raw_type::uint8, false, {}, &raw_info));
  const std::vector<std::pair<std::string, std::string>> files = {
      {"ball.nii", "NIfTI-1"},         {"ball.nii.gz", "NIfTI-1"},   {"ball.nrrd", "NRRD raw"},
      {"ball_gzip.nrrd", "NRRD gzip"}, {"ball.mha", "MetaImage"},    {"ball.mhd", "MetaImage"},
      {"ball_zlib.mha", "MetaImage zlib"}, {"ball.tif", "TIFF multi-page"}};
  for (const auto& [name, format] : files) {
    SCOPED_TRACE(name);
    Image_info info;
    const Binary_volume<> v = read_voxel_image(file(name), {}, &info);
    expect_image(v);
    EXPECT_EQ(info.format, format);
    EXPECT_EQ(info.selected_voxels, expected);
    EXPECT_EQ(v.count(), raw_info.selected_voxels);
    EXPECT_EQ(info.min_value, 0);
    EXPECT_EQ(info.max_value, 3);
    EXPECT_TRUE(info.axis_aligned);
  }
}

TEST_F(Image_formats, NrrdEncodingsByteOrdersAndDetachedData) {
  // Big-endian 16-bit raw (dlap's streaming decoder), ASCII (teem's), a detached header (teem's).
  std::string big, ascii;
  for (std::uint8_t v : image_bytes()) {
    big.push_back(char(0x01));  // 256 + v: the high byte first
    big.push_back(char(v));
    ascii += std::to_string(int(v)) + (ascii.size() % 50 ? " " : "\n");
  }
  const std::string sizes = "sizes: " + std::to_string(X) + " " + std::to_string(Y) + " " + std::to_string(Z) + "\n";
  write_file(file("big.nrrd"), "NRRD0004\ntype: ushort\ndimension: 3\n" + sizes + "endian: big\nencoding: raw\n\n" + big);
  write_file(file("ascii.nrrd"), "NRRD0004\ntype: uchar\ndimension: 3\n" + sizes + "encoding: ascii\n\n" + ascii);
  write_file(file("split.nhdr"), "NRRD0004\ntype: uchar\ndimension: 3\n" + sizes + "encoding: raw\ndata file: split.raw\n\n");
  write_file(file("split.raw"), payload());
  write_file(file("slicer.nhdr"), "NRRD0004\ntype: uchar\ndimension: 3\n" + sizes + "encoding: gzip\ndata file: slicer.raw.gz\n");
  write_file(file("slicer.raw.gz"), gzip(payload()));
  // Header lines ended by \r\n (Windows) and by a lone \r: the data starts after the blank line.
  write_file(file("crlf.nrrd"), "NRRD0004\r\ntype: uchar\r\ndimension: 3\r\n" + sizes.substr(0, sizes.size() - 1) +
                                    "\r\nencoding: gzip\r\n\r\n" + gzip(payload()));
  write_file(file("cr.nrrd"), "NRRD0004\rtype: uchar\rdimension: 3\r" + sizes.substr(0, sizes.size() - 1) +
                                  "\rencoding: raw\r\r" + payload());
  Image_info info;
  expect_image(read_voxel_image(file("crlf.nrrd"), {}, &info));
  expect_image(read_voxel_image(file("cr.nrrd"), {}, &info));
  expect_image(read_voxel_image(file("big.nrrd"), {257}, &info));
  EXPECT_EQ(info.min_value, 256);
  EXPECT_EQ(info.max_value, 259);
  expect_image(read_voxel_image(file("ascii.nrrd"), {}, &info));
  EXPECT_EQ(info.format, "NRRD ASCII");  // teem's name of the encoding
  expect_image(read_voxel_image(file("split.nhdr"), {}, &info));
  EXPECT_EQ(info.format, "NRRD raw");
  expect_image(read_voxel_image(file("slicer.nhdr"), {}, &info));  // as Slicer writes: .nhdr + .raw.gz
  EXPECT_EQ(info.format, "NRRD gzip");
}

TEST_F(Image_formats, LabelsSelectTheirUnion) {
  write_file(file("labels.nii"), nifti1_bytes({1, 1, 1}));
  const Voxel_selection two_and_three = Voxel_selection::labels_of({2, 3});
  Image_info info;
  const Binary_volume<> v = read_voxel_image(file("labels.nii"), two_and_three, &info);
  EXPECT_EQ(info.selected_voxels, 2u * 2u * 2u + 1u);  // the 2x2x2 cube and the marker
  EXPECT_TRUE(v.contains({1, 2, 3}));
  EXPECT_TRUE(v.contains({9, 7, 5}));
  EXPECT_FALSE(v.contains({5, 5, 4}));  // the ball's centre has label 1
  EXPECT_EQ(two_and_three.describe(), "labels 2, 3");
  EXPECT_THROW(read_voxel_image(file("labels.nii"), Voxel_selection::labels_of({std::nan("")})), Input_error);
}

// ------------------------------------------------------------------ geometry
TEST_F(Image_formats, VoxelSizeAndOriginComeFromEachHeader) {
  write_file(file("a.nii"), nifti1_bytes({0.5f, 0.25f, 2.0f}, nullptr, char(3)));  // micrometres
  write_file(file("a.nrrd"), nrrd_bytes("raw", "space: right-anterior-superior\nspace directions: (0.5,0,0) (0,0.25,0) "
                                               "(0,0,2)\nspace units: \"mm\" \"mm\" \"mm\"\nspace origin: (10,-20,30)\n"));
  write_file(file("b.nrrd"), nrrd_bytes("raw", "spacings: 0.5 0.25 2\n"));
  write_file(file("a.mha"), metaimage_header("ElementSpacing = 0.5 0.25 2\nOffset = 10 -20 30\n", "LOCAL") + payload());
  struct Case {
    const char* name;
    std::array<double, 3> origin;
    const char* source;
    const char* unit;
  };
  const Case cases[] = {{"a.nii", {0, 0, 0}, "pixdim", "um"},
                        {"a.nrrd", {10, -20, 30}, "space directions", "mm"},
                        {"b.nrrd", {0, 0, 0}, "spacings", ""},
                        {"a.mha", {10, -20, 30}, "ElementSpacing", ""}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Image_info info;
    expect_image(read_voxel_image(file(c.name), {}, &info));
    for (int a = 0; a < 3; ++a) {
      EXPECT_DOUBLE_EQ(info.spacing[a], (std::array<double, 3>{0.5, 0.25, 2.0})[a]);
      EXPECT_DOUBLE_EQ(info.origin[a], c.origin[a]);
    }
    EXPECT_EQ(info.geometry_source, c.source);
    EXPECT_EQ(info.length_unit, c.unit);
  }
  // NIfTI-1 geometry is single precision: 0.4 is read as the 0.4 the writer meant, not 0.4000000059604645.
  write_file(file("b.nii"), nifti1_bytes({0.4f, 0.4f, 0.4f}));
  Image_info tenths;
  read_voxel_image(file("b.nii"), {}, &tenths);
  EXPECT_EQ(tenths.spacing, (std::array<double, 3>{0.4, 0.4, 0.4}));
  Image_info none;
  write_file(file("plain.nrrd"), nrrd_bytes("raw", ""));
  read_voxel_image(file("plain.nrrd"), {}, &none);
  EXPECT_EQ(none.geometry_source, "");
  EXPECT_EQ(none.spacing, (std::array<double, 3>{1, 1, 1}));
}

/// World position of file voxel (i, j, k) under the sform rows.
std::array<double, 3> world(const Sform& s, int i, int j, int k) {
  std::array<double, 3> w{};
  for (int r = 0; r < 3; ++r) w[r] = s[r][0] * i + s[r][1] * j + s[r][2] * k + s[r][3];
  return w;
}

TEST_F(Image_formats, FlippedAndPermutedAxesAreMappedToTheWorldAxes) {
  // File axis i runs along -x, j along +z, k along -y (an LPS-like, permuted scan).
  const Sform sform{{{-0.5f, 0, 0, 40}, {0, 0, -2.0f, 7}, {0, 0.25f, 0, -3}}};
  write_file(file("permuted.nii"), nifti1_bytes({0.5f, 0.25f, 2.0f}, &sform));
  Image_info info;
  Binary_volume<> v = read_voxel_image(file("permuted.nii"), {3, 3}, &info);  // the marker only
  EXPECT_EQ(info.geometry_source, "sform");
  EXPECT_TRUE(info.axis_aligned);
  EXPECT_EQ(info.dims, (std::array<int, 3>{X, Z, Y}));
  EXPECT_EQ(info.spacing, (std::array<double, 3>{0.5, 2.0, 0.25}));
  ASSERT_EQ(v.count(), 1u);
  // The marker's world centre, through the volume's geometry, is where the sform puts it.
  v.set_geometry(1.0);
  Lattice_point marker{};
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v.at(i)) marker = v.point(i);
  const std::array<double, 3> expected = world(sform, 1, 2, 3);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(info.origin[a] + info.spacing[a] * marker[a], expected[a], 1e-9) << a;
  // Every voxel's world position is the lowest along each world axis at the volume's (0,0,0).
  const std::array<double, 3> corner_low{std::min(world(sform, 0, 0, 0)[0], world(sform, X - 1, 0, 0)[0]),
                                         std::min(world(sform, 0, 0, 0)[1], world(sform, 0, 0, Z - 1)[1]),
                                         std::min(world(sform, 0, 0, 0)[2], world(sform, 0, Y - 1, 0)[2])};
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(info.origin[a], corner_low[a], 1e-9) << a;
}

TEST_F(Image_formats, ObliqueGridsAreReportedNotRemapped) {
  const double c = std::cos(0.3), s = std::sin(0.3);
  const Sform sform{{{float(c), float(-s), 0, 0}, {float(s), float(c), 0, 0}, {0, 0, 1, 0}}};
  write_file(file("oblique.nii"), nifti1_bytes({1, 1, 1}, &sform));
  Image_info info;
  expect_image(read_voxel_image(file("oblique.nii"), {}, &info));  // index order kept
  EXPECT_FALSE(info.axis_aligned);
  EXPECT_NEAR(info.largest_axis_angle, 0.3 * 180 / 3.14159265358979323846, 1e-3);
  EXPECT_NEAR(info.spacing[0], 1.0, 1e-6);
}

TEST_F(Image_formats, TheShippedNiftiIsTheBunnyMirroredByItsSform) {
  Image_info info, vol_info;
  const Binary_volume<> nii = read_voxel_image(std::string(DLAP_DATA_DIR) + "/bunny-64-0.4mm.nii.gz", {}, &info);
  const Binary_volume<> vol = read_voxel_image(std::string(DLAP_DATA_DIR) + "/bunny-64.vol", {}, &vol_info);
  EXPECT_EQ(info.format, "NIfTI-1");
  EXPECT_EQ(info.selected_voxels, 47705u);
  EXPECT_EQ(info.spacing, (std::array<double, 3>{0.4, 0.4, 0.4}));
  EXPECT_EQ(info.length_unit, "mm");
  // srow_x = (-0.4, 0, 0, 12.6): file voxel i is at x = 12.6 - 0.4 i, the lowest (i = 63) at -12.6.
  EXPECT_EQ(info.origin, (std::array<double, 3>{12.6 - 0.4 * 63, -10, -4}));
  ASSERT_EQ(nii.dims(), vol.dims());
  std::size_t wrong = 0;
  for (int z = 0; z < 64; ++z)
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) wrong += nii.contains({x, y, z}) != vol.contains({63 - x, y, z});
  EXPECT_EQ(wrong, 0u);
}

// ------------------------------------------------------------------ the formats' own libraries
TEST_F(Image_formats, NiftiWrittenByNiftiioWithScalingAndSixteenBits) {
  const int64_t dims[8] = {3, X, Y, Z, 1, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, DT_INT16, 1);
  ASSERT_NE(nim, nullptr);
  auto* data = static_cast<std::int16_t*>(nim->data);
  const std::vector<std::uint8_t> v = image_bytes();
  for (std::size_t i = 0; i < v.size(); ++i) data[i] = std::int16_t(v[i] * 100 - 50);  // stored
  nim->scl_slope = 0.01;  // value = 0.01 stored + 0.5 = label
  nim->scl_inter = 0.5;
  nim->dx = nim->pixdim[1] = 0.7;
  nim->dy = nim->pixdim[2] = 0.7;
  nim->dz = nim->pixdim[3] = 0.7;
  nim->xyz_units = NIFTI_UNITS_MM;
  ASSERT_EQ(nifti_set_filenames(nim, file("lib.nii.gz").c_str(), 0, 1), 0);
  nifti_image_write(nim);
  nifti_image_free(nim);
  Image_info info;
  expect_image(read_voxel_image(file("lib.nii.gz"), {0.9}, &info));  // labels >= 1, after scaling
  EXPECT_NEAR(info.max_value, 3.0, 1e-6);  // NIfTI-1 stores the slope as a float
  EXPECT_NEAR(info.min_value, 0.0, 1e-6);
  read_voxel_image(file("lib.nii.gz"), {0.9, 1.1}, &info);  // label 1 only
  EXPECT_EQ(info.selected_voxels, count_value_at_least(1) - count_value_at_least(2));
  EXPECT_NEAR(info.spacing[2], 0.7, 1e-6);
  EXPECT_EQ(info.length_unit, "mm");
}

TEST_F(Image_formats, TiledCompressedSixteenBitTiffByLibtiff) {
  TIFF* tif = TIFFOpen(file("tiled.tif").c_str(), "w8");  // BigTIFF
  ASSERT_NE(tif, nullptr);
  const std::vector<std::uint8_t> v = image_bytes();
  for (int z = 0; z < Z; ++z) {
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, X);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, Y);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 16);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
    TIFFSetField(tif, TIFFTAG_TILEWIDTH, 16);
    TIFFSetField(tif, TIFFTAG_TILELENGTH, 16);
    std::vector<std::uint16_t> tile(16 * 16, 0);
    for (int y = 0; y < Y; ++y)
      for (int x = 0; x < X; ++x) tile[std::size_t(y) * 16 + x] = std::uint16_t(1000 * v[std::size_t(z) * X * Y + y * X + x]);
    ASSERT_GE(TIFFWriteTile(tif, tile.data(), 0, 0, 0, 0), 0);
    TIFFWriteDirectory(tif);
  }
  TIFFClose(tif);
  Image_info info;
  expect_image(read_voxel_image(file("tiled.tif"), {1000}, &info));
  EXPECT_EQ(info.max_value, 3000);
  EXPECT_EQ(info.geometry_source, "");
}

TEST_F(Image_formats, TiffStacksInNaturalOrder) {
  fs::create_directories(dir_ / "stack");
  const std::vector<std::uint8_t> v = image_bytes();
  for (int z = 0; z < Z; ++z) {  // slice_2 must come before slice_10: name order would not do it
    TIFF* tif = TIFFOpen((dir_ / "stack" / ("slice_" + std::to_string(z * 5) + ".tif")).c_str(), "w");
    ASSERT_NE(tif, nullptr);
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, X);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, Y);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 4);
    for (int y = 0; y < Y; ++y)
      ASSERT_GE(TIFFWriteScanline(tif, const_cast<std::uint8_t*>(v.data()) + std::size_t(z) * X * Y + y * X, y, 0), 0);
    TIFFClose(tif);
  }
  Image_info info;
  expect_image(read_voxel_image((dir_ / "stack").string(), {}, &info));
  EXPECT_EQ(info.format, "TIFF stack");
  expect_image(read_voxel_image((dir_ / "stack" / "slice_*.tif").string()));
  EXPECT_THROW(read_voxel_image((dir_ / "stack" / "none_*.tif").string()), Input_error);
}

void write_hdf5(const std::string& path, bool with_size) {
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t group = H5Gcreate2(file, "/scan", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t extent[3] = {Z, Y, X}, chunk[3] = {4, 8, 8};
  hid_t space = H5Screate_simple(3, extent, nullptr);
  hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, 3, chunk);
  H5Pset_deflate(plist, 4);
  hid_t ds = H5Dcreate2(group, "labels", H5T_STD_U16BE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  const std::vector<std::uint8_t> v = image_bytes();
  H5Dwrite(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  if (with_size) {
    const hsize_t three = 3;
    hid_t aspace = H5Screate_simple(1, &three, nullptr);
    hid_t attribute = H5Acreate2(ds, "element_size_um", H5T_NATIVE_FLOAT, aspace, H5P_DEFAULT, H5P_DEFAULT);
    const float size[3] = {2.0f, 0.25f, 0.5f};  // z, y, x
    H5Awrite(attribute, H5T_NATIVE_FLOAT, size);
    H5Aclose(attribute);
    H5Sclose(aspace);
  }
  H5Dclose(ds);
  H5Pclose(plist);
  H5Sclose(space);
  H5Gclose(group);
  H5Fclose(file);
}

TEST_F(Image_formats, Hdf5DatasetsAndSubBoxes) {
  write_hdf5(file("scan.h5"), true);
  Image_info info;
  expect_image(read_voxel_image(file("scan.h5") + ":/scan/labels", {}, &info));
  EXPECT_EQ(info.format, "HDF5 uint16");
  EXPECT_EQ(info.spacing, (std::array<double, 3>{0.5, 0.25, 2.0}));
  EXPECT_EQ(info.length_unit, "um");
  // A sub-box: exactly the voxels of the box, its origin at the box's first voxel.
  // A sub-box: exactly the voxels of the box, at the whole dataset's lattice coordinates.
  const Voxel_box box{{8, 6, 4}, {4, 4, 3}};
  const Binary_volume<> sub = read_hdf5_volume(file("scan.h5"), "/scan/labels", {2}, &info, box);
  ASSERT_EQ(sub.dims(), box.dims);
  EXPECT_EQ(sub.lower(), (Lattice_point{8, 6, 4}));
  std::size_t wrong = 0;
  for (int z = 4; z < 7; ++z)
    for (int y = 6; y < 10; ++y)
      for (int x = 8; x < 12; ++x) wrong += sub.contains({x, y, z}) != (value_at(x, y, z) >= 2);
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(info.selected_voxels, 8u);
  EXPECT_EQ(info.box_reading, "by hyperslab");
  EXPECT_EQ(info.image_dims, (std::array<int, 3>{X, Y, Z}));
  EXPECT_THROW(read_hdf5_volume(file("scan.h5"), "/scan/labels", {}, nullptr, Voxel_box{{10, 0, 0}, {4, 1, 1}}),
               Input_error);
}

// ------------------------------------------------------------------ boxes
void expect_input_error(const std::function<void()>& f, const std::string& fragment);

/// `box` read from `path` must hold the voxels of the whole read in the box, at the same lattice
/// coordinates, and nothing else.
void expect_box_of_whole(const std::string& path, const Binary_volume<>& whole, const Voxel_box& box,
                         const std::string& how) {
  SCOPED_TRACE(path + " box at " + std::to_string(box.lower[0]) + "," + std::to_string(box.lower[1]) + "," +
               std::to_string(box.lower[2]));
  Image_info info;
  const Binary_volume<> part = read_voxel_image(path, {}, &info, box);
  ASSERT_EQ(part.dims(), box.dims);
  EXPECT_EQ(part.lower(), (Lattice_point{int(box.lower[0]), int(box.lower[1]), int(box.lower[2])}));
  EXPECT_EQ(info.image_dims, whole.dims());
  EXPECT_EQ(info.box_reading, how);
  std::size_t wrong = 0, inside = 0;
  for (int z = 0; z < box.dims[2]; ++z)
    for (int y = 0; y < box.dims[1]; ++y)
      for (int x = 0; x < box.dims[0]; ++x) {
        const Lattice_point p{int(box.lower[0]) + x, int(box.lower[1]) + y, int(box.lower[2]) + z};
        wrong += part.contains(p) != whole.contains(p);
        inside += whole.contains(p);
      }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(info.selected_voxels, inside);
  EXPECT_EQ(part.count(), inside);
}

TEST_F(Image_formats, EveryFormatReadsAnyBoxOfItsVoxels) {
  write_file(file("ball.nii"), nifti1_bytes({1, 1, 1}));
  write_file(file("ball.nii.gz"), gzip(nifti1_bytes({1, 1, 1})));
  write_file(file("ball.nrrd"), nrrd_bytes("raw", ""));
  write_file(file("ball_gzip.nrrd"), nrrd_bytes("gzip", ""));
  std::string ascii;
  for (std::uint8_t v : image_bytes()) ascii += std::to_string(int(v)) + "\n";
  write_file(file("ascii.nrrd"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: " + std::to_string(X) + " " +
                                     std::to_string(Y) + " " + std::to_string(Z) + "\nencoding: ascii\n\n" + ascii);
  write_file(file("ball.mhd"), metaimage_header("", "ball.data"));
  write_file(file("ball.data"), payload());
  write_file(file("ball_zlib.mha"), metaimage_header("CompressedData = True\n", "LOCAL") + gzip(payload()));
  write_file(file("ball.tif"), multipage_tiff_bytes());
  // File axis i along -x, j along +z, k along -y: boxes are in the volume's (world) axes.
  const Sform sform{{{-0.5f, 0, 0, 40}, {0, 0, -2.0f, 7}, {0, 0.25f, 0, -3}}};
  write_file(file("permuted.nii"), nifti1_bytes({0.5f, 0.25f, 2.0f}, &sform));
  write_file(file("permuted.nii.gz"), gzip(nifti1_bytes({0.5f, 0.25f, 2.0f}, &sform)));
  const std::string offset = "by offset (only the box's rows)", stream = "streamed from the start, the box kept";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"ball.nii", offset},        {"ball.nii.gz", stream},     {"ball.nrrd", offset},
      {"ball_gzip.nrrd", stream},  {"ascii.nrrd", "the whole image decoded, the box kept"},
      {"ball.mhd", offset},        {"ball_zlib.mha", stream},   {"ball.tif", "by page (only the box's pages)"},
      {"permuted.nii", offset},    {"permuted.nii.gz", stream}};
  for (const auto& [name, how] : files) {
    const Binary_volume<> whole = read_voxel_image(file(name));
    const std::array<int, 3> d = whole.dims();
    ASSERT_GT(whole.count(), 0u);
    // A first layer, a slab, an inner box cut on every axis, the last layer, the last voxel, all.
    for (const Voxel_box& box : {Voxel_box{{0, 0, 0}, {d[0], d[1], 1}}, Voxel_box{{0, 0, 2}, {d[0], d[1], 3}},
                                 Voxel_box{{3, 2, 1}, {d[0] - 5, d[1] - 4, d[2] - 2}},
                                 Voxel_box{{0, 0, d[2] - 1}, {d[0], d[1], 1}},
                                 Voxel_box{{d[0] - 1, d[1] - 1, d[2] - 1}, {1, 1, 1}}, Voxel_box{{0, 0, 0}, d}})
      expect_box_of_whole(file(name), whole, box, how);
    expect_input_error([&] { read_voxel_image(file(name), {}, nullptr, Voxel_box{{1, 0, 0}, d}); },
                       "is not inside the image's [0, " + std::to_string(d[0]) + ")");
  }
  const Binary_volume<> whole = read_raw_volume(file("ball.data"), dims, Raw_type::uint8, false);
  Image_info info;
  const Voxel_box box{{2, 3, 4}, {7, 5, 3}};
  const Binary_volume<> part = read_raw_volume(file("ball.data"), dims, Raw_type::uint8, false, {}, &info, box);
  EXPECT_EQ(info.box_reading, offset);
  std::size_t wrong = 0;
  for (int z = 4; z < 7; ++z)
    for (int y = 3; y < 8; ++y)
      for (int x = 2; x < 9; ++x) wrong += part.contains({x, y, z}) != whole.contains({x, y, z});
  EXPECT_EQ(wrong, 0u);
}

TEST_F(Image_formats, BoxesOfACompressedFileStartAtItsIndexedPlaces) {
  // 4 MiB of random labels (deflate cannot shrink them much: many blocks) as .nii.gz and .vol v3.
  const Dims big{128, 128, 256};
  std::string voxels(std::size_t(big[0]) * big[1] * big[2], char(0));
  std::uint64_t state = 12345;
  for (char& v : voxels) v = char(((state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 61) & 3);
  write_file(file("noise.nii.gz"), gzip(test::nifti1_bytes(big, voxels, {1, 1, 1})));
  const Binary_volume<> noise = read_voxel_image(file("noise.nii.gz"));  // the first reading indexes it
  write_vol(file("noise.vol"), noise, 3);
  for (const std::string name : {"noise.nii.gz", "noise.vol"}) {
    const Binary_volume<> whole = read_voxel_image(file(name));
    ASSERT_GT(whole.count(), voxels.size() / 2) << name;
    // Slabs from the top down (the index only helps forward of its places), and one inner box.
    for (int z0 : {224, 160, 96, 70})
      expect_box_of_whole(file(name), whole, Voxel_box{{0, 0, z0}, {big[0], big[1], 16}},
                          "inflated from the file's last indexed place before the box, the box kept");
    expect_box_of_whole(file(name), whole, Voxel_box{{5, 7, 130}, {50, 60, 70}},
                        "inflated from the file's last indexed place before the box, the box kept");
    // Before the first place (1 MiB of output): from the start.
    expect_box_of_whole(file(name), whole, Voxel_box{{0, 0, 0}, {big[0], big[1], 4}}, "streamed from the start, the box kept");
  }
}

TEST_F(Image_formats, ABoxOfAnImageTooLargeForTheMemoryLimitIsRead) {
  // 256^3 bytes (16 MiB) under a limit that leaves 8 MiB free: the whole image is refused
  // before anything large is allocated, a slab of 8 layers (512 KiB) is read.
  const int n = 256;
  std::size_t expected = 0;
  {
    std::string bytes(std::size_t(n) * n * n, char(0));
    for (std::size_t i = 0; i < bytes.size(); i += 7) bytes[i] = char(1);
    write_file(file("big.raw"), bytes);
    for (std::size_t i = std::size_t(60) * n * n; i < std::size_t(68) * n * n; ++i) expected += bytes[i] == 1;
  }
  release_free_memory();
  const std::size_t previous = memory_limit_bytes();
  set_memory_limit_bytes(memory_in_use_bytes() + (std::size_t(8) << 20));
  EXPECT_THROW(read_raw_volume(file("big.raw"), {n, n, n}, Raw_type::uint8, false), Resource_error);
  Binary_volume<> slab;
  EXPECT_NO_THROW(slab = read_raw_volume(file("big.raw"), {n, n, n}, Raw_type::uint8, false, {}, nullptr,
                                         Voxel_box{{0, 0, 60}, {n, n, 8}}));
  set_memory_limit_bytes(previous);
  EXPECT_EQ(slab.count(), expected);
}

// ------------------------------------------------------------------ bad files
void expect_input_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one containing '" << fragment << "'";
  } catch (const Input_error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST_F(Image_formats, BadFilesGiveErrorsThatNameTheProblem) {
  std::string nii = nifti1_bytes({1, 1, 1});
  write_file(file("short.nii"), nii.substr(0, nii.size() - 10));
  expect_input_error([&] { read_voxel_image(file("short.nii")); }, "short.nii: truncated payload: 1277 bytes");
  write_file(file("garbage.nii"), std::string(400, 'x'));
  expect_input_error([&] { read_voxel_image(file("garbage.nii")); }, "not a NIfTI file: sizeof_hdr is");
  std::string four_d = nii;
  const std::int16_t d4[2] = {4, 2};
  std::memcpy(&four_d[40], &d4[0], 2);
  std::memcpy(&four_d[48], &d4[1], 2);
  write_file(file("4d.nii"), four_d);
  expect_input_error([&] { read_voxel_image(file("4d.nii")); }, "dlap reads one 3-D volume");

  write_file(file("short.nrrd"), nrrd_bytes("raw", "").substr(0, 200));
  expect_input_error([&] { read_voxel_image(file("short.nrrd")); }, "short.nrrd: truncated payload");
  write_file(file("corrupt.nrrd"), nrrd_bytes("gzip", "").substr(0, 150) + std::string(40, 'x'));
  expect_input_error([&] { read_voxel_image(file("corrupt.nrrd")); }, "corrupt.nrrd: corrupt zlib stream");
  write_file(file("short.nhdr"), std::string("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 13 11 9\n"
                                 "encoding: raw\ndata file: short.raw\n\n"));
  write_file(file("short.raw"), payload().substr(0, 100));
  expect_input_error([&] { read_voxel_image(file("short.nhdr")); }, "short.raw: truncated payload");
  write_file(file("skip.nrrd"), std::string("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 13 11 9\nbyte skip: 4\n"
                                "encoding: gzip\n\n") + gzip(payload()));
  expect_input_error([&] { read_voxel_image(file("skip.nrrd")); }, "byte skip are not supported with gzip data");
  write_file(file("bad.nrrd"), "NRRD0004\ntype: banana\n\n");
  expect_input_error([&] { read_voxel_image(file("bad.nrrd")); }, "not a readable NRRD file");
  write_file(file("text.nrrd"), "0\n\n");  // teem alone would read a plain-text image
  expect_input_error([&] { read_voxel_image(file("text.nrrd")); }, "not a NRRD file");

  write_file(file("short.mha"), metaimage_header("", "LOCAL") + payload().substr(0, 100));
  expect_input_error([&] { read_voxel_image(file("short.mha")); }, "truncated payload");
  write_file(file("long.mha"), metaimage_header("", "LOCAL") + payload() + "xx");
  expect_input_error([&] { read_voxel_image(file("long.mha")); }, "payload longer than declared");
  write_file(file("type.mha"), metaimage_header("", "LOCAL").replace(metaimage_header("", "LOCAL").find("MET_UCHAR"), 9, "MET_RGB"));
  expect_input_error([&] { read_voxel_image(file("type.mha")); }, "ElementType = MET_RGB is not supported");
  write_file(file("nodata.mhd"), metaimage_header("", "missing.raw"));
  expect_input_error([&] { read_voxel_image(file("nodata.mhd")); }, "missing.raw cannot be opened: no such file");
  write_file(file("bomb.mha"), test::metaimage_header({1000, 1000, 1000}, "CompressedData = True\n", "LOCAL") + gzip("tiny"));
  expect_input_error([&] { read_voxel_image(file("bomb.mha")); }, "truncated compressed payload");
  write_file(file("text.mha"), "hello world\n");
  expect_input_error([&] { read_voxel_image(file("text.mha")); }, "not a MetaImage header");

  const std::string tiff = multipage_tiff_bytes();
  write_file(file("cut.tif"), tiff.substr(0, 40));
  expect_input_error([&] { read_voxel_image(file("cut.tif")); }, "cut.tif");
  write_file(file("text.tif"), "not a tiff at all");
  expect_input_error([&] { read_voxel_image(file("text.tif")); }, "not a readable TIFF file");

  write_hdf5(file("scan.h5"), false);
  expect_input_error([&] { read_voxel_image(file("scan.h5") + ":/scan/nothing"); }, "no such dataset");
  expect_input_error([&] { read_voxel_image(file("scan.h5") + ":/scan"); }, "not a dataset");
  expect_input_error([&] { read_voxel_image(file("scan.h5")); }, "name one as FILE:/DATASET");
  write_file(file("fake.h5"), "not hdf5");
  expect_input_error([&] { read_voxel_image(file("fake.h5") + ":/x"); }, "not an HDF5 file");
}

// DICOM goes through the optional ITK backend (test_itk_reader.cpp when it is built): without
// it, a DICOM file or folder is refused with how to get it; with it, a broken file is refused.
TEST_F(Image_formats, DicomNeedsTheItkBackend) {
  fs::create_directories(dir_ / "series");
  write_file((dir_ / "series" / "IM0001").string(), std::string(128, '\0') + "DICM" + std::string(20, 'x'));
  const std::string folder = (dir_ / "series").string(), file = (dir_ / "series" / "IM0001").string();
  const std::string without = ": DICOM is read through ITK, and this dlap was built without it";
  expect_input_error([&] { read_voxel_image(folder); }, folder + (reads_dicom() ? ": no DICOM series in this folder" : without));
  expect_input_error([&] { read_voxel_image(file); }, file + (reads_dicom() ? ": ITK: " : without));
}

TEST_F(Image_formats, HugeHeadersAreRefusedBeforeAllocating) {
  std::string nii = nifti1_bytes({1, 1, 1});
  const std::int16_t big = 32000;
  for (int i = 1; i <= 3; ++i) std::memcpy(&nii[40 + 2 * i], &big, 2);
  write_file(file("huge.nii"), nii);
  EXPECT_THROW(read_voxel_image(file("huge.nii")), Resource_error);
  write_file(file("huge.mha"), "ObjectType = Image\nNDims = 3\nDimSize = 100000 100000 100000\nElementType = MET_UCHAR\n"
                               "ElementDataFile = LOCAL\n");
  EXPECT_THROW(read_voxel_image(file("huge.mha")), Resource_error);
}

}  // namespace
