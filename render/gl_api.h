// The OpenGL 3.3 core functions the renderer uses, loaded through the current context's
// GetProcAddress. Nothing links libGL or libOSMesa's gl* symbols directly: the off-screen (OSMesa)
// and windowed (GLFW) paths share this table, and one binary never mixes two GL libraries.
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace mvrp {

// clang-format off
#define MVRP_GL_FUNCTIONS(X) \
  X(PFNGLGETERRORPROC, GetError) \
  X(PFNGLGETSTRINGPROC, GetString) \
  X(PFNGLVIEWPORTPROC, Viewport) \
  X(PFNGLSCISSORPROC, Scissor) \
  X(PFNGLCLEARCOLORPROC, ClearColor) \
  X(PFNGLCLEARPROC, Clear) \
  X(PFNGLENABLEPROC, Enable) \
  X(PFNGLDISABLEPROC, Disable) \
  X(PFNGLBLENDFUNCPROC, BlendFunc) \
  X(PFNGLDEPTHMASKPROC, DepthMask) \
  X(PFNGLDEPTHFUNCPROC, DepthFunc) \
  X(PFNGLREADPIXELSPROC, ReadPixels) \
  X(PFNGLPIXELSTOREIPROC, PixelStorei) \
  X(PFNGLREADBUFFERPROC, ReadBuffer) \
  X(PFNGLFINISHPROC, Finish) \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers) \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer) \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer) \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus) \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers) \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers) \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer) \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage) \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers) \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer) \
  X(PFNGLCREATESHADERPROC, CreateShader) \
  X(PFNGLSHADERSOURCEPROC, ShaderSource) \
  X(PFNGLCOMPILESHADERPROC, CompileShader) \
  X(PFNGLGETSHADERIVPROC, GetShaderiv) \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog) \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram) \
  X(PFNGLATTACHSHADERPROC, AttachShader) \
  X(PFNGLLINKPROGRAMPROC, LinkProgram) \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv) \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog) \
  X(PFNGLDELETESHADERPROC, DeleteShader) \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram) \
  X(PFNGLUSEPROGRAMPROC, UseProgram) \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation) \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv) \
  X(PFNGLUNIFORM3FPROC, Uniform3f) \
  X(PFNGLUNIFORM4FPROC, Uniform4f) \
  X(PFNGLUNIFORM1FPROC, Uniform1f) \
  X(PFNGLUNIFORM2FPROC, Uniform2f) \
  X(PFNGLUNIFORM1IPROC, Uniform1i) \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays) \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray) \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays) \
  X(PFNGLGENBUFFERSPROC, GenBuffers) \
  X(PFNGLBINDBUFFERPROC, BindBuffer) \
  X(PFNGLBUFFERDATAPROC, BufferData) \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers) \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer) \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray) \
  X(PFNGLDRAWELEMENTSPROC, DrawElements) \
  X(PFNGLDRAWARRAYSPROC, DrawArrays) \
  X(PFNGLGETINTEGERVPROC, GetIntegerv) \
  X(PFNGLBLENDEQUATIONPROC, BlendEquation) \
  X(PFNGLGENTEXTURESPROC, GenTextures) \
  X(PFNGLBINDTEXTUREPROC, BindTexture) \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D) \
  X(PFNGLTEXSUBIMAGE2DPROC, TexSubImage2D) \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri) \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures) \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D) \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture) \
  X(PFNGLGENERATEMIPMAPPROC, GenerateMipmap) \
  X(PFNGLCULLFACEPROC, CullFace) \
  X(PFNGLFRONTFACEPROC, FrontFace) \
  X(PFNGLVERTEXATTRIB4FPROC, VertexAttrib4f)
// clang-format on

struct GlApi {
#define MVRP_GL_MEMBER(type, name) type name = nullptr;
  MVRP_GL_FUNCTIONS(MVRP_GL_MEMBER)
#undef MVRP_GL_MEMBER

  using GetProc = void* (*)(const char* name, void* user);
  // Loads every function ("gl" + name) through get_proc; "" on success, else the missing one.
  std::string Load(GetProc get_proc, void* user);
};

}  // namespace mvrp
