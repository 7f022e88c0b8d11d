// The glTF loader on the shipped tanker and on broken files.
#include "render/gltf_loader.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <sys/stat.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace mvrp {
namespace {

namespace fs = std::filesystem;
const std::string kTanker = std::string(MVRP_SOURCE_DIR) + "/assets/tanker.glb";

struct Bounds {
  float lo[3] = {1e9f, 1e9f, 1e9f}, hi[3] = {-1e9f, -1e9f, -1e9f};
};
Bounds BoundsOf(const MeshData& m) {
  Bounds b;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    b.lo[i % 3] = std::min(b.lo[i % 3], m.positions[i]);
    b.hi[i % 3] = std::max(b.hi[i % 3], m.positions[i]);
  }
  return b;
}

TEST(GltfLoader, ShippedTankerIsAKc10SizedAircraftInTheTankerFrame) {
  MeshData m;
  ASSERT_EQ(LoadGltfMesh(kTanker, &m), "");
  EXPECT_GT(m.triangle_count(), 1000u);
  EXPECT_EQ(m.normals.size(), m.positions.size());
  EXPECT_EQ(m.colors.size(), m.positions.size());
  EXPECT_LT(fs::file_size(kTanker), 2u << 20);
  const Bounds b = BoundsOf(m);
  // X right (span ~50 m), Y forward (fuselage ~55 m), Z up (fin on top).
  EXPECT_NEAR(b.hi[0] - b.lo[0], 50.0, 1.0);
  EXPECT_NEAR(b.hi[0], -b.lo[0], 0.01) << "symmetric about X = 0";
  EXPECT_NEAR(b.hi[1], 27.5, 0.5) << "nose forward along +Y";
  EXPECT_LT(b.lo[1], -27.0);
  EXPECT_GT(b.hi[2], 10.0) << "fin up along +Z";
  for (float n : m.normals) EXPECT_TRUE(std::isfinite(n));
  for (auto i : m.indices) ASSERT_LT(i, m.vertex_count());
}

class BrokenGltf : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mvrp_gltf_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return (dir_ / name).string();
  }
  std::string Load(const std::string& path) {
    MeshData m;
    const std::string e = LoadGltfMesh(path, &m);
    EXPECT_TRUE(m.indices.empty()) << "nothing is returned on error";
    return e;
  }
  fs::path dir_;
};

TEST_F(BrokenGltf, MissingFile) {
  const std::string e = Load((dir_ / "none.glb").string());
  EXPECT_NE(e.find("none.glb: cannot open glTF file"), std::string::npos) << e;
}

TEST_F(BrokenGltf, GarbageBytes) {
  const std::string e = Load(Write("junk.glb", "this is not a glb file at all"));
  EXPECT_NE(e.find("junk.glb: not a valid glTF 2.0 file"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line";
}

TEST_F(BrokenGltf, TruncatedGlb) {
  std::ifstream in(kTanker, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string e = Load(Write("cut.glb", bytes.substr(0, bytes.size() / 2)));
  EXPECT_NE(e.find("cut.glb:"), std::string::npos) << e;
}

TEST_F(BrokenGltf, NoMesh) {
  const std::string e = Load(Write("empty.gltf",
                                   R"({"asset": {"version": "2.0"}, "scene": 0,
                                       "scenes": [{"nodes": [0]}], "nodes": [{"name": "n"}]})"));
  EXPECT_NE(e.find("empty.gltf: the glTF file has no triangle mesh"), std::string::npos) << e;
}

TEST_F(BrokenGltf, MalformedJson) {
  const std::string e = Load(Write("bad.gltf", R"({"asset": {"version": "2.0"}, "nodes": [)"));
  EXPECT_NE(e.find("bad.gltf: not a valid glTF 2.0 file"), std::string::npos) << e;
}

// One triangle as a .gltf with its buffer beside it (positions, then normals, all float32).
class GeometryGltf : public BrokenGltf {
 protected:
  std::string Triangle(const std::array<float, 9>& pos, const std::string& node = "{\"mesh\": 0}",
                       const std::array<float, 9>& nrm = {0, 0, 1, 0, 0, 1, 0, 0, 1}) {
    std::string bin(72, '\0');
    std::memcpy(&bin[0], pos.data(), 36);
    std::memcpy(&bin[36], nrm.data(), 36);
    Write("tri.bin", bin);
    return Write("tri.gltf",
                 R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
                     "nodes": [)" +
                     node + R"(],
                     "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}],
                     "buffers": [{"uri": "tri.bin", "byteLength": 72}],
                     "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                                     {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
                     "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3,
                                    "type": "VEC3"},
                                   {"bufferView": 1, "componentType": 5126, "count": 3,
                                    "type": "VEC3"}]})");
  }
};

