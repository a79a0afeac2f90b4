// Tests of `dlap laplace --operator` (the operators of METHOD §6 on the command line) and
// `dlap study comparison` (E2).
#include <gtest/gtest.h>

#include <cmath>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;

using dlap_test::Result;
using dlap_test::run;

using dlap_test::json;

TEST(CliOperators, EveryOperatorReportsTheSameKeys) {
  for (const char* op : {"lh", "combi", "dec", "cot", "cot-p", "mesh", "mesh-p"}) {
    auto j = json(std::string("laplace --shape sphere --h 0.2 --operator ") + op);
    for (const char* key : {"surfels", "seconds", "linf", "mean_error", "truth_linf", "operator", "sites", "h"})
      EXPECT_TRUE(j.contains(key)) << op << ": " << key;
    EXPECT_EQ(j["operator"], op);
    EXPECT_EQ(j["sites"], "surfels");
    EXPECT_EQ(j["surfels"], 486);
  }
}

// lh --method cut: the cut Gaussian (laplace.md). At 4σ renormalised by the kept second moment
// it is within 1 % of the exact L_h's error on z (cut_gaussian.md: equal to two digits); at 2σ
// and not renormalised it tends to q(2) Δ = 0.594 Δ, so its error on z is about 0.406 |Δ z|.
TEST(CliOperators, CutGaussianReportsItsCutAndMatchesTheExactOperatorWhenRenormalised) {
  const std::string base = "laplace --shape sphere --h 0.05 --length-scale article --c 0.1";
  const auto exact = json(base);
  const auto cut = json(base + " --method cut --cut-sigmas 4 --cut-normalisation moment");
  EXPECT_EQ(cut["method"], "cut");
  EXPECT_EQ(cut["cut_sigmas"], 4.0);
  EXPECT_EQ(cut["cut_normalisation"], "moment");
  EXPECT_NEAR(cut["cut_factor"].get<double>(), 1.0 / (1.0 - 9.0 * std::exp(-8.0)), 1e-12);
  EXPECT_NEAR(cut["cutoff"].get<double>(), 4.0 * std::sqrt(2.0 * exact["t"].get<double>()), 1e-12);
  EXPECT_NEAR(cut["mean_error"].get<double>(), exact["mean_error"].get<double>(), 0.01 * exact["mean_error"].get<double>());
  const auto plain = json(base + " --method cut --cut-sigmas 2");
  EXPECT_EQ(plain["cut_factor"], 1.0);
  // mean |Δ_S z| = 2 mean |z| ≈ 1 on the sphere: the mean error is about 1 - q(2) = 0.406.
  EXPECT_NEAR(plain["mean_error"].get<double>(), 3.0 * std::exp(-2.0), 0.03);
}

TEST(CliOperators, BadOperatorRequestsAreRejected) {
  std::string err;
  EXPECT_EQ(run("laplace --shape sphere --h 0.2 --operator nonsense", &err).code, 2);
  EXPECT_EQ(run("laplace --shape sphere --h 0.2 --operator cot --method dense", &err).code, 2);
  EXPECT_NE(err.find("--method dense applies to --operator lh only"), std::string::npos) << err;
  EXPECT_EQ(run("laplace --shape sphere --h 0.2 --operator rloc --r 0", &err).code, 2);
  EXPECT_NE(err.find("--r 0: expected a length"), std::string::npos) << err;
  // A voxel image has no true surface to project Γ on.
  EXPECT_EQ(run("laplace --input " DLAP_DATA_DIR "/bunny-32.vol --operator cot-p", &err).code, 2);
  EXPECT_NE(err.find("needs the true surface"), std::string::npos) << err;
  // ... but the unprojected operators run on it.
  auto bunny = json("laplace --input " DLAP_DATA_DIR "/bunny-32.vol --operator cot");
  EXPECT_EQ(bunny["surfels"], json("surface --input " DLAP_DATA_DIR "/bunny-32.vol")["surfels"]);
  EXPECT_FALSE(bunny.contains("linf"));
}

TEST(CliOperators, ComparisonStudyWritesTablesAndRates) {
  const fs::path dir = dlap_test::temp_dir("cli_e2");
  auto j = json("study comparison --h-list 0.2,0.15,0.1 --operators lh,cot,mesh-p --c 0.1 --no-plot --out " +
                      dir.string());
  EXPECT_EQ(j["rows"], 27);  // 3 h x 3 operators x 3 functions
  ASSERT_EQ(j["gamma"].size(), 9u);
  for (const auto& g : j["gamma"]) {
    // L_MESH on Γ^P and L_h converge for z; L_COT on Γ does not.
    if (g["u"] != "z") continue;
    if (g["operator"] == "cot") {
      EXPECT_LT(g["gamma_linf"].get<double>(), 0.0) << g.dump();
    } else {
      EXPECT_GT(g["gamma_linf"].get<double>(), 0.5) << g.dump();
    }
  }
  std::ifstream csv(dir / "e2.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "h,operator,u,sites,surfels,points,t,r,linf,mean_error,seconds");
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 27u);
  EXPECT_TRUE(fs::exists(dir / "gamma.csv"));
  EXPECT_TRUE(fs::exists(dir / "e2.json"));
  std::string err;
  EXPECT_EQ(run("study comparison --operators nonsense --out " + dir.string(), &err).code, 2);
  EXPECT_EQ(run("study comparison --c -1 --out " + dir.string(), &err).code, 2);
  fs::remove_all(dir);
}

}  // namespace
