// Crafted headers (issue #43): every input that crashed a third-party reader, fooled a reader
// into a wrong volume, or made it take memory for data the file does not hold, with the
// outcome it must have now: an Input_error (or Resource_error) naming the field, and nothing
// printed by the libraries. Beside them, the valid files closest to each: still read, voxel
// for voxel. The inputs of the probe are in test/fuzz_regressions/ (also replayed by
// test_fuzz_regressions.cpp, which only asks for a clean rejection).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "dlap/io/volume_io.h"
#include "dlap/support/errors.h"
#include "dlap/support/resources.h"
#include "image_writers.h"

namespace fs = std::filesystem;
using namespace dlap;
using test::Dims;
using test::write_file;

namespace {

const fs::path regressions = fs::path(DLAP_DATA_DIR).parent_path() / "test" / "fuzz_regressions";
constexpr int X = 6, Y = 5, Z = 4;
const Dims dims{X, Y, Z};

std::string voxels() {
  std::string v;
  for (int z = 0; z < Z; ++z)
    for (int y = 0; y < Y; ++y)
      for (int x = 0; x < X; ++x) v.push_back(char((x + 2 * y + 3 * z) % 4 == 0 ? 1 : 0));
  return v;
}

void expect_voxels(const Binary_volume<>& v) {
  ASSERT_EQ(v.dims(), dims);
  const std::string bytes = voxels();
  std::size_t wrong = 0;
  for (int z = 0; z < Z; ++z)
    for (int y = 0; y < Y; ++y)
      for (int x = 0; x < X; ++x) wrong += v.contains({x, y, z}) != (bytes[std::size_t(x + X * (y + Y * z))] != 0);
  EXPECT_EQ(wrong, 0u);
}

/// The message of the Input_error that reading `path` throws ("" when it reads), with what the
/// libraries printed on stderr meanwhile in *printed.
std::string read_error(const std::string& path, std::string* printed = nullptr) {
  testing::internal::CaptureStderr();
  std::string message;
  try {
    read_voxel_image(path);
  } catch (const Input_error& e) {
    message = e.what();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  if (printed) *printed = err;
  return message;
}

class Crafted_headers : public test::Test_with_folder {
 protected:
  Crafted_headers() : Test_with_folder("crafted") {}
  std::string written(const std::string& name, const std::string& bytes) const {
    write_file(file(name), bytes);
    return file(name);
  }
};

void expect_refused(const std::string& path, const std::string& fragment) {
  std::string printed;
  const std::string message = read_error(path, &printed);
  EXPECT_NE(message.find(fragment), std::string::npos) << path << ": " << (message.empty() ? "read" : message);
  EXPECT_EQ(printed, "") << path;
}

TEST_F(Crafted_headers, TheProbesInputsAreRefusedWithTheFieldNamed) {
  const std::pair<const char*, const char*> cases[] = {
      {"nii/n2.nii", "NIfTI-2 header: dim[0] = 1000 (the number of dimensions must be 1 to 7)"},
      {"nii/n2_dim0_1000.nii", "dim[0] = 1000"},
      {"nii/nii2_204.nii", "dim[0] = 2130706435"},
      {"nii/voff0.nii", "vox_offset = 0 (the voxels of a single file start at byte 352 or later"},
      {"nii/dim0.nii", "NIfTI-1 header: dim[1] = 0"},
      {"nrrd/long.nrrd", "header line 6 is 1000 bytes long"},
      {"nrrd/nrrd_longline_1000.nrrd", "header line 6 is 1000 bytes long"},
      {"nrrd/nrrd_ascii_159.nrrd", "header line 7 is 8165 bytes long"},
      {"tif/cut.tif", "the chain of pages breaks after page 8"},
      {"tif/f64.tif", "strip 0's 64000 bytes at byte 0 lie beyond its 134 bytes"},
      {"hdr/cut.hdr", "truncated Analyze header: 200 of its 348 bytes"},
      {"vol/big.vol", "truncated payload: 4000 bytes of voxel data instead of the 2147483647 declared"},
  };
  for (const auto& [name, fragment] : cases) expect_refused((regressions / name).string(), fragment);
  // libhdf5 1.10 itself crashes on this file's metadata (found by fuzz_hdf5): read first in a
  // child process, it is refused.
  fs::copy_file(regressions / "hdf5" / "h5lexists_null_memcpy", file("crash.h5"));
  expect_refused(file("crash.h5") + ":/volume", "libhdf5 crashed reading this file's metadata");
  fs::copy_file(regressions / "nii" / "trail_gz", file("trail.nii.gz"));
  expect_refused(file("trail.nii.gz"), "22 bytes of unexpected data follow the zlib stream");
}

TEST_F(Crafted_headers, NiftiHeadersAreCheckedFieldByField) {
  // Valid files of both versions, plain and compressed, read voxel for voxel.
  const std::string n1 = test::nifti1_bytes(dims, voxels(), {1, 1, 1}), n2 = test::nifti2_bytes(dims, voxels(), {1, 1, 1});
  expect_voxels(read_voxel_image(written("one.nii", n1)));
  expect_voxels(read_voxel_image(written("two.nii", n2)));
  expect_voxels(read_voxel_image(written("two.nii.gz", test::gzip(n2))));
  // NIfTI allows padding after the voxels inside the stream (not after it).
  expect_voxels(read_voxel_image(written("padded.nii.gz", test::gzip(n1 + std::string(16, '\0')))));
  expect_refused(written("after.nii.gz", test::gzip(n1) + "junk"), "4 bytes of unexpected data follow");

  auto n1_with = [&](std::size_t at, auto value) {
    std::string b = n1;
    std::memcpy(&b[at], &value, sizeof value);
    return b;
  };
  auto n2_with = [&](std::size_t at, auto value) {
    std::string b = n2;
    std::memcpy(&b[at], &value, sizeof value);
    return b;
  };
  expect_refused(written("rank8.nii", n2_with(16, std::int64_t(8))), "dim[0] = 8 (the number of dimensions must be 1 to 7)");
  expect_refused(written("rank0.nii", n1_with(40, std::int16_t(0))), "dim[0] = 0");
  expect_refused(written("negative.nii", n2_with(32, std::int64_t(-1))), "dim[2] = -1 (a dimension must be 1 to");
  expect_refused(written("wide.nii", n2_with(24, std::int64_t(1) << 40)), "dim[1] = 1099511627776");
  std::string four_d = n1_with(40, std::int16_t(4));
  std::memcpy(&four_d[48], "\x02\x00", 2);  // dim[4] = 2
  expect_refused(written("4d.nii", four_d), "dim[4] = 2): dlap reads one 3-D volume");
  expect_refused(written("nan.nii", n1_with(84, std::numeric_limits<float>::quiet_NaN())), "pixdim[2] = nan");
  expect_refused(written("inf.nii", n2_with(120, std::numeric_limits<double>::infinity())), "pixdim[2] = inf");
  std::string sform = n1_with(254, std::int16_t(1));  // sform_code 1, its rows left 0 but one
  std::memcpy(&sform[284], "\x00\x00\xc0\x7f", 4);     // srow_x[1] = NaN
  expect_refused(written("sform.nii", sform), "the sform (srow_x, srow_y, srow_z) holds nan");
  expect_refused(written("inside.nii", n1_with(108, 348.0f)), "vox_offset = 348");
  expect_refused(written("fraction.nii", n1_with(108, 352.5f)), "vox_offset = 352.5");
  expect_refused(written("beyond.nii", n2_with(168, std::int64_t(1) << 40)), "truncated file: vox_offset = 1099511627776");
  expect_refused(written("size.nii", n1_with(0, std::int32_t(100))), "sizeof_hdr is 100 (348 for NIfTI-1, 540 for NIfTI-2)");
  expect_refused(written("magic.nii", n1_with(344, std::int32_t(0x00317878))), "its magic is 'xx1'");
  expect_refused(written("short.nii", n2.substr(0, 300)), "truncated NIfTI-2 header: 300 of 540 bytes");
}

TEST_F(Crafted_headers, NrrdLinesTeemWouldOverflowAreRefusedAndTheOthersKept) {
  const std::string start = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 6 5 4\nencoding: raw\n";
  const std::string long_text(2000, 'v');
  // What teem stores as it is can be long: comments, key:=value pairs (also with ": " in the
  // value), content.
  for (const std::string& line : {"# " + long_text, "key:=" + long_text, "key:=a: " + long_text, "content: " + long_text})
    expect_voxels(read_voxel_image(written("kept.nrrd", start + line + "\n\n" + voxels())));
  // Fields teem formats into its messages cannot.
  expect_refused(written("field.nrrd", start + "spacings: 1 1 " + long_text + "\n\n" + voxels()),
                 "header line 6 is 2014 bytes long ('spacings: 1 1 vvvvvvvvvvvvvvvvvvvvvvvvvv...')");
  expect_refused(written("unknown.nrrd", start + "foo: bar:=" + long_text + "\n\n" + voxels()), "header line 6 is 2010 bytes");
  expect_refused(written("path.nrrd", start + "data file: " + std::string(600, 'd') + "\n"), "header line 6 is 611 bytes");
  // teem's "nan" spacing is a spacing not given: for all axes (voxel units) or none.
  expect_refused(written("nan.nrrd", start + "spacings: nan 0.5 0.5\n\n" + voxels()),
                 "spacings: 1 of the 3 axes have none (nan) while the others do");
  Image_info info;
  expect_voxels(read_voxel_image(written("none.nrrd", start + "spacings: nan nan nan\n\n" + voxels()), {}, &info));
  EXPECT_EQ(info.spacing, (std::array<double, 3>{1, 1, 1}));
  EXPECT_EQ(info.geometry_source, "");
  const std::string at_limit = "foo: " + std::string(507, 'v');  // 512 bytes: teem's own error, not dlap's limit
  EXPECT_NE(read_error(written("limit.nrrd", start + at_limit + "\n\n" + voxels())).find("not a readable NRRD file"),
            std::string::npos);
}

TEST_F(Crafted_headers, NrrdDataFilesMustBeRegularFilesAndPatternsPlainIntegers) {
  const std::string start = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 6 5 4\nencoding: raw\n";
  const std::string v = voxels();
  const std::size_t page = std::size_t(X) * Y;
  for (int z = 0; z < Z; ++z) write_file(file("slice" + std::string(z < 10 ? "0" : "") + std::to_string(z) + ".raw"), v.substr(page * z, page));
  expect_voxels(read_voxel_image(written("pattern.nhdr", start + "data file: slice%02d.raw 0 3 1 2\n")));
  expect_voxels(read_voxel_image(written("list.nhdr", start + "data file: LIST 2\nslice00.raw\nslice01.raw\nslice02.raw\nslice03.raw\n")));
  EXPECT_EQ(voxel_image_files(file("list.nhdr")),
            (std::vector<std::string>{file("list.nhdr"), file("slice00.raw"), file("slice01.raw"), file("slice02.raw"), file("slice03.raw")}));

  ASSERT_EQ(::mkfifo(file("fifo.raw").c_str(), 0600), 0);
  expect_refused(written("fifo.nhdr", start + "data file: fifo.raw\n"),
                 "its data file " + file("fifo.raw") + " is not a regular file (a folder, FIFO, socket or device)");
  expect_refused(written("fifo_list.nhdr", start + "data file: LIST 2\nslice00.raw\nfifo.raw\n"), "fifo.raw is not a regular file");
  fs::create_directories(file("folder.raw"));
  expect_refused(written("folder.nhdr", start + "data file: folder.raw\n"), "folder.raw is not a regular file");
  expect_refused(written("missing.nhdr", start + "data file: missing.raw\n"), "missing.raw cannot be opened: no such file");
  for (const char* format : {"slice%n%02d.raw", "slice%s.raw", "slice%02d%02d.raw", "slice%%.raw", "slice%123d.raw"})
    expect_refused(written("bad.nhdr", start + "data file: " + format + " 0 3 1\n"), "must hold exactly one integer conversion");
  expect_refused(written("step.nhdr", start + "data file: slice%02d.raw 0 3 0\n"), "STEP 0 does not lead from 0 to 3");
  expect_refused(written("many.nhdr", start + "data file: slice%d.raw 0 99999999 1\n"), "names 100000000 files (at most 65536)");
}

TEST_F(Crafted_headers, AnalyzeAndTiffDataMustLieInTheirFiles) {
  const std::string tiff = test::multipage_tiff_bytes(dims, voxels());
  expect_voxels(read_voxel_image(written("pages.tif", tiff)));
  // Cut inside the third page's strip: the chain of pages holds, the strip does not.
  const std::size_t page = std::size_t(X) * Y, ifd = 2 + 2 + 4 + 2 + 9 * 12 + 4;
  expect_refused(written("cut.tif", tiff.substr(0, 8 + 2 * (page + ifd) + 10)), "page 2");
  // A page claiming far more than the file: refused before its buffer, and under a memory
  // limit the page buffer counts (the volume alone, one byte a voxel, would fit).
  const std::string big = (regressions / "tif" / "f64.tif").string();
  const std::size_t previous = memory_limit_bytes();
  set_memory_limit_bytes(memory_in_use_bytes() + (std::size_t(200) << 20));
  EXPECT_THROW(read_voxel_image(big), Resource_error);
  set_memory_limit_bytes(previous);

  // Analyze: a short header is refused before CGAL's ImageIO reads it; the pair is listed.
  const std::string analyze = (fs::path(DLAP_DATA_DIR).parent_path() / "fuzz" / "corpus" / "hdr" / "u8_3x2x2.hdr").string();
  fs::copy_file(analyze, file("pair.hdr"));
  write_file(file("pair.img"), std::string(12, '\1'));  // its 3 x 2 x 2 bytes
  EXPECT_EQ(read_error(file("pair.hdr")), "");
  EXPECT_EQ(read_voxel_image(file("pair.hdr")).count(), 12u);
  std::ifstream in(analyze, std::ios::binary);
  const std::string header((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_file(file("short.img"), std::string(12, '\1'));
  expect_refused(written("short.hdr", header.substr(0, 300)), "truncated Analyze header: 300 of its 348 bytes");
  // ImageIO sprintf()s `orient` into room for two characters and strlen()s the text fields.
  std::string orient = header;
  orient[252] = char(100);
  expect_refused(written("orient.hdr", orient), "Analyze header: orient = 100 (the orientation code is 0 to 5)");
  std::string unterminated = header;
  for (std::size_t i = 253; i < 348; ++i) unterminated[i] = 'x';
  expect_refused(written("text.hdr", unterminated), "the text field originator has no end");
  // Any file that starts with sizeof_hdr = 348 is an Analyze header to ImageIO, whatever its name.
  expect_refused(written("orient.unknown", orient), "orient = 100");
  ASSERT_EQ(::mkfifo(file("pipe.img").c_str(), 0600), 0);
  fs::copy_file(analyze, file("pipe.hdr"));
  expect_refused(file("pipe.hdr"), "its data file " + file("pipe.img") + " is not a regular file");
}

}  // namespace
