// The tool's reliability on bad environments and arguments (issue #16): the memory limit's
// parsing, empty values, outputs that are the input, a full standard output, non-finite results,
// outputs that appear together, the same bytes on any number of cores.
// Each case failed before its fix (exit 0 with a silent default, a destroyed input, NaN written).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;
using dlap_test::Result;
using dlap_test::run;

class CliReliability : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dlap_cli_reliability_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string contents(const std::string& file) { return dlap_test::file_bytes(file); }
  fs::path dir_;
};

TEST_F(CliReliability, MemoryLimitIsParsedStrictly) {
  const std::string command = std::string(DLAP_CLI) + " surface --shape sphere --h 0.2 -q > /dev/null 2> " + path("err");
  for (const char* good : {"1T", "640M", "655360K", "0.5G", "2GiB", "1073741824"}) {  // above a sanitizer build's start
    const std::string env = std::string("DLAP_MEMORY_LIMIT=") + good + " ";
    EXPECT_EQ(std::system((env + command).c_str()), 0) << good << ": " << contents(path("err"));
  }
  for (const char* bad : {"abc", "0", "-1", "inf", "1e30", "12Q", "", "1.5 G"}) {
    const std::string env = std::string("DLAP_MEMORY_LIMIT='") + bad + "' ";
    const int status = std::system((env + command).c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2) << "'" << bad << "'";
    EXPECT_NE(contents(path("err")).find("not a memory size"), std::string::npos) << contents(path("err"));
  }
  // A limit in the suffixes is applied, not read as bytes: 1K stops the digitization.
  const int status = std::system(("DLAP_MEMORY_LIMIT=1K " + command).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 3) << contents(path("err"));
  EXPECT_NE(contents(path("err")).find("memory limit of 1.0 KiB"), std::string::npos) << contents(path("err"));
}

TEST_F(CliReliability, EmptyValuesAreErrors) {
  for (const std::string args : {"surface --input ''", "surface --formula ''", "surface --shape sphere -o ''",
                                 "surface --shape sphere --h ''", "laplace --shape sphere --function ''"}) {
    std::string err;
    const Result r = run(args + " -q", &err);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(err.find("was given an empty value"), std::string::npos) << args << ": " << err;
  }
}

TEST_F(CliReliability, AnOutputThatIsTheInputIsRefused) {
  const std::string input = path("tref.off");
  fs::copy_file(std::string(DLAP_DATA_DIR) + "/tref.off", input);
  const std::string before = contents(input);
  fs::create_symlink(input, path("alias.off"));
  for (const std::string& output : {input, path("alias.off"), path("./tref.off")}) {
    std::string err;
    const Result r = run("surface --input " + input + " --h 0.5 -q -o " + output, &err);
    EXPECT_EQ(r.code, 2) << output;
    EXPECT_NE(err.find("is the input file"), std::string::npos) << err;
  }
  std::string err;
  EXPECT_EQ(run("surface --input " + input + " --h 0.5 -q --dual " + path("alias.off"), &err).code, 2) << err;
  EXPECT_EQ(contents(input), before);  // untouched
  EXPECT_EQ(run("surface --input " + input + " --h 0.5 -q -o " + path("other.off")).code, 0);
}

