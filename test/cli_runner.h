// Running the dlap tool from the CLI tests: exit code, stdout, and stderr on request.
#ifndef DLAP_TEST_CLI_RUNNER_H
#define DLAP_TEST_CLI_RUNNER_H

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace dlap_test {

struct Result {
  int code;
  std::string out;
};

/// Runs `dlap ARGS` (DLAP_CLI is the tool's path), capturing stdout, and stderr into *err.
inline Result run(const std::string& args, std::string* err = nullptr) {
  namespace fs = std::filesystem;
  const fs::path err_file = fs::temp_directory_path() / ("dlap_cli_err_" + std::to_string(::getpid()));
  const std::string command = std::string(DLAP_CLI) + " " + args + " 2>" + err_file.string();
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  if (err) {
    std::ifstream in(err_file);
    err->assign(std::istreambuf_iterator<char>(in), {});
  }
  fs::remove(err_file);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace dlap_test

#endif
