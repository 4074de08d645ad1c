// Slices of a recording file (src/io/recording_slices.h).
#include "io/recording_slices.h"

#include <algorithm>
#include <fstream>
#include <optional>
#include <vector>

#include <sys/stat.h>

#include "core/parallel_for.h"
#include "shankcal/errors.h"

namespace shankcal::internal {

namespace {

// Slice i of `count` as a small recording; nothing when the reader refuses it or it
// holds no whole line.
std::optional<Recording> ReadSlice(std::ifstream& in, const std::string& path,
                                   const std::string& header, std::size_t size,
                                   std::size_t data_begin, std::size_t slice_bytes,
                                   std::size_t whole, std::size_t count, std::size_t i,
                                   const CsvReadOptions& read) {
  const std::size_t data_size = size - data_begin;
  // Consecutive slices when they cover the file, else spread from its start to its end.
  const std::size_t offset =
      data_begin + (count == whole ? i * slice_bytes
                    : count > 1    ? i * ((data_size - slice_bytes) / (count - 1))
                                   : 0);
  std::string buffer(std::min(slice_bytes, size - offset), '\0');
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  buffer.resize(static_cast<std::size_t>(in.gcount()));
  // Whole lines only: from after the first line end (unless at the data's start) to
  // the last one (unless at the file's end).
  std::size_t begin = 0;
  if (offset > data_begin) {
    const std::size_t first_end = buffer.find('\n');
    if (first_end == std::string::npos) return std::nullopt;
    begin = first_end + 1;
  }
  std::size_t end = buffer.size();
  if (offset + buffer.size() < size) {
    const std::size_t last_end = buffer.rfind('\n');
    if (last_end == std::string::npos || last_end < begin) return std::nullopt;
    end = last_end + 1;
  }
  if (end <= begin) return std::nullopt;
  const std::string text = header + buffer.substr(begin, end - begin);
  try {
    return ParseRecordingCsv(text, path, read);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

}  // namespace

std::size_t ForEachRecordingSlice(const std::string& path, const CsvReadOptions& options,
                                  const std::function<bool(const Recording&)>& visit,
                                  const SliceOptions& slices) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return 0;
  std::ifstream first_in(path, std::ios::binary);
  if (!first_in) return 0;
  const std::size_t size = static_cast<std::size_t>(info.st_size);
  // Line 1 (with a BOM, if any) goes before every slice when it is the header.
  std::string header;
  if (options.header) {
    std::getline(first_in, header);
    if (!first_in) return 0;
    header.push_back('\n');
  }
  const std::size_t data_begin = header.size();
  if (size <= data_begin || slices.max_slices == 0 || slices.slice_bytes == 0) return 0;
  const std::size_t data_size = size - data_begin;
  const std::size_t slice_bytes = std::min(slices.slice_bytes, data_size);
  const std::size_t whole = (data_size + slice_bytes - 1) / slice_bytes;
  const std::size_t count = std::min(slices.max_slices, whole);
  CsvReadOptions read = options;
  read.keep_accel = true;
  read.threads = 1;
  // Up to `threads` slices are read at once, each by its own thread and stream, then
  // visited in file order: the visits are those of a one-by-one read, and at most
  // `threads` slices are held.
  const std::size_t batch = static_cast<std::size_t>(std::max(1, options.threads));
  std::vector<std::ifstream> streams;
  streams.push_back(std::move(first_in));
  for (std::size_t t = 1; t < batch; ++t) streams.emplace_back(path, std::ios::binary);
  std::size_t visited = 0;
  for (std::size_t i = 0; i < count; i += batch) {
    const std::size_t in_batch = std::min(batch, count - i);
    std::vector<std::optional<Recording>> read_slices(in_batch);
    ParallelForBlocks(in_batch, static_cast<int>(in_batch), [&](std::size_t b, std::size_t e) {
      for (std::size_t j = b; j < e; ++j) {
        if (!streams[j]) continue;
        read_slices[j] = ReadSlice(streams[j], path, header, size, data_begin, slice_bytes,
                                   whole, count, i + j, read);
      }
    });
    for (const std::optional<Recording>& slice : read_slices) {
      if (!slice) continue;
      ++visited;
      if (!visit(*slice)) return visited;
    }
  }
  return visited;
}

}  // namespace shankcal::internal
