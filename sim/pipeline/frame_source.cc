#include "sim/pipeline/frame_source.h"
#include <sstream>

#include "sim/pipeline/scoring.h"
#include "sim/scene/scene_renderer.h"
#include "util/output.h"
#include "vision/point_uncertainty.h"
#include "vision/v_channel.h"

namespace mvrp {

std::vector<int> FramesOrAll(const Scene& scene, const std::vector<int>& frames) {
  if (!frames.empty()) return frames;
  std::vector<int> all(scene.trajectory.size());
  for (size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
  return all;
}

std::unique_ptr<RenderedSource> RenderedSource::Create(const Scene& scene,
                                                       const RenderedSourceOptions& options,
                                                       std::string* error) {
  auto renderer = SceneRenderer::Create(scene, error);
  if (!renderer) return nullptr;
  auto source = std::make_unique<RenderedSource>(scene, renderer.get(), options);
  source->owned_ = std::move(renderer);
  return source;
}

RenderedSource::RenderedSource(const Scene& scene, SceneRenderer* renderer,
                               RenderedSourceOptions options)
    : scene_(scene),
      renderer_(renderer),
      options_(std::move(options)),
      frames_(FramesOrAll(scene, options_.frames)) {}

RenderedSource::~RenderedSource() = default;

std::string RenderedSource::Description() const { return renderer_->ContextDescription(); }

bool RenderedSource::Seek(int position) {
  if (position < 0 || position >= Count()) return false;
  next_ = static_cast<size_t>(position);
  return true;
}

bool RenderedSource::Next(SourceFrame* f, std::string* error) {
  if (next_ >= frames_.size()) return false;
  if (Interrupted()) {
    *error = "interrupted (nothing written)";
    return false;
  }
  f->index = frames_[next_++];
  f->time_s = f->index / scene_.render.frame_rate_hz;
  f->name.clear();
  f->bad.clear();
  f->has_points = false;
  f->points.clear();
  f->has_truth = true;
  f->truth_pose = scene_.trajectory[f->index];
  renderer_->Render(f->index, f->truth_pose, &rendered_);
  f->rendered = &rendered_;
  f->truth = FrameTruth(scene_, f->truth_pose, &rendered_.beacon_visible);
  f->noise_dn = -1;
  if (options_.v_channel) {
    VChannel(rendered_.rgb, &f->v);
    f->noise_dn = ImageNoiseDn(f->v);
  }
  f->crb = options_.crb ? CrbUnitSigma(scene_, f->truth_pose, f->truth)
                        : Eigen::Matrix<double, 6, 1>::Zero();
  return true;
}

std::string ParseFrameRange(const std::string& text, int n, std::vector<int>* frames) {
  frames->clear();
  auto bad = [&](const std::string& why) {
    return "--frames " + text + ": " + why + " (expected START:END[:STEP] or i,j,k within 0.." +
           std::to_string(n - 1) + ")";
  };
  auto number = [](const std::string& s, int* v) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9)
      return false;
    *v = std::stoi(s);
    return true;
  };
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    std::string p;
    while (std::getline(ss, p, ':')) parts.push_back(p);
    int a = 0, b = 0, step = 1;
    if (parts.size() < 2 || parts.size() > 3 || !number(parts[0], &a) || !number(parts[1], &b) ||
        (parts.size() == 3 && (!number(parts[2], &step) || step == 0)))
      return bad("not a range");
    if (a > b || b >= n) return bad("out of range");
    for (int f = a; f <= b; f += step) frames->push_back(f);
    return "";
  }
  if (text.empty() || text.back() == ',') return bad("empty");
  std::stringstream ss(text);
  std::string p;
  while (std::getline(ss, p, ',')) {
    int f = 0;
    if (!number(p, &f)) return bad("not a frame number: '" + p + "'");
    if (f >= n) return bad("out of range");
    if (!frames->empty() && f <= frames->back()) return bad("frames must increase");
    frames->push_back(f);
  }
  if (frames->empty()) return bad("empty");
  return "";
}

}  // namespace mvrp
