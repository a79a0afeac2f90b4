// Tests of the dlap tool on images in the formats of scanners and segmentations: the voxel
// size of the file sets every length (areas scale by its square), --spacing and --origin
// replace it, --label/--labels select labels, and what dlap cannot do yet is refused clearly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"
#include "image_writers.h"

namespace {

namespace fs = std::filesystem;
using dlap_test::Result;
using dlap_test::run;
using dlap::test::Dims;

/// A 9^3 image: label 1 in a 3 x 4 x 5 box (2 (12 + 20 + 15) = 94 surfels), label 2 in a
/// 2 x 2 x 2 cube apart from it (24 surfels).
const Dims dims{9, 9, 9};
std::string labelled_voxels() {
  std::string v(9 * 9 * 9, '\0');
  for (int z = 1; z < 6; ++z)
    for (int y = 1; y < 5; ++y)
      for (int x = 1; x < 4; ++x) v[std::size_t(x + 9 * (y + 9 * z))] = 1;
  for (int z = 6; z < 8; ++z)
    for (int y = 6; y < 8; ++y)
      for (int x = 6; x < 8; ++x) v[std::size_t(x + 9 * (y + 9 * z))] = 2;
  return v;
}

class Cli_images : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dlap_cli_images_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string nifti(const std::string& name, std::array<float, 3> pixdim, const dlap::test::Sform* sform = nullptr) {
    const std::string path = (dir_ / name).string();
    dlap::test::write_file(path, dlap::test::nifti1_bytes(dims, labelled_voxels(), pixdim, sform));
    return path;
  }
  nlohmann::json surface(const std::string& args) { return dlap_test::json("surface " + args); }
  fs::path dir_;
};

TEST_F(Cli_images, TheFilesVoxelSizeScalesEveryLength) {
  const nlohmann::json unit = surface("--input " + nifti("one.nii", {1, 1, 1}) + " --label 1");
  const nlohmann::json half = surface("--input " + nifti("half.nii", {0.5f, 0.5f, 0.5f}) + " --label 1");
  EXPECT_EQ(unit["surfels"], 94);
  EXPECT_EQ(half["surfels"], 94);
  EXPECT_DOUBLE_EQ(unit["trivial_area"].get<double>(), 94.0);
  EXPECT_DOUBLE_EQ(half["trivial_area"].get<double>(), 94.0 * 0.25);
  EXPECT_EQ(half["h"], 0.5);
  EXPECT_EQ(half["length_unit"], "mm");
  // --spacing replaces the file's size (and the unit is then the caller's).
  const nlohmann::json two = surface("--input " + nifti("flag.nii", {0.5f, 0.5f, 0.5f}) + " --label 1 --spacing 2");
  EXPECT_DOUBLE_EQ(two["trivial_area"].get<double>(), 94.0 * 4);
  EXPECT_EQ(two["length_unit"], "unknown");
  // A DGtal .vol stores no size: voxel units.
  EXPECT_EQ(surface("--input " + std::string(DLAP_DATA_DIR) + "/bunny-32.vol")["length_unit"], "unknown");
}

TEST_F(Cli_images, LabelsAreSelectedOneOrSeveral) {
  const std::string path = nifti("labels.nii", {1, 1, 1});
  EXPECT_EQ(surface("--input " + path + " --label 2")["surfels"], 24);
  EXPECT_EQ(surface("--input " + path + " --labels 1,2")["surfels"], 94 + 24);
  EXPECT_EQ(surface("--input " + path)["surfels"], 94 + 24);  // default: every nonzero value
  std::string err;
  const Result none = run("surface --json --input " + path + " --label 7", &err);
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(err.find("no voxel has a value in label 7 (the image's values range over [0, 2]"), std::string::npos) << err;
  const Result both = run("surface --input " + path + " --label 1 --lower 2", &err);
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(err.find("--lower does not apply here"), std::string::npos) << err;
  const Result mesh = run("surface --shape sphere --label 1", &err);
  EXPECT_EQ(mesh.code, 2);
  EXPECT_NE(err.find("--label does not apply here"), std::string::npos) << err;
}

TEST_F(Cli_images, EachLabelRunsOncePerLabelWithItsOwnOutput) {
  const std::string path = nifti("labels.nii", {1, 1, 1});
  const std::string off = (dir_ / "part.off").string();
  const Result r = run("surface --quiet --json --input " + path + " --each-label -o " + off);
  ASSERT_EQ(r.code, 0);
  std::istringstream lines(r.out);
  std::string first, second, extra;
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_FALSE(std::getline(lines, extra));
  EXPECT_EQ(nlohmann::json::parse(first)["surfels"], 94);
  EXPECT_EQ(nlohmann::json::parse(second)["surfels"], 24);
  EXPECT_NE(nlohmann::json::parse(second)["input"].get<std::string>().find("label 2"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "part_label1.off"));
  EXPECT_TRUE(fs::exists(dir_ / "part_label2.off"));
  EXPECT_FALSE(fs::exists(dir_ / "part.off"));
  // A grey-level image (floats) is not a label image.
  std::string header = dlap::test::metaimage_header(dims, "", "LOCAL");
  header.replace(header.find("MET_UCHAR"), 9, "MET_FLOAT");
  std::string values;
  for (int i = 0; i < 9 * 9 * 9; ++i) dlap::test::append(values, float(i % 10) * 0.25f);
  const std::string grey = (dir_ / "grey.mha").string();
  dlap::test::write_file(grey, header + values);
  std::string err;
  EXPECT_EQ(run("surface --input " + grey + " --each-label", &err).code, 2);
  EXPECT_NE(err.find("--each-label needs a label image"), std::string::npos) << err;
  EXPECT_NE(err.find("range over [0, 2.25]"), std::string::npos) << err;
  const std::string ramp = path;
  EXPECT_EQ(run("surface --input " + ramp + " --each-label --lower 3", &err).code, 2);
  EXPECT_NE(err.find("--lower does not apply here"), std::string::npos) << err;
}

