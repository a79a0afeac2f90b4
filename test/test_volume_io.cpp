// Tests of dlap/io/volume_io.h: the real .vol images, round trips, ImageIO and raw inputs, and
// every corruption the readers must reject. Bad files are generated into a temporary folder.
#include "dlap/io/volume_io.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "dlap/support/errors.h"

namespace fs = std::filesystem;
using namespace dlap;

namespace {

const std::string data_dir = DLAP_DATA_DIR;

class Volume_io : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dlap_test_volume_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = file(name);
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    return path;
  }
  fs::path dir_;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string vol_header(int x, int y, int z, const std::string& version, const std::string& extra = "") {
  std::string h = "Center-X: 0\nCenter-Y: 0\nCenter-Z: 0\nX: " + std::to_string(x) + "\nY: " + std::to_string(y) +
                  "\nZ: " + std::to_string(z) + "\nVoxel-Size: 1\nAlpha-Color: 0\nVoxel-Endian: 0\nInt-Endian: 0123\n";
  if (!version.empty()) h += "Version: " + version + "\n";
  return h + extra + ".\n";
}

std::string zlib_compress(const std::string& raw) {
  uLongf size = compressBound(uLong(raw.size()));
  std::string out(size, '\0');
  compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()), 6);
  out.resize(size);
  return out;
}

/// A payload of n bytes with a few labels.
std::string labels(std::size_t n) {
  std::string s(n, '\0');
  for (std::size_t i = 0; i < n; ++i) s[i] = char((i * 7) % 5 == 0 ? 0 : (i % 3) + 1);
  return s;
}

/// Expects Input_error (or Resource_error) whose message names `path` and contains `what`.
template <class Error_type = Input_error, class F>
void expect_error(F&& f, const std::string& path, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << path << " (expected '" << what << "')";
  } catch (const Error_type& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type for " << path << ": " << e.what();
  }
}

void expect_vol_error(const std::string& path, const std::string& what) {
  expect_error([&] { read_voxel_image(path); }, path, what);
}


// ------------------------------------------------------------------ the real images
// Expected counts were obtained once with an independent decoder: Python's zlib on the
// payload after the "\n.\n" header end (zlib.decompress(data[i+3:]), then counting bytes >= 1,
// >= 128 and in [100, 200]).
TEST(Volume_io_real, four_images_load_with_their_dims_and_counts) {
  struct Case {
    const char* name;
    int dim;
    std::size_t count;
    double max_value;
  } cases[] = {{"bunny-32.vol", 35, 6808, 255}, {"bunny-64.vol", 64, 47705, 255}, {"cat10.vol", 40, 8043, 96},
               {"Al.100.vol", 100, 70413, 1}};
  for (const Case& c : cases) {
    Image_info info;
    const Binary_volume<> v = read_voxel_image(data_dir + "/" + c.name, {}, &info);
    EXPECT_EQ(v.dims(), (std::array<int, 3>{c.dim, c.dim, c.dim})) << c.name;
    EXPECT_EQ(v.count(), c.count) << c.name;
    EXPECT_EQ(info.selected_voxels, c.count) << c.name;
    EXPECT_EQ(info.format, "vol v3") << c.name;
    EXPECT_EQ(info.dims, v.dims()) << c.name;
    EXPECT_EQ(info.spacing, (std::array<double, 3>{1, 1, 1})) << c.name;
    EXPECT_EQ(info.min_value, 0) << c.name;
    EXPECT_EQ(info.max_value, c.max_value) << c.name;
    EXPECT_EQ(v.lower(), (Lattice_point{0, 0, 0}));
    EXPECT_EQ(v.h(), 1.0);
    EXPECT_EQ(v.origin(), (std::array<double, 3>{0, 0, 0}));
  }
}

TEST(Volume_io_real, selection_by_threshold_and_label_range) {
  const std::string path = data_dir + "/bunny-32.vol";
  // Python: sum(b >= 128) = 5741, sum(100 <= b <= 200) = 776, sum(b == 255) = 5161.
  EXPECT_EQ(read_voxel_image(path, {128}).count(), 5741u);
  EXPECT_EQ(read_voxel_image(path, {100, 200}).count(), 776u);
  EXPECT_EQ(read_voxel_image(path, {255, 255}).count(), 5161u);
  EXPECT_EQ(read_voxel_image(path, {-std::numeric_limits<double>::infinity(), 0}).count(), 42875u - 6808u);
  // The centre voxel of the bunny is inside (Python: value 255 at (15, 15, 15)).
  EXPECT_TRUE(read_voxel_image(path).contains({15, 15, 15}));
}

