// Small text helpers that every part of the CSV reader uses: blanks around fields, and
// quoting a field or a number in a message. They exist so that each module quotes a bad
// field the same way (bounded, binary bytes escaped) and the messages stay consistent.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace shankcal::internal::csv {

inline bool IsBlank(char c) { return c == ' ' || c == '\t'; }

inline std::string_view TrimBlanks(std::string_view text) {
  while (!text.empty() && IsBlank(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsBlank(text.back())) text.remove_suffix(1);
  return text;
}

// A field as it may appear in a message: bounded in length, and every byte outside
// printable ASCII escaped, so binary garbage cannot wreck the terminal.
std::string Printable(std::string_view field);

// A number as messages show it: %.6g.
std::string FormatNumber(double value);

// True when only blanks, carriage returns and line ends remain in `text` from byte
// `offset` on: the blank lines that may end a file.
bool OnlyBlankLinesFrom(std::string_view text, std::size_t offset);

}  // namespace shankcal::internal::csv
