// Where a field of a JSON text is (internal): the 1-based line of the value that a field
// path such as "offset.segments[1].start_s" names, so that a message about a bad value
// can say "cal.json:7: field 'offset.segments[1].start_s': ..." and `sed -n 7p` shows it.
// nlohmann::json (3.11, Debian 12) keeps no positions, so the text is scanned again, only
// when a message is made.
#pragma once

#include <cstddef>
#include <string_view>

namespace shankcal::internal {

// The line of the value at `path` in `text` (keys joined by '.', array elements as
// "[i]"; the empty path is the whole text's value). For a path that the text does not
// hold (a required key left out), the line of the deepest value on the way to it: the
// object that lacks the key. A key given twice counts where it is last given (as
// nlohmann::json reads it). 0 for text that is not JSON up to that point or holds no
// value at all.
std::size_t JsonValueLine(std::string_view text, std::string_view path);

}  // namespace shankcal::internal