TEST(Volume_io_real, every_prefix_of_a_real_file_is_rejected_without_crashing) {
  const std::string bytes = read_all(data_dir + "/cat10.vol");
  const fs::path dir = fs::temp_directory_path() / ("dlap_test_prefix_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "cut.vol").string();
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), std::streamsize(n));
    }
    EXPECT_THROW(read_voxel_image(path), Input_error) << "prefix of " << n << " bytes";
  }
  fs::remove_all(dir);
}

TEST_F(Volume_io, random_byte_flips_in_a_compressed_payload_never_crash) {
  const std::string bytes = read_all(data_dir + "/bunny-32.vol");
  const std::size_t header = bytes.find("\n.\n") + 3;
  std::mt19937 rng(42);
  int rejected = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::string b = bytes;
    const std::size_t i = header + rng() % (b.size() - header);
    b[i] = char(b[i] ^ (1 + rng() % 255));
    const std::string path = write("flip.vol", b);
    try {
      read_voxel_image(path);
    } catch (const Input_error&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 150);  // the adler32 check catches nearly all of them
}

// ------------------------------------------------------------------ round trips
TEST_F(Volume_io, write_vol_round_trips_versions_2_and_3) {
  Binary_volume<> v({0, 0, 0}, {7, 5, 3}, 1.0);
  for (std::size_t i = 0; i < v.size(); ++i) v.set_at(i, (i * 13) % 7 < 3);
  for (int version : {2, 3}) {
    const std::string path = file("round" + std::to_string(version) + ".vol");
    write_vol(path, v, version);
    Image_info info;
    const Binary_volume<> w = read_voxel_image(path, {}, &info);
    EXPECT_EQ(info.format, "vol v" + std::to_string(version));
    ASSERT_EQ(w.dims(), v.dims());
    for (std::size_t i = 0; i < v.size(); ++i) ASSERT_EQ(w.at(i), v.at(i)) << i;
    EXPECT_EQ(info.max_value, 255);
    EXPECT_EQ(info.min_value, 0);
    EXPECT_EQ(read_all(path).substr(0, 10), "Center-X: ");
  }
  // A real image through the writer and back.
  const Binary_volume<> bunny = read_voxel_image(data_dir + "/bunny-64.vol");
  write_vol(file("bunny.vol"), bunny, 3);
  const Binary_volume<> again = read_voxel_image(file("bunny.vol"));
  for (std::size_t i = 0; i < bunny.size(); ++i) ASSERT_EQ(again.at(i), bunny.at(i));
  // Version 2 is X*Y*Z raw bytes after the header.
  write_vol(file("bunny2.vol"), bunny, 2);
  const std::string b2 = read_all(file("bunny2.vol"));
  EXPECT_EQ(b2.size() - (b2.find("\n.\n") + 3), 64u * 64u * 64u);
}

TEST_F(Volume_io, write_vol_rejects_bad_requests) {
  Binary_volume<> v({0, 0, 0}, {2, 2, 2}, 1.0);
  const std::string path = file("bad_version.vol");
  expect_error([&] { write_vol(path, v, 4); }, path, "version");
  const std::string nowhere = file("no/such/dir/x.vol");
  expect_error([&] { write_vol(nowhere, v, 3); }, nowhere, "cannot open for writing");
  expect_error([&] { write_vol(path, Binary_volume<>(), 3); }, path, "empty");
}

TEST_F(Volume_io, version_less_vol_with_binary_size_block) {
  std::string block(13, '\0');
  const std::int32_t d[3] = {4, 3, 2};
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 4; ++i) block[4 * a + i] = char((d[a] >> (8 * i)) & 0xff);
  block[12] = '\n';
  const std::string payload = labels(24);
  const std::string path = write("old.vol", vol_header(4, 3, 2, "") + block + payload);
  Image_info info;
  const Binary_volume<> v = read_voxel_image(path, {}, &info);
  EXPECT_EQ(info.format, "vol v1");
  std::size_t expected = 0;
  for (char c : payload) expected += c != 0;
  EXPECT_EQ(v.count(), expected);
  // A block that disagrees with the header.
  std::string bad = block;
  bad[0] = 5;
  expect_vol_error(write("old_bad.vol", vol_header(4, 3, 2, "") + bad + payload), "disagrees");
}

