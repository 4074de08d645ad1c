// Number formatting for the CSV writers (internal): fixed decimals without locale or
// iostreams, and the shortest text that reads back as the same double.
#pragma once

#include <string>

#include <Eigen/Core>

namespace shankcal {

// Appends `value` with `decimals` digits after the point.
void AppendFixed(std::string& out, double value, int decimals);

// Appends ",x,y,z", each with `decimals` digits.
void AppendVector(std::string& row, const Eigen::Vector3d& v, int decimals);

// Appends the shortest text that reads back as `value`, so that times survive exactly.
void AppendRoundTrip(std::string& out, double value);

}  // namespace shankcal
