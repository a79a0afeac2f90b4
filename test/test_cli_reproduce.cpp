// Tests of `dlap reproduce`: the experiments run as child processes, reproduce.json records
// them, and the Results page (results.md, and the manual's section) is written from the tables.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;

using dlap_test::Result;
using dlap_test::run;

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using dlap_test::temp_dir;

TEST(CliReproduce, RejectsContradictoryOrUnknownChoices) {
  std::string err;
  EXPECT_EQ(run("reproduce --quick --full --out " + temp_dir("cli_reproduce_flags").string(), &err).code, 2);
  EXPECT_NE(err.find("--quick and --full"), std::string::npos) << err;
  EXPECT_EQ(run("reproduce --only e9 --out " + temp_dir("cli_reproduce_unknown").string(), &err).code, 2);
  EXPECT_NE(err.find("unknown experiment 'e9'"), std::string::npos) << err;
}

TEST(CliReproduce, RunsE1AndWritesTheResultsPageAndTheManualSection) {
  const fs::path dir = temp_dir("cli_reproduce_e1");
  const fs::path manual = dir / "manual.md";
  std::ofstream(manual) << "# Manual\n\n## Results\n\n<!-- results:begin -->\nold text\n<!-- results:end -->\n\n## After\n";
  std::string err;
  const Result r = run("reproduce --only e1 --no-plot -q --json --out " + (dir / "out").string() + " --manual " +
                           manual.string(),
                       &err);
  ASSERT_EQ(r.code, 0) << err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scale"], "quick");
  ASSERT_EQ(j["experiments"].size(), 1u);
  EXPECT_EQ(j["experiments"][0]["name"], "e1");
  EXPECT_EQ(j["experiments"][0]["exit_code"], 0);
  EXPECT_EQ(j["failures"], 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "reproduce.json"));

  // The child wrote E1's tables: 3 functions x 5 alphas x 2 coefficients with II normals.
  std::ifstream gamma(dir / "out" / "e1" / "gamma.csv");
  std::string line;
  std::getline(gamma, line);
  ASSERT_EQ(line.rfind("normals,u,alpha,c,gamma_linf,gamma_mean", 0), 0u) << line;
  int rows = 0;
  std::string z_third;  // the row of u = z, alpha = 1/3, c = 0.1
  while (std::getline(gamma, line)) {
    ++rows;
    if (line.rfind("ii,z,0.3333333333,0.1,", 0) == 0) z_third = line;
  }
  EXPECT_EQ(rows, 30);
  ASSERT_FALSE(z_third.empty());

  // The page quotes that rate, rounded to two digits, in the row "| z | 1/3 | ..." (L_h z converges at order 1).
  double linf = 0, mean = 0;
  ASSERT_EQ(std::sscanf(z_third.c_str(), "ii,z,0.3333333333,0.1,%lf,%lf", &linf, &mean), 2);
  EXPECT_GT(linf, 0.7);
  char cell[64];
  std::snprintf(cell, sizeof cell, "| z | 1/3 | %.2f / %.2f |", linf, mean);
  const std::string page = read_file(dir / "out" / "results.md");
  EXPECT_NE(page.find(cell), std::string::npos) << cell << "\n" << page;
  EXPECT_NE(page.find("## E1: consistency of L_h"), std::string::npos);
  EXPECT_NE(page.find("Not run (no e3/gamma.csv)"), std::string::npos);
  EXPECT_NE(page.find("Command: `dlap study consistency"), std::string::npos);

  // The manual's section is replaced, one heading level down, the text around it kept.
  const std::string text = read_file(manual);
  EXPECT_EQ(text.find("old text"), std::string::npos) << text;
  EXPECT_NE(text.find("### E1: consistency of L_h"), std::string::npos) << text;
  EXPECT_NE(text.find(cell), std::string::npos);
  EXPECT_EQ(text.rfind("# Manual\n\n## Results\n\n<!-- results:begin -->\n", 0), 0u);
  EXPECT_NE(text.find("<!-- results:end -->\n\n## After\n"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CliReproduce, AManualWithoutMarkersIsAnError) {
  const fs::path dir = temp_dir("cli_reproduce_markers");
  const fs::path manual = dir / "manual.md";
  std::ofstream(manual) << "# No markers here\n";
  // The cheapest experiment runs; then the page step must fail, the exit be 2, the file be untouched.
  std::string err;
  const Result r = run("reproduce --only e1 --no-plot -q --out " + (dir / "out").string() + " --manual " +
                           manual.string(),
                       &err);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(err.find("writing the Results page failed"), std::string::npos) << err;
  EXPECT_EQ(read_file(manual), "# No markers here\n");
  fs::remove_all(dir);
}

TEST(CliReproduce, AFailingExperimentIsReportedAndGivesExitCode2) {
  // A memory limit of 1 KiB makes the child's digitization refuse (exit 3); the parent goes on,
  // records the failure, still writes the page (the experiment listed as not run) and exits 2.
  const fs::path dir = temp_dir("cli_reproduce_failing");
  ASSERT_EQ(::setenv("DLAP_MEMORY_LIMIT", "1K", 1), 0);
  std::string err;
  const Result r = run("reproduce --only e1 --no-plot --json --out " + dir.string(), &err);
  ::unsetenv("DLAP_MEMORY_LIMIT");
  EXPECT_EQ(r.code, 2) << err;
  EXPECT_NE(err.find("E1: consistency of L_h for several alpha failed (exit 3)"), std::string::npos) << err;
  EXPECT_NE(err.find("more than the memory limit"), std::string::npos) << err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["failures"], 1);
  EXPECT_EQ(j["experiments"][0]["exit_code"], 3);
  const std::string page = read_file(dir / "results.md");
  EXPECT_NE(page.find("Not run (no e1/gamma.csv)"), std::string::npos) << page;
  fs::remove_all(dir);
}

}  // namespace
