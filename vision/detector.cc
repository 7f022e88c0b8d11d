#include "vision/detector.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "vision/beacon_fit.h"
#include "vision/fast.h"
#include "vision/harris.h"
#include "vision/opencv_baselines.h"
#include "vision/params.h"
#include "vision/subpixel.h"
#include "vision/susan.h"

namespace mvrp {
namespace {

// A refinement stage after a base detector: `<base><suffix>`, its options keyed `<prefix><key>`.
struct Stage {
  const char* suffix;
  const char* prefix;
  DetectorParams (*defaults)();
  // Builds the stage around the base from its own (prefixed) parameters; "" or an error.
  std::string (*make)(const DetectorParams&, std::unique_ptr<Detector>*, std::string* bad_key);
};

template <class Options, class Impl>
std::string MakeStage(const DetectorParams& params, std::unique_ptr<Detector>* detector,
                      std::string* bad_key, const char* prefix) {
  Options options;
  std::string error = ApplyParams(params, &options, bad_key, prefix);
  if (error.empty()) *detector = std::make_unique<Impl>(std::move(*detector), options);
  return error;
}

const Stage kStages[] = {
    {"+subpix", "subpix_", [] { return ToParams(SubpixelOptions(), "subpix_"); },
     [](const DetectorParams& p, std::unique_ptr<Detector>* d, std::string* k) {
       return MakeStage<SubpixelOptions, SubpixelDetector>(p, d, k, "subpix_");
     }},
    {"+fit", "fit_", [] { return ToParams(BeaconFitOptions(), "fit_"); },
     [](const DetectorParams& p, std::unique_ptr<Detector>* d, std::string* k) {
       return MakeStage<BeaconFitOptions, BeaconFitDetector>(p, d, k, "fit_");
     }},
};

using Factory = std::unique_ptr<Detector> (*)(const DetectorParams&, std::string*, std::string*);

template <class Options, class Impl>
std::unique_ptr<Detector> Make(const DetectorParams& params, std::string* error,
                               std::string* bad_key) {
  Options options;
  *error = ApplyParams(params, &options, bad_key);
  if (!error->empty()) return nullptr;
  return std::make_unique<Impl>(options);
}

struct Entry {
  const char* name;
  Factory make;
  std::vector<OptionDoc> (*describe)(const std::string& prefix);
};

const Entry kBases[] = {
    {"harris", &Make<HarrisOptions, HarrisDetector>, &DescribeOptions<HarrisOptions>},
    {"susan", &Make<SusanOptions, SusanDetector>, &DescribeOptions<SusanOptions>},
    {"fast", &Make<FastOptions, FastDetector>, &DescribeOptions<FastOptions>},
    {"fast9-cv", &Make<Fast9CvOptions, Fast9CvDetector>, &DescribeOptions<Fast9CvOptions>},
    {"harris-cv", &Make<HarrisCvOptions, HarrisCvDetector>, &DescribeOptions<HarrisCvOptions>},
    {"shi-tomasi-cv", &Make<ShiTomasiCvOptions, ShiTomasiCvDetector>,
     &DescribeOptions<ShiTomasiCvOptions>},
};

const Entry* FindBase(const std::string& name) {
  for (const Entry& e : kBases)
    if (name == e.name) return &e;
  return nullptr;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

constexpr const char kSigmaPxKey[] = "sigma_px";

// Default sigma_px by name (README, "Integrity"): 1.25 x the largest pixel noise that any frame's
// true error called for (the sigma at which its error reaches its protection level) on the
// paper, noisy_sensor, maneuver and turbulent_flight scenes, rounded up to 0.05 px.
struct SigmaEntry {
  const char* name;
  double sigma_px;
};
const SigmaEntry kDefaultSigmaPx[] = {
    {"harris", 0.7},
    {"harris+subpix", 0.5},
    {"susan", 1.6},
    {"susan+subpix", 1.4},
    {"fast", 1.05},
    {"fast+subpix", 1.05},
    {"fast9-cv", 2.55},
    {"fast9-cv+subpix", 2.9},
    {"harris-cv", 0.75},
    {"harris-cv+subpix", 0.75},
    {"shi-tomasi-cv", 0.6},
    {"shi-tomasi-cv+subpix", 0.6},
    // The +fit stage (vision/beacon_fit.h), measured the same way after it was added.
    {"harris+fit", 0.05},
    {"susan+fit", 0.05},
    {"fast+fit", 0.05},
    {"fast9-cv+fit", 1.75},
    {"harris-cv+fit", 0.1},
    {"shi-tomasi-cv+fit", 0.2},
};

}  // namespace

double DefaultSigmaPx(const std::string& name) {
  const SigmaEntry* e = FindByName(kDefaultSigmaPx, name);
  return e ? e->sigma_px : 1.0;
}

std::vector<std::string> DetectorNames() {
  std::vector<std::string> names;
  for (const Entry& e : kBases) {
    names.push_back(e.name);
    for (const Stage& stage : kStages) names.push_back(std::string(e.name) + stage.suffix);
  }
  return names;
}

// The detector and its stages (CreateDetector without sigma_px).
static std::unique_ptr<Detector> CreateStages(const std::string& name, const DetectorParams& params,
                                              std::string* error, std::string* bad_key) {
  std::string error_local, bad_key_local;
  if (!error) error = &error_local;
  if (!bad_key) bad_key = &bad_key_local;
  error->clear();
  bad_key->clear();

  const Stage* stage = nullptr;
  for (const Stage& st : kStages)
    if (EndsWith(name, st.suffix)) stage = &st;
  const Entry* base =
      FindBase(stage ? name.substr(0, name.size() - std::string(stage->suffix).size()) : name);
  if (!base) {
    std::string known;
    for (const std::string& n : DetectorNames()) known += (known.empty() ? "" : ", ") + n;
    *error = "expected a detector name (" + known + "), got \"" + name + "\"";
    return nullptr;
  }

  // Unknown keys first, against the resolved defaults, so the message lists every valid key.
  std::string ignored_error, ignored_key;
  std::unique_ptr<Detector> defaults = base->make({}, &ignored_error, &ignored_key);
  DetectorParams known = defaults->Params();
  if (stage)
    for (const auto& [key, value] : stage->defaults()) known[key] = value;
  for (const auto& [key, value] : params) {
    if (known.count(key)) continue;
    std::string keys;
    for (const auto& [k, v] : known) keys += (keys.empty() ? "" : ", ") + k;
    *bad_key = key;
    *error = "expected one of " + keys + ", got unknown key \"" + key + "\"";
    return nullptr;
  }

  DetectorParams base_params, stage_params;
  for (const auto& [key, value] : params)
    (stage && key.rfind(stage->prefix, 0) == 0 ? stage_params : base_params)[key] = value;
  std::unique_ptr<Detector> detector = base->make(base_params, error, bad_key);
  if (!detector || !stage) return detector;
  *error = stage->make(stage_params, &detector, bad_key);
  if (!error->empty()) return nullptr;
  return detector;
}

namespace {

// The error model's keys, every detector's (vision/point_uncertainty.h).
struct ModelKey {
  const char* key;
  double ErrorModel::*field;
};
const ModelKey kModelKeys[] = {
    {"model_floor_px", &ErrorModel::floor_px},         {"model_size_gain", &ErrorModel::size_gain},
    {"model_noise_gain", &ErrorModel::noise_gain},     {"model_fit_scale", &ErrorModel::fit_scale},
    {"model_fit_floor_px", &ErrorModel::fit_floor_px},
};

}  // namespace

DetectorParams ErrorModelParams(const ErrorModel& m) {
  DetectorParams p;
  for (const ModelKey& k : kModelKeys) p[k.key] = m.*k.field;
  return p;
}

void Detector::Extract(const cv::Mat& v, double noise_dn, std::vector<FeaturePoint>* out,
                       const std::vector<FeaturePoint>* base_points) {
  frame_noise_dn_ = noise_dn;
  if (base_points) {
    *out = *base_points;
    if (base()) Refine(v, out);
  } else {
    Detect(v, out);
  }
  if (sigma_override_) {
    const float s2 = static_cast<float>(nominal_sigma_px_ * nominal_sigma_px_);
    for (FeaturePoint& p : *out) p.cov_uu = p.cov_vv = s2, p.cov_uv = 0;
    return;
  }
  // A base detector's points keep at least its former single sigma (point_uncertainty.h); a
  // +fit stage's rejected fits have their own model.
  const bool fit_stage = EndsWith(name(), "+fit");
  AssignCovariances(v, noise_dn, model_, out, fit_stage ? 0.0 : DefaultSigmaPx(name()));
}

Detector* SharedBase(Detector& d) {
  Detector* b = d.base();
  if (!b) return &d;
  return b->base() ? nullptr : b;
}

std::string SharedBaseKey(Detector& d) {
  Detector* b = SharedBase(d);
  if (!b) return "";
  std::string key = b->name();
  char num[40];
  for (const auto& [k, v] : b->Params()) {
    std::snprintf(num, sizeof num, "%.17g", v);
    key += "|" + k + "=" + num;
  }
  return key;
}

// sigma_px and the error model are every detector's: taken out here, the rest goes to the
// detector and its stages.
std::unique_ptr<Detector> CreateDetector(const std::string& name, const DetectorParams& params,
                                         std::string* error, std::string* bad_key) {
  std::string error_local, bad_key_local;
  if (!error) error = &error_local;
  if (!bad_key) bad_key = &bad_key_local;
  DetectorParams rest = params;
  double sigma_px = DefaultSigmaPx(name);
  bool override_sigma = false;
  if (const auto it = rest.find(kSigmaPxKey); it != rest.end()) {
    sigma_px = it->second;
    override_sigma = true;
    rest.erase(it);
  }
  ErrorModel model = DefaultErrorModel(name);
  std::string bad_model;
  for (const ModelKey& k : kModelKeys)
    if (const auto it = rest.find(k.key); it != rest.end()) {
      if (!(std::isfinite(it->second) && it->second >= 0 && it->second <= 1000) &&
          bad_model.empty())
        bad_model = k.key;
      model.*k.field = it->second;
      rest.erase(it);
    }
  std::unique_ptr<Detector> detector = CreateStages(name, rest, error, bad_key);
  if (!detector) {
    const std::string unknown = "expected one of ";
    if (error->rfind(unknown, 0) == 0) {  // list sigma_px and the model among the valid keys
      std::string keys = std::string(kSigmaPxKey) + ", ";
      for (const ModelKey& k : kModelKeys) keys += std::string(k.key) + ", ";
      error->insert(unknown.size(), keys);
    }
    return nullptr;
  }
  if (!(std::isfinite(sigma_px) && sigma_px > 0)) {
    *bad_key = kSigmaPxKey;
    *error = "expected a finite number > 0, got " + FormatNumber(sigma_px);
    return nullptr;
  }
  if (!bad_model.empty()) {
    *bad_key = bad_model;
    *error = "expected a finite number >= 0 and <= 1000, got " + FormatNumber(params.at(bad_model));
    return nullptr;
  }
  detector->set_nominal_sigma_px(sigma_px);
  detector->set_sigma_override(override_sigma);
  detector->set_error_model(model);
  return detector;
}

std::string DetectorOptionsMarkdown() {
  std::string out;
  for (const Entry& e : kBases)
    out += "#### `" + std::string(e.name) + "`\n\n" + OptionsMarkdownTable(e.describe("")) + "\n";
  out += "#### `NAME+subpix` (vision/subpixel.h), keys prefixed `subpix_`\n\n" +
         OptionsMarkdownTable(DescribeOptions<SubpixelOptions>("subpix_")) + "\n";
  out += "#### `NAME+fit` (vision/beacon_fit.h), keys prefixed `fit_`\n\n" +
         OptionsMarkdownTable(DescribeOptions<BeaconFitOptions>("fit_")) + "\n";
  out +=
      "Every detector also takes `sigma_px` (> 0): a per-axis pixel noise that overrides its "
      "error model for every point (without it each point's covariance comes from the model; "
      "`DefaultSigmaPx` by name is then only the noise of points that carry none), and the error "
      "model's `model_floor_px`, `model_size_gain`, `model_noise_gain`, `model_fit_scale`, "
      "`model_fit_floor_px` (each in [0, 1000]; defaults by name, `DefaultErrorModel`; "
      "vision/point_uncertainty.h).\n";
  return out;
}

}  // namespace mvrp
