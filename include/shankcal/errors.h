// The library's error types. The CLI maps each onto an exit code (README, "Exit codes").
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace shankcal {

// A malformed input file. The message names the file, the 1-based line (the header is
// line 1, so `sed -n Np` shows the culprit) and, where known, the column of a CSV file or
// the field of a JSON file ("options.knot_spacing_s").
class InputError : public std::runtime_error {
 public:
  enum class Part { kColumn, kField };

  InputError(const std::string& file, std::size_t line, const std::string& column,
             const std::string& what, Part part = Part::kColumn)
      : std::runtime_error(Format(file, line, column, what, part)),
        file_(file), line_(line), column_(column) {}

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }  // 0 when the error is not tied to a line
  const std::string& column() const { return column_; }  // or the JSON field

 private:
  static std::string Format(const std::string& file, std::size_t line,
                            const std::string& column, const std::string& what, Part part) {
    std::string message = file;
    if (line > 0) message += ":" + std::to_string(line);
    if (!column.empty()) {
      message += std::string(part == Part::kField ? ": field '" : ": column '") + column + "'";
    }
    return message + ": " + what;
  }
  std::string file_;
  std::size_t line_;
  std::string column_;
};

// A bad option value (for example a mirrored axis mapping). The message names the option.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output file could not be written (missing directory, no permission, disk full).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The offset is not observable from this recording (no walking).
class UnobservableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The solver did not converge to a usable solution.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shankcal
