// Errors that carry their exit code: InputError (bad usage or scenario, exit 2) and
// RunError (a well-formed request that could not be carried out, exit 1).
#pragma once
#include <stdexcept>
#include <string>

namespace phrisim {

// Where a value was written: a file position, or a command-line origin such as "--set KEY".
struct SourceLoc {
  std::string file;  // file path, or "--set KEY" for command-line overrides
  int line = 0;      // 1-based; 0 when not from a file
  int col = 0;       // 1-based
  bool from_file() const { return line > 0; }
  // "FILE:LINE:COL" or "--set KEY" or "FILE".
  std::string str() const;
};

// Bad usage or a bad scenario: exit code 2. what() is the full message, already formatted as
// "FILE:LINE:COL: error: WHAT" (or "--set KEY: error: WHAT").
class InputError : public std::runtime_error {
 public:
  InputError(const SourceLoc& loc, const std::string& what);
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// The run failed (no stabilising solution, divergence, a file could not be written): exit 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run that failed for a reason outside its numbers: an output that could not be written (disk
// full, file-size limit, a refused target) or a missing backend. Also exit 1, but `batch
// --resume` redoes such a point, while a numerical failure stays failed.
class IoError : public RunError {
 public:
  using RunError::RunError;
};

}  // namespace phrisim
