// Tests of `dlap laplace` (L_h on the command line) and `dlap study consistency` (E1).
#include <gtest/gtest.h>

#include "cli_runner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using dlap_test::Result;
using dlap_test::json;
using dlap_test::run;
using dlap_test::temp_dir;

/// The faces of an ASCII PLY written by dlap: the centroid of each face's vertices and the
/// face's scalar properties by name (the vertex index list comes first in each face line).
struct Ply_faces {
  std::vector<std::array<double, 3>> centroids;
  std::map<std::string, std::vector<double>> columns;
};

Ply_faces read_ascii_ply_faces(const fs::path& path) {
  std::ifstream ply(path);
  std::string line, element;
  std::size_t vertices = 0, faces = 0;
  std::vector<std::string> vertex_properties, face_properties;  // face: the scalars only
  while (std::getline(ply, line) && line != "end_header") {
    std::istringstream s(line);
    std::string word, type, name;
    s >> word;
    if (word == "element") {
      s >> element;
      (element == "face" ? s >> faces : s >> vertices);
    } else if (word == "property") {
      s >> type;
      if (type == "list") continue;
      s >> name;
      (element == "face" ? face_properties : vertex_properties).push_back(name);
    }
  }
  std::vector<std::array<double, 3>> points(vertices);
  for (auto& p : points) {
    std::getline(ply, line);
    std::istringstream s(line);
    for (const std::string& name : vertex_properties) {
      double value = 0;
      s >> value;
      if (name.size() == 1 && name[0] >= 'x' && name[0] <= 'z') p[std::size_t(name[0] - 'x')] = value;
    }
  }
  Ply_faces result;
  for (std::size_t i = 0; i < faces && std::getline(ply, line); ++i) {
    std::istringstream s(line);
    std::size_t count = 0;
    s >> count;
    std::array<double, 3> c{0, 0, 0};
    for (std::size_t k = 0; k < count; ++k) {
      std::size_t v = 0;
      s >> v;
      for (std::size_t a = 0; a < 3; ++a) c[a] += points.at(v)[a] / double(count);
    }
    result.centroids.push_back(c);
    for (const std::string& name : face_properties) {
      double value = 0;
      s >> value;
      result.columns[name].push_back(value);
    }
  }
  return result;
}

TEST(CliLaplace, JsonSummaryOnTheDefaultSphere) {
  std::string err;
  const Result r = run("laplace --shape sphere --h 0.1 --json", &err);
  ASSERT_EQ(r.code, 0) << err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"surfels", "t", "seconds", "method", "linf", "mean_error", "alpha", "c", "normals", "function",
                          "extension", "area", "h"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["surfels"], 1902);
  EXPECT_EQ(j["method"], "fast");
  EXPECT_EQ(j["normals"], "ii");
  EXPECT_EQ(j["function"], "z");
  EXPECT_EQ(j["extension"], "tube");
  // t = 0.3 L^(5/3) h^(1/3), L = 3V/A of the unit ball (about 1).
  const double L = j["length_scale"].get<double>();
  EXPECT_NEAR(L, 1.0, 0.02);
  EXPECT_NEAR(j["t"].get<double>(), 0.3 * std::pow(L, 5.0 / 3.0) * std::cbrt(0.1), 1e-15);
  EXPECT_TRUE(dlap_test::plausible_seconds(j["seconds"].get<double>(), r))
      << j["seconds"] << " s reported, the process took " << r.wall_seconds << " s";
  // --t replaces c h^alpha; --c and --alpha are used as given.
  EXPECT_EQ(json("laplace --shape sphere --h 0.1 --t 0.05")["t"].get<double>(), 0.05);
  EXPECT_NEAR(json("laplace --shape sphere --h 0.1 --c 1 --alpha 0.5")["t"].get<double>(), std::pow(L, 1.5) * std::sqrt(0.1), 1e-15);
}

