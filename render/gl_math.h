// The renderer's GL-side math, with GLM (double precision; converted to float only where a
// uniform is handed to GL). The renderer's boundary (RenderView) speaks Eigen; ToGlm converts it
// once, element for element (both libraries store column-major: Eigen m(r, c) is glm m[c][r]).
//
// Camera frame and pixel convention: estimator/imaging_model.h's.
//
// Projection from K (ClipFromCamera), for a camera-frame point (x, y, z, 1):
//   clip = (2 fx / W x + (2 (cx + 0.5) / W - 1) z,
//           -2 fy / H y + (1 - 2 (cy + 0.5) / H) z,
//           (f + n) / (f - n) z - 2 f n / (f - n),
//           z)
// so that with u = fx x / z + cx, v = fy y / z + cy (the pinhole equation):
//   NDC x = 2 (u + 0.5) / W - 1,  NDC y = 1 - 2 (v + 0.5) / H,
//   window x = u + 0.5,           window y = H - (v + 0.5)
// (GL's window origin is bottom-left; the image's top row is read back first, so no flip shows in
// the output). NDC z = -1 at z = n and +1 at z = f; LinearDepth (render/renderer.h) inverts it.
// The y flip turns the image's clockwise faces counter-clockwise: front faces are GL_CW.
//
// View: the camera frame is the eye frame, so the view (model-view) matrix is camera_from_tanker
// itself, and a part's is camera_from_tanker * tanker_from_part; the clip matrix is
// clip_from_camera * camera_from_model.
//
// Normal matrix: the inverse transpose of the model-view's upper 3x3; for the rigid poses the
// renderer receives it is the rotation block itself, which the mesh shader takes as
// mat3(u_camera_from_tanker).
#pragma once

#include <Eigen/Core>
#include <glm/glm.hpp>

namespace mvrp {

// Element for element (exact).
glm::dmat4 ToGlm(const Eigen::Matrix4d& m);
glm::dvec3 ToGlm(const Eigen::Vector3d& v);

// v / |v| as Eigen's normalized() computes it (a division by the root, not a multiplication by
// the inverse root as glm::normalize; v unchanged when zero), so the same bits.
glm::dvec3 Normalized(const glm::dvec3& v);

// The GL projection from the pinhole intrinsics of a width x height image and the near and far
// planes (metres), see the header comment.
glm::dmat4 ClipFromCamera(double fx, double fy, double cx, double cy, int width, int height,
                          double near_m, double far_m);

// The normal matrix of a model-view matrix: transpose(inverse(upper 3x3)).
glm::dmat3 NormalMatrix(const glm::dmat4& camera_from_model);

}  // namespace mvrp
