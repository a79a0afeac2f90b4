// dlap curvature in slabs (--brick, issue #20): the file of a bricked run is the whole volume's,
// face by face, and a run whose surface does not fit DLAP_MEMORY_LIMIT is computed in slabs
// with its measured peak below the limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <cstdlib>
#include <iterator>

#include "cli_runner.h"
#include "image_writers.h"

namespace {

using dlap_test::json;
using dlap_test::run;
using dlap_test::run_measured;
using dlap_test::file_bytes;
// A binary PLY of vertices (x, y, z and scalar properties) and faces (an index list and scalar
// properties), read here on its own: the properties by name, as doubles.
struct Ply {
  std::size_t vertices = 0, faces = 0;
  std::map<std::string, std::vector<double>> vertex, face;  // property name -> values
  std::vector<std::vector<std::int32_t>> polygons;
};

Ply read_ply(const std::string& path) {
  Ply ply;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::string line, element;
  std::vector<std::pair<std::string, std::string>> vertex_types, face_types;  // (type, name)
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string word, type, name;
    words >> word;
    if (word == "element") words >> element >> (element == "vertex" ? ply.vertices : ply.faces);
    if (word == "property") {
      words >> type;
      if (type == "list") words >> type >> type;  // uchar int: the list, read below
      words >> name;
      (element == "vertex" ? vertex_types : face_types).push_back({type, name});
    }
  }
  auto scalar = [&](const std::string& type) {
    if (type == "double") { double v; in.read(reinterpret_cast<char*>(&v), 8); return v; }
    if (type == "float") { float v; in.read(reinterpret_cast<char*>(&v), 4); return double(v); }
    if (type == "int") { std::int32_t v; in.read(reinterpret_cast<char*>(&v), 4); return double(v); }
    ADD_FAILURE() << "type " << type;
    return 0.0;
  };
  for (std::size_t i = 0; i < ply.vertices && in; ++i)
    for (const auto& [type, name] : vertex_types) ply.vertex[name].push_back(scalar(type));
  for (std::size_t i = 0; i < ply.faces && in; ++i)
    for (const auto& [type, name] : face_types) {
      if (name != "vertex_indices") {
        ply.face[name].push_back(scalar(type));
        continue;
      }
      unsigned char count = 0;
      in.read(reinterpret_cast<char*>(&count), 1);
      std::vector<std::int32_t> polygon(count);
      in.read(reinterpret_cast<char*>(polygon.data()), 4 * std::streamsize(count));
      ply.polygons.push_back(polygon);
    }
  EXPECT_TRUE(in.good() && in.peek() == EOF) << path << ": not the size its header says";
  return ply;
}

// The largest difference of face property `name` between two files of the same faces, and the
// largest magnitude in `a` (a test failure when a file lacks it).
std::pair<double, double> face_difference(const Ply& a, const Ply& b, const std::string& name) {
  const bool found = a.face.count(name) && b.face.count(name);
  EXPECT_TRUE(found) << name;
  if (!found) return {0, 0};
  double difference = 0, largest = 0;
  for (std::size_t f = 0; f < a.faces; ++f)
    difference = std::max(difference, std::abs(a.face.at(name)[f] - b.face.at(name)[f])), largest = std::max(largest, std::abs(a.face.at(name)[f]));
  return {difference, largest};
}

// The same vertices (positions, in order), faces (vertex numbers, in order) and properties.
void expect_same_mesh(const Ply& a, const Ply& b, const std::string& what) {
  EXPECT_GT(a.faces, 1000u) << what;
  EXPECT_EQ(a.vertices, b.vertices) << what;
  EXPECT_EQ(a.faces, b.faces) << what;
  EXPECT_TRUE(a.vertex == b.vertex) << what;
  EXPECT_TRUE(a.polygons == b.polygons) << what;
  std::vector<std::string> names_a, names_b;
  for (const auto& [name, values] : a.face) names_a.push_back(name);
  for (const auto& [name, values] : b.face) names_b.push_back(name);
  EXPECT_EQ(names_a, names_b) << what;
}

