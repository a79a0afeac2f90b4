// Tests of `dlap laplace` (L_h on the command line) and `dlap study consistency` (E1).
#include <gtest/gtest.h>

#include "cli_runner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using dlap_test::Result;
using dlap_test::run;

nlohmann::json json(const std::string& args) {
  std::string err;
  const Result r = run(args + " --json", &err);
  EXPECT_EQ(r.code, 0) << args << "\n" << err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dlap_cli_laplace_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(CliLaplace, JsonSummaryOnTheDefaultSphere) {
  auto j = json("laplace --h 0.1");
  for (const char* key : {"surfels", "t", "seconds", "method", "linf", "mean_error", "alpha", "c", "normals", "function",
                          "extension", "area", "h"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["surfels"], 1902);
  EXPECT_EQ(j["method"], "fast");
  EXPECT_EQ(j["normals"], "ii");
  EXPECT_EQ(j["function"], "z");
  EXPECT_EQ(j["extension"], "tube");
  EXPECT_NEAR(j["t"].get<double>(), 0.1 * std::cbrt(0.1), 1e-15);
  EXPECT_GE(j["seconds"].get<double>(), 0.0);
  EXPECT_LE(j["mean_error"].get<double>(), j["linf"].get<double>());
  // --t replaces c h^alpha; --c and --alpha are used as given.
  EXPECT_EQ(json("laplace --h 0.1 --t 0.05")["t"].get<double>(), 0.05);
  EXPECT_NEAR(json("laplace --h 0.1 --c 1 --alpha 0.5")["t"].get<double>(), std::sqrt(0.1), 1e-15);
}

TEST(CliLaplace, ConvergesOnTheUnitSphereWithTrueNormals) {
  // h = 0.05, t = 0.1 h^(1/3) ≈ 0.037: L_h z ≈ -2z, to about 2 h |z| (the centroids lie up to
  // h/2 off the sphere, see doc/e1.md): measured l∞ 0.106 of max |Δ_S z| = 2.
  auto j = json("laplace --h 0.05 --normals true --function z");
  EXPECT_EQ(j["surfels"], 7542);
  EXPECT_EQ(j["truth_linf"].get<double>(), 2.0);
  EXPECT_LT(j["linf"].get<double>(), 0.12);
  EXPECT_LT(j["mean_error"].get<double>(), 0.03);
  // Finer is better (α = 1/3 lies in the convergence range).
  EXPECT_LT(json("laplace --h 0.025 --normals true --function z")["linf"].get<double>(), j["linf"].get<double>());
  // II normals also converge; trivial normals overestimate the area (Σ μ -> 6π) and do not.
  auto ii = json("laplace --h 0.05 --function z");
  EXPECT_LT(ii["linf"].get<double>(), 0.2);
  auto trivial = json("laplace --h 0.05 --normals trivial --function z");
  EXPECT_GT(trivial["linf"].get<double>(), ii["linf"].get<double>());
  // The other functions of E1 (with the O(t) kernel bias of their l = 2 parts: about 8t for x^2;
  // measured 0.48 and 0.63 of max |Δ_S u| = 4 and 5.4) and a formula.
  EXPECT_LT(json("laplace --h 0.05 --normals true --function x2")["linf"].get<double>(), 0.55);
  EXPECT_LT(json("laplace --h 0.05 --normals true --function ex")["linf"].get<double>(), 0.7);
  EXPECT_LT(std::abs(json("laplace --h 0.05 --normals true --function 'exp(x)'")["linf"].get<double>() -
                     json("laplace --h 0.05 --normals true --function ex")["linf"].get<double>()),
            1e-6);
}

TEST(CliLaplace, TheThreeMethodsAgree) {
  const fs::path dir = temp_dir("methods");
  auto lh = [&](const std::string& method) {
    const fs::path out = dir / (method + ".ply");
    const Result r = run("laplace --h 0.1 --function ex -q --ascii --method " + method + " -o " + out.string());
    EXPECT_EQ(r.code, 0) << method;
    // ASCII PLY: read the header's face properties, then the face lines.
    std::ifstream ply(out);
    std::string line;
    std::size_t vertices = 0, faces = 0;
    std::vector<std::string> face_properties;
    bool in_faces = false;
    while (std::getline(ply, line) && line != "end_header") {
      std::istringstream s(line);
      std::string word, type, name;
      s >> word;
      if (word == "element") {
        s >> name;
        in_faces = name == "face";
        (in_faces ? s >> faces : s >> vertices);
      } else if (word == "property" && in_faces) {
        s >> type;
        if (type == "list") s >> type >> type;
        s >> name;
        face_properties.push_back(name);
      }
    }
    for (std::size_t i = 0; i < vertices; ++i) std::getline(ply, line);
    const std::size_t column = std::find(face_properties.begin(), face_properties.end(), "lu") - face_properties.begin();
    EXPECT_LT(column, face_properties.size());
    std::vector<double> values;
    for (std::size_t i = 0; i < faces && std::getline(ply, line); ++i) {
      std::istringstream s(line);
      std::size_t count;
      s >> count;
      for (std::size_t k = 0; k < count; ++k) s >> line;  // the vertex indices
      std::vector<double> v(face_properties.size() - 1);
      for (double& x : v) s >> x;
      values.push_back(v[column - 1]);  // the first face property is the vertex list
    }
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
  auto jf = json("laplace --h 0.1 --method fast"), jd = json("laplace --h 0.1 --method dense");
  EXPECT_NEAR(jf["linf"].get<double>(), jd["linf"].get<double>(), 1e-10);
  auto js = json("laplace --h 0.1 --method sparse --tolerance 1e-6");
  EXPECT_GT(js["nonzeros"].get<double>(), 0);
  EXPECT_NEAR(js["cutoff"].get<double>(), std::sqrt(4 * js["t"].get<double>() * std::log(1e6)), 1e-12);
  EXPECT_NEAR(js["linf"].get<double>(), jf["linf"].get<double>(), 1e-4);
  fs::remove_all(dir);
}

TEST(CliLaplace, PlyFaceProperties) {
  const fs::path dir = temp_dir("ply");
  ASSERT_EQ(run("laplace --h 0.2 -q -o " + (dir / "l.ply").string()).code, 0);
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
      {"laplace --t -1", "t"},
      {"laplace --t 0", "t"},
      {"laplace --alpha 0", "alpha"},
      {"laplace --alpha -0.5", "alpha"},
      {"laplace --c 0", "c"},
      {"laplace --t 0.1 --alpha 0.5", ""},
      {"laplace --function nosuchfunction", ""},
      {"laplace --function 'x+'", ""},
      {"laplace --method magic", ""},
      {"laplace --method sparse --tolerance 2", "tolerance"},
      {"laplace --normals magic", ""},
      {"laplace --input " DLAP_DATA_DIR "/bunny-32.vol --normals true", "--normals true"},
      {"laplace --input " DLAP_DATA_DIR "/bunny-32.vol --extension tube", "--extension tube"},
      {"laplace --h 0.1 --radius-k 0.1", ""},
      {"laplace --h 0.1 -o /tmp/x.stl", "x.stl"},
      {"study", ""},
      {"study consistency --h-list 0,0.1", "--h-list"},
  };
  for (const Case& c : cases) {
    std::string err;
    const Result r = run(c.args, &err);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << "\n" << err;
    EXPECT_EQ(err.find("internal error"), std::string::npos) << c.args << "\n" << err;
  }
}

TEST(CliStudy, ConsistencyWritesTheTables) {
  const fs::path dir = temp_dir("e1");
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
  const fs::path dir = temp_dir("noplot");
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
