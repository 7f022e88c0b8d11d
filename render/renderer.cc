#include "render/renderer.h"

#include <functional>

#include <algorithm>
#include <cmath>
#include <random>

namespace mvrp {
namespace {

constexpr double kNear = 0.5, kFar = 5000.0;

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
uniform mat4 u_clip_from_tanker;
uniform mat4 u_camera_from_tanker;
out vec3 v_nrm;
out vec3 v_col;
out vec3 v_pos;
void main() {
  v_pos = (u_camera_from_tanker * vec4(a_pos, 1.0)).xyz;
  v_nrm = mat3(u_camera_from_tanker) * a_nrm;
  v_col = a_col;
  gl_Position = u_clip_from_tanker * vec4(a_pos, 1.0);
})";

// Lambert with sun and a hemispherical sky/ground ambient; two-sided (normals face the camera).
const char* kMeshFs = R"(#version 330 core
in vec3 v_nrm;
in vec3 v_col;
in vec3 v_pos;
uniform vec3 u_sun, u_sun_color, u_ambient, u_up;
out vec4 color;
void main() {
  vec3 n = normalize(v_nrm);
  if (dot(n, v_pos) > 0.0) n = -n;
  float sky = 0.5 + 0.5 * dot(n, u_up);
  vec3 light = u_ambient * (0.6 + 0.4 * sky) + u_sun_color * max(dot(n, u_sun), 0.0);
  color = vec4(v_col * light, 1.0);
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
  GLuint sky = 0, mesh_prog = 0, beacon = 0;
  GLuint vao = 0, empty_vao = 0, vbo[3] = {0, 0, 0}, ibo = 0;
  GLsizei index_count = 0;
  GLuint fbo_draw = 0, fbo_resolve = 0, rb[4] = {0, 0, 0, 0};
  bool msaa = false;

  ~Gpu() {
    if (!gl) return;
    if (sky) gl->DeleteProgram(sky);
    if (mesh_prog) gl->DeleteProgram(mesh_prog);
    if (beacon) gl->DeleteProgram(beacon);
    gl->DeleteBuffers(3, vbo);
    if (ibo) gl->DeleteBuffers(1, &ibo);
    if (vao) gl->DeleteVertexArrays(1, &vao);
    if (empty_vao) gl->DeleteVertexArrays(1, &empty_vao);
    if (fbo_draw) gl->DeleteFramebuffers(1, &fbo_draw);
    if (fbo_resolve) gl->DeleteFramebuffers(1, &fbo_resolve);
    gl->DeleteRenderbuffers(4, rb);
  }

  GLint U(GLuint p, const char* name) const { return gl->GetUniformLocation(p, name); }
};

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

void SetMat(const GlApi& gl, GLint loc, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();  // column-major, as GL expects
  gl.UniformMatrix4fv(loc, 1, GL_FALSE, f.data());
}

void SetVec(const GlApi& gl, GLint loc, const Eigen::Vector3d& v) {
  gl.Uniform3f(loc, float(v.x()), float(v.y()), float(v.z()));
}

}  // namespace

Renderer::Renderer(GlContext* context, const RenderOptions& options, int width, int height)
    : context_(context), options_(options), width_(width), height_(height), gpu_(new Gpu) {}

Renderer::~Renderer() = default;

