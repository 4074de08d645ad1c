// Exit codes of the `shankcal` tool (README, "Exit codes").
#pragma once

namespace shankcal {

// Exit codes of the `shankcal` tool.
enum class ExitCode : int {
  kOk = 0,
  kUsage = 1,          // bad command-line options
  kBadInput = 2,       // unreadable or malformed input file
  kUnobservable = 3,   // the recording holds no walking: the offset cannot be estimated
  kSolverFailure = 4,  // the solver did not reach a usable solution
  kOutputFailure = 5,  // an output could not be written
  kWarnings = 6,       // --strict: the run warned (on stderr); its outputs are written
};

}  // namespace shankcal
