// Opening, mapping and reading a recording (csv_file.h).
#include "io/csv_file.h"

#include <cerrno>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "shankcal/errors.h"

namespace shankcal::internal::csv {
namespace {

[[noreturn]] void FailToOpen(const std::string& path, int error_number) {
  throw InputError(path, 0, "", std::string("cannot open: ") + std::strerror(error_number));
}

}  // namespace

CsvFile::CsvFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) FailToOpen(path, errno);
  // The destructor does not run for a constructor that throws: close here.
  struct stat info {};
  if (::fstat(fd_, &info) != 0 || S_ISDIR(info.st_mode)) {
    const int error_number = S_ISDIR(info.st_mode) ? EISDIR : errno;
    ::close(fd_);
    FailToOpen(path, error_number);
  }
  if (S_ISREG(info.st_mode) && info.st_size > 0) {
    const auto size = static_cast<std::size_t>(info.st_size);
    void* mapped = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd_, 0);
    if (mapped != MAP_FAILED) {
      mapped_ = static_cast<const char*>(mapped);
      mapped_size_ = size;
      return;
    }
    // Some file systems cannot map; reading still works.
  }
  ReadAll();
}

CsvFile::~CsvFile() {
  if (mapped_ != nullptr) ::munmap(const_cast<char*>(mapped_), mapped_size_);
  ::close(fd_);
}

void CsvFile::ReadAt(std::size_t offset, std::size_t count, char* out) const {
  std::size_t done = 0;
  while (done < count) {
    const ssize_t got = ::pread(fd_, out + done, count - done, static_cast<off_t>(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      throw InputError(path_, 0, "", std::string("cannot read: ") + std::strerror(errno));
    }
    if (got == 0) {
      throw InputError(path_, 0, "",
                       "the file became shorter while it was read (another program "
                       "truncating or rewriting it?)");
    }
    done += static_cast<std::size_t>(got);
  }
}

void CsvFile::ReadAll() {
  char chunk[1 << 16];
  while (true) {
    const ssize_t got = ::read(fd_, chunk, sizeof chunk);
    if (got == 0) return;
    if (got < 0) {
      if (errno == EINTR) continue;
      const int error_number = errno;
      ::close(fd_);
      throw InputError(path_, 0, "", std::string("cannot read: ") + std::strerror(error_number));
    }
    read_.append(chunk, static_cast<std::size_t>(got));
  }
}

}  // namespace shankcal::internal::csv
