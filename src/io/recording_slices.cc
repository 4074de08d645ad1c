// Slices of a recording file (src/io/recording_slices.h).
#include "io/recording_slices.h"

#include <algorithm>
#include <fstream>

#include <sys/stat.h>

#include "shankcal/errors.h"

namespace shankcal::internal {

std::size_t ForEachRecordingSlice(const std::string& path, const CsvReadOptions& options,
                                  const std::function<bool(const Recording&)>& visit,
                                  const SliceOptions& slices) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  const std::size_t size = static_cast<std::size_t>(info.st_size);
  // Line 1 (with a BOM, if any) goes before every slice when it is the header.
  std::string header;
  if (options.header) {
    std::getline(in, header);
    if (!in) return 0;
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
  std::string buffer;
  std::size_t visited = 0;
  for (std::size_t i = 0; i < count; ++i) {
    // Consecutive slices when they cover the file, else spread from its start to its end.
    const std::size_t offset =
        data_begin + (count == whole ? i * slice_bytes
                      : count > 1    ? i * ((data_size - slice_bytes) / (count - 1))
                                     : 0);
    buffer.assign(std::min(slice_bytes, size - offset), '\0');
    in.clear();
    in.seekg(static_cast<std::streamoff>(offset));
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    buffer.resize(static_cast<std::size_t>(in.gcount()));
    // Whole lines only: from after the first line end (unless at the data's start) to
    // the last one (unless at the file's end).
    std::size_t begin = 0;
    if (offset > data_begin) {
      const std::size_t first_end = buffer.find('\n');
      if (first_end == std::string::npos) continue;
      begin = first_end + 1;
    }
    std::size_t end = buffer.size();
    if (offset + buffer.size() < size) {
      const std::size_t last_end = buffer.rfind('\n');
      if (last_end == std::string::npos || last_end < begin) continue;
      end = last_end + 1;
    }
    if (end <= begin) continue;
    const std::string text = header + buffer.substr(begin, end - begin);
    Recording slice;
    try {
      slice = ParseRecordingCsv(text, path, read);
    } catch (const InputError&) {
      continue;
    }
    ++visited;
    if (!visit(slice)) break;
  }
  return visited;
}

}  // namespace shankcal::internal
