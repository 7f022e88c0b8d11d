#include "render/gl_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstdlib>
#include <vector>

namespace mvrp {

std::string GlContext::Description() const {
  if (!gl_.GetString) return "";
  const auto* renderer = reinterpret_cast<const char*>(gl_.GetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(gl_.GetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
}

struct OsMesaContext::Impl {
  using CreateAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
  using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  using DestroyFn = void (*)(OSMesaContext);
  using GetProcFn = OSMESAproc (*)(const char*);

  void* lib = nullptr;
  OSMesaContext ctx = nullptr;
  MakeCurrentFn make_current = nullptr;
  DestroyFn destroy = nullptr;
  GetProcFn get_proc = nullptr;
  // The default framebuffer is never drawn to (the renderer uses its own framebuffer objects),
  // so a single pixel suffices.
  std::vector<unsigned char> pixel = std::vector<unsigned char>(16, 0);

  ~Impl() {
    if (ctx && destroy) destroy(ctx);
    if (lib) dlclose(lib);
  }
};

std::unique_ptr<OsMesaContext> OsMesaContext::Create(std::string* error) {
  auto impl = std::make_unique<Impl>();
  std::vector<std::string> names;
  if (const char* env = std::getenv("MVRP_OSMESA_LIBRARY"))
    names.push_back(env);
  else
    names = {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"};
  std::string why;
  for (const auto& n : names) {
    // RTLD_NODELETE: dlclose leaves the library mapped, so that LeakSanitizer can still name it
    // at exit (tests/lsan.supp suppresses leaks inside libOSMesa).
    impl->lib = dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (impl->lib) break;
    const char* e = dlerror();
    why = e ? e : n;
  }
  if (!impl->lib) {
    *error = "OSMesa is not available (" + why + "); install libosmesa6 (scripts/install-deps.sh)";
    return nullptr;
  }
  auto create =
      reinterpret_cast<Impl::CreateAttribsFn>(dlsym(impl->lib, "OSMesaCreateContextAttribs"));
  impl->make_current = reinterpret_cast<Impl::MakeCurrentFn>(dlsym(impl->lib, "OSMesaMakeCurrent"));
  impl->destroy = reinterpret_cast<Impl::DestroyFn>(dlsym(impl->lib, "OSMesaDestroyContext"));
  impl->get_proc = reinterpret_cast<Impl::GetProcFn>(dlsym(impl->lib, "OSMesaGetProcAddress"));
  if (!create || !impl->make_current || !impl->destroy || !impl->get_proc) {
    *error = "the OSMesa library lacks OSMesaCreateContextAttribs (Mesa 12 or newer is needed)";
    return nullptr;
  }
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl->ctx = create(attribs, nullptr);
  if (!impl->ctx) {
    *error = "OSMesa could not create a GL 3.3 core context";
    return nullptr;
  }
  std::unique_ptr<OsMesaContext> c(new OsMesaContext(std::move(impl)));
  if (!c->MakeCurrent()) {
    *error = "OSMesaMakeCurrent failed";
    return nullptr;
  }
  const std::string missing = c->gl_.Load(
      [](const char* name, void* user) -> void* {
        return reinterpret_cast<void*>(static_cast<Impl*>(user)->get_proc(name));
      },
      c->impl_.get());
  if (!missing.empty()) {
    *error = "OSMesa: " + missing;
    return nullptr;
  }
  return c;
}

OsMesaContext::OsMesaContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OsMesaContext::~OsMesaContext() = default;

bool OsMesaContext::MakeCurrent() {
  return impl_->make_current(impl_->ctx, impl_->pixel.data(), GL_UNSIGNED_BYTE, 1, 1);
}

}  // namespace mvrp