std::unique_ptr<Renderer> Renderer::Create(GlContext* context, const MeshData& mesh,
                                           const RenderOptions& options, int width, int height,
                                           std::string* error, const LensRemap& remap) {
  if (const std::string e = options.Check(); !e.empty()) {
    *error = e;
    return nullptr;
  }
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    *error = "render size must be positive (and at most 16384), got " + std::to_string(width) +
             "x" + std::to_string(height);
    return nullptr;
  }
  if (mesh.indices.empty() || mesh.positions.size() != mesh.normals.size() ||
      mesh.positions.size() != mesh.colors.size()) {
    *error = "the mesh is empty or inconsistent";
    return nullptr;
  }
  if (!remap.empty() && (remap.map_x.size() != cv::Size(remap.width, remap.height) ||
                         remap.map_y.size() != remap.map_x.size() ||
                         remap.map_x.type() != CV_32FC1 || remap.map_y.type() != CV_32FC1)) {
    *error = "the lens remap must be two CV_32FC1 maps of the output size";
    return nullptr;
  }
  std::unique_ptr<Renderer> r(new Renderer(context, options, width, height));
  if (!remap.empty()) {
    r->remap_ = remap;
    r->remap_bottom_up_ = FlippedSource(remap, height);
  }
  Gpu& g = *r->gpu_;
  const GlApi& gl = context->gl();
  g.gl = &gl;
  if (!(g.sky = Program(gl, kSkyVs, kSkyFs, error)) ||
      !(g.mesh_prog = Program(gl, kMeshVs, kMeshFs, error)) ||
      !(g.beacon = Program(gl, kBeaconVs, kBeaconFs, error)))
    return nullptr;

  gl.GenVertexArrays(1, &g.vao);
  gl.GenVertexArrays(1, &g.empty_vao);
  gl.BindVertexArray(g.vao);
  gl.GenBuffers(3, g.vbo);
  const std::vector<float>* attrs[3] = {&mesh.positions, &mesh.normals, &mesh.colors};
  for (int i = 0; i < 3; ++i) {
    gl.BindBuffer(GL_ARRAY_BUFFER, g.vbo[i]);
    gl.BufferData(GL_ARRAY_BUFFER, attrs[i]->size() * sizeof(float), attrs[i]->data(),
                  GL_STATIC_DRAW);
    gl.VertexAttribPointer(i, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    gl.EnableVertexAttribArray(i);
  }
  gl.GenBuffers(1, &g.ibo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.size() * sizeof(std::uint32_t),
                mesh.indices.data(), GL_STATIC_DRAW);
  g.index_count = static_cast<GLsizei>(mesh.indices.size());
  gl.BindVertexArray(0);

  // Framebuffers: linear float colour and 32-bit float depth; multisampled draw target plus a
  // single-sample resolve target when MSAA is on.
  g.msaa = options.msaa_samples >= 2;
  gl.GenRenderbuffers(4, g.rb);
  auto make_fbo = [&](GLuint* fbo, GLuint color, GLuint depth, int samples) {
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
  };
  if (!make_fbo(&g.fbo_draw, g.rb[0], g.rb[1], g.msaa ? options.msaa_samples : 1) ||
      (g.msaa && !make_fbo(&g.fbo_resolve, g.rb[2], g.rb[3], 1))) {
    *error = "the GL context cannot create a " + std::to_string(options.msaa_samples) +
             "-sample float framebuffer of " + std::to_string(width) + "x" + std::to_string(height);
    return nullptr;
  }
  if (const GLenum e = gl.GetError(); e != GL_NO_ERROR) {
    *error = "GL error " + std::to_string(e) + " while setting up the renderer";
    return nullptr;
  }
  return r;
}

