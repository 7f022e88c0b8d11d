#include "render/renderer.h"

#include "render/lens_remap.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <random>
#include <thread>

#include "render/auto_exposure.h"
#include "render/gl_math.h"
#include "render/haze.h"
#include "render/jpeg.h"
#include "render/optics.h"

namespace mvrp {
namespace {

constexpr double kNear = 0.5, kFar = 5000.0;

// Runs f(r0, r1) over rows [0, H / 2) here and [H / 2, H) on a second thread (a CPU stage after
// the GL passes, while llvmpipe's threads wait). Row by row the same work, so the same
// bytes.
template <class F>
void OnTwoThreads(int H, const F& f) {
  std::thread second([&] { f(H / 2, H); });
  f(0, H / 2);
  second.join();
}

const char* kSkyVs = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
})";

const char* kSkyFs = R"(#version 330 core
uniform vec4 u_intr;   // fx, fy, cx, cy
uniform float u_height;
uniform vec3 u_up, u_zenith, u_horizon;
out vec4 color;
void main() {
  float u = gl_FragCoord.x - 0.5, v = u_height - gl_FragCoord.y - 0.5;
  vec3 d = normalize(vec3((u - u_intr.z) / u_intr.x, (v - u_intr.w) / u_intr.y, 1.0));
  float e = dot(d, u_up);
  vec3 c = e > 0.0 ? mix(u_horizon, u_zenith, pow(e, 0.6)) : u_horizon * (1.0 + 0.5 * e);
  color = vec4(c, 1.0);
})";

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec3 a_col;
layout(location = 3) in vec2 a_uv0;
layout(location = 4) in vec2 a_uv1;
layout(location = 5) in vec4 a_tan;
uniform mat4 u_clip_from_tanker;
uniform mat4 u_camera_from_tanker;
out vec3 v_nrm;
out vec3 v_col;
out vec3 v_pos;
out vec2 v_uv0;
out vec2 v_uv1;
out vec4 v_tan;
void main() {
  v_pos = (u_camera_from_tanker * vec4(a_pos, 1.0)).xyz;
  v_nrm = mat3(u_camera_from_tanker) * a_nrm;
  v_col = a_col;
  v_uv0 = a_uv0;
  v_uv1 = a_uv1;
  v_tan = vec4(mat3(u_camera_from_tanker) * a_tan.xyz, a_tan.w);
  gl_Position = u_clip_from_tanker * vec4(a_pos, 1.0);
})";

// What both mesh shaders share: the inputs, the material's texture slots (0 base colour, 1
// metallic-roughness, 2 normal, 3 occlusion, 4 emissive; each with its TEXCOORD set and
// KHR_texture_transform rows), the base colour and the alpha modes. Which textures a material has
// and its alpha mode are compile-time features (HAS_BASE, HAS_MR, HAS_NORMAL, HAS_OCCLUSION,
// OCCLUSION_IN_MR, HAS_EMISSIVE, ALPHA_MASK, ALPHA_BLEND; one programme per combination in use,
// as the Khronos sample viewer does): llvmpipe then runs no code for absent maps, and only masked
// materials have a discard (which turns its early depth test off).
const char* kMaterialGlsl = R"(
in vec3 v_nrm;
in vec3 v_col;
in vec3 v_pos;
in vec2 v_uv0;
in vec2 v_uv1;
in vec4 v_tan;
uniform sampler2D u_base_tex, u_mr_tex, u_normal_tex, u_occlusion_tex, u_emissive_tex;
uniform int u_set[5];
uniform vec3 u_xf0[5], u_xf1[5];
uniform float u_base_alpha, u_alpha_cutoff;
uniform vec3 u_sun, u_sun_color, u_ambient, u_up;
uniform float u_haze_beta;  // render/haze.h; 0 = off
uniform vec3 u_airlight;
out vec4 color;
vec2 SlotUv(int i) {
  vec3 uv = vec3(u_set[i] == 1 ? v_uv1 : v_uv0, 1.0);
  return vec2(dot(u_xf0[i], uv), dot(u_xf1[i], uv));
}
// The base colour (factor x COLOR_0 x texture); discards what the alpha mask cuts away.
vec4 BaseColor() {
  vec4 b = vec4(v_col, u_base_alpha);
#ifdef HAS_BASE
  b *= texture(u_base_tex, SlotUv(0));
#endif
#ifdef ALPHA_MASK
  if (b.a < u_alpha_cutoff) discard;
#endif
  return b;
}
vec4 Output(vec3 c, float alpha) {
  if (u_haze_beta > 0.0) c = mix(u_airlight, c, exp(-u_haze_beta * length(v_pos)));
#ifdef ALPHA_BLEND
  return vec4(c, alpha);
#else
  return vec4(c, 1.0);
#endif
}
)";

// Lambert with sun and a hemispherical sky/ground ambient; two-sided (normals face the camera).
// Without a base colour texture (the shipped tanker) the arithmetic is the paper scene's since
// the first release, so its images do not move.
const char* kMeshFs = R"(
void main() {
  vec4 base = BaseColor();
  vec3 n = normalize(v_nrm);
  if (dot(n, v_pos) > 0.0) n = -n;
  float sky = 0.5 + 0.5 * dot(n, u_up);
  vec3 light = u_ambient * (0.6 + 0.4 * sky) + u_sun_color * max(dot(n, u_sun), 0.0);
#ifdef HAS_BASE
  vec3 c = base.rgb * light;
#else
  vec3 c = v_col * light;
#endif
  color = Output(c, base.a);
})";

