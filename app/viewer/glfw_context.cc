#include "app/viewer/glfw_context.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace mvrp {
namespace {

// GLFW reports errors through a callback; keep the last one for the one-line message.
std::string& LastGlfwError() {
  static std::string last;
  return last;
}

void OnGlfwError(int code, const char* description) {
  LastGlfwError() = description ? description : ("GLFW error " + std::to_string(code));
}

}  // namespace

std::unique_ptr<GlfwContext> GlfwContext::Create(const GlfwContextOptions& options,
                                                 std::string* error, bool* no_display) {
  if (no_display) *no_display = false;
  glfwSetErrorCallback(OnGlfwError);
  LastGlfwError().clear();
  if (!glfwInit()) {
    if (no_display) *no_display = true;
    *error = "GLFW could not initialise (" +
             (LastGlfwError().empty() ? std::string("no reason given") : LastGlfwError()) + ")";
    return nullptr;
  }
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_RESIZABLE, options.resizable ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  GLFWwindow* window =
      glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!window) {
    *error = "GLFW could not open a window with a GL 3.3 core context (" +
             (LastGlfwError().empty() ? std::string("no reason given") : LastGlfwError()) + ")";
    glfwTerminate();
    return nullptr;
  }
  std::unique_ptr<GlfwContext> c(new GlfwContext(window));
  c->MakeCurrent();
  const std::string missing =
      c->gl_.Load([](const char* name,
                     void*) -> void* { return reinterpret_cast<void*>(glfwGetProcAddress(name)); },
                  nullptr);
  if (!missing.empty()) {
    *error = "GLFW: " + missing;
    return nullptr;
  }
  return c;
}

GlfwContext::~GlfwContext() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool GlfwContext::MakeCurrent() {
  glfwMakeContextCurrent(window_);
  return glfwGetCurrentContext() == window_;
}

void GlfwContext::SwapBuffers() { glfwSwapBuffers(window_); }

void GlfwContext::FramebufferSize(int* width, int* height) const {
  glfwGetFramebufferSize(window_, width, height);
}

}  // namespace mvrp