// A detached header's data file is input too: an output over it (under any of its names, or
// one label's output name of --each-label) would destroy the image. Two outputs naming one
// file would leave one of them, holding the other's content.
TEST_F(CliReliability, AnOutputOverADataFileOfTheInputOrAnotherOutputIsRefused) {
  std::string voxels(4 * 4 * 4, '\0');
  for (int i : {21, 22, 25, 26, 37, 38, 41, 42}) voxels[std::size_t(i)] = 1;  // a 2 x 2 x 2 cube of label 1
  const std::string data = path("data.ply");
  std::ofstream(data, std::ios::binary) << voxels;
  std::ofstream(path("img.nhdr")) << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: data.ply\n";
  std::ofstream(path("img.mhd")) << "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\n"
                                    "ElementDataFile = data.ply\n";
  fs::create_directories(path("sub"));
  for (const std::string header : {"img.nhdr", "img.mhd"})
    for (const std::string& output : {data, path("sub/../data.ply")}) {
      std::string err;
      EXPECT_EQ(run("surface -q --input " + path(header) + " -o " + output, &err).code, 2) << header << " " << output;
      EXPECT_NE(err.find("is the file " + path("data.ply") + " that " + path(header) + " reads"), std::string::npos) << err;
    }
  std::string err;
  fs::copy_file(data, path("out_label1.ply"));
  std::ofstream(path("label.nhdr")) << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n"
                                       "data file: out_label1.ply\n";
  EXPECT_EQ(run("surface -q --input " + path("label.nhdr") + " --each-label -o " + path("out.ply"), &err).code, 2);
  EXPECT_NE(err.find("is the file " + path("out_label1.ply")), std::string::npos) << err;
  EXPECT_EQ(contents(data), voxels);  // untouched
  EXPECT_EQ(contents(path("out_label1.ply")), voxels);

  const std::string input = "surface -q --input " + path("img.nhdr");
  EXPECT_EQ(run(input + " -o " + path("c.off") + " --dual " + path("./c.off"), &err).code, 2);
  EXPECT_NE(err.find("--output and --dual name the same file"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(path("c.off")));
  EXPECT_EQ(run(input + " -o " + path("c.off") + " --dual " + path("d.off")).code, 0);
  EXPECT_TRUE(fs::exists(path("c.off")) && fs::exists(path("d.off")));
}

// Positions are doubles: 10^15 voxels from the world origin a double resolves an eighth of a
// voxel, and lh was 4 % off there with exit 0. Such a grid is refused; one 10^6 voxels away
// gives the results of the grid at the origin.
TEST_F(CliReliability, AGridTooFarFromTheOriginIsRefused) {
  const std::string bunny = "curvature --input " + std::string(DLAP_DATA_DIR) + "/bunny-32.vol -q --json --estimator lh";
  std::string err;
  EXPECT_EQ(run(bunny + " --origin 1e15,0,0", &err).code, 2);
  EXPECT_NE(err.find("the grid lies 1e+15 voxels from the world origin along x"), std::string::npos) << err;
  const nlohmann::json near = dlap_test::json(bunny), far = dlap_test::json(bunny + " --origin 0,-1e6,0");
  for (const char* key : {"min", "max"}) {
    ASSERT_TRUE(near.contains(key) && far.contains(key)) << near.dump();
    EXPECT_NEAR(far[key].get<double>(), near[key].get<double>(), 1e-6 * std::abs(near[key].get<double>())) << key;
  }
}

TEST_F(CliReliability, AFailedStandardOutputIsAnError) {
  const std::string command = std::string(DLAP_CLI) + " surface --shape sphere --h 0.2 --json -q > /dev/full 2> " + path("err");
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(contents(path("err")).find("cannot write to the standard output"), std::string::npos) << contents(path("err"));
}

TEST_F(CliReliability, AnUnderflowingKernelIsAnErrorNotNaN) {
  for (const std::string op : {"lh", "mesh"}) {
    std::string err;
    const Result r = run("laplace --shape sphere --h 0.2 --t 1e-300 --operator " + op + " -q -o " + path("l.ply"), &err);
    EXPECT_EQ(r.code, 2) << op << ": " << err;
    EXPECT_NE(err.find("too small"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(path("l.ply")));
  }
}

}  // namespace

namespace {

TEST_F(CliReliability, FarShapesAreBadInputAndNumbersReadNaturally) {
  std::string err;
  const Result far = run("surface --shape sphere --center 1e300,0,0 -q", &err);
  EXPECT_EQ(far.code, 2) << err;  // was 3 (not enough memory)
  EXPECT_NE(err.find("beyond the lattice's range at h = 0.1 (coordinates up to 1e+300)"), std::string::npos) << err;
  const std::string command = "DLAP_MEMORY_LIMIT=1K " + std::string(DLAP_CLI) + " surface --shape sphere --h 0.25 -q 2> " + path("err");
  EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 3);
  EXPECT_NE(contents(path("err")).find("digitizing at h = 0.25 ("), std::string::npos) << contents(path("err"));  // not 0.250000
}

}  // namespace

