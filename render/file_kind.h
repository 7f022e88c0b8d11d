// What a path that is not a regular file is, for messages: "a FIFO", "a character device", ...
// (the scene loader and the glTF loader refuse such files by name instead of reading them).
#pragma once

#include <filesystem>
#include <string>

namespace mvrp {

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

}  // namespace mvrp
