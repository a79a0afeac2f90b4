// The subcommands of the dlap tool. Each registers its flags on the app and returns the
// function that runs it (an exit code).
#ifndef DLAP_APPS_COMMANDS_H
#define DLAP_APPS_COMMANDS_H

#include <CLI/CLI.hpp>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dlap/support/report.h"

namespace dlap::cli {

using Command = std::function<int()>;

/// Common output flags: -o FILE, --json, --quiet.
struct Output_options {
  std::string output;
  bool json = false;
  bool quiet = false;
};
void add_output_options(CLI::App& command, Output_options& options, const std::string& output_help);

/// Prints a command's summary: one JSON object with --json, else "key  value" lines. The summary
/// always has a "warnings" list (reports.h); each warning is also printed on stderr.
void print_summary(const nlohmann::json& summary, const Output_options& options);

/// Adds each entry of a library Report to `summary` (integers stay integers).
void add_report(nlohmann::json& summary, const Report& report);

/// "\n  name: description" for each name, for --help.
std::string registry_help(const std::vector<std::string>& names, std::string (*describe)(const std::string&));

Command add_surface_command(CLI::App& app);
Command add_normals_command(CLI::App& app);
Command add_laplace_command(CLI::App& app);
Command add_curvature_command(CLI::App& app);
Command add_study_command(CLI::App& app);
Command add_spectrum_command(CLI::App& app);
Command add_reproduce_command(CLI::App& app);

// The experiments of `dlap study`, each registering one subcommand of `study`.
Command add_consistency_study(CLI::App& study);
Command add_comparison_study(CLI::App& study);
Command add_curvature_study(CLI::App& study);
Command add_spectrum_study(CLI::App& study);

}  // namespace dlap::cli

#endif
