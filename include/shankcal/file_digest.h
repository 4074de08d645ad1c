// A file's SHA-256, which OUT.json records as input.sha256 so that `apply` recognises the
// recording a calibration was made from.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace shankcal {

// SHA-256 (FIPS 180-4) over bytes given in any number of pieces.
class Sha256 {
 public:
  // `use_cpu_extensions`: whether to use the CPU's SHA extensions where it has them (the
  // same digest, several times faster); false is for testing the portable code.
  explicit Sha256(bool use_cpu_extensions = true);
  void Update(const void* bytes, std::size_t size);
  // The digest of everything given, as 64 lower-case hex digits. Call once.
  std::string HexDigest();

 private:
  std::array<std::uint32_t, 8> state_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                         0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<unsigned char, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
  bool use_cpu_extensions_;

  void CompressBlocks(const unsigned char* data, std::size_t blocks);
};

// The SHA-256 of the file at `path` (read through, 1 MB at a time); "" when it is not a
// regular file (a pipe cannot be read a second time). Throws InputError naming the file
// when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace shankcal
