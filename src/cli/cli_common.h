// What the subcommands of the `shankcal` tool share.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "exit_codes.h"
#include "shankcal/angles.h"
#include "shankcal/csv_reader.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal::cli {

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 usage error, 2 bad input file, 3 offset unobservable (no walking),\n"
    "4 solver failure, 5 output could not be written.";


// The input file and how to read it, as every reading command takes them.
struct InputOptions {
  std::string path;
  std::string gyro_unit = "rad/s";
  std::string axes = "x,y,z";

  void AddTo(CLI::App& app);
  CsvReadOptions ReadOptions(int threads) const;
};

// A CLI11 check that the option's value is a finite number in [min, max]: NaN, infinities
// and values that would overflow the library's integer-nanosecond time are usage errors
// naming the option, not undefined behaviour later.
CLI::Validator FiniteWithin(double min, double max);

// A registered subcommand: its CLI11 app, and what runs it once parsed. `command_line`
// is the whole invocation, for reproducibility records.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int(const std::string& command_line)> run;
};

Subcommand AddSimulateCommand(CLI::App& parent);
Subcommand AddGridCommand(CLI::App& parent);
Subcommand AddCalibrateCommand(CLI::App& parent);
Subcommand AddApplyCommand(CLI::App& parent);

// The whole command line: the top-level app with every subcommand registered, neither
// parsed nor run (src/cli/app.cc). After app->parse(), the subcommand whose app was
// parsed is the one to run.
struct App {
  std::unique_ptr<CLI::App> app;
  std::vector<Subcommand> subcommands;
};
App BuildApp();

}  // namespace shankcal::cli
