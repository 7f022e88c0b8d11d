// What one rendered frame costs, estimated before anything is drawn (issue 21 item 15): the
// renderer's memory and a frame's time grow with the image, the MSAA samples, the lens's pinhole
// image, the rolling shutter's bands, the motion blur's sub-frames and the bloom's kernel, and the
// legal maxima of those keys cost far more than a paper-sized frame. `mvrp render` and `mvrp sweep`
// print the estimate when it is large and refuse a scene whose frames would not fit in this
// machine's memory (docs/scenes.md "What a frame costs", where the formula's constants were
// measured: peak RSS of `mvrp render --frame 0` from 1024^2 to 4096^2 pixels, within 10 %).
#pragma once

#include <string>

#include "sim/scene/scene.h"

namespace mvrp {

struct FrameCost {
  double bytes = 0;    // peak resident memory of a process rendering the scene
  double seconds = 0;  // one frame on one core of a 2024 x86 server (a rough guide: +-2x)
  long gl_pixels = 0;  // the image the GL draws (larger than the output with a barrel lens)
};
FrameCost EstimateFrameCost(const Scene& scene);

// A line for stderr when the frames are large ("" when not): "8192x8192 frames need about
// 5.7 GB of memory and about 11 s each (docs/scenes.md, What a frame costs)".
std::string FrameCostWarning(const Scene& scene);
// "" when the estimate fits in this machine's memory (MemTotal of /proc/meminfo; "" when that
// cannot be read), else the one-line refusal naming the camera key.
std::string CheckFrameCostFits(const Scene& scene);

}  // namespace mvrp
