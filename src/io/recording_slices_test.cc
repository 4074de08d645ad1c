// Slices of a recording file (src/io/recording_slices.h): whole lines read by the public
// reader, spread over the file, with the accelerometer, and nothing for a pipe.
#include "io/recording_slices.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "testing/test_files.h"

namespace shankcal::internal {
namespace {

// 2000 rows at 100 Hz; ax is the row index, so a slice's rows can be told.
std::string NumberedCsv() {
  std::string text = "\xEF\xBB\xBFt,gx,gy,gz,ax,ay,az\n";
  char row[160];
  for (int k = 0; k < 2000; ++k) {
    std::snprintf(row, sizeof row, "%.2f,0.01,0.02,0.03,%d,9.81,0.5\n", k * 0.01, k);
    text += row;
  }
  return text;
}

TEST(ForEachRecordingSlice, ReadsWholeLinesSpreadOverTheFileWithTheAccelerometer) {
  testing::TestDirectory dir;
  const std::string path = (dir / "rec.csv").string();
  testing::WriteFile(dir / "rec.csv", NumberedCsv());
  CsvReadOptions read;
  read.keep_accel = false;  // the slices keep it whatever the caller's read does
  SliceOptions few;
  few.max_slices = 4;
  few.slice_bytes = 4000;
  std::vector<double> first_rows;
  std::size_t rows = 0;
  const std::size_t visited = ForEachRecordingSlice(path, read, [&](const Recording& slice) {
    EXPECT_TRUE(slice.has_accel());
    // Consecutive rows, none cut: ax counts up by one.
    for (std::size_t k = 1; k < slice.size(); ++k) {
      EXPECT_EQ(slice.accel_m_s2[k].x(), slice.accel_m_s2[k - 1].x() + 1.0);
      EXPECT_EQ(slice.accel_m_s2[k].y(), 9.81);
    }
    first_rows.push_back(slice.accel_m_s2.front().x());
    rows += slice.size();
    return true;
  }, few);
  EXPECT_EQ(visited, 4u);
  ASSERT_EQ(first_rows.size(), 4u);
  EXPECT_EQ(first_rows.front(), 0.0);        // the first slice starts at the data
  EXPECT_GT(first_rows.back(), 1700.0);      // the last near the end
  EXPECT_LT(rows, 1000u);                    // only parts of the file
  // Enough slices to cover it: every row but the ones cut at the seams.
  rows = 0;
  ForEachRecordingSlice(path, read, [&](const Recording& slice) {
    rows += slice.size();
    return true;
  });
  EXPECT_EQ(rows, 2000u);  // one slice of 1 MB holds it all
  // The visitor stops it.
  EXPECT_EQ(ForEachRecordingSlice(path, read, [](const Recording&) { return false; }, few), 1u);
}

TEST(ForEachRecordingSlice, VisitsTheSameSlicesInFileOrderOnAnyNumberOfThreads) {
  testing::TestDirectory dir;
  const std::string path = (dir / "rec.csv").string();
  testing::WriteFile(dir / "rec.csv", NumberedCsv());
  SliceOptions some;
  some.max_slices = 7;  // an odd count: the last batch of two is one slice
  some.slice_bytes = 3000;
  const auto first_rows_with = [&](int threads, std::size_t stop_after) {
    CsvReadOptions read;
    read.threads = threads;
    std::vector<double> first_rows;
    ForEachRecordingSlice(path, read, [&](const Recording& slice) {
      first_rows.push_back(slice.accel_m_s2.front().x());
      return first_rows.size() < stop_after;
    }, some);
    return first_rows;
  };
  const std::vector<double> one_thread = first_rows_with(1, 100);
  ASSERT_EQ(one_thread.size(), 7u);
  for (std::size_t k = 1; k < one_thread.size(); ++k) EXPECT_GT(one_thread[k], one_thread[k - 1]);
  EXPECT_EQ(first_rows_with(2, 100), one_thread);
  EXPECT_EQ(first_rows_with(3, 100), one_thread);
  // The visitor still stops it after the slice it refused, in order.
  EXPECT_EQ(first_rows_with(2, 3), std::vector<double>(one_thread.begin(), one_thread.begin() + 3));
}

TEST(ForEachRecordingSlice, ReadsNothingFromWhatIsNotARegularFile) {
  CsvReadOptions read;
  EXPECT_EQ(ForEachRecordingSlice("/dev/null", read, [](const Recording&) { return true; }), 0u);
  EXPECT_EQ(ForEachRecordingSlice("/no/such/file.csv", read,
                                  [](const Recording&) { return true; }),
            0u);
}

}  // namespace
}  // namespace shankcal::internal
