// `import mvrp`: the harness from Python, a thin layer over the same library calls as the CLI
// (sim/scene.h, sim/pipeline/frame_source.h, sim/pipeline/detector_chain.h, vision/detector.h,
// estimator/mvrp.h), never a second implementation.
//
//   scene = mvrp.load_scene(path="", overrides=[])   # sim/scene.h LoadScene; ValueError on error
//   image, truth = mvrp.render(scene, frame)         # HxWx3 uint8 RGB, dict of beacon truth
//   for f in mvrp.frames(scene, frames=None, v_channel=True):  # the scene's RenderedSource:
//       f["frame"], f["time_s"], f["image"], f["v"], f["truth"]  # (frames: list, "A:B[:S]", None)
//   v = mvrp.v_channel(image)                        # HxW uint8, V = max(R, G, B)
//   points = mvrp.detect(name, v, options={})        # Nx2 float64 pixels, strongest first
//   r = mvrp.estimate(scene, points, initial)        # dict: pose, status, counts, pairs
//   chain = mvrp.Chain(scene, detector, prior=None)  # DetectorChain from a prior (default
//   r = chain.step(f)                                #   scene.prior(0)): a frames() dict -> the
//                                                    #   dict estimate returns, chained on, with
//                                                    #   acquisition and acq_hypotheses
// Under prior.source none scene.prior() is None and the chain acquires (estimator/acquisition.h);
// its pose is None until it has one.
//
// render and frames pull the scene's frames from a RenderedSource (sim/pipeline/frame_source.h),
// as the sweep and the CLI do; a scene's sources share one renderer (one GL context).
// Arrays: images come out of render and frames without a further copy (the array views a cv::Mat
// it owns: the RGB is cloned from the source's reused buffer); images go into detect and
// Chain.step without a copy when they are C-contiguous uint8 (else they are converted); points are
// copied (the estimator takes a std::vector). Poses are 6-vectors (x, y, z, psi, theta, phi) in
// metres and degrees, the tanker in the UAV frame (estimator/imaging_model.h).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <opencv2/core.hpp>

#include "estimator/mvrp.h"
#include "render/gl_context.h"
#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/frame_source.h"
#include "sim/pipeline/sweep.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_renderer.h"
#include "sim/scene/truth.h"
#include "vision/detector.h"
#include "vision/v_channel.h"

namespace py = pybind11;

namespace mvrp {
namespace {

// A loaded scene and, once render() or frames() is called, its renderer (the GL context lives
// with it; render/ makes no context current per call, so a scene keeps one) and the source of all
// its frames that render() seeks in. frames() iterates its own source over the same renderer.
struct PyScene {
  Scene scene;
  std::unique_ptr<SceneRenderer> renderer;
  std::unique_ptr<RenderedSource> source;  // declared after the renderer: destroyed before it

  PyScene() = default;
  PyScene(const PyScene&) = delete;
  PyScene& operator=(const PyScene&) = delete;
  // In a process forked after the renderer started, its GL context cannot be destroyed (that
  // waits for threads the fork did not copy): it is left to the process's exit.
  ~PyScene() {
    if (!OsMesaForkError().empty()) {
      source.release();
      renderer.release();
    }
  }

