// Reading recordings from CSV text (DESIGN.md, "File contract").
//
// A 14-hour day is about 5 million rows (200-350 MB), so the reader maps the file (a
// stretch at a time, see FileBytes) and walks it with pointers, on --threads threads in
// chunks of whole lines: a fast path for
// plain decimals (plain_decimal.h), std::from_chars for other numbers, no stream per field
// and no allocation per row. Every problem is reported with the file's own 1-based line number
// (the header is line 1), so `sed -n Np` shows the culprit.
#include "shankcal/csv_reader.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/parallel_for.h"
#include "io/plain_decimal.h"
#include "shankcal/errors.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace shankcal {
namespace {

// No body-worn gyro measures more than this (about 2900 deg/s); a larger value almost
// always means the file is in deg/s and was read as rad/s.
constexpr double kMaxPlausibleGyroRadS = 50.0;
constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

// What a header column feeds. The numeric roles double as indices into a row's values.
enum Role : std::uint8_t { kT, kGx, kGy, kGz, kAx, kAy, kAz, kRoleCount, kIgnored };

constexpr std::array<const char*, kRoleCount> kRoleNames = {"t",  "gx", "gy", "gz",
                                                            "ax", "ay", "az"};

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view TrimBlanks(std::string_view text) {
  while (!text.empty() && IsBlank(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsBlank(text.back())) text.remove_suffix(1);
  return text;
}

// A field as it may appear in a message: bounded in length, and every byte outside
// printable ASCII escaped, so binary garbage cannot wreck the terminal.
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

// Sizes `values` to `count` elements and, on Linux, asks for transparent huge pages. A day
// of samples fills a few hundred MB of fresh memory, and faulting it in 4 KB at a time
// costs as much as the parse itself on some (virtualised) machines; 2 MB pages cut the
// fault count 512-fold. Only a hint: ignored where unsupported or disabled. Eigen's
// vectors are left uninitialised, so their pages are first touched by the parsing threads.
template <typename T>
void ResizeLarge(std::vector<T>& values, std::size_t count) {
  values.reserve(count);
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHugePageBytes = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(values.data());
  const std::uintptr_t end = begin + values.capacity() * sizeof(T);
  const std::uintptr_t huge_begin = (begin + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const std::uintptr_t huge_end = end & ~(kHugePageBytes - 1);
  if (huge_end > huge_begin) {
    ::madvise(reinterpret_cast<void*>(huge_begin), huge_end - huge_begin, MADV_HUGEPAGE);
  }
#endif
  values.resize(count);
}

// Where a chunk of rows goes: row r is t_s[r], gyro_rad_s[r] and, with accelerometer
// columns, accel_m_s2[r].
struct RowDestination {
  double* t_s;
  Eigen::Vector3d* gyro_rad_s;
  Eigen::Vector3d* accel_m_s2;  // null without accelerometer columns
};

// What one chunk of rows found, merged in file order afterwards.
struct ChunkResult {
  std::size_t rows = 0;
  // The largest |gyro| reading in the file's unit and axes, so that the message can name
  // the file's column; the first one in file order on ties.
  double largest_gyro_abs = 0.0;
  std::size_t largest_gyro_line = 0;
  Role largest_gyro_role = kGx;
};

// Where one chunk's parse stands, carried from block to block.
struct ChunkCursor {
  std::size_t line;  // the file line of the next line
  std::size_t row;   // the index of the next row
  double previous_t_s;
};

// Newlines in [begin, end), and whether a NUL byte is among them, in one pass: the counts
// fix each chunk's first line and row before any chunk is parsed.
struct TextScan {
  std::size_t newlines = 0;
  bool has_nul = false;
};

TextScan ScanText(const char* begin, const char* end) {
  TextScan scan;
  const char* p = begin;
#ifdef __SSE2__
  const __m128i newline = _mm_set1_epi8('\n');
  const __m128i zero = _mm_setzero_si128();
  __m128i nul_seen = zero;
  while (end - p >= 16) {
    // Per-byte counters: each match subtracts -1; at most 255 blocks before they wrap.
    __m128i counts = zero;
    for (int block = 0; block < 255 && end - p >= 16; ++block, p += 16) {
      const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      counts = _mm_sub_epi8(counts, _mm_cmpeq_epi8(bytes, newline));
      nul_seen = _mm_or_si128(nul_seen, _mm_cmpeq_epi8(bytes, zero));
    }
    const __m128i sums = _mm_sad_epu8(counts, zero);
    scan.newlines += static_cast<std::size_t>(_mm_cvtsi128_si64(sums)) +
                     static_cast<std::size_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(sums, sums)));
  }
  scan.has_nul = _mm_movemask_epi8(nul_seen) != 0;
#endif
  for (; p != end; ++p) {
    scan.newlines += *p == '\n';
    scan.has_nul = scan.has_nul || *p == '\0';
  }
  return scan;
}

// Below this many bytes per thread, a second thread costs more than it saves.
constexpr std::size_t kMinBytesPerChunk = std::size_t{4} << 20;

// Runs work(c) for every chunk c, one thread per chunk. What a chunk throws is kept in its
// slot, for the caller to raise in file order.
template <typename Work>
std::vector<std::exception_ptr> RunPerChunk(std::size_t chunk_count, const Work& work) {
  std::vector<std::exception_ptr> errors(chunk_count);
  internal::ParallelForBlocks(chunk_count, static_cast<int>(chunk_count),
                              [&](std::size_t first, std::size_t last) {
                                for (std::size_t c = first; c < last; ++c) {
                                  try {
                                    work(c);
                                  } catch (...) {
                                    errors[c] = std::current_exception();
                                  }
                                }
                              });
  return errors;
}

// The bytes of a whole file. A regular file is mapped, for the header, the checks and the
// messages, which look at a few of its pages; the rows are read with pread, a block at a
// time into one small buffer per thread. Faulting in a mapping page by page costs more
// than the parse on some virtualised machines (measured: 1-thread parse 290 MB/s mapped,
// more than 1 GB/s from memory), and the file is then never resident as a whole: peak RSS
// is the samples plus about 1 MB per thread. Other files (pipes, /dev/stdin) are read into
// memory. A file truncated by another process while it is read is reported (ReadAt); a
// recording being appended to is safe, since only its length at opening is read.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) FailToOpen(path, errno);
    // The destructor does not run for a constructor that throws: close here.
    struct stat info {};
    if (::fstat(fd_, &info) != 0 || S_ISDIR(info.st_mode)) {
      const int error_number = S_ISDIR(info.st_mode) ? EISDIR : errno;
      ::close(fd_);
      FailToOpen(path, error_number);
    }
    if (S_ISREG(info.st_mode) && info.st_size > 0) {
      const auto size = static_cast<std::size_t>(info.st_size);
      void* mapped = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd_, 0);
      if (mapped != MAP_FAILED) {
        mapped_ = static_cast<const char*>(mapped);
        mapped_size_ = size;
        return;
      }
      // Some file systems cannot map; reading still works.
    }
    ReadAll();
  }
  ~FileBytes() {
    if (mapped_ != nullptr) ::munmap(const_cast<char*>(mapped_), mapped_size_);
    ::close(fd_);
  }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  std::string_view view() const {
    return mapped_ != nullptr ? std::string_view(mapped_, mapped_size_) : read_;
  }
  // Scan and ForEachLineBlock need a mapped file; bytes read into memory are parsed there.
  bool mapped() const { return mapped_ != nullptr; }

  // ScanText over [begin, end) of view(), read with pread: nothing of the mapping is
  // touched.
  TextScan Scan(const char* begin, const char* end) const {
    TextScan scan;
    std::vector<char> buffer(kBlockBytes);
    for (const char* at = begin; at != end;) {
      const std::size_t got =
          ReadAt(at, std::min<std::size_t>(buffer.size(), static_cast<std::size_t>(end - at)),
                 buffer.data());
      const TextScan part = ScanText(buffer.data(), buffer.data() + got);
      scan.newlines += part.newlines;
      scan.has_nul = scan.has_nul || part.has_nul;
      at += got;
    }
    return scan;
  }

  // Calls visit(block, block_end, text_at) on [begin, end) of view() in blocks of whole
  // lines read with pread into one buffer (a line longer than the buffer grows it), until
  // visit returns false. text_at is where the block's bytes are in view().
  template <typename Visit>
  void ForEachLineBlock(const char* begin, const char* end, const Visit& visit) const {
    std::vector<char> buffer(kBlockBytes);
    std::size_t kept = 0;  // bytes of a partial line at the buffer's start
    const char* read_to = begin;
    while (true) {
      if (kept == buffer.size()) buffer.resize(2 * buffer.size());
      const std::size_t wanted =
          std::min<std::size_t>(buffer.size() - kept, static_cast<std::size_t>(end - read_to));
      const std::size_t got = ReadAt(read_to, wanted, buffer.data() + kept);
      read_to += got;
      const std::size_t filled = kept + got;
      const char* block_text_at = read_to - filled;
      if (read_to == end) {
        if (filled > 0) visit(buffer.data(), buffer.data() + filled, block_text_at);
        return;
      }
      const auto* last_newline = static_cast<const char*>(::memrchr(buffer.data(), '\n', filled));
      if (last_newline == nullptr) {
        kept = filled;
        continue;
      }
      const std::size_t whole = static_cast<std::size_t>(last_newline + 1 - buffer.data());
      if (!visit(buffer.data(), buffer.data() + whole, block_text_at)) return;
      kept = filled - whole;
      std::memmove(buffer.data(), buffer.data() + whole, kept);
    }
  }

 private:
  static constexpr std::size_t kBlockBytes = std::size_t{1} << 20;

  // Copies `count` bytes of view() from `at` into `out`, with pread; returns count.
  // Throws InputError when the file cannot be read, or has become shorter since it was
  // opened (another program truncating it).
  std::size_t ReadAt(const char* at, std::size_t count, char* out) const {
    std::size_t done = 0;
    while (done < count) {
      const ssize_t got = ::pread(fd_, out + done, count - done,
                                  static_cast<off_t>(at - mapped_) + static_cast<off_t>(done));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) {
        throw InputError(path_, 0, "", std::string("cannot read: ") + std::strerror(errno));
      }
      if (got == 0) {
        throw InputError(path_, 0, "",
                         "the file became shorter while it was read (another program "
                         "truncating or rewriting it?)");
      }
      done += static_cast<std::size_t>(got);
    }
    return count;
  }

  [[noreturn]] static void FailToOpen(const std::string& path, int error_number) {
    throw InputError(path, 0, "", std::string("cannot open: ") + std::strerror(error_number));
  }

  void ReadAll() {
    char chunk[1 << 16];
    while (true) {
      const ssize_t got = ::read(fd_, chunk, sizeof chunk);
      if (got == 0) return;
      if (got < 0) {
        if (errno == EINTR) continue;
        const int error_number = errno;
        ::close(fd_);
        throw InputError(path_, 0, "", std::string("cannot read: ") + std::strerror(error_number));
      }
      read_.append(chunk, static_cast<std::size_t>(got));
    }
  }

  std::string path_;
  int fd_ = -1;
  const char* mapped_ = nullptr;
  std::size_t mapped_size_ = 0;
  std::string read_;
};

