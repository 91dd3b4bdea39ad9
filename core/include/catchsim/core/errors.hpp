#pragma once
/// The errors every catchsim area shares, and how their messages show values and paths.

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace catchsim {

/// A message as an error holds it: bytes below 0x20 other than newline and tab, and 0x7f, shown
/// as \xNN (a NUL once cut a message short where it was printed; an escape sequence would drive the
/// terminal), and the whole cut past kMaxMessageBytes with the count left out, so that no input
/// echoed in it, however long, makes a message of its size.
std::string shown_message(std::string_view text);
inline constexpr std::size_t kMaxMessageBytes = 4096;

/// Bad input from a file, a flag or a caller: the message names the source, field and value.
/// An error about one configuration field also carries that field's path ("mocap.noise_sigma",
/// relative to the field list that was read or validated), so that a caller can tell which of its
/// inputs set it (the flag, the sweep parameter) without searching the message.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::string_view what, std::string field = {})
      : std::runtime_error(shown_message(what)), field_(std::move(field)) {}
  /// The same error with `prefix` ("--noise: ") before its message, the field kept.
  InputError within(std::string_view prefix) const { return InputError(std::string(prefix) + what(), field_); }
  /// Empty when the error is not about one field.
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

/// The machine refused a read or write of a place the input named correctly: a full disk, a
/// read-only file system, missing permissions. Not the user's input: the same command succeeds
/// once there is room. Python sees it as an OSError, the command line exits 4.
class IoError : public std::runtime_error {
 public:
  explicit IoError(std::string_view what) : std::runtime_error(shown_message(what)) {}
};

/// A plug-in's planner or controller failed while a trial ran it: threw, or answered with values no
/// plan or command can have. Not catchsim's bug and not the user's input: the message names the
/// plug-in's file and kind. Python sees it as a RuntimeError, the command line exits 6.
class PluginError : public std::runtime_error {
 public:
  explicit PluginError(std::string_view what) : std::runtime_error(shown_message(what)) {}
};

/// A file or directory that could not be made, by its errno: InputError when the path itself
/// cannot be one (a parent that is a file, a name too long, a missing parent the command does not
/// make), IoError when the machine refuses (full, read-only, permissions, too many open files).
[[noreturn]] void throw_file_error(const std::string& what, int error_number);

/// The shortest decimal that reads back to the same double ("0.05", "-3", "1e-09"), for messages.
std::string format_value(double v);

/// A path as messages name it: itself, or "(an empty path)", which would otherwise read as nothing.
std::string shown_path(const std::string& path);

}  // namespace catchsim