  SceneRenderer* Renderer() {
    if (!renderer) {
      std::string err;
      renderer = SceneRenderer::Create(scene, &err);
      if (!renderer) throw std::runtime_error(err);
    }
    return renderer.get();
  }
  RenderedSource* Source() {
    if (!source) {
      RenderedSourceOptions options;  // all frames, as `mvrp render --frame K` draws them
      options.v_channel = options.crb = false;
      source = std::make_unique<RenderedSource>(scene, Renderer(), options);
    }
    return source.get();
  }
};

py::array_t<double> Vector6(const Pose& p) {
  py::array_t<double> a(6);
  const auto v = p.Vector();
  for (int i = 0; i < 6; ++i) a.mutable_at(i) = v[i];
  return a;
}

Pose PoseFrom(py::array_t<double, py::array::c_style | py::array::forcecast> a) {
  if (a.size() != 6)
    throw py::value_error("expected a pose of 6 values (x, y, z, psi, theta, phi), got " +
                          std::to_string(a.size()));
  Eigen::Matrix<double, 6, 1> v;
  for (int i = 0; i < 6; ++i) v[i] = a.data()[i];
  return Pose::FromVector(v);
}

// A numpy view of a cv::Mat (8-bit, 1 or 3 channels) that keeps the Mat's buffer alive.
py::array View(const cv::Mat& m) {
  auto* keep = new cv::Mat(m);  // shares the buffer (reference counted), no copy
  py::capsule owner(keep, [](void* p) { delete static_cast<cv::Mat*>(p); });
  std::vector<py::ssize_t> shape = {m.rows, m.cols},
                           strides = {static_cast<py::ssize_t>(m.step[0]),
                                      static_cast<py::ssize_t>(m.elemSize())};
  if (m.channels() > 1) {
    shape.push_back(m.channels());
    strides.push_back(static_cast<py::ssize_t>(m.elemSize1()));
  }
  return py::array(py::dtype::of<std::uint8_t>(), shape, strides, keep->data, owner);
}

// A cv::Mat header over a C-contiguous uint8 array (HxW or HxWx3), no copy.
cv::Mat MatOf(const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() == 2)
    return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_8UC1,
                   const_cast<std::uint8_t*>(a.data()));
  if (a.ndim() == 3 && a.shape(2) == 3)
    return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_8UC3,
                   const_cast<std::uint8_t*>(a.data()));
  throw py::value_error("expected an HxW or HxWx3 uint8 image");
}

std::shared_ptr<PyScene> LoadSceneForPython(const std::string& path,
                                            const std::vector<std::string>& overrides) {
  auto s = std::make_shared<PyScene>();
  const std::string err = LoadScene(path.empty() ? DefaultScenePath() : path, &s->scene, overrides);
  if (!err.empty()) throw py::value_error(err);
  return s;
}

void CheckFrame(const Scene& scene, int frame) {
  const int n = static_cast<int>(scene.trajectory.size());
  if (frame < 0 || frame >= n)
    throw py::index_error("frame " + std::to_string(frame) + ": the scene has frames 0.." +
                          std::to_string(n - 1));
}

// The truth dict of render() and frames(): frame, pose, and per beacon uv, depth, in_view, visible.
py::dict TruthDict(int frame, const Pose& pose, const std::vector<BeaconTruth>& truth) {
  const py::ssize_t nb = static_cast<py::ssize_t>(truth.size());
  py::array_t<double> uv({nb, py::ssize_t(2)}), depth(nb);
  py::array_t<bool> in_view(nb), visible(nb);
  for (py::ssize_t b = 0; b < nb; ++b) {
    uv.mutable_at(b, 0) = truth[b].uv.x();
    uv.mutable_at(b, 1) = truth[b].uv.y();
    depth.mutable_at(b) = truth[b].depth;
    in_view.mutable_at(b) = truth[b].in_view;
    visible.mutable_at(b) = truth[b].visible;
  }
  py::dict t;
  t["frame"] = frame;
  t["pose"] = Vector6(pose);
  t["uv"] = uv;
  t["depth"] = depth;
  t["in_view"] = in_view;
  t["visible"] = visible;
  return t;
}

// The inverse of TruthDict (for Chain.step): the beacons' truth of a frames()/render() dict.
std::vector<BeaconTruth> TruthFrom(const py::dict& t) {
  auto uv = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t["uv"]);
  auto depth = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t["depth"]);
  auto in_view = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(t["in_view"]);
  auto visible = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(t["visible"]);
  if (!uv || !depth || !in_view || !visible || uv.ndim() != 2 || uv.shape(1) != 2 ||
      depth.size() != uv.shape(0) || in_view.size() != uv.shape(0) || visible.size() != uv.shape(0))
    throw py::value_error("truth: expected uv (Nx2), depth, in_view, visible (N) as render gives");
  std::vector<BeaconTruth> out(uv.shape(0));
  for (size_t b = 0; b < out.size(); ++b) {
    out[b].uv = {uv.at(b, 0), uv.at(b, 1)};
    out[b].depth = depth.data()[b];
    out[b].in_view = in_view.data()[b];
    out[b].visible = visible.data()[b];
  }
  return out;
}

// The next frame of `source` into *f, or false at its end; RuntimeError when it cannot go on.
bool NextFrame(RenderedSource* source, SourceFrame* f) {
  if (std::string e = OsMesaForkError(); !e.empty()) throw std::runtime_error(e);
  std::string err;
  if (source->Next(f, &err)) return true;
  if (!err.empty()) throw std::runtime_error(err);
  return false;
}

