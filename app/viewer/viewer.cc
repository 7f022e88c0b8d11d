#include "app/viewer/viewer.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "app/viewer/glfw_context.h"
#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/frame_source.h"
#include "sim/report/overlay.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_renderer.h"
#include "sim/scene/truth.h"
#include "util/output.h"
#include "vision/v_channel.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace mvrp {
namespace {

constexpr const char* kPrefix = "mvrp view: ";
constexpr double kVCacheBytes = 512.0 * 1024 * 1024;

// Shows a B, G, R image in the window: uploaded to a texture attached to a framebuffer object and
// blitted (scaled, aspect kept, rows flipped so the top row is at the top) into the default one.
class Presenter {
 public:
  Presenter(GlfwContext* window, int width, int height) : window_(window), w_(width), h_(height) {
    const GlApi& gl = window_->gl();
    window_->MakeCurrent();
    gl.GenTextures(1, &tex_);
    gl.BindTexture(GL_TEXTURE_2D, tex_);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w_, h_, 0, GL_BGR, GL_UNSIGNED_BYTE, nullptr);
    gl.BindTexture(GL_TEXTURE_2D, 0);
    gl.GenFramebuffers(1, &fbo_);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex_, 0);
    ok_ = gl.CheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    ok_ = ok_ && gl.GetError() == GL_NO_ERROR;
  }
  ~Presenter() {
    const GlApi& gl = window_->gl();
    window_->MakeCurrent();
    if (fbo_) gl.DeleteFramebuffers(1, &fbo_);
    if (tex_) gl.DeleteTextures(1, &tex_);
  }
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  bool ok() const { return ok_; }

  void Upload(const cv::Mat& bgr) {
    const GlApi& gl = window_->gl();
    window_->MakeCurrent();
    const cv::Mat c = bgr.isContinuous() ? bgr : bgr.clone();
    gl.BindTexture(GL_TEXTURE_2D, tex_);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w_, h_, GL_BGR, GL_UNSIGNED_BYTE, c.data);
    gl.BindTexture(GL_TEXTURE_2D, 0);
  }

  void Present() {
    const GlApi& gl = window_->gl();
    window_->MakeCurrent();
    int fw = 0, fh = 0;
    window_->FramebufferSize(&fw, &fh);
    if (fw <= 0 || fh <= 0) return;  // minimised
    const double s = std::min(static_cast<double>(fw) / w_, static_cast<double>(fh) / h_);
    const int dw = std::max(1, static_cast<int>(w_ * s)),
              dh = std::max(1, static_cast<int>(h_ * s));
    const int x0 = (fw - dw) / 2, y0 = (fh - dh) / 2;
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl.Viewport(0, 0, fw, fh);
    gl.ClearColor(0, 0, 0, 1);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    gl.BlitFramebuffer(0, 0, w_, h_, x0, y0 + dh, x0 + dw, y0, GL_COLOR_BUFFER_BIT,
                       dw == w_ && dh == h_ ? GL_NEAREST : GL_LINEAR);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    window_->SwapBuffers();
  }

 private:
  GlfwContext* window_;
  int w_, h_;
  GLuint tex_ = 0, fbo_ = 0;
  bool ok_ = false;
};

class Viewer {
 public:
  explicit Viewer(const ViewerOptions& o) : options_(o) {}
  ~Viewer() {
    presenter_.reset();  // its GL objects before the context (owned by renderer_)
    source_.reset();
    renderer_.reset();
  }
  int Run();

 private:
  struct Track {
    std::unique_ptr<DetectorChain> chain;
    std::vector<ChainFrame> frames;  // results of frames 0 .. size-1
  };

  int LastFrame() const { return static_cast<int>(scene_.trajectory.size()) - 1; }
  Track* TrackFor(const std::string& name, std::string* error);
  void RenderFrame(int f);
  const cv::Mat& VChannelOf(int f);
  const ChainFrame& Result(Track* track, int f);
  // Runs detector `detector_` up to frame f, renders f and composes the image with overlays.
  void Compose(int f, const std::string& note);
  void Show(int f, const std::string& note);
  int Interactive();
  int Screenshots();
  void SaveScreenshot();
  std::string Note() const;
  static void OnKey(GLFWwindow* w, int key, int scancode, int action, int mods);
  static void OnRefresh(GLFWwindow* w);

