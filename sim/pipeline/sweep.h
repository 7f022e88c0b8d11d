// The loop that drives the pipeline (the paper's §5 comparison and every other run): pull frames
// from a source (sim/pipeline/frame_source.h), step every detector chain through each frame in
// order (sim/pipeline/detector_chain.h), score the chains' estimates against the frame's truth
// (sim/pipeline/scoring.h) and hand each frame's rows to a sink as soon as they are complete, so a
// run of any length holds only a few frames in memory (sim/report/ streams them to the files).
//
// With jobs > 1 the chains run on that many threads while the source prepares the next frames on
// the calling thread (a rendered source's GL context lives there). Each chain stays on one thread
// at a time and sees the frames in order, so the results never depend on `jobs`.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/frame_source.h"
#include "sim/pipeline/scoring.h"

namespace mvrp {

// Receives each frame with its rows (frame order; per frame detector order, then mvrp before
// solvepnp). A frame the source marked bad comes with no rows.
class RowSink {
 public:
  virtual ~RowSink() = default;
  // "" or a one-line error, which stops the run.
  virtual std::string Add(const SourceFrame& frame, const std::vector<FrameRow>& rows) = 0;
};

struct PipelineOptions {
  int jobs = 1;  // threads for the chains
  // Called as frames complete with (frames done, frames total or -1); may be empty.
  std::function<void(int, int)> progress;
  // Called for each frame the source marked bad (before its rows, of which it has none).
  std::function<void(const SourceFrame&)> bad_frame;
  bool points = false;  // fill each mvrp row's points_csv (points.csv, `mvrp sweep --points`)
};

// Runs the chains over every frame of the source. `options` are the scene's estimator options
// (EstimatorOptions). "" or a one-line error (the source's, the sink's, "--jobs: ...").
std::string RunPipeline(FrameSource* source, const std::vector<DetectorChain*>& chains,
                        const MvrpOptions& options, const PipelineOptions& run, RowSink* sink);

// The sweep in memory (tests, benchmarks, the bindings): every row of the rendered frames.
struct SweepConfig {
  std::vector<std::string> detectors = {"harris", "susan", "fast"};
  std::vector<int> frames;  // frame indices in order; empty = all
  std::function<void(int, int)> progress;
  int jobs = 1;
  bool points = false;  // PipelineOptions::points
};
struct SweepResult {
  std::vector<FrameRow> rows;  // frame-major, then detector, then estimator
  std::string truth_csv;       // as `mvrp render --all` writes it (visible column)
  std::string context;         // GL renderer description
};
// RunPipeline into memory: every row, and the truth.csv text of the source's frames.
std::string CollectRows(FrameSource* source, const std::vector<DetectorChain*>& chains,
                        const MvrpOptions& options, const PipelineOptions& run,
                        SweepResult* result);
// The chains of a sweep, each from the prior of the first frame. "" or the error.
std::string CreateChains(const Scene& scene, const std::vector<std::string>& detectors,
                         const std::optional<Pose>& prior,
                         std::vector<std::unique_ptr<DetectorChain>>* chains);
// The rendered frames of config.frames (all when empty) through one chain per detector, each from
// the prior of the first frame, into `sink`; *context: the GL renderer's description. "" or a
// one-line error.
std::string RunRenderedSweep(const Scene& scene, const SweepConfig& config, RowSink* sink,
                             std::string* context);
// RunRenderedSweep into memory. "" on success, else a one-line error.
std::string RunSweep(const Scene& scene, const SweepConfig& config, SweepResult* result);

// The default of `--jobs`: the number of cores.
int DefaultJobs();

}  // namespace mvrp
