/* An injected fsync failure (tests/faults/fault_injection_test.sh, case fsync_failed), loaded
 * with LD_PRELOAD: fsync() and fdatasync() of a file whose path contains
 * THERMODEM_FAIL_FSYNC (a substring; one ending in '$' must end the path) fail with EIO, as a
 * disk reporting a write error does, once THERMODEM_FAIL_FSYNC_AFTER (default 0) such calls have
 * succeeded. Every other call goes to the C library's own function. The path is the one
 * /proc/self/fd gives for the descriptor. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int matches(int fd) {
  const char* pattern = getenv("THERMODEM_FAIL_FSYNC");
  if (!pattern || !*pattern) return 0;
  char link[64], path[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n < 0) return 0;
  path[n] = '\0';
  const size_t len = strlen(pattern);
  if (pattern[len - 1] == '$') {
    const size_t stem = len - 1;
    return (size_t)n >= stem && memcmp(path + n - stem, pattern, stem) == 0;
  }
  return strstr(path, pattern) != NULL;
}

/* Whether this call (of a matching file) fails: after THERMODEM_FAIL_FSYNC_AFTER matching calls. */
static int fails(int fd) {
  static long seen = 0;
  if (!matches(fd)) return 0;
  const char* after = getenv("THERMODEM_FAIL_FSYNC_AFTER");
  return seen++ >= (after ? atol(after) : 0);
}

/* The C library's `name` (fsync or fdatasync) on fd, or the injected failure. */
static int sync_or_fail(const char* name, int fd) {
  if (fails(fd)) {
    errno = EIO;
    return -1;
  }
  int (*real)(int) = (int (*)(int))dlsym(RTLD_NEXT, name);
  return real(fd);
}

int fsync(int fd) { return sync_or_fail("fsync", fd); }
int fdatasync(int fd) { return sync_or_fail("fdatasync", fd); }
