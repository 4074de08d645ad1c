#include "shankcal/angles.h"
#include "shankcal/csv_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shankcal/errors.h"
#include "io/csv_test_support.h"
#include "testing/test_files.h"

namespace shankcal {
namespace {

using csv_test::Contains;
using csv_test::GoodRows;
using csv_test::ParseExpectingError;

// ---- accepted input ----------------------------------------------------------------------

TEST(CsvReaderTest, HeaderInAnyOrderWithExtraColumns) {
  const Recording recording = ParseRecordingCsv(
      "label,gz,az,t,ay,gx,temp_c,ax,gy\n"
      "walk,3,9.8,0.0,0.2,1,25.5,0.1,2\n"
      "walk,6,9.7,0.5,0.4,4,25.6,0.3,5\n",
      "order.csv");
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.source, "order.csv");
  EXPECT_DOUBLE_EQ(recording.t_s[0], 0.0);
  EXPECT_DOUBLE_EQ(recording.t_s[1], 0.5);
  EXPECT_EQ(recording.gyro_rad_s[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
  ASSERT_TRUE(recording.has_accel());
  EXPECT_EQ(recording.accel_m_s2[0], Eigen::Vector3d(0.1, 0.2, 9.8));
  EXPECT_EQ(recording.accel_m_s2[1], Eigen::Vector3d(0.3, 0.4, 9.7));
}

TEST(CsvReaderTest, AccelIsOptional) {
  const Recording recording = ParseRecordingCsv("t,gx,gy,gz\n0,1,2,3\n", "gyro_only.csv");
  ASSERT_EQ(recording.size(), 1u);
  EXPECT_FALSE(recording.has_accel());
  EXPECT_TRUE(recording.accel_m_s2.empty());
}

TEST(CsvReaderTest, CrlfLineEnds) {
  const Recording recording =
      ParseRecordingCsv("t,gx,gy,gz\r\n0,1,2,3\r\n0.1,4,5,6\r\n", "crlf.csv");
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
}

TEST(CsvReaderTest, Utf8ByteOrderMark) {
  const Recording recording =
      ParseRecordingCsv("\xEF\xBB\xBFt,gx,gy,gz\n0,1,2,3\n", "bom.csv");
  ASSERT_EQ(recording.size(), 1u);
  EXPECT_EQ(recording.gyro_rad_s[0], Eigen::Vector3d(1, 2, 3));
}

TEST(CsvReaderTest, NoFinalNewline) {
  const Recording lf = ParseRecordingCsv("t,gx,gy,gz\n0,1,2,3\n0.1,4,5,6", "no_eol.csv");
  ASSERT_EQ(lf.size(), 2u);
  EXPECT_EQ(lf.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
  const Recording crlf = ParseRecordingCsv("t,gx,gy,gz\r\n0,1,2,3\r\n0.1,4,5,6", "x.csv");
  ASSERT_EQ(crlf.size(), 2u);
  EXPECT_EQ(crlf.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
}

TEST(CsvReaderTest, TrailingEmptyLinesAccepted) {
  const Recording recording =
      ParseRecordingCsv("t,gx,gy,gz\n0,1,2,3\n0.1,4,5,6\n\n\r\n  \n", "trailing.csv");
  EXPECT_EQ(recording.size(), 2u);
}

TEST(CsvReaderTest, SpacesAroundNamesAndFields) {
  const Recording recording =
      ParseRecordingCsv(" t , gx ,gy,\tgz \n 0 , 1 ,2,\t3 \n0.1, -4 , +5 ,6e0\n", "spaces.csv");
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.gyro_rad_s[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(-4, 5, 6));
}

TEST(CsvReaderTest, NumberFormats) {
  const Recording recording =
      ParseRecordingCsv("t,gx,gy,gz\n1e-3,.5,-2.5E-1,7.\n+2.5E-2,0,0,0\n", "formats.csv");
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.t_origin_ns, 1000000);
  EXPECT_EQ(recording.t_s[1], 0.024);
  EXPECT_EQ(recording.gyro_rad_s[0], Eigen::Vector3d(0.5, -0.25, 7.0));
}

TEST(CsvReaderTest, EmptyFieldInIgnoredColumnIsFine) {
  const Recording recording =
      ParseRecordingCsv("t,note,gx,gy,gz,\n0,,1,2,3,\n0.1,x,4,5,6,\n", "ignored.csv");
  EXPECT_EQ(recording.size(), 2u);
}

TEST(CsvReaderTest, AccelCanBeDroppedButIsStillChecked) {
  CsvReadOptions options;
  options.keep_accel = false;
  const Recording recording =
      ParseRecordingCsv("t,gx,gy,gz,ax,ay,az\n0,1,2,3,4,5,6\n0.01,1,2,3,4,5,6\n", "a.csv", options);
  EXPECT_EQ(recording.size(), 2u);
  EXPECT_FALSE(recording.has_accel());
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(1, 2, 3));
  const InputError error =
      ParseExpectingError("t,gx,gy,gz,ax,ay,az\n0,1,2,3,4,5,6\n0.01,1,2,3,4,x,6\n", options);
  EXPECT_EQ(error.line(), 3u);
  EXPECT_EQ(error.column(), "ay");
  // Checked as the kept columns are, though their values are not read: numbers the fast
  // path declines (an exponent, 20 digits) go to std::from_chars, a NaN is refused or
  // dropped, and a number beyond double is refused.
  const std::string header = "t,gx,gy,gz,ax,ay,az\n0,1,2,3,4,5,6\n";
  EXPECT_EQ(ParseRecordingCsv(header + "0.01,1,2,3,1.5e3,12345678901234567890,-0\n", "a.csv",
                              options)
                .size(),
            2u);
  const InputError not_finite = ParseExpectingError(header + "0.01,1,2,3,4,5,nan\n", options);
  EXPECT_EQ(not_finite.line(), 3u);
  EXPECT_EQ(not_finite.column(), "az");
  EXPECT_NE(std::string(not_finite.what()).find("not a finite number"), std::string::npos);
  const InputError too_large = ParseExpectingError(header + "0.01,1,2,3,1e400,5,6\n", options);
  EXPECT_EQ(too_large.column(), "ax");
  CsvReadOptions drop = options;
  drop.nonfinite = NonFinitePolicy::kDrop;
  EXPECT_EQ(ParseRecordingCsv(header + "0.01,1,2,3,4,inf,6\n0.02,1,2,3,4,5,6\n", "a.csv", drop)
                .size(),
            2u);
}

TEST(CsvReaderTest, DegPerSecondConvertedToRadPerSecond) {
  CsvReadOptions options;
  options.gyro_unit = GyroUnit::kDegPerSecond;
  const Recording recording =
      ParseRecordingCsv("t,gx,gy,gz,ax,ay,az\n0,180,-90,1000,1,2,3\n", "deg.csv", options);
  ASSERT_EQ(recording.size(), 1u);
  EXPECT_NEAR(recording.gyro_rad_s[0].x(), kPi, 1e-12);
  EXPECT_NEAR(recording.gyro_rad_s[0].y(), -kPi / 2, 1e-12);
  EXPECT_NEAR(recording.gyro_rad_s[0].z(), 1000 * kPi / 180, 1e-12);
  // The accelerometer is not a rate: it must not be scaled.
  EXPECT_EQ(recording.accel_m_s2[0], Eigen::Vector3d(1, 2, 3));
}

TEST(CsvReaderTest, AxisMappingAppliedToGyroAndAccel) {
  CsvReadOptions options;
  options.axes = AxisMapping::Parse("-z,y,x");
  const Recording recording =
      ParseRecordingCsv("t,gx,gy,gz,ax,ay,az\n0,1,2,3,4,5,6\n", "axes.csv", options);
  ASSERT_EQ(recording.size(), 1u);
  EXPECT_EQ(recording.gyro_rad_s[0], Eigen::Vector3d(-3, 2, 1));
  EXPECT_EQ(recording.accel_m_s2[0], Eigen::Vector3d(-6, 5, 4));
}

TEST(CsvReaderTest, AxisMappingAndDegPerSecondTogether) {
  CsvReadOptions options;
  options.axes = AxisMapping::Parse("y,-x,z");
  options.gyro_unit = GyroUnit::kDegPerSecond;
  const Recording recording = ParseRecordingCsv("t,gx,gy,gz\n0,90,180,0\n", "x.csv", options);
  EXPECT_NEAR(recording.gyro_rad_s[0].x(), kPi, 1e-12);
  EXPECT_NEAR(recording.gyro_rad_s[0].y(), -kPi / 2, 1e-12);
  EXPECT_EQ(recording.gyro_rad_s[0].z(), 0.0);
}

TEST(CsvReaderTest, IrregularTimestampsAccepted) {
  const Recording recording = ParseRecordingCsv(
      "t,gx,gy,gz\n0,0,0,0\n0.001,0,0,0\n0.064,0,0,0\n1.5,0,0,0\n1.52,0,0,0\n", "burst.csv");
  ASSERT_EQ(recording.size(), 5u);
  EXPECT_DOUBLE_EQ(recording.t_s[3], 1.5);
}

TEST(CsvReaderTest, NegativeAndLargeTimestamps) {
  // Unix-epoch timestamps with millisecond resolution, and a negative start.
  const Recording epoch = ParseRecordingCsv(
      "t,gx,gy,gz\n1700000000.000,0,0,0\n1700000000.001,0,0,0\n", "epoch.csv");
  EXPECT_GT(epoch.t_s[1], epoch.t_s[0]);
  const Recording negative = ParseRecordingCsv("t,gx,gy,gz\n-1,0,0,0\n0,0,0,0\n", "neg.csv");
  EXPECT_EQ(negative.size(), 2u);
}

TEST(CsvReaderTest, GyroJustBelowPlausibleLimitAccepted) {
  EXPECT_NO_THROW(ParseRecordingCsv("t,gx,gy,gz\n0,49.9,-49.9,0\n", "fast.csv"));
}

TEST(CsvReaderTest, ReadsFileFromDisk) {
  const shankcal::testing::TestDirectory dir;  // per process: parallel runs do not share it
  const std::filesystem::path path = dir / "shankcal_csv_reader_test_read.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << "t,gx,gy,gz\n0,1,2,3\n0.01,4,5,6\n";
  }
  const Recording recording = ReadRecordingCsv(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.source, path.string());
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
}

TEST(CsvReaderTest, ReadsFileErrorsNameThePath) {
  const shankcal::testing::TestDirectory dir;  // per process: parallel runs do not share it
  const std::filesystem::path path = dir / "shankcal_csv_reader_test_bad.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << "t,gx,gy,gz\n0,1,2,3\n0.01,4,oops,6\n";
  }
  try {
    ReadRecordingCsv(path.string());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_EQ(error.line(), 3u);
    EXPECT_EQ(error.column(), "gy");
  }
  std::filesystem::remove(path);
}

// ---- refused input -----------------------------------------------------------------------

TEST(CsvReaderErrorTest, CannotOpen) {
  const std::string path = "/nonexistent/shankcal/no_such_file.csv";
  try {
    ReadRecordingCsv(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), path);
    EXPECT_EQ(error.line(), 0u);
    EXPECT_EQ(error.column(), "");
    EXPECT_TRUE(Contains(error.what(), "cannot open: No such file or directory")) << error.what();
  }
}

