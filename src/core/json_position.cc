// Where a field of a JSON text is (src/core/json_position.h).
#include "core/json_position.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace shankcal::internal {
namespace {

// One step of a field path: an object's key or an array's element.
struct PathStep {
  bool is_index = false;
  std::string_view key;
  std::size_t index = 0;
};

// "a.b[1][2].c" -> a, b, [1], [2], c. A malformed index ends the path there.
std::vector<PathStep> SplitPath(std::string_view path) {
  std::vector<PathStep> steps;
  std::size_t at = 0;
  while (at < path.size()) {
    const std::size_t end = std::min(path.find_first_of(".[", at), path.size());
    if (end > at) steps.push_back({false, path.substr(at, end - at), 0});
    at = end;
    while (at < path.size() && path[at] == '[') {
      const std::size_t close = path.find(']', at);
      if (close == std::string_view::npos || close == at + 1) return steps;
      std::size_t index = 0;
      for (std::size_t k = at + 1; k < close; ++k) {
        if (path[k] < '0' || path[k] > '9') return steps;
        index = 10 * index + static_cast<std::size_t>(path[k] - '0');
      }
      steps.push_back({true, {}, index});
      at = close + 1;
    }
    if (at < path.size() && path[at] == '.') ++at;
  }
  return steps;
}

// A scan of `text` that follows `steps`: it descends only into the values on the path and
// skips every other value whole.
class PathScanner {
 public:
  PathScanner(std::string_view text, std::vector<PathStep> steps)
      : text_(text), steps_(std::move(steps)) {}

  // The offset of the deepest value on the path (npos for none).
  std::size_t Scan() {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") at_ = 3;
    SkipSpace();
    Value(0);
    return best_offset_;
  }

 private:
  // A value starts at at_, reached by the first `matched` steps.
  void Value(std::size_t matched) {
    if (failed_ || at_ >= text_.size()) return Fail();
    // ">=": a key given twice is read where it is last given.
    if (best_offset_ == std::string_view::npos || matched >= best_depth_) {
      best_offset_ = at_;
      best_depth_ = matched;
    }
    const bool deeper = matched < steps_.size();
    const char c = text_[at_];
    if (c == '{' && deeper && !steps_[matched].is_index) {
      Members(matched);
    } else if (c == '[' && deeper && steps_[matched].is_index) {
      Elements(matched);
    } else {
      Skip();
    }
  }

  void Members(std::size_t matched) {
    ++at_;  // '{'
    SkipSpace();
    if (Peek() == '}') return void(++at_);
    while (!failed_) {
      if (Peek() != '"') return Fail();
      const std::string_view key = StringBody();
      SkipSpace();
      if (Peek() != ':') return Fail();
      ++at_;
      SkipSpace();
      if (key == steps_[matched].key) {
        Value(matched + 1);
      } else {
        Skip();
      }
      if (!AfterItem('}')) return;
    }
  }

  void Elements(std::size_t matched) {
    ++at_;  // '['
    SkipSpace();
    if (Peek() == ']') return void(++at_);
    for (std::size_t i = 0; !failed_; ++i) {
      if (i == steps_[matched].index) {
        Value(matched + 1);
      } else {
        Skip();
      }
      if (!AfterItem(']')) return;
    }
  }

  // After an item: a comma (true: another item follows) or the closing bracket (false).
  bool AfterItem(char close) {
    SkipSpace();
    if (Peek() == ',') {
      ++at_;
      SkipSpace();
      return true;
    }
    if (Peek() == close) ++at_;
    else Fail();
    return false;
  }

  // Skips one value whole: a string, a nested object or array, or a scalar.
  void Skip() {
    int depth = 0;
    do {
      const char c = Peek();
      if (c == '\0') return Fail();
      if (c == '"') {
        StringBody();
      } else if (c == '{' || c == '[') {
        ++depth;
        ++at_;
      } else if (c == '}' || c == ']') {
        if (depth == 0) return Fail();
        --depth;
        ++at_;
      } else if (depth > 0) {
        ++at_;  // commas, colons, space and scalars inside the value
      } else {
        // A scalar: up to the next delimiter.
        while (at_ < text_.size() && std::string_view(",}] \t\r\n").find(text_[at_]) ==
                                         std::string_view::npos) {
          ++at_;
        }
      }
    } while (depth > 0 && !failed_);
  }

  // At a '"': its string's raw text (escapes as written), at_ past its closing quote.
  std::string_view StringBody() {
    const std::size_t begin = ++at_;
    while (at_ < text_.size() && text_[at_] != '"') at_ += text_[at_] == '\\' ? 2 : 1;
    if (at_ >= text_.size()) {
      Fail();
      return {};
    }
    return text_.substr(begin, at_++ - begin);
  }

  void SkipSpace() {
    constexpr std::string_view kSpace = " \t\r\n";
    while (at_ < text_.size() && kSpace.find(text_[at_]) != std::string_view::npos) ++at_;
  }
  char Peek() const { return at_ < text_.size() ? text_[at_] : '\0'; }
  void Fail() { failed_ = true; }

  std::string_view text_;
  std::vector<PathStep> steps_;
  std::size_t at_ = 0;
  bool failed_ = false;
  std::size_t best_offset_ = std::string_view::npos;
  std::size_t best_depth_ = 0;
};

}  // namespace

std::size_t JsonValueLine(std::string_view text, std::string_view path) {
  const std::size_t offset = PathScanner(text, SplitPath(path)).Scan();
  if (offset == std::string_view::npos) return 0;
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + offset, '\n'));
}

}  // namespace shankcal::internal
