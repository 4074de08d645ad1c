// Counting lines and cutting a file into chunks across threads (csv_chunks.h).
#include "io/csv_chunks.h"

#include <algorithm>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace shankcal::internal::csv {
namespace {

// Below this many bytes per thread, a second thread costs more than it saves.
constexpr std::size_t kMinBytesPerChunk = std::size_t{4} << 20;

}  // namespace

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

bool ChunkPlan::has_nul() const {
  return std::any_of(scans.begin(), scans.end(), [](const TextScan& scan) { return scan.has_nul; });
}

ChunkPlan PlanChunks(std::string_view text, int threads, const CsvFile* file) {
  const std::size_t size = text.size();
  const std::size_t chunk_count = std::clamp<std::size_t>(
      size / kMinBytesPerChunk, 1, static_cast<std::size_t>(std::max(1, threads)));
  ChunkPlan plan;
  // Each chunk starts just after a line end.
  plan.begin = {0};
  for (std::size_t c = 1; c < chunk_count; ++c) {
    const std::size_t nominal = c * size / chunk_count;
    const std::size_t split = text.find('\n', std::max(nominal, plan.begin.back()));
    plan.begin.push_back(split == std::string_view::npos ? size : split + 1);
  }
  plan.begin.push_back(size);

  plan.scans.resize(chunk_count);
  for (const std::exception_ptr& error : RunPerChunk(chunk_count, [&](std::size_t c) {
         const std::size_t begin = plan.begin[c], end = plan.begin[c + 1];
         if (file == nullptr) {
           plan.scans[c] = ScanText(text.data() + begin, text.data() + end);
           return;
         }
         TextScan& scan = plan.scans[c];
         file->ForEachBlock(begin, end, [&scan](const char* block, const char* block_end) {
           const TextScan part = ScanText(block, block_end);
           scan.newlines += part.newlines;
           scan.has_nul = scan.has_nul || part.has_nul;
         });
       })) {
    if (error) std::rethrow_exception(error);
  }
  return plan;
}

std::size_t PlaceRows(std::size_t data_begin, std::size_t first_data_line, ChunkPlan& plan) {
  const std::size_t chunk_count = plan.chunk_count();
  plan.first_line.resize(chunk_count);
  plan.first_row.resize(chunk_count);
  std::size_t newlines_before = 0;
  for (std::size_t c = 0; c < chunk_count; ++c) {
    plan.first_line[c] = std::max<std::size_t>(1 + newlines_before, first_data_line);
    plan.first_row[c] = plan.first_line[c] - first_data_line;
    newlines_before += plan.scans[c].newlines;
    plan.begin[c] = std::max(plan.begin[c], data_begin);
    plan.begin[c + 1] = std::max(plan.begin[c + 1], data_begin);
  }
  return newlines_before + 1;
}

}  // namespace shankcal::internal::csv
