#include "sim/scene/scene.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "estimator/mvrp.h"
#include "sim/scene/calibration.h"
#include "util/text.h"
#include "vision/detector.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mvrp {
namespace {

namespace fs = std::filesystem;

// Thrown inside the loader only; LoadScene turns it into the returned message.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string Where(const std::string& file, const YAML::Mark& m) {
  std::ostringstream s;
  s << file;
  if (m.line >= 0) s << ":" << m.line + 1 << ":" << m.column + 1;
  return s.str();
}

std::string Shown(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + ShownText(n.Scalar()) + "'";
  if (n.IsSequence()) return "a list";
  return "a map";
}

// Physical ranges of the scene's numbers (README "Scene files").
constexpr double kMaxBeaconM = 1000;  // beacon coordinates
constexpr double kMinBeaconSeparationM = 1e-3;
constexpr int kMaxBeacons = 1000;
constexpr double kMaxPriorSigmaM = 1000, kMaxPriorSigmaDeg = 180;
constexpr double kMaxColor = 1000;  // linear radiance components

std::string Num(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

// Integer bounds as integers (never "2.14748e+09").
std::string IntRange(long long lo, long long hi) {
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

// Reads one YAML map, remembering which keys were used so that unknown ones are rejected.
class MapReader {
 public:
  MapReader(const std::string& file, const YAML::Node& node, const std::string& path)
      : file_(file), node_(node), path_(path) {
    if (!node.IsMap()) Fail(node, path.empty() ? "the file" : path, "a map", Shown(node));
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar())
        throw SceneError(Where(file_, kv.first.Mark()) + ": " + (path.empty() ? "the file" : path) +
                         ": expected text keys, got " + Shown(kv.first) + " as a key");
      const std::string key = kv.first.Scalar();
      if (key == "<<")
        throw SceneError(Where(file_, kv.first.Mark()) + ": " + Key(key) +
                         ": unknown key (YAML merge keys are not supported; write the keys out)");
      if (!IsUtf8(key))
        throw SceneError(Where(file_, kv.first.Mark()) + ": " + Key(ShownText(key)) +
                         ": unknown key (not UTF-8 text)");
      if (!seen.insert(key).second)
        throw SceneError(Where(file_, kv.first.Mark()) + ": " + Key(ShownText(key)) +
                         ": duplicate key (each key may appear once)");
    }
  }

  bool Has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node Node(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  std::string Key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const YAML::Mark Mark() const { return node_.Mark(); }
  const std::string& file() const { return file_; }

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& expected,
                         const std::string& got) const {
    const YAML::Mark m = at.Mark().line >= 0 ? at.Mark() : node_.Mark();
    throw SceneError(Where(file_, m) + ": " + key + ": expected " + expected + ", got " + got);
  }

  double Number(const std::string& key, const YAML::Node& n) const {
    double v = 0;
    if (n.IsScalar() && ParseDecimal(n.Scalar(), &v)) return v;
    Fail(n, key, "a number", Shown(n));
  }
  // A number in [lo, hi]; `range` says so in words ("a translation within ±10000 m").
  double Number(const std::string& key, const YAML::Node& n, double lo, double hi,
                const std::string& range) const {
    const double v = Number(key, n);
    if (!(v >= lo && v <= hi)) Fail(n, key, range, Shown(n));
    return v;
  }

  double Double(const std::string& key, double def, double lo = -INFINITY, double hi = INFINITY,
                const char* range = nullptr) {
    if (!Has(key)) return def;
    return DoubleAt(key, lo, hi, range);
  }
  double RequireDouble(const std::string& key, double lo = -INFINITY, double hi = INFINITY,
                       const char* range = nullptr) {
    if (!Has(key)) Fail(node_, Key(key), "a number (required)", "nothing");
    return DoubleAt(key, lo, hi, range);
  }
  int Int(const std::string& key, int def, int lo, int hi, const char* range = nullptr) {
    if (!Has(key)) return def;
    YAML::Node n = Node(key);
    const double v = Number(Key(key), n);
    if (v != std::floor(v) || v < lo || v > hi)
      Fail(n, Key(key), range ? std::string(range) : IntRange(lo, hi), Shown(n));
    return static_cast<int>(v);
  }
  std::uint64_t Seed(const std::string& key, std::uint64_t def) {
    if (!Has(key)) return def;
    YAML::Node n = Node(key);
    try {
      if (n.IsScalar() && n.Scalar().find_first_not_of("0123456789") == std::string::npos)
        return n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
    }
    Fail(n, Key(key), "a non-negative integer seed", Shown(n));
  }
  bool Bool(const std::string& key, bool def) {
    if (!Has(key)) return def;
    YAML::Node n = Node(key);
    try {
      if (n.IsScalar()) return n.as<bool>();
    } catch (const YAML::Exception&) {
    }
    Fail(n, Key(key), "true or false", Shown(n));
  }
  std::string String(const std::string& key, const std::string& def) {
    if (!Has(key)) return def;
    YAML::Node n = Node(key);
    if (!n.IsScalar()) Fail(n, Key(key), "a string", Shown(n));
    if (!IsUtf8(n.Scalar())) Fail(n, Key(key), "UTF-8 text", Shown(n));
    return n.Scalar();
  }
  std::vector<double> Numbers(const std::string& key, const YAML::Node& n, size_t count) const {
    if (!n.IsSequence() || n.size() != count)
      Fail(n, key, "a list of " + std::to_string(count) + " numbers",
           Shown(n) + (n.IsSequence() ? " of " + std::to_string(n.size()) : std::string()));
    std::vector<double> v;
    for (size_t i = 0; i < count; ++i)
      v.push_back(Number(key + "[" + std::to_string(i) + "]", n[i]));
    return v;
  }
  Eigen::Vector3d Color(const std::string& key, const Eigen::Vector3d& def) {
    if (!Has(key)) return def;
    YAML::Node n = Node(key);
    const auto v = Numbers(Key(key), n, 3);
    for (int i = 0; i < 3; ++i)
      if (!(v[i] >= 0 && v[i] <= kMaxColor))
        Fail(n[i], Key(key) + "[" + std::to_string(i) + "]",
             "a colour component in [0, " + Num(kMaxColor) + "]", Shown(n[i]));
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  // Every key of the map as a number (for sections whose keys another module validates): a key
  // not in `known` is an unknown key whatever its value. Booleans (exactly true or false) count as
  // 1/0; the owning module checks the range.
  ParamMap Params(const std::set<std::string>& known) {
    ParamMap p;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        throw SceneError(Where(file_, kv.first.Mark()) + ": " + Key(ShownText(key)) +
                         ": unknown key (expected one of " + list + ")");
      }
      used_.insert(key);
      if (kv.second.IsScalar() && (kv.second.Scalar() == "true" || kv.second.Scalar() == "false"))
        p[key] = kv.second.Scalar() == "true" ? 1.0 : 0.0;
      else
        p[key] = Number(Key(key), kv.second);
    }
    return p;
  }
  YAML::Mark MarkOf(const std::string& key) const {
    for (const auto& kv : node_)
      if (kv.first.Scalar() == key) return kv.first.Mark();
    return node_.Mark();
  }

  void RejectUnknown() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!used_.count(key))
        throw SceneError(Where(file_, kv.first.Mark()) + ": " + Key(ShownText(key)) +
                         ": unknown key");
    }
  }

 private:
  double DoubleAt(const std::string& key, double lo, double hi, const char* range) {
    YAML::Node n = Node(key);
    const double v = Number(Key(key), n);
    if (v < lo || v > hi) Fail(n, Key(key), range ? range : "a number in range", Shown(n));
    return v;
  }

  std::string file_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

// A pose [x, y, z, psi, theta, phi]; `scale` widens the ranges (2 for a step, which may span
// from -range to +range).
Pose PoseFrom(const MapReader& r, const std::string& key, const YAML::Node& n, double scale = 1) {
  const auto v = r.Numbers(key, n, 6);
  for (int i = 0; i < 6; ++i) {
    const double lim = scale * (i < 3 ? kMaxTranslationM : kMaxAngleDeg);
    if (!(std::abs(v[i]) <= lim))
      r.Fail(n[i], key + "[" + std::to_string(i) + "]",
             (i < 3 ? "a translation within ±" + Num(lim) + " m"
                    : "an angle within ±" + Num(lim) + " degrees"),
             Shown(n[i]));
  }
  return Pose{v[0], v[1], v[2], v[3], v[4], v[5]};
}

