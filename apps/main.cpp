// dlap: the command-line tool. `dlap --help` lists the subcommands, `dlap CMD --help` their flags.
// Exit codes: 0 success, 1 internal error, 2 bad input or parameters, 3 not enough memory
// (see doc/errors.md).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "processes.h"
#include "dlap/io/volume_io.h"
#include "dlap/support/errors.h"
#include "dlap/support/interrupt.h"
#include "dlap/support/printable.h"
#include "inputs.h"

namespace {

/// FILE.EXT -> FILE_labelL.EXT (the output of one label of --each-label).
std::string labelled_name(const std::string& path, const std::string& label) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + "_label" + label;
  return path.substr(0, dot) + "_label" + label + path.substr(dot);
}

/// The command line of one label of --each-label: the flag replaced by --label L, the
/// output renamed.
std::vector<std::string> label_arguments(const std::vector<std::string>& args, const std::string& label) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--each-label") continue;
    if ((a == "-o" || a == "--output") && i + 1 < args.size()) {
      out.push_back(a);
      out.push_back(labelled_name(args[++i], label));
    } else if (a.rfind("--output=", 0) == 0) {
      out.push_back("--output=" + labelled_name(a.substr(9), label));
    } else {
      out.push_back(a);
    }
  }
  out.push_back("--label");
  out.push_back(label);
  return out;
}

/// The value of --input in `args` ("" when none).
std::string input_argument(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--input" && i + 1 < args.size()) return args[i + 1];
    if (args[i].rfind("--input=", 0) == 0) return args[i].substr(8);
  }
  return "";
}

/// The parsed subcommands, nested ones included.
void parsed_commands(const CLI::App& app, std::vector<const CLI::App*>& out) {
  for (const CLI::App* sub : app.get_subcommands()) {
    out.push_back(sub);
    parsed_commands(*sub, out);
  }
}

/// The name a file would have once written: two names of one file compare equal, whether it
/// exists or not (./c.off and c.off).
std::filesystem::path normal_name(const std::string& name) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(name, ec).lexically_normal();
  const std::filesystem::path p = std::filesystem::weakly_canonical(absolute, ec);  // links resolved
  return ec ? absolute : p;
}

/// Throws Input_error for an empty value (--input '', -o '', --h '': never a silent default),
/// for an output file that is a file the input reads (its header or a data file the header
/// names: same device and inode, whatever the name), and for two outputs naming one file:
/// dlap never overwrites what it reads, and never writes one output over another.
void check_arguments(const CLI::App& app) {
  std::vector<const CLI::App*> commands;
  parsed_commands(app, commands);
  for (const CLI::App* command : commands) {
    std::string input;
    for (const CLI::Option* option : command->get_options()) {
      if (option->count() == 0 || option->get_type_size() == 0) continue;  // absent, or a flag
      for (const std::string& value : option->results())
        if (value.empty()) throw dlap::Input_error(option->get_name() + " was given an empty value");
      if (option->check_lname("input")) input = option->results().front();
    }
    const std::vector<std::string> read = input.empty() ? std::vector<std::string>{} : dlap::voxel_image_files(input);
    std::vector<std::pair<std::filesystem::path, std::string>> outputs;
    for (const CLI::Option* option : command->get_options()) {
      const bool flag = option->get_items_expected_max() == 0;
      if (option->count() == 0 || flag || option->get_group() != "Output") continue;
      const std::string& output = option->results().front();
      for (const std::string& file : read) {
        std::error_code ec;
        if (!std::filesystem::equivalent(output, file, ec)) continue;
        throw dlap::Input_error(option->get_name() + " " + output + " is " +
                                (file == input ? "the input file " + input : "the file " + file + " that " + input + " reads") +
                                ": dlap does not overwrite its input; choose another output file");
      }
      const std::filesystem::path name = normal_name(output);
      for (const auto& [other, other_option] : outputs)
        if (other == name)
          throw dlap::Input_error(other_option + " and " + option->get_name() + " name the same file " + output +
                                  ": each output needs its own file");
      outputs.emplace_back(name, option->get_name());
    }
  }
}

