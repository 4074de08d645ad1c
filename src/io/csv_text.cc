// Quoting fields and numbers in the CSV reader's messages (csv_text.h).
#include "io/csv_text.h"

#include <algorithm>
#include <cstddef>
#include <cstdio>

namespace shankcal::internal::csv {

std::string Printable(std::string_view field) {
  constexpr std::size_t kMaxShown = 32;
  std::string shown;
  for (std::size_t i = 0; i < field.size() && i < kMaxShown; ++i) {
    const auto byte = static_cast<unsigned char>(field[i]);
    if (byte < 0x20 || byte >= 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned>(byte));
      shown += escaped;
    } else {
      shown += field[i];
    }
  }
  if (field.size() > kMaxShown) shown += "...";
  return shown;
}

std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

bool OnlyBlankLinesFrom(std::string_view text, std::size_t offset) {
  return std::all_of(text.begin() + static_cast<std::ptrdiff_t>(offset), text.end(),
                     [](char c) { return IsBlank(c) || c == '\r' || c == '\n'; });
}

}  // namespace shankcal::internal::csv
