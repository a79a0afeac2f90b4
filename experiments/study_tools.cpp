#include "experiments/study_tools.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numeric>

#include "dlap/support/errors.h"
#include "dlap/io/mesh_output.h"

namespace dlap::experiments {

namespace fs = std::filesystem;

std::string number(double v, const char* format) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string fraction_label(double v) {
  for (int q = 1; q <= 24; ++q) {
    const double p = std::round(v * q);
    if (p >= 1 && std::abs(v * q - p) < 1e-9) {
      if (std::gcd(int(p), q) != 1) continue;
      return q == 1 ? std::to_string(int(p)) : std::to_string(int(p)) + "/" + std::to_string(q);
    }
  }
  return number(v, "%g");
}

fs::path make_output_directory(const std::string& out) {
  const fs::path dir(out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw Input_error("cannot create the output directory " + out);
  return dir;
}

void write_table(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  write_atomically(path.string(), [&](const std::string& temporary) {
    std::ofstream file(temporary);
    write(file);
    file.flush();
    if (!file) throw Input_error("cannot write " + path.string());
  });
}

void check_steps(const std::vector<double>& steps, double max_h, const std::string& flag) {
  if (steps.empty()) throw Input_error(flag + ": no grid step given");
  for (double h : steps)
    if (!(h > 0) || !std::isfinite(h) || h > max_h)
      throw Input_error(flag + ": every step must lie in (0, " + number(max_h, "%g") + "]");
}

namespace {

std::string find_script(const std::string& name) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / "scripts" / name);
    candidates.push_back(exe.parent_path() / "scripts" / name);
  }
  candidates.push_back(fs::current_path(ec) / "scripts" / name);
  for (const fs::path& p : candidates)
    if (fs::exists(p, ec)) return p.string();
  return {};
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace

std::string run_plot_script(const std::string& name, const std::string& override, const fs::path& dir, bool quiet) {
  const std::string skipped = run_script(name, override, {dir.string()}, quiet);
  if (skipped.find(" failed (exit ") == std::string::npos) return skipped;
  return skipped + "; is matplotlib installed? Debian: apt-get install python3-matplotlib";
}

std::string run_script(const std::string& name, const std::string& override, const std::vector<std::string>& args,
                       bool quiet) {
  const std::string script = override.empty() ? find_script(name) : override;
  if (script.empty()) return "scripts/" + name + " not found (give --plot-script)";
  if (::access("/usr/bin/python3", X_OK) != 0) return "/usr/bin/python3 not found";
  std::string command = "/usr/bin/python3 " + shell_quote(script);
  for (const std::string& a : args) command += " " + shell_quote(a);
  command += quiet ? " >/dev/null" : " 1>&2";
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status)) return "could not run " + script;
  if (WEXITSTATUS(status) != 0)
    return script + " failed (exit " + std::to_string(WEXITSTATUS(status)) + ")";
  return {};
}

}  // namespace dlap::experiments
