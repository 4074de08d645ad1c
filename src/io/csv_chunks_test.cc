// Large files parsed in chunks on several threads read exactly as one (src/io/csv_chunks.h):
// the same recording for any thread count, from memory or disk, and errors on their own
// line at the seams.
#include "io/csv_test_support.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "shankcal/csv_reader.h"
#include "testing/test_files.h"

namespace shankcal {
namespace {

using csv_test::Contains;
using csv_test::GoodRows;
using csv_test::ParseExpectingError;

// ---- large files, parsed in chunks -------------------------------------------------------

// A file large enough for several 4 MB chunks: fixed-width rows, so that a field can be
// overwritten in place without moving any line.
constexpr int kLargeRows = 400000;  // ~16 MB
constexpr std::size_t kTWidth = 10;  // "0000.0000,"

const std::string& LargeFile() {
  static const std::string file = [] {
    std::string text = "t,gx,gy,gz,ax,ay,az,note\n";
    char row[96];
    for (int i = 0; i < kLargeRows; ++i) {
      std::snprintf(row, sizeof row, "%09.4f,%+.4f,%+.4f,%+.4f,%+.3f,%+.3f,%+.3f,x\n", 0.01 * i,
                    0.5 * std::sin(0.001 * i), 0.25 * std::cos(0.002 * i), -0.1 + 1e-6 * i,
                    9.81 * std::cos(0.0001 * i), 0.5, -0.25);
      text += row;
    }
    return text;
  }();
  return file;
}

// The offset of file line `line` (1-based) in `text`.
std::size_t LineOffset(const std::string& text, std::size_t line) {
  std::size_t offset = 0;
  for (std::size_t l = 1; l < line; ++l) offset = text.find('\n', offset) + 1;
  return offset;
}

// The file line that starts first at or after `offset`.
std::size_t LineStartingAfter(const std::string& text, std::size_t offset) {
  return 2 + static_cast<std::size_t>(std::count(
                 text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find('\n', offset)),
                 '\n'));
}

CsvReadOptions WithThreads(int threads) {
  CsvReadOptions options;
  options.threads = threads;
  return options;
}

TEST(CsvReaderChunkTest, EveryThreadCountReadsTheSameRecording) {
  const std::string text = LargeFile();
  const Recording one = ParseRecordingCsv(text, "large.csv", WithThreads(1));
  ASSERT_EQ(one.size(), static_cast<std::size_t>(kLargeRows));
  ASSERT_TRUE(one.has_accel());
  EXPECT_DOUBLE_EQ(one.t_s.back(), 0.01 * (kLargeRows - 1));
  for (int threads : {2, 3, 8}) {
    const Recording many = ParseRecordingCsv(text, "large.csv", WithThreads(threads));
    EXPECT_EQ(many.t_s, one.t_s) << threads << " threads";
    EXPECT_TRUE(many.gyro_rad_s == one.gyro_rad_s) << threads << " threads";
    EXPECT_TRUE(many.accel_m_s2 == one.accel_m_s2) << threads << " threads";
  }
}

TEST(CsvReaderChunkTest, DroppedRowsInEveryChunkCloseUpTheSameForAnyThreadCount) {
  // NaN in gx ("+0.4794" is 7 wide) on lines spread over all chunks, the first and last
  // data rows among them.
  std::string text = LargeFile();
  const std::size_t lines[] = {2, 3, 1000, 130000, 133334, 266000, kLargeRows, kLargeRows + 1};
  for (const std::size_t line : lines) text.replace(LineOffset(text, line) + kTWidth, 7, "    nan");
  CsvReadOptions options = WithThreads(1);
  options.nonfinite = NonFinitePolicy::kDrop;
  CsvReadReport report;
  const Recording one = ParseRecordingCsv(text, "large.csv", options, &report);
  EXPECT_EQ(report.nonfinite_rows_dropped, std::size(lines));
  EXPECT_EQ(report.first_dropped_line, 2u);
  ASSERT_EQ(one.size(), static_cast<std::size_t>(kLargeRows) - std::size(lines));
  EXPECT_EQ(one.t_origin_ns, 0);  // line 2's t: the row is dropped, its time still counts from
  EXPECT_EQ(one.t_s[0], 0.02);
  for (std::size_t k = 1; k < one.size(); ++k) ASSERT_GT(one.t_s[k], one.t_s[k - 1]) << k;
  for (int threads : {2, 3, 4}) {
    options.threads = threads;
    CsvReadReport many_report;
    const Recording many = ParseRecordingCsv(text, "large.csv", options, &many_report);
    EXPECT_EQ(many.t_s, one.t_s) << threads << " threads";
    EXPECT_EQ(many.gyro_rad_s, one.gyro_rad_s) << threads << " threads";
    EXPECT_EQ(many.accel_m_s2, one.accel_m_s2) << threads << " threads";
    EXPECT_EQ(many_report.nonfinite_rows_dropped, report.nonfinite_rows_dropped);
    EXPECT_EQ(many_report.first_dropped_line, 2u);
  }
}

TEST(CsvReaderChunkTest, AFloat32GyroIsTheDoubleReadRoundedOnceForAnyThreadCount) {
  // grid and calibrate read the rates into float32 (CsvReadOptions::float32_gyro): the
  // same rows, times and order as the double read, each rate that read rounded to float,
  // also where dropped rows move a chunk's rows down.
  std::string text = LargeFile();
  const std::size_t lines[] = {2, 1000, 133334, kLargeRows + 1};
  for (const std::size_t line : lines) text.replace(LineOffset(text, line) + kTWidth, 7, "    nan");
  CsvReadOptions options = WithThreads(1);
  options.nonfinite = NonFinitePolicy::kDrop;
  const Recording exact = ParseRecordingCsv(text, "large.csv", options);
  for (int threads : {1, 2, 3}) {
    options.threads = threads;
    options.float32_gyro = true;
    const Recording compact = ParseRecordingCsv(text, "large.csv", options);
    EXPECT_TRUE(compact.gyro_rad_s.empty());
    ASSERT_EQ(compact.gyro_f32_rad_s.size(), exact.size()) << threads << " threads";
    EXPECT_EQ(compact.t_s, exact.t_s) << threads << " threads";
    EXPECT_EQ(compact.accel_m_s2, exact.accel_m_s2) << threads << " threads";
    for (std::size_t k = 0; k < exact.size(); ++k) {
      ASSERT_EQ(compact.gyro_f32_rad_s[k], exact.gyro_rad_s[k].cast<float>()) << k;
      ASSERT_EQ(compact.Gyro(k), exact.gyro_rad_s[k].cast<float>().cast<double>()) << k;
      ASSERT_LE((compact.Gyro(k) - exact.Gyro(k)).cwiseAbs().maxCoeff(),
                6e-8 * exact.gyro_rad_s[k].cwiseAbs().maxCoeff()) << k;
    }
  }
}

TEST(CsvReaderChunkTest, ALargeFileReadFromDiskEqualsTheTextInMemory) {
  // From disk the chunks are mapped a stretch at a time and handed back once parsed.
  const std::string& text = LargeFile();
  const shankcal::testing::TestDirectory dir;  // per process: parallel runs do not share it
  const std::filesystem::path path = dir / "shankcal_csv_reader_test_large.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  const Recording in_memory = ParseRecordingCsv(text, path.string(), WithThreads(1));
  for (int threads : {1, 3}) {
    const Recording from_disk = ReadRecordingCsv(path.string(), WithThreads(threads));
    EXPECT_EQ(from_disk.t_s, in_memory.t_s) << threads << " threads";
    EXPECT_TRUE(from_disk.gyro_rad_s == in_memory.gyro_rad_s) << threads << " threads";
    EXPECT_TRUE(from_disk.accel_m_s2 == in_memory.accel_m_s2) << threads << " threads";
  }
  // An error far into the file still names its line.
  {
    std::string broken = text;
    broken.replace(LineOffset(broken, kLargeRows - 3), 4, "oops");
    std::ofstream out(path, std::ios::binary);
    out << broken;
  }
  try {
    ReadRecordingCsv(path.string(), WithThreads(3));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.line(), static_cast<std::size_t>(kLargeRows - 3));
    EXPECT_EQ(error.file(), path.string());
  }
  std::filesystem::remove(path);
}

