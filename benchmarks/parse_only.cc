// shankcal_parse_only IN.csv [--repeat N] [--threads N] [--as-calibrate | --times-alone |
// --times-checked]: reads a recording CSV with ReadRecordingCsv (on 2 threads by default,
// as the CLI does) and prints its rows, its size and the parse throughput. run_scaling.sh
// uses it to measure the parse on the same files that `shankcal grid` and `shankcal
// calibrate` read.
//
// Output (one line, space-separated key=value, for scripts):
//   rows=5040000 bytes=231234567 threads=2 seconds=0.412 mb_per_s=561.2
// --as-calibrate reads it as `grid` and `calibrate` do: the gyro in float32, the
// accelerometer's columns checked but not kept. --times-alone reads it as the first of
// `--low-memory`'s two reads does: each line's t alone (CsvReadOptions::check_rates false);
// --times-checked keeps the times alone but checks every field, as that read did before.
// With --repeat N the file is read N times and the median time is reported (the first read
// also warms the page cache, so a single read includes whatever I/O the cache misses).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <sys/stat.h>

#include "shankcal/csv_reader.h"
#include "shankcal/recording.h"

int main(int argc, char** argv) {
  const char* usage =
      "usage: shankcal_parse_only IN.csv [--repeat N] [--threads N] [--as-calibrate | "
      "--times-alone | --times-checked]\n";
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(stderr, "%s", usage);
    return 1;
  }
  const std::string path = argv[1];
  int repeat = 1;
  shankcal::CsvReadOptions options;
  options.threads = 2;
  for (int i = 2; i < argc; i += 2) {
    if (std::strcmp(argv[i], "--times-alone") == 0 ||
        std::strcmp(argv[i], "--times-checked") == 0) {
      options.keep_gyro = false;
      options.keep_accel = false;
      options.check_rates = std::strcmp(argv[i], "--times-checked") == 0;
      --i;  // a flag without a value
      continue;
    }
    if (std::strcmp(argv[i], "--as-calibrate") == 0) {
      options.float32_gyro = true;
      options.keep_accel = false;
      --i;  // a flag without a value
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s", usage);
      return 1;
    }
    if (std::strcmp(argv[i], "--repeat") == 0) {
      repeat = std::max(1, std::atoi(argv[i + 1]));
    } else if (std::strcmp(argv[i], "--threads") == 0) {
      options.threads = std::max(1, std::atoi(argv[i + 1]));
    } else {
      std::fprintf(stderr, "%s", usage);
      return 1;
    }
  }

  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    std::fprintf(stderr, "shankcal_parse_only: cannot stat %s\n", path.c_str());
    return 2;
  }
  const double bytes = static_cast<double>(info.st_size);

  std::vector<double> seconds;
  std::size_t rows = 0;
  try {
    for (int r = 0; r < repeat; ++r) {
      const auto start = std::chrono::steady_clock::now();
      const shankcal::Recording recording = shankcal::ReadRecordingCsv(path, options);
      const auto stop = std::chrono::steady_clock::now();
      rows = recording.size();
      seconds.push_back(std::chrono::duration<double>(stop - start).count());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shankcal_parse_only: %s\n", e.what());
    return 2;
  }
  std::sort(seconds.begin(), seconds.end());
  const double median_s = seconds[seconds.size() / 2];
  std::printf("rows=%zu bytes=%.0f threads=%d seconds=%.4f mb_per_s=%.1f\n", rows, bytes,
              options.threads, median_s, bytes / 1e6 / median_s);
  return 0;
}
