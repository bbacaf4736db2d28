// Writing bytes to a file descriptor, and why a write failed in the words a user reads: a full
// disk or an exhausted quota is named as such ("the disk is full (No space left on device)").
// Header-only and without dependencies, so the renderer, the crash reporter and the output
// writers share it.
#ifndef QUADSIM_APPS_IO_WRITE_ERROR_H_
#define QUADSIM_APPS_IO_WRITE_ERROR_H_

#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <string>

namespace quadsim {

// write(2) of all of p[0, n) to fd, EINTR retried. Returns 0, or the errno of the failed write
// (ENOSPC when the disk is full). Async-signal-safe.
inline int WriteAllBytes(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) return errno;
    if (w == 0) return EIO;  // no progress: not expected of a regular file
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

// Why a write failed (`err`, an errno value): "the disk is full (No space left on device)",
// "the disk quota is exceeded (...)", else the system's text.
inline std::string WriteFailureText(int err) {
  const std::string system = err != 0 ? std::strerror(err) : "unknown error";
  if (err == ENOSPC) return "the disk is full (" + system + ")";
  if (err == EDQUOT) return "the disk quota is exceeded (" + system + ")";
  return system;
}

}  // namespace quadsim

#endif  // QUADSIM_APPS_IO_WRITE_ERROR_H_
