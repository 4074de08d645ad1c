// What the CSV reader's tests share (internal to the tests).
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"

namespace shankcal::csv_test {

// Parses `text` and returns the InputError it must raise.
inline InputError ParseExpectingError(const std::string& text, const CsvReadOptions& options = {}) {
  try {
    ParseRecordingCsv(text, "test.csv", options);
  } catch (const InputError& error) {
    return error;
  }
  ADD_FAILURE() << "no InputError for:\n" << text.substr(0, 200);
  return InputError("", 0, "", "no error");
}

inline bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A valid file body: header and `rows` rows at 100 Hz with small gyro values.
inline std::string GoodRows(int rows) {
  std::string text = "t,gx,gy,gz\n";
  for (int i = 0; i < rows; ++i) {
    text += std::to_string(0.01 * i) + ",0.1,0.2,0.3\n";
  }
  return text;
}

}  // namespace shankcal::csv_test