py::tuple Render(PyScene& s, int frame) {
  CheckFrame(s.scene, frame);
  RenderedSource* source = s.Source();
  source->Seek(frame);  // the source holds every frame: position == index
  SourceFrame f;
  if (!NextFrame(source, &f)) throw std::runtime_error("frame " + std::to_string(frame));
  // The source reuses its buffer: the returned array owns a copy.
  return py::make_tuple(View(f.rendered->rgb.clone()), TruthDict(f.index, f.truth_pose, f.truth));
}

// mvrp.frames(): an iterator over a RenderedSource of the scene's frames.
class PyFrames {
 public:
  PyFrames(std::shared_ptr<PyScene> scene, const py::object& frames, bool v_channel)
      : scene_(std::move(scene)) {
    const int n = static_cast<int>(scene_->scene.trajectory.size());
    RenderedSourceOptions options;
    if (py::isinstance<py::str>(frames)) {
      const std::string err = ParseFrameRange(frames.cast<std::string>(), n, &options.frames);
      if (!err.empty()) throw py::value_error(err.substr(2));  // "frames ...", not "--frames ..."
    } else if (!frames.is_none()) {
      options.frames = frames.cast<std::vector<int>>();
      if (options.frames.empty()) throw py::value_error("frames: empty (None for all)");
      for (int f : options.frames) CheckFrame(scene_->scene, f);
    }
    options.v_channel = v_channel;
    options.crb = false;
    source_ = std::make_unique<RenderedSource>(scene_->scene, scene_->Renderer(), options);
  }

  py::dict Next() {
    SourceFrame f;  // fresh: its V channel is the returned array's own
    if (!NextFrame(source_.get(), &f)) throw py::stop_iteration();
    py::dict d;
    d["frame"] = f.index;
    d["time_s"] = f.time_s;
    d["image"] = View(f.rendered->rgb.clone());  // the source reuses its buffer
    if (!f.v.empty()) d["v"] = View(f.v);
    d["truth"] = TruthDict(f.index, f.truth_pose, f.truth);
    return d;
  }
  int Count() const { return source_->Count(); }

 private:
  std::shared_ptr<PyScene> scene_;  // keeps the scene and its renderer alive
  std::unique_ptr<RenderedSource> source_;
};

py::object Detect(const std::string& name,
                  const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& v,
                  const std::map<std::string, double>& options, bool with_response,
                  bool with_covariance) {
  if (v.ndim() != 2) throw py::value_error("expected the V channel, an HxW uint8 image");
  std::string err, bad_key;
  auto detector = CreateDetector(name, options, &err, &bad_key);
  if (!detector)
    throw py::value_error("detector " + name + ": " + (bad_key.empty() ? "" : bad_key + ": ") +
                          err);
  std::vector<FeaturePoint> points;
  {
    py::gil_scoped_release release;
    const cv::Mat image = MatOf(v);
    detector->Extract(image, ImageNoiseDn(image), &points);  // with each point's covariance
  }
  const py::ssize_t n = static_cast<py::ssize_t>(points.size());
  py::array_t<double> uv({n, py::ssize_t(2)});
  py::array_t<float> response(n);
  py::array_t<double> cov({n, py::ssize_t(2), py::ssize_t(2)});
  for (py::ssize_t i = 0; i < n; ++i) {
    uv.mutable_at(i, 0) = points[i].pt.x;
    uv.mutable_at(i, 1) = points[i].pt.y;
    response.mutable_at(i) = points[i].response;
    cov.mutable_at(i, 0, 0) = points[i].cov_uu;
    cov.mutable_at(i, 0, 1) = cov.mutable_at(i, 1, 0) = points[i].cov_uv;
    cov.mutable_at(i, 1, 1) = points[i].cov_vv;
  }
  if (with_response && with_covariance) return py::make_tuple(uv, response, cov);
  if (with_response) return py::make_tuple(uv, response);
  if (with_covariance) return py::make_tuple(uv, cov);
  return uv;
}

