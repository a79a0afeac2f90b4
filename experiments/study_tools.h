// Pieces shared by the `dlap study` experiments: number formatting, the output directory,
// atomic table writing and the matplotlib plotting scripts of scripts/.
#ifndef DLAP_EXPERIMENTS_STUDY_TOOLS_H
#define DLAP_EXPERIMENTS_STUDY_TOOLS_H

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace dlap::experiments {

/// printf-style formatting of one number ("%.10g" by default).
std::string number(double v, const char* format = "%.10g");

/// "1", "2/3", "1/12", ... for simple fractions, else "%g".
std::string fraction_label(double v);

/// Creates `out` (and its parents); throws Input_error if it cannot.
std::filesystem::path make_output_directory(const std::string& out);

/// Writes `path` atomically through `write(stream)`; throws Input_error on a write error.
void write_table(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// Throws Input_error unless every step lies in (0, max_h].
void check_steps(const std::vector<double>& steps, double max_h, const std::string& flag = "--h-list");

/// Runs `/usr/bin/python3 SCRIPT DIR`, SCRIPT being `override` or else scripts/NAME of the
/// source tree (the tool lives one level below it) or of the current directory. Returns an
/// empty string on success, else why the plot was skipped.
std::string run_plot_script(const std::string& name, const std::string& override, const std::filesystem::path& dir,
                            bool quiet);

/// The same for any script of scripts/ with arguments `args`: `/usr/bin/python3 SCRIPT ARGS...`.
std::string run_script(const std::string& name, const std::string& override, const std::vector<std::string>& args,
                       bool quiet);

}  // namespace dlap::experiments

#endif
