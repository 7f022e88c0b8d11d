// A current OpenGL context behind a small RAII interface (pyrender platforms/base.py, Magnum
// Windowless*Context), held by std::unique_ptr: neither copyable nor movable, because the
// renderer and the GL loader keep its address (tests/render/gl_math_test.cc checks this). The
// renderer never creates one: it is handed a context and draws through the GlApi the context
// loaded.
//
// OsMesaContext is the default, headless implementation: Mesa's llvmpipe through libOSMesa,
// GL 3.3+ core, no display needed. libOSMesa is opened at run time (dlopen) so that a machine
// without it gets a one-line error instead of a loader failure, and so that no binary links two
// GL libraries. MVRP_OSMESA_LIBRARY overrides the library path.
#pragma once

#include <memory>
#include <string>

#include "render/gl_api.h"

namespace mvrp {

class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread.
  virtual bool MakeCurrent() = 0;
  // The GL functions, loaded through this context.
  const GlApi& gl() const { return gl_; }
  // What the driver says it is ("llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile)
  // Mesa 22.3.6").
  std::string Description() const;

 protected:
  GlContext() = default;
  GlApi gl_;
};

// Mesa reads its settings from the environment, and some values crash libOSMesa inside
// OSMesaCreateContextAttribs with no message (GALLIUM_DRIVER=bogus, LP_NATIVE_VECTOR_WIDTH=7,
// MESA_GLSL_VERSION_OVERRIDE=100). "" when the environment is one the installed libOSMesa (Debian's
// gallium build: llvmpipe and softpipe) can create our context with, else a one-line error naming
// the variable, its value and what is allowed. OsMesaContext::Create calls it first.
std::string CheckOsMesaEnvironment();

// "" unless this process was forked from one that had already started OSMesa (created a context):
// llvmpipe's worker threads do not survive fork(), so any GL call in the child (on the parent's
// context or on a new one) would wait for them forever. Then a one-line error that says so and
// what to do instead (Python's multiprocessing: the 'spawn' or 'forkserver' start method).
// OsMesaContext::Create refuses with it, and the Python bindings check it before drawing.
std::string OsMesaForkError();

class OsMesaContext final : public GlContext {
 public:
  // Creates a GL 3.3+ core context and makes it current. nullptr and *error on failure (including
  // an environment that CheckOsMesaEnvironment rejects).
  static std::unique_ptr<OsMesaContext> Create(std::string* error);
  ~OsMesaContext() override;
  bool MakeCurrent() override;

 private:
  struct Impl;
  explicit OsMesaContext(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvrp
