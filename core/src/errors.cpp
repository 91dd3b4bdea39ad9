#include "catchsim/core/errors.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>

namespace catchsim {

void throw_file_error(const std::string& what, int error_number) {
  const std::string message = what + ": " + std::strerror(error_number);
  switch (error_number) {
    case ENOTDIR:
    case ENAMETOOLONG:
    case ENOENT:
    case EISDIR:
    case ELOOP:
    case EEXIST:
      throw InputError(message);
    default:
      throw IoError(message);
  }
}

std::string format_value(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // the shortest text that reads back to v
  return std::string(buf, r.ptr);
}

std::string shown_message(std::string_view text) {
  std::string out;
  out.reserve(std::min(text.size(), kMaxMessageBytes) + 16);
  std::size_t i = 0;
  for (; i < text.size() && out.size() < kMaxMessageBytes; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (i < text.size()) {
    // Not inside a UTF-8 sequence: back to the start of the character the cut fell in.
    while (i > 0 && !out.empty() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) {
      --i;
      out.pop_back();
    }
    out += "... (" + std::to_string(text.size() - i) + " more bytes)";
  }
  return out;
}

std::string shown_path(const std::string& path) { return path.empty() ? "(an empty path)" : path; }

}  // namespace catchsim
