#include "sim/pipeline/external.h"
#include "sim/scene/scene.h"
#include "util/format.h"
#include "util/input_file.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "estimator/mvrp.h"
#include "sim/pipeline/scoring.h"
#include "sim/scene/truth.h"
#include "util/output.h"
#include "util/text.h"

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

const char* kPointShapes =
    "frame,u,v[,score][,sigma_u,sigma_v] (3, 4 or 6 columns; a header may name 5: "
    "frame,u,v,sigma_u,sigma_v)";

// The column names of a header row, or {} when it is not one of the shapes ReadPointsCsv takes.
std::vector<std::string> PointHeaderNames(const std::vector<Field>& fields) {
  std::string shape;
  for (const auto& f : fields) shape += (shape.empty() ? "" : ",") + f.text;
  for (const char* ok : {"frame,u,v", "frame,u,v,score", "frame,u,v,score,sigma_u,sigma_v",
                         "frame,u,v,sigma_u,sigma_v"})
    if (shape == ok) {
      std::vector<std::string> names;
      for (const auto& f : fields) names.push_back(f.text);
      return names;
    }
  return {};
}

// One data row of a points CSV, its columns named by the header (`names`) or by their count. ""
// with *frame and *p, or the located error.
std::string ParsePointRow(const std::string& path, int ln, const std::vector<Field>& fields,
                          const std::vector<std::string>& names, int n_frames, long* frame,
                          ExternalPoint* p, bool* has_score) {
  const auto positional = [](size_t n) -> std::vector<std::string> {
    if (n == 3) return {"frame", "u", "v"};
    if (n == 4) return {"frame", "u", "v", "score"};
    if (n == 6) return {"frame", "u", "v", "score", "sigma_u", "sigma_v"};
    return {};
  };
  // With a header, a row may leave out trailing columns (a missing score is 0; points without
  // both sigmas leave the frame's points without covariances).
  std::vector<std::string> cols = names.empty() ? positional(fields.size()) : names;
  if (!names.empty() && fields.size() >= 3 && fields.size() < cols.size())
    cols.resize(fields.size());
  if (cols.empty() || cols.size() != fields.size())
    return Located(path, ln, 1,
                   "expected " +
                       (names.empty() ? std::string(kPointShapes)
                                      : std::to_string(names.size()) + " columns as the header") +
                       ", got " + std::to_string(fields.size()));
  if (!ParseWhole(fields[0].text, frame) || *frame >= n_frames)
    return Located(path, ln, fields[0].column,
                   "frame: expected a frame number within 0.." + std::to_string(n_frames - 1) +
                       ", got '" + ShownText(fields[0].text) + "'");
  for (size_t k = 1; k < fields.size(); ++k) {
    double v = 0;
    if (!ParseDecimal(fields[k].text, &v))
      return Located(
          path, ln, fields[k].column,
          cols[k] + ": expected a finite number, got '" + ShownText(fields[k].text) + "'");
    const bool sigma = cols[k] == "sigma_u" || cols[k] == "sigma_v";
    if (sigma && !(v > 0 && v <= 1000))
      return Located(path, ln, fields[k].column,
                     cols[k] + ": expected a standard deviation in (0, 1000] px, got '" +
                         fields[k].text + "'");
    if (cols[k] == "u") p->uv.x() = v;
    if (cols[k] == "v") p->uv.y() = v;
    if (cols[k] == "score") p->score = v;
    if (cols[k] == "sigma_u") p->sigma_u = v;
    if (cols[k] == "sigma_v") p->sigma_v = v;
    if (cols[k] == "score" && has_score) *has_score = true;
  }
  if ((p->sigma_u > 0) != (p->sigma_v > 0))
    return Located(path, ln, 1,
                   std::string(p->sigma_u > 0 ? "sigma_v" : "sigma_u") + ": missing (" +
                       (p->sigma_u > 0 ? "sigma_u" : "sigma_v") + " given; a point has both)");
  return "";
}

}  // namespace

std::string ReadPointsCsv(const std::string& path, int n_frames,
                          std::map<int, std::vector<ExternalPoint>>* points, bool* has_score) {
  points->clear();
  if (has_score) *has_score = false;
  // The columns: by the header when there is one, else by their count (3, 4 or 6).
  std::vector<std::string> names;
  long total = 0;
  return ForEachInputLine(path, kMaxCsvFileBytes, [&](int ln, std::string_view view) {
    if (IsBlankLine(view) || view[0] == '#') return std::string();
    const std::string line(view);
    const auto fields = SplitCsv(line);
    if (fields[0].text == "frame" && points->empty() && names.empty()) {  // a header
      names = PointHeaderNames(fields);
      if (names.empty())
        return Located(
            path, ln, 1,
            std::string("expected the header ") + kPointShapes + ", got '" + ShownText(line) + "'");
      return std::string();
    }
    long frame = 0;
    ExternalPoint p;
    if (std::string e = ParsePointRow(path, ln, fields, names, n_frames, &frame, &p, has_score);
        !e.empty())
      return e;
    auto& frame_points = (*points)[static_cast<int>(frame)];
    if (frame_points.size() >= static_cast<size_t>(kMaxExternalPointsPerFrame))
      return Located(path, ln, 1,
                     "frame " + std::to_string(frame) + ": more than " +
                         std::to_string(kMaxExternalPointsPerFrame) +
                         " points (the most a frame may have)");
    if (++total > kMaxExternalPoints)
      return Located(path, ln, 1,
                     "more than " + std::to_string(kMaxExternalPoints) +
                         " points (the most a points file may hold)");
    frame_points.push_back(p);
    return std::string();
  });
}