std::string Location(const std::string& file, const YAML::Node& n) { return Where(file, n.Mark()); }

void ReadCamera(MapReader& root, const std::string& scene_dir, Scene* s) {
  if (!root.Has("camera"))
    root.Fail(YAML::Node(), "camera", "a camera section (required)", "nothing");
  MapReader c(root.file(), root.Node("camera"), "camera");
  if (c.Has("calibration")) {
    // The camera from a calibration file (sim/calibration.h); only the pitch is the scene's.
    YAML::Node n = c.Node("calibration");
    if (!n.IsScalar()) c.Fail(n, "camera.calibration", "a file path", Shown(n));
    fs::path p = n.Scalar();
    if (p.is_relative()) p = fs::path(scene_dir) / p;
    s->calibration = p.lexically_normal().string();
    if (std::string e = LoadCameraCalibration(s->calibration, &s->intrinsics); !e.empty())
      throw SceneError(Where(c.file(), n.Mark()) + ": camera.calibration: " + e);
    s->pitch_deg = c.Double("pitch_deg", 38.0, -90, 90, "a pitch in [-90, 90] degrees");
    s->locations["camera.width"] = s->locations["camera.height"] = Location(c.file(), n);
    s->locations["camera.k1"] = Location(c.file(), n);
    c.RejectUnknown();
    return;
  }
  if (!c.Has("width"))
    c.Fail(YAML::Node(), "camera.width", "a positive integer (required)", "nothing");
  if (!c.Has("height"))
    c.Fail(YAML::Node(), "camera.height", "a positive integer (required)", "nothing");
  const std::string side = "a positive integer of at most " + std::to_string(kMaxImageSide);
  const int w = c.Int("width", 0, 1, kMaxImageSide, side.c_str());
  const int h = c.Int("height", 0, 1, kMaxImageSide, side.c_str());
  s->locations["camera.width"] = Location(c.file(), c.Node("width"));
  s->locations["camera.height"] = Location(c.file(), c.Node("height"));
  s->pitch_deg = c.Double("pitch_deg", 38.0, -90, 90, "a pitch in [-90, 90] degrees");
  const bool has_fov = c.Has("hfov_deg"), has_f = c.Has("fx") || c.Has("fy");
  if (has_fov == has_f)
    c.Fail(c.Node(has_fov ? "fx" : "hfov_deg"), "camera",
           "either hfov_deg or fx and fy (exactly one of the two)", has_fov ? "both" : "neither");
  const std::string focal =
      "a positive focal length in [" + Num(kMinFocalPx) + ", " + Num(kMaxFocalPx) + "] pixels";
  if (has_fov) {
    s->hfov_deg = c.Double("hfov_deg", 0, 1e-6, 179.999999, "a field of view in (0, 180) degrees");
    if (s->hfov_deg >= 180 || s->hfov_deg <= 0)
      c.Fail(c.Node("hfov_deg"), "camera.hfov_deg", "a field of view in (0, 180) degrees",
             Shown(c.Node("hfov_deg")));
    s->intrinsics = Intrinsics::FromHorizontalFov(w, h, s->hfov_deg);
    if (!(s->intrinsics.fx >= kMinFocalPx && s->intrinsics.fx <= kMaxFocalPx))
      c.Fail(c.Node("hfov_deg"), "camera.hfov_deg", "a field of view that gives " + focal,
             Shown(c.Node("hfov_deg")) + " (fx " + Num(s->intrinsics.fx) + ")");
  } else {
    s->intrinsics.width = w;
    s->intrinsics.height = h;
    s->intrinsics.fx = c.RequireDouble("fx", kMinFocalPx, kMaxFocalPx, focal.c_str());
    s->intrinsics.fy = c.RequireDouble("fy", kMinFocalPx, kMaxFocalPx, focal.c_str());
  }
  const std::string cx_range =
      "a principal point in [-width, 2 width] = [" + Num(-w) + ", " + Num(2.0 * w) + "] pixels";
  const std::string cy_range =
      "a principal point in [-height, 2 height] = [" + Num(-h) + ", " + Num(2.0 * h) + "] pixels";
  s->intrinsics.cx = c.Double("cx", 0.5 * w, -w, 2.0 * w, cx_range.c_str());
  s->intrinsics.cy = c.Double("cy", 0.5 * h, -h, 2.0 * h, cy_range.c_str());
  // Lens distortion (Brown–Conrady, OpenCV's coefficients; estimator/imaging_model.h).
  Distortion& d = s->intrinsics.distortion;
  d.k1 = c.Double("k1", 0, -2, 2, "a radial coefficient in [-2, 2]");
  d.k2 = c.Double("k2", 0, -2, 2, "a radial coefficient in [-2, 2]");
  d.k3 = c.Double("k3", 0, -2, 2, "a radial coefficient in [-2, 2]");
  d.p1 = c.Double("p1", 0, -0.1, 0.1, "a tangential coefficient in [-0.1, 0.1]");
  d.p2 = c.Double("p2", 0, -0.1, 0.1, "a tangential coefficient in [-0.1, 0.1]");
  s->locations["camera.k1"] = Location(c.file(), c.Has("k1") ? c.Node("k1") : c.Node("width"));
  c.RejectUnknown();
}

void ReadBeacons(MapReader& root, Scene* s) {
  if (!root.Has("beacons"))
    root.Fail(YAML::Node(), "beacons", "a list of [x, y, z] (required)", "nothing");
  YAML::Node b = root.Node("beacons");
  if (!b.IsSequence() || b.size() < 3 || b.size() > static_cast<size_t>(kMaxBeacons))
    root.Fail(
        b, "beacons",
        "a list of at least 3 (at most " + std::to_string(kMaxBeacons) + ") beacons [x, y, z]",
        b.IsSequence() ? std::to_string(b.size()) : Shown(b));
  for (size_t i = 0; i < b.size(); ++i) {
    const std::string key = "beacons[" + std::to_string(i) + "]";
    const auto v = root.Numbers(key, b[i], 3);
    for (int k = 0; k < 3; ++k)
      root.Number(key + "[" + std::to_string(k) + "]", b[i][k], -kMaxBeaconM, kMaxBeaconM,
                  "a coordinate within ±" + Num(kMaxBeaconM) + " m");
    const Eigen::Vector3d p(v[0], v[1], v[2]);
    for (size_t j = 0; j < s->beacons.size(); ++j)
      if ((s->beacons[j] - p).norm() < kMinBeaconSeparationM)
        root.Fail(b[i], key,
                  "a beacon at least " + Num(kMinBeaconSeparationM * 1000) + " mm from every other",
                  "the position of beacons[" + std::to_string(j) + "] (" +
                      Num((s->beacons[j] - p).norm()) + " m apart)");
    s->beacons.push_back(p);
  }
}

std::string FrameCapText(int max_frames) {
  return "at most " + std::to_string(max_frames) +
         " frames (trajectory.max_frames; raise it, up to " + std::to_string(kMaxMaxFrames) +
         ", or thin the trajectory)";
}

// One segment from -> to in equal steps; every non-zero step component must land exactly on `to`
// after the same whole number (at least 1) of steps.
struct Segment {
  std::string key;
  Eigen::Matrix<double, 6, 1> from, to, step;
  long steps = 0;
};

