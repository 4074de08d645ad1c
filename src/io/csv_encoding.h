// Encoding sniffing for the CSV reader: recognises what is not UTF-8 CSV text (UTF-16,
// gzip, ZIP, binary files, old Mac CR-only line ends) before any row is parsed, so that
// such a file gets one message saying what it is and what to do, rather than a
// puzzling "not a number" on line 2.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace shankcal::internal::csv {

// The length of the UTF-8 byte-order mark that starts `text`: 3, or 0 without one.
std::size_t Utf8BomLength(std::string_view text);

// Refuses UTF-16, gzip and ZIP files by their first bytes and, when `has_nul` (the file
// holds a NUL byte anywhere, ScanText), UTF-16 without a BOM or a binary file. `text` is
// the whole file; throws InputError naming the file `name`.
void RefuseNonText(std::string_view text, bool has_nul, const std::string& name);

// Refuses a header (line 1, without its line end) that is not UTF-8, holds a carriage
// return (CR-only line ends) or control bytes.
void CheckHeaderIsText(std::string_view header, const std::string& name);

}  // namespace shankcal::internal::csv
