#pragma once
// The CSV cells of the throws and recordings files: comma-separated, blanks trimmed, no quoting.

#include "catchsim/core/fields.hpp"
#include "catchsim/core/errors.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace catchsim::csv {

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

inline std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// The whole cell as a finite number; false for text, a trailing character, NaN or overflow.
inline bool finite_number(const std::string& cell, double& v) {
  errno = 0;
  char* end = nullptr;
  v = std::strtod(cell.c_str(), &end);
  return !cell.empty() && end == cell.c_str() + cell.size() && errno != ERANGE && std::isfinite(v);
}

/// The rows of a CSV file, blank lines and # comments skipped, and the bad lines reported by
/// number (the first 20 of them listed).
class Rows {
 public:
  /// A CSV file larger than this is refused before it is read (an hour of a 250 Hz recording is
  /// 32 MB), and a line longer than kMaxLine is refused when it is met.
  static constexpr std::uint64_t kMaxBytes = 1ull << 30;
  static constexpr std::size_t kMaxLine = 1u << 20;
  /// InputError "PATH: cannot open WHAT" when the file cannot be read. Only regular files: a
  /// device such as /dev/zero is one endless line (a 32 GB allocation under the sanitizers).
  Rows(const std::string& path, const std::string& what) : path_(path), buf_(kMaxLine + 1) {
    // Checked through the one opener (without blocking, regular files only), then streamed.
    const std::uint64_t size = fields::regular_file_size(path, what);
    if (size > kMaxBytes)
      throw InputError(path + ": " + what + " of " + std::to_string(size) + " bytes exceeds the limit of " +
                       std::to_string(kMaxBytes));
    in_.open(path);
    if (!in_) throw InputError(shown_path(path) + ": cannot open " + what);
  }
  /// The next row's cells; false at the end.
  bool next(std::vector<std::string>& row) {
    while (in_.peek() != std::ifstream::traits_type::eof()) {
      in_.getline(buf_.data(), static_cast<std::streamsize>(buf_.size()));
      ++line_;
      if (in_.fail() && !in_.eof())
        throw InputError(path_ + ":" + std::to_string(line_) + ": a line over " + std::to_string(kMaxLine) +
                         " bytes, which no CSV row here is");
      // All of the line's bytes (a NUL among them too), less the newline read with it.
      text_.assign(buf_.data(), static_cast<std::size_t>(in_.gcount()) - (in_.eof() ? 0 : 1));
      if (!text_.empty() && text_.back() == '\r') text_.pop_back();
      // The byte-order mark a spreadsheet's "CSV UTF-8" export begins with is no part of the header.
      if (line_ == 1 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) text_.erase(0, 3);
      const std::string t = trim(text_);
      if (t.empty() || t[0] == '#') continue;
      row = cells(t);
      return true;
    }
    return false;
  }
  int line() const { return line_; }
  const std::string& text() const { return text_; }
  void bad(const std::string& what) {
    if (++bad_ <= 20) errors_ += "\n  " + path_ + ":" + std::to_string(line_) + ": " + what;
  }
  int bad_lines() const { return bad_; }
  /// InputError "PATH: N bad lines" with the list, when there were any.
  void throw_if_bad() const {
    if (bad_ > 0)
      throw InputError(path_ + ": " + std::to_string(bad_) + " bad line" + (bad_ > 1 ? "s" : "") + errors_);
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<char> buf_;
  std::string text_, errors_;
  int line_ = 0, bad_ = 0;
};

}  // namespace catchsim::csv