// What mvrp.estimate and Chain.step return for one frame's estimate.
py::dict EstimateDict(const FrameEstimate& e, size_t n_extracted) {
  py::array_t<int> pairs({static_cast<py::ssize_t>(e.pairs.size()), py::ssize_t(2)});
  for (size_t i = 0; i < e.pairs.size(); ++i) {
    pairs.mutable_at(i, 0) = e.pairs[i].point;
    pairs.mutable_at(i, 1) = e.pairs[i].beacon;
  }
  py::dict r;
  r["pose"] = Vector6(e.pose);
  r["status"] = ToString(e.status);
  r["n_extracted"] = n_extracted;
  r["n_matched"] = e.pairs.size();
  r["n_rejected"] = e.rejected.size();
  r["iterations"] = e.iterations;
  r["reproj_rms_px"] = e.reproj_rms_px;
  r["pairs"] = pairs;  // rows (point index, beacon index)
  return r;
}

py::dict Estimate(const PyScene& s,
                  const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
                  py::array_t<double, py::array::c_style | py::array::forcecast> initial,
                  int frames_since_trusted, const std::string& estimator,
                  const py::object& covariances) {
  if (points.ndim() != 2 || points.shape(1) != 2)
    throw py::value_error("expected points as an Nx2 array of pixels");
  // Per-point uncertainty: None, Nx2 per-axis sigmas (px) or Nx2x2 covariances (px²).
  PointCovariances cov;
  if (!covariances.is_none()) {
    const auto c =
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(covariances);
    const bool sigmas = c && c.ndim() == 2 && c.shape(0) == points.shape(0) && c.shape(1) == 2;
    const bool full =
        c && c.ndim() == 3 && c.shape(0) == points.shape(0) && c.shape(1) == 2 && c.shape(2) == 2;
    if (!sigmas && !full)
      throw py::value_error(
          "covariances: expected None, Nx2 sigmas or Nx2x2 covariances for the N points");
    for (py::ssize_t i = 0; i < points.shape(0); ++i) {
      Eigen::Matrix2d m;
      bool ok = true;
      if (sigmas) {
        m << c.at(i, 0) * c.at(i, 0), 0, 0, c.at(i, 1) * c.at(i, 1);
        ok = c.at(i, 0) > 0 && c.at(i, 1) > 0;
      } else {
        m << c.at(i, 0, 0), c.at(i, 0, 1), c.at(i, 1, 0), c.at(i, 1, 1);
        ok = std::abs(m(0, 1) - m(1, 0)) <= 1e-9 * (std::abs(m(0, 0)) + std::abs(m(1, 1)));
      }
      if (!ok || !m.allFinite() || !(m(0, 0) > 0) || !(m(1, 1) > 0) || !(m.determinant() > 0))
        throw py::value_error(
            "covariances: point " + std::to_string(i) +
            ": expected positive sigmas or a symmetric positive definite covariance");
      cov.push_back(m);
    }
  }
  const PointCovariances* cov_ptr = cov.empty() ? nullptr : &cov;
  if (estimator != "mvrp" && estimator != "solvepnp")
    throw py::value_error("estimator: expected mvrp or solvepnp, got '" + estimator + "'");
  std::vector<Eigen::Vector2d> uv(points.shape(0));
  for (py::ssize_t i = 0; i < points.shape(0); ++i) uv[i] = {points.at(i, 0), points.at(i, 1)};
  const Pose init = PoseFrom(initial);
  const MvrpOptions options = EstimatorOptions(s.scene);
  FrameEstimate e;
  {
    py::gil_scoped_release release;
    const MvrpEstimator mvrp(s.scene.intrinsics, s.scene.pitch_deg, s.scene.beacons, options);
    e = mvrp.Estimate(uv, init, frames_since_trusted, cov_ptr);
    if (estimator == "solvepnp") {
      const auto rejected = e.rejected.size();
      e = SolvePnpEstimate(s.scene.intrinsics, s.scene.pitch_deg, s.scene.beacons, uv, e.pairs,
                           init, options, frames_since_trusted, cov_ptr);
      e.rejected.resize(rejected);
    }
  }
  return EstimateDict(e, uv.size());
}

// mvrp.Chain: one detector's chain (sim/pipeline/detector_chain.h) stepped on frames() dicts.
class PyChain {
 public:
  PyChain(std::shared_ptr<PyScene> scene, const std::string& detector, const py::object& prior)
      : scene_(std::move(scene)) {
    const Scene& sc = scene_->scene;
    if (sc.trajectory.empty()) throw py::value_error("the scene has no frames");
    const std::optional<Pose> p =
        prior.is_none()
            ? StartPose(sc, sc.trajectory[0])
            : std::optional<Pose>(PoseFrom(
                  prior.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>()));
    std::string err;
    chain_ = DetectorChain::Create(sc, detector, p, &err);
    if (!chain_) throw py::value_error("detector " + detector + ": " + err);
  }

