// Tests of `dlap spectrum` (eigenpairs of L_h and L_COT) and `dlap study spectrum` (E4).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <iterator>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;

using dlap_test::Result;
using dlap_test::run;

using dlap_test::json;

using dlap_test::temp_dir;

std::vector<double> eigenvalues(const nlohmann::json& j) { return j.value("eigenvalues", std::vector<double>{}); }

void expect_sphere_spectrum(const std::vector<double>& values, double tolerance1, double tolerance2, const std::string& what) {
  ASSERT_GE(values.size(), 9u) << what;
  EXPECT_LT(std::abs(values[0]), 1e-8) << what;
  for (std::size_t i = 1; i + 1 < values.size(); ++i) EXPECT_LE(std::abs(values[i]), std::abs(values[i + 1]) + 1e-9) << what;
  for (std::size_t i = 1; i <= 3; ++i) EXPECT_NEAR(values[i], -2.0, 2.0 * tolerance1) << what << " " << i;
  for (std::size_t i = 4; i <= 8; ++i) EXPECT_NEAR(values[i], -6.0, 6.0 * tolerance2) << what << " " << i;
}

TEST(CliSpectrum, JsonSummaryForTheThreeOperators) {
  // L_h at t = h (α = 1, c = 1) on the unit sphere at h = 0.1: 1902 surfels.
  std::string err;
  const Result lh_run = run("spectrum --shape sphere --h 0.1 --count 9 --alpha 1 --c 1 --json", &err);
  ASSERT_EQ(lh_run.code, 0) << err;
  const auto lh = nlohmann::json::parse(lh_run.out);
  for (const char* key : {"surfels", "seconds", "eigenvalues", "operator", "t", "mode", "restarts", "operations", "residual",
                          "sphere_eigenvalues", "area", "normals"})
    EXPECT_TRUE(lh.contains(key)) << key;
  EXPECT_EQ(lh["surfels"], 1902);
  EXPECT_EQ(lh["operator"], "lh");
  EXPECT_EQ(lh["mode"], "cholesky");
  EXPECT_DOUBLE_EQ(lh["t"].get<double>(), 0.1 * lh["length_scale"].get<double>());  // t = c L^(2-alpha) h^alpha
  EXPECT_TRUE(dlap_test::plausible_seconds(lh["seconds"].get<double>(), lh_run))
      << lh["seconds"] << " s reported, the process took " << lh_run.wall_seconds << " s";
  EXPECT_EQ(lh["sphere_eigenvalues"], (std::vector<double>{0, -2, -2, -2, -6, -6, -6, -6, -6}));
  EXPECT_EQ(eigenvalues(lh).size(), 9u);
  expect_sphere_spectrum(eigenvalues(lh), 0.05, 0.25, "lh");
  // The spelling of `dlap laplace`, --t-coefficient as a synonym of --c, and --t.
  EXPECT_DOUBLE_EQ(json("spectrum --shape sphere --h 0.1 --count 2 --t-coefficient 1 --alpha 1 --length-scale article")["t"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(json("spectrum --shape sphere --h 0.1 --count 2 --t 0.05")["t"].get<double>(), 0.05);
  // The truncated matrix gives the same eigenvalues.
  auto sparse = json("spectrum --shape sphere --h 0.1 --count 9 --alpha 1 --c 1 --evaluation sparse --mode cholesky");
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(eigenvalues(sparse)[i], eigenvalues(lh)[i], 1e-7);
  // L_COT on Γ^P (shift-invert) is close to exact already at h = 0.1; on Γ the staircase biases it.
  auto cot_p = json("spectrum --shape sphere --h 0.1 --count 9 --operator cot-p");
  EXPECT_EQ(cot_p["mode"], "shift-invert");
  EXPECT_GT(cot_p["shift"].get<double>(), 0.0);
  expect_sphere_spectrum(eigenvalues(cot_p), 0.01, 0.01, "cot-p");
  auto cot = json("spectrum --shape sphere --h 0.1 --count 9 --operator cot");
  expect_sphere_spectrum(eigenvalues(cot), 0.15, 0.15, "cot");
  EXPECT_NEAR(cot_p["area"].get<double>(), 4 * M_PI, 0.05);
}

// ASCII PLY: the face property `name` of every face.
std::vector<double> face_property(const fs::path& path, const std::string& name, std::vector<std::string>* names = nullptr) {
  std::ifstream ply(path);
  std::string line;
  std::size_t vertices = 0, faces = 0;
  std::vector<std::string> face_properties;
  bool in_faces = false;
  while (std::getline(ply, line) && line != "end_header") {
    std::istringstream s(line);
    std::string word, type, property;
    s >> word;
    if (word == "element") {
      s >> property;
      in_faces = property == "face";
      (in_faces ? s >> faces : s >> vertices);
    } else if (word == "property" && in_faces) {
      s >> type;
      if (type == "list") s >> type >> type;
      s >> property;
      face_properties.push_back(property);
    }
  }
  if (names) *names = face_properties;
  for (std::size_t i = 0; i < vertices; ++i) std::getline(ply, line);
  const std::size_t column = std::find(face_properties.begin(), face_properties.end(), name) - face_properties.begin();
  EXPECT_LT(column, face_properties.size()) << name;
  std::vector<double> values;
  for (std::size_t i = 0; i < faces && std::getline(ply, line); ++i) {
    std::istringstream s(line);
    std::size_t count;
    s >> count;
    for (std::size_t k = 0; k < count; ++k) s >> line;
    std::vector<double> v(face_properties.size() - 1);
    for (double& x : v) s >> x;
    if (column < face_properties.size()) values.push_back(v[column - 1]);
  }
  return values;
}

TEST(CliSpectrum, WritesTheEigenfunctionsAsFaceProperties) {
  const fs::path dir = temp_dir("cli_spectrum_ply");
  for (const std::string op : {"lh", "cot-p"}) {
    const fs::path out = dir / (op + ".ply");
    std::string err;
    const Result r = run("spectrum --shape sphere --h 0.2 --count 4 -q --ascii --operator " + op + " -o " + out.string(), &err);
    ASSERT_EQ(r.code, 0) << err;
    std::vector<std::string> names;
    const std::vector<double> phi0 = face_property(out, "phi0", &names);
    for (const char* name : {"phi1", "phi2", "phi3"}) EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    EXPECT_EQ(std::find(names.begin(), names.end(), "phi4"), names.end());
    ASSERT_FALSE(phi0.empty());
    // The first eigenfunction is constant, M-normalised: 1 / sqrt(area).
    const auto [lo, hi] = std::minmax_element(phi0.begin(), phi0.end());
    EXPECT_LT(*hi - *lo, 1e-6 * std::abs(*hi)) << op;
    EXPECT_NEAR(*hi, 1.0 / std::sqrt(4 * M_PI), 0.1 / std::sqrt(4 * M_PI)) << op;
    // The l = 1 eigenfunctions change sign.
    const std::vector<double> phi1 = face_property(out, "phi1");
    EXPECT_LT(*std::min_element(phi1.begin(), phi1.end()), 0.0);
    EXPECT_GT(*std::max_element(phi1.begin(), phi1.end()), 0.0);
  }
  // The eigenvalues travel in the PLY header, to the last digit of the JSON ones.
  {
    std::string err;
    const Result r = run("spectrum --shape sphere --h 0.2 --count 4 -q --json -o " + (dir / "values.ply").string(), &err);
    ASSERT_EQ(r.code, 0) << err;
    const auto values = nlohmann::json::parse(r.out)["eigenvalues"];
    std::ifstream ply(dir / "values.ply", std::ios::binary);
    std::string line, comment;
    while (std::getline(ply, line) && line != "end_header")
      if (line.rfind("comment", 0) == 0 && line.find("eigenvalues") != std::string::npos) comment = line;
    const std::string marker = "(1/length^2):";
    ASSERT_NE(comment.find(marker), std::string::npos) << comment;
    std::istringstream numbers(comment.substr(comment.find(marker) + marker.size()));
    std::vector<double> read{std::istream_iterator<double>(numbers), std::istream_iterator<double>()};
    ASSERT_EQ(read.size(), values.size()) << comment;
    for (std::size_t i = 0; i < read.size(); ++i) EXPECT_EQ(read[i], values[i].get<double>()) << i;
  }
  // Binary by default.
  ASSERT_EQ(run("spectrum --shape sphere --h 0.2 --count 2 -q -o " + (dir / "b.ply").string()).code, 0);
  std::ifstream binary(dir / "b.ply", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(binary)), {});
  EXPECT_NE(all.find("format binary_little_endian"), std::string::npos);
  EXPECT_NE(all.find("property double phi1"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CliSpectrum, Errors) {
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"spectrum --shape sphere --h 0.2 --count 0", "--count"},
      {"spectrum --shape sphere --h 0.2 --count 100000", "at most"},
      {"spectrum --shape sphere --h 0.2 --operator foo", "operator"},
      {"spectrum --shape sphere --h 0.2 --operator cot --t 0.1", "--operator lh only"},
      {"spectrum --shape sphere --h 0.2 --evaluation exact --mode shift-invert", "--evaluation sparse"},
      {"spectrum --shape sphere --h 0.2 --t -1", "--t -1: expected a length squared"},
      {"spectrum --shape sphere --h 0.2 --tolerance 0", "--tolerance"},
      {"spectrum --shape sphere --h 0.2 -o out.off", ".ply"},
      {"spectrum --input " DLAP_DATA_DIR "/bunny-32.vol --operator cot-p", "known surface"},
      {"spectrum --shape sphere --h 0.2 --count 8 --subspace 10", "must exceed"},  // 8 + 8 eigenpairs are computed
      {"spectrum --shape sphere --h 0.2 --count 4 --subspace 9 --max-restarts 1 --tolerance 1e-15", "did not converge"},
  };
  for (const Case& c : cases) {
    std::string err;
    const Result r = run(c.args, &err);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << "\n" << err;
  }
  // Memory for the surface (about 11 MiB besides the 16 in use at the start) but not for the
  // Krylov basis (52 MiB here): exit code 3.
  if (!dlap_test::tool_starts_small()) GTEST_SKIP() << "the tool starts above the 48 MiB limit of this case";
  ::setenv("DLAP_MEMORY_LIMIT", "48M", 1);
  std::string err;
  const Result r = run("spectrum --shape sphere --h 0.02 --count 8", &err);
  ::unsetenv("DLAP_MEMORY_LIMIT");
  EXPECT_EQ(r.code, 3) << err;
  EXPECT_NE(err.find("Krylov"), std::string::npos) << err;
}

TEST(CliSpectrum, StudyWritesTablesAndClusters) {
  const fs::path dir = temp_dir("cli_spectrum_study");
  auto j = json("study spectrum --h-list 0.2,0.1 --count 9 --no-plot -q --out " + dir.string());
  EXPECT_EQ(j["out"], dir.string());
  EXPECT_EQ(j["h"], 0.1);
  EXPECT_EQ(j["plotted"], false);
  // 2 steps x 5 operators (L_h for 3 schedules, L_COT on Γ and Γ^P) x 9 eigenvalues.
  EXPECT_EQ(j["rows"], 2 * 5 * 9);
  std::ifstream csv(dir / "e4.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("h,operator,schedule,t,index,l,eigenvalue,exact,rel_error,seconds,surfels", 0), 0u) << header;
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 90u);
  EXPECT_TRUE(fs::exists(dir / "clusters.csv"));
  // Geodesics: 2 steps x 3 meshes x (heat direct, heat intrinsic Delaunay, exact).
  std::ifstream geodesics(dir / "geodesics.csv");
  std::getline(geodesics, header);
  EXPECT_EQ(header.rfind("h,mesh,method,vertices,max_rel_error,mean_rel_error", 0), 0u) << header;
  lines = 0;
  for (std::string line; std::getline(geodesics, line);) ++lines;
  EXPECT_EQ(lines, 18u);
  const nlohmann::json table = nlohmann::json::parse(std::ifstream(dir / "e4.json"));
  EXPECT_EQ(table["experiment"], "E4");
  EXPECT_EQ(table["rows"].size(), 90u);
  // At h = 0.1, L_COT on Γ^P is within 1% for l = 1, 2; L_h at t = h shows the kernel's bias at l = 2.
  for (const auto& c : j["clusters"]) {
    if (c["operator"] == "cot-p") {
      EXPECT_LT(c["rel_error"].get<double>(), 0.01) << c.dump();
    }
    if (c["operator"] == "lh" && c["schedule"] == "t=h" && c["l"] == 2) {
      EXPECT_GT(c["rel_error"].get<double>(), 0.1) << c.dump();
      // The bias is the kernel's: the continuous operator's λ_2(t) is matched to 1%.
      EXPECT_LT(std::abs(c["mean"].get<double>() - c["kernel_eigenvalue"].get<double>()), 0.01 * 6.0) << c.dump();
    }
  }
  fs::remove_all(dir);
}

}  // namespace