namespace {

// The temporary was FILE.tmp<pid>, opened without O_EXCL: a link planted under that name (the
// shell's pid is dlap's after exec) made dlap write through it into the link's target.
TEST_F(CliReliability, APlantedTemporaryLinkIsNeverWrittenThrough) {
  const std::string victim = path("victim.txt");
  std::ofstream(victim) << "precious\n";
  const std::string out = path("out.ply");
  const std::string command = "sh -c 'ln -s " + victim + " " + out + ".tmp$$; exec " + std::string(DLAP_CLI) +
                              " surface --shape sphere --h 0.25 -q -o " + out + "' > /dev/null 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(contents(victim), "precious\n");
  EXPECT_EQ(contents(out).rfind("ply\n", 0), 0u);  // the output itself was written
}

TEST_F(CliReliability, OutputsKeepTheModeOfTheFileTheyReplaceAndLongNamesWork) {
  const std::string out = path("kept.ply");
  std::ofstream(out) << "old\n";
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);  // 0640
  ASSERT_EQ(run("surface --shape sphere --h 0.25 -q -o " + out).code, 0);
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(contents(out).rfind("ply\n", 0), 0u);
  // A new file gets 0666 minus the umask (dlap inherits this test's), not mkstemp's 0600.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  const std::string fresh = path("fresh.off");
  ASSERT_EQ(run("surface --shape sphere --h 0.25 -q -o " + fresh).code, 0);
  EXPECT_EQ(fs::status(fresh).permissions() & fs::perms::all, static_cast<fs::perms>(0666 & ~mask));
  // A valid name of 252 bytes: FILE.tmp<pid> was too long for NAME_MAX.
  const std::string long_name = path(std::string(248, 'n') + ".off");
  std::string err;
  EXPECT_EQ(run("surface --shape sphere --h 0.25 -q -o " + long_name, &err).code, 0) << err;
  EXPECT_TRUE(fs::exists(long_name));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

}  // namespace

namespace {

// A failure after a first output was written used to leave it (exit 2 with out.ply and d.off
// on the disk): the outputs of a run now appear together or not at all, and earlier files stay.
TEST_F(CliReliability, AFailedRunLeavesNoneOfItsOutputs) {
  std::ofstream(path("out.ply")) << "earlier\n";
  const std::string image = std::string(DLAP_DATA_DIR) + "/bunny-32.vol";
  std::string err;
  Result r = run("surface --input " + image + " -q -o " + path("out.ply") + " --dual " + path("d.off") +
                     " --dual-projected " + path("dp.off"), &err);
  EXPECT_EQ(r.code, 2) << err;
  EXPECT_NE(err.find("--dual-projected needs a known surface"), std::string::npos) << err;
  // Two outputs to one file: refused before anything is written.
  r = run("surface --shape sphere --h 0.25 -q -o " + path("twice.off") + " --dual " + path("./twice.off"), &err);
  EXPECT_EQ(r.code, 2) << err;
  EXPECT_NE(err.find("name the same file"), std::string::npos) << err;
  EXPECT_EQ(contents(path("out.ply")), "earlier\n");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"out.ply"});
  // A run that succeeds writes all three.
  r = run("surface --shape sphere --h 0.25 -q -o " + path("out.ply") + " --dual " + path("d.off") + " --dual-projected " +
              path("dp.off"), &err);
  EXPECT_EQ(r.code, 0) << err;
  for (const char* name : {"out.ply", "d.off", "dp.off"}) EXPECT_GT(fs::file_size(path(name)), 1000u) << name;
}

// Every output is the same bytes on one core as on all (L_h's sums used to follow the thread
// count, 1e-14 apart; CGAL's VCM read freed memory, so its normals changed from run to run).
TEST_F(CliReliability, OutputsAreTheSameBytesOnOneCoreAndOnAll) {
  if (std::system("taskset -c 0 true > /dev/null 2>&1") != 0) GTEST_SKIP() << "taskset is not available";
  for (const std::string args : {"curvature --estimator lh --shape torus --h 0.05", "laplace --shape ellipsoid --h 0.05",
                                 "normals --estimator vcm --shape torus --h 0.05", "curvature --estimator cnc --shape torus --h 0.05"}) {
    std::string err;
    ASSERT_EQ(run(args + " -q -o " + path("all.ply"), &err).code, 0) << args << ": " << err;
    const std::string one_core = "taskset -c 0 " + std::string(DLAP_CLI) + " " + args + " -q -o " + path("one.ply") + " > /dev/null";
    ASSERT_EQ(std::system(one_core.c_str()), 0) << args;
    const std::string all = contents(path("all.ply"));
    EXPECT_GT(all.size(), 10000u) << args;
    EXPECT_TRUE(all == contents(path("one.ply"))) << args;
  }
}

}  // namespace

