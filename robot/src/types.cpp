#include "catchsim/robot/types.hpp"

#include <charconv>

namespace catchsim {

std::string format_value(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // the shortest text that reads back to v
  return std::string(buf, r.ptr);
}

std::string shown_path(const std::string& path) { return path.empty() ? "(an empty path)" : path; }

}  // namespace catchsim
