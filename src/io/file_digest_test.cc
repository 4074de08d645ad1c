// SHA-256 (include/shankcal/file_digest.h) against FIPS 180-4's examples, across block
// boundaries, in pieces, and on a file as sha256sum sees it.
#include "shankcal/file_digest.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "shankcal/errors.h"
#include "testing/test_files.h"

namespace shankcal {
namespace {

std::string Digest(const std::string& bytes, bool use_cpu_extensions = true) {
  Sha256 digest(use_cpu_extensions);
  digest.Update(bytes.data(), bytes.size());
  return digest.HexDigest();
}

TEST(Sha256Test, TheStandardsExamplesWithAndWithoutTheCpusExtensions) {
  for (const bool extensions : {true, false}) {
    SCOPED_TRACE(extensions ? "the CPU's SHA extensions where it has them" : "portable");
    EXPECT_EQ(Digest("", extensions),
              "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(Digest("abc", extensions),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(Digest("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", extensions),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(Digest(std::string(1000000, 'a'), extensions),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  }
}

TEST(Sha256Test, PiecesOfAnySizeGiveTheWholesDigest) {
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += static_cast<char>(i * 37 + 11);
  for (const std::size_t piece : {1u, 7u, 55u, 56u, 63u, 64u, 65u, 200u}) {
    Sha256 digest;
    for (std::size_t at = 0; at < bytes.size(); at += piece) {
      digest.Update(bytes.data() + at, std::min(piece, bytes.size() - at));
    }
    EXPECT_EQ(digest.HexDigest(), Digest(bytes, false)) << piece;
  }
}

TEST(Sha256Test, OfAFileAndOfAMissingOne) {
  const shankcal::testing::TestDirectory dir;  // per process: parallel runs do not share it
  const std::filesystem::path path = dir / "shankcal_file_digest_test.csv";
  std::string text;
  for (int i = 0; i < 300000; ++i) text += std::to_string(i) + ",0.1,0.2,0.3\n";  // > 1 MB
  std::ofstream(path, std::ios::binary) << text;
  EXPECT_EQ(Sha256OfFile(path.string()), Digest(text));
  std::filesystem::remove(path);
  EXPECT_THROW(Sha256OfFile(path.string()), InputError);
}

}  // namespace
}  // namespace shankcal
