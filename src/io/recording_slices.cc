// Slices of a recording file (src/io/recording_slices.h).
#include "io/recording_slices.h"

#include <algorithm>
#include <exception>
#include <fstream>
#include <optional>
#include <vector>

#include <sys/stat.h>

#include "core/parallel_for.h"
#include "shankcal/errors.h"

namespace shankcal::internal {

namespace {

// Where the slices lie in the file.
struct SlicePlan {
  std::string path;
  std::string header;  // line 1 with its line end, when it is the header; else empty
  std::size_t size = 0, data_begin = 0, slice_bytes = 0;
  std::size_t whole = 0;  // slices that would cover the data
  std::size_t count = 0;  // slices read

  // Consecutive slices when they cover the file, else spread from its start to its end.
  std::size_t Offset(std::size_t i) const {
    const std::size_t data_size = size - data_begin;
    return data_begin + (count == whole ? i * slice_bytes
                         : count > 1    ? i * ((data_size - slice_bytes) / (count - 1))
                                        : 0);
  }
};

// Slice i as a small recording; nothing when the reader refuses it or it holds no whole
// line.
std::optional<Recording> ReadSlice(std::ifstream& in, const SlicePlan& plan, std::size_t i,
                                   const CsvReadOptions& read) {
  const std::size_t offset = plan.Offset(i);
  std::string buffer(std::min(plan.slice_bytes, plan.size - offset), '\0');
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  buffer.resize(static_cast<std::size_t>(in.gcount()));
  // Whole lines only: from after the first line end (unless at the data's start) to
  // the last one (unless at the file's end).
  std::size_t begin = 0;
  if (offset > plan.data_begin) {
    const std::size_t first_end = buffer.find('\n');
    if (first_end == std::string::npos) return std::nullopt;
    begin = first_end + 1;
  }
  std::size_t end = buffer.size();
  if (offset + buffer.size() < plan.size) {
    const std::size_t last_end = buffer.rfind('\n');
    if (last_end == std::string::npos || last_end < begin) return std::nullopt;
    end = last_end + 1;
  }
  if (end <= begin) return std::nullopt;
  const std::string text = plan.header + buffer.substr(begin, end - begin);
  try {
    return ParseRecordingCsv(text, plan.path, read);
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
  SlicePlan plan;
  plan.path = path;
  plan.size = static_cast<std::size_t>(info.st_size);
  // Line 1 (with a BOM, if any) goes before every slice when it is the header.
  if (options.header) {
    std::getline(first_in, plan.header);
    if (!first_in) return 0;
    plan.header.push_back('\n');
  }
  plan.data_begin = plan.header.size();
  if (plan.size <= plan.data_begin || slices.max_slices == 0 || slices.slice_bytes == 0) {
    return 0;
  }
  const std::size_t data_size = plan.size - plan.data_begin;
  plan.slice_bytes = std::min(slices.slice_bytes, data_size);
  plan.whole = (data_size + plan.slice_bytes - 1) / plan.slice_bytes;
  plan.count = std::min(slices.max_slices, plan.whole);
  CsvReadOptions read = options;
  read.keep_accel = true;
  read.threads = 1;
  // Up to `threads` slices are read at once, each by its own thread and stream, then
  // visited in file order: the visits are those of a one-by-one read, and at most
  // `threads` slices are held. An error other than the reader's refusal (out of memory)
  // is rethrown here, as a one-by-one read would throw it.
  const std::size_t batch = static_cast<std::size_t>(std::max(1, options.threads));
  std::vector<std::ifstream> streams;
  streams.push_back(std::move(first_in));
  for (std::size_t t = 1; t < batch; ++t) streams.emplace_back(path, std::ios::binary);
  std::size_t visited = 0;
  for (std::size_t i = 0; i < plan.count; i += batch) {
    const std::size_t in_batch = std::min(batch, plan.count - i);
    std::vector<std::optional<Recording>> read_slices(in_batch);
    std::vector<std::exception_ptr> errors(in_batch);
    ParallelForBlocks(in_batch, static_cast<int>(in_batch), [&](std::size_t b, std::size_t e) {
      for (std::size_t j = b; j < e; ++j) {
        if (!streams[j]) continue;
        try {
          read_slices[j] = ReadSlice(streams[j], plan, i + j, read);
        } catch (...) {
          errors[j] = std::current_exception();
        }
      }
    });
    for (std::size_t j = 0; j < in_batch; ++j) {
      if (errors[j]) std::rethrow_exception(errors[j]);
      if (!read_slices[j]) continue;
      ++visited;
      if (!visit(*read_slices[j])) return visited;
    }
  }
  return visited;
}

}  // namespace shankcal::internal
