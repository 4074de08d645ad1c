// Consecutive blocks of a recording file (src/io/recording_blocks.h).
#include "io/recording_blocks.h"

#include <algorithm>
#include <cstdint>
#include <exception>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/parallel_for.h"
#include "shankcal/errors.h"

namespace shankcal::internal {
namespace {

// Reads the whole file again, checked (CsvReadOptions::check_rates), keeping nothing:
// throws its first problem, named by the file's line and column, as a read of the whole
// file reports it. The first read may have checked the times alone (calibrate
// --low-memory), or there may be none (its one read), so the blocks' read is the first
// to parse the rates; their messages would count lines from each block.
void ReadCheckedAgain(const std::string& path, const CsvReadOptions& options) {
  CsvReadOptions checked = options;
  checked.keep_gyro = false;
  checked.keep_accel = false;
  checked.check_rates = true;
  ReadRecordingCsv(path, checked);
}

// Cuts the `size` bytes at `text` into up to `count` pieces of whole lines of about
// `bytes` each; the last piece ends at the last line end unless `at_end` (then at the
// text's end). Returns the pieces' bounds; what follows the last is a partial line.
std::vector<std::size_t> CutLines(const char* text, std::size_t size, std::size_t count,
                                  std::size_t bytes, bool at_end) {
  const std::string_view view(text, size);
  std::vector<std::size_t> bounds = {0};
  while (bounds.size() <= count && bounds.back() < size) {
    const std::size_t from = bounds.back();
    std::size_t cut = std::min(size, from + bytes);
    if (cut < size || !at_end) {
      // Back to the last line end in the piece; past a line longer than the piece, on to
      // its end.
      std::size_t line_end = cut > from ? view.rfind('\n', cut - 1) : std::string_view::npos;
      if (line_end == std::string_view::npos || line_end < from) line_end = view.find('\n', cut);
      if (line_end == std::string_view::npos) {
        if (!at_end) break;  // a partial line: the next read completes it
        cut = size;
      } else {
        cut = line_end + 1;
      }
    }
    bounds.push_back(cut);
  }
  return bounds;
}

}  // namespace

void FailAsTheWholeFileReads(const std::string& path, const CsvReadOptions& options,
                             const std::string& what) {
  ReadCheckedAgain(path, options);
  throw InputError(path, 0, "",
                   "the file changed while it was read (a read of its rates in blocks "
                   "found: " + what + ")");
}

std::size_t ForEachRecordingBlock(const std::string& path, const CsvReadOptions& options,
                                  const std::function<void(const Recording&)>& visit,
                                  std::size_t block_bytes, bool times_from_file_start) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open for a read in blocks");
  // Line 1 (with a BOM, if any), when it is the header, is read with every block.
  std::string header;
  if (options.header) {
    std::getline(in, header);
    if (!in) FailAsTheWholeFileReads(path, options, "no header");
    header.push_back('\n');
  }
  CsvReadOptions read = options;
  read.threads = 1;
  const std::size_t batch = static_cast<std::size_t>(std::max(1, options.threads));
  block_bytes = std::max<std::size_t>(block_bytes, 1);
  // The lines not yet parsed, the last maybe partial: text[0, have). Not a std::string,
  // whose resize would zero every batch's bytes before the read overwrites them.
  std::vector<char> text;
  std::size_t have = 0, rows = 0;
  std::int64_t origin_ns = 0;
  bool origin_known = !times_from_file_start;
  bool at_end = false;
  // A batch is parsed, then visited: parsing the next batch while the caller visits this
  // one was measured slower (a week: the rates' read 7.5 s -> 8.1-8.5 s on 2 cores, both
  // parts being CPU-bound).
  while (!at_end) {
    // Fill the batch's bytes, after what is left from the last.
    const std::size_t want = batch * block_bytes;
    if (have < want) {
      if (text.size() < want) text.resize(want);
      in.read(text.data() + have, static_cast<std::streamsize>(want - have));
      have += static_cast<std::size_t>(in.gcount());
      if (in.bad()) throw InputError(path, 0, "", "cannot read in blocks");
      at_end = in.eof();
    }
    const std::vector<std::size_t> bounds = CutLines(text.data(), have, batch, block_bytes, at_end);
    const std::size_t pieces = bounds.size() - 1;
    if (pieces == 0 && !at_end) {
      block_bytes *= 2;  // a line longer than the batch: read on
      continue;
    }
    std::vector<Recording> blocks(pieces);
    std::vector<std::exception_ptr> errors(pieces);
    const auto parse = [&](std::size_t p) {
      try {
        // Parsed where the lines lie, the header apart: copying each block behind its
        // header cost a week 4.2 GB of copies into fresh pages.
        blocks[p] = ParseCheckedBlockCsv(
            header, std::string_view(text.data() + bounds[p], bounds[p + 1] - bounds[p]),
            path, read, origin_known && times_from_file_start ? &origin_ns : nullptr);
      } catch (...) {
        errors[p] = std::current_exception();
      }
    };
    // The file's first rows alone first, for the time the others count from.
    std::size_t parsed = 0;
    for (; !origin_known && parsed < pieces; ++parsed) {
      parse(parsed);
      if (!blocks[parsed].t_s.empty()) {
        origin_ns = blocks[parsed].t_origin_ns;
        origin_known = true;
      }
    }
    ParallelForBlocks(pieces - parsed, static_cast<int>(pieces - parsed),
                      [&](std::size_t first, std::size_t last) {
                        for (std::size_t p = parsed + first; p < parsed + last; ++p) parse(p);
                      });
    for (std::size_t p = 0; p < pieces; ++p) {
      if (errors[p]) {
        try {
          std::rethrow_exception(errors[p]);
        } catch (const InputError& error) {
          FailAsTheWholeFileReads(path, options, error.what());
        }
      }
      rows += blocks[p].size();
      visit(blocks[p]);
    }
    std::copy(text.begin() + static_cast<std::ptrdiff_t>(bounds.back()),
              text.begin() + static_cast<std::ptrdiff_t>(have), text.begin());
    have -= bounds.back();
    if (at_end && have > 0) at_end = false;  // cut short by the batch: go on
  }
  return rows;
}

}  // namespace shankcal::internal
