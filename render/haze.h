// Range-dependent haze (Koschmieder): light from distance d keeps the fraction T = exp(-beta d) of
// its radiance and gains (1 - T) times the airlight colour, beta = -ln(0.05) / V for the
// meteorological visibility V (the range at which contrast falls to 5 %). The mesh's shader applies
// it per fragment with the fragment's distance; the lights are scaled by T at their distance. The
// sky is left as it is (it already is the horizon colour at the horizon).
#pragma once

#include <cmath>

#include "render/render_options.h"

namespace mvrp {

// beta in 1/m; 0 when haze is off.
inline double HazeExtinction(const HazeOptions& o) {
  return o.visibility_m > 0 ? -std::log(0.05) / o.visibility_m : 0.0;
}

inline double HazeTransmittance(const HazeOptions& o, double distance_m) {
  return std::exp(-HazeExtinction(o) * distance_m);
}

}  // namespace mvrp