TEST(CsvReaderErrorTest, DirectoryIsNotAFile) {
  try {
    ReadRecordingCsv(std::filesystem::temp_directory_path().string());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.line(), 0u);
    EXPECT_TRUE(Contains(error.what(), "cannot open: Is a directory")) << error.what();
  }
}

TEST(CsvReaderErrorTest, EmptyFile) {
  for (const std::string text : {"", "\n\n", "\xEF\xBB\xBF", "  \r\n"}) {
    const InputError error = ParseExpectingError(text);
    EXPECT_EQ(error.line(), 0u);
    EXPECT_TRUE(Contains(error.what(), "empty file")) << error.what();
  }
}

TEST(CsvReaderErrorTest, HeaderOnly) {
  for (const std::string text : {"t,gx,gy,gz", "t,gx,gy,gz\n", "t,gx,gy,gz\r\n\r\n"}) {
    const InputError error = ParseExpectingError(text);
    EXPECT_TRUE(Contains(error.what(), "no data rows")) << error.what();
  }
}

TEST(CsvReaderErrorTest, MissingRequiredColumnIsNamed) {
  for (const std::string missing : {"t", "gx", "gy", "gz"}) {
    std::string header;
    for (const std::string name : {"t", "gx", "gy", "gz"}) {
      if (name == missing) continue;
      header += (header.empty() ? "" : ",") + name;
    }
    const InputError error = ParseExpectingError(header + ",other\n0,1,2,3\n");
    EXPECT_EQ(error.line(), 1u);
    EXPECT_EQ(error.column(), missing);
    EXPECT_TRUE(Contains(error.what(), "missing required column '" + missing + "'"))
        << error.what();
  }
}

