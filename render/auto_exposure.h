// Auto-exposure: a first-order loop that drives the mean linear level of the image (after gain)
// toward `target`. After frame k is metered (m_k, the mean luminance before gain), the gain of
// frame k + 1 is
//   log g_{k+1} = log g_k + a (log g* - log g_k),  g* = target / (exposure m_k),
//   a = 1 - exp(-dt / time_constant_s),
// clamped to [min_gain, max_gain]. Frames therefore depend on the frames before them. The metered
// level is taken before the gain, so m_k depends on frame k alone, and the loop forgets its start
// geometrically: after W frames its start's weight in log g is (1 - a)^W = exp(-W dt / tau). The
// caller (sim/scene_renderer) therefore settles frame K's gain over a window of the
// AutoExposureWindow frames before it: from frame 0 with gain 1 when K <= W (the loop as it runs),
// else from frame K - W with the gain that frame's level settles to. With W = ceil(20 tau / dt)
// the window's gain differs from the whole history's by a factor within exp(+-2e-9 |log(g_start /
// g_true)|), and frame K costs at most W + 1 renders, wherever it is.
#pragma once

#include <opencv2/core.hpp>

#include "render/render_options.h"

namespace mvrp {

// Mean Rec. 709 luminance of a linear RGB image (CV_32FC3).
double MeteredLevel(const cv::Mat& linear);

// The gain the loop settles to at a constant metered level: target / (exposure metered), clamped.
double SettledExposureGain(const AutoExposureOptions& o, double exposure, double metered);

// W = ceil(20 time_constant_s / dt_s), at least 1 and at most kMaxAutoExposureWindow (a loop slower
// than that starts from the settled gain of a shorter window: stated in docs/scenes.md).
constexpr int kMaxAutoExposureWindow = 2000;
int AutoExposureWindow(const AutoExposureOptions& o, double dt_s);

double NextExposureGain(const AutoExposureOptions& o, double exposure, double gain, double metered,
                        double dt_s);

}  // namespace mvrp
