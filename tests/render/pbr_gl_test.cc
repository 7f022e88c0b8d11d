// glTF 2.0 materials through the loader and the renderer (llvmpipe): a quad with a base-colour
// texture, a metallic-roughness texture and a normal map, written as a .gltf with its PNG images
// beside it, is rendered with the PBR shading, and the pixels over known texels are compared with
// the specification's BRDF (Appendix B) evaluated here; a metallic plane shows the sun's glint at
// the mirror direction and nowhere else; the loader's tables, KHR_texture_transform and what it
// reports as unsupported.
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "render/gl_context.h"
#include "render/gltf_loader.h"
#include "render/renderer.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;

// The camera of every test here: 200 x 200 px, f = 100 px, principal point at the centre; the
// tanker frame is the camera frame (x right, y down, z forward).
constexpr int kSize = 200;
constexpr double kF = 100.0, kC = 99.5;

// A square at depth `z` facing the camera, x, y in [-h, h] of the camera frame, with texture
// coordinates u = (x + h) / 2h, v = (y + h) / 2h (texel rows go down the image, as glTF's v), as
// glTF text: glTF axes are (-x, z, y) of the tanker frame. `material` is the JSON of material 0,
// `images` the PNG files (written beside) in the order of the textures.
class GltfDir {
 public:
  GltfDir() {
    dir_ = fs::temp_directory_path() /
           ("mvrp_pbr_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(dir_);
  }
  ~GltfDir() { fs::remove_all(dir_); }
  std::string Png(const std::string& name, const cv::Mat& rgba) {
    cv::Mat bgra;
    cv::cvtColor(rgba, bgra, cv::COLOR_RGBA2BGRA);
    EXPECT_TRUE(cv::imwrite((dir_ / name).string(), bgra));
    return name;
  }
  std::string Raw(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return name;
  }
  std::string Quad(double z, double h, const std::string& material,
                   const std::vector<std::string>& images, const std::string& sampler,
                   const std::string& extra = "", const std::string& uv_accessor = "") {
    // Vertices: top-left, top-right, bottom-right, bottom-left (in the image).
    const float xs[4] = {-1, 1, 1, -1}, ys[4] = {-1, -1, 1, 1};
    std::string bin;
    const auto put = [&](float f) { bin.append(reinterpret_cast<const char*>(&f), 4); };
    for (int i = 0; i < 4; ++i) {  // POSITION (glTF axes)
      put(float(-xs[i] * h));
      put(float(z));
      put(float(ys[i] * h));
    }
    for (int i = 0; i < 4; ++i) {  // NORMAL: toward the camera (-z) = glTF -y
      put(0);
      put(-1);
      put(0);
    }
    for (int i = 0; i < 4; ++i) {  // TEXCOORD_0
      put(0.5f * (xs[i] + 1));
      put(0.5f * (ys[i] + 1));
    }
    const std::uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
    std::ofstream(dir_ / "quad.bin", std::ios::binary) << bin;
    std::string tex, img;
    for (size_t i = 0; i < images.size(); ++i) {
      tex += std::string(i ? "," : "") + "{\"source\":" + std::to_string(i) + ",\"sampler\":0}";
      img += std::string(i ? "," : "") + "{\"uri\":\"" + images[i] + "\"}";
    }
    const std::string uv = uv_accessor.empty()
                               ? "{\"bufferView\":2,\"componentType\":5126,\"count\":4,"
                                 "\"type\":\"VEC2\"}"
                               : uv_accessor;
    const std::string json =
        "{\"asset\":{\"version\":\"2.0\"}," + extra +
        "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"name\":\"quad\",\"mesh\":0}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,"
        "\"TEXCOORD_0\":2},\"indices\":3,\"material\":0}]}],"
        "\"materials\":[" +
        material + "]," + (images.empty() ? "" : "\"textures\":[" + tex + "],") +
        (images.empty() ? "" : "\"images\":[" + img + "],") + "\"samplers\":[" + sampler +
        "],"
        "\"buffers\":[{\"uri\":\"quad.bin\",\"byteLength\":" +
        std::to_string(bin.size()) +
        "}],\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},"
        "{\"buffer\":0,\"byteOffset\":48,\"byteLength\":48},"
        "{\"buffer\":0,\"byteOffset\":96,\"byteLength\":32},"
        "{\"buffer\":0,\"byteOffset\":128,\"byteLength\":12}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\","
        "\"min\":[" +
        std::to_string(-h) + "," + std::to_string(z) + "," + std::to_string(-h) + "],\"max\":[" +
        std::to_string(h) + "," + std::to_string(z) + "," + std::to_string(h) +
        "]},"
        "{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"}," +
        uv +
        ","
        "{\"bufferView\":3,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}]}";
    std::ofstream(dir_ / "quad.gltf") << json;
    return (dir_ / "quad.gltf").string();
  }