TEST(CsvReaderErrorTest, ColumnNamesAreCaseSensitive) {
  const InputError error = ParseExpectingError("T,gx,gy,gz\n0,1,2,3\n");
  EXPECT_EQ(error.column(), "t");
}

TEST(CsvReaderErrorTest, SemicolonSeparatorExplained) {
  const InputError error = ParseExpectingError("t;gx;gy;gz\n0;1;2;3\n");
  EXPECT_EQ(error.line(), 1u);
  EXPECT_TRUE(Contains(error.what(), "commas")) << error.what();
}

TEST(CsvReaderErrorTest, PartialAccelColumns) {
  const InputError error = ParseExpectingError("t,gx,gy,gz,ax,az\n0,1,2,3,4,5\n");
  EXPECT_EQ(error.line(), 1u);
  EXPECT_EQ(error.column(), "ay");
}

TEST(CsvReaderErrorTest, DuplicatedColumn) {
  const InputError gyro = ParseExpectingError("t,gx,gy,gz,gx\n0,1,2,3,4\n");
  EXPECT_EQ(gyro.line(), 1u);
  EXPECT_EQ(gyro.column(), "gx");
  EXPECT_TRUE(Contains(gyro.what(), "twice")) << gyro.what();
  const InputError other = ParseExpectingError("t,label,gx,gy,gz,label\n0,a,1,2,3,b\n");
  EXPECT_EQ(other.column(), "label");
}

TEST(CsvReaderErrorTest, NulBytesRefused) {
  std::string text = "t,gx,gy,gz\n0,1,2,3\n0.1,4,5,6\n";
  text[text.size() - 3] = '\0';  // inside line 3
  const InputError error = ParseExpectingError(text);
  EXPECT_EQ(error.line(), 3u);
  EXPECT_TRUE(Contains(error.what(), "binary")) << error.what();
}

TEST(CsvReaderErrorTest, BinaryGarbageRefused) {
  const std::string garbage("\x89PNG\r\n\x1a\n\x01\x02\x03\xff\xfe", 13);
  const InputError png = ParseExpectingError(garbage);
  EXPECT_EQ(png.line(), 1u);
  EXPECT_TRUE(Contains(png.what(), "binary")) << png.what();

  std::string random_bytes;
  unsigned state = 12345;
  for (int i = 0; i < 4096; ++i) {
    state = state * 1103515245u + 12345u;
    random_bytes += static_cast<char>((state >> 16) & 0xff);
  }
  const InputError random = ParseExpectingError(random_bytes);
  EXPECT_TRUE(Contains(random.what(), "binary") || Contains(random.what(), "UTF-16"))
      << random.what();

  const InputError latin1 = ParseExpectingError("t,gx,gy,gz,temp_\xB0""C\n0,1,2,3,20\n");
  EXPECT_EQ(latin1.line(), 1u);
  EXPECT_TRUE(Contains(latin1.what(), "save it as UTF-8")) << latin1.what();
  EXPECT_NO_THROW(ParseRecordingCsv("t,gx,gy,gz,temp_\xC2\xB0""C\n0,1,2,3,20\n", "utf8.csv"));

  const InputError gzip = ParseExpectingError(std::string("\x1f\x8b\x08\x00rest", 8));
  EXPECT_TRUE(Contains(gzip.what(), "gzip")) << gzip.what();
  const InputError xlsx = ParseExpectingError(std::string("PK\x03\x04rest", 8));
  EXPECT_TRUE(Contains(xlsx.what(), "export it as CSV")) << xlsx.what();
}

// `text` encoded as UTF-16 little- or big-endian (ASCII only).
std::string AsUtf16(const std::string& text, bool little_endian, bool with_bom) {
  std::string encoded;
  if (with_bom) encoded += little_endian ? "\xFF\xFE" : "\xFE\xFF";
  for (const char c : text) {
    if (little_endian) {
      encoded += c;
      encoded += '\0';
    } else {
      encoded += '\0';
      encoded += c;
    }
  }
  return encoded;
}

TEST(CsvReaderErrorTest, Utf16Refused) {
  const std::string text = GoodRows(3);
  for (const bool little_endian : {true, false}) {
    for (const bool with_bom : {true, false}) {
      const InputError error = ParseExpectingError(AsUtf16(text, little_endian, with_bom));
      EXPECT_EQ(error.line(), 0u);
      EXPECT_TRUE(Contains(error.what(), "looks like UTF-16")) << error.what();
      EXPECT_TRUE(Contains(error.what(), "save it as UTF-8")) << error.what();
    }
  }
}

TEST(CsvReaderErrorTest, OldMacLineEnds) {
  const InputError error = ParseExpectingError("t,gx,gy,gz\r0,1,2,3\r0.1,4,5,6\r");
  EXPECT_EQ(error.line(), 1u);
  EXPECT_TRUE(Contains(error.what(), "CR-only")) << error.what();
}