TEST(CliLaplace, PlyColumnsAreTheFunctionTheTruthAndTheErrorOfTheSummary) {
  // Unit sphere, u = z, tube extension: f = z(ξ(c)) and the truth Δ_S z = -2 z(ξ(c)) at the
  // radial projection ξ(c) = c / |c| of each surfel centroid c (analytic); the summary's
  // linf, mean_error and truth_linf are those of the PLY's columns, and area is Σ μ.
  const fs::path dir = temp_dir("cli_laplace_columns");
  const fs::path out = dir / "z.ply";
  std::string err;
  const Result r = run("laplace --shape sphere --h 0.1 --normals true --function z --ascii --json -o " + out.string(), &err);
  ASSERT_EQ(r.code, 0) << err;
  const auto j = nlohmann::json::parse(r.out);
  const Ply_faces ply = read_ascii_ply_faces(out);
  ASSERT_EQ(ply.centroids.size(), j["surfels"].get<std::size_t>());
  for (const char* column : {"f", "lu", "truth", "error", "mu"}) ASSERT_EQ(ply.columns.count(column), 1u) << column;
  const std::vector<double>&f = ply.columns.at("f"), &lu = ply.columns.at("lu"), &truth = ply.columns.at("truth"),
                        &error = ply.columns.at("error"), &mu = ply.columns.at("mu");
  double linf = 0, error_sum = 0, truth_linf = 0, area = 0;
  for (std::size_t i = 0; i < ply.centroids.size(); ++i) {
    const auto& c = ply.centroids[i];
    const double z = c[2] / std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    EXPECT_NEAR(f[i], z, 1e-12) << i;
    EXPECT_NEAR(truth[i], -2 * z, 1e-9) << i;
    EXPECT_NEAR(error[i], std::abs(lu[i] - truth[i]), 1e-12) << i;
    linf = std::max(linf, error[i]);
    error_sum += error[i];
    truth_linf = std::max(truth_linf, std::abs(truth[i]));
    area += mu[i];
  }
  EXPECT_NEAR(j["linf"].get<double>(), linf, 1e-12);
  EXPECT_NEAR(j["mean_error"].get<double>(), error_sum / double(f.size()), 1e-12);
  EXPECT_NEAR(j["truth_linf"].get<double>(), truth_linf, 1e-12);
  EXPECT_NEAR(j["area"].get<double>(), area, 1e-9);
  fs::remove_all(dir);
}