TEST_F(Cli_images, AnisotropicGridsStayAnisotropicObliqueOnesAreRefused) {
  std::string err;
  const std::string aniso = nifti("aniso.nii", {0.5f, 0.5f, 1.0f});
  // The 3 x 4 x 5 box of 0.5 x 0.5 x 1 voxels: faces normal to x (2 x 4 x 5, area 0.5), to y
  // (2 x 3 x 5, area 0.5) and to z (2 x 3 x 4, area 0.25).
  const nlohmann::json native = surface("--input " + aniso + " --label 1");
  EXPECT_EQ(native["surfels"], 94);
  EXPECT_EQ(native["trivial_area"], 40 * 0.5 + 30 * 0.5 + 24 * 0.25);
  EXPECT_EQ(native["spacing"], nlohmann::json::array({0.5, 0.5, 1.0}));
  EXPECT_EQ(native["h"], 1.0);  // the rules' h: the largest voxel size
  EXPECT_FALSE(native.contains("resampled_from"));
  EXPECT_EQ(surface("--input " + aniso + " --label 1 --spacing 1")["trivial_area"], 94);  // the user's choice
  const Result combi = run("laplace --input " + aniso + " --label 1 --operator combi", &err);
  EXPECT_EQ(combi.code, 2);
  EXPECT_NE(err.find("operator combi (L_COMBI / h^2) needs cubic voxels"), std::string::npos) << err;
  // --resample: the 3 x 4 x 5 box of 0.5 x 0.5 x 1 voxels spans 4 along z: 9 cubes of 0.5, and
  // one more at each end, where trilinear interpolation reaches 1/2 halfway: 3 x 4 x 11 cubes.
  const nlohmann::json cubes = surface("--input " + aniso + " --label 1 --resample");
  EXPECT_EQ(cubes["inside_voxels"], 3 * 4 * 11);
  EXPECT_EQ(cubes["h"], 0.5);
  EXPECT_EQ(cubes["resampled_from"], nlohmann::json::array({0.5, 0.5, 1.0}));
  ASSERT_EQ(cubes["warnings"].size(), 1u);
  EXPECT_NE(cubes["warnings"][0].get<std::string>().find("resampled to cubes"), std::string::npos);
  const Result cubic = run("surface --input " + nifti("cubic.nii", {1, 1, 1}) + " --resample", &err);
  EXPECT_EQ(cubic.code, 2);
  EXPECT_NE(err.find("--resample does not apply here: the voxels are cubes already"), std::string::npos) << err;

  const dlap::test::Sform rotated{{{0.8f, -0.6f, 0, 0}, {0.6f, 0.8f, 0, 0}, {0, 0, 1, 0}}};
  const std::string oblique = nifti("oblique.nii", {1, 1, 1}, &rotated);
  const Result o = run("surface --input " + oblique, &err);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(err.find("the voxel axes are oblique (36.8699 degrees"), std::string::npos) << err;
  EXPECT_EQ(surface("--input " + oblique + " --label 1 --spacing 1")["surfels"], 94);
  const Result twice = run("surface --input " + oblique + " --spacing 1 --h 1", &err);
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(err.find("--h and --spacing both give the voxel size"), std::string::npos) << err;
}

TEST_F(Cli_images, TheOriginPlacesTheSurface) {
  // A flipped x axis: the file's voxel 0 is the largest x. The PLY vertices of the surface
  // then lie where the sform puts the voxels, shifted by --origin when it is given.
  const dlap::test::Sform flipped{{{-1, 0, 0, 100}, {0, 1, 0, 0}, {0, 0, 1, 0}}};
  const std::string path = nifti("flipped.nii", {1, 1, 1}, &flipped);
  const std::string off = (dir_ / "s.off").string();
  auto x_range = [&](const std::string& extra) {
    EXPECT_EQ(run("surface --quiet --input " + path + " --label 2 -o " + off + extra).code, 0);
    std::ifstream in(off);
    std::string magic;
    std::size_t vertices = 0, faces = 0, edges = 0;
    in >> magic >> vertices >> faces >> edges;
    std::array<double, 2> range{1e9, -1e9};
    for (std::size_t i = 0; i < vertices; ++i) {
      double x, y, z;
      in >> x >> y >> z;
      range = {std::min(range[0], x), std::max(range[1], x)};
    }
    return range;
  };
  // Label 2 fills file x = 6, 7: world x = 100 - 7 .. 100 - 6, faces half a voxel further.
  EXPECT_EQ(x_range(""), (std::array<double, 2>{92.5, 94.5}));
  // With --origin 0,0,0 the volume's first voxel (the file's last, x = 8) is at 0: label 2
  // is at volume x = 1, 2.
  EXPECT_EQ(x_range(" --origin 0,0,0"), (std::array<double, 2>{0.5, 2.5}));
}

}  // namespace
