// Running the dlap tool from the CLI tests: exit code, stdout, and stderr on request.
#ifndef DLAP_TEST_CLI_RUNNER_H
#define DLAP_TEST_CLI_RUNNER_H

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace dlap_test {

struct Result {
  int code;
  std::string out;
  double wall_seconds;  // the whole process, start to exit, measured here
};

/// Runs `dlap ARGS` (DLAP_CLI is the tool's path), capturing stdout, and stderr into *err.
inline Result run(const std::string& args, std::string* err = nullptr) {
  namespace fs = std::filesystem;
  const fs::path err_file = fs::temp_directory_path() / ("dlap_cli_err_" + std::to_string(::getpid()));
  const std::string command = std::string(DLAP_CLI) + " " + args + " 2>" + err_file.string();
  const auto start = std::chrono::steady_clock::now();
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (err) {
    std::ifstream in(err_file);
    err->assign(std::istreambuf_iterator<char>(in), {});
  }
  fs::remove(err_file);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, wall_seconds};
}

/// The "seconds" a command reports is its own timing: positive and within the wall time of
/// its process (a wrong unit, a missing stop or an uninitialised timer fails).
inline bool plausible_seconds(double seconds, const Result& r) { return seconds > 0 && seconds <= r.wall_seconds; }

/// The JSON of `dlap ARGS --json`; a test failure (and an empty object) when dlap fails.
inline nlohmann::json json(const std::string& args) {
  std::string err;
  const Result r = run(args + " --json", &err);
  EXPECT_EQ(r.code, 0) << args << "\n" << err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

/// The bytes of a file (empty when it cannot be read).
inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// An empty folder of its own for a test: dlap_<name>_<pid> in the temporary directory.
inline std::filesystem::path temp_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dlap_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A command's exit code and peak resident memory.
struct Measured {
  int code;
  double peak_bytes;  // the child's peak resident set (wait4's ru_maxrss)
};

/// Runs `command` with /bin/sh in a child of its own and measures its peak resident set.
inline Measured run_measured(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, double(usage.ru_maxrss) * 1024.0};
}

/// Whether the tool starts small enough for the tests of tens of MiB of memory limit: not in an
/// AddressSanitizer build (scripts/test-sanitizers.sh), whose shadow memory alone is over 100 MiB.
inline bool tool_starts_small() {
#if defined(__SANITIZE_ADDRESS__)
  return false;
#else
  return true;
#endif
}

}  // namespace dlap_test

#endif
