// The GL-side math (render/gl_math.h): the projection from K lands camera-frame points on the
// pixels the pinhole equation gives (window x = u + 0.5, window y = H - (v + 0.5),
// render/renderer.h) and at the depth LinearDepth inverts; the GLM conversions and products give
// the same bits as the Eigen code they replaced (the rendered frames stay byte-identical); the
// normal matrix of a rigid pose is its rotation.
#include "render/gl_math.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>
#include <glm/gtc/type_ptr.hpp>
#include <type_traits>
#include <vector>

#include "render/gl_context.h"
#include "render/renderer.h"

namespace mvrp {
namespace {

constexpr double kNear = 0.5, kFar = 5000.0;

struct Pinhole {
  int w, h;
  double fx, fy, cx, cy;
};

TEST(GlMath, ProjectionFromKLandsPointsOnTheirPinholePixels) {
  const Pinhole cams[] = {{1280, 960, 1100.0, 1090.0, 639.5, 479.5},
                          {640, 480, 520.3, 518.9, 311.2, 250.7},
                          {801, 601, 300.0, 300.0, 400.0, 300.0}};
  const Eigen::Vector3d points[] = {{0.0, 0.0, 10.0}, {1.3, -0.7, 25.0}, {-4.0, 2.5, 12.0},
                                    {0.2, 0.1, 0.75}, {30.0, 20.0, 900}, {-1.0, -1.0, 3.0}};
  for (const Pinhole& k : cams) {
    const glm::dmat4 p = ClipFromCamera(k.fx, k.fy, k.cx, k.cy, k.w, k.h, kNear, kFar);
    for (const Eigen::Vector3d& x : points) {
      const double u = k.fx * x.x() / x.z() + k.cx, v = k.fy * x.y() / x.z() + k.cy;
      const glm::dvec4 clip = p * glm::dvec4(x.x(), x.y(), x.z(), 1.0);
      EXPECT_DOUBLE_EQ(clip.w, x.z());
      const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
      // The viewport transform (glViewport(0, 0, W, H), glDepthRange(0, 1)).
      const double wx = (ndc.x + 1.0) * 0.5 * k.w, wy = (ndc.y + 1.0) * 0.5 * k.h;
      const double d = (ndc.z + 1.0) * 0.5;
      EXPECT_NEAR(wx, u + 0.5, 1e-9) << x.transpose();
      EXPECT_NEAR(wy, k.h - (v + 0.5), 1e-9) << x.transpose();
      EXPECT_NEAR(LinearDepth(d, kNear, kFar), x.z(), 1e-9 * x.z()) << x.transpose();
    }
  }
  // Pixel centre (0, 0) is the top-left one: window (0.5, H - 0.5); no half-pixel shift.
  const Pinhole k = cams[1];
  const glm::dmat4 p = ClipFromCamera(k.fx, k.fy, k.cx, k.cy, k.w, k.h, kNear, kFar);
  const double z = 7.0;
  const glm::dvec4 clip = p * glm::dvec4(-k.cx * z / k.fx, -k.cy * z / k.fy, z, 1.0);
  EXPECT_NEAR((clip.x / clip.w + 1.0) * 0.5 * k.w, 0.5, 1e-9);
  EXPECT_NEAR((clip.y / clip.w + 1.0) * 0.5 * k.h, k.h - 0.5, 1e-9);
  // The near and far planes at NDC z = -1 and +1.
  EXPECT_NEAR((p * glm::dvec4(0, 0, kNear, 1)).z / kNear, -1.0, 1e-12);
  EXPECT_NEAR((p * glm::dvec4(0, 0, kFar, 1)).z / kFar, 1.0, 1e-12);
}

Eigen::Matrix4d Pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  m.block<3, 1>(0, 3) = t;
  return m;
}

std::vector<Eigen::Matrix4d> Poses() {
  return {Pose(0.3, {1, 2, 3}, {0.4, -1.7, 42.0}), Pose(-2.1, {0.2, -1, 0.5}, {-3.3, 0.01, 7.7}),
          Pose(1e-3, {0, 0, 1}, {12.25, 5.5, 120.125}), Pose(3.0, {-1, 1, 1}, {0, 0, 0})};
}

TEST(GlMath, ConversionIsElementForElementColumnMajor) {
  const Eigen::Matrix4d m = Poses()[0];
  const glm::dmat4 g = ToGlm(m);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(g[c][r], m(r, c));
  EXPECT_EQ(std::memcmp(glm::value_ptr(g), m.data(), sizeof(double) * 16), 0);
  // Float as GL gets it: the same 16 floats, in the same (column-major) order.
  const glm::mat4 gf(g);
  const Eigen::Matrix4f ef = m.cast<float>();
  EXPECT_EQ(std::memcmp(glm::value_ptr(gf), ef.data(), sizeof(float) * 16), 0);
}

TEST(GlMath, ProductsAndNormalisationGiveTheEigenBits) {
  const Eigen::Matrix4d k = [] {
    Eigen::Matrix4d e;
    const glm::dmat4 p = ClipFromCamera(1100.3, 1090.7, 639.2, 481.9, 1280, 960, kNear, kFar);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) e(r, c) = p[c][r];
    return e;
  }();
  for (const Eigen::Matrix4d& a : Poses())
    for (const Eigen::Matrix4d& b : Poses()) {
      const Eigen::Matrix4d ab = a * b, kab = k * ab;
      const glm::dmat4 gab = ToGlm(a) * ToGlm(b), gkab = ToGlm(k) * gab;
      EXPECT_EQ(std::memcmp(glm::value_ptr(gab), ab.data(), sizeof(double) * 16), 0);
      EXPECT_EQ(std::memcmp(glm::value_ptr(gkab), kab.data(), sizeof(double) * 16), 0);
    }
  const Eigen::Vector3d vs[] = {{0.3, -0.9, 0.1}, {-1e-3, 2.0, 7.0}, {0, -1, 0}, {0, 0, 0}};
  for (const Eigen::Vector3d& v : vs) {
    const Eigen::Vector3d e = v.normalized();
    const glm::dvec3 g = Normalized(ToGlm(v));
    EXPECT_EQ(g.x, e.x());
    EXPECT_EQ(g.y, e.y());
    EXPECT_EQ(g.z, e.z());
  }
}

TEST(GlMath, NormalMatrixOfARigidPoseIsItsRotation) {
  for (const Eigen::Matrix4d& m : Poses()) {
    const glm::dmat3 n = NormalMatrix(ToGlm(m));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(n[c][r], m(r, c), 1e-12);
  }
  // A scale: normals scale inversely (the inverse transpose).
  Eigen::Matrix4d s = Eigen::Matrix4d::Identity();
  s.diagonal() << 2.0, 4.0, 0.5, 1.0;
  const glm::dmat3 n = NormalMatrix(ToGlm(s));
  EXPECT_DOUBLE_EQ(n[0][0], 0.5);
  EXPECT_DOUBLE_EQ(n[1][1], 0.25);
  EXPECT_DOUBLE_EQ(n[2][2], 2.0);
}

// render/gl_context.h: a context is held by pointer, never copied or moved.
static_assert(!std::is_copy_constructible_v<GlContext> && !std::is_copy_assignable_v<GlContext>);
static_assert(!std::is_move_constructible_v<OsMesaContext> &&
              !std::is_move_assignable_v<OsMesaContext>);

}  // namespace
}  // namespace mvrp