Segment ReadSegment(const MapReader& r, const std::string& key, const YAML::Node& seg,
                    int max_frames) {
  MapReader m(r.file(), seg, key);
  if (!m.Has("from") || !m.Has("to") || !m.Has("step"))
    m.Fail(seg, key, "a segment with from, to and step (each [x, y, z, psi, theta, phi])",
           "a map without " + std::string(!m.Has("from") ? "from"
                                          : !m.Has("to") ? "to"
                                                         : "step"));
  Segment out;
  out.key = key;
  out.from = PoseFrom(m, key + ".from", m.Node("from")).Vector();
  out.to = PoseFrom(m, key + ".to", m.Node("to")).Vector();
  YAML::Node step_node = m.Node("step");
  out.step = PoseFrom(m, key + ".step", step_node, 2).Vector();
  m.RejectUnknown();
  const auto &a = out.from, &b = out.to, &st = out.step;
  long n = -1;
  for (int i = 0; i < 6; ++i) {
    const double d = b[i] - a[i];
    const std::string component = key + ".step[" + std::to_string(i) + "]";
    if (st[i] == 0) {
      if (std::abs(d) > 1e-9)
        m.Fail(step_node[i], component, "a step that reaches `to` (it is 0 but from != to)",
               Shown(step_node[i]));
      continue;
    }
    const double k = d / st[i];
    if (k < -1e-9)
      m.Fail(step_node[i], component,
             "a step toward `to` (from " + Num(a[i]) + " to " + Num(b[i]) + ")",
             Shown(step_node[i]));
    if (std::abs(d) > 1e-9 && k < 1 - 1e-6)
      m.Fail(step_node[i], component,
             "a step no longer than the distance from `from` to `to` (" + Num(std::abs(d)) + ")",
             Shown(step_node[i]) + " (" + Num(k) + " of a step)");
    const double kr = std::round(k);
    if (kr > max_frames)
      m.Fail(step_node[i], component, FrameCapText(max_frames),
             Shown(step_node[i]) + " (" + Num(kr) + " steps)");
    if (std::abs(k - kr) > 1e-6)
      m.Fail(step_node[i], component, "a step that reaches `to` in a whole number of steps",
             Shown(step_node[i]) + " (" + Num(k) + " steps)");
    if (n >= 0 && kr != n)
      m.Fail(step_node, key + ".step", "the same number of steps in every component",
             std::to_string(n) + " and " + Num(kr));
    n = static_cast<long>(kr);
  }
  out.steps = n < 0 ? 0 : n;
  return out;
}

// The frames a segment adds after `prev` (the last frame so far, if any): a segment starting where
// the last one ended does not repeat that frame.
long SegmentFrames(const Segment& seg, const Eigen::Matrix<double, 6, 1>* prev) {
  const bool joins = prev && (*prev - seg.from).norm() < 1e-9;
  return seg.steps + 1 - (joins ? 1 : 0);
}

void AppendSegment(const Segment& seg, Scene* s) {
  for (long k = 0; k <= seg.steps; ++k) {
    const Eigen::Matrix<double, 6, 1> v = seg.from + seg.step * static_cast<double>(k);
    const Pose p = Pose::FromVector(k == seg.steps ? seg.to : v);
    if (k == 0 && !s->trajectory.empty() &&
        (s->trajectory.back().Vector() - p.Vector()).norm() < 1e-9)
      continue;  // a segment starting where the last one ended
    s->trajectory.push_back(p);
  }
}

// Reads a regular file of at most `max_bytes` (util/input_file.h).
bool ReadBounded(const std::string& path, std::uintmax_t max_bytes, std::string* out,
                 std::string* why) {
  *why = ReadBoundedFile(path, max_bytes, out);
  return why->empty();
}

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// A header row: every cell a name (a letter first, then letters, digits, _ and a few signs), none
// of them a spelled-out number (inf, nan).
bool IsHeaderRow(const std::vector<std::string>& cells) {
  for (const auto& raw : cells) {
    const std::string c = Trim(raw);
    if (c.empty() || !std::isalpha(static_cast<unsigned char>(c[0]))) return false;
    for (unsigned char ch : c)
      if (!std::isalnum(ch) && !std::strchr("_ ()[]/.-", ch)) return false;
    std::string lower;
    for (unsigned char ch : c) lower += static_cast<char>(std::tolower(ch));
    if (lower == "inf" || lower == "infinity" || lower == "nan") return false;
  }
  return true;
}

void ReadCsvTrajectory(const MapReader& r, const YAML::Node& node, const std::string& scene_dir,
                       Scene* s) {
  if (!node.IsScalar()) r.Fail(node, "trajectory.csv", "a file path", Shown(node));
  if (!IsUtf8(node.Scalar())) r.Fail(node, "trajectory.csv", "a UTF-8 file path", Shown(node));
  fs::path p = node.Scalar();
  if (p.is_relative()) p = fs::path(scene_dir) / p;
  std::string data, why;
  if (!ReadBounded(p.string(), kMaxCsvFileBytes, &data, &why))
    r.Fail(node, "trajectory.csv",
           "a readable CSV file (a regular file of at most " + Mib(kMaxCsvFileBytes) + ")",
           "'" + ShownText(p.string(), 200) + "': " + why);
  const std::string file = p.string();
  int lineno = 0;
  bool first_row = true;
  size_t pos = 0;
  while (pos < data.size()) {
    size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    std::string line = data.substr(pos, end - pos);
    pos = end + 1;
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    std::vector<std::string> cells;
    for (size_t a = 0;;) {
      const size_t comma = line.find(',', a);
      cells.push_back(line.substr(a, comma == std::string::npos ? std::string::npos : comma - a));
      if (comma == std::string::npos) break;
      a = comma + 1;
    }
    const bool header = first_row && IsHeaderRow(cells);
    first_row = false;
    if (header) continue;
    std::vector<double> v;
    size_t column = 1;  // 1-based character column of the current cell
    for (const auto& cell : cells) {
      double x = 0;
      if (!ParseDecimal(Trim(cell), &x))
        throw SceneError(file + ":" + std::to_string(lineno) + ":" + std::to_string(column) +
                         ": trajectory.csv: expected a finite number, got '" + ShownText(cell) +
                         "'");
      v.push_back(x);
      column += cell.size() + 1;
    }
    if (v.size() != 6)
      throw SceneError(file + ":" + std::to_string(lineno) +
                       ": trajectory.csv: expected 6 numbers x,y,z,psi,theta,phi, got " +
                       std::to_string(v.size()) + " in '" + ShownText(line) + "'");
    column = 1;
    for (int i = 0; i < 6; ++i) {
      const double lim = i < 3 ? kMaxTranslationM : kMaxAngleDeg;
      if (!(std::abs(v[i]) <= lim))
        throw SceneError(file + ":" + std::to_string(lineno) + ":" + std::to_string(column) +
                         ": trajectory.csv: expected " +
                         (i < 3 ? "a translation within ±" + Num(lim) + " m"
                                : "an angle within ±" + Num(lim) + " degrees") +
                         ", got '" + ShownText(cells[i]) + "'");
      column += cells[i].size() + 1;
    }
    if (static_cast<long>(s->trajectory.size()) >= s->max_frames)
      throw SceneError(file + ":" + std::to_string(lineno) + ": trajectory.csv: expected " +
                       FrameCapText(s->max_frames) + ", got more");
    s->trajectory.push_back(Pose{v[0], v[1], v[2], v[3], v[4], v[5]});
  }
  if (s->trajectory.empty())
    r.Fail(node, "trajectory.csv", "a CSV file with at least one pose",
           "'" + ShownText(p.string(), 200) + "' (empty)");
}

// `file_alone`: the file is checked before --set overrides, which may raise max_frames; the cap
// is then the largest allowed.
void ReadTrajectory(MapReader& root, const std::string& scene_dir, Scene* s, bool file_alone) {
  if (!root.Has("trajectory"))
    root.Fail(YAML::Node(), "trajectory", "a trajectory (segments, poses or csv; required)",
              "nothing");
  MapReader t(root.file(), root.Node("trajectory"), "trajectory");
  const int max_frames = t.Int("max_frames", kDefaultMaxFrames, 1, kMaxMaxFrames);
  s->max_frames = file_alone ? kMaxMaxFrames : max_frames;
  const int kinds = t.Has("segments") + t.Has("poses") + t.Has("csv");
  if (kinds != 1)
    t.Fail(YAML::Node(), "trajectory", "exactly one of segments, poses or csv",
           std::to_string(kinds) + " of them");
  if (t.Has("segments")) {
    YAML::Node segs = t.Node("segments");
    if (!segs.IsSequence() || segs.size() == 0)
      t.Fail(segs, "trajectory.segments", "a non-empty list of segments", Shown(segs));
    // Count the frames before making any (a cap on the work and memory of one scene).
    std::vector<Segment> parsed;
    long frames = 0;
    for (size_t i = 0; i < segs.size(); ++i) {
      parsed.push_back(
          ReadSegment(t, "trajectory.segments[" + std::to_string(i) + "]", segs[i], s->max_frames));
      frames += SegmentFrames(parsed.back(), i ? &parsed[i - 1].to : nullptr);
      if (frames > s->max_frames)
        t.Fail(segs[i], "trajectory.segments", FrameCapText(s->max_frames),
               "at least " + std::to_string(frames) + " by " + parsed.back().key);
    }
    // The file alone is only checked (its frames are counted against the largest cap): making up
    // to 1e7 poses of a scene that is thrown away would cost seconds and a gigabyte (fuzz_scene).
    if (!file_alone)
      for (const auto& seg : parsed) AppendSegment(seg, s);
  } else if (t.Has("poses")) {
    YAML::Node poses = t.Node("poses");
    if (!poses.IsSequence() || poses.size() == 0)
      t.Fail(poses, "trajectory.poses", "a non-empty list of [x, y, z, psi, theta, phi]",
             Shown(poses));
    if (poses.size() > static_cast<size_t>(s->max_frames))
      t.Fail(poses, "trajectory.poses", FrameCapText(s->max_frames), std::to_string(poses.size()));
    for (size_t i = 0; i < poses.size(); ++i)
      s->trajectory.push_back(PoseFrom(t, "trajectory.poses[" + std::to_string(i) + "]", poses[i]));
  } else {
    ReadCsvTrajectory(t, t.Node("csv"), scene_dir, s);
  }
  t.RejectUnknown();
  s->max_frames = max_frames;
}

