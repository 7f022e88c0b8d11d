#include "render/gl_math.h"

#include <cmath>

namespace mvrp {

glm::dmat4 ToGlm(const Eigen::Matrix4d& m) {
  glm::dmat4 g(0.0);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) g[c][r] = m(r, c);
  return g;
}

glm::dvec3 ToGlm(const Eigen::Vector3d& v) { return glm::dvec3(v.x(), v.y(), v.z()); }

glm::dvec3 Normalized(const glm::dvec3& v) {
  const double n2 = glm::dot(v, v);
  return n2 > 0.0 ? v / std::sqrt(n2) : v;
}

glm::dmat4 ClipFromCamera(double fx, double fy, double cx, double cy, int width, int height,
                          double near_m, double far_m) {
  const int W = width, H = height;
  const double n = near_m, f = far_m;
  glm::dmat4 p(0.0);  // p[column][row]
  p[0][0] = 2.0 * fx / W;
  p[2][0] = 2.0 * (cx + 0.5) / W - 1.0;
  p[1][1] = -2.0 * fy / H;
  p[2][1] = 1.0 - 2.0 * (cy + 0.5) / H;
  p[2][2] = (f + n) / (f - n);
  p[3][2] = -2.0 * f * n / (f - n);
  p[2][3] = 1.0;
  return p;
}

glm::dmat3 NormalMatrix(const glm::dmat4& camera_from_model) {
  return glm::transpose(glm::inverse(glm::dmat3(camera_from_model)));
}

}  // namespace mvrp