TEST_F(Volume_io, unknown_header_keys_are_ignored) {
  const std::string path = write("extra.vol", vol_header(2, 2, 2, "2", "Comment: made by hand\n") + labels(8));
  EXPECT_EQ(read_voxel_image(path).dims(), (std::array<int, 3>{2, 2, 2}));
}

TEST_F(Volume_io, longvol_versions_2_and_3) {
  const std::array<int, 3> dims{3, 2, 2};
  std::vector<std::uint64_t> values(12);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = i % 4 == 0 ? 0 : (std::uint64_t(1) << 40) + i;
  std::string payload;
  for (std::uint64_t v : values)
    for (int b = 0; b < 8; ++b) payload.push_back(char((v >> (8 * b)) & 0xff));  // little-endian words
  const std::string header2 = "X: 3\nY: 2\nZ: 2\nLvoxel-Size: 4\nAlpha-Color: 0\nLvoxel-Endian: 0\nInt-Endian: 0123\nVersion: 2\n.\n";
  std::string header3 = header2;
  header3.replace(header3.find("Version: 2"), 10, "Version: 3");
  for (int version : {2, 3}) {
    const std::string path =
        write("l" + std::to_string(version) + ".longvol", version == 2 ? header2 + payload : header3 + zlib_compress(payload));
    Image_info info;
    const Binary_volume<> v = read_voxel_image(path, {}, &info);
    EXPECT_EQ(info.format, "longvol v" + std::to_string(version));
    EXPECT_EQ(v.dims(), dims);
    EXPECT_EQ(v.count(), 9u);
    EXPECT_EQ(info.max_value, double((std::uint64_t(1) << 40) + 11));
    // Label range selecting the single value 2^40 + 5.
    const double l = double((std::uint64_t(1) << 40) + 5);
    const Binary_volume<> one = read_voxel_image(path, {l, l});
    EXPECT_EQ(one.count(), 1u);
    EXPECT_TRUE(one.at(5));
  }
  // Truncated longvol: one byte short.
  expect_vol_error(write("short.longvol", header2 + payload.substr(0, payload.size() - 1)), "truncated");
}

// ------------------------------------------------------------------ CGAL ImageIO (.inr)
/// An Inrimage-4 header (256 bytes) as CGAL's writer lays it out.
std::string inr_header(int x, int y, int z, const std::string& type, int bits, const std::string& cpu, int vdim = 1) {
  std::string h = "#INRIMAGE-4#{\nXDIM=" + std::to_string(x) + "\nYDIM=" + std::to_string(y) + "\nZDIM=" +
                  std::to_string(z) + "\nVDIM=" + std::to_string(vdim) + "\nTYPE=" + type + "\nPIXSIZE=" +
                  std::to_string(bits) + " bits\nSCALE=2**0\nCPU=" + cpu + "\nVX=0.5\nVY=0.25\nVZ=2\n";
  h.append(252 - h.size(), '\n');
  return h + "##}\n";
}

