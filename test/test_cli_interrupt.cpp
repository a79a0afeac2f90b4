// Interrupting the dlap tool (SIGINT, SIGTERM, SIGHUP, SIGQUIT, and every other signal that ends
// a process by default: SIGUSR1/2, SIGPIPE, SIGALRM, SIGXCPU, SIGXFSZ) leaves no output file and no temporary, and the
// tool exits with 128 + the signal number (dlap/support/interrupt.h). The tool is started with
// fork/exec, the signal sent while it writes its output (the temporary is seen in the folder)
// or while it computes.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

fs::path fresh_dir(const std::string& name) { return dlap_test::temp_dir("cli_interrupt_" + name); }

/// Starts `dlap ARGS` with stdout to /dev/null, stderr to `err_file` (or /dev/null) and the
/// default signal actions.
pid_t spawn(const std::vector<std::string>& args, const std::string& err_file = "") {
  const pid_t pid = ::fork();
  if (pid == 0) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGPIPE, SIGALRM, SIGXCPU, SIGXFSZ})
      ::signal(sig, SIG_DFL);  // a test runner may ignore some
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(err_file.empty() ? null : ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    std::vector<char*> argv{const_cast<char*>(DLAP_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(DLAP_CLI, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits for `pid` at most `seconds`; SIGKILLs it after that. Returns the wait status, or -1.
int wait_for(pid_t pid, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (Clock::now() < end) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

bool any_file_starting_with(const fs::path& dir, const std::string& prefix) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
  return false;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

/// Runs a surface computation whose ASCII PLY outputs take a while to write, sends
/// `signal_number` as soon as the temporary of `watched` appears, and checks the folder is left
/// as it was: empty, or with an earlier sphere.ply untouched when `earlier_output`.
void interrupt_while_writing(int signal_number, const std::string& watched = "sphere.ply", bool earlier_output = false) {
  const fs::path dir = fresh_dir("write_" + std::to_string(signal_number) + "_" + watched);
  const std::string out = (dir / "sphere.ply").string();
  if (earlier_output) std::ofstream(out) << "kept";
  std::vector<std::string> args{"surface", "--shape", "sphere", "--h", "0.008", "--ascii", "-q", "-o", out};
  if (watched != "sphere.ply") args.insert(args.end(), {"--dual", (dir / watched).string()});
  const pid_t pid = spawn(args);
  ASSERT_GT(pid, 0);
  // Poll for the temporary "WATCHED.tmpXXXXXX" (the outputs themselves appear only at the end).
  const auto give_up = Clock::now() + std::chrono::seconds(120);
  bool writing = false;
  int status = 0;
  while (Clock::now() < give_up) {
    if (any_file_starting_with(dir, watched + ".tmp")) {
      writing = true;
      break;
    }
    if (::waitpid(pid, &status, WNOHANG) == pid) break;  // finished before we saw it
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (!writing) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    fs::remove_all(dir);
    FAIL() << "the run ended (or took over 120 s) before its output was being written";
  }
  ASSERT_EQ(::kill(pid, signal_number), 0);
  status = wait_for(pid, 60);
  ASSERT_NE(status, -1) << "dlap did not stop within 60 s of the signal";
  ASSERT_TRUE(WIFEXITED(status)) << "dlap was killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal_number);
  const std::vector<std::string> expected = earlier_output ? std::vector<std::string>{"sphere.ply"} : std::vector<std::string>{};
  EXPECT_EQ(listing(dir), expected) << "left behind: " << ::testing::PrintToString(listing(dir));
  if (earlier_output) {
    std::ifstream in(out);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "kept");
  }
  fs::remove_all(dir);
}

}  // namespace

TEST(Cli_interrupt, SigintWhileWritingLeavesNoOutputAndNoTemporary) { interrupt_while_writing(SIGINT); }

TEST(Cli_interrupt, SigtermWhileWritingLeavesNoOutputAndNoTemporary) { interrupt_while_writing(SIGTERM); }

TEST(Cli_interrupt, SighupAndSigquitWhileWritingLeaveNoOutputAndNoTemporary) {
  interrupt_while_writing(SIGHUP);
  interrupt_while_writing(SIGQUIT);
}

// The first output is complete when the second is being written: it must not appear either,
// and a file it would have replaced stays as it was (all outputs are committed together).
// Every other signal whose default action ends the process (they left a 20 MB temporary).
TEST(Cli_interrupt, EveryTerminatingSignalWhileWritingLeavesNoOutputAndNoTemporary) {
  for (int signal_number : {SIGUSR1, SIGUSR2, SIGPIPE, SIGALRM, SIGXCPU, SIGXFSZ}) interrupt_while_writing(signal_number);
}

TEST(Cli_interrupt, SigintWhileWritingTheSecondOutputLeavesNeither) {
  interrupt_while_writing(SIGINT, "dual.ply");
  interrupt_while_writing(SIGINT, "dual.ply", true);
}

TEST(Cli_interrupt, SigintWhileComputingExits130WithoutOutput) {
  const fs::path dir = fresh_dir("compute");
  const std::string out = (dir / "big.ply").string();
  const fs::path err = fs::temp_directory_path() / ("dlap_cli_interrupt_" + std::to_string(::getpid()) + "_compute.err");
  // A grid of about 400^3 voxels: building the surface takes seconds. The signal is sent once the
  // first progress line ("digitized ...") is out, so the tool's handlers are surely installed
  // (a fixed delay was not enough under the sanitizers on a loaded machine).
  const pid_t pid = spawn({"surface", "--shape", "sphere", "--h", "0.005", "-o", out, "--dual", (dir / "dual.off").string()}, err.string());
  ASSERT_GT(pid, 0);
  const auto give_up = Clock::now() + std::chrono::seconds(120);
  bool started = false;
  int status = 0;
  while (Clock::now() < give_up && !started) {
    std::error_code ec;
    started = fs::file_size(err, ec) > 0 && !ec;
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  fs::remove(err);
  ASSERT_TRUE(started) << "no progress line within 120 s, or the run ended first";
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  status = wait_for(pid, 60);
  ASSERT_NE(status, -1);
  ASSERT_TRUE(WIFEXITED(status)) << "dlap was killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(listing(dir).empty()) << "left behind: " << ::testing::PrintToString(listing(dir));
  fs::remove_all(dir);
}