void ReadPrior(MapReader& root, Scene* s) {
  if (!root.Has("prior")) return;
  MapReader p(root.file(), root.Node("prior"), "prior");
  if (p.Has("sigma")) {
    YAML::Node n = p.Node("sigma");
    const auto v = p.Numbers("prior.sigma", n, 6);
    for (int i = 0; i < 6; ++i) {
      const double lim = i < 3 ? kMaxPriorSigmaM : kMaxPriorSigmaDeg;
      if (!(v[i] >= 0 && v[i] <= lim))
        p.Fail(n[i], "prior.sigma[" + std::to_string(i) + "]",
               "a standard deviation in [0, " + Num(lim) + "] " + (i < 3 ? "m" : "degrees"),
               Shown(n[i]));
      s->prior.sigma[i] = v[i];
    }
  }
  s->prior.seed = p.Seed("seed", s->seed);
  const std::string source = p.String("source", "truth_noise");
  if (source == "none")
    s->prior.source = PriorSource::kNone;
  else if (source != "truth_noise")
    p.Fail(p.Node("source"), "prior.source", "truth_noise or none", "'" + ShownText(source) + "'");
  p.RejectUnknown();
}

// The acquisition section (estimator/acquisition.h): `method` by name, the rest by the
// acquisition's own option setter. Enabled by default exactly when there is no prior.
void ReadAcquisition(MapReader& root, Scene* s) {
  AcquisitionOptions& o = s->acquisition;
  o.enabled = s->prior.source == PriorSource::kNone;
  if (!root.Has("acquisition")) return;
  MapReader a(root.file(), root.Node("acquisition"), "acquisition");
  if (a.Has("method")) {
    const std::string method = a.String("method", "guided");
    if (const std::string e = ParseAcquisitionMethod(method, &o.method); !e.empty())
      a.Fail(a.Node("method"), "acquisition.method", "guided or exhaustive",
             "'" + ShownText(method) + "'");
  }
  const auto known = AcquisitionOptionValues(o);
  std::set<std::string> known_keys = {"method"};
  for (const auto& kv : known) known_keys.insert(kv.first);
  YAML::Node section = root.Node("acquisition");
  for (const auto& kv : section) {
    const std::string key = kv.first.Scalar();
    if (key == "method") continue;
    if (!known_keys.count(key)) {
      std::string list;
      for (const auto& k : known_keys) list += (list.empty() ? "" : ", ") + k;
      throw SceneError(Where(root.file(), kv.first.Mark()) + ": acquisition." + ShownText(key) +
                       ": unknown key (expected one of " + list + ")");
    }
    double value = 0;
    if (kv.second.IsScalar() && (kv.second.Scalar() == "true" || kv.second.Scalar() == "false"))
      value = kv.second.Scalar() == "true" ? 1.0 : 0.0;
    else
      value = a.Number("acquisition." + key, kv.second);
    if (const std::string err = SetAcquisitionOption(&o, key, value); !err.empty())
      throw SceneError(Where(root.file(), kv.first.Mark()) + ": acquisition." + key + ": " + err);
  }
  if (const std::string err = o.Check(); !err.empty())
    throw SceneError(Where(root.file(), a.Mark()) + ": acquisition: " + err);
  if (s->prior.source == PriorSource::kNone && !o.enabled)
    throw SceneError(Where(root.file(), a.MarkOf("enabled")) +
                     ": acquisition.enabled: expected 1 with prior.source none (nothing else "
                     "gives the first pose), got 0");
  if (o.enabled && s->beacons.size() > 64)
    throw SceneError(Where(root.file(), a.Mark()) +
                     ": acquisition: expected at most 64 beacons, got " +
                     std::to_string(s->beacons.size()));
  if (const std::string e = CheckAcquisitionWork(o, s->beacons.size()); o.enabled && !e.empty())
    throw SceneError(Where(root.file(), a.MarkOf("max_candidates")) +
                     ": acquisition.max_candidates: " + e);
}

