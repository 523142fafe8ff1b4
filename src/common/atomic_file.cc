#include "common/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "common/error.h"

namespace phrisim {
namespace fs = std::filesystem;

namespace {

std::string kind_of(mode_t m) {
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void cannot_write(const fs::path& target, int err) {
  throw IoError("cannot write " + target.string() + ": " + std::strerror(err ? err : EIO));
}

// Six random characters: the temporary's name cannot be guessed (and so cannot be planted).
std::string random_suffix() {
  static const char kChars[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  thread_local std::mt19937_64 gen{std::random_device{}() ^ static_cast<uint64_t>(::getpid())
                                                                << 32};
  std::string s(6, 'x');
  for (char& c : s) c = kChars[gen() % (sizeof kChars - 1)];
  return s;
}

}  // namespace

void check_output_target(const fs::path& target) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) return;  // a missing name (or unreadable: open says)
  if (!S_ISREG(st.st_mode))
    throw IoError("refusing to write " + target.string() + ": it is " + kind_of(st.st_mode) +
                  " (phrisim replaces only regular files)");
}

AtomicFile::AtomicFile(const fs::path& target) : target_(target) {
  check_output_target(target_);
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path t = target_;
    t += std::string(kTempMarker) + random_suffix();
    const int fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      fd_ = fd;
      temp_ = t;
      return;
    }
    if (errno != EEXIST) cannot_write(target_, errno);
  }
  cannot_write(target_, EEXIST);
}

AtomicFile::~AtomicFile() { discard(); }

std::FILE* AtomicFile::stream() {
  if (!stream_ && fd_ >= 0) {
    stream_ = ::fdopen(fd_, "wb");
    if (!stream_) fail(errno);
  }
  return stream_;
}

void AtomicFile::write(std::string_view bytes) {
  if (err_) return;
  std::FILE* f = stream();
  if (f && std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) fail(errno);
}

void AtomicFile::fail(int err) {
  if (!err_) err_ = err ? err : EIO;
}

void AtomicFile::close_handles() {
  if (stream_) {
    errno = 0;
    if (std::fflush(stream_) != 0) fail(errno);
    errno = 0;
    if (std::fclose(stream_) != 0) fail(errno);
  } else if (fd_ >= 0) {
    if (::close(fd_) != 0) fail(errno);
  }
  stream_ = nullptr;
  fd_ = -1;
}

void AtomicFile::commit() {
  if (temp_.empty()) throw IoError("cannot write " + target_.string() + ": already closed");
  close_handles();
  try {
    if (err_) cannot_write(target_, err_);
    check_output_target(target_);  // what stands under the name now
    if (::rename(temp_.c_str(), target_.c_str()) != 0) cannot_write(target_, errno);
  } catch (...) {
    ::unlink(temp_.c_str());
    temp_.clear();
    throw;
  }
  temp_.clear();
}

void AtomicFile::discard() {
  close_handles();
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
}

void write_file_atomic(const fs::path& path, std::string_view text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

DirLock::DirLock(const fs::path& dir, const std::string& name) {
  const fs::path lock = dir / name;
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw RunError("cannot lock " + dir.string() + " (" + lock.string() +
                   "): " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw RunError(dir.string() +
                     " is in use by another phrisim process (wait for it, or choose another "
                     "output folder)");
    throw RunError("cannot lock " + dir.string() + ": " + std::strerror(err));
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace phrisim
