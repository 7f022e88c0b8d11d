// What the renderer draws and how the sensor turns light into 8-bit pixels. Filled from the scene
// file's `render:` section by sim/; the renderer never reads files other than the mesh it is given.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace mvrp {

struct BeaconLightOptions {
  double radius_m = 0.25;  // radius of the emitting disc, metres
  double intensity = 1.5;  // peak radiance added to the pixel (1 = full scale before gain)
  Eigen::Vector3d color{1.0, 0.95, 0.85};
  double psf_sigma_px = 0.6;  // optics blur: the disc is convolved with a Gaussian of this sigma
};

struct SensorOptions {
  double exposure = 1.0;     // linear gain applied before gamma
  double gamma = 1.0;        // output = (gain * linear)^(1/gamma)
  double noise_sigma = 0.0;  // Gaussian read noise, 8-bit digital numbers
};

struct RenderOptions {
  std::string mesh;                 // glTF 2.0 file of the tanker (.glb or .gltf)
  int msaa_samples = 4;             // 0/1 = off, else 2 or 4 (llvmpipe offers 4 at most)
  double sun_azimuth_deg = 30.0;    // UAV frame: from +Y toward +X
  double sun_elevation_deg = 60.0;  // above the X-Y plane
  Eigen::Vector3d sun_color{0.85, 0.83, 0.78};
  Eigen::Vector3d ambient_color{0.78, 0.80, 0.86};  // sky and ground light on the hull
  Eigen::Vector3d sky_zenith{0.20, 0.38, 0.72};
  Eigen::Vector3d sky_horizon{0.62, 0.72, 0.84};
  Eigen::Vector3d hull_color{0.62, 0.64, 0.66};  // albedo where the mesh has no material
  bool draw_beacons = true;
  BeaconLightOptions beacon;
  SensorOptions sensor;

  std::string Check() const;  // "" when valid
};

}  // namespace mvrp
