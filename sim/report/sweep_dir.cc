#include "sim/report/sweep_dir.h"
#include "sim/report/frames.h"
#include "sim/report/summary.h"

#include "mvrp_git_commit.h"  // generated at build time (sim/git_commit.cmake)

#include <cctype>

#include "sim/scene/scene.h"
#include "util/text.h"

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

struct SweepDirWriter::Tum {
  std::unique_ptr<StreamFile> mvrp, pnp;
};

SweepDirWriter::SweepDirWriter(const StagedDir& staged, SweepDirSpec spec)
    : staged_(staged), spec_(std::move(spec)) {
  auto open = [&](const std::string& name, const std::string& header) {
    auto f = std::make_unique<StreamFile>(staged_.Path(name));
    f->Append(header);
    return f;
  };
  if (spec_.inputs) inputs_csv_ = open("inputs.csv", InputsCsvHeader());
  if (spec_.points) points_csv_ = open("points.csv", PointsCsvHeader());
  if (spec_.truth) {
    frames_csv_ = open("frames.csv", FramesCsvHeader());
    truth_csv_ =
        open("truth.csv", TruthCsvHeader(spec_.rendered_visibility ? "visible" : "in_view"));
    truth_tum_ = open("trajectory_truth.tum", TumHeader());
  } else {
    estimates_ = std::make_unique<CsvColumnFilter>(FramesCsvHeader(), TruthColumns());
    frames_csv_ = open("estimates.csv", estimates_->Apply(FramesCsvHeader()));
  }
  for (const auto& d : spec_.detectors) {
    auto t = std::make_unique<Tum>();
    t->mvrp = open("trajectory_" + FileSafe(d) + ".tum", TumHeader());
    t->pnp = open("trajectory_" + FileSafe(d) + "_solvepnp.tum", TumHeader());
    tum_index_.emplace(d, tum_.size());
    tum_.push_back(std::move(t));
  }
}

SweepDirWriter::~SweepDirWriter() = default;

std::string SweepDirWriter::Add(const SourceFrame& f, const std::vector<FrameRow>& rows) {
  ++frames_;
  if (!f.bad.empty()) ++bad_;
  if (inputs_csv_) {
    text_.clear();
    AppendInputsCsvRow(f.index, f.name, f.bad, &text_);
    inputs_csv_->Append(text_);
  }
  if (!f.bad.empty()) return "";
  if (truth_csv_) truth_csv_->Append(TruthCsvRows(f.index, f.truth, spec_.rendered_visibility));
  if (truth_tum_ && !rows.empty()) {
    text_.clear();
    AppendTumLine(f.index, rows.front().truth, &text_);
    truth_tum_->Append(text_);
  }
  text_.clear();
  for (const FrameRow& r : rows) {
    AppendFramesCsvRow(r, &text_);
    summary_.Add(r);
  }
  frames_csv_->Append(estimates_ ? estimates_->Apply(text_) : text_);
  if (points_csv_)
    for (const FrameRow& r : rows)
      if (!r.points_csv.empty()) points_csv_->Append(r.points_csv);
  for (const FrameRow& r : rows) {
    const auto it = tum_index_.find(r.detector);
    if (it == tum_index_.end() || !r.has_estimate) continue;
    const size_t d = it->second;
    text_.clear();
    AppendTumLine(r.frame, r.estimate, &text_);
    (r.estimator == EstimatorKind::kMvrp ? tum_[d]->mvrp : tum_[d]->pnp)->Append(text_);
  }
  return "";
}

std::string SweepDirWriter::Finish() {
  std::vector<StreamFile*> streams = {frames_csv_.get(), truth_csv_.get(), inputs_csv_.get(),
                                      truth_tum_.get(), points_csv_.get()};
  for (auto& t : tum_) {
    streams.push_back(t->mvrp.get());
    streams.push_back(t->pnp.get());
  }
  for (StreamFile* f : streams)
    if (f)
      if (std::string err = f->Close(); !err.empty()) return err;
  const Scene& scene = *spec_.scene;
  std::vector<std::pair<std::string, std::string>> files = {
      {"scene.json", SceneJsonWithRun(scene, spec_.command_line, spec_.renderer)}};
  if (spec_.truth) {
    const auto summary = summary_.Rows();
    files.push_back({"summary.csv", SummaryCsv(scene, summary)});
    files.push_back({"summary.md", SummaryMarkdown(scene, summary)});
  }
  for (const auto& [name, data] : files)
    if (std::string err = WriteFileAtomic(staged_.Path(name), data); !err.empty()) return err;
  // The plots are part of the result the user asked for: when they cannot be drawn (the script
  // fails, the disk is full, the run is interrupted) nothing is committed.
  if (spec_.plots && spec_.truth) {
    const std::string err =
        RunChild({"/usr/bin/python3", std::string(MVRP_SOURCE_DIR) + "/scripts/plot_errors.py",
                  staged_.Path("")});
    if (!err.empty())
      return err == "interrupted"
                 ? "interrupted while plotting (nothing written)"
                 : "plotting failed (" + err + "); nothing written (--no-plots skips the plots)";
  }
  return "";
}

}  // namespace mvrp