// glTF 2.0 metallic-roughness (the specification's Appendix B, as the Khronos sample viewer):
// f = (1 - F) c_diff / pi + F D V with GGX D, height-correlated Smith V and Schlick F, lit by the
// sun (irradiance pi * sun_color, so that a white Lambert surface is as bright as in kMeshFs), by
// the sky ambient on the diffuse part (kMeshFs's hemisphere), and by the sky gradient itself
// reflected into the specular part (Karis's analytic approximation of the split-sum BRDF
// integral, the reflected direction bent toward the normal with roughness). Occlusion scales the
// ambient terms; emissive is added. Normal maps use the TANGENT attribute when the file has one,
// else the tangent from the screen-space derivatives of position and texture coordinate, with the
// bitangent cross(normal, tangent), as the sample viewer does. Roughness is held at 0.07 or more:
// the sun's disc (0.53 deg) is never a point.
const char* kPbrFs = R"(
uniform float u_metallic, u_roughness, u_normal_scale, u_occlusion_strength;
uniform vec3 u_emissive, u_zenith, u_horizon;
const float kPi = 3.14159265;
vec3 Sky(vec3 d) {
  float e = dot(d, u_up);
  return e > 0.0 ? mix(u_horizon, u_zenith, pow(e, 0.6)) : u_horizon * (1.0 + 0.5 * e);
}
vec3 EnvBrdf(vec3 f0, float r, float n_v) {
  const vec4 c0 = vec4(-1.0, -0.0275, -0.572, 0.022);
  const vec4 c1 = vec4(1.0, 0.0425, 1.04, -0.04);
  vec4 q = r * c0 + c1;
  float a = min(q.x * q.x, exp2(-9.28 * n_v)) * q.x + q.y;
  vec2 ab = vec2(-1.04, 1.04) * a + q.zw;
  return f0 * ab.x + ab.y;
}
void main() {
  vec4 base = BaseColor();
  vec3 v = normalize(-v_pos);
  vec3 ng0 = normalize(v_nrm);
  float side = dot(ng0, v) < 0.0 ? -1.0 : 1.0;  // the side the camera sees
  vec3 ng = side * ng0;
  vec3 n = ng;
#ifdef HAS_NORMAL
  {
    vec2 uv = SlotUv(2);
    vec3 t;
    float w = 1.0;
    if (v_tan.w != 0.0) {
      t = v_tan.xyz;
      w = v_tan.w;
    } else {  // the sample viewer's tangent from derivatives
      vec2 duv1 = dFdx(uv), duv2 = dFdy(uv);
      float det = duv1.x * duv2.y - duv2.x * duv1.y;
      t = (duv2.y * dFdx(v_pos) - duv1.y * dFdy(v_pos)) / (det != 0.0 ? det : 1.0);
    }
    t -= ng0 * dot(ng0, t);
    if (dot(t, t) < 1e-24) t = abs(ng0.x) < 0.9 ? cross(ng0, vec3(1, 0, 0)) : cross(ng0, vec3(0, 1, 0));
    t = normalize(t);
    vec3 b = cross(ng0, t) * w;  // +Y of the normal texture
    t *= side;
    b *= side;
    vec3 tn = texture(u_normal_tex, uv).xyz * 2.0 - 1.0;
    tn.xy *= u_normal_scale;
    vec3 mapped = mat3(t, b, ng) * tn;
    if (dot(mapped, mapped) > 1e-12) n = normalize(mapped);
  }
#endif
  float metal = u_metallic, rough = u_roughness;
#ifdef HAS_MR
  vec4 mr = texture(u_mr_tex, SlotUv(1));
  rough *= mr.g;
  metal *= mr.b;
#endif
  rough = clamp(rough, 0.07, 1.0);
  float a2 = rough * rough * rough * rough;  // alpha = roughness^2
  vec3 f0 = mix(vec3(0.04), base.rgb, metal);
  vec3 c_diff = mix(base.rgb, vec3(0.0), metal);
  vec3 l = u_sun;
  float n_l = max(dot(n, l), 0.0), n_v = max(dot(n, v), 1e-4);
  vec3 c = vec3(0.0);
  if (n_l > 0.0) {
    vec3 h = normalize(l + v);
    float n_h = max(dot(n, h), 0.0), v_h = max(dot(v, h), 0.0);
    float q = 1.0 - v_h, q2 = q * q;
    vec3 f = f0 + (1.0 - f0) * (q2 * q2 * q);
    float d = n_h * n_h * (a2 - 1.0) + 1.0;
    float dist = a2 / (kPi * d * d);
    float vis_den =
        n_l * sqrt(n_v * n_v * (1.0 - a2) + a2) + n_v * sqrt(n_l * n_l * (1.0 - a2) + a2);
    float vis = vis_den > 0.0 ? 0.5 / vis_den : 0.0;
    c += u_sun_color * kPi * n_l * ((1.0 - f) * c_diff / kPi + f * dist * vis);
  }
  float ao = 1.0;
#if defined(OCCLUSION_IN_MR)
  ao = 1.0 + u_occlusion_strength * (mr.r - 1.0);  // the same texel as metallic-roughness
#elif defined(HAS_OCCLUSION)
  ao = 1.0 + u_occlusion_strength * (texture(u_occlusion_tex, SlotUv(3)).r - 1.0);
#endif
  float sky = 0.5 + 0.5 * dot(n, u_up);
  vec3 r = reflect(-v, n);
  vec3 env = Sky(normalize(mix(r, n, rough * rough)));
  c += ao * (c_diff * u_ambient * (0.6 + 0.4 * sky) + env * EnvBrdf(f0, rough, n_v));
  vec3 e = u_emissive;
#ifdef HAS_EMISSIVE
  e *= texture(u_emissive_tex, SlotUv(4)).rgb;
#endif
  color = Output(c + e, base.a);
})";

const char* kBeaconVs = R"(#version 330 core
uniform vec4 u_rect;  // NDC x0, y0, x1, y1
void main() {
  vec2 c = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  gl_Position = vec4(mix(u_rect.xy, u_rect.zw, c), 0.0, 1.0);
})";

// Disc of radius u_radius convolved with a Gaussian of u_sigma (radial erfc profile).
const char* kBeaconFs = R"(#version 330 core
uniform vec2 u_center;  // window coordinates of the exact projection
uniform float u_radius, u_sigma;
uniform vec3 u_color;
out vec4 color;
float erfc_approx(float x) {  // Abramowitz & Stegun 7.1.26, |error| < 1.5e-7
  float z = abs(x), t = 1.0 / (1.0 + 0.3275911 * z);
  float y = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
  float r = y * exp(-z * z);
  return x >= 0.0 ? r : 2.0 - r;
}
void main() {
  float d = length(gl_FragCoord.xy - u_center);
  float a = 0.5 * erfc_approx((d - u_radius) / (1.41421356 * max(u_sigma, 1e-3)));
  color = vec4(u_color * a, 0.0);
})";

}  // namespace

double LinearDepth(double d, double n, double f) {
  if (d >= 1.0) return 0.0;
  return 2.0 * n * f / ((f + n) - (2.0 * d - 1.0) * (f - n));
}

struct Renderer::Gpu {
  const GlApi* gl = nullptr;
  GLuint sky = 0, beacon = 0;
  Shading shading = Shading::kLambert;
  // The mesh programmes by feature key (KeyOf; kMaterialGlsl's compile-time features).
  std::map<int, GLuint> programs;
  GLuint empty_vao = 0;
  // A mesh on the GPU: its vertex arrays and its runs of triangles (each with a material of the
  // main mesh's table), opaque and masked runs first, blended ones last.
  struct Geometry {
    GLuint vao = 0, vbo[6] = {0, 0, 0, 0, 0, 0}, ibo = 0;
    std::vector<Submesh> runs;
    std::vector<GLuint> programs;  // each run's programme (ProgramOf its material's key)
  };
  Geometry mesh;
  std::vector<Geometry> parts;
  std::vector<MeshMaterial> materials;
  // GL textures by (texture index, sRGB): base colour and emissive are sRGB-encoded, the others
  // linear, and one texture may serve both.
  std::map<std::pair<int, bool>, GLuint> textures;
  GLuint white = 0;  // bound to every unused unit
  GLuint fbo_draw = 0, fbo_resolve = 0, rb[4] = {0, 0, 0, 0};
  bool msaa = false;

