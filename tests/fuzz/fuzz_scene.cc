// libFuzzer target: the scene loader (mvrp::LoadScene) with --set overrides.
//
// Input: a scene YAML file, optionally followed by a line "--set" and then one KEY=VALUE override
// per line (at most kMaxOverrides). The file part is written to scene.yaml in a temporary
// directory (relative paths such as trajectory.csv resolve there). Any input must give either a
// scene or an error message, never a crash, a leak, a hang or a huge allocation.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene/scene.h"
#include "tests/fuzz/fuzz_util.h"

namespace {
constexpr size_t kMaxOverrides = 8;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string sep = "\n--set\n";
  const size_t at = input.find(sep);
  const std::string file = input.substr(0, at);
  std::vector<std::string> overrides;
  if (at != std::string::npos) {
    size_t pos = at + sep.size();
    while (pos <= input.size() && overrides.size() < kMaxOverrides) {
      size_t end = input.find('\n', pos);
      if (end == std::string::npos) end = input.size();
      if (end > pos) overrides.push_back(input.substr(pos, end - pos));
      pos = end + 1;
    }
  }
  const std::string path = mvrp_fuzz::TempDir() + "/scene.yaml";
  mvrp_fuzz::WriteFile(path, file.data(), file.size());
  mvrp::Scene scene;
  const std::string err = mvrp::LoadScene(path, &scene, overrides);
  if (err.empty()) (void)mvrp::SceneToJson(scene);  // every resolved value must print
  unlink(path.c_str());
  return 0;
}