TEST_F(Volume_io, inrimage_8_bit_16_bit_big_endian_float_and_gzip) {
  // 8-bit unsigned.
  const std::string p8 = write("a.inr", inr_header(3, 2, 2, "unsigned fixed", 8, "decm") + labels(12));
  Image_info info;
  const Binary_volume<> v = read_voxel_image(p8, {}, &info);
  EXPECT_EQ(v.dims(), (std::array<int, 3>{3, 2, 2}));
  EXPECT_EQ(info.spacing, (std::array<double, 3>{0.5, 0.25, 2}));
  EXPECT_EQ(info.format.rfind("ImageIO", 0), 0u) << info.format;
  std::size_t expected = 0;
  for (char c : labels(12)) expected += c != 0;
  EXPECT_EQ(v.count(), expected);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(v.at(i), labels(12)[i] != 0);

  // 16-bit unsigned, big-endian ("sun"): values i * 300.
  std::string p16;
  for (int i = 0; i < 12; ++i) {
    const int value = i * 300;
    p16.push_back(char(value >> 8));
    p16.push_back(char(value & 0xff));
  }
  const std::string path16 = write("b.inr", inr_header(3, 2, 2, "unsigned fixed", 16, "sun") + p16);
  const Binary_volume<> w = read_voxel_image(path16, {1000}, &info);
  EXPECT_EQ(info.max_value, 3300);
  EXPECT_EQ(w.count(), 8u);  // i = 4..11
  EXPECT_FALSE(w.at(3));
  EXPECT_TRUE(w.at(4));

  // 32-bit float, little-endian.
  std::string pf;
  for (int i = 0; i < 12; ++i) {
    const float f = 0.25f * float(i) - 1.0f;
    char b[4];
    std::memcpy(b, &f, 4);
    pf.append(b, 4);
  }
  const std::string pathf = write("c.inr", inr_header(3, 2, 2, "float", 32, "decm") + pf);
  EXPECT_EQ(read_voxel_image(pathf, {0.0}, &info).count(), 8u);  // f >= 0 for i >= 4
  EXPECT_EQ(info.min_value, -1.0);

  // The same 8-bit image gzipped as .inr.gz.
  const std::string pgz = file("a.inr.gz");
  {
    gzFile gz = gzopen(pgz.c_str(), "wb");
    ASSERT_NE(gz, nullptr);
    const std::string bytes = read_all(p8);
    gzwrite(gz, bytes.data(), unsigned(bytes.size()));
    gzclose(gz);
  }
  EXPECT_EQ(read_voxel_image(pgz).count(), expected);
}

TEST_F(Volume_io, inrimage_errors) {
  expect_vol_error(write("short.inr", inr_header(3, 2, 2, "unsigned fixed", 8, "decm") + labels(11)),
                   "truncated or unreadable image data");
  expect_vol_error(write("vec.inr", inr_header(3, 2, 2, "unsigned fixed", 8, "decm", 3) + labels(36)), "vector images");
  expect_vol_error(write("bad.inr", "#INRIMAGE-4#{\nXDIM=abc\n##}\n"), "malformed image header");
  expect_error<Resource_error>(
      [&] { read_voxel_image(write("huge.inr", inr_header(100000, 100000, 100000, "unsigned fixed", 8, "decm"))); },
      file("huge.inr"), "memory limit");
  expect_vol_error(write("noise.xyz", "this is not an image at all"), "unknown image format");
}

// ------------------------------------------------------------------ raw volumes
template <class T>
std::string raw_bytes(const std::vector<T>& values, bool big_endian) {
  std::string out;
  for (T v : values) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // the host is little-endian (checked in the test)
    if (big_endian) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
  }
  return out;
}

template <class T>
void check_raw(const std::string& path, Raw_type type, bool big_endian, const std::vector<T>& values, double threshold) {
  {
    std::ofstream out(path, std::ios::binary);
    const std::string b = raw_bytes(values, big_endian);
    out.write(b.data(), std::streamsize(b.size()));
  }
  Image_info info;
  const Binary_volume<> v = read_raw_volume(path, {4, 3, 2}, type, big_endian, {threshold}, &info);
  ASSERT_EQ(v.size(), values.size());
  double lo = values[0], hi = values[0];
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(v.at(i), double(values[i]) >= threshold) << info.format << " " << i;
    lo = std::min(lo, double(values[i]));
    hi = std::max(hi, double(values[i]));
  }
  EXPECT_EQ(info.min_value, lo) << info.format;
  EXPECT_EQ(info.max_value, hi) << info.format;
}