 private:
  fs::path dir_;
  static inline int counter_ = 0;
};

const char* kNearest = "{\"magFilter\":9728,\"minFilter\":9728}";

// Renders `mesh` with PBR shading, sun only (no ambient, black sky: nothing but the sun lights the
// surface), linear sensor, no MSAA; the sun toward `sun` (camera frame).
cv::Mat Render(const MeshData& mesh, const Eigen::Vector3d& sun, Shading shading,
               RenderedFrame* frame_out = nullptr, double sun_irradiance = 1.0) {
  std::string e;
  auto ctx = OsMesaContext::Create(&e);
  EXPECT_TRUE(ctx) << e;
  if (!ctx) return {};
  RenderOptions o;
  o.mesh = "quad.gltf";  // (the renderer is handed the mesh; the name is for messages)
  o.shading = shading;
  o.msaa_samples = 0;
  o.draw_beacons = false;
  o.sun_color = Eigen::Vector3d::Constant(sun_irradiance);
  o.ambient_color = {0, 0, 0};
  o.sky_zenith = {0, 0, 0};
  o.sky_horizon = {0, 0, 0};
  auto r = Renderer::Create(ctx.get(), mesh, o, kSize, kSize, &e);
  EXPECT_TRUE(r) << e;
  if (!r) return {};
  RenderView v;
  v.width = v.height = kSize;
  v.fx = v.fy = kF;
  v.cx = v.cy = kC;
  v.sun_camera = sun.normalized();
  RenderedFrame f;
  r->Render(v, {}, &f);
  if (frame_out) *frame_out = f;
  return f.rgb.clone();
}

double SrgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// glTF 2.0 Appendix B, the sun alone (irradiance pi, so that a white Lambert surface facing the
// sun is 1): radiance toward the camera from a surface point p (camera frame) with normal n.
Eigen::Vector3d Brdf(const Eigen::Vector3d& base, double metallic, double roughness,
                     const Eigen::Vector3d& n, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& sun) {
  const Eigen::Vector3d v = -p.normalized(), l = sun.normalized(), h = (l + v).normalized();
  roughness = std::clamp(roughness, 0.07, 1.0);
  const double a2 = std::pow(roughness, 4);
  const double nl = std::max(n.dot(l), 0.0), nv = std::max(n.dot(v), 1e-4),
               nh = std::max(n.dot(h), 0.0), vh = std::max(v.dot(h), 0.0);
  const Eigen::Vector3d f0 = (1 - metallic) * Eigen::Vector3d::Constant(0.04) + metallic * base;
  const Eigen::Vector3d c_diff = (1 - metallic) * base;
  const Eigen::Vector3d f = f0 + (Eigen::Vector3d::Ones() - f0) * std::pow(1 - vh, 5);
  const double d = nh * nh * (a2 - 1) + 1, dist = a2 / (M_PI * d * d);
  const double vis =
      0.5 / (nl * std::sqrt(nv * nv * (1 - a2) + a2) + nv * std::sqrt(nl * nl * (1 - a2) + a2));
  const Eigen::Vector3d diffuse = (Eigen::Vector3d::Ones() - f).cwiseProduct(c_diff) / M_PI;
  return M_PI * nl * (diffuse + f * dist * vis);
}

// The surface point of the quad at depth z under pixel (u, v).
Eigen::Vector3d PointAt(int u, int v, double z) {
  return Eigen::Vector3d((u - kC) / kF * z, (v - kC) / kF * z, z);
}

cv::Mat Rgba(int w, int h, const std::function<cv::Vec4b(int, int)>& texel) {
  cv::Mat m(h, w, CV_8UC4);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) m.at<cv::Vec4b>(j, i) = texel(i, j);
  return m;
}

