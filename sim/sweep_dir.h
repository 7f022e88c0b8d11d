// A sweep directory (frames.csv, truth.csv, scene.json, summary.csv/.md, the TUM trajectories and
// the plots) written from rows, the same whatever produced them: `mvrp sweep` (rendered frames),
// `mvrp estimate` (an external detector's points), `mvrp run` (recorded frames with truth).
#pragma once

#include <string>
#include <vector>

#include "sim/output.h"
#include "sim/sweep.h"

namespace mvrp {

struct SweepDirContents {
  const Scene* scene = nullptr;
  const std::vector<FrameRow>* rows = nullptr;
  std::string truth_csv;               // as `mvrp render --all` writes it
  std::vector<std::string> detectors;  // one trajectory_<name>.tum pair each
  std::string command_line;            // recorded in scene.json
  std::string renderer;                // the GL renderer, or what the frames came from
  bool plots = true;                   // scripts/plot_errors.py into the directory
};

// Writes every file into `staged` (not committed). "" on success, else a one-line error; the
// plot script's failure says so ("interrupted while plotting ..." when interrupted).
std::string WriteSweepDir(const StagedDir& staged, const SweepDirContents& c);

// scene.json: the resolved scene with the version, git commit, command line and renderer.
std::string SceneJsonWithRun(const Scene& scene, const std::string& command_line,
                             const std::string& renderer);

// A detector name as a file name part (letters, digits, -, _, +; anything else becomes _).
std::string FileSafe(const std::string& name);

}  // namespace mvrp
