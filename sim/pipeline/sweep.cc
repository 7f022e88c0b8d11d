#include "sim/pipeline/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <thread>

#include "util/output.h"

namespace mvrp {
namespace {

// Frames are pulled in blocks; while the chains work through one block (on `jobs` threads, each
// chain through the block's frames in order, so every chain sees exactly the sequence it would
// alone), the next block is pulled.
constexpr size_t kBlockFrames = 8;

class Blocks {
 public:
  Blocks(FrameSource* source, const std::vector<DetectorChain*>& chains, const MvrpOptions& options,
         const PipelineOptions& run)
      : source_(source), chains_(chains), options_(options), run_(run), rows_(chains.size()) {
    // Chains whose detectors start from the same base detection (harris, harris+subpix,
    // harris+fit with the same harris options) form one group: the base is detected once a frame.
    std::map<std::string, size_t> group_of;
    for (size_t c = 0; c < chains.size(); ++c) {
      const std::string key = chains[c]->SharedBaseKey();
      if (key.empty() || !group_of.count(key)) {
        if (!key.empty()) group_of[key] = groups_.size();
        groups_.push_back({});
      }
      groups_[key.empty() ? groups_.size() - 1 : group_of[key]].push_back(c);
    }
    base_points_.resize(groups_.size());
  }

  // Pulls up to kBlockFrames frames into *block; false with *error when the source failed.
  bool Pull(std::vector<SourceFrame>* block, std::string* error) {
    block->resize(kBlockFrames);
    size_t n = 0;
    while (n < kBlockFrames && source_->Next(&(*block)[n], error)) ++n;
    block->resize(n);
    return error->empty();
  }

  // Steps every chain through the block; rows_[c] gets chain c's rows.
  void Step(const std::vector<SourceFrame>& block) {
    const size_t workers = std::min<size_t>(run_.jobs, groups_.size());
    if (workers <= 1) {
      for (size_t g = 0; g < groups_.size(); ++g) StepGroup(g, block);
      return;
    }
    std::atomic<size_t> next{0};
    std::vector<std::thread> threads;
    for (size_t w = 0; w < workers; ++w)
      threads.emplace_back([&] {
        for (size_t g; (g = next++) < groups_.size();) StepGroup(g, block);
      });
    for (auto& t : threads) t.join();
  }

  // Hands the block's rows to the sink in frame, detector, estimator order.
  std::string Emit(const std::vector<SourceFrame>& block, RowSink* sink) {
    std::vector<size_t> at(chains_.size(), 0);
    for (const SourceFrame& f : block) {
      frame_rows_.clear();
      if (!f.bad.empty()) {
        if (run_.bad_frame) run_.bad_frame(f);
      } else {
        for (size_t c = 0; c < chains_.size(); ++c)
          for (int e = 0; e < 2; ++e) frame_rows_.push_back(std::move(rows_[c][at[c]++]));
      }
      if (std::string err = sink->Add(f, frame_rows_); !err.empty()) return err;
    }
    return "";
  }

 private:
  // Steps a group's chains through the block, frame by frame: each frame's base detection once
  // (for a group of one, inside the chain as before), then every chain on it, in order, so each
  // chain still sees exactly the sequence of frames it would alone.
  void StepGroup(size_t g, const std::vector<SourceFrame>& block) {
    const std::vector<size_t>& members = groups_[g];
    for (size_t c : members) rows_[c].clear();
    Detector* base = members.size() > 1 ? chains_[members[0]]->SharedBaseDetector() : nullptr;
    std::vector<FeaturePoint>& points = base_points_[g];
    for (const SourceFrame& f : block) {
      if (Interrupted()) return;  // a frame's latency, not a block's (RunPipeline emits nothing)
      const bool shared = base && f.bad.empty() && !f.has_points;
      double base_ms = 0;
      if (shared) {
        const auto t0 = std::chrono::steady_clock::now();
        base->Detect(f.v, &points);
        base_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                      .count();
      }
      for (size_t c : members) {
        const ChainFrame& cf = chains_[c]->Step(f, shared ? &points : nullptr, base_ms);
        if (f.bad.empty()) AppendFrameRows(f, *chains_[c], cf, options_, &rows_[c], run_.points);
      }
    }
  }

