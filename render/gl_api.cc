#include "render/gl_api.h"

namespace mvrp {

std::string GlApi::Load(GetProc get_proc, void* user) {
#define MVRP_GL_LOAD(type, name)                             \
  name = reinterpret_cast<type>(get_proc("gl" #name, user)); \
  if (!name) return "the GL context does not provide gl" #name;
  MVRP_GL_FUNCTIONS(MVRP_GL_LOAD)
#undef MVRP_GL_LOAD
  return "";
}

}  // namespace mvrp