TEST(CsvReaderChunkTest, ALineLongerThanTheReadBufferIsReadWhole) {
  // From disk rows are read 1 MB at a time; a 3 MB note grows the buffer.
  const shankcal::testing::TestDirectory dir;  // per process: parallel runs do not share it
  const std::filesystem::path path = dir / "shankcal_csv_reader_test_long_line.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << "t,gx,gy,gz,note\n0,1,2,3,short\n0.01,4,5,6," << std::string(3u << 20, 'x')
        << "\n0.02,7,8,9,short";  // and no final newline
  }
  const Recording recording = ReadRecordingCsv(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(recording.size(), 3u);
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(recording.gyro_rad_s[2], Eigen::Vector3d(7, 8, 9));
}

TEST(CsvReaderChunkTest, TimeGoingBackAtASeamIsReportedOnItsLine) {
  const std::string text = LargeFile();
  // With 3 threads the second chunk starts at the first line after a third of the file.
  const std::size_t seam_line = LineStartingAfter(text, text.size() / 3);
  for (std::size_t line = seam_line - 1; line <= seam_line + 1; ++line) {
    std::string broken = text;
    broken.replace(LineOffset(broken, line), kTWidth - 1, "0000.0000");
    for (int threads : {1, 3}) {
      const InputError error = ParseExpectingError(broken, WithThreads(threads));
      EXPECT_EQ(error.line(), line) << threads << " threads, seam at " << seam_line;
      EXPECT_EQ(error.column(), "t");
      EXPECT_TRUE(Contains(error.what(), "goes back")) << error.what();
    }
  }
}