TEST(CsvReaderErrorTest, NonNumericFieldNamesLineAndColumn) {
  // Rows 2..56 are good, so the bad field sits on line 57.
  std::string text = GoodRows(55);
  text += "0.55,0.1,abc,0.3\n0.56,0.1,0.2,0.3\n";
  const InputError error = ParseExpectingError(text);
  EXPECT_EQ(error.line(), 57u);
  EXPECT_EQ(error.column(), "gy");
  EXPECT_TRUE(Contains(error.what(), "test.csv:57: column 'gy': 'abc' is not a number"))
      << error.what();
}

TEST(CsvReaderErrorTest, TrailingJunkAfterNumber) {
  const InputError unit = ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.1,4,5rad,6\n");
  EXPECT_EQ(unit.line(), 3u);
  EXPECT_EQ(unit.column(), "gy");
  const InputError two_numbers = ParseExpectingError("t,gx,gy,gz\n0,1 2,3,4\n");
  EXPECT_EQ(two_numbers.line(), 2u);
  EXPECT_EQ(two_numbers.column(), "gx");
}

TEST(CsvReaderErrorTest, ShortRow) {
  const InputError error = ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.1,4,5\n0.2,7,8,9\n");
  EXPECT_EQ(error.line(), 3u);
  EXPECT_EQ(error.column(), "gz");  // the first column the row lacks
  EXPECT_TRUE(Contains(error.what(), "too few fields")) << error.what();
  // A missing last field of an ignored column is still a short row.
  const InputError ignored = ParseExpectingError("t,gx,gy,gz,note\n0,1,2,3,a\n0.1,4,5,6\n");
  EXPECT_EQ(ignored.line(), 3u);
  EXPECT_TRUE(Contains(ignored.what(), "too few fields")) << ignored.what();
}

TEST(CsvReaderErrorTest, LongRow) {
  const InputError error = ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.1,4,5,6,7,8\n");
  EXPECT_EQ(error.line(), 3u);
  EXPECT_TRUE(Contains(error.what(), "too many fields")) << error.what();
  EXPECT_TRUE(Contains(error.what(), "this row has 6")) << error.what();
  const InputError trailing_comma = ParseExpectingError("t,gx,gy,gz\n0,1,2,3,\n");
  EXPECT_EQ(trailing_comma.line(), 2u);
  EXPECT_TRUE(Contains(trailing_comma.what(), "too many fields")) << trailing_comma.what();
}

TEST(CsvReaderErrorTest, EmptyRequiredField) {
  const InputError middle = ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.1,,5,6\n");
  EXPECT_EQ(middle.line(), 3u);
  EXPECT_EQ(middle.column(), "gx");
  EXPECT_TRUE(Contains(middle.what(), "empty field")) << middle.what();
  const InputError last = ParseExpectingError("t,gx,gy,gz\r\n0,1,2,3\r\n0.1,4,5,\r\n");
  EXPECT_EQ(last.line(), 3u);
  EXPECT_EQ(last.column(), "gz");
  const InputError blank = ParseExpectingError("t,gx,gy,gz\n   ,1,2,3\n");
  EXPECT_EQ(blank.line(), 2u);
  EXPECT_EQ(blank.column(), "t");
}

TEST(CsvReaderErrorTest, EmptyAccelField) {
  const InputError error = ParseExpectingError("t,gx,gy,gz,ax,ay,az\n0,1,2,3,4,,6\n");
  EXPECT_EQ(error.line(), 2u);
  EXPECT_EQ(error.column(), "ay");
}

TEST(CsvReaderErrorTest, EmptyLineInsideData) {
  const InputError error = ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n\n0.1,4,5,6\n");
  EXPECT_EQ(error.line(), 3u);
  EXPECT_TRUE(Contains(error.what(), "empty line")) << error.what();
}

TEST(CsvReaderErrorTest, NanAndInfRefused) {
  const struct {
    std::string row;
    std::string column;
  } cases[] = {{"0.1,nan,5,6", "gx"},  {"0.1,4,NaN,6", "gy"},  {"0.1,4,5,inf", "gz"},
               {"0.1,4,5,-inf", "gz"}, {"inf,4,5,6", "t"},     {"0.1,4,5,6,infinity", "ax"},
               {"0.1,4,5,6,1,-nan", "ay"},   {"0.1,4,5,6,1,1,INF", "az"}};
  for (const auto& test_case : cases) {
    std::string row = test_case.row;
    // Pad to the seven columns of the header.
    while (std::count(row.begin(), row.end(), ',') < 6) row += ",1";
    const InputError error =
        ParseExpectingError("t,gx,gy,gz,ax,ay,az\n0,1,2,3,0,0,9.8\n" + row + "\n");
    EXPECT_EQ(error.line(), 3u) << row;
    EXPECT_EQ(error.column(), test_case.column) << row;
    EXPECT_TRUE(Contains(error.what(), "not a finite number")) << error.what();
  }
}

TEST(CsvReaderErrorTest, OutOfRangeNumber) {
  const InputError error = ParseExpectingError("t,gx,gy,gz\n0,1e999,2,3\n");
  EXPECT_EQ(error.line(), 2u);
  EXPECT_EQ(error.column(), "gx");
}

TEST(CsvReaderErrorTest, RepeatedTimestamp) {
  const InputError error =
      ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.1,1,2,3\n0.1,1,2,3\n0.2,1,2,3\n");
  EXPECT_EQ(error.line(), 4u);
  EXPECT_EQ(error.column(), "t");
  EXPECT_TRUE(Contains(error.what(), "strictly increasing")) << error.what();
}

TEST(CsvReaderErrorTest, BackwardsTimestamp) {
  const InputError error =
      ParseExpectingError("gx,gy,gz,t\n1,2,3,0\n1,2,3,0.1\n1,2,3,0.2\n1,2,3,0.15\n");
  EXPECT_EQ(error.line(), 5u);
  EXPECT_EQ(error.column(), "t");
}

// ---- t: read exactly, from the first row (csv_time.h) ---------------------------------

