#include "sim/external.h"
#include "render/input_file.h"
#include "sim/scene.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "estimator/mvrp.h"
#include "sim/output.h"
#include "sim/truth.h"

namespace mvrp {
namespace {

struct Field {
  std::string text;
  int column = 1;  // 1-based
};

std::vector<Field> SplitCsv(const std::string& line) {
  std::vector<Field> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    std::string t =
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    int col = static_cast<int>(start) + 1;
    // Trim spaces (the column points at the first non-space character).
    size_t a = t.find_first_not_of(" \t"), b = t.find_last_not_of(" \t");
    if (a == std::string::npos) {
      t.clear();
    } else {
      col += static_cast<int>(a);
      t = t.substr(a, b - a + 1);
    }
    out.push_back({t, col});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool ParseWhole(const std::string& s, long* v) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    return false;
  *v = std::strtol(s.c_str(), nullptr, 10);
  return true;
}

std::string Located(const std::string& path, int line, int col, const std::string& what) {
  return path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what;
}

}  // namespace

std::string ReadPointsCsv(const std::string& path, int n_frames,
                          std::map<int, std::vector<ExternalPoint>>* points) {
  points->clear();
  std::vector<std::string> lines;
  if (std::string err = ReadInputLines(path, 256u << 20, &lines); !err.empty()) return err;
  const char* keys[4] = {"frame", "u", "v", "score"};
  for (size_t i = 0; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    const std::string& line = lines[i];
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    const auto fields = SplitCsv(line);
    if (fields[0].text == "frame" && points->empty()) continue;  // a header
    if (fields.size() < 3 || fields.size() > 4)
      return Located(
          path, ln, 1,
          "expected 3 or 4 columns (frame,u,v[,score]), got " + std::to_string(fields.size()));
    long frame = 0;
    if (!ParseWhole(fields[0].text, &frame) || frame >= n_frames)
      return Located(path, ln, fields[0].column,
                     "frame: expected a frame number within 0.." + std::to_string(n_frames - 1) +
                         ", got '" + fields[0].text + "'");
    ExternalPoint p;
    double v[3] = {0, 0, 0};
    for (size_t k = 1; k < fields.size(); ++k)
      if (!ParseDecimal(fields[k].text, &v[k - 1]))
        return Located(
            path, ln, fields[k].column,
            std::string(keys[k]) + ": expected a finite number, got '" + fields[k].text + "'");
    p.uv = Eigen::Vector2d(v[0], v[1]);
    p.score = v[2];
    (*points)[static_cast<int>(frame)].push_back(p);
  }
  return "";
}

std::string ReadVisibilityCsv(const std::string& path, int n_beacons, Visibility* visible) {
  visible->clear();
  std::map<int, int> count;
  std::vector<std::string> lines;
  if (std::string err = ReadInputLines(path, 256u << 20, &lines); !err.empty()) return err;
  if (lines.empty() || lines[0].rfind("frame,beacon,u,v,depth,visible", 0) != 0)
    return Located(path, 1, 1,
                   "expected the header frame,beacon,u,v,depth,visible (a truth.csv of "
                   "`mvrp render --all`)");
  for (size_t i = 1; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    if (lines[i].empty()) continue;
    const auto f = SplitCsv(lines[i]);
    if (f.size() != 6)
      return Located(path, ln, 1, "expected 6 columns, got " + std::to_string(f.size()));
    long frame = 0, beacon = 0;
    if (!ParseWhole(f[0].text, &frame))
      return Located(path, ln, f[0].column,
                     "frame: expected a frame number, got '" + f[0].text + "'");
    if (!ParseWhole(f[1].text, &beacon) || beacon >= n_beacons)
      return Located(path, ln, f[1].column,
                     "beacon: expected a beacon of the scene (0.." + std::to_string(n_beacons - 1) +
                         "), got '" + f[1].text + "'");
    if (f[5].text != "0" && f[5].text != "1")
      return Located(path, ln, f[5].column, "visible: expected 0 or 1, got '" + f[5].text + "'");
    auto& v = (*visible)[static_cast<int>(frame)];
    if (v.empty()) v.assign(n_beacons, false);
    v[beacon] = f[5].text == "1";
    ++count[static_cast<int>(frame)];
  }
  for (const auto& [frame, n] : count)
    if (n != n_beacons)
      return path + ": frame " + std::to_string(frame) + ": expected " + std::to_string(n_beacons) +
             " beacons (the scene's), got " + std::to_string(n);
  return "";
}

std::string CheckVisibilityCovers(const std::string& path, const Visibility& visible,
                                  const std::vector<int>& frames) {
  for (int f : frames)
    if (!visible.count(f)) return path + ": no rows for frame " + std::to_string(f);
  return "";
}

std::string CheckDetectorName(const std::string& name) {
  if (name.empty()) return "expected a detector name, got ''";
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '+' &&
        c != '.')
      return "expected letters, digits, '-', '_', '+' or '.', got '" + name + "'";
  return "";
}

std::string EstimateExternal(const Scene& scene, const EstimateConfig& config,
                             const std::map<int, std::vector<ExternalPoint>>& points,
                             std::vector<FrameRow>* rows, std::string* truth_csv) {
  std::vector<int> frames = config.frames;
  if (frames.empty())
    for (int f = 0; f < static_cast<int>(scene.trajectory.size()); ++f) frames.push_back(f);
  const bool rendered = !config.visible.empty();
  const Pose prior = PriorPose(scene, scene.trajectory[frames.front()]);
  auto chain = DetectorChain::CreateExternal(scene, config.detector, prior);
  const MvrpOptions options = EstimatorOptions(scene);
  rows->clear();
  *truth_csv = TruthCsvHeader(rendered ? "visible" : "in_view");
  std::vector<Eigen::Vector2d> uv;
  for (int f : frames) {
    if (Interrupted()) return "interrupted (nothing written)";
    FrameInput in;
    in.frame = f;
    in.truth_pose = scene.trajectory[f];
    in.truth = FrameTruth(scene, in.truth_pose, rendered ? &config.visible.at(f) : nullptr);
    in.crb = CrbUnitSigma(scene, in.truth_pose, in.truth);
    uv.clear();
    if (auto it = points.find(f); it != points.end())
      for (const auto& p : it->second)
        if (p.score >= config.min_score) uv.push_back(p.uv);
    AppendFrameRows(in, *chain, chain->StepPoints(uv, in.truth), options, rows);
    *truth_csv += TruthCsvRows(f, in.truth, rendered);
  }
  return "";
}

}  // namespace mvrp
