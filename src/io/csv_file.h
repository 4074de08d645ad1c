// File access for the CSV reader: the one place that opens, maps and preads a recording,
// and turns every failure to do so into an InputError naming the file. The rest of the
// reader sees the bytes as a string_view, and asks this class for blocks of them by byte
// offset.
//
// A regular file is mapped, for the header, the checks and the messages, which look at a
// few of its pages; the rows are read with pread, a block at a time into one small buffer
// per thread. Faulting in a mapping page by page costs more than the parse on some
// virtualised machines (measured: 1-thread parse 290 MB/s mapped, more than 1 GB/s from
// memory), and the file is then never resident as a whole: peak RSS is the samples plus
// about 1 MB per thread. Other files (pipes, /dev/stdin) are read into memory. A file
// truncated by another process while it is read is reported (ReadAt); a recording being
// appended to is safe, since only its length at opening is read.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace shankcal::internal::csv {

class CsvFile {
 public:
  // Throws InputError naming `path` when it cannot be opened or read.
  explicit CsvFile(const std::string& path);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  // The whole file: the mapping, or the bytes read into memory.
  std::string_view view() const {
    return mapped_ != nullptr ? std::string_view(mapped_, mapped_size_) : read_;
  }
  // ForEachBlock and ForEachLineBlock need a mapped file; bytes read into memory are
  // parsed where they are.
  bool mapped() const { return mapped_ != nullptr; }

  // Calls visit(block, block_end) on the bytes [begin, end) of view() (byte offsets), read
  // with pread a block at a time: nothing of the mapping is touched.
  template <typename Visit>
  void ForEachBlock(std::size_t begin, std::size_t end, const Visit& visit) const {
    std::vector<char> buffer(kBlockBytes);
    for (std::size_t at = begin; at != end;) {
      const std::size_t count = std::min(buffer.size(), end - at);
      ReadAt(at, count, buffer.data());
      visit(buffer.data(), buffer.data() + count);
      at += count;
    }
  }

  // Calls visit(block, block_end, block_offset) on the bytes [begin, end) of view() in
  // blocks of whole lines read with pread into one buffer (a line longer than the buffer
  // grows it), until visit returns false. block_offset is where the block's first byte is
  // in view(). The last block may end without a line end, at `end`.
  template <typename Visit>
  void ForEachLineBlock(std::size_t begin, std::size_t end, const Visit& visit) const {
    std::vector<char> buffer(kBlockBytes);
    std::size_t kept = 0;  // bytes of a partial line at the buffer's start
    std::size_t read_to = begin;
    while (true) {
      if (kept == buffer.size()) buffer.resize(2 * buffer.size());
      const std::size_t wanted = std::min(buffer.size() - kept, end - read_to);
      ReadAt(read_to, wanted, buffer.data() + kept);
      read_to += wanted;
      const std::size_t filled = kept + wanted;
      const std::size_t block_offset = read_to - filled;
      if (read_to == end) {
        if (filled > 0) visit(buffer.data(), buffer.data() + filled, block_offset);
        return;
      }
      const auto* last_newline = static_cast<const char*>(::memrchr(buffer.data(), '\n', filled));
      if (last_newline == nullptr) {
        kept = filled;
        continue;
      }
      const std::size_t whole = static_cast<std::size_t>(last_newline + 1 - buffer.data());
      if (!visit(buffer.data(), buffer.data() + whole, block_offset)) return;
      kept = filled - whole;
      std::memmove(buffer.data(), buffer.data() + whole, kept);
    }
  }

 private:
  static constexpr std::size_t kBlockBytes = std::size_t{1} << 20;

  // Copies the `count` bytes at byte `offset` of the file into `out`, with pread. Throws
  // InputError when the file cannot be read, or has become shorter since it was opened
  // (another program truncating it).
  void ReadAt(std::size_t offset, std::size_t count, char* out) const;
  void ReadAll();

  std::string path_;
  int fd_ = -1;
  const char* mapped_ = nullptr;
  std::size_t mapped_size_ = 0;
  std::string read_;
};

}  // namespace shankcal::internal::csv
