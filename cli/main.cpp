// nvs: the newtonstokes command line, `nvs <module> <verb> [options]` (docs/design.md section 3).
// Thin subcommands over the libraries. Exit status: 0 success, 2 invalid input (the message names the
// value and where it came from), 3 solver failure (the message says where and why); `nvs reproduce`
// ends with 1 when a row fell short.
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/gsl_errors.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  // Before any command and any thread: a GSL failure must reach the catch of SolverError below.
  nvs::switch_off_gsl_error_handler();
  CLI::App app{"nvs (newtonstokes): granular physics where air matters.\n"
               "Reduced Faraday-heap coarsening models and their tau_N statistics; plate mechanics and\n"
               "Chladni theory; figures."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "nvs 0.1.0");
  nvs::cli::add_coarsen1d_commands(app);
  nvs::cli::add_coarsen2d_commands(app);
  nvs::cli::add_plate_commands(app);
  nvs::cli::add_chladni_commands(app);
  nvs::cli::add_dem_commands(app);
  nvs::cli::add_validate_commands(app);
  nvs::cli::add_reproduce_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return nvs::exit_input_error;
  } catch (const nvs::cli::ExitStatus& e) {
    return e.status;
  } catch (const nvs::InputError& e) {
    std::fprintf(stderr, "nvs: error: %s\n", e.what());
    return nvs::exit_input_error;
  } catch (const nvs::SolverError& e) {
    std::fprintf(stderr, "nvs: solver failure: %s\n", e.what());
    return nvs::exit_solver_error;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nvs: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
