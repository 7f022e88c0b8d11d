// The per-frame writers: frames.csv (one row per frame, detector and estimator), the TUM
// trajectories, and for `mvrp run` estimates.csv (frames.csv less the truth columns) and
// inputs.csv. Each comes as a header and a row appender (the streaming writers of
// sim/report/sweep_dir.h use those) and as a whole-table function on rows in memory.
#pragma once

#include <string>
#include <vector>

#include "sim/pipeline/scoring.h"

namespace mvrp {

const char* FramesCsvHeader();
void AppendFramesCsvRow(const FrameRow& r, std::string* out);
std::string FramesCsv(const std::vector<FrameRow>& rows);

// TUM trajectory lines `t tx ty tz qx qy qz qw` (t = frame index; the UAV-from-tanker rotation).
const char* TumHeader();
void AppendTumLine(int frame, const Pose& pose, std::string* out);
// The TUM trajectory of one detector's estimator, or of the truth when detector is empty.
std::string TumTrajectory(const std::vector<FrameRow>& rows, const std::string& detector,
                          EstimatorKind estimator = EstimatorKind::kMvrp);

// Drops named columns of CSV lines whose header is given (comma-separated, no quoting).
class CsvColumnFilter {
 public:
  CsvColumnFilter(const std::string& header, const std::vector<std::string>& drop);
  std::string Apply(const std::string& lines) const;  // whole lines, each ending in '\n'

 private:
  std::vector<bool> keep_;
};
// The truth-dependent columns of frames.csv (x..phi, n_visible, n_miss), absent from estimates.csv.
const std::vector<std::string>& TruthColumns();
std::string EstimatesCsv(const std::vector<FrameRow>& rows);

// inputs.csv of `mvrp run`: frame,image,read (1, or 0 and the reason; commas in it become ';').
// The image name is quoted as RFC 4180 asks when it holds a comma, quote, CR or LF.
const char* InputsCsvHeader();
void AppendInputsCsvRow(int frame, const std::string& name, const std::string& bad,
                        std::string* out);

}  // namespace mvrp
