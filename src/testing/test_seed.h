// Each test's seed comes from its name, so a failure reproduces by name alone.
#pragma once

#include <cstdint>

#include <gtest/gtest.h>

namespace shankcal::testing {

// FNV-1a of the running test's name.
inline std::uint64_t SeedFromTestName() {
  const char* name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::uint64_t hash = 1469598103934665603ULL;
  for (const char* c = name; *c != '\0'; ++c) {
    hash = (hash ^ static_cast<unsigned char>(*c)) * 1099511628211ULL;
  }
  return hash;
}

}  // namespace shankcal::testing
