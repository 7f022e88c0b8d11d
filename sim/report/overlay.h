// The live viewer's overlays (sim/viewer.h), drawn on the CPU with OpenCV over a rendered frame:
// each visible beacon's truth projection (a ring), the detector's extracted points (dots), the
// final matched pairs (a line from the beacon's truth projection to its matched point), the pairs
// removed as gross errors (a cross on the point), and a dark bar at the top with the frame,
// detector, status, counts, the pose error (estimate - truth; m and deg, angles wrapped) and the
// protection levels (estimator/integrity.h).
//
// Shapes are drawn without anti-aliasing, so their pixels have exactly the style's colours (the
// tests look for them); only the text is anti-aliased. Colours are B, G, R (OpenCV's order).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/pipeline/detector_chain.h"
#include "sim/scene/truth.h"

namespace mvrp {

struct OverlayStyle {
  cv::Scalar truth = {0, 255, 0};        // green ring
  cv::Scalar extracted = {0, 255, 255};  // yellow dot
  cv::Scalar matched = {255, 255, 0};    // cyan line
  cv::Scalar rejected = {0, 0, 255};     // red cross
  cv::Scalar text = {255, 255, 255};     // white
  cv::Scalar bar = {24, 24, 24};         // dark bar behind the text
  int ring_radius_px = 7, ring_thickness_px = 2;
  int dot_radius_px = 2;
  int cross_half_px = 5;
  int bar_height_px = 34;  // two lines of text; the bar spans the full width
};

// What the text bar says about one frame.
struct OverlayCaption {
  int frame = 0, last_frame = 0;
  std::string detector;
  std::string note;  // e.g. "paused"; may be empty
};

// The first and second text lines (frame, detector, status, counts; pose error, protection levels).
std::vector<std::string> OverlayText(const OverlayCaption& caption, const Pose& truth,
                                     const std::vector<BeaconTruth>& beacons,
                                     const ChainFrame& frame);

// bgr: the rendered frame, CV_8UC3 in B, G, R order; drawn on in place.
void DrawOverlays(const std::vector<BeaconTruth>& beacons, const ChainFrame& frame,
                  const std::vector<std::string>& text, const OverlayStyle& style, cv::Mat* bgr);

}  // namespace mvrp