void Renderer::Render(const RenderView& view, const std::vector<Eigen::Vector3d>& beacons,
                      RenderedFrame* out) {
  const GlApi& gl = context_->gl();
  Gpu& g = *gpu_;
  const int W = width_, H = height_;
  context_->MakeCurrent();

  // Clip from camera (x right, y down, z forward), so that NDC x = 2 (u + 0.5) / W - 1 and
  // NDC y = 1 - 2 (v + 0.5) / H for the pinhole pixel (u, v).
  Eigen::Matrix4d clip_from_camera = Eigen::Matrix4d::Zero();
  clip_from_camera(0, 0) = 2.0 * view.fx / W;
  clip_from_camera(0, 2) = 2.0 * (view.cx + 0.5) / W - 1.0;
  clip_from_camera(1, 1) = -2.0 * view.fy / H;
  clip_from_camera(1, 2) = 1.0 - 2.0 * (view.cy + 0.5) / H;
  clip_from_camera(2, 2) = (kFar + kNear) / (kFar - kNear);
  clip_from_camera(2, 3) = -2.0 * kFar * kNear / (kFar - kNear);
  clip_from_camera(3, 2) = 1.0;
  const Eigen::Matrix4d clip_from_tanker = clip_from_camera * view.camera_from_tanker;

  gl.BindFramebuffer(GL_FRAMEBUFFER, g.fbo_draw);
  gl.Viewport(0, 0, W, H);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_BLEND);
  gl.ClearColor(0, 0, 0, 1);
  gl.DepthMask(GL_TRUE);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  // Sky.
  gl.Disable(GL_DEPTH_TEST);
  gl.UseProgram(g.sky);
  gl.Uniform4f(g.U(g.sky, "u_intr"), float(view.fx), float(view.fy), float(view.cx),
               float(view.cy));
  gl.Uniform1f(g.U(g.sky, "u_height"), float(H));
  SetVec(gl, g.U(g.sky, "u_up"), view.up_camera.normalized());
  SetVec(gl, g.U(g.sky, "u_zenith"), options_.sky_zenith);
  SetVec(gl, g.U(g.sky, "u_horizon"), options_.sky_horizon);
  gl.BindVertexArray(g.empty_vao);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);

  // Tanker.
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.UseProgram(g.mesh_prog);
  SetMat(gl, g.U(g.mesh_prog, "u_clip_from_tanker"), clip_from_tanker);
  SetMat(gl, g.U(g.mesh_prog, "u_camera_from_tanker"), view.camera_from_tanker);
  SetVec(gl, g.U(g.mesh_prog, "u_sun"), view.sun_camera.normalized());
  SetVec(gl, g.U(g.mesh_prog, "u_sun_color"), options_.sun_color);
  SetVec(gl, g.U(g.mesh_prog, "u_ambient"), options_.ambient_color);
  SetVec(gl, g.U(g.mesh_prog, "u_up"), view.up_camera.normalized());
  gl.BindVertexArray(g.vao);
  gl.DrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);

  // Depth of the mesh: resolve (one sample per pixel) and read back, bottom row first.
  const GLuint read_fbo = g.msaa ? g.fbo_resolve : g.fbo_draw;
  if (g.msaa) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo_draw);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, g.fbo_resolve);
    gl.BlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, read_fbo);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  depth_buf_.resize(static_cast<size_t>(W) * H);
  gl.ReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, depth_buf_.data());
  cv::Mat& depth = remap_.empty() ? out->depth : pinhole_depth_;
  depth.create(H, W, CV_32FC1);
  for (int r = 0; r < H; ++r) {
    const float* src = depth_buf_.data() + static_cast<size_t>(H - 1 - r) * W;
    float* dst = depth.ptr<float>(r);
    for (int c = 0; c < W; ++c) dst[c] = static_cast<float>(LinearDepth(src[c], kNear, kFar));
  }

  // Beacon truth and visibility against the mesh depth.
  const size_t nb = beacons.size();
  out->beacon_uv.assign(nb, Eigen::Vector2d::Zero());
  out->beacon_depth.assign(nb, 0.0);
  out->beacon_visible.assign(nb, false);
  for (size_t i = 0; i < nb; ++i) {
    const Eigen::Vector3d pc = view.camera_from_tanker.block<3, 3>(0, 0) * beacons[i] +
                               view.camera_from_tanker.block<3, 1>(0, 3);
    out->beacon_depth[i] = pc.z();
    if (pc.z() <= kNear) continue;
    const Eigen::Vector2d uv(view.fx * pc.x() / pc.z() + view.cx,
                             view.fy * pc.y() / pc.z() + view.cy);
    out->beacon_uv[i] = uv;
    if (uv.x() < -0.5 || uv.x() >= W - 0.5 || uv.y() < -0.5 || uv.y() >= H - 0.5) continue;
    const int u = std::clamp(static_cast<int>(std::lround(uv.x())), 0, W - 1);
    const int v = std::clamp(static_cast<int>(std::lround(uv.y())), 0, H - 1);
    const float d = depth.at<float>(v, u);
    out->beacon_visible[i] = d <= 0.f || d >= pc.z() - kOcclusionToleranceM;
  }

  // Beacon lights, additive, on the draw target.
  if (options_.draw_beacons) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, g.fbo_draw);
    gl.Disable(GL_DEPTH_TEST);
    gl.DepthMask(GL_FALSE);
    gl.Enable(GL_BLEND);
    gl.BlendEquation(GL_FUNC_ADD);
    gl.BlendFunc(GL_ONE, GL_ONE);
    gl.UseProgram(g.beacon);
    gl.BindVertexArray(g.empty_vao);
    const double sigma = options_.beacon.psf_sigma_px;
    const Eigen::Vector3d color = options_.beacon.color * options_.beacon.intensity;
    for (size_t i = 0; i < nb; ++i) {
      if (!out->beacon_visible[i]) continue;
      const double radius =
          options_.beacon.radius_m * 0.5 * (view.fx + view.fy) / out->beacon_depth[i];
      const double reach = radius + 4.0 * sigma + 2.0;
      const double wx = out->beacon_uv[i].x() + 0.5, wy = H - (out->beacon_uv[i].y() + 0.5);
      gl.Uniform4f(g.U(g.beacon, "u_rect"), float(2.0 * (wx - reach) / W - 1.0),
                   float(2.0 * (wy - reach) / H - 1.0), float(2.0 * (wx + reach) / W - 1.0),
                   float(2.0 * (wy + reach) / H - 1.0));
      gl.Uniform2f(g.U(g.beacon, "u_center"), float(wx), float(wy));
      gl.Uniform1f(g.U(g.beacon, "u_radius"), float(radius));
      gl.Uniform1f(g.U(g.beacon, "u_sigma"), float(sigma));
      SetVec(gl, g.U(g.beacon, "u_color"), color);
      gl.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    }
    gl.Disable(GL_BLEND);
    gl.DepthMask(GL_TRUE);
  }

  // Colour: resolve and read back.
  if (g.msaa) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo_draw);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, g.fbo_resolve);
    gl.BlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, read_fbo);
  color_buf_.resize(static_cast<size_t>(W) * H * 4);
  gl.ReadPixels(0, 0, W, H, GL_RGBA, GL_FLOAT, color_buf_.data());
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);

  // Lens: the distorted output image resampled from the pinhole one (linear radiance; depth by
  // nearest sample). Rows of `linear` are top row first from here on.
  int out_w = W, out_h = H;
  auto linear_row = [&](int r) {
    return color_buf_.data() + static_cast<size_t>(H - 1 - r) * W * 4;
  };
  std::function<const float*(int)> row = linear_row;
  if (!remap_.empty()) {
    ApplyLensRemap(remap_bottom_up_, cv::Mat(H, W, CV_32FC4, color_buf_.data()), false, &remapped_);
    ApplyLensRemap(remap_, pinhole_depth_, true, &out->depth);
    out_w = remap_.width;
    out_h = remap_.height;
    row = [&](int r) { return remapped_.ptr<float>(r); };
  }

  // Sensor: gain, gamma, read noise, quantisation.
  const SensorOptions& s = options_.sensor;
  const double inv_gamma = 1.0 / s.gamma;
  std::mt19937_64 rng(view.noise_seed);
  std::normal_distribution<double> noise(0.0, s.noise_sigma > 0 ? s.noise_sigma : 1.0);
  out->rgb.create(out_h, out_w, CV_8UC3);
  for (int r = 0; r < out_h; ++r) {
    const float* src = row(r);
    uchar* dst = out->rgb.ptr<uchar>(r);
    for (int c = 0; c < out_w; ++c) {
      for (int k = 0; k < 3; ++k) {
        double x = std::max(0.0, s.exposure * src[4 * c + k]);
        if (s.gamma != 1.0) x = std::pow(x, inv_gamma);
        x *= 255.0;
        if (s.noise_sigma > 0) x += noise(rng);
        dst[3 * c + k] = static_cast<uchar>(std::clamp(std::lround(x), 0L, 255L));
      }
    }
  }
}

}  // namespace mvrp