TEST(CliLaplace, FunctionAndNormalsFlags) {
  // --function: max |Δ_S u| on the unit sphere is reached at the poles, where a surfel
  // centroid projects exactly: 2 for z, 4 for x^2 (Δ_S x^2 = 2 - 6 x^2), 2e for e^x
  // (Δ_S e^x = e^x (1 - x^2 - 2x)); a formula is the built-in function it spells.
  EXPECT_NEAR(json("laplace --shape sphere --h 0.1 --function z")["truth_linf"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(json("laplace --shape sphere --h 0.1 --function x2")["truth_linf"].get<double>(), 4.0, 1e-9);
  const auto ex = json("laplace --shape sphere --h 0.1 --function ex");
  EXPECT_NEAR(ex["truth_linf"].get<double>(), 2 * std::exp(1.0), 1e-9);
  EXPECT_NEAR(json("laplace --shape sphere --h 0.1 --function 'exp(x)'")["linf"].get<double>(), ex["linf"].get<double>(), 1e-12);
  // --normals: trivial normals give μ = h^2 exactly; true ones a Σ μ closer to the area 4π.
  const auto trivial = json("laplace --shape sphere --h 0.1 --normals trivial");
  EXPECT_EQ(trivial["normals"], "trivial");
  EXPECT_NEAR(trivial["area"].get<double>(), trivial["surfels"].get<double>() * 0.01, 1e-9);
  const auto exact = json("laplace --shape sphere --h 0.1 --normals true");
  EXPECT_EQ(exact["normals"], "true");
  EXPECT_LT(std::abs(exact["area"].get<double>() - 4 * M_PI), std::abs(trivial["area"].get<double>() - 4 * M_PI));
  // The operator the flags select converges (theory: α = 1/3 lies in the convergence range of
  // METHOD §2, with true normals): halving h reduces the error. The rates are test_convergence's.
  EXPECT_LT(json("laplace --shape sphere --h 0.05 --normals true")["linf"].get<double>(), exact["linf"].get<double>());
}

TEST(CliLaplace, TheThreeMethodsAgree) {
  const fs::path dir = temp_dir("cli_laplace_methods");
  auto lh = [&](const std::string& method) {
    const fs::path out = dir / (method + ".ply");
    const Result r = run("laplace --shape sphere --h 0.1 --function ex -q --ascii --method " + method + " -o " + out.string());
    EXPECT_EQ(r.code, 0) << method;
    const std::vector<double> values = read_ascii_ply_faces(out).columns["lu"];
    EXPECT_EQ(values.size(), 1902u);
    return values;
  };
  const auto fast = lh("fast"), dense = lh("dense"), sparse = lh("sparse");
  ASSERT_EQ(fast.size(), dense.size());
  ASSERT_EQ(fast.size(), sparse.size());
  double dense_gap = 0, sparse_gap = 0;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    dense_gap = std::max(dense_gap, std::abs(fast[i] - dense[i]));
    sparse_gap = std::max(sparse_gap, std::abs(fast[i] - sparse[i]));
  }
  EXPECT_LT(dense_gap, 1e-10);
  EXPECT_LT(sparse_gap, 1e-8);
  // The JSON errors agree as well.
  auto jf = json("laplace --shape sphere --h 0.1 --method fast"), jd = json("laplace --shape sphere --h 0.1 --method dense");
  EXPECT_NEAR(jf["linf"].get<double>(), jd["linf"].get<double>(), 1e-10);
  auto js = json("laplace --shape sphere --h 0.1 --method sparse --tolerance 1e-6");
  EXPECT_GT(js["nonzeros"].get<double>(), 0);
  EXPECT_NEAR(js["cutoff"].get<double>(), std::sqrt(4 * js["t"].get<double>() * std::log(1e6)), 1e-12);
  EXPECT_NEAR(js["linf"].get<double>(), jf["linf"].get<double>(), 1e-4);
  fs::remove_all(dir);
}

// --convolution picks the full lattice or the band (the same values to round-off); the summary
// says which ran and whether the cost model chose it.
TEST(CliLaplace, ConvolutionFlagAndItsReport) {
  const fs::path dir = temp_dir("cli_laplace_convolution");
  const std::string base = "laplace --shape sphere --h 0.05 --t 0.003 --function ex -q --ascii";
  auto lh = [&](const std::string& convolution) {
    const fs::path out = dir / (convolution + ".ply");
    EXPECT_EQ(run(base + " --convolution " + convolution + " -o " + out.string()).code, 0) << convolution;
    return read_ascii_ply_faces(out).columns["lu"];
  };
  const auto full = lh("full-lattice"), banded = lh("banded");
  ASSERT_EQ(full.size(), banded.size());
  ASSERT_GT(full.size(), 7000u);
  double gap = 0, largest = 0;
  for (std::size_t i = 0; i < full.size(); ++i)
    gap = std::max(gap, std::abs(full[i] - banded[i])), largest = std::max(largest, std::abs(full[i]));
  EXPECT_LE(gap, 1e-12 * largest);  // ASCII PLY keeps 17 digits
  const auto automatic = json(base);
  EXPECT_EQ(automatic["convolution"], "banded");  // reach 0.45 on a box of side 2
  EXPECT_EQ(automatic["convolution_chosen_by"], "cost model");
  EXPECT_NEAR(automatic["convolution_reach"].get<double>(), std::sqrt(4 * 0.003 * std::log(1e16)), 1e-12);
  EXPECT_LT(automatic["convolution_estimated_seconds_banded"].get<double>(),
            automatic["convolution_estimated_seconds_full_lattice"].get<double>());
  const auto asked = json(base + " --convolution full-lattice");
  EXPECT_EQ(asked["convolution"], "full_lattice");
  EXPECT_EQ(asked["convolution_chosen_by"], "asked");
  // Refused where it does not apply, and for an unknown value.
  for (const char* bad : {"laplace --shape sphere --h 0.2 --convolution fft", "laplace --shape sphere --h 0.2 --method dense --convolution banded",
                          "laplace --shape sphere --h 0.2 --operator cot --convolution banded",
                          "curvature --shape sphere --h 0.2 --estimator cnc --convolution banded",
                          "spectrum --shape sphere --h 0.2 --evaluation sparse --convolution banded"}) {
    std::string err;
    EXPECT_EQ(run(bad, &err).code, 2) << bad << "\n" << err;
    EXPECT_NE(err.find("--convolution"), std::string::npos) << bad << "\n" << err;
  }
  fs::remove_all(dir);
}

TEST(CliLaplace, PlyFaceProperties) {
  const fs::path dir = temp_dir("cli_laplace_ply");
  ASSERT_EQ(run("laplace --shape sphere --h 0.2 -q -o " + (dir / "l.ply").string()).code, 0);
  std::ifstream ply(dir / "l.ply", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(all.find("element face 486"), std::string::npos);
  for (const char* property : {"property double f", "property double lu", "property double truth",
                               "property double error", "property double mu"})
    EXPECT_NE(all.find(std::string(property) + "\n"), std::string::npos) << property;
  // An image has no truth: no truth or error properties, and no linf.
  ASSERT_EQ(run("laplace --input " DLAP_DATA_DIR "/bunny-32.vol --radius-k 3 -q -o " + (dir / "b.ply").string()).code, 0);
  std::ifstream bunny(dir / "b.ply", std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(bunny)), {});
  EXPECT_NE(b.find("property double lu\n"), std::string::npos);
  EXPECT_EQ(b.find("property double truth\n"), std::string::npos);
  auto j = json("laplace --input " DLAP_DATA_DIR "/bunny-32.vol --radius-k 3");
  EXPECT_EQ(j["extension"], "ambient");
  EXPECT_FALSE(j.contains("linf"));
  EXPECT_GT(j["surfels"].get<int>(), 0);
  fs::remove_all(dir);
}

TEST(CliLaplace, BadParametersExitWithCode2) {
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"laplace --shape sphere --t -1", "--t -1: expected a length squared"},
      {"laplace --shape sphere --t 0", "--t 0: expected a length squared"},
      {"laplace --shape sphere --t 2vox", "--t 2vox: expected a length squared"},
      {"laplace --shape sphere --alpha 0", "alpha of t = c L^(2-alpha) h^alpha must be a positive finite number"},
      {"laplace --shape sphere --alpha -0.5", "alpha of t = c L^(2-alpha) h^alpha must be a positive finite number"},
      {"laplace --shape sphere --c 0", "the coefficient c of t = c L^(2-alpha) h^alpha must be a positive finite number"},
      {"laplace --shape sphere --length-scale -1", "--length-scale -1: expected a length"},
      {"laplace --shape sphere --t 0.1 --alpha 0.5", "--alpha excludes --t"},
      {"laplace --shape sphere --function nosuchfunction", "not a built-in function (x y z x2 y2 z2 ex ey ez) nor a formula"},
      {"laplace --shape sphere --function 'x+'", "formula 'x+' does not parse"},
      {"laplace --shape sphere --method magic", "--method: magic not in {fast,dense,sparse,cut}"},
      {"laplace --shape sphere --method cut --cut-sigmas 0", "the Gaussian's cut (in σ) must be a positive finite number"},
      {"laplace --shape sphere --cut-sigmas 3", "--cut-sigmas does not apply here: they set lh --method cut"},
      {"laplace --shape sphere --method cut --cut-normalisation area", "--cut-normalisation: area not in {none,mass,moment}"},
      {"laplace --shape sphere --method sparse --tolerance 2", "tolerance"},
      {"laplace --shape sphere --normals magic", "--normals: magic not in {ii,true,trivial}"},
      {"laplace --input " DLAP_DATA_DIR "/bunny-32.vol --normals true", "--normals true"},
      {"laplace --input " DLAP_DATA_DIR "/bunny-32.vol --extension tube", "--extension tube"},
      {"laplace --shape sphere --h 0.1 --radius-k 0.1", "is smaller than the grid step h"},
      {"laplace --shape sphere --h 0.1 -o /tmp/x.stl", "x.stl"},
      {"study", "A subcommand is required"},
      {"study consistency --h-list 0,0.1", "--h-list"},
  };
  for (const Case& c : cases) {
    std::string err;
    const Result r = run(c.args, &err);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << err;
    ASSERT_FALSE(c.message.empty()) << c.args;  // find("") would always succeed
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << "\n" << err;
    EXPECT_EQ(err.find("internal error"), std::string::npos) << c.args << "\n" << err;
  }
}