TEST_F(Volume_io, raw_volumes_of_every_type_and_endianness) {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  ASSERT_EQ(first, 1) << "these tests build little-endian files with memcpy";
  for (bool big : {false, true}) {
    std::vector<std::uint8_t> u8(24);
    std::vector<std::uint16_t> u16(24);
    std::vector<std::int16_t> i16(24);
    std::vector<std::uint32_t> u32(24);
    std::vector<std::int32_t> i32(24);
    std::vector<float> f32(24);
    std::vector<double> f64(24);
    for (int i = 0; i < 24; ++i) {
      u8[i] = std::uint8_t(i * 10);
      u16[i] = std::uint16_t(i * 2000);
      i16[i] = std::int16_t(i * 1000 - 12000);
      u32[i] = std::uint32_t(i) * 150000000u;
      i32[i] = i * 100000 - 1200000;
      f32[i] = 0.5f * float(i) - 3.0f;
      f64[i] = 1e-3 * i - 0.01;
    }
    const std::string e = big ? "_be" : "_le";
    check_raw(file("u8" + e), Raw_type::uint8, big, u8, 100);
    check_raw(file("u16" + e), Raw_type::uint16, big, u16, 20000);
    check_raw(file("i16" + e), Raw_type::int16, big, i16, -500);
    check_raw(file("u32" + e), Raw_type::uint32, big, u32, 3e9);
    check_raw(file("i32" + e), Raw_type::int32, big, i32, 0);
    check_raw(file("f32" + e), Raw_type::float32, big, f32, 1.25);
    check_raw(file("f64" + e), Raw_type::float64, big, f64, 0.0);
  }
  Image_info info;
  write("f.raw", raw_bytes(std::vector<float>(24, 1.0f), true));
  read_raw_volume(file("f.raw"), {4, 3, 2}, Raw_type::float32, true, {}, &info);
  EXPECT_EQ(info.format, "raw float32 big-endian");
  EXPECT_EQ(info.selected_voxels, 24u);
}

TEST_F(Volume_io, raw_volume_errors) {
  std::vector<float> f(24, 1.0f);
  f[5] = std::numeric_limits<float>::quiet_NaN();
  const std::string nan = write("nan.raw", raw_bytes(f, false));
  expect_error([&] { read_raw_volume(nan, {4, 3, 2}, Raw_type::float32, false); }, nan, "non-finite");
  std::vector<double> d(24, 1.0);
  d[23] = std::numeric_limits<double>::infinity();
  const std::string inf = write("inf.raw", raw_bytes(d, true));
  expect_error([&] { read_raw_volume(inf, {4, 3, 2}, Raw_type::float64, true); }, inf, "voxel (3, 2, 1)");
  const std::string ok = write("ok.raw", std::string(24, '\1'));
  expect_error([&] { read_raw_volume(ok, {5, 3, 2}, Raw_type::uint8, false); }, ok, "truncated");
  expect_error([&] { read_raw_volume(ok, {4, 3, 1}, Raw_type::uint8, false); }, ok, "longer than declared");
  expect_error([&] { read_raw_volume(ok, {4, 0, 2}, Raw_type::uint8, false); }, ok, "positive");
  expect_error<Resource_error>([&] { read_raw_volume(ok, {100000, 100000, 100000}, Raw_type::uint8, false); }, ok,
                               "memory limit");
  expect_error([&] { read_voxel_image(ok); }, ok, "read_raw_volume");
}

// ------------------------------------------------------------------ .vol corruptions
TEST_F(Volume_io, header_errors) {
  const std::string payload = labels(8);
  expect_vol_error(write("empty.vol", ""), "empty file");
  expect_vol_error(write("magic.vol", std::string("\x89PNG\r\n\x1a\n", 8) + payload), "not a DGtal .vol file");
  expect_vol_error(write("magic2.vol", std::string(5000, 'a')), "not a DGtal .vol file");
  expect_vol_error(write("noX.vol", "Y: 2\nZ: 2\nVersion: 2\n.\n" + payload), "missing header field 'X'");
  expect_vol_error(write("noZ.vol", "X: 2\nY: 2\nVersion: 2\n.\n" + payload), "missing header field 'Z'");
  expect_vol_error(write("version.vol", vol_header(2, 2, 2, "7") + payload), "unsupported Version '7'");
  expect_vol_error(write("colon.vol", "X: 2\nY 2\nZ: 2\nVersion: 2\n.\n" + payload), "header line 2 is not 'Key: value'");
  expect_vol_error(write("nodot.vol", "X: 2\nY: 2\nZ: 2\nVersion: 2\n"), "not ended by a '.' line");
  expect_vol_error(write("twice.vol", "X: 2\nX: 2\nY: 2\nZ: 2\nVersion: 2\n.\n" + payload), "appears twice");
  expect_vol_error(write("vsize.vol", "X: 2\nY: 2\nZ: 2\nVoxel-Size: 2\nVersion: 2\n.\n" + payload + payload), "Voxel-Size 2");
  expect_vol_error(write("longline.vol", "X: 2\nY: " + std::string(10000, '2') + "\n.\n"), "too long");
}