TEST(CsvReaderTest, EpochSecondsCountFromTheFirstRowToTheNanosecond) {
  // As doubles, 1700000000.123456789 and the next row's time are 2.4e-7 s apart from
  // their neighbours: read as integers first, the 10 ms step stays exact.
  const Recording epoch = ParseRecordingCsv(
      "t,gx,gy,gz\n1700000000.123456789,0,0,0\n1700000000.133456789,0,0,0\n"
      "1700000000.143456789,0,0,0\n",
      "epoch_seconds.csv");
  ASSERT_EQ(epoch.size(), 3u);
  EXPECT_EQ(epoch.t_origin_ns, 1700000000123456789);
  EXPECT_EQ(epoch.t_s[0], 0.0);
  EXPECT_EQ(epoch.t_s[1], 0.01);
  EXPECT_EQ(epoch.t_s[2], 0.02);
}

TEST(CsvReaderTest, EveryTimeUnitIsReadExactly) {
  const std::pair<TimeUnit, const char*> files[] = {
      {TimeUnit::kMilliseconds, "t,gx,gy,gz\n1700000000000,0,0,0\n1700000000010,0,0,0\n"
                                "1700000000020.5,0,0,0\n"},
      {TimeUnit::kMicroseconds, "t,gx,gy,gz\n1700000000000000,0,0,0\n1700000000010000,0,0,0\n"
                                "1700000000020500,0,0,0\n"},
      {TimeUnit::kNanoseconds, "t,gx,gy,gz\n1700000000000000000,0,0,0\n"
                               "1700000000010000000,0,0,0\n1700000000020500000,0,0,0\n"},
      {TimeUnit::kSeconds, "t,gx,gy,gz\n1.7e9,0,0,0\n1.70000000001e9,0,0,0\n"
                           "17000000000205e-4,0,0,0\n"},
  };
  for (const auto& [unit, text] : files) {
    SCOPED_TRACE(TimeUnitName(unit));
    CsvReadOptions options;
    options.time_unit = unit;
    const Recording recording = ParseRecordingCsv(text, "units.csv", options);
    ASSERT_EQ(recording.size(), 3u);
    EXPECT_EQ(recording.t_origin_ns, 1700000000000000000);
    EXPECT_EQ(recording.t_s[0], 0.0);
    EXPECT_EQ(recording.t_s[1], 0.01);
    EXPECT_EQ(recording.t_s[2], 0.0205);
  }
}

TEST(CsvReaderTest, TimesStartingAtZeroAreTheDoublesTheirDecimalsName) {
  // What every file before --time-unit gave: the correctly rounded value of each decimal.
  const Recording recording =
      ParseRecordingCsv("t,gx,gy,gz\n0,0,0,0\n0.1,0,0,0\n0.30000,0,0,0\n1.7,0,0,0\n", "z.csv");
  ASSERT_EQ(recording.size(), 4u);
  EXPECT_EQ(recording.t_origin_ns, 0);
  EXPECT_EQ(recording.t_s[1], 0.1);
  EXPECT_EQ(recording.t_s[2], 0.3);
  EXPECT_EQ(recording.t_s[3], 1.7);
}

TEST(CsvReaderTest, TheClockBoundIsOnTheTimeSinceTheFirstRow) {
  std::string text = GoodRows(55);
  EXPECT_EQ(ParseRecordingCsv(text + "4e9,0,0,0\n", "bound.csv").size(), 56u);
  const InputError error = ParseExpectingError(text + "4.0000001e9,0,0,0\n");
  EXPECT_EQ(error.line(), 57u);
  EXPECT_EQ(error.column(), "t");
}

TEST(CsvReaderErrorTest, AMillisecondTimeAmongSecondsIsRefusedNamingTimeUnit) {
  // Rows 2..56 are good, so the millisecond time sits on line 57.
  std::string text = GoodRows(55);
  text += "1.7e12,0.1,0.2,0.3\n1.70000000001e12,0.1,0.2,0.3\n";
  const InputError error = ParseExpectingError(text);
  EXPECT_EQ(error.line(), 57u);
  EXPECT_EQ(error.column(), "t");
  EXPECT_EQ(std::string(error.what()),
            "test.csv:57: column 't': t = 1.7e12 s is beyond the +-292 years that shankcal's "
            "nanosecond clock holds (read with --time-unit s; if t counts finer units, pass "
            "--time-unit ms, us or ns)");
  // Within int64 nanoseconds but 126 years after the first row: beyond the splines' clock.
  const InputError late = ParseExpectingError(GoodRows(55) + "5e9,0.1,0.2,0.3\n");
  EXPECT_EQ(late.line(), 57u);
  EXPECT_EQ(std::string(late.what()),
            "test.csv:57: column 't': t = 5e+09 s after the first row is beyond the +-4e9 s "
            "that shankcal's nanosecond clock holds (read with --time-unit s; if t counts finer "
            "units, pass --time-unit ms, us or ns)");
}

TEST(CsvReaderErrorTest, EpochMillisecondsReadAsSecondsAreRefusedOnTheFirstRow) {
  // 1.7e12 s is 1.7e21 ns, beyond int64 nanoseconds.
  const InputError first =
      ParseExpectingError("t,gx,gy,gz\n1700000000000,0,0,0\n1700000000010,0,0,0\n");
  EXPECT_EQ(first.line(), 2u);
  EXPECT_EQ(first.column(), "t");
  EXPECT_TRUE(Contains(first.what(), "t = 1700000000000 s is beyond the +-292 years"))
      << first.what();
  EXPECT_TRUE(Contains(first.what(), "--time-unit ms")) << first.what();
  const InputError negative = ParseExpectingError("t,gx,gy,gz\n-1e10,0,0,0\n-0.99e10,0,0,0\n");
  EXPECT_EQ(negative.line(), 2u);
}