  ~Gpu() {
    if (!gl) return;
    if (sky) gl->DeleteProgram(sky);
    for (const auto& kv : programs) gl->DeleteProgram(kv.second);
    if (beacon) gl->DeleteProgram(beacon);
    if (empty_vao) gl->DeleteVertexArrays(1, &empty_vao);
    for (Geometry* m : All()) {
      gl->DeleteBuffers(6, m->vbo);
      if (m->ibo) gl->DeleteBuffers(1, &m->ibo);
      if (m->vao) gl->DeleteVertexArrays(1, &m->vao);
    }
    for (const auto& kv : textures) gl->DeleteTextures(1, &kv.second);
    if (white) gl->DeleteTextures(1, &white);
    if (fbo_draw) gl->DeleteFramebuffers(1, &fbo_draw);
    if (fbo_resolve) gl->DeleteFramebuffers(1, &fbo_resolve);
    gl->DeleteRenderbuffers(4, rb);
  }
  std::vector<Geometry*> All() {
    std::vector<Geometry*> v{&mesh};
    for (Geometry& p : parts) v.push_back(&p);
    return v;
  }

  GLint U(GLuint p, const char* name) const { return gl->GetUniformLocation(p, name); }

  // The feature key of a run's material: which of its textures exist on the GPU, and its alpha
  // mode (the Lambert shading reads the base colour texture alone).
  enum Feature {
    kBase = 1,
    kMr = 2,
    kNormal = 4,
    kOcclusion = 8,
    kOcclusionInMr = 16,
    kEmissive = 32,
    kMask = 64,
    kBlend = 128
  };
  int KeyOf(int material) const;
  // Compiles the programme of a key (once); 0 and *error on failure.
  GLuint ProgramOf(int key, std::string* error);
  // Sets a uniform block on every mesh programme (each bound in turn).
  template <class F>
  void ForEachProgram(const F& f) {
    for (const auto& kv : programs) {
      gl->UseProgram(kv.second);
      f(kv.second);
    }
  }
  // Draws a mesh's runs, each with its material's programme (frame uniforms set) and uniforms:
  // factors, texture slots, alpha mode and sides (kLambert: every face two-sided, as always).
  void Draw(const Geometry& m);

  // Create's steps, in order (after the sky and beacon programmes and the empty vertex array).
  // Uploads a mesh's vertex arrays and runs (`mesh`: the main one, whose materials the runs use).
  static void Upload(const GlApi& gl, const MeshData& m, const MeshData& mesh, Geometry* out);
  // The main mesh, then the parts.
  void UploadGeometry(const MeshData& mesh, const std::vector<MeshData>& parts);
  // A texture of the main mesh on the GPU, sRGB or linear.
  static GLuint MakeTexture(const GlApi& gl, const MeshData& mesh, int index, bool srgb);
  // Every usable texture the materials name, once per (texture, sRGB).
  void UploadTextures(const MeshData& mesh);
  void MakeWhiteTexture();
  // Every run's programme; false and *error on failure.
  bool MakePrograms(std::string* error);
  // A framebuffer with colour and depth renderbuffers; false when incomplete.
  static bool MakeFbo(const GlApi& gl, GLuint* fbo, GLuint color, GLuint depth, int samples,
                      int width, int height);
  // The draw target (and resolve target with MSAA); false and *error on failure.
  bool MakeFramebuffers(const RenderOptions& options, int width, int height, std::string* error);
};

int Renderer::Gpu::KeyOf(int material) const {
  if (material < 0) return 0;
  const MeshMaterial& m = materials[material];
  const auto has = [&](const TextureSlot& t, bool srgb) {
    return textures.count({t.texture, srgb}) > 0;
  };
  int key = 0;
  if (has(m.base_color, true)) key |= kBase;
  if (m.alpha_mode == AlphaMode::kMask) key |= kMask;
  if (m.alpha_mode == AlphaMode::kBlend) key |= kBlend;
  if (shading == Shading::kLambert) return key;
  if (has(m.metallic_roughness, false)) key |= kMr;
  if (has(m.normal, false)) key |= kNormal;
  if (has(m.occlusion, false)) {
    const TextureSlot &a = m.occlusion, &b = m.metallic_roughness;
    const bool same = (key & kMr) && a.texture == b.texture && a.texcoord == b.texcoord &&
                      std::equal(a.transform, a.transform + 6, b.transform);
    key |= same ? kOcclusionInMr : kOcclusion;
  }
  if (has(m.emissive_map, true)) key |= kEmissive;
  return key;
}

namespace {

GLuint Compile(const GlApi& gl, GLenum type, const char* src, std::string* error) {
  GLuint s = gl.CreateShader(type);
  gl.ShaderSource(s, 1, &src, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    *error = std::string("shader compilation failed: ") + log;
    gl.DeleteShader(s);
    return 0;
  }
  return s;
}

GLuint Program(const GlApi& gl, const char* vs, const char* fs, std::string* error) {
  GLuint v = Compile(gl, GL_VERTEX_SHADER, vs, error);
  if (!v) return 0;
  GLuint f = Compile(gl, GL_FRAGMENT_SHADER, fs, error);
  if (!f) {
    gl.DeleteShader(v);
    return 0;
  }
  GLuint p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  gl.LinkProgram(p);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
    *error = std::string("shader link failed: ") + log;
    gl.DeleteProgram(p);
    return 0;
  }
  return p;
}

void SetMat(const GlApi& gl, GLint loc, const glm::dmat4& m) {
  const glm::mat4 f(m);  // column-major, as GL expects
  gl.UniformMatrix4fv(loc, 1, GL_FALSE, glm::value_ptr(f));
}

void SetVec(const GlApi& gl, GLint loc, const glm::dvec3& v) {
  gl.Uniform3f(loc, float(v.x), float(v.y), float(v.z));
}

// Colours and other plain vectors of the options (no GL-side math on them).
void SetVec(const GlApi& gl, GLint loc, const Eigen::Vector3d& v) { SetVec(gl, loc, ToGlm(v)); }

}  // namespace