class CsvParser {
 public:
  // `file`: the mapped file that `text` views, whose rows are then read with pread rather
  // than through the mapping; null for text in memory.
  CsvParser(std::string_view text, const std::string& name, const CsvReadOptions& options,
            const FileBytes* file)
      : text_(text),
        name_(name),
        options_(options),
        file_(file),
        sensor_from_file_(options.axes.sensor_from_file()),
        gyro_rad_s_from_file_(sensor_from_file_ *
                              (options.gyro_unit == GyroUnit::kDegPerSecond ? kRadPerDeg : 1.0)) {}

  Recording Parse();

 private:
  [[noreturn]] void Fail(std::size_t line, const std::string& column,
                         const std::string& what) const {
    throw InputError(name_, line, column, what);
  }

  // `has_nul`: whether the text holds a NUL byte anywhere (ScanText).
  void RefuseNonText(bool has_nul) const;
  // Reads the header from `cursor_`, fills roles_ and names_, and leaves `cursor_` at the
  // start of line 2.
  void ParseHeader();
  void CheckHeaderIsText(std::string_view header) const;
  // True when only blank lines remain from `from` on.
  bool OnlyBlankLinesFrom(const char* from) const;
  // Parses one number that starts at `field` on file line `line`; returns the position
  // just past it and its trailing blanks, which must be a field or line end.
  // `end` bounds the text (a line end always comes first, but for the file's last line).
  const char* ParseNumber(const char* field, const char* end, std::size_t line,
                          std::size_t column, double* value) const;
  // Counts the fields of the line that starts at `line_start`, for the too-many message.
  std::size_t CountFields(const char* line_start, const char* end) const;
  [[noreturn]] void FailRowLength(std::size_t line, std::size_t found_fields) const;
  // The data lines in [begin, chunk_end) of text_, the first of them file line
  // `first_line`, into rows first_row, first_row + 1, ... of `out`. Throws InputError at
  // the first problem.
  void ParseChunk(const char* begin, const char* chunk_end, std::size_t first_line,
                  std::size_t first_row, const RowDestination& out, ChunkResult& result) const;
  // The whole lines in [block, block_end), a copy of (or the same bytes as) the text at
  // `text_at`. Returns false at the blank lines that end the data.
  bool ParseLines(const char* block, const char* block_end, const char* text_at,
                  ChunkCursor& cursor, const RowDestination& out, ChunkResult& result) const;
  // Checks that t keeps increasing across the seam before chunk `c`, whose first row is
  // file line `first_line`.
  void CheckSeam(const Recording& recording, std::size_t first_row, std::size_t first_line) const;
  void CheckGyroPlausible(const ChunkResult& largest) const;