TEST(CsvReaderErrorTest, AnImplausibleSampleIntervalIsRefusedNamingTimeUnit) {
  // 100 Hz in milliseconds, read as seconds: a 0.1 Hz recording.
  std::string ms = "t,gx,gy,gz\n";
  for (int i = 0; i < 50; ++i) ms += std::to_string(10 * i) + ",0.1,0.2,0.3\n";
  const InputError error = ParseExpectingError(ms);
  EXPECT_EQ(error.line(), 0u);
  EXPECT_EQ(error.column(), "t");
  EXPECT_TRUE(Contains(error.what(), "the median sample interval is 10 s")) << error.what();
  EXPECT_TRUE(Contains(error.what(), "if t counts ms, pass --time-unit ms")) << error.what();
  CsvReadOptions in_ms;
  in_ms.time_unit = TimeUnit::kMilliseconds;
  EXPECT_EQ(ParseRecordingCsv(ms, "ms.csv", in_ms).t_s[1], 0.01);

  // Seconds read as microseconds: 10 ns apart, 100 MHz.
  CsvReadOptions in_us;
  in_us.time_unit = TimeUnit::kMicroseconds;
  const InputError fast = ParseExpectingError(GoodRows(50), in_us);
  EXPECT_TRUE(Contains(fast.what(), "pass --time-unit s")) << fast.what();

  // 1 Hz is an IMU's slowest: accepted; 0.5 Hz is not.
  EXPECT_NO_THROW(ParseRecordingCsv("t,gx,gy,gz\n0,0,0,0\n1,0,0,0\n2,0,0,0\n", "1hz.csv"));
  EXPECT_TRUE(Contains(ParseExpectingError("t,gx,gy,gz\n0,0,0,0\n2,0,0,0\n4,0,0,0\n").what(),
                       "--time-unit"));
}

TEST(CsvReaderTest, RateStandsForAMissingTimeColumn) {
  CsvReadOptions options;
  options.rate_hz = 58.82;
  const Recording recording =
      ParseRecordingCsv("gx,gy,gz\n1,2,3\n4,5,6\n7,8,9\n", "hugadb.csv", options);
  ASSERT_EQ(recording.size(), 3u);
  EXPECT_EQ(recording.t_s[0], 0.0);
  EXPECT_EQ(recording.t_s[1], 1.0 / 58.82);
  EXPECT_EQ(recording.t_s[2], 2.0 / 58.82);
  EXPECT_EQ(recording.gyro_rad_s[2], Eigen::Vector3d(7, 8, 9));
}

TEST(CsvReaderErrorTest, RateWithATimeColumnOrOutOfRangeIsRefused) {
  CsvReadOptions options;
  options.rate_hz = 100.0;
  const InputError error = ParseExpectingError("gx,t,gy,gz\n1,0,2,3\n", options);
  EXPECT_EQ(error.line(), 1u);
  EXPECT_EQ(error.column(), "t");
  EXPECT_TRUE(Contains(error.what(), "--rate is for files without a time column")) << error.what();
  EXPECT_TRUE(Contains(error.what(), "(column 2)")) << error.what();
  for (const double rate_hz : {0.5, 20000.0, -1.0}) {
    options.rate_hz = rate_hz;
    EXPECT_THROW(ParseRecordingCsv("gx,gy,gz\n1,2,3\n", "r.csv", options), UsageError);
  }
}

TEST(CsvReaderErrorTest, GyroInDegPerSecondReadAsRadPerSecond) {
  std::string text = "t,gx,gy,gz\n";
  const double gz_deg_s[] = {10, -120, 30, -310.5, 250, 5};  // largest on line 5
  for (int i = 0; i < 6; ++i) {
    text += std::to_string(0.01 * i) + ",2,-40," + std::to_string(gz_deg_s[i]) + "\n";
  }
  const InputError error = ParseExpectingError(text);
  EXPECT_EQ(error.line(), 5u);
  EXPECT_EQ(error.column(), "gz");
  EXPECT_TRUE(Contains(error.what(), "look like deg/s")) << error.what();
  EXPECT_TRUE(Contains(error.what(), "--gyro-unit deg/s")) << error.what();

  CsvReadOptions options;
  options.gyro_unit = GyroUnit::kDegPerSecond;
  EXPECT_NO_THROW(ParseRecordingCsv(text, "deg.csv", options));
}

TEST(CsvReaderErrorTest, GyroLimitNamesTheFileColumnDespiteAxisMapping) {
  CsvReadOptions options;
  options.axes = AxisMapping::Parse("-z,y,x");
  const InputError error = ParseExpectingError("t,gx,gy,gz\n0,0,0,1\n0.1,0,0,-90\n", options);
  EXPECT_EQ(error.line(), 3u);
  EXPECT_EQ(error.column(), "gz");
}

TEST(CsvReaderErrorTest, GyroImplausibleEvenInDegPerSecond) {
  CsvReadOptions options;
  options.gyro_unit = GyroUnit::kDegPerSecond;
  const InputError error =
      ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.1,4000,2,3\n", options);
  EXPECT_EQ(error.line(), 3u);
  EXPECT_EQ(error.column(), "gx");
  EXPECT_TRUE(Contains(error.what(), "check the gyro unit")) << error.what();
}

TEST(CsvReaderErrorTest, FirstProblemIsReported) {
  // Line 3 is short and line 4 is not numeric: the earlier problem wins.
  const InputError error = ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.1,4\n0.2,x,5,6\n");
  EXPECT_EQ(error.line(), 3u);
}

// ---- which column is which: --columns, --no-header --------------------------------------

TEST(CsvReaderTest, ColumnsChosenByNameOrNumber) {
  CsvReadOptions options;
  options.columns = CsvColumnChoice::Parse("t=time, gx=2,gy=wy ,gz=4");
  const Recording recording = ParseRecordingCsv(
      "time,wx,wy,wz,gx\n0,1,2,3,99\n0.01,4,5,6,99\n", "named.csv", options);
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.t_s[1], 0.01);
  // gx is column 2 (wx): the column named gx is then not read.
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_FALSE(recording.has_accel());
}

TEST(CsvReaderTest, FieldsNotChosenKeepTheColumnOfTheirName) {
  CsvReadOptions options;
  options.columns = CsvColumnChoice::Parse("t=timestamp");
  const Recording recording =
      ParseRecordingCsv("gx,gy,gz,timestamp\n1,2,3,0\n4,5,6,0.01\n", "partial.csv", options);
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
}

