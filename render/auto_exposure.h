// Auto-exposure: a first-order loop that drives the mean linear level of the image (after gain)
// toward `target`. After frame k is metered (m_k, the mean luminance before gain), the gain of
// frame k + 1 is
//   log g_{k+1} = log g_k + a (log g* - log g_k),  g* = target / (exposure m_k),
//   a = 1 - exp(-dt / time_constant_s),
// clamped to [min_gain, max_gain]. Frames therefore depend on the frames before them: the caller
// (sim/scene_renderer) runs the loop from frame 0, so that a frame rendered alone has the bytes it
// has in a whole run.
#pragma once

#include <opencv2/core.hpp>

#include "render/render_options.h"

namespace mvrp {

// Mean Rec. 709 luminance of a linear RGB image (CV_32FC3).
double MeteredLevel(const cv::Mat& linear);

double NextExposureGain(const AutoExposureOptions& o, double exposure, double gain, double metered,
                        double dt_s);

}  // namespace mvrp