  std::string_view text_;
  const std::string& name_;
  const CsvReadOptions& options_;
  const FileBytes* file_;
  // The file's axes and unit onto the sensor frame, rad/s for the gyro.
  const Eigen::Matrix3d sensor_from_file_;
  const Eigen::Matrix3d gyro_rad_s_from_file_;

  const char* cursor_ = nullptr;
  const char* end_ = nullptr;
  std::vector<Role> roles_;         // one per header column
  std::vector<std::string> names_;  // the trimmed header names
  bool has_accel_ = false;
};

void CsvParser::RefuseNonText(bool has_nul) const {
  const auto starts_with = [this](std::string_view prefix) {
    return text_.substr(0, prefix.size()) == prefix;
  };
  if (starts_with("\xFF\xFE") || starts_with("\xFE\xFF")) {
    Fail(0, "", "looks like UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8");
  }
  if (starts_with("\x1F\x8B")) Fail(0, "", "looks gzip-compressed; decompress it first");
  if (starts_with("PK\x03\x04")) {
    Fail(0, "", "looks like a ZIP archive (an .xlsx workbook?); export it as CSV");
  }
  if (!has_nul) return;
  const void* first_nul = std::memchr(text_.data(), '\0', text_.size());
  if (LooksLikeNulInterleavedUtf16(text_)) {
    Fail(0, "", "looks like UTF-16 (NUL bytes between the characters); save it as UTF-8");
  }
  const auto nul_offset =
      static_cast<std::size_t>(static_cast<const char*>(first_nul) - text_.data());
  const std::size_t nul_line =
      1 + static_cast<std::size_t>(std::count(text_.data(), text_.data() + nul_offset, '\n'));
  Fail(nul_line, "", "contains a NUL byte: this is a binary file, not CSV text");
}