TEST(PbrGl, TexturedQuadMatchesTheBrdfAtKnownTexels) {
  GltfDir dir;
  // 4 x 4 texels over a 4 m square at 10 m: each texel is 10 x 10 px, texel (i, j) spans
  // u in [79.5 + 10 i, 89.5 + 10 i), v likewise.
  const auto base = [](int i, int j) {
    return cv::Vec4b(uchar(40 + 50 * i), uchar(40 + 50 * j), 120, 255);
  };
  // Metallic-roughness: G = roughness, B = metallic (R unused); column 3 is metal.
  const auto mr = [](int i, int j) {
    return cv::Vec4b(0, uchar(80 + 40 * j), uchar(i == 3 ? 255 : 0), 255);
  };
  // Normal map: flat, but texel (1, 1) tilted toward -X (left) and (2, 2) toward -Y (down, in
  // the texture's convention +Y is up), both away from the sun.
  const auto nrm = [](int i, int j) {
    if (i == 1 && j == 1) return cv::Vec4b(26, 128, 200, 255);
    if (i == 2 && j == 2) return cv::Vec4b(128, 26, 200, 255);
    return cv::Vec4b(128, 128, 255, 255);
  };
  const std::string file =
      dir.Quad(10, 2,
               "{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0},"
               "\"metallicRoughnessTexture\":{\"index\":1}},\"normalTexture\":{\"index\":2}}",
               {dir.Png("base.png", Rgba(4, 4, base)), dir.Png("mr.png", Rgba(4, 4, mr)),
                dir.Png("normal.png", Rgba(4, 4, nrm))},
               kNearest);
  MeshData mesh;
  ASSERT_EQ(LoadGltfMesh(file, &mesh), "");
  ASSERT_EQ(mesh.images.size(), 3u);
  EXPECT_TRUE(mesh.unsupported.empty()) << mesh.unsupported[0];
  // The sun up and to the right, behind the camera.
  const Eigen::Vector3d sun(0.5, -0.5, -1.0);
  const cv::Mat img = Render(mesh, sun, Shading::kPbr);
  ASSERT_FALSE(img.empty());
  // The pixel inside texel (i, j), and the BRDF's 8-bit value there for a metallic and a normal.
  const auto pixel = [&](int i, int j) { return img.at<cv::Vec3b>(85 + 10 * j, 83 + 10 * i); };
  const auto expected = [&](int i, int j, double metallic, const Eigen::Vector3d& n) {
    const cv::Vec4b b = base(i, j);
    const Eigen::Vector3d albedo(SrgbToLinear(b[0] / 255.0), SrgbToLinear(b[1] / 255.0),
                                 SrgbToLinear(b[2] / 255.0));
    const Eigen::Vector3d w = 255.0 * Brdf(albedo, metallic, mr(i, j)[1] / 255.0, n,
                                           PointAt(83 + 10 * i, 85 + 10 * j, 10), sun);
    return Eigen::Vector3d(w.cwiseMin(255.0));
  };
  int checked = 0;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const cv::Vec4b t = nrm(i, j);
      // Tangent frame of the quad: tangent +x (u grows), bitangent cross(n, t) = -y (up in the
      // image: the normal texture's +Y), normal -z.
      const Eigen::Vector3d tn(t[0] / 255.0 * 2 - 1, t[1] / 255.0 * 2 - 1, t[2] / 255.0 * 2 - 1);
      const Eigen::Vector3d n =
          (tn.x() * Eigen::Vector3d::UnitX() - tn.y() * Eigen::Vector3d::UnitY() -
           tn.z() * Eigen::Vector3d::UnitZ())
              .normalized();
      const Eigen::Vector3d want = expected(i, j, mr(i, j)[2] / 255.0, n);
      const cv::Vec3b got = pixel(i, j);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(got[k], want[k], 1.5 + 0.02 * want[k])
            << "texel (" << i << ", " << j << ") channel " << k;
      ++checked;
    }
  EXPECT_EQ(checked, 16);
  // The maps matter: without them (metallic 0 on the metal texel, the flat normal on the tilted
  // ones) the same BRDF gives other pixels.
  const auto dn = [&](int i, int j, double metallic, const Eigen::Vector3d& n) {
    const Eigen::Vector3d w = expected(i, j, metallic, n);
    const cv::Vec3b p = pixel(i, j);
    return std::abs(p[0] - w[0]) + std::abs(p[1] - w[1]) + std::abs(p[2] - w[2]);
  };
  const Eigen::Vector3d flat = -Eigen::Vector3d::UnitZ();
  EXPECT_GT(dn(3, 1, 0.0, flat), 30) << "the metallic texel is not shaded as a dielectric";
  EXPECT_GT(dn(1, 1, 0.0, flat), 30) << "the normal map tilts texel (1, 1)";
  EXPECT_GT(dn(2, 2, 0.0, flat), 30) << "the normal map tilts texel (2, 2)";
}

