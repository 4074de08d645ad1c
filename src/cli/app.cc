// The `shankcal` command line as a CLI11 app, built without being parsed or run, so that
// main.cc runs it and the option-parser fuzzer (fuzz/cli_options_fuzzer.cc) parses the
// real subcommands' options without running them.
#include <memory>
#include <string>

#include "cli_common.h"

#ifndef SHANKCAL_VERSION
#define SHANKCAL_VERSION "unknown"
#endif

namespace shankcal::cli {

App BuildApp() {
  App built;
  built.app = std::make_unique<CLI::App>(
      "shankcal: calibrate a shank-worn IMU's mounting offset and gyro bias from walking "
      "(spherical trace length, one Ceres problem per recording)");
  CLI::App& app = *built.app;
  app.footer(kExitCodesHelp);
  app.set_version_flag("--version", std::string("shankcal ") + SHANKCAL_VERSION);
  app.require_subcommand(1);
  built.subcommands = {AddSimulateCommand(app), AddGridCommand(app), AddCalibrateCommand(app),
                       AddApplyCommand(app)};
  return built;
}

}  // namespace shankcal::cli
