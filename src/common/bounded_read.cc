#include "common/bounded_read.h"

#include <cmath>
#include <system_error>

#include "common/numfmt.h"

namespace phrisim {
namespace fs = std::filesystem;

std::string byte_size_text(size_t bytes) {
  const double mib = static_cast<double>(bytes) / (1 << 20);
  if (mib >= 1024) return fmt_double(std::round(mib / 1024 * 10) / 10) + " GiB";
  return fmt_double(std::round(mib * 10) / 10) + " MiB";
}

std::string read_failure_text(ReadFailure why, size_t max_bytes) {
  switch (why) {
    case ReadFailure::none:
      return "";
    case ReadFailure::missing:
      return "no such file";
    case ReadFailure::directory:
      return "it is a directory";
    case ReadFailure::too_large:
      return "larger than " + byte_size_text(max_bytes);
    case ReadFailure::unreadable:
      break;
  }
  return "cannot be read";
}

std::string read_file_bounded(const fs::path& path, size_t max_bytes, ReadFailure* why) {
  auto fail = [&](ReadFailure w) {
    if (why) *why = w;
    return std::string();
  };
  if (why) *why = ReadFailure::none;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) return fail(ReadFailure::missing);
  if (fs::is_directory(st)) return fail(ReadFailure::directory);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return fail(ReadFailure::unreadable);
  std::string text;
  char chunk[1 << 16];
  size_t n = 0;
  while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) {
    if (text.size() + n > max_bytes) {
      std::fclose(f);
      return fail(ReadFailure::too_large);
    }
    text.append(chunk, n);
  }
  const bool bad = std::ferror(f);
  std::fclose(f);
  if (bad) return fail(ReadFailure::unreadable);
  return text;
}

BoundedLineReader::BoundedLineReader(const fs::path& path, size_t max_line, size_t max_total)
    : f_(std::fopen(path.c_str(), "rb")), max_line_(max_line), max_total_(max_total) {}

BoundedLineReader::~BoundedLineReader() {
  if (f_) std::fclose(f_);
}

bool BoundedLineReader::next(std::string& line) {
  line.clear();
  if (!f_ || !error_.empty()) return false;
  for (;;) {
    if (pos_ == buf_.size()) {
      if (eof_) {
        if (line.empty()) return false;
        ++line_no_;  // a last line without '\n'
        return true;
      }
      buf_.resize(1 << 16);
      const size_t n = std::fread(buf_.data(), 1, buf_.size(), f_);
      buf_.resize(n);
      pos_ = 0;
      total_ += n;
      if (n == 0) eof_ = true;
      if (std::ferror(f_)) {
        error_ = "read error";
        return false;
      }
      if (total_ > max_total_) {
        error_ = "file larger than " + byte_size_text(max_total_);
        return false;
      }
      continue;
    }
    const size_t nl = buf_.find('\n', pos_);
    const size_t end = nl == std::string::npos ? buf_.size() : nl;
    if (line.size() + (end - pos_) > max_line_) {
      ++line_no_;
      error_ = "line longer than " + byte_size_text(max_line_);
      return false;
    }
    line.append(buf_, pos_, end - pos_);
    pos_ = end;
    if (nl != std::string::npos) {
      ++pos_;
      ++line_no_;
      return true;
    }
  }
}

}  // namespace phrisim