// The boom section (sim/boom.h): present = the boom moves and hides beacons.
void ReadBoom(MapReader& root, Scene* s) {
  if (!root.Has("boom")) return;
  MapReader m(root.file(), root.Node("boom"), "boom");
  BoomOptions& o = s->boom;
  o.enabled = m.Bool("enabled", true);
  o.follow = m.Bool("follow", o.follow);
  if (m.Has("receptacle")) {
    const auto v = m.Numbers(m.Key("receptacle"), m.Node("receptacle"), 3);
    for (int k = 0; k < 3; ++k)
      m.Number(m.Key("receptacle") + "[" + std::to_string(k) + "]", m.Node("receptacle")[k], -100,
               100, "a coordinate within ±100 m (UAV frame)");
    o.receptacle_uav = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  o.max_pitch_deg = m.Double("max_pitch_deg", o.max_pitch_deg, 0, 90, "degrees in [0, 90]");
  o.min_pitch_deg = m.Double("min_pitch_deg", o.min_pitch_deg, 0, o.max_pitch_deg,
                             "degrees in [0, max_pitch_deg]");
  o.max_roll_deg = m.Double("max_roll_deg", o.max_roll_deg, 0, 90, "degrees in [0, 90]");
  o.max_extension_m = m.Double("max_extension_m", o.max_extension_m, 0, 12, "metres in [0, 12]");
  const auto pose = [&](const char* key, BoomPose* p) {
    if (!m.Has(key)) return;
    const std::string k = m.Key(key);
    const auto v = m.Numbers(k, m.Node(key), 3);
    p->pitch_deg = m.Number(k + "[0]", m.Node(key)[0], o.min_pitch_deg, o.max_pitch_deg,
                            "a pitch within [min_pitch_deg, max_pitch_deg]");
    p->roll_deg = m.Number(k + "[1]", m.Node(key)[1], -o.max_roll_deg, o.max_roll_deg,
                           "a roll within ±max_roll_deg");
    p->extension_m = m.Number(k + "[2]", m.Node(key)[2], 0, o.max_extension_m,
                              "an extension within [0, max_extension_m]");
    (void)v;
  };
  pose("from", &o.from);
  pose("to", &o.to);
  m.RejectUnknown();
}

// The impairments of render: (README "Renderer"); every key has its range, all off by default.
// render.KEY, when given, read by `read` from its own MapReader (unknown keys refused).
template <typename Read>
void ReadSection(MapReader& root, MapReader& r, const char* key, const Read& read) {
  if (!r.Has(key)) return;
  MapReader m(root.file(), r.Node(key), std::string("render.") + key);
  read(m);
  m.RejectUnknown();
}

// render.KEY, a list of at most `most` maps, each read by `read`.
template <typename Read>
void ReadList(MapReader& root, MapReader& r, const char* key, size_t most, const Read& read) {
  if (!r.Has(key)) return;
  YAML::Node l = r.Node(key);
  const std::string name = std::string("render.") + key;
  if (!l.IsSequence() || l.size() > most)
    r.Fail(l, name, "a list of at most " + std::to_string(most) + " entries",
           l.IsSequence() ? std::to_string(l.size()) : Shown(l));
  for (size_t i = 0; i < l.size(); ++i) {
    MapReader m(root.file(), l[i], name + "[" + std::to_string(i) + "]");
    read(m);
    m.RejectUnknown();
  }
}

// Haze, glare, vignetting and bloom: what the optics add to the image.
void ReadOptics(MapReader& root, MapReader& r, RenderOptions& o) {
  const auto section = [&](const char* key, const auto& read) { ReadSection(root, r, key, read); };
  section("haze", [&](MapReader& m) {
    o.haze.color = o.sky_horizon;
    o.haze.visibility_m = m.Double("visibility_m", 0, 0, 1e6, "a range in [0, 1e6] m (0 = off)");
    o.haze.color = m.Color("color", o.haze.color);
  });
  section("glare", [&](MapReader& m) {
    o.glare.veil = m.Double("veil", o.glare.veil, 0, 1000, "a radiance in [0, 1000]");
    o.glare.halo_deg = m.Double("halo_deg", o.glare.halo_deg, 0.01, 90, "an angle in [0.01, 90]");
    o.glare.sun_radiance =
        m.Double("sun_radiance", o.glare.sun_radiance, 0, 1e6, "a radiance in [0, 1e6]");
    o.glare.flare = m.Double("flare", o.glare.flare, 0, 1000, "a radiance in [0, 1000]");
  });
  section("vignetting", [&](MapReader& m) {
    o.vignetting.strength = m.Double("strength", o.vignetting.strength, 0, 1, "a value in [0, 1]");
  });
  section("bloom", [&](MapReader& m) {
    o.bloom.full_well =
        m.Double("full_well", o.bloom.full_well, 1e-3, 1000, "a level in [0.001, 1000]");
    o.bloom.spill = m.Double("spill", o.bloom.spill, 0, 1, "a fraction in [0, 1]");
    o.bloom.sigma_px = m.Double("sigma_px", o.bloom.sigma_px, 0, 50, "a sigma in [0, 50] pixels");
    o.bloom.streak_px =
        m.Double("streak_px", o.bloom.streak_px, 0, 50, "a sigma in [0, 50] pixels");
  });
}

// Auto-exposure, motion blur and the rolling shutter: what the exposure adds.
void ReadExposure(MapReader& root, MapReader& r, Scene* s) {
  RenderOptions& o = s->render;
  const auto section = [&](const char* key, const auto& read) { ReadSection(root, r, key, read); };
  section("auto_exposure", [&](MapReader& m) {
    AutoExposureOptions& a = o.auto_exposure;
    a.enabled = m.Bool("enabled", true);
    a.target = m.Double("target", a.target, 1e-3, 1, "a level in [0.001, 1]");
    a.time_constant_s =
        m.Double("time_constant_s", a.time_constant_s, 0, 100, "a time in [0, 100] s");
    a.min_gain = m.Double("min_gain", a.min_gain, 1e-4, 1e4, "a gain in [1e-4, 1e4]");
    a.max_gain = m.Double("max_gain", a.max_gain, 1e-4, 1e4, "a gain in [1e-4, 1e4]");
    if (a.max_gain < a.min_gain)
      m.Fail(m.Node("max_gain"), "render.auto_exposure.max_gain", "a gain of at least min_gain",
             Num(a.max_gain));
  });
  section("motion_blur", [&](MapReader& m) {
    const std::string most = "a time in [0, 1 / frame_rate_hz = " + Num(1.0 / o.frame_rate_hz) +
                             "] s (the exposure fits in one frame)";
    o.motion_blur.exposure_s = m.Double("exposure_s", 0, 0, 1.0 / o.frame_rate_hz, most.c_str());
    o.motion_blur.samples =
        m.Int("samples", o.motion_blur.samples, 1, 31, "an odd count in [1, 31]");
    o.motion_blur.hull = m.Bool("hull", o.motion_blur.hull);
    if (o.motion_blur.samples % 2 == 0)
      m.Fail(m.Node("samples"), "render.motion_blur.samples", "an odd count in [1, 31]",
             std::to_string(o.motion_blur.samples));
  });
  section("rolling_shutter", [&](MapReader& m) {
    const std::string most = "a time in [0, 1 / frame_rate_hz = " + Num(1.0 / o.frame_rate_hz) +
                             "] s (the readout fits in one frame)";
    o.rolling_shutter.readout_s = m.Double("readout_s", 0, 0, 1.0 / o.frame_rate_hz, most.c_str());
    const int h = s->intrinsics.height;
    o.rolling_shutter.bands =
        m.Int("bands", std::min(o.rolling_shutter.bands, h), 1, h,
              ("a band count in [1, camera.height = " + std::to_string(h) + "]").c_str());
  });
}

// Distractor lights (strobes) and faulty beacons.
void ReadLightsAndFaults(MapReader& root, MapReader& r, Scene* s) {
  RenderOptions& o = s->render;
  const auto list = [&](const char* key, size_t most, const auto& read) {
    ReadList(root, r, key, most, read);
  };
  list("lights", 64, [&](MapReader& m) {
    LightSpec l;
    if (!m.Has("position"))
      m.Fail(YAML::Node(), m.Key("position"), "[x, y, z] in metres (required)", "nothing");
    const auto v = m.Numbers(m.Key("position"), m.Node("position"), 3);
    for (int k = 0; k < 3; ++k)
      m.Number(m.Key("position") + "[" + std::to_string(k) + "]", m.Node("position")[k],
               -kMaxBeaconM, kMaxBeaconM, "a coordinate within ±" + Num(kMaxBeaconM) + " m");
    l.position = Eigen::Vector3d(v[0], v[1], v[2]);
    l.color = m.Color("color", l.color);
    l.intensity = m.Double("intensity", l.intensity, 0, 1000, "a non-negative intensity");
    l.radius_m = m.Double("radius_m", l.radius_m, 1e-6, 100, "a positive radius in metres");
    l.flash_hz = m.Double("flash_hz", l.flash_hz, 0, 1000, "a rate in [0, 1000] Hz (0 = steady)");
    l.flash_s = m.Double("flash_s", l.flash_s, 0, 10, "a duration in [0, 10] s");
    l.phase_s = m.Double("phase_s", l.phase_s, 0, 1e6, "a time in [0, 1e6] s");
    o.lights.push_back(l);
  });
  list("beacon_faults", kMaxBeacons, [&](MapReader& m) {
    BeaconFault f;
    const int n = static_cast<int>(s->beacons.size());
    if (!m.Has("beacon"))
      m.Fail(YAML::Node(), m.Key("beacon"), "a beacon index (required)", "nothing");
    f.beacon = m.Int("beacon", 0, 0, n - 1,
                     ("a beacon index in [0, " + std::to_string(n - 1) + "]").c_str());
    const std::string mode = m.String("mode", "failed");
    if (mode != "failed" && mode != "flicker")
      m.Fail(m.Node("mode"), m.Key("mode"), "failed or flicker", "'" + ShownText(mode) + "'");
    f.failed = mode == "failed";
    f.flicker_hz = m.Double("flicker_hz", f.flicker_hz, 0, 1000, "a rate in [0, 1000] Hz");
    f.depth = m.Double("depth", f.depth, 0, 1, "a modulation depth in [0, 1]");
    if (m.Has("frames")) {
      YAML::Node w = m.Node("frames");
      const auto v = m.Numbers(m.Key("frames"), w, 2);
      const double most = static_cast<double>(kMaxMaxFrames);
      for (int k = 0; k < 2; ++k)
        m.Number(m.Key("frames") + "[" + std::to_string(k) + "]", w[k], 0, most,
                 "a frame index in [0, " + Num(most) + "]");
      if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || v[1] < v[0])
        m.Fail(w, m.Key("frames"), "[first, last], whole frame indices with first <= last",
               Shown(w));
      f.first_frame = static_cast<int>(v[0]);
      f.last_frame = static_cast<int>(v[1]);
    }
    o.beacon_faults.push_back(f);
  });
}

void ReadImpairments(MapReader& root, MapReader& r, Scene* s) {
  RenderOptions& o = s->render;
  o.frame_rate_hz =
      r.Double("frame_rate_hz", o.frame_rate_hz, 1e-3, 10000, "a frame rate in [0.001, 10000] Hz");
  o.jpeg_quality =
      r.Int("jpeg_quality", o.jpeg_quality, 0, 100, "0 (off) or a quality in [1, 100]");
  ReadOptics(root, r, o);
  ReadExposure(root, r, s);
  ReadLightsAndFaults(root, r, s);
}

