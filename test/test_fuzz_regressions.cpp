// The inputs that made a fuzzer crash (test/fuzz_regressions/<target>/) and the fuzz seed
// corpus (fuzz/corpus/<target>/), replayed through the same code as the fuzzers
// (fuzz/fuzz_targets.h): each must be read successfully or rejected with dlap::Input_error or
// dlap::Resource_error, never crash, hang or throw anything else. Runs in the normal suite,
// with the normal compiler; the sanitizer job (scripts/test-sanitizers.sh) runs it under ASan
// and UBSan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../fuzz/fuzz_targets.h"

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = fs::path(DLAP_DATA_DIR).parent_path();
const char* const targets[] = {"vol", "longvol", "raw", "off", "ply", "obj", "formula", "nii", "niigz",
                               "nrrd", "mha", "tif", "inr", "inrgz", "hdr", "hdf5"};

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

/// Replays every file of `root`/<target>/; returns how many were replayed.
std::size_t replay_all(const fs::path& root) {
  std::size_t n = 0;
  for (const char* target : targets)
    for (const fs::path& file : files_in(root / target)) {
      const std::vector<std::uint8_t> bytes = bytes_of(file);
      SCOPED_TRACE(file.string());
      EXPECT_NO_THROW({ EXPECT_TRUE(dlap_fuzz::run_by_name(target, bytes.data(), bytes.size())); });
      ++n;
    }
  return n;
}

}  // namespace

TEST(Fuzz_regressions, every_saved_crash_input_is_read_or_rejected_cleanly) {
  const fs::path root = source_dir / "test" / "fuzz_regressions";
  ASSERT_TRUE(fs::is_directory(root)) << root;
  // Only the folders of known targets hold inputs.
  for (const auto& e : fs::directory_iterator(root)) {
    if (!e.is_directory()) continue;
    EXPECT_NE(std::find(std::begin(targets), std::end(targets), e.path().filename().string()), std::end(targets))
        << "unknown fuzz target folder " << e.path();
  }
  EXPECT_GT(replay_all(root), 0u);
}

TEST(Fuzz_regressions, the_seed_corpus_is_read_or_rejected_cleanly) {
  const fs::path root = source_dir / "fuzz" / "corpus";
  ASSERT_TRUE(fs::is_directory(root)) << root;
  for (const char* target : targets) EXPECT_FALSE(files_in(root / target).empty()) << target;
  replay_all(root);
}

TEST(Fuzz_regressions, seed_files_that_are_valid_are_accepted) {
  // The harness must not turn good inputs into rejections: a few seeds read successfully.
  const auto ok = [](const std::string& target, const fs::path& file) {
    const std::vector<std::uint8_t> bytes = bytes_of(file);
    bool accepted = false;
    if (target == "vol" || target == "longvol" || target == "nii" || target == "nrrd" || target == "mha" || target == "tif" ||
        target == "inr" || target == "inrgz" || target == "niigz" || target == "hdf5") {
      const std::string suffix = target == "inrgz" ? ".inr.gz" : target == "niigz" ? ".nii.gz" : target == "hdf5" ? ".h5" : "." + target;
      const std::string path = dlap_fuzz::scratch_file(bytes.data(), bytes.size(), suffix) + (target == "hdf5" ? ":/volume" : "");
      accepted = dlap_fuzz::expect_success_or_rejection([&] { dlap::read_voxel_image(path); });
    } else {
      const std::string path = dlap_fuzz::scratch_file(bytes.data(), bytes.size(), "." + target);
      accepted = dlap_fuzz::expect_success_or_rejection([&] { dlap::read_closed_mesh(path); });
    }
    return accepted;
  };
  const fs::path corpus = source_dir / "fuzz" / "corpus";
  EXPECT_TRUE(ok("vol", corpus / "vol" / "cat10.vol"));
  EXPECT_TRUE(ok("vol", corpus / "vol" / "v1_4x3x2.vol"));
  EXPECT_TRUE(ok("longvol", corpus / "longvol" / "v3_3x2x2.longvol"));
  EXPECT_TRUE(ok("off", corpus / "off" / "cube.off"));
  EXPECT_TRUE(ok("ply", corpus / "ply" / "tetra_binary_be.ply"));
  EXPECT_TRUE(ok("obj", corpus / "obj" / "tetra_slashes.obj"));
  EXPECT_TRUE(ok("nii", corpus / "nii" / "permuted_4x3x2.nii"));
  EXPECT_TRUE(ok("nrrd", corpus / "nrrd" / "gzip_4x3x2.nrrd"));
  EXPECT_TRUE(ok("mha", corpus / "mha" / "zlib_4x3x2.mha"));
  EXPECT_TRUE(ok("tif", corpus / "tif" / "pages_4x3x2.tif"));
  EXPECT_TRUE(ok("inr", corpus / "inr" / "u8_3x2x2.inr"));
  EXPECT_TRUE(ok("inrgz", corpus / "inrgz" / "u8_3x2x2.inr.gz"));
  EXPECT_TRUE(ok("niigz", corpus / "niigz" / "ball_4x3x2.nii.gz"));
  EXPECT_TRUE(ok("hdf5", corpus / "hdf5" / "u8_4x3x2.h5"));
}

// Formulas muParser accepts but that are not a function of x, y, z (found while fuzzing the
// formula reader): several comma-separated results (Eval returns the last one, so a decimal
// comma "1,5" silently became the constant 5) and assignments to a variable.
TEST(Formula_inputs, several_results_and_assignments_are_rejected) {
  const auto message = [](const std::string& formula) {
    try {
      dlap::Formula_function f(formula);
    } catch (const dlap::Input_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("x^2+y^2+z^2-1,5").find("has 2 comma-separated results"), std::string::npos);
  EXPECT_NE(message("x,y,z").find("has 3 comma-separated results"), std::string::npos);
  EXPECT_NE(message("x=1").find("assigns to a variable"), std::string::npos);
  EXPECT_NE(message("z = x^2").find("'=' at position 2"), std::string::npos);
  // Comparisons are fine.
  EXPECT_EQ(message("(x==0) + (y<=1) + (z>=2) + (x!=y) - 1"), "");
  EXPECT_EQ(message("x < 0 ? x^2 + y^2 + z^2 - 1 : z"), "");
  // Known muParser crash inputs of OSS-Fuzz are rejected as parse errors.
  EXPECT_NE(message("sum(0 ? 1, 0, 0 : 3)").find("does not parse"), std::string::npos);
  EXPECT_NE(message("avg(0>3?4:(\"\"),0^3?4:(\"\"))").find("does not parse"), std::string::npos);
}