TEST(CsvReaderChunkTest, TheFirstProblemInFileOrderWinsAcrossChunks) {
  std::string text = LargeFile();
  const std::size_t early = kLargeRows / 2,
                    late = kLargeRows - 10;                        // chunks 2 and 3 of 3
  text.replace(LineOffset(text, late), 4, "oops");                 // not a number
  text.replace(LineOffset(text, early) + kTWidth, 7, "0.1\n0.2");  // a short row
  for (int threads : {1, 3}) {
    const InputError error = ParseExpectingError(text, WithThreads(threads));
    EXPECT_EQ(error.line(), early) << threads << " threads";
    EXPECT_TRUE(Contains(error.what(), "too few fields")) << error.what();
  }
}

TEST(CsvReaderChunkTest, TimeBeyondTheClockIsFoundInAnyChunk) {
  // t holds 9 characters ("0000.0000"): a millisecond time of the same width, in the last
  // of 3 chunks, where its row is still later than the previous one.
  std::string text = LargeFile();
  const std::size_t late = kLargeRows - 10;
  text.replace(LineOffset(text, late), 9, "1.700e+12");
  for (int threads : {1, 3}) {
    const InputError error = ParseExpectingError(text, WithThreads(threads));
    EXPECT_EQ(error.line(), late) << threads << " threads";
    EXPECT_EQ(error.column(), "t");
    EXPECT_TRUE(Contains(error.what(), "is beyond the +-292 years")) << error.what();
  }
  // The same from disk, where the rows are read with pread.
  const shankcal::testing::TestDirectory dir;  // per process: parallel runs do not share it
  const std::filesystem::path path = dir / "shankcal_csv_reader_test_clock.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  try {
    ReadRecordingCsv(path.string(), WithThreads(3));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.line(), late);
    EXPECT_EQ(error.column(), "t");
    EXPECT_EQ(error.file(), path.string());
  }
  std::filesystem::remove(path);
}