void CsvParser::CheckHeaderIsText(std::string_view header) const {
  for (std::size_t i = 0; i < header.size();) {
    const std::size_t length = Utf8SequenceLength(header.substr(i));
    if (length == 0) {
      Fail(1, "", "the header is not UTF-8 text (" + Printable(header) +
                      "): a binary file, or text in another encoding? save it as UTF-8");
    }
    i += length;
  }
  for (const char c : header) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\r') {
      Fail(1, "", "carriage return inside the header: the file seems to use old Mac (CR-only) "
                  "line ends; save it with LF or CRLF line ends");
    }
    if ((byte < 0x20 && c != '\t') || byte == 0x7f) {
      Fail(1, "", "the header holds control bytes (" + Printable(header) +
                      "): this looks like a binary file, not CSV text");
    }
  }
}

void CsvParser::ParseHeader() {
  const char* header_end = std::find(cursor_, end_, '\n');
  std::string_view header(cursor_, static_cast<std::size_t>(header_end - cursor_));
  if (!header.empty() && header.back() == '\r') header.remove_suffix(1);
  CheckHeaderIsText(header);

  std::size_t name_start = 0;
  while (true) {
    const std::size_t comma = header.find(',', name_start);
    const std::size_t name_end = comma == std::string_view::npos ? header.size() : comma;
    names_.emplace_back(TrimBlanks(header.substr(name_start, name_end - name_start)));
    if (comma == std::string_view::npos) break;
    name_start = comma + 1;
  }

  std::array<bool, kRoleCount> role_seen{};
  roles_.assign(names_.size(), kIgnored);
  for (std::size_t column = 0; column < names_.size(); ++column) {
    const std::string& name = names_[column];
    if (name.empty()) continue;
    for (std::size_t earlier = 0; earlier < column; ++earlier) {
      if (names_[earlier] == name) {
        Fail(1, name, "appears twice in the header (columns " +
                          std::to_string(earlier + 1) + " and " + std::to_string(column + 1) +
                          ")");
      }
    }
    for (std::size_t role = 0; role < kRoleCount; ++role) {
      if (name == kRoleNames[role]) {
        roles_[column] = static_cast<Role>(role);
        role_seen[role] = true;
      }
    }
  }

  for (const Role required : {kT, kGx, kGy, kGz}) {
    if (role_seen[required]) continue;
    std::string what = std::string("missing required column '") + kRoleNames[required] +
                       "' (the header must name t, gx, gy, gz";
    if (names_.size() == 1 && header.find_first_of(";\t") != std::string_view::npos) {
      what += "; the columns seem separated by ';' or tabs, but shankcal needs commas";
    } else {
      what += "; it has: " + Printable(header);
    }
    Fail(1, kRoleNames[required], what + ")");
  }
  has_accel_ = role_seen[kAx] || role_seen[kAy] || role_seen[kAz];
  if (has_accel_) {
    for (const Role accel : {kAx, kAy, kAz}) {
      if (!role_seen[accel]) {
        Fail(1, kRoleNames[accel],
             std::string("missing column '") + kRoleNames[accel] +
                 "': accelerometer columns ax, ay, az come as all three or none");
      }
    }
  }

  cursor_ = header_end == end_ ? end_ : header_end + 1;
}

