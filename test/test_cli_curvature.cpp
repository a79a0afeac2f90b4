// Tests of `dlap curvature` (mean curvature on the command line) and `dlap study curvature` (E3).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;

using dlap_test::Result;
using dlap_test::run;

using dlap_test::json;

// #17's check on the command line: a ball of radius 10 digitized with 0.5 x 0.5 x 1 voxels,
// the estimators at their defaults, on the anisotropic lattice itself (no resampling). jet and
// rloc are further off per surfel, with cubes too (test_anisotropic_voxels).
// Local scales on the command line: the Goursat surface at h = 0.3125 (its necks' radius of
// curvature about 2.4, L = 11.5): icnc's balls follow ρ and its error against the analytic H
// falls (35 % → 26 %, doc/benchmarks.md); the ℓ distribution is reported; `--length-scale
// global` and lh keep one L; the PLY keeps Ĥ_II at each surfel's ball.
TEST(CliCurvature, TheDefaultIsIcncAtLocalScales) {
  // A torus of tube radius 8 voxels (R = 1, r = 0.4, h = 0.05): icnc at local scales is 5.1 % off
  // the analytic H, lh at its default t 34.7 % (doc/benchmarks.md, "Local scales").
  const std::string torus = "curvature --shape torus --h 0.05 -q";
  const nlohmann::json by_default = json(torus), lh = json(torus + " --estimator lh");
  EXPECT_EQ(by_default["estimator"], "icnc");
  EXPECT_GT(by_default["local_length_scales"]["reduced_surfels"].get<double>(), 0);
  EXPECT_LT(by_default["relative_mean_error"].get<double>(), 0.08);
  EXPECT_LT(by_default["relative_mean_error"].get<double>(), lh["relative_mean_error"].get<double>() / 3);
  EXPECT_EQ(json(torus + " --estimator icnc")["mean_error"], by_default["mean_error"]);
}

