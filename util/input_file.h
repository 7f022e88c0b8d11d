// Input files (scene, trajectory CSV, calibration, mesh and its buffers) must be regular files of
// bounded size, checked before they are read: a FIFO would block, /dev/zero would never end.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace mvrp {

// What a path that is not a regular file is, for messages: "a FIFO", "a character device", ...
inline std::string FileKind(const std::filesystem::file_status& st) {
  switch (st.type()) {
    case std::filesystem::file_type::directory:
      return "a directory";
    case std::filesystem::file_type::fifo:
      return "a FIFO";
    case std::filesystem::file_type::character:
      return "a character device";
    case std::filesystem::file_type::block:
      return "a block device";
    case std::filesystem::file_type::socket:
      return "a socket";
    default:
      return "not a plain file";
  }
}

// "12.5 MiB".
inline std::string Mib(std::uintmax_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g MiB",
                std::round(static_cast<double>(bytes) / (1 << 20) * 10) / 10);
  return b;
}

// "" when `path` is a regular file of at most `max_bytes`, else why not: "no such file",
// "it is a directory", "it is not a regular file (a FIFO)", "it is 300 MiB, more than the 256 MiB
// limit for this input".
inline std::string CheckInputFile(const std::string& path, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || st.type() == fs::file_type::not_found)
    return ec && ec != std::errc::no_such_file_or_directory ? ec.message() : "no such file";
  if (st.type() == fs::file_type::directory) return "it is a directory";
  if (st.type() != fs::file_type::regular) return "it is not a regular file (" + FileKind(st) + ")";
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return ec.message();
  if (size > max_bytes)
    return "it is " + Mib(size) + ", more than the " + Mib(max_bytes) + " limit for this input";
  return "";
}

// Reads a regular file of at most `max_bytes` whole into *text, checked first as above (so
// /dev/zero or a FIFO is refused, not read) and bounded even if it grows while being read. "" or
// why not (without the path): "it is a FIFO ...", "it grew past the 1 MiB limit while being read".
inline std::string ReadBoundedFile(const std::string& path, std::uintmax_t max_bytes,
                                   std::string* text) {
  if (std::string e = CheckInputFile(path, max_bytes); !e.empty()) return e;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::strerror(errno);
  text->clear();
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text->append(buf, static_cast<size_t>(in.gcount()));
    if (text->size() > max_bytes)
      return "it grew past the " + Mib(max_bytes) + " limit while being read";
  }
  if (in.bad()) return "read error";
  return "";
}

// Calls fn(line_number, line) for each line of `text`, numbered from 1: a line ends at "\n",
// "\r\n" or a lone "\r" (old Mac files), which `line` does not include; a UTF-8 byte-order mark
// at the start (as spreadsheets write it) is dropped. fn returns "" to go on, or an error, which
// ends the walk and is returned.
template <typename F>
std::string ForEachLine(std::string_view text, F&& fn) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  int n = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find_first_of("\r\n", start);
    if (end == std::string_view::npos) end = text.size();
    if (std::string e = fn(++n, text.substr(start, end - start)); !e.empty()) return e;
    start = end + 1;
    if (end < text.size() && text[end] == '\r' && start < text.size() && text[start] == '\n')
      ++start;
  }
  return "";
}

// A text input file (a CSV of points, of tolerances, of poses), read whole under `max_bytes` and
// walked line by line as ForEachLine does: memory is the file's size, whatever its lines. "" or the
// error, naming the file ("FILE: cannot read (...)" or fn's own).
template <typename F>
std::string ForEachInputLine(const std::string& path, std::uintmax_t max_bytes, F&& fn) {
  std::string text;
  if (std::string e = ReadBoundedFile(path, max_bytes, &text); !e.empty())
    return path + ": cannot read (" + e + ")";
  return ForEachLine(text, std::forward<F>(fn));
}

// True when the line holds nothing but spaces and tabs.
inline bool IsBlankLine(std::string_view line) {
  return line.find_first_not_of(" \t") == std::string_view::npos;
}

}  // namespace mvrp
