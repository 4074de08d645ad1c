// Reading recordings from CSV text (DESIGN.md, "File contract"): the driver that puts the
// reader's modules together.
//
// A 14-hour day is about 5 million rows (200-350 MB), so the reader maps the file and
// reads its rows with pread (csv_file.h), on --threads threads in chunks of whole lines
// (csv_chunks.h). Before any row, it refuses what is not UTF-8 CSV text (csv_encoding.h)
// and reads the header's column layout (csv_columns.h); the rows are then parsed in place
// (csv_rows.h). Every problem is reported with the file's own 1-based line number (the
// header is line 1), so `sed -n Np` shows the culprit.
#include "shankcal/csv_reader.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <sys/mman.h>
#include <sys/stat.h>

#include "core/parallel_for.h"
#include "io/csv_chunks.h"
#include "io/csv_columns.h"
#include "io/csv_encoding.h"
#include "io/csv_file.h"
#include "io/csv_rows.h"
#include "io/csv_text.h"
#include "io/csv_time.h"
#include "io/recording_blocks.h"
#include "shankcal/errors.h"

namespace shankcal {
namespace {

using namespace internal::csv;  // NOLINT(google-build-using-namespace): the reader's parts

// Sizes `values` to `count` elements and, on Linux, asks for transparent huge pages. A day
// of samples fills a few hundred MB of fresh memory, and faulting it in 4 KB at a time
// costs as much as the parse itself on some (virtualised) machines; 2 MB pages cut the
// fault count 512-fold. Only a hint: ignored where unsupported or disabled. Eigen's
// vectors are left uninitialised, so their pages are first touched by the parsing threads.
// A vector of doubles (the times) is zeroed by resize on one thread, and on a virtual
// machine whose memory the host has not yet backed, that first touch runs at about
// 0.5 GB/s (a test program): in 4 perf timelines of `calibrate` on a week, its 480 MB of
// times took 0.72-1.25 s on the main thread alone, the other thread idle. So its pages are
// first touched on `threads` threads (two: 1.3 GB/s on new memory), and resize's zeroing
// then runs over resident pages. `shankcal_parse_only --as-calibrate`, 14 h day, 3 runs
// each: 0.24 -> 0.15 s; on memory used before, end to end the same (0.68 / 0.67 s).
template <typename T>
void ResizeLarge(std::vector<T>& values, std::size_t count, int threads) {
  values.reserve(count);
  const auto begin = reinterpret_cast<std::uintptr_t>(values.data());
  const std::uintptr_t end = begin + values.capacity() * sizeof(T);
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHugePageBytes = std::uintptr_t{2} << 20;
  const std::uintptr_t huge_begin = (begin + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const std::uintptr_t huge_end = end & ~(kHugePageBytes - 1);
  if (huge_end > huge_begin) {
    ::madvise(reinterpret_cast<void*>(huge_begin), huge_end - huge_begin, MADV_HUGEPAGE);
  }
#endif
  constexpr std::uintptr_t kPageBytes = 4096;
  constexpr std::uintptr_t kFaultInParallelBytes = std::uintptr_t{16} << 20;
  if (std::is_arithmetic_v<T> && threads > 1 && end - begin >= kFaultInParallelBytes) {
    // The capacity is allocated storage that resize overwrites: a zero byte per page.
    const std::uintptr_t first_page = begin / kPageBytes;
    const std::size_t pages = (end - 1) / kPageBytes - first_page + 1;
    internal::ParallelForBlocks(pages, threads, [&](std::size_t first, std::size_t last) {
      for (std::size_t page = first; page < last; ++page) {
        const std::uintptr_t at = std::max(begin, (first_page + page) * kPageBytes);
        *reinterpret_cast<volatile char*>(at) = 0;
      }
    });
  }
  values.resize(count);
}

// Moves the `count` rows from row `from` down to row `to` (< from).
void MoveRowsDown(Recording& recording, std::size_t from, std::size_t count, std::size_t to) {
  const auto move = [&](auto& values) {
    if (values.empty()) return;
    std::copy(values.begin() + from, values.begin() + from + count, values.begin() + to);
  };
  move(recording.t_s);
  move(recording.gyro_rad_s);
  move(recording.gyro_f32_rad_s);
  move(recording.accel_m_s2);
}

// What a text is: a whole file, or a block of a file's lines (with its header line first)
// that the whole file's read has already checked.
enum class TextIs { kWholeFile, kCheckedBlock };

// Reads the recording that `text` holds. `file`: the mapped file that `text` views, whose
// rows are then read with pread rather than through the mapping; null for text in memory.
// A checked block skips the checks that need the whole file's times or rows (a block may
// hold no rows, only walking, or only still samples) and may come out empty.
// `block_header`: for a checked block (TextIs::kCheckedBlock) with a header, the file's
// header line, so that `text` holds the block's lines alone and is parsed where it lies.
// `t_origin_ns`: for a checked block, the time its t_s count from (the file's first row's,
// so that its times are the whole file's); null: its own first row's.
Recording Parse(std::string_view text, const std::string& name, const CsvReadOptions& options,
                const CsvFile* file, CsvReadReport* report,
                TextIs text_is = TextIs::kWholeFile, std::string_view block_header = {},
                const std::int64_t* t_origin_ns = nullptr) {
  const bool whole_file = text_is == TextIs::kWholeFile;
  const bool header_apart = !whole_file && options.header;
  const auto fail = [&name](const std::string& what) { throw InputError(name, 0, "", what); };
  options.Validate();
  if (text.empty() && !header_apart) fail("empty file");

  ChunkPlan plan = PlanChunks(text, options.threads, file);
  RefuseNonText(text, plan.has_nul(), name);
  const std::size_t header_begin = header_apart ? 0 : Utf8BomLength(text);
  if (!header_apart && OnlyBlankLinesFrom(text, header_begin)) fail("empty file");

  // Line 1: the header (or the block's header line), or (--no-header) the first data row,
  // whose fields are counted; the data start after the header.
  const std::string_view line_1_text = header_apart ? block_header : text;
  const std::size_t line_1_begin = Utf8BomLength(line_1_text);
  const std::size_t header_end =
      std::min(line_1_text.find('\n', line_1_begin), line_1_text.size());
  std::string_view header = line_1_text.substr(line_1_begin, header_end - line_1_begin);
  if (!header.empty() && header.back() == '\r') header.remove_suffix(1);
  if (options.header) CheckHeaderIsText(header, name);
  const CsvColumns columns = ParseColumns(header, name, options);
  const bool header_in_text = options.header && !header_apart;
  const std::size_t first_data_line = header_in_text ? 2 : 1;
  const std::size_t data_begin =
      !header_in_text ? header_begin : std::min(header_end + 1, text.size());
  if (OnlyBlankLinesFrom(text, data_begin)) {
    if (!whole_file) return Recording{};
    fail("no data rows (the file holds only a header)");
  }

  // The data start at line 2 (1 without a header), inside chunk 0 or, for a header
  // longer than a chunk, in a later one.
  const std::size_t row_capacity = PlaceRows(data_begin, first_data_line, plan);
  const std::size_t chunk_count = plan.chunk_count();
  Recording recording;
  recording.source = name;
  ResizeLarge(recording.t_s, row_capacity, options.threads);
  const bool keep_f32_gyro = options.keep_gyro && options.float32_gyro;
  const bool keep_f64_gyro = options.keep_gyro && !options.float32_gyro;
  if (keep_f32_gyro) ResizeLarge(recording.gyro_f32_rad_s, row_capacity, options.threads);
  if (keep_f64_gyro) ResizeLarge(recording.gyro_rad_s, row_capacity, options.threads);
  const bool keep_accel = columns.has_accel && options.keep_accel;
  if (keep_accel) ResizeLarge(recording.accel_m_s2, row_capacity, options.threads);
  const RowDestination out{recording.t_s.data(),
                           keep_f64_gyro ? recording.gyro_rad_s.data() : nullptr,
                           keep_f32_gyro ? recording.gyro_f32_rad_s.data() : nullptr,
                           keep_accel ? recording.accel_m_s2.data() : nullptr};

  recording.t_origin_ns = t_origin_ns != nullptr
                              ? *t_origin_ns
                              : FindTimeOrigin(text, data_begin, columns, options);
  const RowParser rows(text, name, columns, options, recording.t_origin_ns, first_data_line);
  std::vector<ChunkResult> results(chunk_count);
  const std::vector<std::exception_ptr> errors = RunPerChunk(chunk_count, [&](std::size_t c) {
    ChunkCursor cursor{plan.first_line[c], plan.first_row[c],
                       -std::numeric_limits<double>::infinity()};
    const auto visit = [&](const char* block, const char* block_end, std::size_t block_offset) {
      return rows.ParseLines(block, block_end, block_offset, cursor, out, results[c]);
    };
    const std::size_t begin = plan.begin[c], end = plan.begin[c + 1];
    if (file != nullptr) {
      file->ForEachLineBlock(begin, end, visit);
    } else {
      visit(text.data() + begin, text.data() + end, begin);
    }
  });

  // The first problem in file order: a chunk's own, or t going back across a seam. Each
  // chunk's rows start at its first line's row; rows dropped before it (--nonfinite drop)
  // leave a hole that its rows are moved down over.
  std::size_t row_count = 0;
  ChunkResult largest;
  CsvReadReport found;
  for (std::size_t c = 0; c < chunk_count; ++c) {
    const ChunkResult& result = results[c];
    if (c > 0 && row_count > 0 && result.rows > 0) {
      const double t_s = recording.t_s[plan.first_row[c]];
      const double previous_t_s = recording.t_s[row_count - 1];
      if (!(t_s > previous_t_s)) {
        FailTimeNotIncreasing(name, result.first_row_line, t_s, previous_t_s);
      }
    }
    if (errors[c]) std::rethrow_exception(errors[c]);
    // A chunk ends early only at the blank lines that end the data: later ones are empty.
    if (result.rows > 0 && plan.first_row[c] != row_count) {
      MoveRowsDown(recording, plan.first_row[c], result.rows, row_count);
    }
    row_count += result.rows;
    if (result.dropped_rows > 0 && found.nonfinite_rows_dropped == 0) {
      found.first_dropped_line = result.first_dropped_line;
    }
    found.nonfinite_rows_dropped += result.dropped_rows;
    if (result.largest_gyro_abs > largest.largest_gyro_abs) largest = result;
  }
  if (report != nullptr) *report = found;
  if (row_count == 0 && !whole_file) return Recording{};
  if (row_count == 0) {
    // Every row had NaN or inf (--nonfinite drop): nothing is left to read, which is the
    // file's problem, not a zero-length recording for the caller to trip over.
    throw InputError(name, found.first_dropped_line, "",
                     "every data row has NaN or inf in a column used (" +
                         std::to_string(found.nonfinite_rows_dropped) +
                         " dropped by --nonfinite drop): no samples are left");
  }
  // A checked block too: its largest reading above the limit is the file's, and the
  // blocks' read is the first to parse the rates when the first read took the times alone.
  CheckGyroPlausible(name, options.gyro_unit, largest);
  recording.t_s.resize(row_count);
  if (whole_file && options.rate_hz == 0.0) {
    CheckSampleIntervalPlausible(name, options.time_unit, recording.t_s);
  }
  if (keep_f32_gyro) recording.gyro_f32_rad_s.resize(row_count);
  if (keep_f64_gyro) recording.gyro_rad_s.resize(row_count);
  if (keep_accel) recording.accel_m_s2.resize(row_count);
  return recording;
}

// Parse, and with CsvReadOptions::check_rates false, any problem reported as the checked
// read reports it: the quick read skipped fields that may hold an earlier one (or, for a
// row it cannot split, a more telling one), so the checked read names the first in file
// order.
Recording ParseReportingAsChecked(std::string_view text, const std::string& name,
                                  const CsvReadOptions& options, const CsvFile* file,
                                  CsvReadReport* report) {
  if (options.check_rates) return Parse(text, name, options, file, report);
  try {
    return Parse(text, name, options, file, report);
  } catch (const InputError&) {
    CsvReadOptions checked = options;
    checked.check_rates = true;
    Parse(text, name, checked, file, report);
    throw;  // the checked read found nothing: the quick read's own message, then
  }
}

}  // namespace

GyroUnit ParseGyroUnit(std::string_view text) {
  if (text == "rad/s" || text == "rad_s") return GyroUnit::kRadPerSecond;
  if (text == "deg/s" || text == "deg_s") return GyroUnit::kDegPerSecond;
  throw UsageError("--gyro-unit: '" + Printable(text) +
                   "' is not a known unit; use rad/s or deg/s");
}

void CsvReadOptions::Validate() const {
  if (!check_rates && (keep_gyro || keep_accel || nonfinite != NonFinitePolicy::kRefuse)) {
    // A caller's mistake, not the user's: the quick read keeps no rate and drops no row.
    throw std::invalid_argument(
        "CsvReadOptions: check_rates false needs keep_gyro and keep_accel false and "
        "--nonfinite refuse");
  }
  // --rate: an IMU's rate (kMinSampleIntervalS, kMaxSampleIntervalS), or 0 for a t column.
  if (rate_hz != 0.0 &&
      !(rate_hz >= 1.0 / kMaxSampleIntervalS && rate_hz <= 1.0 / kMinSampleIntervalS)) {
    throw UsageError("--rate: " + FormatNumber(rate_hz) +
                     " Hz is not an IMU's sample rate (1 Hz to 10 kHz)");
  }
}

CsvReadOptions ParseCsvReadOptions(const CsvReadWords& words, int threads) {
  CsvReadOptions options;
  options.threads = threads;
  options.gyro_unit = ParseGyroUnit(words.gyro_unit);
  options.axes = AxisMapping::Parse(words.axes);
  options.time_unit = ParseTimeUnit(words.time_unit);
  options.rate_hz = words.rate_hz;
  options.columns = CsvColumnChoice::Parse(words.columns);
  options.header = words.header;
  options.nonfinite = ParseNonFinitePolicy(words.nonfinite);
  options.Validate();
  return options;
}

const char* GyroUnitName(GyroUnit unit) {
  return unit == GyroUnit::kDegPerSecond ? "deg/s" : "rad/s";
}

NonFinitePolicy ParseNonFinitePolicy(std::string_view text) {
  if (text == "refuse") return NonFinitePolicy::kRefuse;
  if (text == "drop") return NonFinitePolicy::kDrop;
  throw UsageError("--nonfinite: '" + Printable(text) + "' is not a policy; use refuse or drop");
}

const char* NonFinitePolicyName(NonFinitePolicy policy) {
  return policy == NonFinitePolicy::kDrop ? "drop" : "refuse";
}

Recording ParseRecordingCsv(std::string_view text, const std::string& name,
                            const CsvReadOptions& options, CsvReadReport* report) {
  return ParseReportingAsChecked(text, name, options, nullptr, report);
}

namespace internal {

Recording ParseCheckedBlockCsv(std::string_view header, std::string_view lines,
                               const std::string& name, const CsvReadOptions& options,
                               const std::int64_t* t_origin_ns) {
  return Parse(lines, name, options, nullptr, nullptr, TextIs::kCheckedBlock, header,
               t_origin_ns);
}

}  // namespace internal

Recording ReadRecordingCsv(const std::string& path, const CsvReadOptions& options,
                           CsvReadReport* report) {
  try {
    const CsvFile file(path);
    return ParseReportingAsChecked(file.view(), path, options, file.mapped() ? &file : nullptr,
                                   report);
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