TEST(PbrGl, MetallicSkinGlintsAtTheMirrorDirectionOfTheSun) {
  GltfDir dir;
  const std::string file = dir.Quad(
      10, 9,
      "{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.6,0.6,0.62,1],\"metallicFactor\":1,"
      "\"roughnessFactor\":0.15}}",
      {}, kNearest);
  MeshData mesh;
  ASSERT_EQ(LoadGltfMesh(file, &mesh), "");
  // The glint where the camera ray's mirror image off the plane (normal -z) is the sun:
  // r = (dx, dy, -dz) for the ray d through pixel (130, 70).
  const Eigen::Vector3d d((130 - kC) / kF, (70 - kC) / kF, 1.0);
  const Eigen::Vector3d sun(d.x(), d.y(), -d.z());
  for (const Shading shading : {Shading::kPbr, Shading::kLambert}) {
    // A dim sun, so that the glint's peak stays below saturation and can be located.
    const cv::Mat img = Render(mesh, sun, shading, nullptr, shading == Shading::kPbr ? 1e-3 : 1.0);
    ASSERT_FALSE(img.empty());
    cv::Mat grey;
    cv::cvtColor(img, grey, cv::COLOR_RGB2GRAY);
    double lo = 0, hi = 0;
    cv::Point at;
    cv::minMaxLoc(grey, &lo, &hi, nullptr, &at);
    if (shading == Shading::kPbr) {
      EXPECT_GT(hi, 60);
      EXPECT_LT(hi, 255);
      EXPECT_NEAR(at.x, 130, 1.5) << "the brightest pixel is at the mirror point";
      EXPECT_NEAR(at.y, 70, 1.5);
      // 30 px away (about 15 deg off the mirror direction) the skin is dark.
      for (const cv::Point off : {cv::Point(100, 70), cv::Point(160, 70), cv::Point(130, 100)})
        EXPECT_LT(grey.at<uchar>(off), 0.1 * hi) << off;
    } else {
      // Lambert: the same plane without a highlight, uniform under a distant sun.
      double inner_lo = 0,
             inner_hi = 0;  // inside the plane's edges (it ends 10 px from the border)
      cv::minMaxLoc(grey(cv::Rect(15, 15, kSize - 30, kSize - 30)), &inner_lo, &inner_hi);
      EXPECT_GT(inner_lo, 100);
      EXPECT_LE(inner_hi - inner_lo, 1);
    }
  }
}

TEST(PbrGl, AlphaMaskCutsAndEmissiveAdds) {
  GltfDir dir;
  // Left half transparent (cut away by the mask), right half opaque and glowing red.
  const auto base = [](int i, int) { return cv::Vec4b(200, 200, 200, uchar(i < 2 ? 0 : 255)); };
  const auto emissive = [](int, int) { return cv::Vec4b(255, 0, 0, 255); };
  const std::string file = dir.Quad(
      10, 2,
      "{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0},\"metallicFactor\":0},"
      "\"emissiveTexture\":{\"index\":1},\"emissiveFactor\":[0.5,0.5,0.5],"
      "\"alphaMode\":\"MASK\",\"alphaCutoff\":0.5,\"doubleSided\":true}",
      {dir.Png("base.png", Rgba(4, 4, base)), dir.Png("emissive.png", Rgba(4, 4, emissive))},
      kNearest);
  MeshData mesh;
  ASSERT_EQ(LoadGltfMesh(file, &mesh), "");
  RenderedFrame f;
  // The sun behind the quad: no sunlight on the side the camera sees.
  const cv::Mat img = Render(mesh, Eigen::Vector3d(0, 0, 1), Shading::kPbr, &f);
  ASSERT_FALSE(img.empty());
  const cv::Vec3b cut = img.at<cv::Vec3b>(100, 85), lit = img.at<cv::Vec3b>(100, 115);
  EXPECT_EQ(cut, cv::Vec3b(0, 0, 0)) << "the black sky shows through the mask";
  EXPECT_EQ(f.depth.at<float>(100, 85), 0.f) << "nor is it in the depth";
  EXPECT_NEAR(lit[0], 128, 2) << "emissive 0.5 x red";
  EXPECT_LE(lit[1], 1);
  EXPECT_NEAR(f.depth.at<float>(100, 115), 10.0, 0.01);
}

