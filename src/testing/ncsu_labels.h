// The activity labels of the shared NCSU recordings (../shared/realdata, SOURCES.md), for the
// real-data tests and benchmarks/realdata_injection.cc.
#pragma once

#include <cmath>
#include <fstream>
#include <map>
#include <string>

namespace shankcal::testing {

// Labels at 10 Hz: 0 standing or level walking, 1 stairs down, 2 stairs up, 3 grass. The
// file is "t,label" with a header; the map is keyed by round(10 t).
inline std::map<long long, int> ReadNcsuLabels(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::map<long long, int> labels;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    labels[std::llround(std::stod(line.substr(0, comma)) * 10.0)] = std::stoi(line.substr(comma + 1));
  }
  return labels;
}

// The label at t: the first one at or after t, else the last.
inline int NcsuLabelAt(const std::map<long long, int>& labels, double t_s) {
  auto it = labels.lower_bound(std::llround(t_s * 10.0));
  if (it == labels.end()) --it;
  return it->second;
}

}  // namespace shankcal::testing