GLuint Renderer::Gpu::ProgramOf(int key, std::string* error) {
  if (const auto it = programs.find(key); it != programs.end()) return it->second;
  static const std::pair<int, const char*> kDefines[] = {{kBase, "HAS_BASE"},
                                                         {kMr, "HAS_MR"},
                                                         {kNormal, "HAS_NORMAL"},
                                                         {kOcclusion, "HAS_OCCLUSION"},
                                                         {kOcclusionInMr, "OCCLUSION_IN_MR"},
                                                         {kEmissive, "HAS_EMISSIVE"},
                                                         {kMask, "ALPHA_MASK"},
                                                         {kBlend, "ALPHA_BLEND"}};
  std::string fs = "#version 330 core\n";
  for (const auto& [bit, name] : kDefines)
    if (key & bit) fs += std::string("#define ") + name + "\n";
  fs += kMaterialGlsl;
  fs += shading == Shading::kPbr ? kPbrFs : kMeshFs;
  const GLuint p = Program(*gl, kMeshVs, fs.c_str(), error);
  if (!p) return 0;
  gl->UseProgram(p);
  const char* samplers[5] = {"u_base_tex", "u_mr_tex", "u_normal_tex", "u_occlusion_tex",
                             "u_emissive_tex"};
  for (int k = 0; k < 5; ++k) gl->Uniform1i(U(p, samplers[k]), k);
  gl->UseProgram(0);
  programs[key] = p;
  return p;
}

Renderer::Renderer(GlContext* context, const RenderOptions& options, int width, int height)
    : context_(context), options_(options), width_(width), height_(height), gpu_(new Gpu) {}

Renderer::~Renderer() = default;

namespace {

// Whether a mesh's arrays and runs agree (`mesh` is the main one: it holds the material table and
// may not be empty).
bool MeshConsistent(const MeshData* m, const MeshData& mesh) {
  const size_t n = m->vertex_count();
  const auto optional = [n](const std::vector<float>& a, size_t k) {
    return a.empty() || a.size() == k * n;
  };
  bool runs_ok = true;
  for (const Submesh& r : m->submeshes)
    runs_ok = runs_ok && r.first_index <= m->indices.size() &&
              r.index_count <= m->indices.size() - r.first_index &&
              r.material < static_cast<int>(mesh.materials.size());
  return !((m == &mesh && m->indices.empty()) || m->positions.size() != m->normals.size() ||
           m->positions.size() != m->colors.size() || !optional(m->texcoords0, 2) ||
           !optional(m->texcoords1, 2) || !optional(m->tangents, 4) || !runs_ok);
}

// Create's inputs: options, size, meshes and lens remap; false and *error when one is bad.
bool CheckInputs(const MeshData& mesh, const RenderOptions& options, int width, int height,
                 const std::vector<MeshData>& parts, const LensRemap& remap, std::string* error) {
  if (const std::string e = options.Check(); !e.empty()) {
    *error = e;
    return false;
  }
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    *error = "render size must be positive (and at most 16384), got " + std::to_string(width) +
             "x" + std::to_string(height);
    return false;
  }
  for (const MeshData* m : [&] {
         std::vector<const MeshData*> v{&mesh};
         for (const MeshData& p : parts) v.push_back(&p);
         return v;
       }()) {
    if (!MeshConsistent(m, mesh)) {
      *error = "the mesh is empty or inconsistent";
      return false;
    }
  }
  if (!remap.empty() && (remap.map_x.size() != cv::Size(remap.width, remap.height) ||
                         remap.map_y.size() != remap.map_x.size() ||
                         remap.map_x.type() != CV_32FC1 || remap.map_y.type() != CV_32FC1)) {
    *error = "the lens remap must be two CV_32FC1 maps of the output size";
    return false;
  }
  return true;
}

// Whether material slot `t` names a texture whose image is present and whole.
bool TextureUsable(const MeshData& mesh, int t) {
  if (t < 0 || t >= static_cast<int>(mesh.textures.size())) return false;
  const int image = mesh.textures[t].image;
  return !(image < 0 || image >= static_cast<int>(mesh.images.size()) ||
           mesh.images[image].rgba.size() !=
               size_t(mesh.images[image].width) * mesh.images[image].height * 4 ||
           mesh.images[image].rgba.empty());
}

}  // namespace

void Renderer::Gpu::Upload(const GlApi& gl, const MeshData& m, const MeshData& mesh,
                           Geometry* out) {
  gl.GenVertexArrays(1, &out->vao);
  gl.BindVertexArray(out->vao);
  gl.GenBuffers(6, out->vbo);
  const std::vector<float>* attrs[6] = {&m.positions,  &m.normals,    &m.colors,
                                        &m.texcoords0, &m.texcoords1, &m.tangents};
  const int sizes[6] = {3, 3, 3, 2, 2, 4};
  for (int i = 0; i < 6; ++i) {
    if (attrs[i]->empty()) {  // the attribute's constant value: (0, 0, 0, 0)
      gl.VertexAttrib4f(i, 0, 0, 0, 0);
      continue;
    }
    gl.BindBuffer(GL_ARRAY_BUFFER, out->vbo[i]);
    gl.BufferData(GL_ARRAY_BUFFER, attrs[i]->size() * sizeof(float), attrs[i]->data(),
                  GL_STATIC_DRAW);
    gl.VertexAttribPointer(i, sizes[i], GL_FLOAT, GL_FALSE, 0, nullptr);
    gl.EnableVertexAttribArray(i);
  }
  gl.GenBuffers(1, &out->ibo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, out->ibo);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, m.indices.size() * sizeof(std::uint32_t), m.indices.data(),
                GL_STATIC_DRAW);
  gl.BindVertexArray(0);
  out->runs = m.submeshes;
  if (out->runs.empty() && !m.indices.empty()) {
    Submesh all;
    all.index_count = static_cast<std::uint32_t>(m.indices.size());
    out->runs.push_back(all);
  }
  // Blended runs after the others (stable: the file's order within each group).
  std::stable_partition(out->runs.begin(), out->runs.end(), [&](const Submesh& s) {
    return s.material < 0 || mesh.materials[s.material].alpha_mode != AlphaMode::kBlend;
  });
}

void Renderer::Gpu::UploadGeometry(const MeshData& mesh, const std::vector<MeshData>& parts) {
  Upload(*gl, mesh, mesh, &this->mesh);
  this->parts.resize(parts.size());
  for (size_t i = 0; i < parts.size(); ++i) Upload(*gl, parts[i], mesh, &this->parts[i]);
}

GLuint Renderer::Gpu::MakeTexture(const GlApi& gl, const MeshData& mesh, int index, bool srgb) {
  const MeshTexture& t = mesh.textures[index];
  const MeshImage& im = mesh.images[t.image];
  GLuint id = 0;
  gl.GenTextures(1, &id);
  gl.BindTexture(GL_TEXTURE_2D, id);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, im.width, im.height, 0,
                GL_RGBA, GL_UNSIGNED_BYTE, im.rgba.data());
  const bool mips = t.min_filter >= GL_NEAREST_MIPMAP_NEAREST;
  if (mips) gl.GenerateMipmap(GL_TEXTURE_2D);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, t.min_filter);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, t.mag_filter);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, t.wrap_s);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, t.wrap_t);
  return id;
}