TEST(PbrGl, SingleSidedFacesAreCulledFromBehind) {
  GltfDir dir;
  // The quad with its winding reversed turns its back to the camera: nothing is drawn unless
  // the material is double-sided.
  for (const bool two : {false, true}) {
    const std::string file = dir.Quad(
        10, 2,
        std::string("{\"pbrMetallicRoughness\":{\"metallicFactor\":0},\"emissiveFactor\":[1,1,1],"
                    "\"doubleSided\":") +
            (two ? "true" : "false") + "}",
        {}, kNearest);
    MeshData mesh;
    ASSERT_EQ(LoadGltfMesh(file, &mesh), "");
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
      std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    const cv::Mat img = Render(mesh, Eigen::Vector3d(0, 0, -1), Shading::kPbr);
    ASSERT_FALSE(img.empty());
    if (two)
      EXPECT_GT(img.at<cv::Vec3b>(100, 100)[0], 200) << "double-sided: drawn";
    else
      EXPECT_EQ(img.at<cv::Vec3b>(100, 100), cv::Vec3b(0, 0, 0)) << "single-sided: culled";
  }
}

TEST(GltfMaterials, TablesTransformAndWhatIsNotSupported) {
  GltfDir dir;
  const std::string file =
      dir.Quad(10, 2,
               "{\"name\":\"skin\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.5,0.25,1,0.75],"
               "\"metallicFactor\":0.3,\"roughnessFactor\":0.4,\"baseColorTexture\":{\"index\":0,"
               "\"extensions\":{\"KHR_texture_transform\":{\"offset\":[0.5,0.25],\"scale\":[2,3],"
               "\"rotation\":0}}}},\"normalTexture\":{\"index\":0,\"scale\":0.5},"
               "\"occlusionTexture\":{\"index\":0,\"strength\":0.8,\"texCoord\":1},"
               "\"alphaMode\":\"BLEND\",\"extensions\":{\"KHR_materials_clearcoat\":{}}}",
               {dir.Png("t.png", Rgba(2, 2, [](int, int) { return cv::Vec4b(1, 2, 3, 4); }))},
               "{\"magFilter\":9728,\"minFilter\":9985,\"wrapS\":33071}",
               "\"extensionsUsed\":[\"KHR_texture_transform\",\"KHR_materials_clearcoat\"],");
  MeshData m;
  ASSERT_EQ(LoadGltfMesh(file, &m), "");
  ASSERT_EQ(m.materials.size(), 1u);
  const MeshMaterial& mat = m.materials[0];
  EXPECT_EQ(mat.name, "skin");
  EXPECT_FLOAT_EQ(mat.base_alpha, 0.75f);
  EXPECT_FLOAT_EQ(mat.metallic, 0.3f);
  EXPECT_FLOAT_EQ(mat.roughness, 0.4f);
  EXPECT_EQ(mat.alpha_mode, AlphaMode::kBlend);
  EXPECT_FLOAT_EQ(m.colors[0], 0.5f) << "the factor's RGB is the vertex colour";
  EXPECT_FLOAT_EQ(m.colors[1], 0.25f);
  EXPECT_EQ(mat.base_color.texture, 0);
  const float want[6] = {2, 0, 0.5f, 0, 3, 0.25f};  // T R S with no rotation
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(mat.base_color.transform[k], want[k]) << k;
  EXPECT_FLOAT_EQ(mat.normal.scale, 0.5f);
  EXPECT_FLOAT_EQ(mat.occlusion.scale, 0.8f);
  EXPECT_EQ(mat.occlusion.texcoord, 1);
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_EQ(m.textures[0].mag_filter, 9728);
  EXPECT_EQ(m.textures[0].min_filter, 9985);
  EXPECT_EQ(m.textures[0].wrap_s, 33071);
  EXPECT_EQ(m.textures[0].wrap_t, 10497);
  ASSERT_EQ(m.images.size(), 1u);
  ASSERT_EQ(m.images[0].rgba.size(), 16u);
  EXPECT_EQ(m.images[0].rgba[0], 1);
  EXPECT_EQ(m.images[0].rgba[3], 4) << "RGBA order, alpha kept";
  ASSERT_EQ(m.texcoords0.size(), 8u);
  EXPECT_FLOAT_EQ(m.texcoords0[2], 1.0f);
  ASSERT_EQ(m.nodes.size(), 1u);
  EXPECT_EQ(m.nodes[0].name, "quad");
  ASSERT_EQ(m.submeshes.size(), 1u);
  EXPECT_EQ(m.submeshes[0].node, 0);
  // Reported once each, by name.
  ASSERT_EQ(m.unsupported.size(), 2u);
  EXPECT_NE(m.unsupported[0].find("KHR_materials_clearcoat"), std::string::npos);
  EXPECT_NE(m.unsupported[1].find("KHR_materials_clearcoat"), std::string::npos);
}