TEST(CsvReaderChunkTest, TheLargestGyroReadingIsFoundInAnyChunk) {
  std::string text = LargeFile();
  const std::size_t first = 1000, second = kLargeRows - 1000;
  // gx holds 7 characters ("+0.1234"): implausible readings of the same width.
  text.replace(LineOffset(text, first) + kTWidth, 7, "+75.000");
  text.replace(LineOffset(text, second) + kTWidth, 7, "-90.000");
  for (int threads : {1, 3}) {
    const InputError error = ParseExpectingError(text, WithThreads(threads));
    EXPECT_EQ(error.line(), second) << threads << " threads";
    EXPECT_EQ(error.column(), "gx");
  }
  // On a tie the earlier reading is named.
  text.replace(LineOffset(text, second) + kTWidth, 7, "-75.000");
  for (int threads : {1, 3}) {
    EXPECT_EQ(ParseExpectingError(text, WithThreads(threads)).line(), first) << threads;
  }
}

TEST(CsvReaderChunkTest, BlankLinesAtTheEndMaySpanChunks) {
  const std::string text = LargeFile() + std::string(12u << 20, '\n');
  for (int threads : {1, 3, 8}) {
    const Recording recording = ParseRecordingCsv(text, "large.csv", WithThreads(threads));
    EXPECT_EQ(recording.size(), static_cast<std::size_t>(kLargeRows)) << threads << " threads";
  }
  // A blank line followed by more data is still refused, whichever chunk the data is in.
  const std::string broken =
      LargeFile() + std::string(12u << 20, '\n') + "9999.0000,0,0,0,0,0,0,x\n";
  for (int threads : {1, 3}) {
    const InputError error = ParseExpectingError(broken, WithThreads(threads));
    EXPECT_EQ(error.line(), static_cast<std::size_t>(kLargeRows) + 2) << threads << " threads";
    EXPECT_TRUE(Contains(error.what(), "empty line inside the data")) << error.what();
  }
}

TEST(CsvReaderChunkTest, NulBytesAreFoundInAnyChunk) {
  std::string text = LargeFile();
  const std::size_t line = kLargeRows - 5;
  text[LineOffset(text, line) + 3] = '\0';
  for (int threads : {1, 3}) {
    const InputError error = ParseExpectingError(text, WithThreads(threads));
    EXPECT_EQ(error.line(), line) << threads << " threads";
    EXPECT_TRUE(Contains(error.what(), "NUL")) << error.what();
  }
}

TEST(GyroUnitTest, AcceptedSpellings) {
  EXPECT_EQ(ParseGyroUnit("rad/s"), GyroUnit::kRadPerSecond);
  EXPECT_EQ(ParseGyroUnit("rad_s"), GyroUnit::kRadPerSecond);
  EXPECT_EQ(ParseGyroUnit("deg/s"), GyroUnit::kDegPerSecond);
  EXPECT_EQ(ParseGyroUnit("deg_s"), GyroUnit::kDegPerSecond);
}

TEST(GyroUnitTest, UnknownUnitRefused) {
  for (const char* text : {"", "dps", "rad", "RAD/S", "deg/s "}) {
    try {
      ParseGyroUnit(text);
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const UsageError& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind("--gyro-unit", 0), 0u) << message;
      EXPECT_TRUE(Contains(message, "rad/s") && Contains(message, "deg/s")) << message;
    }
  }
}

