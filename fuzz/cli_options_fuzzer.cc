// libFuzzer target: the `shankcal` command line, as main.cc parses it (BuildApp in
// src/cli/app.cc, CLI11 over the real subcommands), then the option values through the
// parsers and validators that every run applies before any work: --axes
// (AxisMapping::Parse), --gyro-unit (ParseGyroUnit), --time-unit (ParseTimeUnit),
// --columns (CsvColumnChoice::Parse), --nonfinite (ParseNonFinitePolicy), the reader's
// options (CsvReadOptions::Validate) and the calibration and grid options'
// Validate(). Nothing is run, so nothing is read or written.
//
// Input: the arguments, one per line. Only the error types that main.cc maps onto exit 1
// may come out: CLI11's ParseError (and the std::stoll exceptions that CLI11 2.1 leaks for
// flag values) and shankcal's UsageError; anything else aborts.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cli_common.h"
#include "shankcal/calibration.h"
#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"
#include "shankcal/grid_search.h"

namespace {

template <typename T>
void CopyIfGiven(CLI::App* app, const char* name, T* value) {
  CLI::Option* option = app->get_option_no_throw(name);
  if (option != nullptr && option->count() > 0) *value = option->as<T>();
}

void ValidateValues(CLI::App* command) {
  if (CLI::Option* axes = command->get_option_no_throw("--axes")) {
    const std::string spec = axes->as<std::string>();
    if (spec != "auto") shankcal::AxisMapping::Parse(spec);  // auto is found from the data
  }
  if (CLI::Option* unit = command->get_option_no_throw("--gyro-unit")) {
    shankcal::ParseGyroUnit(unit->as<std::string>());
  }
  if (CLI::Option* unit = command->get_option_no_throw("--time-unit")) {
    shankcal::ParseTimeUnit(unit->as<std::string>());
  }
  if (CLI::Option* columns = command->get_option_no_throw("--columns")) {
    shankcal::CsvColumnChoice::Parse(columns->as<std::string>());
  }
  if (CLI::Option* policy = command->get_option_no_throw("--nonfinite")) {
    shankcal::ParseNonFinitePolicy(policy->as<std::string>());
  }
  if (command->get_option_no_throw("--rate") != nullptr) {
    shankcal::CsvReadOptions read;
    CopyIfGiven(command, "--rate", &read.rate_hz);
    read.Validate();
  }
  if (command->get_name() == "calibrate") {
    shankcal::CalibrationOptions options;
    CopyIfGiven(command, "--window", &options.windows.length_s);
    CopyIfGiven(command, "--knot-spacing", &options.knot_spacing_s);
    CopyIfGiven(command, "--offset-random-walk", &options.offset_random_walk_deg_sqrt_h);
    CopyIfGiven(command, "--bias-knot-spacing", &options.bias_knot_spacing_s);
    CopyIfGiven(command, "--bias-random-walk", &options.bias_random_walk_deg_s_sqrt_h);
    CopyIfGiven(command, "--bias-prior", &options.bias_prior_deg_s);
    CopyIfGiven(command, "--smoothing", &options.smoothing_deg_s);
    CopyIfGiven(command, "--outlier-threshold", &options.outlier_threshold);
    CopyIfGiven(command, "--min-step", &options.min_step_deg);
    CopyIfGiven(command, "--threads", &options.threads);
    options.Validate();
  } else if (command->get_name() == "grid") {
    shankcal::WindowOptions windows;
    CopyIfGiven(command, "--window", &windows.length_s);
    windows.Validate();
    shankcal::GridOptions grid;
    CopyIfGiven(command, "--step", &grid.step_deg);
    CopyIfGiven(command, "--threads", &grid.threads);
    grid.Validate();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> arguments = {"shankcal"};
  std::size_t start = 0;
  while (start <= text.size() && arguments.size() < 64) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    arguments.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (!text.empty() && text.back() == '\n') arguments.pop_back();
  std::vector<const char*> argv;
  for (const std::string& argument : arguments) argv.push_back(argument.c_str());

  const shankcal::cli::App built = shankcal::cli::BuildApp();
  try {
    built.app->parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return 0;  // help, version and every usage error: main.cc prints them, exit 1
  } catch (const std::out_of_range&) {
    // CLI11 2.1 leaks std::stoll's exception for a flag given a huge number
    // (--no-steps=99999999999999999999, found here); main.cc now maps it to exit 1.
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;  // the same path with std::stoll's other exception
  }
  for (const shankcal::cli::Subcommand& subcommand : built.subcommands) {
    if (!subcommand.app->parsed()) continue;
    try {
      ValidateValues(subcommand.app);
    } catch (const shankcal::UsageError&) {
    } catch (const CLI::ParseError&) {  // a value CLI11 accepted but cannot convert
    }
  }
  return 0;
}