TEST_F(Volume_io, dimension_errors) {
  const std::string payload = labels(8);
  const auto with_x = [&](const std::string& name, const std::string& x) {
    return write(name, "X: " + x + "\nY: 2\nZ: 2\nVersion: 2\n.\n" + payload);
  };
  expect_vol_error(with_x("abc.vol", "abc"), "is not an integer");
  expect_vol_error(with_x("trail.vol", "2x"), "is not an integer");
  expect_vol_error(with_x("float.vol", "2.5"), "is not an integer");
  expect_vol_error(with_x("blank.vol", ""), "is not an integer");
  expect_vol_error(with_x("zero.vol", "0"), "must be positive");
  expect_vol_error(with_x("neg.vol", "-5"), "must be positive");
  expect_vol_error(with_x("big.vol", "99999999999"), "overflows");
  expect_vol_error(with_x("huge.vol", "999999999999999999999999999"), "overflows");
  // Dimensions whose product needs more memory than allowed, or overflows 64 bits: a
  // Resource_error before anything is allocated.
  const std::string cube = write("cube.vol", vol_header(100000, 100000, 100000, "3"));
  expect_error<Resource_error>([&] { read_voxel_image(cube); }, cube, "memory limit");
  const std::string max = write("max.vol", vol_header(2147483647, 2147483647, 2147483647, "2") + payload);
  expect_error<Resource_error>([&] { read_voxel_image(max); }, max, "memory limit");
}

TEST_F(Volume_io, payload_errors_version_2) {
  expect_vol_error(write("short2.vol", vol_header(2, 2, 2, "2") + labels(7)), "truncated payload");
  expect_vol_error(write("none2.vol", vol_header(2, 2, 2, "2")), "truncated payload");
  expect_vol_error(write("long2.vol", vol_header(2, 2, 2, "2") + labels(9)), "payload longer than declared");
}

TEST_F(Volume_io, payload_errors_version_3) {
  const std::string h = vol_header(4, 4, 4, "3");
  const std::string good = zlib_compress(labels(64));
  ASSERT_EQ(read_voxel_image(write("good3.vol", h + good)).dims(), (std::array<int, 3>{4, 4, 4}));
  // The compressed stream cut short.
  expect_vol_error(write("cut3.vol", h + good.substr(0, good.size() - 6)), "truncated");
  expect_vol_error(write("none3.vol", h), "truncated");
  // A complete stream of fewer bytes than declared.
  expect_vol_error(write("few3.vol", h + zlib_compress(labels(63))), "truncated payload");
  // A complete stream of more bytes than declared.
  expect_vol_error(write("many3.vol", h + zlib_compress(labels(65))), "payload longer than declared");
  // Garbage after the end of the stream.
  expect_vol_error(write("trail3.vol", h + good + "xyz"), "3 bytes of unexpected data follow the zlib stream");
  // Corrupt streams: a bad zlib header, and a wrong adler32 checksum.
  std::string bad_header = good;
  bad_header[0] = 0;
  expect_vol_error(write("hdr3.vol", h + bad_header), "corrupt zlib stream");
  std::string bad_check = good;
  bad_check[bad_check.size() - 1] = char(bad_check.back() ^ 0x55);
  expect_vol_error(write("sum3.vol", h + bad_check), "corrupt zlib stream");
  // Not compressed at all although the header says version 3.
  expect_vol_error(write("raw3.vol", h + labels(64)), "corrupt zlib stream");
}

TEST_F(Volume_io, path_and_parameter_errors) {
  const std::string missing = file("missing.vol");
  expect_vol_error(missing, "no such file");
  const std::string folder = file("folder.vol");
  fs::create_directories(folder);
  expect_vol_error(folder, "not a regular file");
  expect_vol_error(file("missing.inr"), "no such file");
  if (::geteuid() != 0) {  // root reads everything
    const std::string locked = write("locked.vol", vol_header(2, 2, 2, "2") + labels(8));
    fs::permissions(locked, fs::perms::none);
    expect_vol_error(locked, "cannot open for reading");
  }
  const std::string ok = write("ok.vol", vol_header(2, 2, 2, "2") + labels(8));
  expect_error([&] { read_voxel_image(ok, {5, 1}); }, ok, "invalid voxel selection");
  expect_error([&] { read_voxel_image(ok, {std::nan(""), 1}); }, ok, "invalid voxel selection");
}