bool CsvParser::OnlyBlankLinesFrom(const char* from) const {
  return std::all_of(from, end_, [](char c) {
    return IsBlank(c) || c == '\r' || c == '\n';
  });
}

const char* CsvParser::ParseNumber(const char* field, const char* end, std::size_t line,
                                   std::size_t column, double* value) const {
  const char* p = field;
  while (p != end && IsBlank(*p)) ++p;
  const char* number_start = p;
  // std::from_chars refuses a leading '+', which some loggers write.
  if (p != end && *p == '+' && p + 1 != end &&
      (std::isdigit(static_cast<unsigned char>(p[1])) || p[1] == '.')) {
    ++p;
  }
  std::from_chars_result parsed{};
  if (const char* fast_end = internal::ParsePlainDecimal(p, end, value)) {
    parsed = {fast_end, std::errc()};
  } else {
    parsed = std::from_chars(p, end, *value);
  }
  const char* after = parsed.ptr;
  if (parsed.ec == std::errc()) {
    while (after != end && IsBlank(*after)) ++after;
  }
  const bool at_field_end =
      after == end || *after == ',' || *after == '\n' || *after == '\r';
  if (parsed.ec == std::errc() && at_field_end) {
    if (!std::isfinite(*value)) {
      Fail(line, names_[column],
           "'" + Printable(std::string_view(number_start,
                                            static_cast<std::size_t>(after - number_start))) +
               "' is not a finite number");
    }
    return after;
  }

  // Something is wrong with this field: say what, quoting it.
  const char* field_end = number_start;
  while (field_end != end && *field_end != ',' && *field_end != '\n' && *field_end != '\r') {
    ++field_end;
  }
  const std::string_view field_text = TrimBlanks(
      std::string_view(number_start, static_cast<std::size_t>(field_end - number_start)));
  if (field_text.empty()) Fail(line, names_[column], "empty field");
  if (parsed.ec == std::errc::result_out_of_range) {
    Fail(line, names_[column], "'" + Printable(field_text) + "' is out of range for a double");
  }
  Fail(line, names_[column], "'" + Printable(field_text) + "' is not a number");
}