std::string ReadVisibilityCsv(const std::string& path, int n_beacons, int n_frames,
                              Visibility* visible) {
  visible->clear();
  std::map<int, std::vector<int>> row_of;  // frame -> the line of each beacon's row (0: none)
  const std::string header = "frame,beacon,u,v,depth,visible";
  bool seen_header = false;
  std::string err = ForEachInputLine(path, kMaxCsvFileBytes, [&](int ln, std::string_view view) {
    if (!seen_header) {
      if (view.substr(0, header.size()) != header)
        return Located(path, ln, 1,
                       "expected the header frame,beacon,u,v,depth,visible (a truth.csv of "
                       "`mvrp render --all`), got '" +
                           ShownText(std::string(view)) + "'");
      seen_header = true;
      return std::string();
    }
    if (IsBlankLine(view)) return std::string();
    const auto f = SplitCsv(std::string(view));
    if (f.size() != 6)
      return Located(path, ln, 1, "expected 6 columns, got " + std::to_string(f.size()));
    long frame = 0, beacon = 0;
    if (!ParseWhole(f[0].text, &frame))
      return Located(path, ln, f[0].column,
                     "frame: expected a frame number, got '" + ShownText(f[0].text) + "'");
    if (!ParseWhole(f[1].text, &beacon) || beacon >= n_beacons)
      return Located(path, ln, f[1].column,
                     "beacon: expected a beacon of the scene (0.." + std::to_string(n_beacons - 1) +
                         "), got '" + ShownText(f[1].text) + "'");
    if (f[5].text != "0" && f[5].text != "1")
      return Located(path, ln, f[5].column,
                     "visible: expected 0 or 1, got '" + ShownText(f[5].text) + "'");
    if (frame >= n_frames) return std::string();  // beyond the run's frames: not kept
    auto& v = (*visible)[static_cast<int>(frame)];
    auto& rows = row_of[static_cast<int>(frame)];
    if (v.empty()) {
      v.assign(n_beacons, false);
      rows.assign(n_beacons, 0);
    }
    if (rows[beacon])
      return Located(path, ln, f[1].column,
                     "beacon: frame " + std::to_string(frame) + " has a row for beacon " +
                         std::to_string(beacon) + " already (line " + std::to_string(rows[beacon]) +
                         "); expected one row per frame and beacon");
    rows[beacon] = ln;
    v[beacon] = f[5].text == "1";
    return std::string();
  });
  if (!err.empty()) return err;
  if (!seen_header)
    return Located(path, 1, 1,
                   "expected the header frame,beacon,u,v,depth,visible (a truth.csv of "
                   "`mvrp render --all`), got an empty file");
  for (const auto& [frame, rows] : row_of)
    for (int b = 0; b < n_beacons; ++b)
      if (!rows[b])
        return path + ": frame " + std::to_string(frame) + ": no row for beacon " +
               std::to_string(b) + " (expected one row for each of the scene's " +
               std::to_string(n_beacons) + " beacons)";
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
  if (name.size() > kMaxDetectorNameBytes)
    return "expected a name of at most " + std::to_string(kMaxDetectorNameBytes) +
           " characters (it names files), got " + std::to_string(name.size()) + " ('" +
           ShownText(name) + "')";
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '+' &&
        c != '.')
      return "expected letters, digits, '-', '_', '+' or '.', got '" + ShownText(name) + "'";
  return "";
}

PointsSource::PointsSource(const Scene& scene, const std::vector<int>& frames,
                           const std::map<int, std::vector<ExternalPoint>>& points,
                           const Visibility& visible, double min_score, std::string description)
    : scene_(scene),
      frames_(FramesOrAll(scene, frames)),
      points_(points),
      visible_(visible),
      min_score_(min_score),
      description_(std::move(description)) {}

bool PointsSource::Next(SourceFrame* f, std::string* error) {
  if (next_ >= frames_.size()) return false;
  if (Interrupted()) {
    *error = "interrupted (nothing written)";
    return false;
  }
  f->index = frames_[next_++];
  f->time_s = f->index / scene_.render.frame_rate_hz;
  f->has_truth = true;
  f->truth_pose = scene_.trajectory[f->index];
  f->truth = FrameTruth(scene_, f->truth_pose, visible_.empty() ? nullptr : &visible_.at(f->index));
  f->crb = CrbUnitSigma(scene_, f->truth_pose, f->truth);
  f->has_points = true;
  f->points.clear();
  f->point_cov.clear();
  if (auto it = points_.find(f->index); it != points_.end())
    for (const auto& p : it->second)
      if (p.score >= min_score_) {
        f->points.push_back(p.uv);
        if (p.sigma_u > 0)
          f->point_cov.push_back(
              Eigen::Vector2d(p.sigma_u * p.sigma_u, p.sigma_v * p.sigma_v).asDiagonal());
      }
  if (f->point_cov.size() != f->points.size()) f->point_cov.clear();  // without sigma columns
  return true;
}

}  // namespace mvrp