  ViewerOptions options_;
  Scene scene_;
  std::vector<std::string> detectors_;
  size_t detector_ = 0;
  std::vector<std::unique_ptr<Track>> tracks_;  // parallel to detectors_, created on demand
  GlfwContext* window_ = nullptr;               // owned by renderer_
  std::unique_ptr<SceneRenderer> renderer_;
  std::unique_ptr<RenderedSource> source_;  // the scene's frames through renderer_
  std::unique_ptr<Presenter> presenter_;
  SourceFrame frame_;  // the last frame pulled from source_ (its RGB in frame_.rendered)
  SourceFrame step_;   // a cached frame as the chains are fed it
  int rendered_index_ = -1;
  std::vector<std::vector<BeaconTruth>> truth_;  // per frame, once rendered
  std::vector<cv::Mat> v_cache_;
  bool cache_v_ = true;
  cv::Mat v_scratch_, composed_;
  int composed_index_ = -1;
  int current_ = 0;
  bool playing_ = false, dirty_ = true, save_ = false, present_ = false;
  std::string message_;
};

Viewer::Track* Viewer::TrackFor(const std::string& name, std::string* error) {
  const size_t i = std::find(detectors_.begin(), detectors_.end(), name) - detectors_.begin();
  if (i == detectors_.size()) return nullptr;
  if (!tracks_[i]) {
    auto t = std::make_unique<Track>();
    t->chain = DetectorChain::Create(scene_, name, StartPose(scene_, scene_.trajectory[0]), error);
    if (!t->chain) return nullptr;
    tracks_[i] = std::move(t);
  }
  return tracks_[i].get();
}

void Viewer::RenderFrame(int f) {
  if (rendered_index_ == f) return;
  std::string err;
  source_->Seek(f);
  source_->Next(&frame_, &err);
  rendered_index_ = f;
  truth_[f] = frame_.truth;
}

const cv::Mat& Viewer::VChannelOf(int f) {
  if (cache_v_ && !v_cache_[f].empty()) return v_cache_[f];
  RenderFrame(f);
  cv::Mat& v = cache_v_ ? v_cache_[f] : v_scratch_;
  VChannel(frame_.rendered->rgb, &v);
  if (cache_v_ && v.data == frame_.rendered->rgb.data)
    v = v.clone();  // (a grey frame is returned shallow)
  return v;
}

const ChainFrame& Viewer::Result(Track* track, int f) {
  while (static_cast<int>(track->frames.size()) <= f) {
    const int k = static_cast<int>(track->frames.size());
    step_.v = VChannelOf(k);  // also fills truth_[k]
    step_.index = k;
    step_.truth = truth_[k];
    track->frames.push_back(track->chain->Step(step_));
  }
  return track->frames[f];
}

std::string Viewer::Note() const {
  std::string n = playing_ ? "playing" : "paused";
  if (!message_.empty()) n += "  " + message_;
  return n;
}

void Viewer::Compose(int f, const std::string& note) {
  std::string error;
  Track* track = TrackFor(detectors_[detector_], &error);
  const ChainFrame& result = Result(track, f);
  RenderFrame(f);
  cv::cvtColor(frame_.rendered->rgb, composed_, cv::COLOR_RGB2BGR);
  OverlayCaption caption;
  caption.frame = f;
  caption.last_frame = LastFrame();
  caption.detector = detectors_[detector_];
  caption.note = note;
  const auto text = OverlayText(caption, scene_.trajectory[f], truth_[f], result);
  DrawOverlays(truth_[f], result, text, OverlayStyle(), &composed_);
  composed_index_ = f;
}

void Viewer::Show(int f, const std::string& note) {
  Compose(f, note);
  presenter_->Upload(composed_);
  presenter_->Present();
}

