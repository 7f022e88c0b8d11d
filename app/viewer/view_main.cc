// mvrp-view: the live viewer's executable (sim/viewer.h), run by `mvrp view ...` (which execs it
// with the arguments after "view") so that mvrp itself never links GLFW. Parses the command line
// (CLI11, included here and in main.cc alone) and calls RunViewer.
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/commands.h"
#include "app/viewer/viewer.h"
#include "util/output.h"

int main(int argc, char** argv) {
  mvrp::InstallInterruptHandlers();
  CLI::App app{
      "mvrp view: play the trajectory in a window with the pipeline's overlays "
      "(space play/pause, left/right step, tab next detector, s screenshot, q quit)"};
  app.name("mvrp view");
  mvrp::ViewerOptions o;
  app.add_option("scene", o.scene, "scene file (default: scenes/paper.yaml)");
  app.add_option("--set", o.overrides, "override a scene value: KEY=VALUE (repeatable)");
  app.add_option("--detector", o.detector, "detector shown first (tab cycles)")
      ->capture_default_str();
  app.add_option("--frames", o.frames, "with --screenshot: START:END[:STEP] (inclusive) or i,j,k");
  app.add_option("--screenshot", o.screenshot_dir,
                 "write DIR/view_FRAME.png for the frames (all without --frames) and exit");
  app.add_flag("--force", o.force, "replace an existing DIR");
  app.add_option("--fps", o.fps, "playback rate")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "mvrp view: " << mvrp::OneLine(e.what()) << " (see mvrp view --help)\n";
    return mvrp::kExitBadInput;
  }
  o.has_frames = app.count("--frames") > 0;
  return mvrp::RunViewer(o);
}
