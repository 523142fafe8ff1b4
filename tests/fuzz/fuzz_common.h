// Shared pieces of the fuzz targets: a per-process scratch directory for the parsers that read
// files, and the rule every target follows: bad input must end in InputError (or RunError for
// a well-formed request that cannot be carried out); anything else is a finding.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"

namespace phrisim_fuzz {
namespace fs = std::filesystem;

// A scratch directory for this process (fuzzers run many inputs per process; files are
// rewritten each time). Removed at exit.
inline const fs::path& scratch_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("phrisim_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("phrisim_fuzz_" + std::to_string(::getpid())),
                     ec);
    });
    return d;
  }();
  return dir;
}

inline fs::path write_scratch(const std::string& name, const std::string& text) {
  const fs::path p = scratch_dir() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  return p;
}

// An exception other than the two documented ones is a bug (it would reach the CLI's generic
// handler with a message that names no position): abort so the fuzzer records the input.
[[noreturn]] inline void unexpected_exception(const char* target, const std::exception& e) {
  std::fprintf(stderr, "%s: unexpected exception (not InputError/RunError): %s\n", target,
               e.what());
  std::abort();
}

[[noreturn]] inline void property_failed(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s: property violated: %s\n", target, what.c_str());
  std::abort();
}

}  // namespace phrisim_fuzz

#define PHRISIM_FUZZ_GUARD(target, body)           \
  try {                                            \
    body                                           \
  } catch (const phrisim::InputError&) {           \
  } catch (const phrisim::RunError&) {             \
  } catch (const std::exception& e) {              \
    phrisim_fuzz::unexpected_exception(target, e); \
  }
