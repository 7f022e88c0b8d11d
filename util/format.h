// printf-style formatting into a std::string that grows to fit: no writer truncates a line (a
// fixed buffer cut long TUM lines into a corrupt file).
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

namespace mvrp {

// "FILE:LINE:COL: what", the located one-line error of every reader.
inline std::string Located(const std::string& path, int line, int col, const std::string& what) {
  return path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what;
}

// Appends the formatted text to *out, whatever its length (the one implementation of both below).
inline void AppendFormatV(std::string* out, const char* fmt, va_list args) {
  char small[256];
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(small, sizeof small, fmt, args);
  if (n >= 0 && static_cast<size_t>(n) < sizeof small) {
    out->append(small, static_cast<size_t>(n));
  } else if (n >= 0) {
    const size_t at = out->size();
    out->resize(at + static_cast<size_t>(n) + 1);
    std::vsnprintf(&(*out)[at], static_cast<size_t>(n) + 1, fmt, again);
    out->resize(at + static_cast<size_t>(n));
  }
  va_end(again);
}

// Appends the formatted text to *out, whatever its length.
__attribute__((format(printf, 2, 3))) inline void AppendFormat(std::string* out, const char* fmt,
                                                               ...) {
  va_list args;
  va_start(args, fmt);
  AppendFormatV(out, fmt, args);
  va_end(args);
}

// The formatted text as a string.
__attribute__((format(printf, 1, 2))) inline std::string Format(const char* fmt, ...) {
  std::string out;
  va_list args;
  va_start(args, fmt);
  AppendFormatV(&out, fmt, args);
  va_end(args);
  return out;
}

}  // namespace mvrp
