// Non-maximum suppression and strongest-first selection, shared by the detectors (§3.1–3.3 all end
// with "find local maxima of the corner response").
//
// The detectors collect the pixels whose response passed their threshold while computing the
// response map, so suppression looks only at those candidates and never rescans the map.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector.h"

namespace mvrp {

// response: CV_32FC1 map; candidates: pixels of it (any order). Appends to *out every candidate
// whose response is the maximum of its (2·radius+1)² window (clipped to the image). On a plateau of
// equal values the first pixel in raster order wins: a candidate must be > the neighbours before it
// and >= the neighbours after it, so exactly one pixel of a small plateau survives.
void SuppressNonMaxima(const cv::Mat& response, const std::vector<cv::Point>& candidates,
                       int radius, std::vector<FeaturePoint>* out);

// Sorts *points strongest first (ties by row, then column) and keeps at most max_points.
void KeepStrongest(int max_points, std::vector<FeaturePoint>* points);

}  // namespace mvrp