// ------------------------------------------------------------------ NaN, infinities, longvol headers (issue 8)
TEST_F(Volume_io, nan_and_infinite_header_fields_are_rejected) {
  const std::string payload = labels(8);
  const auto with = [&](const std::string& name, const std::string& key, const std::string& value) {
    std::string fields = "X: 2\nY: 2\nZ: 2\nVoxel-Size: 1\nVersion: 2\n";
    const std::size_t at = fields.find(key + ": ");
    fields.replace(at, fields.find('\n', at) - at, key + ": " + value);
    return write(name, fields + ".\n" + payload);
  };
  expect_vol_error(with("xnan.vol", "X", "nan"), "header field X = 'nan' is not an integer");
  expect_vol_error(with("yinf.vol", "Y", "inf"), "header field Y = 'inf' is not an integer");
  expect_vol_error(with("zinf.vol", "Z", "-inf"), "header field Z = '-inf' is not an integer");
  expect_vol_error(with("zexp.vol", "Z", "1e999"), "header field Z = '1e999' is not an integer");
  expect_vol_error(with("vsnan.vol", "Voxel-Size", "nan"), "header field Voxel-Size = 'nan' is not an integer");
  expect_vol_error(with("vernan.vol", "Version", "nan"), "unsupported Version 'nan'");
  // A NUL byte in a header line.
  expect_vol_error(write("nul.vol", std::string("X: 2\nY: 2\0\nZ: 2\nVersion: 2\n.\n", 27) + payload),
                   "header line 2 is not 'Key: value'");
}

TEST_F(Volume_io, longvol_header_and_size_errors) {
  const std::string words(8 * 8, '\0');
  expect_vol_error(write("magic.longvol", std::string("\x89PNG\r\n\x1a\n", 8) + words), "not a DGtal .longvol file");
  expect_vol_error(write("empty.longvol", ""), "empty file");
  expect_vol_error(write("nan.longvol", "X: nan\nY: 2\nZ: 2\nVersion: 2\n.\n" + words), "header field X = 'nan' is not an integer");
  expect_vol_error(write("big.longvol", "X: 4294967296\nY: 2\nZ: 2\nVersion: 2\n.\n" + words), "overflows");
  expect_vol_error(write("long.longvol", "X: 2\nY: 2\nZ: 2\nVersion: 2\n.\n" + words + "x"), "payload longer than declared");
  expect_vol_error(write("short.longvol", "X: 2\nY: 2\nZ: 2\nVersion: 3\n.\n" + zlib_compress(words.substr(8))),
                   "truncated payload");
  const std::string cube = write("cube.longvol", "X: 2000000\nY: 2000000\nZ: 2000000\nVersion: 3\n.\n");
  expect_error<Resource_error>([&] { read_voxel_image(cube); }, cube, "memory limit");
}

TEST_F(Volume_io, inrimage_nan_voxel_size_and_values_are_rejected) {
  auto with_spacing = [&](const std::string& name, const std::string& vx) {
    std::string h = inr_header(3, 2, 2, "unsigned fixed", 8, "decm");
    h.replace(h.find("VX=0.5"), 6, "VX=" + vx);  // same length: the header stays 256 bytes
    return write(name, h + labels(12));
  };
  // ImageIO's own header parser refuses a voxel size that is NaN, infinite, zero or negative
  // (dlap checks the sizes again after it: "invalid voxel size").
  for (const char* vx : {"nan", "inf", "0.0", "-.5"})
    expect_vol_error(with_spacing(std::string("vx") + vx + ".inr", vx), "malformed image header");
  std::string pf;
  for (int i = 0; i < 12; ++i) {
    const float f = i == 7 ? std::numeric_limits<float>::quiet_NaN() : 1.0f;
    char b[4];
    std::memcpy(b, &f, 4);
    pf.append(b, 4);
  }
  expect_vol_error(write("nan.inr", inr_header(3, 2, 2, "float", 32, "decm") + pf), "voxel (1, 0, 1) has the non-finite value");
}

