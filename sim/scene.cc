#include "sim/scene.h"

#include <yaml-cpp/yaml.h>

#include "estimator/mvrp.h"
#include "vision/detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a map";
}

// Reads one YAML map, remembering which keys were used so that unknown ones are rejected.
class MapReader {
 public:
  MapReader(const std::string& file, const YAML::Node& node, const std::string& path)
      : file_(file), node_(node), path_(path) {
    if (!node.IsMap()) Fail(node, path.empty() ? "the file" : path, "a map", Shown(node));
    std::set<std::string> seen;
    for (const auto& kv : node_)
      if (!seen.insert(kv.first.Scalar()).second)
        throw SceneError(Where(file_, kv.first.Mark()) + ": " + Key(kv.first.Scalar()) +
                         ": duplicate key (each key may appear once)");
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
    if (n.IsScalar()) {
      try {
        const double v = n.as<double>();
        if (std::isfinite(v)) return v;
      } catch (const YAML::Exception&) {
      }
    }
    Fail(n, key, "a number", Shown(n));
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
  int Int(const std::string& key, int def, int lo, int hi, const char* range) {
    if (!Has(key)) return def;
    YAML::Node n = Node(key);
    const double v = Number(Key(key), n);
    if (v != std::floor(v) || v < lo || v > hi) Fail(n, Key(key), range, Shown(n));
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
    for (double c : v)
      if (c < 0) Fail(n, Key(key), "non-negative colour components", Shown(n[0]));
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  // Every key of the map as a number (for sections whose keys another module validates).
  // Booleans (exactly true or false) count as 1/0; the owning module checks the range.
  ParamMap Params() {
    ParamMap p;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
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
        throw SceneError(Where(file_, kv.first.Mark()) + ": " + Key(key) + ": unknown key");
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

Pose PoseFrom(const MapReader& r, const std::string& key, const YAML::Node& n) {
  const auto v = r.Numbers(key, n, 6);
  return Pose{v[0], v[1], v[2], v[3], v[4], v[5]};
}

void ReadCamera(MapReader& root, Scene* s) {
  if (!root.Has("camera"))
    root.Fail(YAML::Node(), "camera", "a camera section (required)", "nothing");
  MapReader c(root.file(), root.Node("camera"), "camera");
  const int w = c.Int("width", 0, 1, 1 << 16, "a positive integer");
  const int h = c.Int("height", 0, 1, 1 << 16, "a positive integer");
  if (!c.Has("width"))
    c.Fail(YAML::Node(), "camera.width", "a positive integer (required)", "nothing");
  if (!c.Has("height"))
    c.Fail(YAML::Node(), "camera.height", "a positive integer (required)", "nothing");
  s->pitch_deg = c.Double("pitch_deg", 38.0, -90, 90, "a pitch in [-90, 90] degrees");
  const bool has_fov = c.Has("hfov_deg"), has_f = c.Has("fx") || c.Has("fy");
  if (has_fov == has_f)
    c.Fail(c.Node(has_fov ? "fx" : "hfov_deg"), "camera",
           "either hfov_deg or fx and fy (exactly one of the two)", has_fov ? "both" : "neither");
  if (has_fov) {
    s->hfov_deg = c.Double("hfov_deg", 0, 1e-6, 179.999999, "a field of view in (0, 180) degrees");
    if (s->hfov_deg >= 180 || s->hfov_deg <= 0)
      c.Fail(c.Node("hfov_deg"), "camera.hfov_deg", "a field of view in (0, 180) degrees",
             Shown(c.Node("hfov_deg")));
    s->intrinsics = Intrinsics::FromHorizontalFov(w, h, s->hfov_deg);
  } else {
    s->intrinsics.width = w;
    s->intrinsics.height = h;
    s->intrinsics.fx = c.RequireDouble("fx", 1e-9, INFINITY, "a positive focal length in pixels");
    s->intrinsics.fy = c.RequireDouble("fy", 1e-9, INFINITY, "a positive focal length in pixels");
  }
  s->intrinsics.cx = c.Double("cx", 0.5 * w);
  s->intrinsics.cy = c.Double("cy", 0.5 * h);
  c.RejectUnknown();
}

void ReadBeacons(MapReader& root, Scene* s) {
  if (!root.Has("beacons"))
    root.Fail(YAML::Node(), "beacons", "a list of [x, y, z] (required)", "nothing");
  YAML::Node b = root.Node("beacons");
  if (!b.IsSequence() || b.size() < 3)
    root.Fail(b, "beacons", "a list of at least 3 beacons [x, y, z]",
              b.IsSequence() ? std::to_string(b.size()) : Shown(b));
  for (size_t i = 0; i < b.size(); ++i) {
    const auto v = root.Numbers("beacons[" + std::to_string(i) + "]", b[i], 3);
    s->beacons.emplace_back(v[0], v[1], v[2]);
  }
}

// One segment from -> to in equal steps; every non-zero step component must land exactly on `to`
// after the same whole number of steps.
void ReadSegment(const MapReader& r, const std::string& key, const YAML::Node& seg, Scene* s) {
  MapReader m(r.file(), seg, key);
  if (!m.Has("from") || !m.Has("to") || !m.Has("step"))
    m.Fail(seg, key, "a segment with from, to and step (each [x, y, z, psi, theta, phi])",
           "a map without " + std::string(!m.Has("from") ? "from"
                                          : !m.Has("to") ? "to"
                                                         : "step"));
  const Pose from = PoseFrom(m, key + ".from", m.Node("from"));
  const Pose to = PoseFrom(m, key + ".to", m.Node("to"));
  YAML::Node step_node = m.Node("step");
  const auto st = PoseFrom(m, key + ".step", step_node).Vector();
  m.RejectUnknown();
  const auto a = from.Vector(), b = to.Vector();
  long n = -1;
  for (int i = 0; i < 6; ++i) {
    const double d = b[i] - a[i];
    if (st[i] == 0) {
      if (std::abs(d) > 1e-9)
        m.Fail(step_node, key + ".step",
               "a step that reaches `to` (component " + std::to_string(i) + " is 0 but from != to)",
               Shown(step_node[i]));
      continue;
    }
    const double k = d / st[i];
    const long kr = std::lround(k);
    if (k < -1e-9 || std::abs(k - kr) > 1e-6)
      m.Fail(step_node, key + ".step", "a step that reaches `to` in a whole number of steps",
             "component " + std::to_string(i) + " giving " + std::to_string(k) + " steps");
    if (n >= 0 && kr != n)
      m.Fail(step_node, key + ".step", "the same number of steps in every component",
             std::to_string(n) + " and " + std::to_string(kr));
    n = kr;
  }
  if (n < 0) n = 0;
  if (n > 1000000) m.Fail(step_node, key + ".step", "at most 1e6 steps", std::to_string(n));
  for (long k = 0; k <= n; ++k) {
    const Eigen::Matrix<double, 6, 1> v = a + st * static_cast<double>(k);
    const Pose p = Pose::FromVector(k == n ? b : v);
    if (k == 0 && !s->trajectory.empty() &&
        (s->trajectory.back().Vector() - p.Vector()).norm() < 1e-9)
      continue;  // a segment starting where the last one ended
    s->trajectory.push_back(p);
  }
}

void ReadCsvTrajectory(const MapReader& r, const YAML::Node& node, const std::string& scene_dir,
                       Scene* s) {
  if (!node.IsScalar()) r.Fail(node, "trajectory.csv", "a file path", Shown(node));
  fs::path p = node.Scalar();
  if (p.is_relative()) p = fs::path(scene_dir) / p;
  std::ifstream in(p);
  if (!in)
    r.Fail(node, "trajectory.csv", "a readable CSV file", "'" + p.string() + "' (cannot open)");
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    size_t column = 1;  // 1-based character column of the current cell
    std::string bad;    // what is wrong, with its column
    while (std::getline(ss, cell, ',')) {
      try {
        size_t used = 0;
        const double x = std::stod(cell, &used);
        if (cell.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(x)) throw 0;
        v.push_back(x);
      } catch (...) {
        if (bad.empty())
          bad = ":" + std::to_string(column) + ": trajectory.csv: expected a finite number, got '" +
                cell + "'";
      }
      column += cell.size() + 1;
    }
    if (!bad.empty() || v.size() != 6) {
      if (lineno == 1 && s->trajectory.empty() && line.find('x') != std::string::npos)
        continue;  // header
      throw SceneError(p.string() + ":" + std::to_string(lineno) +
                       (bad.empty()
                            ? ": trajectory.csv: expected 6 numbers x,y,z,psi,theta,phi, got " +
                                  std::to_string(v.size()) + " in '" + line + "'"
                            : bad));
    }
    s->trajectory.push_back(Pose{v[0], v[1], v[2], v[3], v[4], v[5]});
  }
  if (s->trajectory.empty())
    r.Fail(node, "trajectory.csv", "a CSV file with at least one pose",
           "'" + p.string() + "' (empty)");
}

void ReadTrajectory(MapReader& root, const std::string& scene_dir, Scene* s) {
  if (!root.Has("trajectory"))
    root.Fail(YAML::Node(), "trajectory", "a trajectory (segments, poses or csv; required)",
              "nothing");
  MapReader t(root.file(), root.Node("trajectory"), "trajectory");
  const int kinds = t.Has("segments") + t.Has("poses") + t.Has("csv");
  if (kinds != 1)
    t.Fail(YAML::Node(), "trajectory", "exactly one of segments, poses or csv",
           std::to_string(kinds) + " of them");
  if (t.Has("segments")) {
    YAML::Node segs = t.Node("segments");
    if (!segs.IsSequence() || segs.size() == 0)
      t.Fail(segs, "trajectory.segments", "a non-empty list of segments", Shown(segs));
    for (size_t i = 0; i < segs.size(); ++i)
      ReadSegment(t, "trajectory.segments[" + std::to_string(i) + "]", segs[i], s);
  } else if (t.Has("poses")) {
    YAML::Node poses = t.Node("poses");
    if (!poses.IsSequence() || poses.size() == 0)
      t.Fail(poses, "trajectory.poses", "a non-empty list of [x, y, z, psi, theta, phi]",
             Shown(poses));
    for (size_t i = 0; i < poses.size(); ++i)
      s->trajectory.push_back(PoseFrom(t, "trajectory.poses[" + std::to_string(i) + "]", poses[i]));
  } else {
    ReadCsvTrajectory(t, t.Node("csv"), scene_dir, s);
  }
  t.RejectUnknown();
}

void ReadPrior(MapReader& root, Scene* s) {
  if (!root.Has("prior")) return;
  MapReader p(root.file(), root.Node("prior"), "prior");
  if (p.Has("sigma")) {
    YAML::Node n = p.Node("sigma");
    const auto v = p.Numbers("prior.sigma", n, 6);
    for (int i = 0; i < 6; ++i) {
      if (v[i] < 0) p.Fail(n[i], "prior.sigma", "non-negative standard deviations", Shown(n[i]));
      s->prior.sigma[i] = v[i];
    }
  }
  s->prior.seed = p.Seed("seed", s->seed);
  p.RejectUnknown();
}

void ReadRender(MapReader& root, const std::string& scene_dir, Scene* s) {
  RenderOptions& o = s->render;
  o.mesh = "../assets/tanker.glb";
  if (root.Has("render")) {
    MapReader r(root.file(), root.Node("render"), "render");
    o.mesh = r.String("mesh", o.mesh);
    o.msaa_samples = r.Int("msaa_samples", o.msaa_samples, 0, 4, "0, 1, 2 or 4");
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
    r.RejectUnknown();
  }
  fs::path m = o.mesh;
  if (m.is_relative()) m = fs::path(scene_dir) / m;
  o.mesh = m.lexically_normal().string();
}

// The estimator and detector sections are validated by their own modules' option setters; errors
// point at the offending key.
void ReadParamSections(MapReader& root, Scene* s) {
  if (root.Has("estimator")) {
    MapReader e(root.file(), root.Node("estimator"), "estimator");
    s->estimator = e.Params();
    MvrpOptions o;
    const auto known = MvrpOptionValues(o);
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
      s->detectors[name] = one.Params();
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

// Fills *scene from a parsed scene file (path: for messages and relative paths).
std::string ParseScene(const YAML::Node& root, const std::string& path, Scene* scene) {
  Scene s;
  s.path = path;
  try {
    MapReader r(path, root, "");
    const std::string dir = fs::path(path).parent_path().string();
    s.name = r.String("name", fs::path(path).stem().string());
    s.seed = r.Seed("seed", 1);
    s.sensor_seed = s.seed;
    s.prior.seed = s.seed;
    ReadCamera(r, &s);
    ReadBeacons(r, &s);
    ReadTrajectory(r, dir.empty() ? "." : dir, &s);
    ReadPrior(r, &s);
    ReadRender(r, dir.empty() ? "." : dir, &s);
    ReadParamSections(r, &s);
    r.RejectUnknown();
    const std::string k = s.intrinsics.Check();
    if (!k.empty()) return path + ": camera: " + k;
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

std::string LoadScene(const std::string& path, Scene* scene,
                      const std::vector<std::string>& overrides) {
  try {
    std::error_code ec;
    const auto st = fs::status(path, ec);
    if (fs::is_directory(st)) return path + ": cannot open scene file (it is a directory)";
    if (ec || !fs::is_regular_file(st))
      return path + ": cannot open scene file (" +
             (ec ? ec.message() : std::string("no such file")) + ")";
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::ParserException& e) {
      return Where(path, e.mark) + ": malformed YAML: " + e.msg;
    } catch (const YAML::BadFile&) {
      return path + ": cannot open scene file";
    }
    if (!root.IsDefined() || root.IsNull()) return path + ": empty scene file";
    if (!overrides.empty()) {
      // The file must be valid on its own; then an error is the overrides'.
      Scene base;
      if (std::string e = LoadScene(path, &base); !e.empty()) return e;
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
std::string Num(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}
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

MvrpOptions EstimatorOptions(const Scene& scene) {
  MvrpOptions o;
  for (const auto& [key, value] : scene.estimator)
    SetMvrpOption(&o, key, value);  // validated on load
  return o;
}

ParamMap DetectorParamsFor(const Scene& scene, const std::string& detector) {
  ParamMap p;
  const auto plus = detector.find('+');
  if (plus != std::string::npos) {
    const auto base = scene.detectors.find(detector.substr(0, plus));
    if (base != scene.detectors.end()) p = base->second;
  }
  const auto own = scene.detectors.find(detector);
  if (own != scene.detectors.end())
    for (const auto& [k, v] : own->second) p[k] = v;
  return p;
}

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += static_cast<char>(c);
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  return o + "\"";
}

std::string SceneToJson(const Scene& s) {
  std::ostringstream j;
  const Intrinsics& k = s.intrinsics;
  j << "{\n  \"name\": " << Quote(s.name) << ",\n  \"path\": " << Quote(s.path)
    << ",\n  \"seed\": " << s.seed << ",\n";
  j << "  \"camera\": {\"width\": " << k.width << ", \"height\": " << k.height
    << ", \"fx\": " << Num(k.fx) << ", \"fy\": " << Num(k.fy) << ", \"cx\": " << Num(k.cx)
    << ", \"cy\": " << Num(k.cy) << ", \"pitch_deg\": " << Num(s.pitch_deg);
  if (s.hfov_deg > 0) j << ", \"hfov_deg\": " << Num(s.hfov_deg);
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
  j << "], \"seed\": " << s.prior.seed << "},\n";
  j << "  \"estimator\": " << Params(MvrpOptionValues(EstimatorOptions(s)))
    << ",\n  \"detectors\": {";
  bool first = true;
  for (const auto& name : DetectorNames()) {
    auto d = CreateDetector(name, DetectorParamsFor(s, name), nullptr, nullptr);
    if (!d) continue;
    DetectorParams p = d->Params();
    p["sigma_px"] = d->nominal_sigma_px();  // every detector's (vision/detector.h)
    j << (first ? "\n    " : ",\n    ") << Quote(name) << ": " << Params(p);
    first = false;
  }
  j << "\n  ";
  const RenderOptions& r = s.render;
  j << "},\n  \"render\": {\"mesh\": " << Quote(r.mesh) << ", \"msaa_samples\": " << r.msaa_samples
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
    << ", \"seed\": " << s.sensor_seed << "}}\n}\n";
  return j.str();
}

}  // namespace mvrp