TEST_F(GeometryGltf, AValidTriangleLoads) {
  MeshData m;
  EXPECT_EQ(LoadGltfMesh(Triangle({0, 0, 0, 1, 0, 0, 0, 1, 0}), &m), "");
  EXPECT_EQ(m.indices.size(), 3u);
}

TEST_F(GeometryGltf, NonFiniteOrAbsurdGeometryNamesTheAccessor) {
  const float nan = std::nanf("");
  const std::string a = Load(Triangle({0, 0, 0, nan, 0, 0, 0, 1, 0}));
  EXPECT_NE(a.find("tri.gltf: mesh 0 primitive 0 (accessor 0, POSITION): vertex 1 is not finite"),
            std::string::npos)
      << a;
  const std::string b = Load(Triangle({0, 0, 0, 1, 0, 0, 0, 3e38f, 0}));
  EXPECT_NE(b.find("tri.gltf: mesh 0 primitive 0 (accessor 0, POSITION): vertex 2 lies at"),
            std::string::npos)
      << b;
  const std::string c =
      Load(Triangle({0, 0, 0, 1, 0, 0, 0, 1, 0}, R"({"mesh": 0, "scale": [1e30, 1, 1]})"));
  EXPECT_NE(c.find("after the node transforms, outside ±100000 m"), std::string::npos) << c;
  const std::string d = Load(
      Triangle({0, 0, 0, 1, 0, 0, 0, 1, 0}, R"({"mesh": 0})", {0, 0, 1, 0, 0, INFINITY, 0, 0, 1}));
  EXPECT_NE(d.find("(accessor 1, NORMAL): normal 1 is not finite"), std::string::npos) << d;
}

TEST_F(GeometryGltf, SpecialFilesAreNamedAsSuch) {
  const std::string fifo = (dir_ / "fifo.glb").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(Load(fifo), fifo + ": cannot open glTF file (it is not a regular file (a FIFO))");
  EXPECT_EQ(Load(dir_.string()), dir_.string() + ": cannot open glTF file (it is a directory)");
  // A buffer that is a FIFO is refused, not read (reading it would block forever).
  const std::string gltf = Triangle({0, 0, 0, 1, 0, 0, 0, 1, 0});
  fs::remove(dir_ / "tri.bin");
  ASSERT_EQ(::mkfifo((dir_ / "tri.bin").c_str(), 0600), 0);
  EXPECT_NE(Load(gltf).find("it is not a regular file (a FIFO)"), std::string::npos) << Load(gltf);
}

// Issue 21 item 3: NORMALs of zero length would be NaN in the shader (a black surface, black
// pixels over the beacons behind it); they get the faces' normals, with a warning naming them.
TEST_F(GeometryGltf, ZeroLengthNormalsGetTheFacesNormals) {
  MeshData given, zero;
  ASSERT_EQ(LoadGltfMesh(Triangle({0, 0, 0, 1, 0, 0, 0, 1, 0}), &given), "");
  EXPECT_TRUE(given.warnings.empty());
  ASSERT_EQ(LoadGltfMesh(Triangle({0, 0, 0, 1, 0, 0, 0, 1, 0}, R"({"mesh": 0})",
                                  {0, 0, 1, 0, 0, 0, 0, 0, 0}),
                         &zero),
            "");
  ASSERT_EQ(zero.normals.size(), 9u);
  // The face's normal is the given +Z (counter-clockwise triangle), in the tanker frame.
  for (size_t i = 0; i < 9; ++i) EXPECT_NEAR(zero.normals[i], given.normals[i], 1e-6) << i;
  ASSERT_EQ(zero.warnings.size(), 1u);
  EXPECT_EQ(zero.warnings[0],
            "mesh 0 primitive 0 NORMAL: 2 of 3 normals have zero length (the faces' normals used)");
}

