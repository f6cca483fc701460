// An LD_PRELOAD library for the I/O fault sweep (io_fault_sweep.py): it makes the N-th call of a
// process to write, pwrite, writev, fsync, fdatasync, ftruncate or rename fail with ENOSPC or EIO,
// the way a full or failing disk does. Only calls on regular files count (and every rename), so
// that messages to a terminal or a pipe are not faulted.
//
//   RTHS_FAULT_AT=N          the call that fails (1-based; unset or 0: none fails)
//   RTHS_FAULT_ERRNO=EIO     the error it fails with: ENOSPC (default) or EIO
//   RTHS_FAULT_COUNT_FILE=F  at exit, F gets the number of calls that counted
//
// Calls made inside the C library (fwrite's own write, for one) are not seen: they do not go
// through the dynamic linker.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static atomic_long calls;
static long fault_at = 0;
static int fault_errno = ENOSPC;
static const char* count_file = NULL;

__attribute__((constructor)) static void read_settings(void) {
  const char* at = getenv("RTHS_FAULT_AT");
  if (at) fault_at = strtol(at, NULL, 10);
  const char* e = getenv("RTHS_FAULT_ERRNO");
  if (e && strcmp(e, "EIO") == 0) fault_errno = EIO;
  count_file = getenv("RTHS_FAULT_COUNT_FILE");
}

__attribute__((destructor)) static void write_count(void) {
  if (!count_file) return;
  FILE* f = fopen(count_file, "w");  // fopen and fprintf write through the C library's own calls
  if (!f) return;
  fprintf(f, "%ld\n", (long)atomic_load(&calls));
  fclose(f);
}

static int regular(int fd) {
  struct stat st;
  return fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
}

/// Counts a call and says whether it is the one to fail (errno set).
static int fails(void) {
  const long n = atomic_fetch_add(&calls, 1) + 1;
  if (n != fault_at) return 0;
  errno = fault_errno;
  return 1;
}

/// real_NAME: the next definition of NAME (the C library's), of type NAME_fn. The pointer is
/// copied bytewise: ISO C has no conversion from dlsym's void* to a function pointer.
#define REAL(name)                                  \
  static name##_fn real_##name = NULL;              \
  if (!real_##name) {                               \
    void* symbol = dlsym(RTLD_NEXT, #name);         \
    memcpy(&real_##name, &symbol, sizeof(symbol));  \
  }

typedef ssize_t (*write_fn)(int, const void*, size_t);
typedef ssize_t (*pwrite_fn)(int, const void*, size_t, off_t);
typedef ssize_t (*pwrite64_fn)(int, const void*, size_t, off_t);
typedef ssize_t (*writev_fn)(int, const struct iovec*, int);
typedef int (*fsync_fn)(int);
typedef int (*fdatasync_fn)(int);
typedef int (*ftruncate_fn)(int, off_t);
typedef int (*ftruncate64_fn)(int, off_t);
typedef int (*rename_fn)(const char*, const char*);
typedef int (*renameat_fn)(int, const char*, int, const char*);

ssize_t write(int fd, const void* buf, size_t n) {
  REAL(write)
  if (regular(fd) && fails()) return -1;
  return real_write(fd, buf, n);
}

ssize_t pwrite(int fd, const void* buf, size_t n, off_t offset) {
  REAL(pwrite)
  if (regular(fd) && fails()) return -1;
  return real_pwrite(fd, buf, n, offset);
}

ssize_t pwrite64(int fd, const void* buf, size_t n, off_t offset) {
  REAL(pwrite64)
  if (regular(fd) && fails()) return -1;
  return real_pwrite64(fd, buf, n, offset);
}

ssize_t writev(int fd, const struct iovec* iov, int count) {
  REAL(writev)
  if (regular(fd) && fails()) return -1;
  return real_writev(fd, iov, count);
}

int fsync(int fd) {
  REAL(fsync)
  if (regular(fd) && fails()) return -1;
  return real_fsync(fd);
}

int fdatasync(int fd) {
  REAL(fdatasync)
  if (regular(fd) && fails()) return -1;
  return real_fdatasync(fd);
}

int ftruncate(int fd, off_t length) {
  REAL(ftruncate)
  if (regular(fd) && fails()) return -1;
  return real_ftruncate(fd, length);
}

int ftruncate64(int fd, off_t length) {
  REAL(ftruncate64)
  if (regular(fd) && fails()) return -1;
  return real_ftruncate64(fd, length);
}

int rename(const char* from, const char* to) {
  REAL(rename)
  if (fails()) return -1;
  return real_rename(from, to);
}

int renameat(int from_dir, const char* from, int to_dir, const char* to) {
  REAL(renameat)
  if (fails()) return -1;
  return real_renameat(from_dir, from, to_dir, to);
}
