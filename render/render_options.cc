#include "render/render_options.h"

#include <sstream>

namespace mvrp {

std::string RenderOptions::Check() const {
  std::ostringstream e;
  if (mesh.empty())
    e << "render.mesh: expected a glTF file path";
  else if (msaa_samples < 0 || msaa_samples > 4 || msaa_samples == 3)
    e << "render.msaa_samples: expected 0, 1, 2 or 4, got " << msaa_samples;
  else if (!(beacon.radius_m > 0))
    e << "render.beacon.radius_m: expected a positive radius";
  else if (beacon.intensity < 0)
    e << "render.beacon.intensity: expected a non-negative value";
  else if (beacon.psf_sigma_px < 0)
    e << "render.beacon.psf_sigma_px: expected a non-negative sigma";
  else if (sensor.exposure < 0)
    e << "render.sensor.exposure: expected a non-negative gain";
  else if (!(sensor.gamma > 0))
    e << "render.sensor.gamma: expected a positive gamma";
  else if (sensor.noise_sigma < 0)
    e << "render.sensor.noise_sigma: expected a non-negative sigma";
  return e.str();
}

}  // namespace mvrp