void Renderer::Gpu::UploadTextures(const MeshData& mesh) {
  for (const MeshMaterial& m : mesh.materials) {
    const TextureSlot* slots[5] = {&m.base_color, &m.metallic_roughness, &m.normal, &m.occlusion,
                                   &m.emissive_map};
    for (int k = 0; k < 5; ++k) {
      const int t = slots[k]->texture;
      if (!TextureUsable(mesh, t)) continue;
      const bool srgb = k == 0 || k == 4;
      if (!textures.count({t, srgb})) textures[{t, srgb}] = MakeTexture(*gl, mesh, t, srgb);
    }
  }
}

void Renderer::Gpu::MakeWhiteTexture() {
  const unsigned char white[4] = {255, 255, 255, 255};
  gl->GenTextures(1, &this->white);
  gl->BindTexture(GL_TEXTURE_2D, this->white);
  gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
  gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
}

bool Renderer::Gpu::MakePrograms(std::string* error) {
  for (Geometry* m : All())
    for (const Submesh& run : m->runs) {
      const GLuint p = ProgramOf(KeyOf(run.material), error);
      if (!p) return false;
      m->programs.push_back(p);
    }
  return true;
}

bool Renderer::Gpu::MakeFbo(const GlApi& gl, GLuint* fbo, GLuint color, GLuint depth, int samples,
                            int width, int height) {
  gl.GenFramebuffers(1, fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, *fbo);
  gl.BindRenderbuffer(GL_RENDERBUFFER, color);
  if (samples > 1)
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA32F, width, height);
  else
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, width, height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  gl.BindRenderbuffer(GL_RENDERBUFFER, depth);
  if (samples > 1)
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F, width,
                                      height);
  else
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  return gl.CheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
}

bool Renderer::Gpu::MakeFramebuffers(const RenderOptions& options, int width, int height,
                                     std::string* error) {
  msaa = options.msaa_samples >= 2;
  gl->GenRenderbuffers(4, rb);
  if (!MakeFbo(*gl, &fbo_draw, rb[0], rb[1], msaa ? options.msaa_samples : 1, width, height) ||
      (msaa && !MakeFbo(*gl, &fbo_resolve, rb[2], rb[3], 1, width, height))) {
    *error = "the GL context cannot create a " + std::to_string(options.msaa_samples) +
             "-sample float framebuffer of " + std::to_string(width) + "x" + std::to_string(height);
    return false;
  }
  return true;
}

std::unique_ptr<Renderer> Renderer::Create(GlContext* context, const MeshData& mesh,
                                           const RenderOptions& options, int width, int height,
                                           std::string* error, const std::vector<MeshData>& parts,
                                           const LensRemap& remap) {
  if (!CheckInputs(mesh, options, width, height, parts, remap, error)) return nullptr;
  std::unique_ptr<Renderer> r(new Renderer(context, options, width, height));
  r->remap_ = remap;
  Gpu& g = *r->gpu_;
  const GlApi& gl = context->gl();
  g.gl = &gl;
  g.shading = options.shading;
  if (!(g.sky = Program(gl, kSkyVs, kSkyFs, error)) ||
      !(g.beacon = Program(gl, kBeaconVs, kBeaconFs, error)))
    return nullptr;
  gl.GenVertexArrays(1, &g.empty_vao);
  g.materials = mesh.materials;
  g.UploadGeometry(mesh, parts);
  // Textures, with mipmaps when the sampler filters through them; white on every unused unit.
  g.UploadTextures(mesh);
  g.MakeWhiteTexture();
  // One programme per feature key in use (textures are on the GPU now, so the keys are final).
  if (!g.MakePrograms(error)) return nullptr;
  // Framebuffers: linear float colour and 32-bit float depth; multisampled draw target plus a
  // single-sample resolve target when MSAA is on.
  if (!g.MakeFramebuffers(options, width, height, error)) return nullptr;
  if (const GLenum e = gl.GetError(); e != GL_NO_ERROR) {
    *error = "GL error " + std::to_string(e) + " while setting up the renderer";
    return nullptr;
  }
  return r;
}

// A pose, as the GL passes take it.
struct Renderer::GlPose {
  glm::dmat4 camera_from_tanker;
};

// The frame's GL-side view: RenderView's poses and unit vectors, converted once (GLM).
struct Renderer::GlView {
  glm::dmat4 clip_from_camera;  // render/gl_math.h
  GlPose centre;
  std::vector<GlPose> subframes, bands;
  std::vector<glm::dmat4> part_tanker_from_rest;
  glm::dvec3 up, sun;  // unit, camera frame
};

void Renderer::Render(const RenderView& view, const std::vector<Eigen::Vector3d>& beacons,
                      RenderedFrame* out) {
  context_->MakeCurrent();
  // The boundary: the view's Eigen poses and vectors become the GL side's GLM ones, once.
  GlView gl_view;
  gl_view.clip_from_camera =
      ClipFromCamera(view.fx, view.fy, view.cx, view.cy, width_, height_, kNear, kFar);
  gl_view.centre.camera_from_tanker = ToGlm(view.camera_from_tanker);
  for (const Eigen::Matrix4d& m : view.subframe_camera_from_tanker)
    gl_view.subframes.push_back({ToGlm(m)});
  for (const Eigen::Matrix4d& m : view.band_camera_from_tanker) gl_view.bands.push_back({ToGlm(m)});
  for (const Eigen::Matrix4d& m : view.part_tanker_from_rest)
    gl_view.part_tanker_from_rest.push_back(ToGlm(m));
  gl_view.up = Normalized(ToGlm(view.up_camera));
  gl_view.sun = Normalized(ToGlm(view.sun_camera));

  SkyPass(view, gl_view);
  MeshPass(gl_view, gl_view.centre);
  DepthPass(out);
  BeaconTruthPass(view, beacons, out);
  if (!gpu_->parts.empty()) {  // the boom, after the beacon truth; the depth output includes it
    PartsPass(gl_view, gl_view.centre);
    DepthPass(out);
  }
  const auto& subframes = view.subframe_camera_from_tanker;  // motion blur
  if (!view.band_camera_from_tanker.empty()) {
    RollingShutterPass(view, gl_view, beacons, *out);
    ReadColorPass(/*accumulate=*/false);
  } else if (subframes.empty() || options_.motion_blur.hull) {
    LightsPass(view, view.camera_from_tanker, beacons, *out, 1.0);
    ReadColorPass(/*accumulate=*/false);
    for (size_t i = 0; i < subframes.size(); ++i) {
      SkyPass(view, gl_view);
      MeshPass(gl_view, gl_view.subframes[i]);
      PartsPass(gl_view, gl_view.subframes[i]);
      LightsPass(view, subframes[i], beacons, *out, 1.0);
      ReadColorPass(/*accumulate=*/true);
    }
    if (!subframes.empty()) linear_ *= 1.0 / (1.0 + subframes.size());
  } else {  // the lights alone are integrated, on the centre pose's hull
    const double w = 1.0 / (1.0 + subframes.size());
    LightsPass(view, view.camera_from_tanker, beacons, *out, w);
    for (const Eigen::Matrix4d& sub : subframes) LightsPass(view, sub, beacons, *out, w);
    ReadColorPass(/*accumulate=*/false);
  }
  LinearStagePass(view, out->depth);
  out->exposure_gain = view.exposure_gain;
  if (view.meter_only) {  // auto-exposure's replay: the level before the gain is all it needs
    out->metered = MeteredLevel(linear_);
    return;
  }
  if (!remap_.empty()) {  // the lens: the output image resampled from the pinhole one
    ApplyLensRemap(remap_, out->depth, /*nearest=*/true, &remapped_);
    cv::swap(out->depth, remapped_);
  }
  SensorPass(view, out);
}