void ReadRender(MapReader& root, const std::string& scene_dir, Scene* s) {
  RenderOptions& o = s->render;
  o.mesh = "../assets/tanker.glb";
  if (root.Has("render")) {
    MapReader r(root.file(), root.Node("render"), "render");
    o.mesh = r.String("mesh", o.mesh);
    if (r.Has("mesh")) s->locations["render.mesh"] = Location(r.file(), r.Node("mesh"));
    const std::string shading = r.String("shading", "lambert");
    if (shading != "lambert" && shading != "pbr")
      r.Fail(r.Node("shading"), r.Key("shading"), "lambert or pbr", "'" + ShownText(shading) + "'");
    o.shading = shading == "pbr" ? Shading::kPbr : Shading::kLambert;
    o.msaa_samples = r.Int("msaa_samples", o.msaa_samples, 0, 4, "0, 1, 2 or 4");
    if (r.Has("msaa_samples"))
      s->locations["render.msaa_samples"] = Location(r.file(), r.Node("msaa_samples"));
    if (o.msaa_samples == 3)
      r.Fail(r.Node("msaa_samples"), "render.msaa_samples", "0, 1, 2 or 4", "'3'");
    o.sun_azimuth_deg =
        r.Double("sun_azimuth_deg", o.sun_azimuth_deg, -360, 360, "degrees in [-360, 360]");
    o.sun_elevation_deg =
        r.Double("sun_elevation_deg", o.sun_elevation_deg, -90, 90, "degrees in [-90, 90]");
    o.sun_color = r.Color("sun_color", o.sun_color);
    o.ambient_color = r.Color("ambient_color", o.ambient_color);
    o.sky_zenith = r.Color("sky_zenith", o.sky_zenith);
    o.sky_horizon = r.Color("sky_horizon", o.sky_horizon);
    o.hull_color = r.Color("hull_color", o.hull_color);
    o.draw_beacons = r.Bool("draw_beacons", o.draw_beacons);
    if (r.Has("beacon")) {
      MapReader b(root.file(), r.Node("beacon"), "render.beacon");
      o.beacon.radius_m =
          b.Double("radius_m", o.beacon.radius_m, 1e-6, 100, "a positive radius in metres");
      o.beacon.intensity =
          b.Double("intensity", o.beacon.intensity, 0, 1000, "a non-negative intensity");
      o.beacon.color = b.Color("color", o.beacon.color);
      o.beacon.psf_sigma_px =
          b.Double("psf_sigma_px", o.beacon.psf_sigma_px, 0, 50, "a sigma in [0, 50] pixels");
      b.RejectUnknown();
    }
    if (r.Has("sensor")) {
      MapReader n(root.file(), r.Node("sensor"), "render.sensor");
      o.sensor.exposure = n.Double("exposure", o.sensor.exposure, 0, 1000, "a non-negative gain");
      o.sensor.gamma = n.Double("gamma", o.sensor.gamma, 0.05, 20, "a gamma in [0.05, 20]");
      o.sensor.noise_sigma =
          n.Double("noise_sigma", o.sensor.noise_sigma, 0, 255, "a sigma in [0, 255] DN");
      s->sensor_seed = n.Seed("seed", s->seed);
      n.RejectUnknown();
    }
    ReadImpairments(root, r, s);
    r.RejectUnknown();
  }
  fs::path m = o.mesh;
  if (m.is_relative()) m = fs::path(scene_dir) / m;
  o.mesh = m.lexically_normal().string();
}

// The estimator and detector sections are validated by their own modules' option setters; errors
// point at the offending key.
void ReadErrorModels(MapReader& root, Scene* s) {
  YAML::Node n = root.Node("error_models");
  if (!n.IsScalar()) root.Fail(n, "error_models", "a file path", Shown(n));
  fs::path p = n.Scalar();
  if (p.is_relative()) p = fs::path(root.file()).parent_path() / p;
  s->error_models_file = p.lexically_normal().string();
  const std::string at = Where(root.file(), n.Mark()) + ": error_models: ";
  std::string text, why;
  if (!ReadBounded(s->error_models_file, kMaxSceneFileBytes, &text, &why))
    throw SceneError(at + s->error_models_file + ": cannot open (" + why + ")");
  YAML::Node file;
  try {
    file = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(Where(s->error_models_file, e.mark) +
                     ": malformed YAML: " + ShownText(e.msg, 200));
  }
  MapReader models(s->error_models_file, file, "");
  const auto names = DetectorNames();
  std::set<std::string> keys;
  for (const auto& kv : ErrorModelParams(ErrorModel())) keys.insert(kv.first);
  for (const auto& kv : file) {
    const std::string name = kv.first.Scalar();
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw SceneError(Where(s->error_models_file, kv.first.Mark()) + ": " + ShownText(name) +
                       ": unknown detector");
    MapReader one(s->error_models_file, models.Node(name), name);
    s->error_models[name] = one.Params(keys);
    std::string err, bad_key;
    if (!CreateDetector(name, s->error_models[name], &err, &bad_key))
      throw SceneError(Where(s->error_models_file, one.MarkOf(bad_key)) + ": " + name + "." +
                       bad_key + ": " + err);
  }
}

void ReadParamSections(MapReader& root, Scene* s) {
  if (root.Has("error_models")) ReadErrorModels(root, s);
  if (root.Has("estimator")) {
    MapReader e(root.file(), root.Node("estimator"), "estimator");
    MvrpOptions o;
    const auto known = MvrpOptionValues(o);
    std::set<std::string> known_keys;
    for (const auto& kv : known) known_keys.insert(kv.first);
    s->estimator = e.Params(known_keys);
    for (const auto& [key, value] : s->estimator) {
      const std::string err = SetMvrpOption(&o, key, value);
      if (!err.empty())
        throw SceneError(Where(root.file(), e.MarkOf(key)) + ": estimator." + key + ": " +
                         (known.count(key) ? err : "unknown key (" + err + ")"));
    }
    if (const std::string err = o.Check(); !err.empty())
      throw SceneError(Where(root.file(), e.Mark()) + ": estimator: " + err);
  }
  if (root.Has("detectors")) {
    YAML::Node d = root.Node("detectors");
    MapReader dm(root.file(), d, "detectors");
    const auto names = DetectorNames();
    for (const auto& kv : d) {
      const std::string name = kv.first.Scalar();
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        std::string known;
        for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
        throw SceneError(Where(root.file(), kv.first.Mark()) + ": detectors." + name +
                         ": unknown detector (known: " + known + ")");
      }
      MapReader one(root.file(), dm.Node(name), "detectors." + name);
      std::set<std::string> known_keys;
      if (auto defaults = CreateDetector(name, {}, nullptr, nullptr))
        for (const auto& kv : defaults->Params()) known_keys.insert(kv.first);
      known_keys.insert("sigma_px");  // every detector's (vision/detector.h), as is its model
      for (const auto& kv : ErrorModelParams(ErrorModel())) known_keys.insert(kv.first);
      s->detectors[name] = one.Params(known_keys);
      std::string err, bad_key;
      if (!CreateDetector(name, DetectorParamsFor(*s, name), &err, &bad_key)) {
        const YAML::Mark m = bad_key.empty() ? kv.first.Mark() : one.MarkOf(bad_key);
        throw SceneError(Where(root.file(), m) + ": detectors." + name +
                         (bad_key.empty() ? "" : "." + bad_key) + ": " + err);
      }
    }
  }
}

}  // namespace

