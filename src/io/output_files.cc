#include "shankcal/output_files.h"

#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "shankcal/errors.h"

namespace shankcal {
namespace {

std::string DirectoryOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// Temporary files are named ".NAME.tmp.PID.XXXXXX" beside NAME: hidden, never mistaken for
// an output, and traceable to the process that wrote them.
std::string TemporaryPrefix(const std::string& path) {
  return "." + std::filesystem::path(path).filename().string() + ".tmp.";
}

// A process killed while writing (SIGKILL, power loss) cannot remove its temporary file.
// The next writer of the same output removes those whose process no longer runs on this
// machine. A live writer's file is left alone, so concurrent runs do not interfere.
void RemoveStaleTemporaries(const std::string& path) {
  const std::string directory = DirectoryOf(path);
  const std::string prefix = TemporaryPrefix(path);
  DIR* dir = ::opendir(directory.c_str());
  if (dir == nullptr) return;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    if (dot == 0 || dot == std::string::npos || dot + 7 != rest.size()) continue;
    char* digits_end = nullptr;
    const long pid = std::strtol(rest.c_str(), &digits_end, 10);
    if (digits_end != rest.c_str() + dot || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    ::unlink((directory + "/" + name).c_str());
  }
  ::closedir(dir);
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace

void CheckOutputPath(const std::string& path, const std::string& option,
                     const std::vector<std::string>& inputs) {
  if (path.empty()) throw OutputError(option + ": empty output path");
  const std::string directory = DirectoryOf(path);
  struct stat info {};
  if (::stat(directory.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    throw OutputError(option + " " + path + ": directory '" + directory + "' does not exist");
  }
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) {
    throw OutputError(option + " " + path + ": is a directory");
  }
  for (const std::string& input : inputs) {
    if (SameFile(path, input)) {
      throw OutputError(option + " " + path + ": is the input file; refusing to overwrite it");
    }
  }
  // access(W_OK) says yes to root everywhere, and knows nothing of read-only file systems
  // or of /proc: creating (and removing) the temporary file is the only sure test.
  std::string probe = directory + "/" + TemporaryPrefix(path) + std::to_string(::getpid()) +
                      ".XXXXXX";
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    const int error_number = errno;
    throw OutputError(option + " " + path + ": directory '" + directory + "' is not writable (" +
                      std::strerror(error_number) + ")");
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  RemoveStaleTemporaries(path_);
  std::string pattern = DirectoryOf(path_) + "/" + TemporaryPrefix(path_) +
                        std::to_string(::getpid()) + ".XXXXXX";
  fd_ = ::mkstemp(pattern.data());
  if (fd_ < 0) throw OutputError(path_ + ": cannot create a temporary file: " + std::strerror(errno));
  temporary_path_ = pattern;
  buffer_.reserve(1 << 20);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temporary_path_.empty()) ::unlink(temporary_path_.c_str());
}

void AtomicFileWriter::Write(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= (1 << 20)) Flush();
}

void AtomicFileWriter::Flush() {
  std::size_t written = 0;
  while (written < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + written, buffer_.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(path_ + ": write failed: " + std::strerror(errno));
    }
    written += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void AtomicFileWriter::Commit() {
  Flush();
  // Files from mkstemp are 0600; outputs get the usual permissions.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, 0666 & ~mask);
  if (::fsync(fd_) != 0) throw OutputError(path_ + ": fsync failed: " + std::strerror(errno));
  ::close(fd_);
  fd_ = -1;
  if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0) {
    throw OutputError(path_ + ": cannot rename the finished file into place: " +
                      std::strerror(errno));
  }
  committed_ = true;
  // Make the rename itself durable, so a crash right after a successful run cannot lose it.
  const int directory_fd = ::open(DirectoryOf(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory_fd >= 0) {
    ::fsync(directory_fd);
    ::close(directory_fd);
  }
}

}  // namespace shankcal
