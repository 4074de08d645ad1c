// The `shankcal` command-line tool: a thin layer over the library. Each subcommand (one
// file each, src/cli/command_*.cc) parses its options, checks its outputs can be
// written, runs, writes atomically and prints a short summary. This file maps errors
// onto the exit codes of kExitCodesHelp.
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include "cli_common.h"
#include "shankcal/errors.h"

#ifndef SHANKCAL_VERSION
#define SHANKCAL_VERSION "unknown"
#endif

namespace shankcal::cli {
namespace {

std::string JoinArguments(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) line += ' ';
    line += argv[i];
  }
  return line;
}

int Main(int argc, char** argv) {
  CLI::App app{"shankcal: calibrate a shank-worn IMU's mounting offset and gyro bias from "
               "walking (spherical trace length, one Ceres problem per recording)"};
  app.footer(kExitCodesHelp);
  app.set_version_flag("--version", std::string("shankcal ") + SHANKCAL_VERSION);
  app.require_subcommand(1);
  const std::vector<Subcommand> subcommands = {AddSimulateCommand(app), AddGridCommand(app),
                                               AddCalibrateCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "shankcal: %s\nRun 'shankcal --help' or 'shankcal <command> --help'.\n",
                 e.what());
    return static_cast<int>(ExitCode::kUsage);
  }

  try {
    for (const Subcommand& subcommand : subcommands) {
      if (subcommand.app->parsed()) return subcommand.run(JoinArguments(argc, argv));
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kUsage);
  } catch (const InputError& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const UnobservableError& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kUnobservable);
  } catch (const SolverError& e) {
    std::fprintf(stderr, "shankcal: solver failure: %s\n", e.what());
    return static_cast<int>(ExitCode::kSolverFailure);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kOutputFailure);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kUsage);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "shankcal: out of memory: the recording is larger than this machine "
                         "can hold\n");
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shankcal: internal error: %s\n", e.what());
    return static_cast<int>(ExitCode::kSolverFailure);
  }
  return static_cast<int>(ExitCode::kUsage);
}

}  // namespace
}  // namespace shankcal::cli

int main(int argc, char** argv) { return shankcal::cli::Main(argc, argv); }
