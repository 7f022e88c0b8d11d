// A GL 3.3 core context with a window (GLFW), behind the same GlContext interface as the
// off-screen OsMesaContext: the Renderer draws into its own framebuffer objects through the GlApi
// this context loaded (glfwGetProcAddress), whatever context it is handed. The window's default
// framebuffer is for showing a finished image (the live viewer, sim/viewer.h).
//
// GLFW 3.3 opens libGL itself at run time, so a binary that links GLFW links no GL library; still,
// only the mvrp-view executable links GLFW (mvrp stays headless). One GlfwContext per process: it
// initialises GLFW on creation and terminates it on destruction.
#pragma once

#include <memory>
#include <string>

#include "render/gl_context.h"

struct GLFWwindow;

namespace mvrp {

struct GlfwContextOptions {
  int width = 640, height = 480;  // window size in screen coordinates
  std::string title = "mvrp";
  bool visible = true;  // false: a hidden window (scripted screenshots)
  bool resizable = true;
};

class GlfwContext final : public GlContext {
 public:
  // Initialises GLFW, opens the window with a GL 3.3 core context and makes it current. nullptr
  // and *error (one line) on failure; *no_display (may be null) tells a missing or unusable
  // display (glfwInit failed) from a display that cannot give a 3.3 core context.
  static std::unique_ptr<GlfwContext> Create(const GlfwContextOptions& options, std::string* error,
                                             bool* no_display = nullptr);
  ~GlfwContext() override;
  bool MakeCurrent() override;

  GLFWwindow* window() const { return window_; }
  void SwapBuffers();
  // Size of the default framebuffer in pixels (differs from the window size on HiDPI screens).
  void FramebufferSize(int* width, int* height) const;

 private:
  explicit GlfwContext(GLFWwindow* window) : window_(window) {}
  GLFWwindow* window_ = nullptr;
};

}  // namespace mvrp
