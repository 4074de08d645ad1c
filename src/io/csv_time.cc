// The t column's unit and the sample-interval check (csv_time.h).
#include "io/csv_time.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/csv_text.h"
#include "shankcal/errors.h"

namespace shankcal {

TimeUnit ParseTimeUnit(std::string_view text) {
  if (text == "s") return TimeUnit::kSeconds;
  if (text == "ms") return TimeUnit::kMilliseconds;
  if (text == "us") return TimeUnit::kMicroseconds;
  if (text == "ns") return TimeUnit::kNanoseconds;
  throw UsageError("--time-unit: '" + internal::csv::Printable(text) +
                   "' is not a known unit; use s, ms, us or ns");
}

const char* TimeUnitName(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kSeconds: return "s";
    case TimeUnit::kMilliseconds: return "ms";
    case TimeUnit::kMicroseconds: return "us";
    case TimeUnit::kNanoseconds: return "ns";
  }
  return "s";
}

namespace internal::csv {

int NsDigits(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kSeconds: return 9;
    case TimeUnit::kMilliseconds: return 6;
    case TimeUnit::kMicroseconds: return 3;
    case TimeUnit::kNanoseconds: return 0;
  }
  return 9;
}

bool TimeValueToNs(double value, int ns_digits, std::int64_t* t_ns) {
  const double ns = std::round(value * std::pow(10.0, ns_digits));
  // 2^63 is a double; anything at or beyond it is not an int64.
  if (!std::isfinite(ns) || std::abs(ns) >= 9.2233720368547758e18) return false;
  *t_ns = static_cast<std::int64_t>(ns);
  return true;
}

void CheckSampleIntervalPlausible(const std::string& name, TimeUnit unit,
                                  const std::vector<double>& t_s) {
  if (t_s.size() < 2) return;
  constexpr std::size_t kMaxIntervals = 4097;
  const std::size_t intervals = t_s.size() - 1;
  const std::size_t count = std::min(intervals, kMaxIntervals);
  std::vector<double> sampled(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t k = count == intervals ? i : i * (intervals - 1) / (count - 1);
    sampled[i] = t_s[k + 1] - t_s[k];
  }
  std::nth_element(sampled.begin(), sampled.begin() + static_cast<std::ptrdiff_t>(count / 2),
                   sampled.end());
  const double median_s = sampled[count / 2];
  if (median_s >= kMinSampleIntervalS && median_s <= kMaxSampleIntervalS) return;

  // The unit that would put the interval nearest 10 ms, the middle of IMU rates.
  const double interval_in_unit = median_s * std::pow(10.0, 9 - NsDigits(unit));
  const TimeUnit units[] = {TimeUnit::kSeconds, TimeUnit::kMilliseconds,
                            TimeUnit::kMicroseconds, TimeUnit::kNanoseconds};
  const TimeUnit* best = nullptr;
  double best_distance = 0.0;
  for (const TimeUnit& candidate : units) {
    const double as_s = interval_in_unit * std::pow(10.0, NsDigits(candidate) - 9);
    if (as_s < kMinSampleIntervalS || as_s > kMaxSampleIntervalS) continue;
    const double distance = std::abs(std::log10(as_s / 0.01));
    if (best == nullptr || distance < best_distance) best = &candidate, best_distance = distance;
  }
  const std::string hint =
      best != nullptr ? std::string("if t counts ") + TimeUnitName(*best) +
                            ", pass --time-unit " + TimeUnitName(*best)
                      : std::string("check the t column and --time-unit");
  char what[400];
  std::snprintf(what, sizeof what,
                "the median sample interval is %s %s (read with --time-unit %s), which no IMU "
                "samples at (%g s to %g s, 1 Hz to 10 kHz); %s",
                FormatNumber(interval_in_unit).c_str(), TimeUnitName(unit), TimeUnitName(unit),
                kMinSampleIntervalS, kMaxSampleIntervalS, hint.c_str());
  throw InputError(name, 0, "t", what);
}

}  // namespace internal::csv
}  // namespace shankcal