TEST(GltfMaterials, RequiredExtensionsTheRendererLacksRefuseTheFile) {
  GltfDir dir;
  const std::string file = dir.Quad(10, 2, "{}", {}, kNearest,
                                    "\"extensionsUsed\":[\"KHR_draco_mesh_compression\"],"
                                    "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"],");
  MeshData m;
  const std::string e = LoadGltfMesh(file, &m);
  EXPECT_NE(e.find("quad.gltf: requires the extension KHR_draco_mesh_compression"),
            std::string::npos)
      << e;
}

TEST(GltfMaterials, NormalisedShortTexcoordsAndBadTextureIndices) {
  GltfDir dir;
  // TEXCOORD_0 as normalised unsigned shorts in the position's bytes would be wrong data; an
  // unnormalised integer accessor is refused with the accessor named.
  std::string file =
      dir.Quad(10, 2, "{}", {}, kNearest, "",
               "{\"bufferView\":2,\"componentType\":5123,\"count\":4,\"type\":\"VEC2\"}");
  MeshData m;
  std::string e = LoadGltfMesh(file, &m);
  EXPECT_NE(e.find("TEXCOORD_0) is unreadable"), std::string::npos) << e;
  file = dir.Quad(10, 2, "{}", {}, kNearest, "",
                  "{\"bufferView\":2,\"componentType\":5123,\"normalized\":true,\"count\":4,"
                  "\"type\":\"VEC2\"}");
  ASSERT_EQ(LoadGltfMesh(file, &m), "");
  for (float f : m.texcoords0) EXPECT_TRUE(f >= 0 && f <= 1);
  file = dir.Quad(10, 2, "{\"name\":\"x\",\"normalTexture\":{\"index\":3}}", {}, kNearest);
  e = LoadGltfMesh(file, &m);
  EXPECT_NE(e.find("material 'x' normalTexture: expected a texture index below 0, got 3"),
            std::string::npos)
      << e;
}

TEST(GltfMaterials, ImagesAreBoundedBeforeTheyAreDecoded) {
  GltfDir dir;
  const std::string material = "{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}}";
  // A PNG signature and IHDR declaring 20000 x 20000 (a decompression bomb would follow).
  static const char kBomb[] =
      "\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x4e\x20\0\0\x4e\x20\x08\x06\0\0\0";
  const std::string bomb(kBomb, sizeof kBomb - 1);  // 29 bytes: signature, IHDR, no CRC
  MeshData m;
  std::string e =
      LoadGltfMesh(dir.Quad(10, 2, material, {dir.Raw("bomb.png", bomb)}, kNearest), &m);
  EXPECT_NE(e.find("image 0 ('bomb.png'): expected at most 16384 texels per side"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("got 20000x20000"), std::string::npos) << e;
  e = LoadGltfMesh(dir.Quad(10, 2, material, {dir.Raw("text.png", "not an image")}, kNearest), &m);
  EXPECT_NE(e.find("image 0 ('text.png'): expected a PNG or JPEG image"), std::string::npos) << e;
  // Cut short after the header: the decoder fails, and says so.
  static const char kCut[] = "\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\0\x04\0\0\0\x04\x08\x06\0\0\0";
  e = LoadGltfMesh(
      dir.Quad(10, 2, material, {dir.Raw("cut.png", std::string(kCut, sizeof kCut - 1))}, kNearest),
      &m);
  EXPECT_NE(e.find("image 0 ('cut.png')"), std::string::npos) << e;
}

}  // namespace
}  // namespace mvrp
