// A sweep directory (frames.csv, truth.csv, scene.json, summary.csv/.md, the TUM trajectories and
// the plots) written from rows, the same whatever produced them: `mvrp sweep` (rendered frames),
// `mvrp estimate` (an external detector's points), `mvrp run` (recorded frames with truth).
#pragma once

#include <string>
#include <vector>

#include <map>
#include <memory>

#include "sim/pipeline/sweep.h"
#include "sim/report/frames.h"
#include "sim/report/summary.h"
#include "util/output.h"

namespace mvrp {

struct SweepDirSpec {
  // For scene.json and the summary, read at Finish (a caller may still change it, as `mvrp run`
  // sets the trajectory to the recorded truth).
  const Scene* scene = nullptr;
  std::vector<std::string> detectors;  // one trajectory_<name>.tum pair each
  std::string command_line;            // recorded in scene.json
  std::string renderer;                // the GL renderer, or what the frames came from
  bool plots = true;                   // scripts/plot_errors.py into the directory
  // With truth: frames.csv, truth.csv, summary.csv/.md, trajectory_truth.tum and the plots. Without
  // (`mvrp run` without --truth): estimates.csv (frames.csv less the truth columns) instead.
  bool truth = true;
  bool rendered_visibility = true;  // truth.csv's last column: `visible` (else `in_view`)
  bool inputs = false;              // inputs.csv (`mvrp run`): every frame, read or skipped
  bool points = false;  // points.csv (sim/pipeline/scoring.h PointsCsvHeader): the rows' points
};

// Writes a sweep directory into `staged` (not committed) as the rows come: the per-frame files
// are streamed, the summary accumulated, so a run of any length keeps only the summary in memory.
class SweepDirWriter : public RowSink {
 public:
  SweepDirWriter(const StagedDir& staged, SweepDirSpec spec);
  ~SweepDirWriter() override;
  std::string Add(const SourceFrame& frame, const std::vector<FrameRow>& rows) override;
  // Closes the streams and writes scene.json, the summaries and the plots. "" or a one-line error;
  // the plot script's failure says so ("interrupted while plotting ..." when interrupted).
  std::string Finish();
  // What the frames came from (scene.json), when it is known only once the run has started.
  void set_renderer(std::string renderer) { spec_.renderer = std::move(renderer); }
  int frames() const { return frames_; }  // frames added
  int bad() const { return bad_; }        // of which marked bad

 private:
  struct Tum;
  const StagedDir& staged_;
  SweepDirSpec spec_;
  std::unique_ptr<StreamFile> frames_csv_, truth_csv_, inputs_csv_, truth_tum_, points_csv_;
  std::vector<std::unique_ptr<Tum>> tum_;    // parallel to spec_.detectors
  std::map<std::string, size_t> tum_index_;  // detector name -> its tum_ entry
  std::unique_ptr<CsvColumnFilter> estimates_;
  SummaryAccumulator summary_;
  std::string text_;
  int frames_ = 0, bad_ = 0;
};

// scene.json: the resolved scene with the version, git commit, command line and renderer.
std::string SceneJsonWithRun(const Scene& scene, const std::string& command_line,
                             const std::string& renderer);

// A detector name as a file name part (letters, digits, -, _, +; anything else becomes _).
std::string FileSafe(const std::string& name);

}  // namespace mvrp
