// Number formatting for the CSV writers (src/io/text_format.h).
#include "io/text_format.h"

#include <charconv>
#include <string_view>

namespace shankcal {

void AppendFixed(std::string& out, double value, int decimals) {
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, decimals);
  if (result.ec != std::errc()) {
    out.append("nan");
    return;
  }
  // "-0.000" reads as a sign error in a table; print it as zero.
  std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
  if (text.size() > 1 && text[0] == '-' && text.find_first_not_of("-0.") == std::string_view::npos) {
    text.remove_prefix(1);
  }
  out.append(text);
}

void AppendVector(std::string& row, const Eigen::Vector3d& v, int decimals) {
  for (int i = 0; i < 3; ++i) {
    row.push_back(',');
    AppendFixed(row, v[i], decimals);
  }
}

void AppendRoundTrip(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, static_cast<std::size_t>(result.ptr - buffer));
}

}  // namespace shankcal
