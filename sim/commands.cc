#include "sim/commands.h"

#include <iostream>

#include "sim/scene.h"
#include "sim/truth.h"

namespace mvrp {
namespace {

bool Load(const std::string& path, Scene* scene) {
  const std::string err = LoadScene(path.empty() ? DefaultScenePath() : path, scene);
  if (!err.empty()) std::cerr << "mvrp: " << err << "\n";
  return err.empty();
}

}  // namespace

int RunSceneCommand(const std::string& scene_path) {
  Scene scene;
  if (!Load(scene_path, &scene)) return kExitBadInput;
  std::cout << SceneToJson(scene);
  return 0;
}

int RunTruthCommand(const std::string& scene_path) {
  Scene scene;
  if (!Load(scene_path, &scene)) return kExitBadInput;
  std::string out = TruthCsvHeader("in_view");
  for (size_t f = 0; f < scene.trajectory.size(); ++f)
    out += TruthCsvRows(static_cast<int>(f), FrameTruth(scene, scene.trajectory[f]), false);
  std::cout << out;
  return 0;
}

}  // namespace mvrp
