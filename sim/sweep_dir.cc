#include "sim/sweep_dir.h"

#include "mvrp_git_commit.h"  // generated at build time (sim/git_commit.cmake)

#include <cctype>

#include "sim/scene.h"

namespace mvrp {

std::string FileSafe(const std::string& name) {
  std::string o;
  for (char c : name)
    o +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '+') ? c : '_';
  return o;
}

std::string SceneJsonWithRun(const Scene& scene, const std::string& command_line,
                             const std::string& renderer) {
  std::string scene_json = SceneToJson(scene);
  scene_json.insert(2, "\"mvrp_version\": " + JsonString(MVRP_VERSION) +
                           ",\n  \"git_commit\": " + JsonString(MVRP_GIT_COMMIT) +
                           ",\n  \"command_line\": " + JsonString(command_line) +
                           ",\n  \"renderer\": " + JsonString(renderer) + ",\n  ");
  return scene_json;
}

std::string WriteSweepDir(const StagedDir& staged, const SweepDirContents& c) {
  const Scene& scene = *c.scene;
  const std::vector<FrameRow>& rows = *c.rows;
  const std::string scene_json = SceneJsonWithRun(scene, c.command_line, c.renderer);
  std::vector<std::pair<std::string, std::string>> files = {
      {"frames.csv", FramesCsv(rows)},
      {"truth.csv", c.truth_csv},
      {"scene.json", scene_json},
      {"summary.csv", SummaryCsv(scene, rows)},
      {"summary.md", SummaryMarkdown(scene, rows)},
      {"trajectory_truth.tum", TumTrajectory(rows, "", "")}};
  for (const auto& d : c.detectors) {
    files.push_back({"trajectory_" + FileSafe(d) + ".tum", TumTrajectory(rows, d, "mvrp")});
    files.push_back(
        {"trajectory_" + FileSafe(d) + "_solvepnp.tum", TumTrajectory(rows, d, "solvepnp")});
  }
  for (const auto& [name, data] : files)
    if (std::string err = WriteFileAtomic(staged.Path(name), data); !err.empty()) return err;
  // The plots are part of the result the user asked for: when they cannot be drawn (the script
  // fails, the disk is full, the run is interrupted) nothing is committed.
  if (c.plots) {
    const std::string err =
        RunChild({"/usr/bin/python3", std::string(MVRP_SOURCE_DIR) + "/scripts/plot_errors.py",
                  staged.Path("")});
    if (!err.empty())
      return err == "interrupted"
                 ? "interrupted while plotting (nothing written)"
                 : "plotting failed (" + err + "); nothing written (--no-plots skips the plots)";
  }
  return "";
}

}  // namespace mvrp
