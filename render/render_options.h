// What the renderer draws and how the sensor turns light into 8-bit pixels. Filled from the scene
// file's `render:` section by sim/; the renderer never reads files other than the mesh it is given.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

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

// Impairments (all off by default; each stage is described in the header that implements it).
struct HazeOptions {        // render/haze.h: extinction toward the airlight colour with range
  double visibility_m = 0;  // meteorological range (5 % contrast); 0 = off
  Eigen::Vector3d color{0.62, 0.72, 0.84};  // airlight (normally the horizon colour)
};
struct GlareOptions {       // render/optics.h: veiling glare, sun disc and lens-flare ghosts
  double veil = 0;          // veiling-glare radiance next to the sun; 0 = off
  double halo_deg = 3.0;    // angular half width of the veil (Lorentzian in angle)
  double sun_radiance = 0;  // radiance of the sun's disc when it is in the image; 0 = not drawn
  double flare = 0;         // radiance of the ghosts along the line sun-principal point; 0 = off
};
struct VignettingOptions {  // render/optics.h: natural vignetting, cos^4 of the field angle
  double strength = 0;      // 0 = off, 1 = the full cos^4 law
};
struct BloomOptions {      // render/optics.h: charge above full well spills into neighbours
  double full_well = 1.0;  // charge (after gain, 1 = full scale) where a pixel saturates
  double spill = 0;        // fraction of the excess that leaves the pixel; 0 = off
  double sigma_px = 1.5;   // horizontal spread of the spilled charge
  double streak_px = 4.0;  // vertical spread (charge runs along the columns)
};
struct AutoExposureOptions {  // render/auto_exposure.h: exposure loop with a lag
  bool enabled = false;
  double target = 0.35;                     // mean linear level (after gain) the loop drives toward
  double time_constant_s = 0.5;             // first-order lag of the loop
  double min_gain = 0.05, max_gain = 20.0;  // range of the loop's gain (times sensor.exposure)
};
struct MotionBlurOptions {  // the frame integrates sub-frame poses over the exposure
  double exposure_s = 0;    // exposure time; 0 = off
  int samples = 5;          // sub-frame poses (odd: the centre pose is one of them)
  bool hull = true;         // false: only the lights are integrated (the hull at the centre pose)
};

// A light on the tanker that is not a beacon: navigation lights (steady) and anti-collision
// strobes (flash_hz > 0: on for flash_s from phase_s every 1 / flash_hz seconds). sim/ decides
// per frame which are lit and hands them to the renderer as RenderLight.
struct LightSpec {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // tanker frame, metres
  Eigen::Vector3d color{1, 1, 1};
  double intensity = 1.5;
  double radius_m = 0.15;
  double flash_hz = 0;    // 0 = steady
  double flash_s = 0.05;  // duration of one flash
  double phase_s = 0;     // time of the first flash
};
// A beacon that misbehaves: failed (no light: not drawn, visible = 0 in the truth) or flickering
// (radiance scaled by 1 - depth (0.5 + 0.5 sin(2 pi flicker_hz t)); still a visible beacon).
// A fault may be limited to a window of trajectory frames [first_frame, last_frame] (an outage:
// every beacon failed for a stretch of the approach, e.g. scenes/dropout.yaml).
struct BeaconFault {
  int beacon = 0;  // index into the scene's beacon list
  bool failed = true;
  int first_frame = 0, last_frame = 2147483647;
  double flicker_hz = 0;
  double depth = 1.0;
};

struct RollingShutterOptions {  // rows are read out one after another over readout_s
  double readout_s = 0;         // top row to bottom row; 0 = global shutter
  int bands = 32;  // rows are grouped in this many bands, each rendered at its own pose
};

// How the hull is shaded. kLambert: diffuse only (sun and sky ambient) with the base colour
// (factor x texture), every face two-sided; what the paper reproduction uses. kPbr: glTF 2.0's
// metallic-roughness BRDF (the specification's Appendix B, as the Khronos sample viewer: GGX
// distribution, height-correlated Smith visibility, Schlick Fresnel) for the sun, the sky
// gradient for the ambient and its reflections, with normal, occlusion and emissive maps.
enum class Shading { kLambert, kPbr };

struct RenderOptions {
  std::string mesh;  // glTF 2.0 file of the tanker (.glb or .gltf)
  Shading shading = Shading::kLambert;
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
  HazeOptions haze;
  GlareOptions glare;
  VignettingOptions vignetting;
  BloomOptions bloom;
  AutoExposureOptions auto_exposure;
  MotionBlurOptions motion_blur;
  RollingShutterOptions rolling_shutter;
  int jpeg_quality = 0;         // render/jpeg.h: JPEG compression at this quality (1..100); 0 = off
  double frame_rate_hz = 25.0;  // frame k is taken at t = k / frame_rate_hz (blur, strobes, AE)
  std::vector<LightSpec> lights;
  std::vector<BeaconFault> beacon_faults;

  std::string Check() const;  // "" when valid
};

}  // namespace mvrp
