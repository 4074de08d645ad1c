// The `shankcal` command-line tool: a thin layer over the library. Each subcommand (one
// file each, src/cli/command_*.cc) parses its options, checks its outputs can be
// written, runs, writes atomically and prints a short summary. This file maps errors
// onto the exit codes of kExitCodesHelp.
#include <malloc.h>

#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include "cli_common.h"
#include "shankcal/errors.h"

namespace shankcal::cli {
namespace {

// The invocation, as recorded in OUT.json for reproducing the run. Options that cannot
// change a result (--threads, --verbose, --quiet, --strict) are left out, so that the JSON is the
// same for any thread count (README, "Bad input and faults").
std::string JoinArguments(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    const std::string argument = argv[i];
    if (i > 0 && (argument == "--verbose" || argument == "--quiet" || argument == "--strict" ||
                  argument.rfind("--threads=", 0) == 0)) {
      continue;
    }
    if (i > 0 && argument == "--threads") {
      ++i;  // and its value
      continue;
    }
    if (!line.empty()) line += ' ';
    line += argument;
  }
  return line;
}

// The first "--flag=value" argument whose flag (an option that takes no value) is one of
// the subcommands', for naming it in a message; else the whole command line.
std::string FlagGivenAValue(const std::vector<Subcommand>& subcommands, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    const std::size_t equals = argument.find('=');
    if (argument.rfind("--", 0) != 0 || equals == std::string::npos) continue;
    const std::string name = argument.substr(0, equals);
    for (const Subcommand& subcommand : subcommands) {
      const CLI::Option* option = subcommand.app->get_option_no_throw(name);
      if (option != nullptr && option->get_expected_max() == 0) return argument;
    }
  }
  return JoinArguments(argc, argv);
}

int Main(int argc, char** argv) {
  const App built = BuildApp();
  CLI::App& app = *built.app;
  const std::vector<Subcommand>& subcommands = built.subcommands;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other error, with the way to the help.
    std::fprintf(stderr, "shankcal: %s (see 'shankcal --help' or 'shankcal <command> --help')\n",
                 e.what());
    return static_cast<int>(ExitCode::kUsage);
  } catch (const std::exception& e) {
    // CLI11 2.1 (Debian 12) lets std::stoll's out_of_range escape for a flag given a
    // number too large for it, as in --no-steps=99999999999999999999 (found by
    // fuzz/cli_options_fuzzer.cc); uncaught, it aborted the tool.
    std::fprintf(stderr, "shankcal: %s: not a value this flag takes (%s); flags take no "
                         "value (see 'shankcal --help' or 'shankcal <command> --help')\n",
                 FlagGivenAValue(subcommands, argc, argv).c_str(), e.what());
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

int main(int argc, char** argv) {
  // Each Ceres solve builds its Jacobian afresh (about 1 MB per hour of recording, twice
  // per solve, some 16-40 solves). glibc's defaults hand such blocks back to the kernel on
  // free (mmap above a threshold that stops growing at 32 MB, heap trimming above 128 KB),
  // so every solve faulted in and zeroed fresh pages: measured, half the solver time on a
  // 14 h day, and more system than user time on 2 days. Blocks up to 1 GB now come from
  // the heap, and freed heap stays with the process for reuse; peak RSS is unchanged.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  return shankcal::cli::Main(argc, argv);
}