// The command line's words become the reader's options, each as its flag takes it, and a
// wrong one is refused naming its flag.
TEST(ParseCsvReadOptions, ReadsEachWordAsItsFlagAndNamesTheFlagItRefuses) {
  CsvReadWords words;
  words.gyro_unit = "deg/s";
  words.axes = "-z,y,x";
  words.time_unit = "ms";
  words.columns = "t=time,gx=3";
  words.header = false;
  words.nonfinite = "drop";
  const CsvReadOptions options = ParseCsvReadOptions(words, 3);
  EXPECT_EQ(options.threads, 3);
  EXPECT_EQ(options.gyro_unit, GyroUnit::kDegPerSecond);
  EXPECT_EQ(options.axes.ToString(), "-z,y,x");
  EXPECT_EQ(options.time_unit, TimeUnit::kMilliseconds);
  EXPECT_EQ(options.columns.ToString(), "t=time,gx=3");
  EXPECT_FALSE(options.header);
  EXPECT_EQ(options.nonfinite, NonFinitePolicy::kDrop);
  const auto refused_naming = [](CsvReadWords wrong, const std::string& flag) {
    try {
      ParseCsvReadOptions(wrong, 1);
      ADD_FAILURE() << "accepted a wrong " << flag;
    } catch (const UsageError& error) {
      EXPECT_TRUE(Contains(error.what(), flag)) << error.what();
    }
  };
  CsvReadWords wrong;
  wrong.time_unit = "h";
  refused_naming(wrong, "--time-unit");
  wrong = {};
  wrong.nonfinite = "keep";
  refused_naming(wrong, "--nonfinite");
  wrong = {};
  wrong.rate_hz = 0.5;
  refused_naming(wrong, "--rate");
}

// ---- real recordings ---------------------------------------------------------------------

std::string RealDataPath(const std::string& file_name) {
  return std::string(SHANKCAL_SHARED_DIR) + "/realdata/" + file_name;
}

TEST(CsvReaderRealDataTest, NcsuShinWithAxisMapping) {
  const std::string path = RealDataPath("ncsu_terrain_s001_01_shin_40hz.csv");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "not present: " << path;
  CsvReadOptions options;
  options.axes = AxisMapping::Parse("-z,y,x");
  const Recording recording = ReadRecordingCsv(path, options);
  ASSERT_EQ(recording.size(), 37890u);
  ASSERT_TRUE(recording.has_accel());
  ASSERT_EQ(recording.accel_m_s2.size(), recording.size());
  EXPECT_DOUBLE_EQ(recording.t_s[0], 0.0);
  EXPECT_DOUBLE_EQ(recording.t_s[1], 0.025);
  // First row in the file: gx,gy,gz = 0.014215,-0.039157,-0.016744; S = (-gz, gy, gx).
  EXPECT_DOUBLE_EQ(recording.gyro_rad_s[0].x(), 0.016744);
  EXPECT_DOUBLE_EQ(recording.gyro_rad_s[0].y(), -0.039157);
  EXPECT_DOUBLE_EQ(recording.gyro_rad_s[0].z(), 0.014215);
  // Standing at the start: gravity mostly along the shank (sensor y).
  EXPECT_NEAR(recording.accel_m_s2[0].norm(), 9.8, 0.3);
  EXPECT_GT(recording.accel_m_s2[0].y(), 7.0);
  // 40 Hz exactly: 947 s long.
  EXPECT_NEAR(recording.t_s.back(), 37889 * 0.025, 1e-6);
}

TEST(CsvReaderRealDataTest, RealWorldShinIrregularTimestamps) {
  const std::string path = RealDataPath("realworld_s1_shin_walking_50hz.csv");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "not present: " << path;
  const Recording recording = ReadRecordingCsv(path);
  ASSERT_GT(recording.size(), 25000u);
  EXPECT_TRUE(recording.has_accel());
  EXPECT_EQ(recording.source, path);
  double shortest_dt_s = 1e9;
  double longest_dt_s = 0.0;
  for (std::size_t k = 0; k + 1 < recording.size(); ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    shortest_dt_s = std::min(shortest_dt_s, dt_s);
    longest_dt_s = std::max(longest_dt_s, dt_s);
  }
  EXPECT_GT(shortest_dt_s, 0.0);
  EXPECT_GT(longest_dt_s, 0.8);  // the documented dropouts of 0.85-1.5 s
  EXPECT_LT(longest_dt_s, 2.0);
}

}  // namespace
}  // namespace shankcal