void Renderer::SkyPass(const RenderView& view, const GlView& gl_view) {
  const GlApi& gl = context_->gl();
  Gpu& g = *gpu_;
  gl.BindFramebuffer(GL_FRAMEBUFFER, g.fbo_draw);
  gl.Viewport(0, 0, width_, height_);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_BLEND);
  gl.ClearColor(0, 0, 0, 1);
  gl.DepthMask(GL_TRUE);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Disable(GL_DEPTH_TEST);
  gl.UseProgram(g.sky);
  gl.Uniform4f(g.U(g.sky, "u_intr"), float(view.fx), float(view.fy), float(view.cx),
               float(view.cy));
  gl.Uniform1f(g.U(g.sky, "u_height"), float(height_));
  SetVec(gl, g.U(g.sky, "u_up"), gl_view.up);
  SetVec(gl, g.U(g.sky, "u_zenith"), options_.sky_zenith);
  SetVec(gl, g.U(g.sky, "u_horizon"), options_.sky_horizon);
  gl.BindVertexArray(g.empty_vao);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);
}

void Renderer::MeshPass(const GlView& gl_view, const GlPose& pose) {
  const GlApi& gl = context_->gl();
  Gpu& g = *gpu_;
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  g.ForEachProgram([&](GLuint p) {
    SetMat(gl, g.U(p, "u_clip_from_tanker"), gl_view.clip_from_camera * pose.camera_from_tanker);
    SetMat(gl, g.U(p, "u_camera_from_tanker"), pose.camera_from_tanker);
    SetVec(gl, g.U(p, "u_sun"), gl_view.sun);
    SetVec(gl, g.U(p, "u_sun_color"), options_.sun_color);
    SetVec(gl, g.U(p, "u_ambient"), options_.ambient_color);
    SetVec(gl, g.U(p, "u_up"), gl_view.up);
    gl.Uniform1f(g.U(p, "u_haze_beta"), float(HazeExtinction(options_.haze)));
    SetVec(gl, g.U(p, "u_airlight"), options_.haze.color);
    SetVec(gl, g.U(p, "u_zenith"), options_.sky_zenith);
    SetVec(gl, g.U(p, "u_horizon"), options_.sky_horizon);
  });
  g.Draw(g.mesh);
}

void Renderer::Gpu::Draw(const Geometry& m) {
  const char* set[5] = {"u_set[0]", "u_set[1]", "u_set[2]", "u_set[3]", "u_set[4]"};
  const char* xf0[5] = {"u_xf0[0]", "u_xf0[1]", "u_xf0[2]", "u_xf0[3]", "u_xf0[4]"};
  const char* xf1[5] = {"u_xf1[0]", "u_xf1[1]", "u_xf1[2]", "u_xf1[3]", "u_xf1[4]"};
  gl->BindVertexArray(m.vao);
  bool blending = false;
  GLuint bound = 0;
  for (size_t i = 0; i < m.runs.size(); ++i) {
    const Submesh& run = m.runs[i];
    static const MeshMaterial kNone = [] {
      MeshMaterial none;
      none.double_sided = true;
      return none;
    }();
    const MeshMaterial& mat = run.material >= 0 ? materials[run.material] : kNone;
    const GLuint p = m.programs[i];
    if (p != bound) gl->UseProgram(bound = p);
    const TextureSlot* slots[5] = {&mat.base_color, &mat.metallic_roughness, &mat.normal,
                                   &mat.occlusion, &mat.emissive_map};
    for (int k = 0; k < 5; ++k) {
      const auto it = textures.find({slots[k]->texture, k == 0 || k == 4});
      gl->ActiveTexture(GL_TEXTURE0 + k);
      gl->BindTexture(GL_TEXTURE_2D, it != textures.end() ? it->second : white);
      gl->Uniform1i(U(p, set[k]), slots[k]->texcoord);
      const float* x = slots[k]->transform;
      gl->Uniform3f(U(p, xf0[k]), x[0], x[1], x[2]);
      gl->Uniform3f(U(p, xf1[k]), x[3], x[4], x[5]);
    }
    gl->ActiveTexture(GL_TEXTURE0);
    gl->Uniform1f(U(p, "u_base_alpha"), mat.base_alpha);
    gl->Uniform1f(U(p, "u_alpha_cutoff"), mat.alpha_cutoff);
    gl->Uniform1f(U(p, "u_metallic"), mat.metallic);
    gl->Uniform1f(U(p, "u_roughness"), mat.roughness);
    gl->Uniform1f(U(p, "u_normal_scale"), mat.normal.scale);
    gl->Uniform1f(U(p, "u_occlusion_strength"), mat.occlusion.scale);
    gl->Uniform3f(U(p, "u_emissive"), mat.emissive[0], mat.emissive[1], mat.emissive[2]);
    // Front faces turn clockwise in the window: the projection flips y (image rows go down).
    if (shading == Shading::kPbr && !mat.double_sided) {  // (kLambert: two-sided, as always)
      gl->Enable(GL_CULL_FACE);
      gl->FrontFace(GL_CW);
      gl->CullFace(GL_BACK);
    } else {
      gl->Disable(GL_CULL_FACE);
    }
    const bool blend = mat.alpha_mode == AlphaMode::kBlend;
    if (blend != blending) {  // blended runs come last: drawn over, not written to depth
      blending = blend;
      if (blend) {
        gl->Enable(GL_BLEND);
        gl->BlendEquation(GL_FUNC_ADD);
        gl->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        gl->DepthMask(GL_FALSE);
      }
    }
    gl->DrawElements(GL_TRIANGLES, static_cast<GLsizei>(run.index_count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(static_cast<std::uintptr_t>(run.first_index) *
                                                   sizeof(std::uint32_t)));
  }
  if (blending) {
    gl->Disable(GL_BLEND);
    gl->DepthMask(GL_TRUE);
  }
  gl->Disable(GL_CULL_FACE);
}

// Rolling shutter: the sky once, then each band of rows at its own pose (scissored).
void Renderer::RollingShutterPass(const RenderView& view, const GlView& gl_view,
                                  const std::vector<Eigen::Vector3d>& beacons,
                                  const RenderedFrame& out) {
  const GlApi& gl = context_->gl();
  const int W = width_, H = height_;
  const int n = static_cast<int>(view.band_camera_from_tanker.size());
  SkyPass(view, gl_view);
  gl.Enable(GL_SCISSOR_TEST);
  for (int b = 0; b < n; ++b) {
    const int top = b * H / n, bottom = (b + 1) * H / n;  // rows [top, bottom), top row first
    if (bottom <= top) continue;
    gl.Scissor(0, H - bottom, W, bottom - top);
    gl.Clear(GL_DEPTH_BUFFER_BIT);
    MeshPass(gl_view, gl_view.bands[b]);
    PartsPass(gl_view, gl_view.bands[b]);
    LightsPass(view, view.band_camera_from_tanker[b], beacons, out, 1.0);
  }
  gl.Disable(GL_SCISSOR_TEST);
}

// The movable parts, each at its transform (the mesh pass's programme and uniforms).
void Renderer::PartsPass(const GlView& gl_view, const GlPose& pose) {
  const GlApi& gl = context_->gl();
  Gpu& g = *gpu_;
  if (g.parts.empty()) return;
  gl.BindFramebuffer(GL_FRAMEBUFFER, g.fbo_draw);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  for (size_t i = 0; i < g.parts.size(); ++i) {
    const glm::dmat4 camera_from_part =
        i < gl_view.part_tanker_from_rest.size()
            ? pose.camera_from_tanker * gl_view.part_tanker_from_rest[i]
            : pose.camera_from_tanker;
    g.ForEachProgram([&](GLuint p) {
      SetMat(gl, g.U(p, "u_clip_from_tanker"), gl_view.clip_from_camera * camera_from_part);
      SetMat(gl, g.U(p, "u_camera_from_tanker"), camera_from_part);
    });
    g.Draw(g.parts[i]);
  }
}

// Depth of the mesh: resolve (one sample per pixel) and read back, bottom row first.
void Renderer::DepthPass(RenderedFrame* out) {
  const GlApi& gl = context_->gl();
  Gpu& g = *gpu_;
  const int W = width_, H = height_;
  if (g.msaa) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo_draw);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, g.fbo_resolve);
    gl.BlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, g.msaa ? g.fbo_resolve : g.fbo_draw);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  depth_buf_.resize(static_cast<size_t>(W) * H);
  gl.ReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, depth_buf_.data());
  out->depth.create(H, W, CV_32FC1);
  for (int r = 0; r < H; ++r) {
    const float* src = depth_buf_.data() + static_cast<size_t>(H - 1 - r) * W;
    float* dst = out->depth.ptr<float>(r);
    for (int c = 0; c < W; ++c) dst[c] = static_cast<float>(LinearDepth(src[c], kNear, kFar));
  }
}