TEST_F(Volume_io, dimensions_whose_product_overflows_are_refused_before_allocating) {
  // 2^21 along each axis: the product 2^63 overflows a signed 64-bit count and the bytes
  // overflow 64 bits; the guard computes in double and refuses with Resource_error.
  const std::string path = write("overflow.vol", vol_header(2097152, 2097152, 2097152, "3"));
  expect_error<Resource_error>([&] { read_voxel_image(path); }, path, "memory limit");
  const std::string ok = write("raw.raw", std::string(8, '\1'));
  expect_error<Resource_error>(
      [&] { read_raw_volume(ok, {2097152, 2097152, 2097152}, Raw_type::float64, false); }, ok, "memory limit");
}

TEST_F(Volume_io, compressed_payload_too_short_for_the_dimensions_is_rejected_before_allocating) {
  // 1000^3 voxels declared, 20 bytes of zlib data: deflate expands at most 1032 times, so the
  // file is truncated; no gigabyte volume is allocated to find out.
  const std::string path = write("short_stream.vol", vol_header(1000, 1000, 1000, "3") + zlib_compress(labels(100)));
  expect_vol_error(path, "truncated compressed payload");
  expect_vol_error(path, "cannot hold the 1000000000 bytes");
  const std::string lpath =
      write("short_stream.longvol", "X: 100\nY: 100\nZ: 100\nVersion: 3\n.\n" + zlib_compress(std::string(64, '\0')));
  expect_vol_error(lpath, "cannot hold the 8000000 bytes");
  // A highly compressible payload of the right size still reads.
  const std::string zeros = write("zeros.vol", vol_header(100, 100, 100, "3") + zlib_compress(std::string(1000000, '\0')));
  EXPECT_EQ(read_voxel_image(zeros).count(), 0u);
}

// Messages quote files safely and say why a path cannot be opened (issue #16, item 10).
TEST_F(Volume_io, messages_are_printable_and_say_why_a_path_fails) {
  // A header line with a terminal escape sequence is quoted with '?' for the control bytes.
  const std::string escape = write("escape.vol", "X: 2\n\x1b]0;owned\x07\x1b[31mred\nZ: 2\n.\n" + labels(8));
  try {
    read_voxel_image(escape);
    ADD_FAILURE() << "no error";
  } catch (const Input_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("header line 2 is not 'Key: value' ('?]0;owned??[31mred')"), std::string::npos) << message;
    EXPECT_EQ(message.find('\x1b'), std::string::npos);
  }
  // A symbolic link loop is not "no such file".
  const std::string loop = file("loop.vol");
  fs::create_symlink(loop, loop);
  expect_vol_error(loop, "cannot open: Too many levels of symbolic links");
}

// ImageIO read its 4-byte magic number without checking it got 4 bytes (valgrind: an
// uninitialised read in testInrimageHeader): shorter files, gzipped or not, are refused before
// it reads them. ImageIO's own diagnostics no longer appear on stderr beside dlap's message.
TEST_F(Volume_io, imageio_is_given_no_short_file_and_prints_nothing) {
  expect_vol_error(write("tiny.inr", "#I"), "too short to be an image");
  const std::string tiny_gz = file("tiny.inr.gz");
  {
    gzFile gz = gzopen(tiny_gz.c_str(), "wb");
    ASSERT_NE(gz, nullptr);
    gzwrite(gz, "#IN", 3);
    gzclose(gz);
  }
  expect_vol_error(tiny_gz, "too short to be an image");
  expect_vol_error(write("garbage.inr.gz", std::string("\x1f\x8b\x08\x00garbage", 11)), "unreadable or corrupt gzip data");
  ::testing::internal::CaptureStderr();
  expect_vol_error(write("bad.hdr", std::string(348, 'x')), file("bad.hdr"));
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// A compressed payload that declares far more than its size (here 512^3 = 134 MB from 200 KB of
// incompressible data, within deflate's 1032 times) is inflated once, counting, before the
// volume is allocated: the file's truncation is found without taking the memory it declares,
// whatever the memory limit (it used to allocate the whole volume first).
TEST_F(Volume_io, a_compressed_payload_is_counted_before_the_volume_is_allocated) {
  std::mt19937 random(5);
  std::string noise(200 * 1024, '\0');
  for (char& c : noise) c = char(random() & 0xff);
  const std::string bomb = write("bomb.vol", vol_header(512, 512, 512, "3") + zlib_compress(noise));
  expect_vol_error(bomb, "truncated compressed payload: the stream holds 204800 bytes, not the 134217728 declared");
}

}  // namespace