/// Standard output after the command: an error (full disk, closed pipe) must not pass as
/// success.
bool standard_output_written() {
  std::cout.flush();
  return std::cout.good() && std::fflush(stdout) == 0 && !std::ferror(stdout);
}

std::string label_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

int run_dlap(const std::vector<std::string>& args, bool allow_each_label);

// Prints an error (rank 0 prints for every rank: the others send theirs to it) and returns `code`.
int failure(int code, const std::string& kind, const std::string& message) {
  std::cerr << "dlap: " << kind << dlap::printable_text(message) << std::endl;
  dlap::cli::report_failure(code, message);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  dlap::install_interrupt_handlers();  // SIGINT/SIGTERM: remove temporaries, exit 130/143
  dlap::cli::start_processes(&argc, &argv);
  return dlap::cli::finish_processes(run_dlap(std::vector<std::string>(argv, argv + argc), true));
}

namespace {

int run_dlap(const std::vector<std::string>& args, bool allow_each_label) {
  dlap::cli::forget_registered_inputs();
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  const int argc = int(argv.size());
  CLI::App app{"dlap: Laplace-Beltrami operator and differential geometry on digital surfaces"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "dlap " DLAP_VERSION_STRING);
  std::vector<dlap::cli::Command> commands;
  try {
    commands.push_back(dlap::cli::add_surface_command(app));
    commands.push_back(dlap::cli::add_normals_command(app));
    commands.push_back(dlap::cli::add_laplace_command(app));
    commands.push_back(dlap::cli::add_curvature_command(app));
    commands.push_back(dlap::cli::add_study_command(app));
    commands.push_back(dlap::cli::add_spectrum_command(app));
    commands.push_back(dlap::cli::add_reproduce_command(app));
    app.parse(argc, argv.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // Under mpirun the other ranks learn of it now, instead of waiting for this rank's slabs.
    try {
      dlap::cli::agree_on_command(args, input_argument(args), code == 0);
    } catch (const dlap::Input_error& agreement) {
      if (code == 0) return failure(2, "error: ", agreement.what());
    }
    return code == 0 ? 0 : 2;
  } catch (const CLI::Error& e) {
    std::cerr << "dlap: internal error: " << e.what() << std::endl;
    return 1;
  }
  try {
    dlap::cli::agree_on_command(args, input_argument(args), true);
    check_arguments(app);
    if (dlap::cli::processes().distributed() && !app.got_subcommand("curvature"))
      throw dlap::Input_error("under mpirun only dlap curvature shares its work (slabs) among the ranks; run dlap " +
                              app.get_subcommands().front()->get_name() + " as one process");
    if (const dlap::cli::Input_options* each = allow_each_label ? dlap::cli::each_label_request() : nullptr) {
      const std::vector<double> labels = dlap::cli::image_labels(*each);
      for (std::size_t k = 0; k < labels.size(); ++k) {
        const std::string label = label_text(labels[k]);
        if (!each->command->count("--quiet"))
          std::cerr << "[dlap] label " << label << " (" << k + 1 << " of " << labels.size() << ")" << std::endl;
        const int code = run_dlap(label_arguments(args, label), false);
        if (code != 0) return code;
      }
      return 0;
    }
    for (const auto& command : commands) {
      const int code = command();
      if (code < 0) continue;
      if (!standard_output_written()) {
        std::cerr << "dlap: error: cannot write to the standard output (" << std::strerror(errno) << ")" << std::endl;
        return 2;
      }
      return code;
    }
    return 1;
  } catch (const dlap::Resource_error& e) {
    return failure(3, "error: ", e.what());
  } catch (const dlap::Input_error& e) {
    return failure(2, "error: ", e.what());
  } catch (const std::bad_alloc&) {
    return failure(3, "error: ", "out of memory (set DLAP_MEMORY_LIMIT or use a larger h)");
  } catch (const std::exception& e) {
    return failure(1, "internal error: ", e.what());
  }
}

}  // namespace
