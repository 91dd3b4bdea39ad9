#pragma once
// Shared helpers for the libFuzzer targets: the input as a string, a per-process scratch
// directory for the loaders that take a path, and a hard failure for broken invariants.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace catchsim::fuzz {

inline std::string as_string(const std::uint8_t* data, std::size_t size) {
  return size == 0 ? std::string() : std::string(reinterpret_cast<const char*>(data), size);
}

/// The selector byte's choice among `n`, counted from '0' so that a corpus file starting with the
/// ASCII digit k selects choice k.
inline unsigned selector(std::uint8_t first, unsigned n) {
  return static_cast<unsigned>(static_cast<std::uint8_t>(first - '0')) % n;
}

/// A directory of this process's own, removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "catchsim-fuzz-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) {
      std::perror("catchsim fuzz: mkdtemp");
      std::abort();
    }
    return std::filesystem::path(tmpl);
  }();
  static const bool registered = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return true;
  }();
  (void)registered;
  return dir;
}

/// Writes `bytes` to scratch_dir()/name and returns the path; aborts if the write fails (that is
/// the harness failing, not the code under test).
inline std::string write_scratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = (scratch_dir() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || (size != 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(("catchsim fuzz: cannot write " + path).c_str());
    std::abort();
  }
  return path;
}

/// A broken invariant of the code under test: report and abort, so that libFuzzer keeps the input.
[[noreturn]] inline void invariant_failed(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s: invariant violated: %s\n", target, what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace catchsim::fuzz