void Viewer::SaveScreenshot() {
  char name[64];
  std::snprintf(name, sizeof name, "view_%04d_", composed_index_);
  std::string file = name;
  for (char c : detectors_[detector_])
    file += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  file += ".png";
  const std::string err = WriteImageAtomic(file, composed_);
  message_ = err.empty() ? "saved " + file : "could not save " + file;
  std::cerr << kPrefix << (err.empty() ? "saved " + file : err) << "\n";
}

void Viewer::OnKey(GLFWwindow* w, int key, int, int action, int mods) {
  if (action == GLFW_RELEASE) return;
  auto* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  const int n = static_cast<int>(v->scene_.trajectory.size());
  v->message_.clear();
  switch (key) {
    case GLFW_KEY_SPACE:
      if (action != GLFW_PRESS) return;
      v->playing_ = !v->playing_;
      if (v->playing_ && v->current_ == n - 1) v->current_ = 0;  // replay from the start
      break;
    case GLFW_KEY_RIGHT:
      v->playing_ = false;
      v->current_ = std::min(n - 1, v->current_ + 1);
      break;
    case GLFW_KEY_LEFT:
      v->playing_ = false;
      v->current_ = std::max(0, v->current_ - 1);
      break;
    case GLFW_KEY_TAB: {
      const size_t d = v->detectors_.size();
      for (size_t step = 1; step < d; ++step) {  // skip detectors whose chain cannot be created
        const size_t next =
            (mods & GLFW_MOD_SHIFT) ? (v->detector_ + d - step) % d : (v->detector_ + step) % d;
        std::string error;
        if (v->TrackFor(v->detectors_[next], &error)) {
          v->detector_ = next;
          break;
        }
        std::cerr << kPrefix << error << "\n";
      }
      break;
    }
    case GLFW_KEY_S:
      if (action != GLFW_PRESS) return;
      v->save_ = true;
      return;  // saves what is shown
    case GLFW_KEY_Q:
    case GLFW_KEY_ESCAPE:
      glfwSetWindowShouldClose(w, GLFW_TRUE);
      return;
    default:
      return;
  }
  v->dirty_ = true;
}

void Viewer::OnRefresh(GLFWwindow* w) {
  static_cast<Viewer*>(glfwGetWindowUserPointer(w))->present_ = true;
}

int Viewer::Interactive() {
  GLFWwindow* w = window_->window();
  glfwSetWindowUserPointer(w, this);
  glfwSetKeyCallback(w, OnKey);
  glfwSetWindowRefreshCallback(w, OnRefresh);
  const double period = 1.0 / std::max(0.1, options_.fps);
  while (!glfwWindowShouldClose(w)) {
    if (dirty_) {
      Show(current_, Note());
      dirty_ = present_ = false;
    } else if (present_) {
      presenter_->Present();
      present_ = false;
    }
    if (save_) {
      SaveScreenshot();
      save_ = false;
      dirty_ = true;  // shows "saved FILE" (the file itself has no such note)
      continue;
    }
    if (!playing_) {
      glfwWaitEvents();
      continue;
    }
    const double t0 = glfwGetTime();
    while (!dirty_ && !save_ && !glfwWindowShouldClose(w)) {
      const double left = period - (glfwGetTime() - t0);
      if (left <= 0) break;
      glfwWaitEventsTimeout(left);
    }
    if (playing_ && !dirty_) {
      if (current_ < LastFrame())
        ++current_;
      else
        playing_ = false;
      dirty_ = true;
    }
  }
  return 0;
}

