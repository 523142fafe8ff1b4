// Output files that are either complete or absent, and that no one else can redirect.
//
// Every writer of phrisim goes through AtomicFile: the bytes go to a fresh temporary beside the
// target (created with O_CREAT | O_EXCL | O_NOFOLLOW under an unpredictable name, so a symlink
// planted in the output folder is never followed), and commit() renames it onto the target.
// The target must be a regular file or a missing name: a symlink, a device node, a FIFO or a
// directory under the target name is refused with RunError naming it (exit 1), never replaced.
#pragma once
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace phrisim {

// The marker every temporary name carries ("NAME.part-XXXXXX"), for tests and clean-ups.
inline constexpr std::string_view kTempMarker = ".part-";

// Throws RunError when `target` exists and is not a regular file (lstat: a symlink is refused
// even when it points at a regular file).
void check_output_target(const std::filesystem::path& target);

class AtomicFile {
 public:
  // Checks the target and creates the temporary; throws RunError naming the target.
  explicit AtomicFile(const std::filesystem::path& target);
  ~AtomicFile();  // an uncommitted temporary is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temp_path() const { return temp_; }
  int fd() const { return fd_; }
  // A buffered stream on the temporary (opened on first use; owned by this object).
  std::FILE* stream();

  // Appends bytes; a failure is remembered (with its errno) and reported by commit().
  void write(std::string_view bytes);
  // Marks a failure found by a caller that wrote through fd() or stream() itself.
  void fail(int err);
  bool failed() const { return err_ != 0; }

  // Flushes, closes, checks the target once more and renames the temporary onto it. Throws
  // RunError ("cannot write TARGET: reason") on any failure; the temporary is then removed.
  void commit();
  // Closes and removes the temporary (the target is left as it was).
  void discard();

 private:
  void close_handles();
  std::filesystem::path target_, temp_;
  int fd_ = -1;
  std::FILE* stream_ = nullptr;
  int err_ = 0;
};

// write() + commit() of `text` in one call.
void write_file_atomic(const std::filesystem::path& path, std::string_view text);

// An exclusive advisory lock (flock) on DIR/.phrisim.lock, held for the object's life: two
// phrisim processes never write one output folder at once. Throws RunError when another
// process holds it ("DIR is in use by another phrisim process").
class DirLock {
 public:
  // `name`: the lock file (shards that share one folder each lock their own).
  explicit DirLock(const std::filesystem::path& dir, const std::string& name = ".phrisim.lock");
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace phrisim