namespace {

// Fills *scene from a parsed scene file (path: for messages and relative paths); `file_alone` as
// for ReadTrajectory.
std::string ParseScene(const YAML::Node& root, const std::string& path, Scene* scene,
                       bool file_alone = false) {
  Scene s;
  s.path = path;
  try {
    MapReader r(path, root, "");
    const std::string dir = fs::path(path).parent_path().string();
    s.name = r.String("name", fs::path(path).stem().string());
    s.seed = r.Seed("seed", 1);
    s.sensor_seed = s.seed;
    s.prior.seed = s.seed;
    ReadCamera(r, dir.empty() ? "." : dir, &s);
    ReadBeacons(r, &s);
    ReadTrajectory(r, dir.empty() ? "." : dir, &s, file_alone);
    ReadPrior(r, &s);
    ReadAcquisition(r, &s);
    ReadRender(r, dir.empty() ? "." : dir, &s);
    ReadBoom(r, &s);
    ReadParamSections(r, &s);
    r.RejectUnknown();
    const std::string k = s.intrinsics.Check();
    if (!k.empty())
      return (s.intrinsics.distortion.IsZero() ? path : s.Locate("camera.k1")) + ": camera: " + k;
    const long long samples = static_cast<long long>(s.intrinsics.width) * s.intrinsics.height *
                              std::max(1, s.render.msaa_samples);
    if (samples > kMaxImageSamples)
      return s.Locate("camera.width") +
             ": expected width * height * max(1, msaa_samples) of at most " +
             std::to_string(kMaxImageSamples) + " samples (" +
             std::to_string(kMaxImageSamples * 20 >> 20) + " MiB of GL buffers), got " +
             std::to_string(s.intrinsics.width) + " * " + std::to_string(s.intrinsics.height) +
             " * " + std::to_string(std::max(1, s.render.msaa_samples)) + " = " +
             std::to_string(samples);
  } catch (const SceneError& e) {
    return e.what();
  } catch (const YAML::Exception& e) {
    return Where(path, e.mark) + ": " + e.msg;
  }
  *scene = std::move(s);
  return "";
}

// Sets KEY (dotted path into the YAML maps) to VALUE (parsed as YAML) in root. "" or the error.
std::string ApplyOverride(YAML::Node root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    return "--set " + assignment + ": expected KEY=VALUE, e.g. estimator.t1_px=3";
  const std::string key = assignment.substr(0, eq);
  if (key.back() == '.')
    return "--set " + assignment + ": empty component in the key '" + key + "'";
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) return "--set " + assignment + ": empty component in the key '" + key + "'";
    parts.push_back(part);
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    return "--set " + assignment + ": malformed YAML value: " + e.msg;
  }
  // Every map along the path is replaced by a copy before it is changed, so that a YAML alias
  // (&anchor / *alias) elsewhere in the file keeps its value.
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = node[parts[i]];
    if (child.IsDefined() && !child.IsNull() && !child.IsMap())
      return "--set " + assignment + ": '" + parts[i] + "' is not a section";
    YAML::Node copy =
        child.IsDefined() && !child.IsNull() ? YAML::Clone(child) : YAML::Node(YAML::NodeType::Map);
    node.remove(parts[i]);
    node[parts[i]] = copy;
    node.reset(copy);
  }
  node.remove(parts.back());
  node[parts.back()] = value;
  return "";
}

}  // namespace

