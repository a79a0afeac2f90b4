// Voxel images written by hand, byte by byte from each format's specification, for the tests
// of the readers (test_image_formats.cpp) and of the tool (test_cli_images.cpp). An image is
// given as its X x Y x Z bytes, x fastest. Little-endian hosts only (x86-64, aarch64).
#ifndef DLAP_TEST_IMAGE_WRITERS_H
#define DLAP_TEST_IMAGE_WRITERS_H

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dlap::test {

using Dims = std::array<int, 3>;
/// The sform of a NIfTI file: three rows (x, y, z) of four numbers.
using Sform = std::array<std::array<float, 4>, 3>;

/// A test with a folder of its own, <tmp>/dlap_<name>_<pid>_<test>, removed after it.
class Test_with_folder : public ::testing::Test {
 protected:
  explicit Test_with_folder(std::string name) : name_(std::move(name)) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("dlap_" + name_ + "_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;

 private:
  std::string name_;
};

inline void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

template <class T>
void append(std::string& s, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  s.append(b, sizeof(T));
}

/// A gzip stream (RFC 1952) of `data`, as .nii.gz files and NRRD's gzip encoding hold.
inline std::string gzip(const std::string& data) {
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("zlib");
  std::string out(deflateBound(&zs, uLong(data.size())) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = uInt(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = uInt(out.size());
  const int r = deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  if (r != Z_STREAM_END) throw std::runtime_error("zlib");
  return out;
}

/// A NIfTI-1 single file (.nii) of 8-bit voxels, laid out field by field as in nifti1.h: a
/// 348-byte header, 4 bytes of extension flag, the voxels at offset 352. Units: 2 = mm,
/// 3 = micrometres. With `sform`, sform_code is 1 (scanner anatomical).
inline std::string nifti1_bytes(const Dims& d, const std::string& voxels, std::array<float, 3> pixdim,
                                const Sform* sform = nullptr, char xyzt_units = 2) {
  std::string h(348, '\0');
  auto at = [&](std::size_t offset, auto value) { std::memcpy(&h[offset], &value, sizeof value); };
  at(0, std::int32_t(348));
  const std::int16_t dim[8] = {3, std::int16_t(d[0]), std::int16_t(d[1]), std::int16_t(d[2]), 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) at(40 + 2 * i, dim[i]);
  at(70, std::int16_t(2));  // datatype DT_UINT8
  at(72, std::int16_t(8));  // bitpix
  const float pix[8] = {1, pixdim[0], pixdim[1], pixdim[2], 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) at(76 + 4 * i, pix[i]);
  at(108, 352.0f);  // vox_offset
  h[123] = xyzt_units;
  if (sform) {
    at(254, std::int16_t(1));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) at(280 + 16 * r + 4 * c, (*sform)[r][c]);
  }
  std::memcpy(&h[344], "n+1\0", 4);
  return h + std::string(4, '\0') + voxels;
}

/// A NIfTI-2 single file (.nii) of 8-bit voxels, laid out field by field as in nifti2.h: a
/// 540-byte header, 4 bytes of extension flag, the voxels at offset 544.
inline std::string nifti2_bytes(const Dims& d, const std::string& voxels, std::array<double, 3> pixdim) {
  std::string h(540, '\0');
  auto at = [&](std::size_t offset, auto value) { std::memcpy(&h[offset], &value, sizeof value); };
  at(0, std::int32_t(540));
  std::memcpy(&h[4], "n+2\0\r\n\032\n", 8);
  at(12, std::int16_t(2));  // datatype DT_UINT8
  at(14, std::int16_t(8));  // bitpix
  const std::int64_t dim[8] = {3, d[0], d[1], d[2], 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) at(16 + 8 * i, dim[i]);
  const double pix[8] = {1, pixdim[0], pixdim[1], pixdim[2], 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) at(104 + 8 * i, pix[i]);
  at(168, std::int64_t(544));  // vox_offset
  at(500, std::int32_t(2));    // xyzt_units: mm
  return h + std::string(4, '\0') + voxels;
}

/// A NRRD of 8-bit voxels; `geometry` holds header lines such as "spacings: 1 1 2\n".
inline std::string nrrd_bytes(const Dims& d, const std::string& voxels, const std::string& encoding,
                              const std::string& geometry) {
  std::ostringstream h;
  h << "NRRD0004\n# written by dlap's tests\ntype: uint8\ndimension: 3\nsizes: " << d[0] << " " << d[1] << " " << d[2]
    << "\n" << geometry << "encoding: " << encoding << "\n\n";
  return h.str() + (encoding == "gzip" ? gzip(voxels) : voxels);
}

/// A MetaImage header of 8-bit voxels; `extra` holds lines such as "ElementSpacing = 1 1 2\n".
inline std::string metaimage_header(const Dims& d, const std::string& extra, const std::string& data_file) {
  std::ostringstream h;
  h << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n" << extra
    << "DimSize = " << d[0] << " " << d[1] << " " << d[2] << "\nElementType = MET_UCHAR\nElementDataFile = " << data_file
    << "\n";
  return h.str();
}

/// A multi-page baseline TIFF of 8-bit voxels (little-endian, uncompressed, one strip per
/// page), laid out from TIFF 6.0 §2 and §8: the header, then per page its strip and its IFD.
inline std::string multipage_tiff_bytes(const Dims& d, const std::string& voxels) {
  std::string t = "II";
  append(t, std::uint16_t(42));
  append(t, std::uint32_t(0));  // offset of the first IFD, set below
  std::size_t pointer = 4;      // where the offset of the next IFD goes
  const std::size_t page = std::size_t(d[0]) * std::size_t(d[1]);
  for (int z = 0; z < d[2]; ++z) {
    const std::uint32_t strip = std::uint32_t(t.size());
    t.append(voxels, std::size_t(z) * page, page);
    if (t.size() % 2) t.push_back('\0');  // an IFD starts on a word boundary
    const std::uint32_t ifd = std::uint32_t(t.size());
    std::memcpy(&t[pointer], &ifd, 4);
    struct Entry {
      std::uint16_t tag, type;  // type 3: SHORT, 4: LONG
      std::uint32_t value;
    };
    const Entry entries[] = {{256, 4, std::uint32_t(d[0])}, {257, 4, std::uint32_t(d[1])}, {258, 3, 8}, {259, 3, 1},
                             {262, 3, 1}, {273, 4, strip}, {277, 3, 1}, {278, 4, std::uint32_t(d[1])},
                             {279, 4, std::uint32_t(page)}};
    append(t, std::uint16_t(sizeof entries / sizeof entries[0]));
    for (const Entry& e : entries) {
      append(t, e.tag);
      append(t, e.type);
      append(t, std::uint32_t(1));
      if (e.type == 3) {  // a SHORT sits left-justified in the 4-byte value field
        append(t, std::uint16_t(e.value));
        append(t, std::uint16_t(0));
      } else {
        append(t, e.value);
      }
    }
    pointer = t.size();
    append(t, std::uint32_t(0));
  }
  return t;
}

}  // namespace dlap::test

#endif