std::size_t CsvParser::CountFields(const char* line_start, const char* end) const {
  const char* line_end = std::find(line_start, end, '\n');
  return 1 + static_cast<std::size_t>(std::count(line_start, line_end, ','));
}

void CsvParser::FailRowLength(std::size_t line, std::size_t found_fields) const {
  const std::string expected = std::to_string(names_.size());
  if (found_fields > names_.size()) {
    Fail(line, "", "too many fields: the header has " + expected + " columns, this row has " +
                       std::to_string(found_fields));
  }
  Fail(line, names_[found_fields],
       "too few fields: the header has " + expected + " columns, this row has " +
           std::to_string(found_fields));
}

void CsvParser::ParseChunk(const char* begin, const char* chunk_end, std::size_t first_line,
                           std::size_t first_row, const RowDestination& out,
                           ChunkResult& result) const {
  ChunkCursor cursor{first_line, first_row, -std::numeric_limits<double>::infinity()};
  const auto visit = [&](const char* block, const char* block_end, const char* text_at) {
    return ParseLines(block, block_end, text_at, cursor, out, result);
  };
  if (file_ != nullptr) {
    file_->ForEachLineBlock(begin, chunk_end, visit);
  } else {
    visit(begin, chunk_end, begin);
  }
}

bool CsvParser::ParseLines(const char* block, const char* block_end, const char* text_at,
                           ChunkCursor& cursor, const RowDestination& out,
                           ChunkResult& result) const {
  const std::size_t column_count = roles_.size();
  const Role* roles = roles_.data();
  std::array<double, kRoleCount> row{};
  // Local copies, so the loop does not reload them through the options reference.
  const char* const end = block_end;

  const char* next = block;
  while (next != end) {
    const char* line_start = next;
    const std::size_t line = cursor.line;
    // A blank line ends the data if nothing but blank lines follows; inside the data it
    // is a broken row. (The rest of the file is looked at through text_, rarely.)
    const char* first_visible = line_start;
    while (first_visible != end && (IsBlank(*first_visible) || *first_visible == '\r')) {
      ++first_visible;
    }
    if (first_visible == end || *first_visible == '\n') {
      if (OnlyBlankLinesFrom(text_at + (line_start - block))) return false;
      Fail(line, "", "empty line inside the data");
    }

    const char* p = line_start;
    for (std::size_t column = 0; column < column_count; ++column) {
      if (column > 0) {
        if (p == end || *p != ',') FailRowLength(line, column);
        ++p;
      }
      const Role role = roles[column];
      if (role == kIgnored) {
        while (p != end && *p != ',' && *p != '\n' && *p != '\r') ++p;
      } else {
        p = ParseNumber(p, end, line, column, &row[role]);
      }
    }
    if (p != end && *p == ',') FailRowLength(line, CountFields(line_start, end));
    if (p != end && *p == '\r') ++p;
    if (p != end) {
      if (*p != '\n') {
        Fail(line, "", "stray carriage return inside the row (old Mac line ends?)");
      }
      ++p;
    }

    if (!(row[kT] > cursor.previous_t_s)) {
      Fail(line, kRoleNames[kT],
           "t = " + FormatNumber(row[kT]) +
               (row[kT] == cursor.previous_t_s ? " repeats" : " goes back from") +
               " the previous row's t = " + FormatNumber(cursor.previous_t_s) +
               "; timestamps must be strictly increasing");
    }
    cursor.previous_t_s = row[kT];

    for (const Role gyro : {kGx, kGy, kGz}) {
      if (std::abs(row[gyro]) > result.largest_gyro_abs) {
        result.largest_gyro_abs = std::abs(row[gyro]);
        result.largest_gyro_line = line;
        result.largest_gyro_role = gyro;
      }
    }

    const std::size_t r = cursor.row;
    out.t_s[r] = row[kT];
    out.gyro_rad_s[r] = gyro_rad_s_from_file_ * Eigen::Vector3d(row[kGx], row[kGy], row[kGz]);
    if (out.accel_m_s2 != nullptr) {
      out.accel_m_s2[r] = sensor_from_file_ * Eigen::Vector3d(row[kAx], row[kAy], row[kAz]);
    }
    ++cursor.row;
    ++result.rows;
    ++cursor.line;
    next = p;
  }
  return true;
}