namespace {

using dlap_test::Measured;
using dlap_test::run_measured;

// DLAP_MEMORY_LIMIT bounds a run's peak, not single allocations: each stage is checked with
// what the process already holds (issue #16 item 5: `laplace --h 0.005` under 200M peaked at
// 362 MB). Each run either finishes or stops with exit 3, and its measured peak stays within the
// limit; the step the digitization's message proposes fits the grid and the surface.
TEST_F(CliReliability, PeakMemoryStaysWithinTheLimit) {
  const double MiB = 1024.0 * 1024.0;
  // A sanitizer build starts above these limits (ASan's shadow memory: about 157 MiB), and a
  // limit below what a process holds at its start cannot be kept.
  const Measured start = run_measured(std::string(DLAP_CLI) + " surface --shape sphere --h 0.5 -q > /dev/null 2>&1");
  if (start.peak_bytes > 32 * MiB) GTEST_SKIP() << "the tool starts at " << start.peak_bytes / MiB << " MiB";
  int finished = 0, refused = 0;
  for (const std::string args : {"surface --shape sphere --h 0.005", "laplace --shape sphere --h 0.01 --normals trivial",
                                 "curvature --estimator lh --shape torus --h 0.01 --normals trivial",
                                 "curvature --estimator cnc --shape sphere --h 0.01 --normals trivial"})
    for (const int limit_mib : {64, 96}) {
      const Measured m = run_measured("DLAP_MEMORY_LIMIT=" + std::to_string(limit_mib) + "M " + std::string(DLAP_CLI) + " " +
                                      args + " -q > /dev/null 2> " + path("err"));
      EXPECT_TRUE(m.code == 0 || m.code == 3) << args << ": " << contents(path("err"));
      EXPECT_LE(m.peak_bytes, limit_mib * MiB) << args << " under " << limit_mib << "M (exit " << m.code << ")";
      (m.code == 0 ? finished : refused) += 1;
    }
  EXPECT_GT(finished, 0);
  EXPECT_GT(refused, 0);

  const std::string digitize = "DLAP_MEMORY_LIMIT=64M " + std::string(DLAP_CLI) + " surface --shape sphere -q --h ";
  EXPECT_EQ(run_measured(digitize + "0.002 > /dev/null 2> " + path("err")).code, 3);
  const std::string message = contents(path("err"));
  const std::size_t at = message.find("a step h >= ");
  ASSERT_NE(at, std::string::npos) << message;
  const std::string step = message.substr(at + 12, message.find(' ', at + 12) - at - 12);
  const Measured fits = run_measured(digitize + step + " > /dev/null 2> " + path("err"));
  EXPECT_EQ(fits.code, 0) << step << ": " << contents(path("err"));
  EXPECT_LE(fits.peak_bytes, 64 * MiB) << step;

  // A 4 MiB image of 12.6 million surfels (every other voxel inside): refused while they are
  // found, before their keys (100 MB) are stored.
  std::string checkerboard(std::size_t(128) * 128 * 256, '\0');
  for (std::size_t i = 0; i < checkerboard.size(); ++i) checkerboard[i] = char((i % 128 + i / 128 % 128 + i / (128 * 128)) % 2);
  std::ofstream(path("checker.raw"), std::ios::binary) << checkerboard;
  const Measured many = run_measured("DLAP_MEMORY_LIMIT=64M " + std::string(DLAP_CLI) + " surface -q --input " +
                                     path("checker.raw") + " --raw-dims 128,128,256 --raw-type uint8 > /dev/null 2> " + path("err"));
  EXPECT_EQ(many.code, 3) << contents(path("err"));
  EXPECT_NE(contents(path("err")).find("a digital surface of at least "), std::string::npos) << contents(path("err"));
  EXPECT_LE(many.peak_bytes, 64 * MiB);
}

}  // namespace
