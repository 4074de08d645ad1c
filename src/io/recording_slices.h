// Evenly spread slices of a recording file, each read as a small recording of its own
// (internal): for a statistic that needs columns the full read drops (the accelerometer,
// which grid and calibrate do not keep: about 120 MB on a 14 h day), without holding them
// for the whole file. Only the public reader (ReadRecordingCsv's parser) reads the rows.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "shankcal/csv_reader.h"
#include "shankcal/recording.h"

namespace shankcal::internal {

struct SliceOptions {
  std::size_t max_slices = 32;        // at most this many slices ...
  std::size_t slice_bytes = 1 << 20;  // ... of about this many bytes of whole lines each
};

// Reads up to max_slices slices of `path`, spread evenly over its data (the whole file
// when it holds no more than max_slices * slice_bytes), each as header + whole lines,
// with `options` (the accelerometer kept; each slice parsed on one thread, up to
// options.threads slices at once), and calls visit(slice) on each in file order, on the
// calling thread, until it returns false. A slice the reader refuses (a blank tail, every row
// dropped) is skipped: the full read has already checked the file. Times count from each
// slice's first row. Returns the number of slices visited; 0 for a file that is not a
// regular file (a pipe), which cannot be read twice.
std::size_t ForEachRecordingSlice(const std::string& path, const CsvReadOptions& options,
                                  const std::function<bool(const Recording&)>& visit,
                                  const SliceOptions& slices = {});

}  // namespace shankcal::internal
