// `mvrp view ARGS...`: runs the live viewer, the mvrp-view executable beside this one (it links
// GLFW, mvrp does not).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "app/commands.h"

namespace mvrp {

int RunViewCommand(int argc, char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string viewer =
      ((ec ? std::filesystem::path() : self.parent_path()) / "mvrp-view").string();
  std::vector<char*> args = {const_cast<char*>(viewer.c_str())};
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(viewer.c_str(), args.data());
  std::cerr << "mvrp view: cannot run " << viewer << ": " << std::strerror(errno)
            << " (build the mvrp-view target)\n";
  return kExitFailure;
}

}  // namespace mvrp