TEST(CliCurvature, LocalScalesFollowTheCurvatureRadius) {
  const std::string goursat = "curvature --shape goursat --h 0.3125 ";
  const nlohmann::json local = json(goursat + "--estimator icnc");
  const nlohmann::json one = json(goursat + "--estimator icnc --length-scale global");
  ASSERT_TRUE(local.contains("local_length_scales"));
  const nlohmann::json& ell = local["local_length_scales"];
  const double L = local["length_scale"].get<double>(), h = 0.3125;
  EXPECT_EQ(local["length_scale_rule"], "auto");
  EXPECT_EQ(one["length_scale_rule"], "global");
  EXPECT_EQ(one["length_scale"].get<double>(), L);
  EXPECT_FALSE(one.contains("local_length_scales"));
  EXPECT_LE(ell["largest"].get<double>(), L);
  EXPECT_LT(ell["least"].get<double>(), 0.5 * L);
  EXPECT_NEAR(ell["least_voxels"].get<double>() * h, ell["least"].get<double>(), 1e-12);
  EXPECT_GT(ell["reduced_surfels"].get<std::size_t>(), local["surfels"].get<std::size_t>() / 3);
  EXPECT_LT(local["least_radius"].get<double>(), local["radius"].get<double>());
  EXPECT_LT(local["relative_mean_error"].get<double>(), 0.85 * one["relative_mean_error"].get<double>());
  EXPECT_FALSE(json(goursat + "--estimator lh --kernel-coherence off").contains("local_length_scales"));
  const std::string dir = ::testing::TempDir();
  const nlohmann::json normals = json("normals --shape goursat --h 0.3125 -o " + dir + "/local_normals.ply");
  EXPECT_EQ(normals["local_length_scales"]["reduced_surfels"], ell["reduced_surfels"]);
  std::ifstream ply(dir + "/local_normals.ply", std::ios::binary);
  const std::string header((std::istreambuf_iterator<char>(ply)), std::istreambuf_iterator<char>());
  EXPECT_NE(header.find("property double ii_mean_curvature"), std::string::npos);
  // A tube of 2 voxels (torus r = 0.4 at h = 0.2): ℓ held at 2 grid steps, cnc's smallest ball
  // 2^(2/3) = 1.59 steps, both warned about.
  const nlohmann::json tube = json("curvature --shape torus --h 0.2 --estimator cnc");
  EXPECT_GT(tube["local_length_scales"]["at_smallest_surfels"].get<std::size_t>(), 0u);
  EXPECT_NEAR(tube["local_length_scales"]["least_voxels"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(tube["least_radius"].get<double>() / 0.2, std::cbrt(4.0), 1e-12);
  const std::string warnings = tube["warnings"].dump();
  EXPECT_NE(warnings.find("their local length is held at 2 grid steps"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("the smallest cnc radius (local scales)"), std::string::npos) << warnings;
}

TEST(CliCurvature, AnisotropicVoxelsOfAShape) {
  const std::string ball = "curvature --shape sphere --sphere-radius 10 --spacing 0.5,0.5,1 --estimator ";
  for (const char* e : {"lh", "ii", "cnc", "icnc"}) {
    const nlohmann::json j = json(ball + e);
    EXPECT_EQ(j["spacing"], nlohmann::json::array({0.5, 0.5, 1.0})) << e;
    EXPECT_EQ(j["h"], 1.0) << e;
    EXPECT_LT(j["relative_mean_error"].get<double>(), 0.05) << e;
  }
  const nlohmann::json normals = json("normals --shape sphere --sphere-radius 10 --spacing 0.5,0.5,1");
  EXPECT_NEAR(normals["area"].get<double>() / (400 * M_PI), 1.0, 0.03);
  std::string err;
  EXPECT_EQ(run("curvature --shape sphere --spacing 0.1,0.1,0 --json", &err).code, 2);
  EXPECT_NE(err.find("--spacing: a voxel size must be a positive finite number"), std::string::npos) << err;
  EXPECT_EQ(run("curvature --shape sphere --spacing 0.1 --h 0.1 --json", &err).code, 2);
  EXPECT_NE(err.find("--h and --spacing both give the voxel size"), std::string::npos) << err;
  EXPECT_EQ(run("study curvature --voxel-shape 1:2 --no-plot", &err).code, 2);
  EXPECT_NE(err.find("--voxel-shape: give A:B:C"), std::string::npos) << err;
}

TEST(CliCurvature, EveryEstimatorOnASphereOfRadiusTwo) {
  // H = 0.5 everywhere; h = 0.1 (II normals R = 2 h^(1/3)). Measured l∞ / mean: lh 0.086 / 0.027,
  // ii 0.20 / 0.074, jet 0.40 / 0.063, rloc 0.73 / 0.11, cnc 0.023 / 0.0042, icnc 0.020 / 0.0044.
  const std::string sphere = "curvature --shape sphere --sphere-radius 2 --h 0.1 --estimator ";
  for (const char* e : {"lh", "ii", "jet", "rloc", "cnc", "icnc"}) {
    auto j = json(sphere + e);
    for (const char* key : {"surfels", "seconds", "min", "max", "linf", "mean_error", "estimator", "h"})
      EXPECT_TRUE(j.contains(key)) << e << ": " << key;
    EXPECT_EQ(j["estimator"], e);
    // l∞ = max |H - 0.5| is reached at the smallest or the largest estimate: the summary's
    // min, max and linf describe the same values against the same truth.
    const double min = j["min"].get<double>(), max = j["max"].get<double>();
    EXPECT_NEAR(j["linf"].get<double>(), std::max(max - 0.5, 0.5 - min), 1e-12) << e;
    EXPECT_GT(j["mean_error"].get<double>(), 0.0) << e;
  }
  EXPECT_LT(json(sphere + "cnc")["mean_error"].get<double>(), 0.01);
  EXPECT_LT(json(sphere + "icnc")["mean_error"].get<double>(), 0.01);
  EXPECT_LT(json(sphere + "lh")["mean_error"].get<double>(), json(sphere + "ii")["mean_error"].get<double>());
  // --t replaces c L^(5/3) h^alpha. The default jet radius L^(2/3) h^(1/3) follows the radius
  // L = 2 (3V/A); the article's h^(1/3) (--length-scale article), for a unit sphere, is noisier.
  EXPECT_EQ(json(sphere + "lh --t 0.2")["t"].get<double>(), 0.2);
  const auto jet = json(sphere + "jet");
  EXPECT_NEAR(jet["length_scale"].get<double>(), 2.0, 0.04);
  EXPECT_LT(jet["mean_error"].get<double>(), json(sphere + "jet --length-scale article")["mean_error"].get<double>());
}

TEST(CliCurvature, VoxelImagesAndPlyOutput) {
  const fs::path dir = dlap_test::temp_dir("cli_curvature");
  const std::string out = (dir / "bunny.ply").string();
  auto j = json("curvature --input " DLAP_DATA_DIR "/bunny-32.vol --estimator cnc -o " + out);
  EXPECT_FALSE(j.contains("linf"));  // no truth for an image
  EXPECT_TRUE(j.contains("units"));
  EXPECT_GT(j["max"].get<double>(), j["min"].get<double>());
  EXPECT_EQ(j["h"].get<double>(), 1.0);  // voxel units by default
  std::ifstream ply(out, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(all.find("property double mean_curvature\n"), std::string::npos);
  // An implicit shape also gets the truth and the error.
  const std::string sphere = (dir / "sphere.ply").string();
  json("curvature --shape sphere --h 0.2 --estimator lh -o " + sphere);
  std::ifstream sp(sphere, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(sp)), {});
  for (const char* p : {"property double mean_curvature\n", "property double truth\n", "property double error\n"})
    EXPECT_NE(s.find(p), std::string::npos) << p;
  fs::remove_all(dir);
}

// lh's kernel coherence on the command line. A plate 5 voxels thick (|z| <= 0.1, h = 0.05: its
// faces at z = ±0.125, d = 0.25 apart; the large faces 83 % of its surfels) at the default t
// (σ = 4.9 voxels): the other face weighs w = e^(-d²/4t) = 0.59 of a face's own mass with the
// opposite normal, c = (1 - w) / (1 + w) = 0.26 at the faces' centres (less near the rims):
// flagged. A sphere of radius 2 at h = 0.1: c = 1 - 2t/r² = 0.78 everywhere: not flagged.
TEST(CliCurvature, LhReportsWhereItsKernelMixesFacingSheets) {
  const fs::path dir = dlap_test::temp_dir("cli_coherence");
  const std::string out = (dir / "plate.ply").string();
  const std::string plate = "curvature --estimator lh --formula 'max(abs(z)-0.1,max(abs(x),abs(y))-1)' --bbox -1.2,-1.2,-0.3,1.2,1.2,0.3 --h 0.05";
  const nlohmann::json j = json(plate + " -o " + out);
  EXPECT_TRUE(j["kernel_coherence_checked"].get<bool>());
  EXPECT_GT(j["incoherent_kernel_surfels"].get<double>(), 0.8 * j["surfels"].get<double>());
  const double w = std::exp(-0.25 * 0.25 / (4 * j["t"].get<double>()));
  EXPECT_LE(j["min_kernel_coherence"].get<double>(), (1 - w) / (1 + w) + 1e-3);
  const std::string warnings = j["warnings"].dump();
  EXPECT_NE(warnings.find("mixes facing sheets"), std::string::npos) << warnings;
  std::ifstream ply(out, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(all.find("property double kernel_coherence\n"), std::string::npos);
  const nlohmann::json off = json(plate + " --kernel-coherence off");
  EXPECT_FALSE(off["kernel_coherence_checked"].get<bool>());
  EXPECT_FALSE(off.contains("incoherent_kernel_surfels"));
  // Ĥ itself is the same (the normals ride in the same product as the coordinates).
  EXPECT_NEAR(off["min"].get<double>(), j["min"].get<double>(), 1e-12 * std::abs(j["min"].get<double>()));
  EXPECT_NEAR(off["max"].get<double>(), j["max"].get<double>(), 1e-12 * std::abs(j["max"].get<double>()));
  const nlohmann::json sphere = json("curvature --estimator lh --shape sphere --sphere-radius 2 --h 0.1");
  EXPECT_EQ(sphere["incoherent_kernel_surfels"].get<long long>(), 0);
  EXPECT_NEAR(sphere["min_kernel_coherence"].get<double>(), 1 - 2 * sphere["t"].get<double>() / 4, 0.02);
  std::string err;
  EXPECT_EQ(run("curvature --shape sphere --h 0.2 --estimator cnc --kernel-coherence on", &err).code, 2);
  EXPECT_NE(err.find("--kernel-coherence does not apply"), std::string::npos) << err;
  EXPECT_EQ(run("curvature --shape sphere --h 0.2 --estimator lh --kernel-coherence maybe", &err).code, 2);
  fs::remove_all(dir);
}

TEST(CliCurvature, BadRequestsAreRejected) {
  std::string err;
  EXPECT_EQ(run("curvature --shape sphere --h 0.2 --estimator nonsense", &err).code, 2);
  EXPECT_EQ(run("curvature --shape sphere --h 0.2 --estimator jet --radius 0", &err).code, 2);
  EXPECT_NE(err.find("--radius 0: expected a length"), std::string::npos) << err;
  EXPECT_EQ(run("curvature --shape sphere --h 0.2 --estimator lh --c -1", &err).code, 2);
  EXPECT_EQ(run("curvature --shape sphere --h 0.2 -o out.txt", &err).code, 2);
  EXPECT_NE(err.find("give a .ply file"), std::string::npos) << err;
  EXPECT_EQ(run("curvature --input " DLAP_DATA_DIR "/bunny-32.vol --normals true", &err).code, 2);
  EXPECT_EQ(run("curvature --shape sphere --h 0", &err).code, 2);
}

TEST(CliCurvature, CurvatureStudyWritesTablesAndRates) {
  const fs::path dir = dlap_test::temp_dir("cli_e3");
  auto j = json("study curvature --shapes goursat,sphere --estimators lh,ii,cnc --goursat-h 0.5,0.4,0.3 "
                      "--h-list 0.2,0.14,0.1 --picture-h 0.5 --no-plot --out " + dir.string());
  EXPECT_EQ(j["rows"], 18);  // 2 shapes x 3 h x 3 estimators
  ASSERT_EQ(j["gamma"].size(), 6u);
  for (const auto& g : j["gamma"])  // every estimator converges on both (measured γ 0.5 to 1.9)
    EXPECT_GT(g["gamma_mean"].get<double>(), 0.2) << g.dump();
  EXPECT_TRUE(fs::exists(dir / "e3.csv"));
  EXPECT_TRUE(fs::exists(dir / "gamma.csv"));
  EXPECT_TRUE(fs::exists(dir / "goursat_lh.ply"));
  std::string err;
  EXPECT_EQ(run("study curvature --shapes cube --out " + dir.string(), &err).code, 2);
  EXPECT_EQ(run("study curvature --estimators nonsense --out " + dir.string(), &err).code, 2);
  fs::remove_all(dir);
}

}  // namespace

// A ball of radius 16 inside a shell from 18 to 24 (voxels of side 1): across the gap of 2
// voxels the II ball of the default radius holds both sheets. The repair is reported in the
// summary, the warnings and the face properties; --normal-repair off gives the old normals.
TEST(CliCurvature, NormalRepairAcrossAThinGapIsReported) {
  const std::string r = "sqrt((x-0.173)^2+(y-0.311)^2+(z-0.237)^2)";
  const std::string shape = "--formula 'min(" + r + "-16,max(18-" + r + "," + r + "-24))' --bbox -25,-25,-25,25,25,25 --h 1";
  const nlohmann::json on = json("normals " + shape);
  const std::size_t repaired = on["normal_repairs"]["smaller_ball"];
  EXPECT_GT(repaired, on["surfels"].get<std::size_t>() / 10);
  EXPECT_EQ(on["normal_repairs"]["trivial_normal"], on["normal_fallbacks"]);
  EXPECT_EQ(on["normal_repairs"]["smallest_radius"], 1.5);
  bool warned = false;
  for (const auto& w : on["warnings"]) warned |= w.get<std::string>().find("came from smaller balls") != std::string::npos;
  EXPECT_TRUE(warned) << on.dump();
  const nlohmann::json off = json("normals " + shape + " --normal-repair off");
  EXPECT_EQ(off["normal_repairs"]["smaller_ball"], 0);
  EXPECT_EQ(off["normal_repairs"]["oriented_by_trivial"], 0);

  // dlap curvature writes which surfels were repaired, and with which ball.
  const std::string ply = testing::TempDir() + "gap_curvature.ply";
  const nlohmann::json cnc = json("curvature " + shape + " --estimator cnc --ascii -o " + ply);
  EXPECT_EQ(cnc["normal_repairs"]["smaller_ball"], repaired);
  std::ifstream in(ply);
  std::string line;
  std::vector<std::string> face_properties;
  std::size_t vertices = 0, faces = 0;
  bool in_faces = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string a, b, c;
    words >> a >> b >> c;
    if (a == "element") in_faces = b == "face", (in_faces ? faces : vertices) = std::stoul(c);
    if (a == "property" && in_faces && b != "list") face_properties.push_back(c);
  }
  const auto column = [&](const std::string& name) {
    return std::size_t(std::find(face_properties.begin(), face_properties.end(), name) - face_properties.begin());
  };
  ASSERT_LT(column("normal_repair"), face_properties.size());
  ASSERT_LT(column("normal_radius"), face_properties.size());
  for (std::size_t v = 0; v < vertices; ++v) std::getline(in, line);
  std::size_t ones = 0;
  const double R = cnc["ii_radius"];
  for (std::size_t f = 0; f < faces; ++f) {
    std::getline(in, line);
    std::istringstream words(line);
    std::size_t corners = 0;
    words >> corners;
    std::vector<double> values(corners + face_properties.size());
    for (double& v : values) words >> v;
    const double code = values[corners + column("normal_repair")], radius = values[corners + column("normal_radius")];
    ones += code == 1 ? 1 : 0;
    if (code == 0) {
      // The ball of the surfel's own ℓ = L 2^(-j/4): R (ℓ / L)^(2/3), j = 6 log2(R / radius) whole.
      const double j = 6 * std::log2(R / radius);
      EXPECT_NEAR(j, std::round(j), 1e-9) << radius;
      EXPECT_LE(radius, R);
    } else if (code == 1) {
      EXPECT_TRUE(radius >= 1.5 && radius < R) << radius;
    }
  }
  EXPECT_EQ(ones, repaired);
  std::remove(ply.c_str());
  // The flag belongs to the II normals.
  std::string err;
  EXPECT_EQ(run("curvature --shape sphere --normals trivial --normal-repair off --json", &err).code, 2);
  EXPECT_NE(err.find("--normal-repair does not apply here"), std::string::npos) << err;
}
