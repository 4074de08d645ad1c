// What is not UTF-8 CSV text, and what to tell its owner (csv_encoding.h).
#include "io/csv_encoding.h"

#include <algorithm>
#include <cstring>

#include "io/csv_text.h"
#include "shankcal/errors.h"

namespace shankcal::internal::csv {
namespace {

// A file saved as UTF-16 without a BOM shows NUL in every other byte of its ASCII text.
bool LooksLikeNulInterleavedUtf16(std::string_view text) {
  const std::size_t probed = std::min<std::size_t>(text.size(), 1024);
  std::size_t nul_at_even = 0;
  std::size_t nul_at_odd = 0;
  for (std::size_t i = 0; i < probed; ++i) {
    if (text[i] != '\0') continue;
    if (i % 2 == 0) {
      ++nul_at_even;
    } else {
      ++nul_at_odd;
    }
  }
  // ASCII text in UTF-16 has NUL at (nearly) every position of one parity.
  const std::size_t one_parity = probed / 2;
  return one_parity > 0 && std::max(nul_at_even, nul_at_odd) * 10 >= one_parity * 8;
}

// Length of the UTF-8 sequence that starts `text`, or 0 when it is not valid UTF-8.
std::size_t Utf8SequenceLength(std::string_view text) {
  const auto lead = static_cast<unsigned char>(text[0]);
  std::size_t length = 0;
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) length = 2;
  if (lead >= 0xE0 && lead <= 0xEF) length = 3;
  if (lead >= 0xF0 && lead <= 0xF4) length = 4;
  if (length == 0 || text.size() < length) return 0;
  for (std::size_t i = 1; i < length; ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) return 0;
  }
  return length;
}

}  // namespace

std::size_t Utf8BomLength(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
}

void RefuseNonText(std::string_view text, bool has_nul, const std::string& name) {
  const auto fail = [&name](std::size_t line, const std::string& what) {
    throw InputError(name, line, "", what);
  };
  const auto starts_with = [text](std::string_view prefix) {
    return text.substr(0, prefix.size()) == prefix;
  };
  if (starts_with("\xFF\xFE") || starts_with("\xFE\xFF")) {
    fail(0, "looks like UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8");
  }
  if (starts_with("\x1F\x8B")) fail(0, "looks gzip-compressed; decompress it first");
  if (starts_with("PK\x03\x04")) {
    fail(0, "looks like a ZIP archive (an .xlsx workbook?); export it as CSV");
  }
  if (!has_nul) return;
  const void* first_nul = std::memchr(text.data(), '\0', text.size());
  if (LooksLikeNulInterleavedUtf16(text)) {
    fail(0, "looks like UTF-16 (NUL bytes between the characters); save it as UTF-8");
  }
  const auto nul_offset =
      static_cast<std::size_t>(static_cast<const char*>(first_nul) - text.data());
  const std::size_t nul_line =
      1 + static_cast<std::size_t>(std::count(text.data(), text.data() + nul_offset, '\n'));
  fail(nul_line, "contains a NUL byte: this is a binary file, not CSV text");
}

void CheckHeaderIsText(std::string_view header, const std::string& name) {
  const auto fail = [&name](const std::string& what) { throw InputError(name, 1, "", what); };
  for (std::size_t i = 0; i < header.size();) {
    const std::size_t length = Utf8SequenceLength(header.substr(i));
    if (length == 0) {
      fail("the header is not UTF-8 text (" + Printable(header) +
           "): a binary file, or text in another encoding? save it as UTF-8");
    }
    i += length;
  }
  for (const char c : header) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\r') {
      fail("carriage return inside the header: the file seems to use old Mac (CR-only) "
           "line ends; save it with LF or CRLF line ends");
    }
    if ((byte < 0x20 && c != '\t') || byte == 0x7f) {
      fail("the header holds control bytes (" + Printable(header) +
           "): this looks like a binary file, not CSV text");
    }
  }
}

}  // namespace shankcal::internal::csv