int Viewer::Screenshots() {
  std::vector<int> frames;
  if (options_.has_frames) {
    ParseFrameRange(options_.frames, LastFrame() + 1, &frames);  // checked in Run()
  } else {
    for (int f = 0; f <= LastFrame(); ++f) frames.push_back(f);
  }
  StagedDir staged(options_.screenshot_dir, options_.force);
  if (!staged.error().empty()) {
    std::cerr << kPrefix << staged.error() << "\n";
    return 2;
  }
  char name[64];
  for (int f : frames) {
    if (Interrupted()) {
      std::cerr << kPrefix << "interrupted (nothing written)\n";
      return 1;
    }
    Show(f, "");
    glfwPollEvents();
    std::snprintf(name, sizeof name, "view_%04d.png", f);
    if (const std::string err = WriteImageAtomic(staged.Path(name), composed_); !err.empty()) {
      std::cerr << kPrefix << err << "\n";
      return 1;
    }
  }
  if (const std::string err = staged.Commit(); !err.empty()) {
    std::cerr << kPrefix << err << "\n";
    return 1;
  }
  return 0;
}

int Viewer::Run() {
  const ViewerOptions& o = options_;
  if (std::string err =
          LoadScene(o.scene.empty() ? DefaultScenePath() : o.scene, &scene_, o.overrides);
      !err.empty()) {
    std::cerr << kPrefix << err << "\n";
    return 2;
  }
  const int n = static_cast<int>(scene_.trajectory.size());
  const bool batch = !o.screenshot_dir.empty();
  std::vector<int> frames;
  std::string err;
  detectors_ = AllDetectorNames();
  detector_ = std::find(detectors_.begin(), detectors_.end(), o.detector) - detectors_.begin();
  if (detector_ == detectors_.size()) {
    std::string list;
    for (const auto& k : detectors_) list += (list.empty() ? "" : ", ") + k;
    err = "--detector: unknown detector '" + o.detector + "' (known: " + list + ")";
  } else if (o.has_frames && !batch) {
    err = "--frames needs --screenshot DIR (the interactive viewer plays every frame)";
  } else if (o.has_frames) {
    err = ParseFrameRange(o.frames, n, &frames);
  } else if (!(o.fps > 0)) {
    err = "--fps must be positive";
  }
  if (err.empty() && batch) {  // refuse an existing DIR before opening a window
    StagedDir check(o.screenshot_dir, o.force);
    err = check.error();
  }
  tracks_.resize(detectors_.size());
  if (err.empty()) TrackFor(o.detector, &err);
  if (!err.empty()) {
    std::cerr << kPrefix << err << "\n";
    return 2;
  }

  const int w = scene_.intrinsics.width, h = scene_.intrinsics.height;
  GlfwContextOptions wo;
  const int zoom = batch ? 1 : std::max(1, std::min(4, 1024 / std::max(1, w)));
  wo.width = w * zoom;
  wo.height = h * zoom;
  wo.visible = !batch;
  wo.title = "mvrp view: " + scene_.name +
             "  (space play/pause, left/right step, tab detector, s screenshot, q quit)";
  bool no_display = false;
  auto window = GlfwContext::Create(wo, &err, &no_display);
  if (!window) {
    std::cerr << kPrefix << (no_display ? "no display (set DISPLAY or use xvfb-run); " : "") << err
              << "\n";
    return 1;
  }
  window_ = window.get();
  renderer_ = SceneRenderer::Create(scene_, std::move(window), &err);
  if (!renderer_) {
    std::cerr << kPrefix << err << "\n";
    return 1;
  }
  RenderedSourceOptions source_options;
  source_options.v_channel = source_options.crb = false;  // the V channels are cached here
  source_ = std::make_unique<RenderedSource>(scene_, renderer_.get(), source_options);
  presenter_ = std::make_unique<Presenter>(window_, w, h);
  if (!presenter_->ok()) {
    std::cerr << kPrefix << "the window's GL context cannot attach a " << w << "x" << h
              << " RGBA8 texture to a framebuffer\n";
    return 1;
  }
  truth_.resize(n);
  cache_v_ = static_cast<double>(n) * w * h <= kVCacheBytes;
  if (cache_v_) v_cache_.resize(n);
  return batch ? Screenshots() : Interactive();
}

}  // namespace

int RunViewer(const ViewerOptions& options) {
  Viewer viewer(options);
  return viewer.Run();
}

}  // namespace mvrp
