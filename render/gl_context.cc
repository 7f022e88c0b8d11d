#include "render/gl_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace mvrp {

std::string GlContext::Description() const {
  if (!gl_.GetString) return "";
  const auto* renderer = reinterpret_cast<const char*>(gl_.GetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(gl_.GetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
}

namespace {

// An environment value as a message shows it: at most 40 bytes, non-printable bytes as \xHH.
std::string ShownEnv(const char* v) {
  std::string o;
  size_t i = 0;
  for (; v[i] && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(v[i]);
    if (c < 0x20 || c >= 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  if (v[i]) o += "...";
  return "'" + o + "'";
}

// "MAJOR.MINOR" at the start of `v` as MAJOR * 10 + MINOR (-1 when it is not that).
int GlVersionOf(const std::string& v, size_t* used) {
  if (v.size() < 3 || !std::isdigit(static_cast<unsigned char>(v[0])) || v[1] != '.' ||
      !std::isdigit(static_cast<unsigned char>(v[2])))
    return -1;
  *used = 3;
  return (v[0] - '0') * 10 + (v[2] - '0');
}

}  // namespace

std::string CheckOsMesaEnvironment() {
  if (const char* d = std::getenv("GALLIUM_DRIVER"); d && *d) {
    if (std::strcmp(d, "llvmpipe") != 0 && std::strcmp(d, "softpipe") != 0)
      return std::string("GALLIUM_DRIVER=") + ShownEnv(d) +
             " is not a driver of libOSMesa (expected llvmpipe or softpipe, or unset it)";
  }
  if (const char* w = std::getenv("LP_NATIVE_VECTOR_WIDTH"); w && *w) {
    if (std::strcmp(w, "128") != 0 && std::strcmp(w, "256") != 0)
      return std::string("LP_NATIVE_VECTOR_WIDTH=") + ShownEnv(w) +
             " would crash llvmpipe (expected 128 or 256, or unset it)";
  }
  if (const char* g = std::getenv("MESA_GL_VERSION_OVERRIDE"); g && *g) {
    const std::string v = g;
    size_t used = 0;
    const int ver = GlVersionOf(v, &used);
    const std::string rest = ver >= 0 ? v.substr(used) : "";
    if (ver < 33 || (rest != "" && rest != "FC" && rest != "COMPAT"))
      return "MESA_GL_VERSION_OVERRIDE=" + ShownEnv(g) +
             " cannot give a GL 3.3 core context (expected 3.3 or higher, e.g. 4.5, or unset it)";
  }
  if (const char* g = std::getenv("MESA_GLSL_VERSION_OVERRIDE"); g && *g) {
    char* end = nullptr;
    const long v = std::strtol(g, &end, 10);
    if (*end != '\0' || end == g || v < 330 || v > 999)
      return std::string("MESA_GLSL_VERSION_OVERRIDE=") + ShownEnv(g) +
             " is not a GLSL version the shaders can use (expected 330 or higher, or unset it)";
  }
  if (const char* e = std::getenv("MESA_EXTENSION_OVERRIDE"); e && std::strchr(e, '-'))
    return std::string("MESA_EXTENSION_OVERRIDE=") + ShownEnv(e) +
           " disables GL extensions, which can crash the renderer (unset it, or only add ones)";
  return "";
}

namespace {
// The process that started OSMesa (0: none yet).
std::atomic<pid_t> g_osmesa_pid{0};
}  // namespace

std::string OsMesaForkError() {
  const pid_t started = g_osmesa_pid.load();
  if (started == 0 || started == ::getpid()) return "";
  return "the renderer cannot draw in this process (" + std::to_string(::getpid()) +
         "): it was forked from process " + std::to_string(started) +
         " after that one started OSMesa, whose worker threads do not survive fork(); render in "
         "processes started with multiprocessing's 'spawn' or 'forkserver' method "
         "(multiprocessing.get_context('spawn')), or fork before the first render";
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
    // In a forked child the context's threads are gone: destroying it would wait for them. The
    // child's copy is left to the process's exit.
    if (!OsMesaForkError().empty()) return;
    if (ctx && destroy) destroy(ctx);
    if (lib) dlclose(lib);
  }
};

std::unique_ptr<OsMesaContext> OsMesaContext::Create(std::string* error) {
  if (std::string e = OsMesaForkError(); !e.empty()) {
    *error = e;
    return nullptr;
  }
  if (std::string e = CheckOsMesaEnvironment(); !e.empty()) {
    *error = "OSMesa: " + e;
    return nullptr;
  }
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
  pid_t none = 0;
  g_osmesa_pid.compare_exchange_strong(none, ::getpid());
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