// A run in slabs (summary `bricked`, file `slabs_file`) against the whole volume's (`whole`,
// `reference`): the same surfels and length scale, the same mesh, Ĥ to rounding (L_h's sums run
// over another lattice; its largest value above `least_max_H`), the II values exactly.
void expect_the_whole_run(const nlohmann::json& whole, const Ply& reference, const nlohmann::json& bricked,
                          const std::string& slabs_file, double least_max_H, const std::string& what) {
  EXPECT_EQ(bricked["surfels"], whole["surfels"]) << what;
  EXPECT_EQ(bricked["length_scale"], whole["length_scale"]) << what;  // the whole volume's L, not a slab's
  // Local scales: the same distribution of ℓ, summed over the slabs' own surfels.
  EXPECT_EQ(bricked.value("local_length_scales", nlohmann::json()), whole.value("local_length_scales", nlohmann::json())) << what;
  const Ply slabs = read_ply(slabs_file);
  expect_same_mesh(reference, slabs, what);
  const auto [dH, maxH] = face_difference(reference, slabs, "mean_curvature");
  EXPECT_GT(maxH, least_max_H) << what;
  EXPECT_LE(dH, 1e-12 * maxH) << what;
  EXPECT_EQ(face_difference(reference, slabs, "ii_mean_curvature").first, 0.0) << what;
  EXPECT_EQ(face_difference(reference, slabs, "mu").first, 0.0) << what;
}

class CliSlabs : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = dlap_test::temp_dir("slabs"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

// The aluminium foam of data/ (thin struts and pores; t = 2 voxel², reach 17 voxels) and a torus
// with its true curvature (the default t): slabs of 5 and 9 layers cut through struts and tube.
const std::string foam = "--input " + std::string(DLAP_DATA_DIR) + "/Al.100.vol --t 2vox2";
const std::string torus = "--shape torus --h 0.04";
// A long ellipsoid along z with its truth, large enough for a memory limit to force slabs.
const std::string ellipsoid = "--shape ellipsoid --semi-axes 0.2,0.2,3 --h 0.005 --estimator lh --t 2vox2 --radius-k 0.5";

// A gyroid sheet |sin x cos y + sin y cos z + sin z cos x| <= 0.6 of n^3 voxels, period 32
// voxels (bench/make_gyroid.py's), as bytes (x fastest): 1 in the sheet, 0 elsewhere.
std::string gyroid_bytes(int n) {
  const double w = 2 * 3.14159265358979323846 / 32;
  std::string bytes(std::size_t(n) * n * n, char(0));
  std::size_t i = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x, ++i) {
        const double a = w * (x + 0.5), b = w * (y + 0.5), c = w * (z + 0.5);
        bytes[i] = std::abs(std::sin(a) * std::cos(b) + std::sin(b) * std::cos(c) + std::sin(c) * std::cos(a)) <= 0.6;
      }
  return bytes;
}
// The gyroid's reaches: II radius 3 voxels, t = 0.5 voxel² (a halo of 14 layers).
const std::string gyroid_parameters = " --estimator lh --length-scale article --radius-k 3 --t 0.5vox2";

TEST_F(CliSlabs, BrickedCurvatureIsTheWholeVolumesFaceByFace) {
  for (const std::string& input : {foam, torus})
    for (const std::string estimator : {"lh", "icnc"}) {
      if (input == foam && estimator == "icnc") continue;  // the torus has it
      const std::string base = "curvature " + input + " --estimator " + estimator + " -q ";
      const nlohmann::json whole = json(base + "--brick off -o " + path("whole.ply"));
      const Ply reference = read_ply(path("whole.ply"));
      EXPECT_EQ(whole["slabs"], 0);
      if (estimator == "icnc") {
        EXPECT_GT(whole["local_length_scales"]["reduced_surfels"].get<int>(), 0);  // ℓ varies
      }
      for (int layers : {5, 9}) {
        const std::string what = input + " " + estimator + " --brick " + std::to_string(layers);
        const nlohmann::json bricked = json(base + "--brick " + std::to_string(layers) + " -o " + path("slabs.ply"));
        // The image's slabs are read from its file, the shape's cut from its digitization.
        EXPECT_EQ(bricked["slab_voxels"], input == foam ? "read from the file, box by box: streamed from the start, the box kept"
                                                        : "cut from the volume in memory") << what;
        EXPECT_EQ(bricked["slabs"].get<int>(), (bricked["volume_layers"].get<int>() + layers - 1) / layers) << what;
        expect_the_whole_run(whole, reference, bricked, path("slabs.ply"), 0.1, what);
        if (input == torus) {  // the truth exactly
          EXPECT_EQ(face_difference(reference, read_ply(path("slabs.ply")), "truth").first, 0.0) << what;
          EXPECT_NEAR(bricked["mean_error"].get<double>(), whole["mean_error"].get<double>(), 1e-12) << what;
          EXPECT_EQ(bricked["linf"], whole["linf"]) << what;
        }
      }
    }
}

