// The live viewer (`mvrp view`, the mvrp-view executable): plays a scene's trajectory in a GLFW
// window with the pipeline's overlays (sim/overlay.h). Each frame is rendered by the same Renderer
// as the off-screen path, through a GlfwContext (render/glfw_context.h) handed to SceneRenderer;
// the renderer draws into its framebuffer objects and reads back, the overlays are drawn on that
// image on the CPU, and the result is uploaded to a texture and blitted into the window.
//
// The pipeline per frame is the sweep's: FrameTruth with the rendered visibility, the V channel,
// and one DetectorChain per detector, stepped through the frames in order from frame 0 (the chain
// starts from PriorPose at frame 0), so a frame's estimate is the one a sweep from frame 0 reports.
// Stepping back shows the stored results; switching detector (tab) runs the new chain up to the
// current frame. The V channels are kept (while they fit in 512 MB), so that costs no rendering.
//
// Keys: space play/pause, left/right step, tab (shift+tab) next (previous) detector, s save a
// screenshot (view_FRAME_DETECTOR.png in the working directory), q or escape quit.
//
// Non-interactive: with `screenshot_dir`, runs frames 0 .. the last of `frames` (all without it)
// through the same path in a hidden window, writes DIR/view_FRAME.png for each requested frame
// (a staged directory, see sim/output.h) and returns.
#pragma once

#include <string>
#include <vector>

namespace mvrp {

struct ViewerOptions {
  std::string scene;                   // "" = the default scene
  std::vector<std::string> overrides;  // --set KEY=VALUE (sim/scene.h LoadScene)
  std::string detector = "fast";       // first detector shown
  std::string frames;                  // --frames RANGE (screenshot mode only)
  bool has_frames = false;             // --frames was given (then "" is an error)
  std::string screenshot_dir;          // --screenshot DIR: non-interactive
  bool force = false;                  // replace an existing DIR
  double fps = 15;                     // playback rate (at most; frames are processed as they come)
};

// The exit status: 0, 2 on bad input, 1 on a run-time failure (no display included); errors are
// one line on stderr, prefixed "mvrp view: ".
int RunViewer(const ViewerOptions& options);

}  // namespace mvrp