namespace {

// Counts document starts (the parse events of yaml-cpp's parser, nothing built).
struct DocumentCounter : YAML::EventHandler {
  int documents = 0;
  YAML::Mark second;
  void OnDocumentStart(const YAML::Mark& m) override {
    if (++documents == 2) second = m;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// True (and where) when the text holds more than one YAML document. Two documents at most are
// parsed: YAML::LoadAll never returns on some malformed inputs (yaml-cpp 0.7; found by fuzz_scene).
bool SecondDocument(const std::string& text, YAML::Mark* at) {
  std::stringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  for (int i = 0; i < 2 && parser.HandleNextDocument(counter); ++i) {
  }
  if (counter.documents < 2) return false;
  *at = counter.second;
  return true;
}

}  // namespace

std::string LoadScene(const std::string& path, Scene* scene,
                      const std::vector<std::string>& overrides) {
  try {
    std::string text, why;
    if (!ReadBounded(path, kMaxSceneFileBytes, &text, &why))
      return path + ": cannot open scene file (" + why + ")";
    YAML::Node root;
    try {
      root = YAML::Load(text);
      YAML::Mark second;
      if (SecondDocument(text, &second))
        return Where(path, second) +
               ": a second YAML document (after ---): a scene file holds exactly one";
    } catch (const YAML::ParserException& e) {
      return Where(path, e.mark) + ": malformed YAML: " + ShownText(e.msg, 200);
    }
    if (!root.IsDefined() || root.IsNull()) return path + ": empty scene file";
    if (!overrides.empty()) {
      // The file must be valid on its own; then an error is the overrides'.
      Scene base;
      if (std::string e = ParseScene(root, path, &base, /*file_alone=*/true); !e.empty()) return e;
      for (const auto& o : overrides)
        if (std::string e = ApplyOverride(root, o); !e.empty()) return e;
      Scene out;
      std::string e = ParseScene(root, path, &out);
      if (!e.empty()) {
        // "FILE:L:C: key: ..." -> "--set: key: ..." (the position is in the override, not the file)
        const std::string prefix = path + ":";
        if (e.rfind(prefix, 0) == 0) {
          size_t i = prefix.size();
          while (i < e.size() && (std::isdigit(static_cast<unsigned char>(e[i])) || e[i] == ':'))
            ++i;
          e = e.substr(i);
          while (!e.empty() && e[0] == ' ') e.erase(0, 1);
        }
        return "--set: " + e;
      }
      for (const auto& o : overrides) out.locations[o.substr(0, o.find('='))] = "--set";
      *scene = std::move(out);
      return "";
    }
    return ParseScene(root, path, scene);
  } catch (const YAML::Exception& e) {
    return Where(path, e.mark) + ": " + e.msg;
  }
}

std::string DefaultScenePath() {
#ifdef MVRP_SOURCE_DIR
  const fs::path src = fs::path(MVRP_SOURCE_DIR) / "scenes" / "paper.yaml";
  std::error_code ec;
  if (fs::exists(src, ec)) return src.string();
#endif
  return "scenes/paper.yaml";
}

namespace {
std::string Vec(const Eigen::Vector3d& v) {
  return "[" + Num(v[0]) + ", " + Num(v[1]) + ", " + Num(v[2]) + "]";
}
std::string Quote(const std::string& s) { return JsonString(s); }
std::string Params(const ParamMap& p) {
  std::string o = "{";
  for (auto it = p.begin(); it != p.end(); ++it)
    o += (it == p.begin() ? "" : ", ") + Quote(it->first) + ": " + Num(it->second);
  return o + "}";
}
}  // namespace

const char* ToString(PriorSource s) {
  return s == PriorSource::kTruthNoise ? "truth_noise" : "none";
}

MvrpOptions EstimatorOptions(const Scene& scene) {
  MvrpOptions o;
  for (const auto& [key, value] : scene.estimator)
    SetMvrpOption(&o, key, value);  // validated on load
  return o;
}

ParamMap DetectorParamsFor(const Scene& scene, const std::string& detector) {
  ParamMap p;
  if (const auto file = scene.error_models.find(detector); file != scene.error_models.end())
    p = file->second;
  const auto plus = detector.find('+');
  if (plus != std::string::npos) {
    const auto base = scene.detectors.find(detector.substr(0, plus));
    if (base != scene.detectors.end())
      for (const auto& [k, v] : base->second) {
        // A stage has an error model of its own; +fit's points carry their fit's covariance,
        // which the base's sigma_px (its corners' noise) does not override.
        if (k.rfind("model_", 0) == 0) continue;
        if (k == "sigma_px" && detector.compare(plus, std::string::npos, "+fit") == 0) continue;
        p[k] = v;
      }
  }
  const auto own = scene.detectors.find(detector);
  if (own != scene.detectors.end())
    for (const auto& [k, v] : own->second) p[k] = v;
  return p;
}

std::string Scene::Locate(const std::string& key) const {
  const auto it = locations.find(key);
  return (it != locations.end() ? it->second : path) + ": " + key;
}

namespace {

// "camera": {...} (without its closing brace).
void AppendCameraJson(const Scene& s, std::ostringstream& j) {
  const Intrinsics& k = s.intrinsics;
  j << "  \"camera\": {\"width\": " << k.width << ", \"height\": " << k.height
    << ", \"fx\": " << Num(k.fx) << ", \"fy\": " << Num(k.fy) << ", \"cx\": " << Num(k.cx)
    << ", \"cy\": " << Num(k.cy) << ", \"pitch_deg\": " << Num(s.pitch_deg);
  if (s.hfov_deg > 0) j << ", \"hfov_deg\": " << Num(s.hfov_deg);
  const Distortion& d = k.distortion;
  if (!d.IsZero())
    j << ", \"k1\": " << Num(d.k1) << ", \"k2\": " << Num(d.k2) << ", \"p1\": " << Num(d.p1)
      << ", \"p2\": " << Num(d.p2) << ", \"k3\": " << Num(d.k3);
  if (!s.calibration.empty()) j << ", \"calibration\": " << Quote(s.calibration);
}

// "beacons", "trajectory" and "prior".
void AppendBeaconsTrajectoryPriorJson(const Scene& s, std::ostringstream& j) {
  j << "},\n  \"beacons\": [";
  for (size_t i = 0; i < s.beacons.size(); ++i) j << (i ? ", " : "") << Vec(s.beacons[i]);
  j << "],\n  \"trajectory\": [\n";
  for (size_t i = 0; i < s.trajectory.size(); ++i) {
    const auto v = s.trajectory[i].Vector();
    j << "    [";
    for (int c = 0; c < 6; ++c) j << (c ? ", " : "") << Num(v[c]);
    j << "]" << (i + 1 < s.trajectory.size() ? ",\n" : "\n");
  }
  j << "  ],\n  \"prior\": {\"sigma\": [";
  for (int c = 0; c < 6; ++c) j << (c ? ", " : "") << Num(s.prior.sigma[c]);
  j << "], \"seed\": " << s.prior.seed << ", \"source\": " << Quote(ToString(s.prior.source))
    << "},\n  \"acquisition\": {\"method\": " << Quote(ToString(s.acquisition.method));
  for (const auto& [k, v] : AcquisitionOptionValues(s.acquisition))
    j << ", " << Quote(k) << ": " << Num(v);
  j << "},\n";
}

// "estimator" and every registered detector's resolved parameters.
void AppendEstimatorDetectorsJson(const Scene& s, std::ostringstream& j) {
  j << "  \"estimator\": " << Params(MvrpOptionValues(EstimatorOptions(s)))
    << ",\n  \"detectors\": {";
  bool first = true;
  for (const auto& name : DetectorNames()) {
    auto d = CreateDetector(name, DetectorParamsFor(s, name), nullptr, nullptr);
    if (!d) continue;
    DetectorParams p = d->Params();
    p["sigma_px"] = d->nominal_sigma_px();  // every detector's (vision/detector.h)
    for (const auto& [k, v] : ErrorModelParams(d->error_model())) p[k] = v;
    j << (first ? "\n    " : ",\n    ") << Quote(name) << ": " << Params(p);
    first = false;
  }
  j << "\n  ";
}

// "render": {...: the mesh, shading, sun, sky, beacons and sensor.
void AppendRenderJson(const Scene& s, std::ostringstream& j) {
  const RenderOptions& r = s.render;
  j << "},\n  \"render\": {\"mesh\": " << Quote(r.mesh)
    << ", \"shading\": " << (r.shading == Shading::kPbr ? "\"pbr\"" : "\"lambert\"")
    << ", \"msaa_samples\": " << r.msaa_samples
    << ", \"sun_azimuth_deg\": " << Num(r.sun_azimuth_deg)
    << ", \"sun_elevation_deg\": " << Num(r.sun_elevation_deg)
    << ", \"sun_color\": " << Vec(r.sun_color) << ", \"ambient_color\": " << Vec(r.ambient_color)
    << ", \"sky_zenith\": " << Vec(r.sky_zenith) << ", \"sky_horizon\": " << Vec(r.sky_horizon)
    << ", \"hull_color\": " << Vec(r.hull_color)
    << ", \"draw_beacons\": " << (r.draw_beacons ? "true" : "false")
    << ", \"beacon\": {\"radius_m\": " << Num(r.beacon.radius_m)
    << ", \"intensity\": " << Num(r.beacon.intensity) << ", \"color\": " << Vec(r.beacon.color)
    << ", \"psf_sigma_px\": " << Num(r.beacon.psf_sigma_px) << "}"
    << ", \"sensor\": {\"exposure\": " << Num(r.sensor.exposure)
    << ", \"gamma\": " << Num(r.sensor.gamma) << ", \"noise_sigma\": " << Num(r.sensor.noise_sigma)
    << ", \"seed\": " << s.sensor_seed << "}";
}

// The rest of "render": frame rate, JPEG, haze ... the lights and beacon faults.
void AppendImpairmentsJson(const Scene& s, std::ostringstream& j) {
  const RenderOptions& r = s.render;
  j << ", \"frame_rate_hz\": " << Num(r.frame_rate_hz) << ", \"jpeg_quality\": " << r.jpeg_quality
    << ", \"haze\": {\"visibility_m\": " << Num(r.haze.visibility_m)
    << ", \"color\": " << Vec(r.haze.color) << "}, \"glare\": {\"veil\": " << Num(r.glare.veil)
    << ", \"halo_deg\": " << Num(r.glare.halo_deg)
    << ", \"sun_radiance\": " << Num(r.glare.sun_radiance) << ", \"flare\": " << Num(r.glare.flare)
    << "}, \"vignetting\": {\"strength\": " << Num(r.vignetting.strength)
    << "}, \"bloom\": {\"full_well\": " << Num(r.bloom.full_well)
    << ", \"spill\": " << Num(r.bloom.spill) << ", \"sigma_px\": " << Num(r.bloom.sigma_px)
    << ", \"streak_px\": " << Num(r.bloom.streak_px)
    << "}, \"auto_exposure\": {\"enabled\": " << (r.auto_exposure.enabled ? "true" : "false")
    << ", \"target\": " << Num(r.auto_exposure.target)
    << ", \"time_constant_s\": " << Num(r.auto_exposure.time_constant_s)
    << ", \"min_gain\": " << Num(r.auto_exposure.min_gain)
    << ", \"max_gain\": " << Num(r.auto_exposure.max_gain)
    << "}, \"motion_blur\": {\"exposure_s\": " << Num(r.motion_blur.exposure_s)
    << ", \"samples\": " << r.motion_blur.samples
    << ", \"hull\": " << (r.motion_blur.hull ? "true" : "false")
    << "}, \"rolling_shutter\": {\"readout_s\": " << Num(r.rolling_shutter.readout_s)
    << ", \"bands\": " << r.rolling_shutter.bands << "}, \"lights\": [";
  for (size_t i = 0; i < r.lights.size(); ++i) {
    const LightSpec& l = r.lights[i];
    j << (i ? ", " : "") << "{\"position\": " << Vec(l.position) << ", \"color\": " << Vec(l.color)
      << ", \"intensity\": " << Num(l.intensity) << ", \"radius_m\": " << Num(l.radius_m)
      << ", \"flash_hz\": " << Num(l.flash_hz) << ", \"flash_s\": " << Num(l.flash_s)
      << ", \"phase_s\": " << Num(l.phase_s) << "}";
  }
  j << "], \"beacon_faults\": [";
  for (size_t i = 0; i < r.beacon_faults.size(); ++i) {
    const BeaconFault& f = r.beacon_faults[i];
    j << (i ? ", " : "") << "{\"beacon\": " << f.beacon << ", \"mode\": \""
      << (f.failed ? "failed" : "flicker") << "\", \"flicker_hz\": " << Num(f.flicker_hz)
      << ", \"depth\": " << Num(f.depth);
    if (f.first_frame != 0 || f.last_frame != BeaconFault().last_frame)
      j << ", \"frames\": [" << f.first_frame << ", " << f.last_frame << "]";
    j << "}";
  }
}

// "boom", and the closing brace of the whole.
void AppendBoomJson(const Scene& s, std::ostringstream& j) {
  j << "]},\n  \"boom\": {\"enabled\": " << (s.boom.enabled ? "true" : "false")
    << ", \"follow\": " << (s.boom.follow ? "true" : "false")
    << ", \"receptacle\": " << Vec(s.boom.receptacle_uav) << ", \"from\": ["
    << Num(s.boom.from.pitch_deg) << ", " << Num(s.boom.from.roll_deg) << ", "
    << Num(s.boom.from.extension_m) << "], \"to\": [" << Num(s.boom.to.pitch_deg) << ", "
    << Num(s.boom.to.roll_deg) << ", " << Num(s.boom.to.extension_m)
    << "], \"min_pitch_deg\": " << Num(s.boom.min_pitch_deg)
    << ", \"max_pitch_deg\": " << Num(s.boom.max_pitch_deg)
    << ", \"max_roll_deg\": " << Num(s.boom.max_roll_deg)
    << ", \"max_extension_m\": " << Num(s.boom.max_extension_m) << "}\n}\n";
}

}  // namespace

std::string SceneToJson(const Scene& s) {
  std::ostringstream j;
  j << "{\n  \"name\": " << Quote(s.name) << ",\n  \"path\": " << Quote(s.path)
    << ",\n  \"seed\": " << s.seed << ",\n  \"max_frames\": " << s.max_frames << ",\n";
  AppendCameraJson(s, j);
  AppendBeaconsTrajectoryPriorJson(s, j);
  AppendEstimatorDetectorsJson(s, j);
  AppendRenderJson(s, j);
  AppendImpairmentsJson(s, j);
  AppendBoomJson(s, j);
  return j.str();
}

}  // namespace mvrp
