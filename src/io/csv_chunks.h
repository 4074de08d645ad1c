// Chunk planning for the CSV reader: a large file is parsed on --threads threads, each on
// a chunk of whole lines. Before any chunk is parsed, one SIMD pass counts each chunk's
// newlines (and spots NUL bytes), so that every chunk knows its first file line and its
// first row, and the rows land in place without a merge. The result, and the first error
// reported, are the same for any thread count.
#pragma once

#include <cstddef>
#include <exception>
#include <string_view>
#include <vector>

#include "core/parallel_for.h"
#include "io/csv_file.h"

namespace shankcal::internal::csv {

// Newlines in some text, and whether a NUL byte is among it, found in one pass.
struct TextScan {
  std::size_t newlines = 0;
  bool has_nul = false;
};

TextScan ScanText(const char* begin, const char* end);

struct ChunkPlan {
  // Chunk c is the bytes [begin[c], begin[c + 1]) of the text; chunk_count() + 1 offsets.
  std::vector<std::size_t> begin;
  std::vector<TextScan> scans;  // one per chunk
  // Filled by PlaceRows: chunk c's first data line is file line first_line[c] (1-based),
  // and its first row is row first_row[c].
  std::vector<std::size_t> first_line;
  std::vector<std::size_t> first_row;

  std::size_t chunk_count() const { return scans.size(); }
  bool has_nul() const;
};

// Cuts `text` (not empty) into chunks of whole lines, at most `threads` of them and at
// least 4 MB each, and scans each on its own thread: with pread through `file` when the
// text is its mapping, else in memory (`file` null). Throws the first read error in chunk
// order.
ChunkPlan PlanChunks(std::string_view text, int threads, const CsvFile* file);

// Given that the data rows start at byte `data_begin`, file line `first_data_line` (2
// after a header, 1 without), moves the chunk bounds to or past it (chunks before it hold
// no rows), fills first_line and first_row, and returns how many rows the chunks can hold
// at most: every data line is a row, and the last may lack its line end.
std::size_t PlaceRows(std::size_t data_begin, std::size_t first_data_line, ChunkPlan& plan);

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

}  // namespace shankcal::internal::csv