namespace {

// Exact projection of a tanker-frame point: false when behind the near plane.
bool Project(const RenderView& view, const Eigen::Matrix4d& camera_from_tanker,
             const Eigen::Vector3d& p_tanker, Eigen::Vector2d* uv, double* depth) {
  const Eigen::Vector3d pc =
      camera_from_tanker.block<3, 3>(0, 0) * p_tanker + camera_from_tanker.block<3, 1>(0, 3);
  *depth = pc.z();
  if (pc.z() <= kNear) return false;
  *uv = Eigen::Vector2d(view.fx * pc.x() / pc.z() + view.cx, view.fy * pc.y() / pc.z() + view.cy);
  return true;
}

// Seen when inside the image and the mesh at its centre pixel is not nearer (see the header).
bool Unoccluded(const cv::Mat& depth, const Eigen::Vector2d& uv, double z) {
  const int W = depth.cols, H = depth.rows;
  if (uv.x() < -0.5 || uv.x() >= W - 0.5 || uv.y() < -0.5 || uv.y() >= H - 0.5) return false;
  const int u = std::clamp(static_cast<int>(std::lround(uv.x())), 0, W - 1);
  const int v = std::clamp(static_cast<int>(std::lround(uv.y())), 0, H - 1);
  const float d = depth.at<float>(v, u);
  return d <= 0.f || d >= z - kOcclusionToleranceM;
}

}  // namespace

// Beacon truth and visibility against the mesh depth; a beacon whose light has failed (gain 0)
// is not drawn, hence not visible.
void Renderer::BeaconTruthPass(const RenderView& view, const std::vector<Eigen::Vector3d>& beacons,
                               RenderedFrame* out) {
  const size_t nb = beacons.size();
  out->beacon_uv.assign(nb, Eigen::Vector2d::Zero());
  out->beacon_depth.assign(nb, 0.0);
  out->beacon_visible.assign(nb, false);
  for (size_t i = 0; i < nb; ++i) {
    if (!Project(view, view.camera_from_tanker, beacons[i], &out->beacon_uv[i],
                 &out->beacon_depth[i]))
      continue;
    const bool lit = (view.beacon_gain.size() != nb || view.beacon_gain[i] > 0) &&
                     (view.beacon_occluded.size() != nb || !view.beacon_occluded[i]);
    out->beacon_visible[i] = lit && Unoccluded(out->depth, out->beacon_uv[i], out->beacon_depth[i]);
  }
  light_visible_.assign(view.lights.size(), false);
  for (size_t i = 0; i < view.lights.size(); ++i) {
    Eigen::Vector2d uv;
    double z = 0;
    light_visible_[i] =
        Project(view, view.camera_from_tanker, view.lights[i].position_tanker, &uv, &z) &&
        Unoccluded(out->depth, uv, z);
  }
}

