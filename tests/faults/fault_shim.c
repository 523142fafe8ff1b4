/* LD_PRELOAD shim for the fault-injection tests: a disk that fills up. fopen() of a path
 * containing $PHRISIM_FAULT_PATH (any path when it is empty) for writing returns a stream whose
 * writes succeed until $PHRISIM_FAULT_BYTES bytes in total (over all such streams of the
 * process) have been written, then fail with ENOSPC -- as write(2) does on a full disk.
 * fopen and fdopen (phrisim's AtomicFile opens its temporary with open(2) and streams through
 * fdopen; the path then comes from /proc/self/fd) are interposed rather than write(2) because
 * glibc's stdio calls its internal write, which LD_PRELOAD cannot reach. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static atomic_long written_total;

struct fault_cookie {
  FILE* real;
};

static ssize_t fault_write(void* c, const char* buf, size_t size) {
  struct fault_cookie* fc = c;
  const char* limit_text = getenv("PHRISIM_FAULT_BYTES");
  const long limit = limit_text ? atol(limit_text) : 0;
  const long before = atomic_fetch_add(&written_total, (long)size);
  long fits = limit - before;
  if (fits < 0) fits = 0;
  if ((size_t)fits > size) fits = (long)size;
  if (fits > 0 && fwrite(buf, 1, (size_t)fits, fc->real) != (size_t)fits) return 0;
  if ((size_t)fits < size) {
    atomic_fetch_sub(&written_total, (long)size - fits);
    errno = ENOSPC;
    return fits; /* short: glibc marks the stream in error */
  }
  return (ssize_t)size;
}

static int fault_close(void* c) {
  struct fault_cookie* fc = c;
  const int r = fclose(fc->real);
  free(fc);
  return r;
}

static FILE* wrap(FILE* f, const char* path, const char* mode);

FILE* fopen(const char* path, const char* mode) {
  static FILE* (*real_fopen)(const char*, const char*);
  if (!real_fopen) real_fopen = (FILE * (*)(const char*, const char*)) dlsym(RTLD_NEXT, "fopen");
  return wrap(real_fopen(path, mode), path, mode);
}

FILE* fdopen(int fd, const char* mode) {
  static FILE* (*real_fdopen)(int, const char*);
  if (!real_fdopen) real_fdopen = (FILE * (*)(int, const char*)) dlsym(RTLD_NEXT, "fdopen");
  char link[64], path[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  path[n > 0 ? n : 0] = '\0';
  return wrap(real_fdopen(fd, mode), path, mode);
}

static FILE* wrap(FILE* f, const char* path, const char* mode) {
  const char* pattern = getenv("PHRISIM_FAULT_PATH");
  if (!f || !pattern || !strpbrk(mode, "wa") || !strstr(path, pattern)) return f;
  struct fault_cookie* fc = malloc(sizeof *fc);
  if (!fc) return f;
  fc->real = f;
  cookie_io_functions_t io = {NULL, fault_write, NULL, fault_close};
  FILE* wrapped = fopencookie(fc, mode, io);
  if (!wrapped) {
    free(fc);
    return f;
  }
  return wrapped;
}
