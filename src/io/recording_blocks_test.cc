// Consecutive blocks of a recording file (src/io/recording_blocks.h): together, exactly the
// rows of the whole file's read, in order, for any block size; a file that changed since
// that read is refused.
#include "io/recording_blocks.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shankcal/errors.h"
#include "testing/test_files.h"

namespace shankcal::internal {
namespace {

// `rows` rows at 100 Hz with distinct rates; `line_end` "\n" or "\r\n"; every 97th row has
// a NaN in gx (for --nonfinite drop) when `with_nan`.
std::string RowsCsv(int rows, const std::string& header, const std::string& line_end,
                    bool with_nan) {
  std::string text = header.empty() ? "" : header + line_end;
  char row[160];
  for (int k = 0; k < rows; ++k) {
    if (with_nan && k % 97 == 50) {
      std::snprintf(row, sizeof row, "%.2f,nan,%.4f,0.5%s", k * 0.01, 0.001 * k, line_end.c_str());
    } else {
      std::snprintf(row, sizeof row, "%.2f,%.5f,%.4f,0.5%s", k * 0.01, 1e-5 * k * k, 0.001 * k,
                    line_end.c_str());
    }
    text += row;
  }
  return text;
}

// The blocks' rows, concatenated.
struct Concatenated {
  std::vector<Eigen::Vector3f> rates;
  std::vector<double> intervals_s;  // within each block
  std::size_t blocks = 0, rows = 0;
};

Concatenated ReadInBlocks(const std::string& path, const CsvReadOptions& read,
                          std::size_t block_bytes) {
  Concatenated out;
  out.rows = ForEachRecordingBlock(path, read, [&](const Recording& block) {
    ++out.blocks;
    out.rates.insert(out.rates.end(), block.gyro_f32_rad_s.begin(), block.gyro_f32_rad_s.end());
    for (std::size_t k = 1; k < block.size(); ++k) {
      out.intervals_s.push_back(block.t_s[k] - block.t_s[k - 1]);
    }
  }, block_bytes);
  return out;
}

void ExpectTheWholeFilesRows(const std::string& path, const CsvReadOptions& read) {
  const Recording whole = ReadRecordingCsv(path, read);
  for (const std::size_t block_bytes : {std::size_t{1}, std::size_t{37}, std::size_t{1000},
                                        std::size_t{1} << 20}) {
    const Concatenated blocks = ReadInBlocks(path, read, block_bytes);
    SCOPED_TRACE("blocks of " + std::to_string(block_bytes) + " bytes");
    EXPECT_EQ(blocks.rows, whole.size());
    ASSERT_EQ(blocks.rates.size(), whole.size());
    for (std::size_t k = 0; k < whole.size(); ++k) {
      ASSERT_EQ(blocks.rates[k], whole.gyro_f32_rad_s[k]) << "row " << k;
    }
    if (block_bytes == 1000) EXPECT_GT(blocks.blocks, 10u);
    if (block_bytes == (std::size_t{1} << 20)) EXPECT_EQ(blocks.blocks, 1u);
  }
}

CsvReadOptions Float32(int threads) {
  CsvReadOptions read;
  read.float32_gyro = true;
  read.threads = threads;
  return read;
}

TEST(ForEachRecordingBlock, GivesTheWholeFilesRowsInOrderForAnyBlockSize) {
  testing::TestDirectory dir;
  const std::string path = (dir / "rec.csv").string();
  testing::WriteFile(dir / "rec.csv", RowsCsv(1500, "\xEF\xBB\xBFt,gx,gy,gz", "\n", false));
  ExpectTheWholeFilesRows(path, Float32(1));
  ExpectTheWholeFilesRows(path, Float32(3));
}

TEST(ForEachRecordingBlock, KeepsCrlfLinesWithoutHeaderAndDropsTheSameRows) {
  testing::TestDirectory dir;
  const std::string crlf = (dir / "crlf.csv").string();
  testing::WriteFile(crlf, RowsCsv(800, "t,gx,gy,gz", "\r\n", false));
  ExpectTheWholeFilesRows(crlf, Float32(2));

  const std::string bare = (dir / "bare.csv").string();
  testing::WriteFile(bare, RowsCsv(800, "", "\n", false));
  CsvReadOptions no_header = Float32(2);
  no_header.header = false;
  no_header.columns = CsvColumnChoice::Parse("t=1,gx=2,gy=3,gz=4");
  ExpectTheWholeFilesRows(bare, no_header);

  const std::string gaps = (dir / "nan.csv").string();
  testing::WriteFile(gaps, RowsCsv(800, "t,gx,gy,gz", "\n", true));
  CsvReadOptions drop = Float32(2);
  drop.nonfinite = NonFinitePolicy::kDrop;
  ExpectTheWholeFilesRows(gaps, drop);
  EXPECT_EQ(ReadRecordingCsv(gaps, drop).size(), 800u - 8u);  // rows 50, 147, ..., 729
}

TEST(ForEachRecordingBlock, KeepsEachBlocksTimesAsTheFileSpacesThem) {
  testing::TestDirectory dir;
  const std::string path = (dir / "rec.csv").string();
  testing::WriteFile(path, RowsCsv(600, "t,gx,gy,gz", "\n", false));
  const Concatenated blocks = ReadInBlocks(path, Float32(2), 500);
  ASSERT_FALSE(blocks.intervals_s.empty());
  for (double dt_s : blocks.intervals_s) EXPECT_NEAR(dt_s, 0.01, 1e-9);
}

// The first read of `calibrate --low-memory` checks the times alone, so a problem in the
// rates or the accelerometer, or a gyro no body-worn sensor has, first meets the blocks'
// read: it is reported as the whole file's read reports it, by the file's line and column
// (a block's own parse would count lines from the block).
TEST(ForEachRecordingBlock, ReportsAProblemInTheRatesAsTheWholeFilesRead) {
  testing::TestDirectory dir;
  const std::string path = (dir / "rec.csv").string();
  const std::string good = RowsCsv(600, "t,gx,gy,gz", "\n", false);
  const std::string broken_rows[] = {
      "6.00,0.1,abc,0.3\n", "6.00,0.1,0.2\n", "6.00,0.1,0.2,0.3,0.4\n",
      "6.00,0.1\r,0.2,0.3\n", "6.00,nan,0.2,0.3\n", "6.00,0.1,0.2,60\n",
      "6.00,0.1,0.2,-50.001\n"};
  for (const std::string& row : broken_rows) {
    testing::WriteFile(path, good + row + "6.01,0.1,0.2,0.3\n");
    std::string whole;
    try {
      ReadRecordingCsv(path, Float32(1));
    } catch (const InputError& error) {
      whole = error.what();
    }
    ASSERT_NE(whole.find("rec.csv:602: "), std::string::npos) << whole;
    for (const std::size_t block_bytes : {std::size_t{1000}, std::size_t{1} << 20}) {
      try {
        ReadInBlocks(path, Float32(2), block_bytes);
        ADD_FAILURE() << "no error for " << row;
      } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), whole);
      }
    }
  }
  // Just inside the limit (50 rad/s) is a reading, not a unit mistake.
  testing::WriteFile(path, good + "6.00,0.1,0.2,49.9999\n");
  EXPECT_EQ(ReadInBlocks(path, Float32(1), 1000).rows, 601u);
}

}  // namespace
}  // namespace shankcal::internal
