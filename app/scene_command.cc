// `mvrp scene` (the resolved scene as JSON) and `mvrp truth` (every beacon's truth projection).
#include <iostream>

#include "app/commands.h"
#include "sim/scene/scene.h"
#include "sim/scene/truth.h"

namespace mvrp {

int RunSceneCommand(const SceneArgs& a) {
  Scene scene;
  if (!LoadSceneOrReport(a.scene, a.overrides, &scene)) return kExitBadInput;
  std::cout << SceneToJson(scene);
  return 0;
}

int RunTruthCommand(const SceneArgs& a) {
  Scene scene;
  if (!LoadSceneOrReport(a.scene, a.overrides, &scene)) return kExitBadInput;
  std::string out = TruthCsvHeader("in_view");
  for (size_t f = 0; f < scene.trajectory.size(); ++f)
    out += TruthCsvRows(static_cast<int>(f), FrameTruth(scene, scene.trajectory[f]), false);
  std::cout << out;
  return 0;
}

}  // namespace mvrp
