// Readers that enforce their limits while they read: a file with no newline (/dev/zero), a
// sparse file of gigabytes or an endless FIFO costs at most the limit in memory, never more.
#pragma once
#include <cstdio>
#include <filesystem>
#include <string>

namespace phrisim {

// Why a whole-file read returned nothing.
enum class ReadFailure { none, missing, directory, too_large, unreadable };

// The whole file, if it holds at most `max_bytes` (it reads at most max_bytes + 1). On failure
// returns "" and sets `why` (when given).
std::string read_file_bounded(const std::filesystem::path& path, size_t max_bytes,
                              ReadFailure* why = nullptr);

// "no such file", "it is a directory", "larger than N MiB", "cannot be read".
std::string read_failure_text(ReadFailure why, size_t max_bytes);

// Line by line through a 64 KiB buffer; a line over `max_line` bytes, or more than `max_total`
// bytes in all, stops the reading with the limit it broke (see error()).
class BoundedLineReader {
 public:
  BoundedLineReader(const std::filesystem::path& path, size_t max_line, size_t max_total);
  ~BoundedLineReader();
  BoundedLineReader(const BoundedLineReader&) = delete;
  BoundedLineReader& operator=(const BoundedLineReader&) = delete;

  bool is_open() const { return f_ != nullptr; }
  // The next line without its '\n' (a trailing '\r' is kept). False at the end or at a broken
  // limit (then error() says which).
  bool next(std::string& line);
  // "" while every limit holds, else e.g. "line longer than 1 MiB".
  const std::string& error() const { return error_; }
  size_t line_number() const { return line_no_; }

 private:
  std::FILE* f_ = nullptr;
  size_t max_line_, max_total_, total_ = 0, line_no_ = 0;
  std::string buf_;
  size_t pos_ = 0;
  bool eof_ = false;
  std::string error_;
};

// "1 MiB", "64 MiB", "1.5 GiB": a limit as a reader sees it.
std::string byte_size_text(size_t bytes);

}  // namespace phrisim