TEST(CsvReaderTest, NoHeaderReadsTheFirstLineAsData) {
  CsvReadOptions options;
  options.header = false;
  options.columns = CsvColumnChoice::Parse("t=1,gx=4,gy=5,gz=6,ax=7,ay=8,az=9");
  // PAMAP2's .dat layout, commas for spaces: t, activity, heart rate, gyro..., accel...
  const Recording recording = ParseRecordingCsv(
      "8.38,0,104,1,2,3,0.1,0.2,9.8\n8.39,0,104,4,5,6,0.3,0.4,9.7\n", "pamap2.csv", options);
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.t_s[1], 0.01);
  EXPECT_EQ(recording.gyro_rad_s[0], Eigen::Vector3d(1, 2, 3));
  ASSERT_TRUE(recording.has_accel());
  EXPECT_EQ(recording.accel_m_s2[1], Eigen::Vector3d(0.3, 0.4, 9.7));
  // Lines count from 1, the first data row, and fields are named by what they feed.
  const InputError error =
      ParseExpectingError("8.38,0,104,1,2,3,0,0,9\n8.39,0,104,abc,5,6,0,0,9\n", options);
  EXPECT_EQ(error.line(), 2u);
  EXPECT_EQ(error.column(), "gx");
}

TEST(CsvReaderErrorTest, AMissingColumnListsTheHeaderAndSuggestsColumns) {
  const InputError error = ParseExpectingError("time,wx,wy,wz\n0,1,2,3\n");
  EXPECT_EQ(error.line(), 1u);
  EXPECT_EQ(error.column(), "t");
  EXPECT_TRUE(Contains(error.what(), "the header has: time,wx,wy,wz")) << error.what();
  EXPECT_TRUE(Contains(error.what(), "--columns t=NAME,gx=NAME,gy=NAME,gz=NAME")) << error.what();
  EXPECT_TRUE(Contains(error.what(), "--rate HZ")) << error.what();
}

TEST(CsvReaderErrorTest, ColumnChoicesTheFileCannotMeetAreRefusedOnLineOne) {
  struct Case {
    const char* text;
    const char* columns;
    bool header;
    const char* column;  // the message's column
    const char* needle;
  };
  const Case cases[] = {
      {"time,wx,wy,wz\n0,1,2,3\n", "t=time,gx=wx,gy=wy,gz=gyro_z", true, "gyro_z",
       "--columns gz=gyro_z: no such column (the header has: time,wx,wy,wz)"},
      {"t,gx,gy,gz\n0,1,2,3\n", "gz=9", true, "gz", "--columns gz=9: there is no column 9"},
      {"0,1,2,3\n", "t=1,gx=2,gy=3,gz=w", false, "gz", "has no column names; give column numbers"},
      {"0,1,2,3\n", "t=1,gx=2,gy=3", false, "gz", "--no-header: give gz's column number"},
      {"t,gx,gy,gz\n0,1,2,3\n", "gx=gy", true, "gy",
       "column 3 would feed both gx and gy (one chosen with --columns, one by its name)"},
      {"0,1,2,3\n", "t=1,gx=2,gy=2,gz=4", false, "2", "column 2 would feed both gx and gy"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.columns);
    CsvReadOptions options;
    options.header = c.header;
    options.columns = CsvColumnChoice::Parse(c.columns);
    const InputError error = ParseExpectingError(c.text, options);
    EXPECT_EQ(error.line(), 1u);
    EXPECT_EQ(error.column(), c.column);
    EXPECT_TRUE(Contains(error.what(), c.needle)) << error.what();
  }
}