void CsvParser::CheckSeam(const Recording& recording, std::size_t first_row,
                          std::size_t first_line) const {
  const double t = recording.t_s[first_row];
  const double previous_t_s = recording.t_s[first_row - 1];
  if (t > previous_t_s) return;
  Fail(first_line, kRoleNames[kT],
       "t = " + FormatNumber(t) + (t == previous_t_s ? " repeats" : " goes back from") +
           " the previous row's t = " + FormatNumber(previous_t_s) +
           "; timestamps must be strictly increasing");
}

void CsvParser::CheckGyroPlausible(const ChunkResult& largest) const {
  const bool in_deg_s = options_.gyro_unit == GyroUnit::kDegPerSecond;
  const double largest_gyro_rad_s = largest.largest_gyro_abs * (in_deg_s ? kRadPerDeg : 1.0);
  if (largest_gyro_rad_s <= kMaxPlausibleGyroRadS) return;
  const std::string column = kRoleNames[largest.largest_gyro_role];
  const std::string reading =
      "|" + column + "| = " + FormatNumber(largest.largest_gyro_abs) + (in_deg_s ? " deg/s" : "");
  if (in_deg_s) {
    Fail(largest.largest_gyro_line, column,
         reading + " is " + FormatNumber(largest_gyro_rad_s) +
             " rad/s, more than any body-worn gyro measures (" +
             FormatNumber(kMaxPlausibleGyroRadS) +
             " rad/s); check the gyro unit and the columns");
  }
  Fail(largest.largest_gyro_line, column,
       reading + " exceeds " + FormatNumber(kMaxPlausibleGyroRadS) +
           " rad/s, more than any body-worn gyro measures: the values look like deg/s; "
           "if so, pass --gyro-unit deg/s");
}

