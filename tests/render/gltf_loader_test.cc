// The glTF loader on the shipped tanker and on broken files.
#include "render/gltf_loader.h"

#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace
}  // namespace mvrp