TEST(CliStudy, ConsistencyWritesTheTables) {
  const fs::path dir = temp_dir("cli_laplace_e1");
  std::string err;
  const Result r = run("study consistency --h-list 0.1,0.07 --out " + dir.string(), &err);
  ASSERT_EQ(r.code, 0) << err;
  EXPECT_NE(r.out.find("gamma_linf"), std::string::npos) << r.out;
  // 2 steps x 5 alphas x 2 coefficients x 3 functions, II normals.
  std::ifstream csv(dir / "e1.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "normals,h,surfels,alpha,c,t,u,linf,mean_error,seconds");
  std::set<std::string> keys;
  std::size_t lines = 0;
  while (std::getline(csv, line)) {
    ++lines;
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string field; std::getline(s, field, ',');) fields.push_back(field);
    ASSERT_EQ(fields.size(), 10u) << line;
    EXPECT_EQ(fields[0], "ii");
    EXPECT_TRUE(fields[1] == "0.1" || fields[1] == "0.07") << line;
    if (fields[1] == "0.1") {
      EXPECT_EQ(fields[2], "1902");
    }
    const double alpha = std::stod(fields[3]), c = std::stod(fields[4]), h = std::stod(fields[1]);
    EXPECT_NEAR(std::stod(fields[5]), c * std::pow(h, alpha), 1e-9 * c) << line;
    EXPECT_TRUE(fields[6] == "z" || fields[6] == "x2" || fields[6] == "ex") << line;
    EXPECT_GT(std::stod(fields[7]), 0.0);
    EXPECT_LE(std::stod(fields[8]), std::stod(fields[7]));
    keys.insert(fields[1] + "/" + fields[3] + "/" + fields[4] + "/" + fields[6]);
  }
  EXPECT_EQ(lines, 60u);
  EXPECT_EQ(keys.size(), 60u);
  const auto j = nlohmann::json::parse(std::ifstream(dir / "e1.json"));
  EXPECT_EQ(j["rows"].size(), 60u);
  EXPECT_EQ(j["gamma"].size(), 30u);
  std::ifstream gamma(dir / "gamma.csv");
  std::getline(gamma, header);
  EXPECT_EQ(header.rfind("normals,u,alpha,c,gamma_linf,gamma_mean", 0), 0u) << header;
  std::size_t fits = 0;
  while (std::getline(gamma, line)) ++fits;
  EXPECT_EQ(fits, 30u);
  // The plots exist when matplotlib is there; otherwise the study says it skipped them.
  if (::access("/usr/bin/python3", X_OK) == 0 && std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
    EXPECT_TRUE(fs::exists(dir / "e1_ii_c0.1.png")) << err;
    EXPECT_TRUE(fs::exists(dir / "e1_ii_c1.png")) << err;
  } else {
    EXPECT_NE(err.find("plot skipped"), std::string::npos) << err;
  }
  // --no-plot and --json.
  const Result quiet = run("study consistency --h-list 0.1,0.07 --normals true --no-plot --json --out " + dir.string());
  ASSERT_EQ(quiet.code, 0);
  const auto summary = nlohmann::json::parse(quiet.out);
  EXPECT_EQ(summary["rows"], 60);
  EXPECT_EQ(summary["plotted"], false);
  EXPECT_EQ(summary["gamma"].size(), 30u);
  fs::remove_all(dir);
}

TEST(CliStudy, MissingMatplotlibSkipsThePlot) {
  // A plotting script that fails like plot_e1.py without matplotlib: the tables are still written.
  const fs::path dir = temp_dir("cli_laplace_noplot");
  {
    std::ofstream script(dir / "fail.py");
    script << "import sys\nsys.stderr.write('plot_e1.py: error: matplotlib is not available\\n')\nsys.exit(3)\n";
  }
  std::string err;
  const Result r = run("study consistency --h-list 0.2,0.15 --plot-script " + (dir / "fail.py").string() + " --out " +
                           (dir / "out").string(),
                       &err);
  EXPECT_EQ(r.code, 0) << err;
  EXPECT_TRUE(fs::exists(dir / "out" / "e1.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "gamma.csv"));
  EXPECT_NE(err.find("plot skipped"), std::string::npos) << err;
  EXPECT_NE(r.out.find("plots: skipped"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

}  // namespace
