// Tests of the dlap command-line tool: JSON summaries, outputs and exit codes on bad input.
#include <gtest/gtest.h>

#include "cli_runner.h"
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

using dlap_test::json;
using dlap_test::Result;
using dlap_test::run;
using dlap_test::temp_dir;

TEST(Cli, SurfaceJsonOnTheDefaultSphere) {
  const Result r = run("surface --shape sphere --json");
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["surfels"], 1902);  // unit ball at h = 0.1
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["vertices"], 1904);
  EXPECT_NEAR(j["trivial_area"].get<double>(), 19.02, 1e-9);
  EXPECT_TRUE(dlap_test::plausible_seconds(j["seconds"].get<double>(), r))
      << j["seconds"] << " s reported, the process took " << r.wall_seconds << " s";
}

TEST(Cli, VersionIsTheProjectVersion) {
  // DLAP_VERSION_STRING comes from project(VERSION) in CMakeLists.txt, the one place it is written.
  const Result r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("dlap " DLAP_VERSION_STRING), std::string::npos) << r.out;
}

TEST(Cli, SurfaceOfShapesFormulaImageAndMesh) {
  EXPECT_EQ(json("surface --shape torus --h 0.05")["euler_characteristic"], 0);
  EXPECT_EQ(json("surface --shape ellipsoid --h 0.05")["euler_characteristic"], 2);
  EXPECT_EQ(json("surface --shape goursat --h 0.25")["components"], 1);
  // The formula of the unit sphere gives the same surface as the built-in sphere.
  EXPECT_EQ(json("surface --formula 'x^2+y^2+z^2-1' --h 0.1")["surfels"], 1902);
  EXPECT_EQ(json("surface --formula 'x^2+y^2+z^2-1' --bbox -1,-1,-1,1,1,1 --h 0.1")["surfels"], 1902);
  EXPECT_EQ(json("surface --input " DLAP_DATA_DIR "/bunny-64.vol")["h"], 1.0);  // voxel units by default
  EXPECT_EQ(json("surface --input " DLAP_DATA_DIR "/tref.off --h 0.5")["euler_characteristic"], 0);
}

TEST(Cli, SurfaceOfAVoxelBoxIsKnownExactly) {
  // A 3 x 4 x 5 box of voxels in a 7^3 DGtal .vol (version 2, raw bytes): its surface has
  // 2 (3*4 + 4*5 + 3*5) = 94 surfels whatever the axis order of the file (the grid is a cube),
  // and --h is the physical voxel size, so the trivial area is 94 h^2.
  const fs::path dir = temp_dir("cli_test");
  const int n = 7;
  std::string voxels(std::size_t(n * n * n), '\0');
  for (int z = 1; z < 6; ++z)
    for (int y = 2; y < 6; ++y)
      for (int x = 2; x < 5; ++x) voxels[std::size_t(x + n * (y + n * z))] = 1;
  const fs::path box = dir / "box.vol";
  std::ofstream(box, std::ios::binary) << "X: 7\nY: 7\nZ: 7\nVersion: 2\n.\n" << voxels;
  const Result r = run("surface --json --input " + box.string() + " --h 0.5");
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["surfels"], 94);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["h"], 0.5);
  EXPECT_DOUBLE_EQ(j["trivial_area"].get<double>(), 94 * 0.25);
  fs::remove_all(dir);
}

