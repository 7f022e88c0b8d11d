// Input files (scene, trajectory CSV, calibration, mesh and its buffers) must be regular files of
// bounded size, checked before they are read: a FIFO would block, /dev/zero would never end.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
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

// The lines of a text input file (a CSV of points, of tolerances, of poses): checked as above first
// (so /dev/zero or a FIFO is refused, not read), "\r" at line ends dropped. "" or the error,
// naming the file.
inline std::string ReadInputLines(const std::string& path, std::uintmax_t max_bytes,
                                  std::vector<std::string>* lines) {
  if (std::string e = CheckInputFile(path, max_bytes); !e.empty())
    return path + ": cannot read (" + e + ")";
  std::ifstream in(path);
  if (!in) return path + ": cannot read";
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines->push_back(line);
  }
  if (in.bad()) return path + ": read error";
  return "";
}

}  // namespace mvrp
