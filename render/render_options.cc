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
  else if (haze.visibility_m < 0)
    e << "render.haze.visibility_m: expected a non-negative range (0 = off)";
  else if (glare.veil < 0 || glare.sun_radiance < 0 || glare.flare < 0 || !(glare.halo_deg > 0))
    e << "render.glare: expected non-negative radiances and a positive halo_deg";
  else if (!(vignetting.strength >= 0 && vignetting.strength <= 1))
    e << "render.vignetting.strength: expected a value in [0, 1]";
  else if (!(bloom.full_well > 0) || !(bloom.spill >= 0 && bloom.spill <= 1) ||
           bloom.sigma_px < 0 || bloom.streak_px < 0)
    e << "render.bloom: expected full_well > 0, spill in [0, 1], non-negative spreads";
  else if (auto_exposure.enabled &&
           (!(auto_exposure.target > 0) || !(auto_exposure.time_constant_s >= 0) ||
            !(auto_exposure.min_gain > 0) || !(auto_exposure.max_gain >= auto_exposure.min_gain)))
    e << "render.auto_exposure: expected target > 0, time_constant_s >= 0, 0 < min_gain <= "
         "max_gain";
  else if (motion_blur.exposure_s < 0 || motion_blur.samples < 1 || motion_blur.samples % 2 == 0)
    e << "render.motion_blur: expected exposure_s >= 0 and an odd number of samples";
  else if (rolling_shutter.readout_s < 0 || rolling_shutter.bands < 1)
    e << "render.rolling_shutter: expected readout_s >= 0 and at least 1 band";
  else if (jpeg_quality < 0 || jpeg_quality > 100)
    e << "render.jpeg_quality: expected 0 (off) or a quality in [1, 100]";
  return e.str();
}

}  // namespace mvrp