  // One frame: a dict with frame, v (or image) and optionally time_s and truth (the oracles and
  // N_miss need it), as frames() yields.
  py::dict Step(const py::dict& d, const std::string& estimator) {
    if (estimator != "mvrp" && estimator != "solvepnp")
      throw py::value_error("estimator: expected mvrp or solvepnp, got '" + estimator + "'");
    SourceFrame f;
    if (d.contains("frame")) f.index = d["frame"].cast<int>();
    if (d.contains("time_s")) f.time_s = d["time_s"].cast<double>();
    if (d.contains("truth")) {
      const py::dict t = d["truth"].cast<py::dict>();
      f.has_truth = true;
      f.truth_pose = PoseFrom(
          t["pose"].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>());
      f.truth = TruthFrom(t);
    }
    using Image = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;
    Image image;  // holds the pixels f.v points at for the Step
    if (d.contains("v")) {
      image = d["v"].cast<Image>();
      if (image.ndim() != 2) throw py::value_error("v: expected an HxW uint8 image");
      f.v = MatOf(image);
    } else if (d.contains("image")) {
      image = d["image"].cast<Image>();
      if (image.ndim() != 3) throw py::value_error("image: expected an HxWx3 uint8 RGB image");
      VChannel(MatOf(image), &f.v);
    } else {
      throw py::value_error("expected a frame dict with v or image (as mvrp.frames yields)");
    }
    const ChainFrame& c = chain_->Step(f);
    py::dict r = EstimateDict(estimator == "mvrp" ? c.mvrp : c.pnp, c.extracted.size());
    // Acquisition (sim/pipeline/detector_chain.h): as frames.csv's acquisition column.
    r["acquisition"] = c.acquired ? "acquired" : c.acquisition_ran ? "tried" : "none";
    r["acq_hypotheses"] = c.acq_hypotheses;
    if (!c.has_estimate) r["pose"] = py::none();  // no pose at all yet
    return r;
  }
  const std::string& name() const { return chain_->name(); }

 private:
  std::shared_ptr<PyScene> scene_;  // the chain references the scene
  std::unique_ptr<DetectorChain> chain_;
};

}  // namespace
}  // namespace mvrp

