// Consecutive blocks of a recording file's lines, each parsed as a small recording
// (internal): for `calibrate --low-memory`, which reads a file's times first (the whole
// file's read, with every check) and its rates afterwards block by block, so that it
// never holds every rate of a week at once (README, "A week in bounded memory").
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "shankcal/csv_reader.h"
#include "shankcal/recording.h"

namespace shankcal::internal {

// Reads the data lines of `path` in consecutive blocks of whole lines (about block_bytes
// each, every line in exactly one), parses each with `options` (each on one thread, up to
// options.threads blocks at once) and calls visit(block) on each in file order, on the
// calling thread. The blocks' rows, in order, are the whole file's rows (the same rows
// dropped with --nonfinite drop); their times count from each block's first row. Returns
// the number of rows visited. Throws InputError naming `path` when it cannot be read. A
// block that does not parse, or a gyro reading that no body-worn gyro makes, is reported
// as the whole file's read reports it (its first problem, by the file's line and column):
// the first read may have checked the times alone (CsvReadOptions::check_rates false).
// When the whole file then reads, it changed since, and the error says so.
// With `times_from_file_start` (not with --rate), every block's times count from the
// file's first row instead (t_origin_ns the file's, t_s the whole file's read's): a read of
// the file in one pass (`calibrate --low-memory`, "A week in bounded memory").
std::size_t ForEachRecordingBlock(const std::string& path, const CsvReadOptions& options,
                                  const std::function<void(const Recording&)>& visit,
                                  std::size_t block_bytes = std::size_t{8} << 20,
                                  bool times_from_file_start = false);

// The reader's parse of `lines`, a block of a file's data lines that the whole file's
// read has already checked, read with `header` (the file's header line; empty with
// --no-header) where they lie: without the checks that need the whole file's times or
// rows (the sample interval's plausibility, rows left); empty when the block holds no row.
// Its lines count from 1 (messages name them so). Defined by the reader (csv_reader.cc).
// `t_origin_ns`: the time its times count from (null: its first row's).
Recording ParseCheckedBlockCsv(std::string_view header, std::string_view lines,
                               const std::string& name, const CsvReadOptions& options,
                               const std::int64_t* t_origin_ns = nullptr);

// Reads `path` whole, checked and keeping nothing, and throws its first problem as the
// whole file's read reports it (by the file's line and column); when it reads without one,
// throws that the file changed while it was read, with `what` a block's read found.
[[noreturn]] void FailAsTheWholeFileReads(const std::string& path, const CsvReadOptions& options,
                                          const std::string& what);

}  // namespace shankcal::internal