Recording CsvParser::Parse() {
  cursor_ = text_.data();
  end_ = text_.data() + text_.size();
  if (text_.empty()) Fail(0, "", "empty file");

  // Chunks of whole lines, one per thread: each starts just after a line end.
  const std::size_t chunk_count = std::clamp<std::size_t>(
      text_.size() / kMinBytesPerChunk, 1, static_cast<std::size_t>(std::max(1, options_.threads)));
  std::vector<const char*> chunk_begin = {cursor_};
  for (std::size_t c = 1; c < chunk_count; ++c) {
    const char* nominal = text_.data() + c * text_.size() / chunk_count;
    const char* split = std::find(std::max(nominal, chunk_begin.back()), end_, '\n');
    chunk_begin.push_back(split == end_ ? end_ : split + 1);
  }
  chunk_begin.push_back(end_);
  std::vector<TextScan> scans(chunk_count);
  for (const std::exception_ptr& error : RunPerChunk(chunk_count, [&](std::size_t c) {
         scans[c] = file_ != nullptr ? file_->Scan(chunk_begin[c], chunk_begin[c + 1])
                                     : ScanText(chunk_begin[c], chunk_begin[c + 1]);
       })) {
    if (error) std::rethrow_exception(error);
  }
  const bool has_nul =
      std::any_of(scans.begin(), scans.end(), [](const TextScan& scan) { return scan.has_nul; });
  RefuseNonText(has_nul);
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") cursor_ += 3;  // UTF-8 byte-order mark
  if (OnlyBlankLinesFrom(cursor_)) Fail(0, "", "empty file");

  ParseHeader();
  if (OnlyBlankLinesFrom(cursor_)) Fail(0, "", "no data rows (the file holds only a header)");

  // The data starts at cursor_ (line 2), inside chunk 0 or, for a header longer than a
  // chunk, in a later one; chunks before it hold no rows.
  std::vector<std::size_t> first_line(chunk_count), first_row(chunk_count);
  std::size_t newlines_before = 0;
  for (std::size_t c = 0; c < chunk_count; ++c) {
    first_line[c] = std::max<std::size_t>(1 + newlines_before, 2);
    first_row[c] = first_line[c] - 2;
    newlines_before += scans[c].newlines;
    chunk_begin[c] = std::max(chunk_begin[c], cursor_);
    chunk_begin[c + 1] = std::max(chunk_begin[c + 1], cursor_);
  }
  // Every data line is a row, and the last may lack its line end.
  const std::size_t row_capacity = newlines_before + 1;

  Recording recording;
  recording.source = name_;
  ResizeLarge(recording.t_s, row_capacity);
  ResizeLarge(recording.gyro_rad_s, row_capacity);
  const bool keep_accel = has_accel_ && options_.keep_accel;
  if (keep_accel) ResizeLarge(recording.accel_m_s2, row_capacity);
  const RowDestination out{recording.t_s.data(), recording.gyro_rad_s.data(),
                           keep_accel ? recording.accel_m_s2.data() : nullptr};

  std::vector<ChunkResult> results(chunk_count);
  const std::vector<std::exception_ptr> errors = RunPerChunk(chunk_count, [&](std::size_t c) {
    ParseChunk(chunk_begin[c], chunk_begin[c + 1], first_line[c], first_row[c], out, results[c]);
  });

  // The first problem in file order: a chunk's own, or t going back across a seam.
  std::size_t rows = 0;
  ChunkResult largest;
  for (std::size_t c = 0; c < chunk_count; ++c) {
    if (c > 0 && rows > 0 && results[c].rows > 0) CheckSeam(recording, first_row[c], first_line[c]);
    if (errors[c]) std::rethrow_exception(errors[c]);
    // A chunk ends early only at the blank lines that end the data: later ones are empty.
    if (results[c].rows > 0) rows = first_row[c] + results[c].rows;
    if (results[c].largest_gyro_abs > largest.largest_gyro_abs) largest = results[c];
  }
  CheckGyroPlausible(largest);
  recording.t_s.resize(rows);
  recording.gyro_rad_s.resize(rows);
  if (keep_accel) recording.accel_m_s2.resize(rows);
  return recording;
}

}  // namespace

GyroUnit ParseGyroUnit(std::string_view text) {
  if (text == "rad/s" || text == "rad_s") return GyroUnit::kRadPerSecond;
  if (text == "deg/s" || text == "deg_s") return GyroUnit::kDegPerSecond;
  throw UsageError("--gyro-unit: '" + Printable(text) +
                   "' is not a known unit; use rad/s or deg/s");
}

Recording ParseRecordingCsv(std::string_view text, const std::string& name,
                            const CsvReadOptions& options) {
  return CsvParser(text, name, options, nullptr).Parse();
}

Recording ReadRecordingCsv(const std::string& path, const CsvReadOptions& options) {
  try {
    const FileBytes file(path);
    return CsvParser(file.view(), path, options, file.mapped() ? &file : nullptr).Parse();
  } catch (const std::bad_alloc&) {
    // A recording larger than the memory (or the address-space limit) available: say
    // which file and how much it needs, rather than dying on the allocation. The text
    // and the samples parsed from it take about the same space.
    struct stat info {};
    const double size_mb =
        ::stat(path.c_str(), &info) == 0 ? static_cast<double>(info.st_size) / 1048576.0 : 0.0;
    char what[240];
    std::snprintf(what, sizeof what,
                  "too large for the memory available (out of memory): loading this %.0f MB "
                  "file needs about %.0f MB; free memory, raise the limit (ulimit -v) or split "
                  "the recording",
                  size_mb, 2.0 * size_mb + 1.0);
    throw InputError(path, 0, "", what);
  }
}

}  // namespace shankcal
