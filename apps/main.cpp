// dlap: the command-line tool. `dlap --help` lists the subcommands, `dlap CMD --help` their flags.
// Exit codes: 0 success, 1 internal error, 2 bad input or parameters, 3 not enough memory
// (see doc/errors.md).
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <vector>

#include "commands.h"
#include "dlap/support/errors.h"
#include "dlap/support/interrupt.h"

int main(int argc, char** argv) {
  dlap::install_interrupt_handlers();  // SIGINT/SIGTERM: remove temporaries, exit 130/143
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
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const CLI::Error& e) {
    std::cerr << "dlap: internal error: " << e.what() << std::endl;
    return 1;
  }
  try {
    for (const auto& command : commands) {
      const int code = command();
      if (code >= 0) return code;
    }
    return 1;
  } catch (const dlap::Resource_error& e) {
    std::cerr << "dlap: error: " << e.what() << std::endl;
    return 3;
  } catch (const dlap::Input_error& e) {
    std::cerr << "dlap: error: " << e.what() << std::endl;
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "dlap: error: out of memory (set DLAP_MEMORY_LIMIT or use a larger h)" << std::endl;
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "dlap: internal error: " << e.what() << std::endl;
    return 1;
  }
}