  FrameSource* source_;
  const std::vector<DetectorChain*>& chains_;
  const MvrpOptions& options_;
  const PipelineOptions& run_;
  std::vector<std::vector<FrameRow>> rows_;
  std::vector<FrameRow> frame_rows_;
  std::vector<std::vector<size_t>> groups_;             // chain indices sharing a base detection
  std::vector<std::vector<FeaturePoint>> base_points_;  // per group, reused
};

}  // namespace

std::string RunPipeline(FrameSource* source, const std::vector<DetectorChain*>& chains,
                        const MvrpOptions& options, const PipelineOptions& run, RowSink* sink) {
  if (run.jobs < 1) return "--jobs: expected at least 1";
  Blocks blocks(source, chains, options, run);
  std::vector<SourceFrame> current, next;
  std::string err, next_err;
  if (!blocks.Pull(&current, &err)) return err;
  const int total = source->Count();
  int done = 0;
  while (!current.empty()) {
    if (run.jobs > 1) {
      // The chains on their threads, the next block's frames here (the GL context's thread).
      std::thread work([&] { blocks.Step(current); });
      blocks.Pull(&next, &next_err);
      work.join();
    } else {
      blocks.Step(current);
      blocks.Pull(&next, &next_err);
    }
    if (Interrupted()) return "interrupted (nothing written)";  // the block may be cut short
    if (err = blocks.Emit(current, sink); !err.empty()) return err;
    done += static_cast<int>(current.size());
    if (run.progress) run.progress(done, total);
    if (!next_err.empty()) return next_err;
    if (Interrupted()) return "interrupted (nothing written)";
    std::swap(current, next);
  }
  return "";
}

std::string CreateChains(const Scene& scene, const std::vector<std::string>& detectors,
                         const std::optional<Pose>& prior,
                         std::vector<std::unique_ptr<DetectorChain>>* chains) {
  chains->clear();
  std::string err;
  for (const auto& name : detectors) {
    chains->push_back(DetectorChain::Create(scene, name, prior, &err));
    if (!chains->back()) return err;
  }
  return "";
}

namespace {

// Keeps every row and the truth.csv text (the in-memory sweep).
class CollectingSink : public RowSink {
 public:
  CollectingSink(SweepResult* result, bool rendered) : result_(result), rendered_(rendered) {}
  std::string Add(const SourceFrame& f, const std::vector<FrameRow>& rows) override {
    if (f.bad.empty()) result_->truth_csv += TruthCsvRows(f.index, f.truth, rendered_);
    result_->rows.insert(result_->rows.end(), rows.begin(), rows.end());
    return "";
  }

 private:
  SweepResult* result_;
  bool rendered_;
};

}  // namespace

std::string CollectRows(FrameSource* source, const std::vector<DetectorChain*>& chains,
                        const MvrpOptions& options, const PipelineOptions& run,
                        SweepResult* result) {
  result->context = source->Description();
  result->rows.clear();
  result->truth_csv = TruthCsvHeader(source->RenderedVisibility() ? "visible" : "in_view");
  CollectingSink sink(result, source->RenderedVisibility());
  return RunPipeline(source, chains, options, run, &sink);
}

std::string RunRenderedSweep(const Scene& scene, const SweepConfig& config, RowSink* sink,
                             std::string* context) {
  if (config.jobs < 1) return "--jobs: expected at least 1";
  const std::vector<int> frames = FramesOrAll(scene, config.frames);
  std::vector<std::unique_ptr<DetectorChain>> owned;
  std::string err = CreateChains(scene, config.detectors,
                                 StartPose(scene, scene.trajectory[frames.front()]), &owned);
  if (!err.empty()) return err;
  RenderedSourceOptions source_options;
  source_options.frames = frames;
  auto source = RenderedSource::Create(scene, source_options, &err);
  if (!source) return err;
  *context = source->Description();
  std::vector<DetectorChain*> chains;
  for (auto& c : owned) chains.push_back(c.get());
  PipelineOptions run;
  run.jobs = config.jobs;
  run.progress = config.progress;
  run.points = config.points;
  return RunPipeline(source.get(), chains, EstimatorOptions(scene), run, sink);
}

std::string RunSweep(const Scene& scene, const SweepConfig& config, SweepResult* result) {
  result->rows.clear();
  result->truth_csv = TruthCsvHeader("visible");
  CollectingSink sink(result, true);
  return RunRenderedSweep(scene, config, &sink, &result->context);
}

int DefaultJobs() { return std::max(1u, std::thread::hardware_concurrency()); }

}  // namespace mvrp