TEST_F(CliSlabs, ARunThatDoesNotFitTheLimitIsComputedInSlabsBelowIt) {
  const double MiB = 1024.0 * 1024.0;
  const dlap_test::Measured start = run_measured(std::string(DLAP_CLI) + " surface --shape sphere --h 0.5 -q > /dev/null 2>&1");
  if (start.peak_bytes > 40 * MiB) GTEST_SKIP() << "the tool starts at " << start.peak_bytes / MiB << " MiB";
  // A shape digitized in memory, and an image of 128^3 voxels whose slabs are read from its file.
  const int n = 128;
  dlap::test::write_file(path("gyroid.nrrd"), dlap::test::nrrd_bytes({n, n, n}, gyroid_bytes(n), "raw", ""));
  // (The gyroid's slabs under the limit leave no room for the kernel-coherence check: off in both.)
  for (const std::string& input : {ellipsoid, "--input " + path("gyroid.nrrd") + gyroid_parameters + " --kernel-coherence off"}) {
  SCOPED_TRACE(input);
  const std::string base = std::string(DLAP_CLI) + " curvature " + input + " --json -o ";
  const dlap_test::Measured whole = run_measured(base + path("whole.ply") + " --brick off > " + path("whole.json"));
  ASSERT_EQ(whole.code, 0);
  // Under a limit of 55 % of the whole run's peak (80 % for the gyroid, a space-filling sheet
  // whose slab of one layer reads 29 of its 128 layers), the same command computes slabs.
  const double limit = std::floor((input == ellipsoid ? 0.55 : 0.8) * whole.peak_bytes / MiB);
  const dlap_test::Measured bricked = run_measured("DLAP_MEMORY_LIMIT=" + std::to_string(int(limit)) + "M " + base +
                                                   path("slabs.ply") + " > " + path("slabs.json") + " 2> " + path("err"));
  std::ifstream whole_json(path("whole.json")), slabs_json(path("slabs.json")), err(path("err"));
  const std::string message((std::istreambuf_iterator<char>(err)), {});
  ASSERT_EQ(bricked.code, 0) << message;
  const nlohmann::json w = nlohmann::json::parse(whole_json), s = nlohmann::json::parse(slabs_json);
  EXPECT_GT(s["slabs"].get<int>(), 1);
  EXPECT_EQ(s["surfels"], w["surfels"]);
  EXPECT_LE(bricked.peak_bytes, limit * MiB) << "whole run " << whole.peak_bytes / MiB << " MiB";
  const Ply a = read_ply(path("whole.ply")), b = read_ply(path("slabs.ply"));
  expect_same_mesh(a, b, "under the limit");
  const auto [dH, maxH] = face_difference(a, b, "mean_curvature");
  EXPECT_LE(dH, 1e-12 * maxH);
  if (input == ellipsoid)
    EXPECT_NEAR(s["mean_error"].get<double>(), w["mean_error"].get<double>(), 1e-12 * w["mean_error"].get<double>());
  else
    EXPECT_EQ(s["slab_voxels"], "read from the file, box by box: by offset (only the box's rows)");
  std::printf("%s: whole %.0f MiB, slabs (%d) %.0f MiB under %.0f MiB\n", input.c_str(), whole.peak_bytes / MiB,
              s["slabs"].get<int>(), bricked.peak_bytes / MiB, limit);
  }
}