// Beacon and distractor lights, additive, on the draw target, at the given (sub-frame) pose; which
// are seen is the centre pose's decision.
void Renderer::LightsPass(const RenderView& view, const Eigen::Matrix4d& camera_from_tanker,
                          const std::vector<Eigen::Vector3d>& beacons, const RenderedFrame& out,
                          double weight) {
  if (!options_.draw_beacons) return;
  const GlApi& gl = context_->gl();
  Gpu& g = *gpu_;
  const int W = width_, H = height_;
  gl.BindFramebuffer(GL_FRAMEBUFFER, g.fbo_draw);
  gl.Disable(GL_DEPTH_TEST);
  gl.DepthMask(GL_FALSE);
  gl.Enable(GL_BLEND);
  gl.BlendEquation(GL_FUNC_ADD);
  gl.BlendFunc(GL_ONE, GL_ONE);
  gl.UseProgram(g.beacon);
  gl.BindVertexArray(g.empty_vao);
  const double sigma = options_.beacon.psf_sigma_px;
  const bool centre = &camera_from_tanker == &view.camera_from_tanker;
  const auto draw = [&](const Eigen::Vector2d& uv, double depth, double radius_m,
                        const Eigen::Vector3d& radiance) {
    const double radius = radius_m * 0.5 * (view.fx + view.fy) / depth;
    const double reach = radius + 4.0 * sigma + 2.0;
    const double wx = uv.x() + 0.5, wy = H - (uv.y() + 0.5);
    gl.Uniform4f(g.U(g.beacon, "u_rect"), float(2.0 * (wx - reach) / W - 1.0),
                 float(2.0 * (wy - reach) / H - 1.0), float(2.0 * (wx + reach) / W - 1.0),
                 float(2.0 * (wy + reach) / H - 1.0));
    gl.Uniform2f(g.U(g.beacon, "u_center"), float(wx), float(wy));
    gl.Uniform1f(g.U(g.beacon, "u_radius"), float(radius));
    gl.Uniform1f(g.U(g.beacon, "u_sigma"), float(sigma));
    SetVec(gl, g.U(g.beacon, "u_color"), radiance);
    gl.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  };
  const bool haze = options_.haze.visibility_m > 0;
  const Eigen::Vector3d color = options_.beacon.color * options_.beacon.intensity;
  for (size_t i = 0; i < beacons.size(); ++i) {
    if (!out.beacon_visible[i]) continue;
    Eigen::Vector2d uv = out.beacon_uv[i];
    double depth = out.beacon_depth[i];
    if (!centre && !Project(view, camera_from_tanker, beacons[i], &uv, &depth)) continue;
    double gain = (view.beacon_gain.size() == beacons.size() ? view.beacon_gain[i] : 1.0) * weight;
    if (haze) {
      const Eigen::Vector3d pc =
          camera_from_tanker.block<3, 3>(0, 0) * beacons[i] + camera_from_tanker.block<3, 1>(0, 3);
      gain *= HazeTransmittance(options_.haze, pc.norm());
    }
    draw(uv, depth, options_.beacon.radius_m, gain == 1.0 ? color : Eigen::Vector3d(gain * color));
  }
  for (size_t i = 0; i < view.lights.size(); ++i) {
    const RenderLight& l = view.lights[i];
    Eigen::Vector2d uv;
    double depth = 0;
    if (!light_visible_[i] || !Project(view, camera_from_tanker, l.position_tanker, &uv, &depth))
      continue;
    const double t = (haze ? HazeTransmittance(options_.haze, depth) : 1.0) * weight;
    draw(uv, depth, l.radius_m, t * l.radiance);
  }
  gl.Disable(GL_BLEND);
  gl.DepthMask(GL_TRUE);
}

// Colour: resolve, read back and flip into the linear image (or add to it, for motion blur).
void Renderer::ReadColorPass(bool accumulate) {
  const GlApi& gl = context_->gl();
  Gpu& g = *gpu_;
  const int W = width_, H = height_;
  if (g.msaa) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo_draw);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, g.fbo_resolve);
    gl.BlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, g.msaa ? g.fbo_resolve : g.fbo_draw);
  color_buf_.resize(static_cast<size_t>(W) * H * 4);
  gl.ReadPixels(0, 0, W, H, GL_RGBA, GL_FLOAT, color_buf_.data());
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  linear_.create(H, W, CV_32FC3);
  for (int r = 0; r < H; ++r) {
    const float* src = color_buf_.data() + static_cast<size_t>(H - 1 - r) * W * 4;
    float* dst = linear_.ptr<float>(r);
    for (int c = 0; c < W; ++c)
      for (int k = 0; k < 3; ++k)
        dst[3 * c + k] = accumulate ? dst[3 * c + k] + src[4 * c + k] : src[4 * c + k];
  }
}

// The linear-radiance stage: optics that act on the light before it reaches the sensor. (A lens
// distortion remap goes last here, before the sensor.)
void Renderer::LinearStagePass(const RenderView& view, const cv::Mat& depth) {
  const PinholeView k{view.fx, view.fy, view.cx, view.cy};
  AddGlare(options_.glare, k, view.sun_camera, depth, &linear_);
  ApplyVignetting(options_.vignetting, k, &vignette_, &linear_);
  if (!remap_.empty()) {
    ApplyLensRemap(remap_, linear_, /*nearest=*/false, &remapped_);
    cv::swap(linear_, remapped_);
  }
}

namespace {

// std::clamp(std::lround(x), 0, 255) without the libm call: for x > 0, lround rounds half away
// from zero, i.e. up when the (exact) fraction x - trunc(x) is at least 0.5.
inline uchar Quantise(double x) {
  if (!(x > 0)) return 0;
  if (x >= 255.0) return 255;
  const int i = static_cast<int>(x);
  return static_cast<uchar>(i + (x - i >= 0.5));
}

}  // namespace

// Sensor: gain (with auto-exposure's), blooming, gamma, read noise, quantisation; then JPEG.
void Renderer::SensorPass(const RenderView& view, RenderedFrame* out) {
  const int W = linear_.cols, H = linear_.rows;  // the output image (the lens's, with a remap)
  const SensorOptions& s = options_.sensor;
  const double gain = s.exposure * view.exposure_gain;
  out->metered = options_.auto_exposure.enabled ? MeteredLevel(linear_) : 0.0;
  Bloom(options_.bloom, gain, &linear_, &scratch_);
  const double inv_gamma = 1.0 / s.gamma;
  std::mt19937_64 rng(view.noise_seed);
  std::normal_distribution<double> noise(0.0, s.noise_sigma > 0 ? s.noise_sigma : 1.0);
  out->rgb.create(H, W, CV_8UC3);
  const size_t n = static_cast<size_t>(W) * H * 3;
  const auto level = [&](double v) {
    double x = std::max(0.0, gain * v);
    if (s.gamma != 1.0) x = std::pow(x, inv_gamma);
    return x * 255.0;
  };
  // The sensor's curve runs on two threads (llvmpipe's are idle meanwhile), each over half the
  // rows; with noise, this thread draws the noise in its fixed order while a second one runs the
  // whole curve. The same operations either way, so the same bytes.
  const auto curve = [&](int r0, int r1, double* out_levels) {
    for (int r = r0; r < r1; ++r) {
      const float* src = linear_.ptr<float>(r);
      double* dst = out_levels + static_cast<size_t>(r) * W * 3;
      for (int i = 0; i < 3 * W; ++i) dst[i] = level(src[i]);
    }
  };
  levels_.resize(n);
  if (s.noise_sigma > 0) {
    noise_.resize(n);
    std::thread second([&] { curve(0, H, levels_.data()); });
    for (size_t i = 0; i < n; ++i) noise_[i] = noise(rng);
    second.join();
    for (size_t i = 0; i < n; ++i) levels_[i] += noise_[i];
  } else {
    OnTwoThreads(H, [&](int r0, int r1) { curve(r0, r1, levels_.data()); });
  }
  uchar* dst = out->rgb.ptr<uchar>(0);  // continuous
  for (size_t i = 0; i < n; ++i) dst[i] = Quantise(levels_[i]);
  if (options_.jpeg_quality > 0) JpegRoundTrip(options_.jpeg_quality, &out->rgb, &jpeg_buf_);
}

}  // namespace mvrp
