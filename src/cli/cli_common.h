// What the subcommands of the `shankcal` tool share.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "shankcal/csv_reader.h"

namespace shankcal::cli {

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 usage error, 2 bad input file, 3 offset unobservable (no walking),\n"
    "4 solver failure, 5 output could not be written.";

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// The input file and how to read it, as every reading command takes them.
struct InputOptions {
  std::string path;
  std::string gyro_unit = "rad/s";
  std::string axes = "x,y,z";

  void AddTo(CLI::App& app);
  CsvReadOptions ReadOptions() const;
};

double MedianOf(std::vector<double> values);

// A registered subcommand: its CLI11 app, and what runs it once parsed. `command_line`
// is the whole invocation, for reproducibility records.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int(const std::string& command_line)> run;
};

Subcommand AddSimulateCommand(CLI::App& parent);
Subcommand AddGridCommand(CLI::App& parent);
Subcommand AddCalibrateCommand(CLI::App& parent);

}  // namespace shankcal::cli