TEST_F(CliSlabs, AnImagesSlabsAreReadFromItsFileInEveryFormat) {
  // One gyroid sheet written as raw NRRD (boxes by offset), gzip NIfTI (streamed) and multi-page
  // TIFF (by page): slabs of 16 layers from each give the whole volume's surface and values.
  const int n = 96;
  const std::string voxels = gyroid_bytes(n);
  const dlap::test::Dims dims{n, n, n};
  dlap::test::write_file(path("g.nrrd"), dlap::test::nrrd_bytes(dims, voxels, "raw", ""));
  dlap::test::write_file(path("g.nii.gz"), dlap::test::gzip(dlap::test::nifti1_bytes(dims, voxels, {1, 1, 1})));
  dlap::test::write_file(path("g.tif"), dlap::test::multipage_tiff_bytes(dims, voxels));
  const std::string args = gyroid_parameters + " -q --json";
  const nlohmann::json whole = json("curvature --input " + path("g.nrrd") + args + " --brick off -o " + path("whole.ply"));
  const Ply reference = read_ply(path("whole.ply"));
  const std::pair<std::string, std::string> files[] = {{"g.nrrd", "by offset (only the box's rows)"},
                                                       {"g.nii.gz", "streamed from the start, the box kept"},
                                                       {"g.tif", "by page (only the box's pages)"}};
  for (const auto& [name, reading] : files) {
    const nlohmann::json bricked = json("curvature --input " + path(name) + args + " --brick 16 -o " + path("slabs.ply"));
    EXPECT_EQ(bricked["slabs"], 6) << name;
    EXPECT_EQ(bricked["slab_voxels"], "read from the file, box by box: " + reading) << name;
    expect_the_whole_run(whole, reference, bricked, path("slabs.ply"), 0.05, name);
  }
}

TEST_F(CliSlabs, WhatSlabsCannotDoIsRefusedWithAReason) {
  const struct {
    std::string args, message;
  } cases[] = {
      {"--brick 0", "--brick: expected auto, off or a positive number of voxel layers, got '0'"},
      {"--brick many", "--brick: expected auto, off or a positive number of voxel layers, got 'many'"},
      {"--brick 4 --estimator jet", "--brick 4: --estimator jet cannot be computed in slabs"},
      {"--brick 4 --estimator rloc", "--brick 4: --estimator rloc cannot be computed in slabs"},
      {"--brick 4 --ascii", "--ascii: slabs (--brick) write binary PLY only"},
  };
  for (const auto& c : cases) {
    std::string err;
    const auto r = run("curvature " + torus + " -q -o " + path("x.ply") + " " + c.args, &err);
    EXPECT_EQ(r.code, 2) << c.args << ": " << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << ": " << err;
    EXPECT_FALSE(std::filesystem::exists(path("x.ply"))) << c.args;
  }
  // Global computations say why they take no slabs.
  for (const std::string command : {"spectrum", "laplace", "normals"}) {
    std::string err;
    const auto r = run(command + " " + torus + " -q --brick 4", &err);
    EXPECT_EQ(r.code, 2) << command << ": " << err;
    EXPECT_NE(err.find("--brick: does not apply to dlap " + command + ": "), std::string::npos) << command << ": " << err;
  }
}

// mpirun as this user: OpenMPI refuses root unless told (CI runs as root). Under the
// sanitizers (scripts/test-sanitizers.sh sets ASAN_OPTIONS) the ranks unwind every allocation
// fully, so that Open MPI's own leaks match the suppressions by name.
std::string mpirun(int ranks) {
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string sanitized = asan ? "ASAN_OPTIONS='" + std::string(asan) + ":fast_unwind_on_malloc=0' " : "";
  return sanitized + DLAP_MPIEXEC + " --oversubscribe" + (::geteuid() == 0 ? " --allow-run-as-root" : "") + " -np " +
         std::to_string(ranks) + " " + DLAP_CLI;
}

