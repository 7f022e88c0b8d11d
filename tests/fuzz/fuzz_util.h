// Helpers shared by the libFuzzer targets: a per-process temporary directory (mkdtemp) and plain
// POSIX file writes, so that each input reaches the loaders as the file a user would give.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace mvrp_fuzz {

// The process's temporary directory, created on first use and removed at exit (empty by then:
// every target unlinks what it wrote in the same iteration).
inline const std::string& TempDir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base && *base ? base : "/tmp") + "/mvrp_fuzz_XXXXXX";
    if (!mkdtemp(templ.data())) {
      std::perror("mkdtemp");
      std::abort();
    }
    return templ;
  }();
  static const bool registered = [] {
    std::atexit([] { rmdir(TempDir().c_str()); });
    return true;
  }();
  (void)registered;
  return dir;
}

// Writes size bytes to path (created or truncated); aborts on an I/O error (not a finding).
inline void WriteFile(const std::string& path, const void* data, size_t size) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    std::perror(path.c_str());
    std::abort();
  }
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = write(fd, p, size);
    if (n <= 0) {
      std::perror(path.c_str());
      std::abort();
    }
    p += n;
    size -= static_cast<size_t>(n);
  }
  close(fd);
}

}  // namespace mvrp_fuzz