// Issue 21 item 16: a material index outside the file's materials is an error, not a silent
// default material.
TEST_F(GeometryGltf, AMaterialIndexOutsideTheMaterialsIsAnError) {
  std::string gltf = Triangle({0, 0, 0, 1, 0, 0, 0, 1, 0});
  std::ifstream in(gltf);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = R"("NORMAL": 1})";
  text.replace(text.find(key), key.size(), R"("NORMAL": 1}, "material": 99)");
  text.replace(text.rfind('}'), 1, R"(, "materials": [{"name": "paint"}]})");
  const std::string e = Load(Write("mat99.gltf", text));
  EXPECT_NE(e.find("mat99.gltf: mesh 0 primitive 0: material 99: expected an index below 1"),
            std::string::npos)
      << e;
}

// A PNG of w x h grey pixels.
std::string Png(int w, int h) {
  std::vector<uchar> buf;
  cv::imencode(".png", cv::Mat(h, w, CV_8UC1, cv::Scalar(128)), buf);
  return std::string(buf.begin(), buf.end());
}

// Issue 21 items 13 and 16: all of a file's images together are bounded (checked from their headers
// before decoding), and a texture whose image file is missing warns with the file's name.
TEST_F(GeometryGltf, TexturesAreBoundedTogetherAndMissingOnesNamed) {
  const std::string tri = Triangle({0, 0, 0, 1, 0, 0, 0, 1, 0});
  std::ifstream in(tri);
  const std::string base((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto with_images = [&](const std::string& name, const std::vector<std::string>& uris) {
    std::string text = base;
    std::string images = R"(, "images": [)", textures = R"(, "textures": [)";
    for (size_t i = 0; i < uris.size(); ++i) {
      images += (i ? ", " : "") + std::string(R"({"uri": ")") + uris[i] + "\"}";
      textures += (i ? ", " : "") + std::string(R"({"source": )") + std::to_string(i) + "}";
    }
    text.replace(text.rfind('}'), 1, images + "]" + textures + "]}");
    return Write(name, text);
  };
  Write("a.png", Png(64, 64));
  Write("b.png", Png(64, 64));
  Write("c.png", Png(64, 64));
  MeshData m;
  const std::string three = with_images("three.gltf", {"a.png", "b.png", "c.png"});
  EXPECT_EQ(LoadGltfMesh(three, &m, {0.5f, 0.5f, 0.5f}, nullptr, 3 * 64 * 64), "");
  EXPECT_EQ(m.images.size(), 3u);
  const std::string e = LoadGltfMesh(three, &m, {0.5f, 0.5f, 0.5f}, nullptr, 2 * 64 * 64);
  EXPECT_NE(e.find("image 2 ('c.png'): 64x64 texels, more than the file's images may still have "
                   "(8192 texels for all of them together)"),
            std::string::npos)
      << e;
  const std::string missing = with_images("missing.gltf", {"a.png", "gone.png"});
  MeshData n;
  ASSERT_EQ(LoadGltfMesh(missing, &n), "");
  std::string said;
  for (const auto& u : n.unsupported) said += u + "\n";
  EXPECT_NE(said.find("texture 1 of image 1 ('gone.png'), whose file " +
                      (dir_ / "gone.png").string() + " does not exist (drawn as if absent)"),
            std::string::npos)
      << said;
}

}  // namespace
}  // namespace mvrp