TEST_F(CliSlabs, TwoRanksReportTheOneProcessLocalLengths) {
  if (std::string(DLAP_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  // icnc at local scales: each rank counts its slabs' surfels at each ℓ, rank 0 adds them up.
  const std::string args = " curvature " + torus + " --brick 9 -q --json -o ";
  ASSERT_EQ(std::system((std::string(DLAP_CLI) + args + path("one.ply") + " > " + path("one.json")).c_str()), 0);
  ASSERT_EQ(std::system((mpirun(2) + args + path("two.ply") + " > " + path("two.json") + " 2> " + path("err")).c_str()), 0)
      << file_bytes(path("err"));
  std::ifstream one_json(path("one.json")), two_json(path("two.json"));
  const nlohmann::json one = nlohmann::json::parse(one_json), two = nlohmann::json::parse(two_json);
  EXPECT_EQ(two["processes"], 2);
  EXPECT_GT(one["local_length_scales"]["reduced_surfels"].get<int>(), 0);
  EXPECT_EQ(two["local_length_scales"], one["local_length_scales"]);
  EXPECT_TRUE(file_bytes(path("two.ply")) == file_bytes(path("one.ply")));
}

TEST_F(CliSlabs, OneTwoAndFourRanksWriteTheOneProcessFile) {
  if (std::string(DLAP_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const std::string args = " curvature --estimator lh " + foam + " --brick 9 -q --json -o ";
  ASSERT_EQ(std::system((std::string(DLAP_CLI) + args + path("one.ply") + " > " + path("one.json")).c_str()), 0);
  const std::string expected = file_bytes(path("one.ply"));
  ASSERT_GT(expected.size(), 100000u);
  std::ifstream one_json(path("one.json"));
  const nlohmann::json one = nlohmann::json::parse(one_json);
  for (int ranks : {1, 2, 4}) {
    const std::string out = path("ranks" + std::to_string(ranks) + ".ply");
    const int code = std::system((mpirun(ranks) + args + out + " > " + path("ranks.json") + " 2> " + path("err")).c_str());
    ASSERT_EQ(code, 0) << ranks << " ranks: " << file_bytes(path("err"));
    EXPECT_TRUE(file_bytes(out) == expected) << ranks << " ranks";
    std::ifstream ranks_json(path("ranks.json"));
    const nlohmann::json r = nlohmann::json::parse(ranks_json);  // one summary: rank 0's
    EXPECT_EQ(r["processes"], ranks);
    EXPECT_EQ(r["surfels"], one["surfels"]);
    EXPECT_EQ(r["min"], one["min"]);
    EXPECT_EQ(r["max"], one["max"]);
    EXPECT_EQ(r["kernel_coherence_checked"], one["kernel_coherence_checked"]);
    EXPECT_EQ(r["incoherent_kernel_surfels"], one["incoherent_kernel_surfels"]);
  }
  // Progress once: rank 0's lines, each slab once.
  ASSERT_EQ(std::system((mpirun(2) + " curvature --estimator lh " + foam + " --brick 9 -o " + path("p.ply") + " > /dev/null 2> " + path("err")).c_str()), 0);
  const std::string progress = file_bytes(path("err"));
  std::size_t slab_lines = 0;
  for (std::size_t at = 0; (at = progress.find("] slab ", at)) != std::string::npos; ++at) ++slab_lines;
  EXPECT_EQ(slab_lines, std::size_t((100 + 8) / 9)) << progress;
}

TEST_F(CliSlabs, ARankThatFailsEndsTheJobWithItsErrorAndNoOutput) {
  if (std::string(DLAP_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  // Rank 1 alone runs under a memory limit its slabs cannot fit.
  if (!dlap_test::tool_starts_small()) GTEST_SKIP() << "the tool starts above rank 1's 40 MiB limit";
  const std::string rank1_limited = "sh -c 'if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then export DLAP_MEMORY_LIMIT=40M; fi; exec " +
                                    std::string(DLAP_CLI) + " curvature --estimator lh " + foam + " --brick 9 -q -o " + path("x.ply") + "'";
  std::string command = mpirun(2);
  command = command.substr(0, command.size() - std::string(DLAP_CLI).size()) + rank1_limited;
  const int status = std::system((command + " > /dev/null 2> " + path("err")).c_str());
  const std::string err = file_bytes(path("err"));
  EXPECT_NE(status, 0);
  EXPECT_NE(err.find("dlap: error: rank 1: "), std::string::npos) << err;
  EXPECT_NE(err.find("above the memory left"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(path("x.ply")));
  std::size_t left = 0;  // no scratch or temporary file of the run
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) left += entry.path().filename() != "err";
  EXPECT_EQ(left, 0u);
  // Other commands are not shared among ranks: refused, not run twice.
  const int surface = std::system((mpirun(2) + " surface " + torus + " -q -o " + path("s.ply") + " 2> " + path("err")).c_str());
  EXPECT_NE(surface, 0);
  EXPECT_NE(file_bytes(path("err")).find("under mpirun only dlap curvature"), std::string::npos) << file_bytes(path("err"));
}

// A job whose ranks cannot work together ends at once with a clear error (exit 2 or 3), never
// an internal error or a hang: a rank whose command line does not parse, a rank given another
// input, a rank stopped while the others wait for it; and a slab without surfels is no error.
TEST_F(CliSlabs, RanksThatDisagreeOrStopEndTheJobWithAClearError) {
  if (std::string(DLAP_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const std::string launcher = mpirun(2).substr(0, mpirun(2).size() - std::string(DLAP_CLI).size());
  auto on_rank_1 = [&](const std::string& rank_1, const std::string& others) {
    return "timeout 120 env " + launcher + "sh -c 'if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then " + rank_1 + "; else " + others + "; fi'";
  };
  auto exit_code = [](int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; };
  const std::string dlap = std::string(DLAP_CLI) + " curvature " + torus + " --brick 8 -q -o " + path("x.ply");

  int status = std::system((on_rank_1("exec " + dlap + " --no-such-flag", "exec " + dlap) + " > /dev/null 2> " + path("err")).c_str());
  EXPECT_TRUE(exit_code(status) == 2 || exit_code(status) == 3) << status << file_bytes(path("err"));
  EXPECT_NE(file_bytes(path("err")).find("rank 1: its command line does not parse"), std::string::npos) << file_bytes(path("err"));

  const std::string other = std::string(DLAP_CLI) + " curvature --shape sphere --h 0.04 --brick 8 -q -o " + path("x.ply");
  status = std::system((on_rank_1("exec " + other, "exec " + dlap) + " > /dev/null 2> " + path("err")).c_str());
  EXPECT_EQ(exit_code(status), 2) << file_bytes(path("err"));
  EXPECT_NE(file_bytes(path("err")).find("rank 1 was given another command line or sees other input files"), std::string::npos)
      << file_bytes(path("err"));

  // Rank 1 stopped two seconds in, while a job of a few seconds more runs.
  const std::string slow = std::string(DLAP_CLI) + " curvature --shape sphere --h 0.006 --estimator ii --brick 40 -q -o " + path("x.ply");
  const auto start = std::chrono::steady_clock::now();
  status = std::system((on_rank_1(slow + " & p=$!; sleep 2; kill -STOP $p; wait $p", "exec " + slow) + " > /dev/null 2> " +
                        path("err")).c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(exit_code(status), 3) << file_bytes(path("err"));
  EXPECT_NE(file_bytes(path("err")).find(") is stopped: the job cannot go on without it"), std::string::npos) << file_bytes(path("err"));
  EXPECT_LT(seconds, 100.0);
  EXPECT_FALSE(std::filesystem::exists(path("x.ply")));

  // A 16^3 image whose last slabs hold no surfel: the file of one process.
  const std::string ball = "curvature --input " + (std::filesystem::path(DLAP_DATA_DIR).parent_path() / "test" /
                                                   "fuzz_regressions" / "nrrd" / "ball_16.nrrd").string() + " --brick 2 -q -o ";
  ASSERT_EQ(std::system((std::string(DLAP_CLI) + " " + ball + path("one.ply")).c_str()), 0);
  ASSERT_EQ(std::system((mpirun(2) + " " + ball + path("two.ply") + " 2> " + path("err")).c_str()), 0) << file_bytes(path("err"));
  EXPECT_TRUE(file_bytes(path("one.ply")) == file_bytes(path("two.ply")));
}

}  // namespace