namespace mvrp {
namespace {

// The Scene class: its camera, beacons, trajectory, prior and detector options.
void BindScene(py::module_& m) {
  py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene")
      .def_property_readonly("name", [](const PyScene& s) { return s.scene.name; })
      .def_property_readonly("path", [](const PyScene& s) { return s.scene.path; })
      .def_property_readonly("width", [](const PyScene& s) { return s.scene.intrinsics.width; })
      .def_property_readonly("height", [](const PyScene& s) { return s.scene.intrinsics.height; })
      .def_property_readonly("K",
                             [](const PyScene& s) {
                               py::array_t<double> k({3, 3});
                               const Eigen::Matrix3d K = s.scene.intrinsics.K();
                               for (int i = 0; i < 3; ++i)
                                 for (int j = 0; j < 3; ++j) k.mutable_at(i, j) = K(i, j);
                               return k;
                             })
      .def_property_readonly("pitch_deg", [](const PyScene& s) { return s.scene.pitch_deg; })
      .def_property_readonly(
          "beacons",
          [](const PyScene& s) {
            py::array_t<double> b({py::ssize_t(s.scene.beacons.size()), py::ssize_t(3)});
            for (size_t i = 0; i < s.scene.beacons.size(); ++i)
              for (int j = 0; j < 3; ++j) b.mutable_at(i, j) = s.scene.beacons[i][j];
            return b;
          })
      .def_property_readonly(
          "trajectory",
          [](const PyScene& s) {
            py::array_t<double> t({py::ssize_t(s.scene.trajectory.size()), py::ssize_t(6)});
            for (size_t i = 0; i < s.scene.trajectory.size(); ++i) {
              const auto v = s.scene.trajectory[i].Vector();
              for (int j = 0; j < 6; ++j) t.mutable_at(i, j) = v[j];
            }
            return t;
          })
      .def("__len__", [](const PyScene& s) { return s.scene.trajectory.size(); })
      .def(
          "prior",
          [](const PyScene& s, int frame) {
            if (frame < 0 || frame >= static_cast<int>(s.scene.trajectory.size()))
              throw py::index_error("frame out of range");
            const auto p = StartPose(s.scene, s.scene.trajectory[frame]);
            return p ? py::object(Vector6(*p)) : py::object(py::none());
          },
          py::arg("frame") = 0,
          "the sweep's GPS/INS prior for a chain starting at `frame` (truth + seeded noise)")
      .def(
          "detector_options",
          [](const PyScene& s, const std::string& name) {
            return DetectorParamsFor(s.scene, name);
          },
          "the scene's `detectors:` entry for a detector (what the sweep passes it)");
}

// Frames and chains: the pull-style frame source and a detector's chain (sim/pipeline/).
void BindPipeline(py::module_& m) {
  m.def("load_scene", &LoadSceneForPython, py::arg("path") = "",
        py::arg("overrides") = std::vector<std::string>(),
        "load a scene file (default scenes/paper.yaml); overrides are --set KEY=VALUE strings");
  m.def("render", &Render, py::arg("scene"), py::arg("frame"),
        "render a frame: (HxWx3 uint8 RGB image, dict of truth: pose, uv, depth, in_view, "
        "visible)");
  py::class_<PyFrames>(m, "Frames")
      .def("__iter__", [](PyFrames& f) -> PyFrames& { return f; })
      .def("__next__", &PyFrames::Next)
      .def("__len__", &PyFrames::Count);
  m.def(
      "frames",
      [](std::shared_ptr<PyScene> scene, const py::object& frames, bool v_channel) {
        return PyFrames(std::move(scene), frames, v_channel);
      },
      py::arg("scene"), py::arg("frames") = py::none(), py::arg("v_channel") = true,
      "iterate the scene's frames (a list of indices, \"START:END[:STEP]\", or None for all): "
      "dicts "
      "of frame, time_s, image (HxWx3 uint8 RGB), v (HxW uint8, with v_channel) and truth (as "
      "render's)");
  py::class_<PyChain>(m, "Chain")
      .def(py::init<std::shared_ptr<PyScene>, const std::string&, const py::object&>(),
           py::arg("scene"), py::arg("detector"), py::arg("prior") = py::none(),
           "a detector's chain from a prior pose (default scene.prior(0)), as the sweep runs it")
      .def("step", &PyChain::Step, py::arg("frame"), py::arg("estimator") = "mvrp",
           "one frame (a dict as frames() yields): the dict estimate returns, for the mvrp "
           "estimate or solvePnP on its final pairs; the chain goes on from the mvrp estimate")
      .def_property_readonly("name", &PyChain::name);
}

// One frame's pieces: the V channel, a detector, the estimator.
void BindVision(py::module_& m) {
  m.def(
      "v_channel",
      [](const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& rgb) {
        cv::Mat v;
        VChannel(MatOf(rgb), &v);
        return View(v.data == MatOf(rgb).data ? v.clone() : v);
      },
      py::arg("image"), "the V channel (max of R, G, B) every detector works on");
  m.def("detect", &Detect, py::arg("name"), py::arg("v"),
        py::arg("options") = std::map<std::string, double>(), py::arg("with_response") = false,
        py::arg("with_covariance") = false,
        "run a registered detector on a V channel: Nx2 float64 pixels, strongest first "
        "(and the responses with with_response=True, and each point's Nx2x2 covariance in px² "
        "with with_covariance=True, last)");
  m.def("detector_names", &DetectorNames, "the registered detector names");
  m.def("estimate", &Estimate, py::arg("scene"), py::arg("points"), py::arg("initial"),
        py::arg("frames_since_trusted") = 1, py::arg("estimator") = "mvrp",
        py::arg("covariances") = py::none(),
        "the MVRP estimator (or solvePnP on its final pairs) on one frame's points from an "
        "initial pose, each point weighted by its covariance (None: the scene's sigma for all; "
        "Nx2 sigmas or Nx2x2 covariances): dict of pose, status, n_extracted, n_matched, "
        "n_rejected, iterations, reproj_rms_px, pairs");
}

}  // namespace
}  // namespace mvrp

PYBIND11_MODULE(mvrp, m) {
  m.doc() = "mvrp-sim: the MVRP harness (scenes, renderer, detectors, estimator) from Python";
  mvrp::BindScene(m);
  mvrp::BindPipeline(m);
  mvrp::BindVision(m);
}