TEST(Cli, WritesPlyAndOffAtomically) {
  const fs::path dir = temp_dir("cli_test");
  const Result r = run("surface --shape sphere --h 0.2 -q -o " + (dir / "s.ply").string() + " --dual " + (dir / "g.off").string() +
                       " --dual-projected " + (dir / "gp.ply").string());
  ASSERT_EQ(r.code, 0);
  std::ifstream ply(dir / "s.ply", std::ios::binary);
  std::string header;
  std::getline(ply, header);
  EXPECT_EQ(header, "ply");
  std::string all((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(all.find("element face 486"), std::string::npos);
  EXPECT_NE(all.find("property char axis"), std::string::npos);
  std::ifstream off(dir / "g.off");
  std::string magic;
  std::size_t nv, nf;
  off >> magic >> nv >> nf;
  EXPECT_EQ(magic, "OFF");
  EXPECT_EQ(nv, 486u);  // one vertex of Γ per surfel
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  fs::remove_all(dir);
}

TEST(Cli, BadInputGivesAClearErrorAndExitCode) {
  const fs::path dir = temp_dir("cli_test");
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  {
    std::ofstream truncated(dir / "truncated.vol", std::ios::binary);
    truncated << "X: 10\nY: 10\nZ: 10\nVersion: 2\n.\n" << std::string(10, '\0');
  }
  {
    std::ofstream open_mesh(dir / "open.off");
    open_mesh << "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n";
  }
  const Case cases[] = {
      {"surface --shape sphere --h 0", 2, "--h must be a positive finite number"},
      {"surface --shape sphere --h -0.5", 2, "--h must be a positive finite number"},
      {"surface --shape sphere --h nan", 2, "--h must be a positive finite number"},
      {"surface --shape sphere --h 1e-6", 3, "memory"},
      {"surface --formula 'x+' --bbox -1,-1,-1,1,1,1", 2, "formula 'x+' does not parse"},
      {"surface --formula 'x^2+y^2+z^2+1' --bbox -1,-1,-1,1,1,1", 2, "the shape is empty in the given bounding box"},
      {"surface --input " + (dir / "missing.vol").string(), 2, "missing.vol"},
      {"surface --input " + (dir / "truncated.vol").string(), 2, "truncated.vol"},
      {"surface --input " + (dir / "open.off").string() + " --h 0.1", 2, "not closed"},
      {"surface --shape cube", 2, "--shape: cube not in {sphere,ellipsoid,torus,goursat}"},
      {"surface --shape sphere --sphere-radius -1", 2, "radius must be > 0"},
      {"surface --shape sphere --no-such-flag", 2, "not expected: --no-such-flag"},
      {"surface --shape sphere --h 0.2 -o " + (dir / "no_dir" / "x.ply").string(), 2, "x.ply"},
      {"surface --shape sphere --h 0.2 -o " + (dir / "x.stl").string(), 2, "x.stl"},
      {"", 2, "A subcommand is required"},
  };
  for (const Case& c : cases) {
    std::string err;
    const Result r = run(c.args, &err);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << err;
    ASSERT_FALSE(c.message.empty()) << c.args;  // find("") would always succeed
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << "\n" << err;
    EXPECT_EQ(err.find("internal error"), std::string::npos) << c.args << "\n" << err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.stl"));
  fs::remove_all(dir);
}

TEST(Cli, NoInputPrintsTheHelpInsteadOfComputingASphere) {
  for (const char* command : {"surface", "normals", "laplace", "curvature", "spectrum"}) {
    std::string err;
    const Result r = run(std::string(command) + " --h 0.2 --json", &err);
    EXPECT_EQ(r.code, 2) << command;
    EXPECT_NE(r.out.find("--input"), std::string::npos) << command << ": no help on stdout\n" << r.out;
    EXPECT_EQ(r.out.find("{\""), std::string::npos) << command << ": printed a JSON result\n" << r.out;
    EXPECT_NE(err.find("no input: give --input FILE"), std::string::npos) << command << "\n" << err;
  }
}

TEST(Cli, AFlagThatDoesNotApplyIsAnErrorNamingIt) {
  const fs::path dir = temp_dir("cli_test");
  const std::string bunny = "--input " DLAP_DATA_DIR "/bunny-32.vol";
  const std::string mesh = "--input " DLAP_DATA_DIR "/tref.off";
  const std::pair<std::string, std::string> cases[] = {
      {"curvature --shape sphere --h 0.2 --estimator ii --radius 0.5", "--radius does not apply"},
      {"curvature --shape sphere --h 0.2 --estimator lh --radius 0.5", "--radius does not apply"},
      {"curvature --shape sphere --h 0.2 --estimator cnc --c 0.5", "--c does not apply"},
      {"curvature --shape sphere --h 0.2 --estimator cnc --normals trivial --radius-k 3", "--radius-k does not apply"},
      {"laplace --shape sphere --h 0.2 --operator lh --r 0.3", "--r does not apply"},
      {"laplace --shape sphere --h 0.2 --operator cot --t 0.1", "--t does not apply"},
      {"laplace --shape sphere --h 0.2 --operator lh --area-weighted", "--area-weighted does not apply"},
      {"laplace --shape sphere --h 0.2 --tolerance 1e-6", "--tolerance does not apply"},
      {"laplace --shape sphere --h 0.2 --normals trivial --radius-k 3", "--radius-k does not apply"},
      {"normals --shape sphere --h 0.2 --estimator trivial --radius 0.5", "--radius does not apply"},
      {"normals --shape sphere --h 0.2 --estimator ii --neighbors 30", "--neighbors does not apply"},
      {"normals --shape sphere --h 0.2 --estimator jet --kernel dgtal", "--kernel does not apply"},
      {"spectrum --shape sphere --h 0.2 --operator cot --radius-k 3", "--radius-k does not apply"},
      {"spectrum --shape sphere --h 0.2 --evaluation exact --kernel-tolerance 1e-6", "--kernel-tolerance does not apply"},
      {"surface --shape torus --h 0.2 --sphere-radius 2", "--sphere-radius does not apply"},
      {"surface --shape sphere --h 0.2 --minor-radius 0.2", "--minor-radius does not apply"},
      {"surface --shape goursat --h 0.2 --center 1,0,0", "--center does not apply"},
      {"surface --shape sphere --h 0.2 --lower 10", "--lower does not apply"},
      {"surface " + mesh + " --upper 10", "--upper does not apply"},
      {"surface " + bunny + " --raw-type uint16", "--raw-type does not apply"},
      {"surface " + bunny + " --bbox -1,-1,-1,1,1,1", "--bbox does not apply"},
  };
  for (const auto& [args, message] : cases) {
    std::string err;
    const Result r = run(args + " -o " + (dir / "never.ply").string(), &err);
    EXPECT_EQ(r.code, 2) << args << "\n" << err;
    EXPECT_NE(err.find(message), std::string::npos) << args << "\n" << err;
  }
  EXPECT_FALSE(fs::exists(dir / "never.ply"));  // refused before any output
  fs::remove_all(dir);
}

TEST(Cli, ValuesAreNotWrittenToAFormatThatCannotHoldThem) {
  const fs::path dir = temp_dir("cli_test");
  for (const char* command : {"normals", "laplace", "curvature", "spectrum --count 2"}) {
    std::string err;
    const fs::path off = dir / "values.off";
    const Result r = run(std::string(command) + " --shape sphere --h 0.2 -q -o " + off.string(), &err);
    EXPECT_EQ(r.code, 2) << command << "\n" << err;
    EXPECT_NE(err.find("give a .ply file"), std::string::npos) << command << "\n" << err;
    EXPECT_FALSE(fs::exists(off)) << command;
  }
  // The surface alone (geometry) may be OFF.
  EXPECT_EQ(run("surface --shape sphere --h 0.2 -q -o " + (dir / "geometry.off").string()).code, 0);
  EXPECT_TRUE(fs::exists(dir / "geometry.off"));
  fs::remove_all(dir);
}

TEST(Cli, JsonKeepsTheProgressLinesOnlyQuietRemovesThem) {
  std::string err;
  const Result r = run("normals --shape sphere --h 0.2 --json", &err);
  ASSERT_EQ(r.code, 0) << err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["surfels"], 486);  // stdout holds the JSON object alone
  EXPECT_NE(err.find("[dlap "), std::string::npos) << err;
  EXPECT_EQ(run("normals --shape sphere --h 0.2 --json -q", &err).code, 0);
  EXPECT_EQ(err.find("[dlap "), std::string::npos) << err;
}

TEST(Cli, EverySummaryHasAWarningsListThatNamesDegenerateChoices) {
  auto warnings = [](const std::string& args) {
    std::string err;
    const Result r = run(args + " --json", &err);
    EXPECT_EQ(r.code, 0) << args << "\n" << err;
    std::string all;
    if (r.code != 0) return all;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j.contains("warnings") && j["warnings"].is_array()) << args;
    for (const auto& w : j["warnings"]) {
      all += w.get<std::string>() + "\n";
      EXPECT_NE(err.find("dlap: warning: " + w.get<std::string>()), std::string::npos) << "not on stderr: " << w;
    }
    return all;
  };
  EXPECT_EQ(warnings("surface --shape sphere --h 0.2"), "");
  // Two unit balls 4 apart: two components, said.
  EXPECT_NE(warnings("surface --formula 'min((x-2)^2+y^2+z^2-1,(x+2)^2+y^2+z^2-1)' --bbox -3.5,-1.5,-1.5,3.5,1.5,1.5 --h 0.2")
                .find("2 connected components"),
            std::string::npos);
  // In voxel units (h = 1): σ = √(2t) is 1 voxel at t = 0.5 (below 1.5: warned), 2 voxels at t = 2.
  const std::string bunny = "--input " DLAP_DATA_DIR "/bunny-32.vol";
  EXPECT_NE(warnings("laplace " + bunny + " --t 0.5").find("σ = √(2t) = 1 is 1 grid steps"), std::string::npos);
  EXPECT_EQ(warnings("laplace " + bunny + " --t 2").find("heat kernel"), std::string::npos);
  // The article's CNC ball of radius h^(1/3) = 1 voxel is below 2 voxels; radius 3 is not, nor
  // the default L^(2/3) h^(1/3) (L = 3V/A = 8.8 voxels: R = 4.3 voxels). At local scales the
  // ears' balls come down to that of ℓ = 2 voxels, 2^(2/3) = 1.59 voxels: warned, with the count.
  EXPECT_NE(warnings("curvature " + bunny + " --estimator cnc --length-scale article").find("the cnc radius 1 is 1 grid steps"),
            std::string::npos);
  const std::string local = warnings("curvature " + bunny + " --estimator cnc");
  EXPECT_EQ(local.find("the cnc radius"), std::string::npos);
  EXPECT_NE(local.find("the smallest cnc radius (local scales) 1.59 is 1.59 grid steps"), std::string::npos) << local;
  EXPECT_NE(local.find("their local length is held at 2 grid steps"), std::string::npos) << local;
  EXPECT_EQ(warnings("curvature " + bunny + " --estimator cnc --length-scale global").find("cnc radius"), std::string::npos);
  EXPECT_EQ(warnings("curvature " + bunny + " --estimator cnc --radius 3").find("cnc radius"), std::string::npos);
}

// One parameter model (scale_rules.h): L measured (auto), the article's (L = 1) or given, and
// lengths in the input's units or in voxels.
TEST(Cli, LengthsInPhysicalUnitsOrInVoxels) {
  auto json = [](const std::string& args) { return dlap_test::json(args + " -q"); };
  const std::string sphere = "curvature --shape sphere --h 0.1 --estimator lh ";  // lh: it reports t too
  const std::string sphere_by = "curvature --shape sphere --h 0.1 ";  // then --estimator E
  // auto: L = 3V/A of the unit ball, about 1; t = 0.3 L^(5/3) h^(1/3); II normals' R = 1.5 L^(2/3) h^(1/3).
  const auto automatic = json(sphere);
  const double L = automatic["length_scale"].get<double>();
  EXPECT_NEAR(L, 1.0, 0.05);
  EXPECT_EQ(automatic["length_scale_rule"], "auto");
  EXPECT_NEAR(automatic["t"].get<double>(), 0.3 * std::pow(L, 5.0 / 3) * std::cbrt(0.1), 1e-12);
  EXPECT_NEAR(automatic["ii_radius"].get<double>(), 1.5 * std::cbrt(L * L * 0.1), 1e-12);
  // article: L = 1, the article's t = c h^(1/3) and R = K h^(1/3).
  const auto article = json(sphere + "--length-scale article");
  EXPECT_EQ(article["length_scale"], 1.0);
  EXPECT_NEAR(article["t"].get<double>(), 0.3 * std::cbrt(0.1), 1e-15);
  EXPECT_NEAR(article["ii_radius"].get<double>(), 1.5 * std::cbrt(0.1), 1e-15);
  // The ii estimator's own ball: K = 2.
  EXPECT_NEAR(json(sphere_by + "--estimator ii --length-scale article")["radius"].get<double>(), 2 * std::cbrt(0.1), 1e-15);
  // Given, in voxels: L = 20 voxels = 2.
  EXPECT_NEAR(json(sphere + "--length-scale 20vox")["ii_radius"].get<double>(), 1.5 * std::cbrt(4 * 0.1), 1e-12);
  // Radii and times in voxels (h = 0.1): 3vox = 0.3, 16vox2 = 0.16.
  EXPECT_NEAR(json(sphere_by + "--estimator cnc --radius 3vox")["radius"].get<double>(), 0.3, 1e-15);
  EXPECT_NEAR(json(sphere + "--t 16vox2")["t"].get<double>(), 0.16, 1e-15);
  EXPECT_NEAR(json("laplace --shape sphere --h 0.1 --operator rloc --r 4vox")["r"].get<double>(), 0.4, 1e-15);
  EXPECT_NEAR(json("normals --shape sphere --h 0.1 --radius 5vox")["radius"].get<double>(), 0.5, 1e-15);
  // An image at voxel size 1 and 0.01: the same radii in voxels, H × 100.
  const std::string bunny = "curvature --input " DLAP_DATA_DIR "/bunny-32.vol --estimator cnc ";
  const auto voxels = json(bunny), scaled = json(bunny + "--h 0.01");
  EXPECT_NEAR(scaled["radius"].get<double>(), voxels["radius"].get<double>() / 100, 1e-12);
  EXPECT_NEAR(scaled["max"].get<double>(), voxels["max"].get<double>() * 100, 1e-9 * scaled["max"].get<double>());
  // Bad lengths: exit 2, naming the flag.
  for (const std::string bad : {"--radius 3voxels", "--radius -2", "--t 4vox", "--length-scale big", "--length-scale 0"}) {
    std::string err;
    EXPECT_EQ(run(sphere_by + "--estimator cnc " + bad, &err).code, 2) << bad;
    EXPECT_NE(err.find(bad.substr(0, bad.find(' '))), std::string::npos) << bad << ": " << err;
  }
}

TEST(Cli, NormalsJsonWithTruthAndOnAnImage) {
  const auto ii = json("normals --shape sphere --h 0.05");
  EXPECT_EQ(ii["surfels"], 7542);
  EXPECT_LT(std::abs(ii["area"].get<double>() / (4 * M_PI) - 1), 0.02);
  EXPECT_LT(ii["mean_angle_error"].get<double>(), 0.01);
  EXPECT_LT(ii["max_angle_error"].get<double>(), 0.03);
  const double L = ii["length_scale"].get<double>();  // 3V/A of the unit ball
  EXPECT_NEAR(L, 1.0, 0.02);
  EXPECT_NEAR(ii["radius"].get<double>(), 1.5 * std::cbrt(L * L * 0.05), 1e-12);  // the II normals' K = 1.5
  const auto trivial = json("normals --shape sphere --h 0.05 --estimator trivial");
  EXPECT_LT(std::abs(trivial["area"].get<double>() / (6 * M_PI) - 1), 0.02);
  EXPECT_GT(trivial["max_angle_error"].get<double>(), 0.5);
  EXPECT_LT(json("normals --shape sphere --h 0.05 --estimator true")["max_angle_error"].get<double>(), 1e-7);  // acos near 1
  for (const char* e : {"jet", "vcm"}) EXPECT_LT(json(std::string("normals --shape sphere --h 0.05 --estimator ") + e)["mean_angle_error"].get<double>(), 0.05) << e;
  const auto bunny = json("normals --input " DLAP_DATA_DIR "/bunny-64.vol --radius 3");
  EXPECT_FALSE(bunny.contains("mean_angle_error"));
  EXPECT_GT(bunny["area"].get<double>(), 0.0);
  EXPECT_LT(bunny["area"].get<double>(), bunny["surfels"].get<double>());
}

TEST(Cli, NormalsPlyAndErrors) {
  const fs::path dir = temp_dir("cli_test");
  const Result r = run("normals --shape sphere --h 0.1 -q -o " + (dir / "n.ply").string());
  ASSERT_EQ(r.code, 0);
  std::ifstream ply(dir / "n.ply", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(ply)), {});
  for (const char* property : {"property double nx", "property double mu", "property double ii_mean_curvature",
                               "property double angle_error"})
    EXPECT_NE(all.find(property), std::string::npos) << property;
  std::string err;
  EXPECT_EQ(run("normals --shape sphere --h 0.1 --radius 0.05", &err).code, 2);
  EXPECT_NE(err.find("smaller than the grid step"), std::string::npos) << err;
  EXPECT_EQ(run("normals --shape sphere --h 0.1 --radius 10", &err).code, 2);
  EXPECT_NE(err.find("larger than the shape"), std::string::npos) << err;
  EXPECT_EQ(run("normals --input " DLAP_DATA_DIR "/bunny-32.vol --estimator true", &err).code, 2);
  EXPECT_EQ(run("normals --shape sphere --estimator magic", &err).code, 2);
  fs::remove_all(dir);
}

TEST(Cli, HelpDocumentsTheSubcommands) {
  const Result top = run("--help");
  EXPECT_EQ(top.code, 0);
  EXPECT_NE(top.out.find("surface"), std::string::npos);
  EXPECT_NE(top.out.find("normals"), std::string::npos);
  const Result sub = run("surface --help");
  EXPECT_EQ(sub.code, 0);
  for (const char* flag : {"--shape", "--formula", "--bbox", "--input", "--h", "--json", "--output", "--adjacency"})
    EXPECT_NE(sub.out.find(flag), std::string::npos) << flag;
}

}  // namespace
