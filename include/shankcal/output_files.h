// Outputs are written atomically: a failed or killed run never leaves a half-written file
// and never replaces an input.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace shankcal {

// Checks, before any work, that `path` can be written: its directory exists and is
// writable, it is not a directory, and it is none of `inputs`. Throws OutputError naming
// `option` (for example "--out").
void CheckOutputPath(const std::string& path, const std::string& option,
                     const std::vector<std::string>& inputs);

// Collects a file's content in a temporary file beside the target; Commit() flushes it to
// disk and renames it over the target. Destroyed without Commit(), it removes the
// temporary file and leaves the target untouched.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Write(std::string_view text);
  void Commit();
  const std::string& path() const { return path_; }

 private:
  void Flush();
  std::string path_;
  std::string temporary_path_;
  int fd_ = -1;
  std::string buffer_;
  bool committed_ = false;
};

}  // namespace shankcal