TEST(CsvColumnChoiceTest, ParsesAndPrintsTheSameChoice) {
  const CsvColumnChoice choice = CsvColumnChoice::Parse(" gz = z ,t=1,gx=x,gy=y");
  EXPECT_EQ(choice.by_field[0], "1");
  EXPECT_EQ(choice.by_field[3], "z");
  EXPECT_EQ(choice.ToString(), "t=1,gx=x,gy=y,gz=z");
  EXPECT_EQ(CsvColumnChoice::Parse(choice.ToString()).ToString(), choice.ToString());
  EXPECT_EQ(CsvColumnChoice::Parse("").ToString(), "");
  for (const char* bad : {"q=1", "gx=1,gx=2", "gx=", "gx=0", "gx", "gx=1,,gy=2"}) {
    try {
      CsvColumnChoice::Parse(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const UsageError& e) {
      EXPECT_TRUE(Contains(e.what(), "--columns")) << e.what();
    }
  }
}

// ---- NaN and inf: refused, or dropped with --nonfinite drop -----------------------------

TEST(CsvReaderErrorTest, NonFiniteIsRefusedByDefaultNamingLineAndTheWayRound) {
  const InputError error = ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.01,1,NaN,3\n");
  EXPECT_EQ(error.line(), 3u);
  EXPECT_EQ(error.column(), "gy");
  EXPECT_TRUE(Contains(error.what(), "'NaN' is not a finite number (--nonfinite drop drops such "
                                     "rows)"))
      << error.what();
}

TEST(CsvReaderTest, DropRemovesTheRowsWithNaNOrInfInAColumnUsed) {
  CsvReadOptions options;
  options.nonfinite = NonFinitePolicy::kDrop;
  CsvReadReport report;
  const Recording recording = ParseRecordingCsv(
      "t,gx,gy,gz,temp,ax,ay,az\n"
      "0,1,2,3,nan,0,0,9.8\n"        // temp is not read: kept
      "0.01,nan,2,3,1,0,0,9.8\n"     // line 3
      "0.02,1,-inf,3,1,0,0,9.8\n"
      "nan,1,2,3,1,0,0,9.8\n"
      "0.04,1,2,3,1,0,inf,9.8\n"     // the accelerometer is used
      "0.05,4,5,6,1,0,0,9.8\n",
      "pamap2.csv", options, &report);
  ASSERT_EQ(recording.size(), 2u);
  EXPECT_EQ(recording.t_s[0], 0.0);
  EXPECT_EQ(recording.t_s[1], 0.05);
  EXPECT_EQ(recording.gyro_rad_s[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(recording.accel_m_s2.size(), 2u);
  EXPECT_EQ(report.nonfinite_rows_dropped, 4u);
  EXPECT_EQ(report.first_dropped_line, 3u);
  // Text that is not a number is still refused, and so is an empty field.
  EXPECT_EQ(ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.01,x,2,3\n", options).line(), 3u);
  EXPECT_EQ(ParseExpectingError("t,gx,gy,gz\n0,1,2,3\n0.01,,2,3\n", options).line(), 3u);
}

TEST(CsvReaderErrorTest, DroppingEveryRowIsRefusedNotAnEmptyRecording) {
  // Found by the fuzzer: a file whose only row has a NaN read as 0 samples.
  CsvReadOptions options;
  options.nonfinite = NonFinitePolicy::kDrop;
  const InputError error =
      ParseExpectingError("t,gx,gy,gz\n0.01,nan,2,1700000000123456789\n", options);
  EXPECT_EQ(error.line(), 2u);
  EXPECT_TRUE(Contains(error.what(), "every data row has NaN or inf")) << error.what();
  EXPECT_TRUE(Contains(error.what(), "1 dropped")) << error.what();
}


// ---- the times alone (CsvReadOptions::check_rates false) ----------------------------------

// What `calibrate --low-memory` reads first: the t field of every line, the rest unread.
CsvReadOptions TimesAlone(bool check_rates) {
  CsvReadOptions options;
  options.keep_gyro = false;
  options.keep_accel = false;
  options.check_rates = check_rates;
  return options;
}

TEST(CsvReaderTimesAloneTest, GivesTheTimesOfTheCheckedRead) {
  std::string accel = "gx,t,gy,note,gz,ax,ay,az\n";  // t second, an ignored column
  for (int i = 0; i < 300; ++i) {
    accel += "0.1," + std::to_string(1700000000.0 + 0.01 * i) + ",-0.2,walk,0.3,1,9.8,0\n";
  }
  CsvReadOptions no_header_options = TimesAlone(false);
  no_header_options.header = false;
  no_header_options.columns = CsvColumnChoice::Parse("t=1,gx=2,gy=3,gz=4");
  CsvReadOptions rate_options = TimesAlone(false);
  rate_options.rate_hz = 50.0;
  const struct {
    std::string text;
    CsvReadOptions options;
  } files[] = {
      {GoodRows(500), TimesAlone(false)},
      {accel, TimesAlone(false)},
      {"t,gx,gy,gz\r\n0,1,2,3\r\n0.01,4,5,6\r\n0.025,7,8,9", TimesAlone(false)},
      {"0,1,2,3\n0.01,4,5,6\n0.02,7,8,9\n", no_header_options},
      {"gx,gy,gz\n1,2,3\n4,5,6\n7,8,9\n\n\n", rate_options},
  };
  for (const auto& file : files) {
    CsvReadOptions checked = file.options;
    checked.check_rates = true;
    const Recording quick = ParseRecordingCsv(file.text, "test.csv", file.options);
    const Recording whole = ParseRecordingCsv(file.text, "test.csv", checked);
    ASSERT_GT(whole.size(), 0u);
    EXPECT_EQ(quick.t_s, whole.t_s) << file.text.substr(0, 60);
    EXPECT_EQ(quick.t_origin_ns, whole.t_origin_ns);
    EXPECT_TRUE(quick.gyro_rad_s.empty() && quick.gyro_f32_rad_s.empty());
  }
}

TEST(CsvReaderTimesAloneTest, ReportsWhatItMeetsAsTheCheckedRead) {
  const std::string good = GoodRows(60);  // lines 2-61
  const std::string broken[] = {
      good + "0.6x,0.1,0.2,0.3\n",                        // a time that is no number
      good + "0.10,0.1,0.2,0.3\n",                        // t going back
      good + "0.60,0.1,x,0.3\n0.6x,0.1,0.2,0.3\n",       // a bad rate before a bad time
      good + "0.60,0.1,0.2,0.3\n\n0.70,0.1,0.2,0.3\n",  // an empty line inside the data
      "gx,gy,gz,t\n1,2,3,0\n1,2\n1,2,3,0.02\n",         // a row that ends before its t
  };
  for (const std::string& text : broken) {
    const InputError whole = ParseExpectingError(text, TimesAlone(true));
    const InputError quick = ParseExpectingError(text, TimesAlone(false));
    SCOPED_TRACE(whole.what());
    EXPECT_EQ(std::string(quick.what()), std::string(whole.what()));
    EXPECT_EQ(quick.line(), whole.line());
    EXPECT_EQ(quick.column(), whole.column());
  }
}

// The rates' read checks them (recording_blocks_test.cc: it reports each of these as the
// checked read does).
TEST(CsvReaderTimesAloneTest, LeavesTheFieldsAfterTheTimeToTheRatesRead) {
  const std::string good = GoodRows(60);
  for (const std::string& row : {"0.60,0.1,abc,0.3\n", "0.60,0.1,0.2\n", "0.60,0.1,0.2,0.3,0.4\n",
                                 "0.60,nan,0.2,0.3\n", "0.60,0.1,0.2,60\n"}) {
    EXPECT_THROW(ParseRecordingCsv(good + row, "test.csv", TimesAlone(true)), InputError) << row;
    EXPECT_EQ(ParseRecordingCsv(good + row, "test.csv", TimesAlone(false)).size(), 61u) << row;
  }
}

TEST(CsvReaderTimesAloneTest, IsRefusedWhereItCouldNotTellTheRowsKept) {
  for (const auto& change : std::vector<void (*)(CsvReadOptions&)>{
           [](CsvReadOptions& o) { o.keep_gyro = true; },
           [](CsvReadOptions& o) { o.keep_accel = true; },
           [](CsvReadOptions& o) { o.nonfinite = NonFinitePolicy::kDrop; }}) {
    CsvReadOptions options = TimesAlone(false);
    change(options);
    EXPECT_THROW(options.Validate(), std::invalid_argument);
  }
  EXPECT_NO_THROW(TimesAlone(false).Validate());
}

}  // namespace
}  // namespace shankcal
