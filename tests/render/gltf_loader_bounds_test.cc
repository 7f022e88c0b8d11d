// The glTF loader's accessor bounds on counts that overflow the bound computation (found in
// review while writing tests/fuzz/fuzz_gltf, which aborts on it; its regression seed is
// tests/fuzz/corpus/fuzz_gltf/regress_count_overflow.gltf).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "render/gltf_loader.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;

// One triangle (3 float VEC3 positions, 36 bytes in a data URI), its accessor count replaced.
std::string TriangleWithCount(const std::string& count, const std::string& type = "VEC3",
                              int component = 5126) {
  return R"({"asset": {"version": "2.0"}, "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
               {"bufferView": 0, "componentType": )" +
         std::to_string(component) + R"(, "count": )" + count + R"(, "type": ")" + type +
         R"("}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}],
 "buffers": [{"byteLength": 36, "uri":
   "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAAAAAAAIA/AACAPwAAAAAAAAAA"}]})";
}

class GltfBounds : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mvrp_gltf_bounds_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Load(const std::string& json) {
    const std::string path = (dir_ / "mesh.gltf").string();
    std::ofstream(path, std::ios::binary) << json;
    MeshData m;
    const std::string e = LoadGltfMesh(path, &m);
    EXPECT_TRUE(e.empty() || m.indices.empty()) << "nothing is returned on error";
    return e;
  }
  fs::path dir_;
};

TEST_F(GltfBounds, InRangeIndexAccessorLoads) {
  EXPECT_EQ(Load(TriangleWithCount("3", "SCALAR", 5125)), "");
}

TEST_F(GltfBounds, IndexCountThatWrapsTheBoundIsRejected) {
  // 4 * (2^62) wraps to 0 in 64 bits: the old bound check passed and resize() threw.
  const std::string e = Load(TriangleWithCount("4611686018427387905", "SCALAR", 5125));
  EXPECT_NE(e.find("(accessor 1, indices) is unreadable"), std::string::npos) << e;
}

TEST_F(GltfBounds, PositionCountThatWrapsTheBoundIsRejected) {
  // 12 * (2^62) wraps to 0 in 64 bits.
  std::string json = TriangleWithCount("3", "SCALAR", 5125);
  json.replace(json.find("\"count\": 3"), 10, "\"count\": 4611686018427387905");
  const std::string e = Load(json);
  EXPECT_NE(e.find("POSITION"), std::string::npos) << e;
}

TEST_F(GltfBounds, CountOnePastTheBufferIsRejected) {
  const std::string e = Load(TriangleWithCount("10", "SCALAR", 5125));
  EXPECT_NE(e.find("(accessor 1, indices) is unreadable"), std::string::npos) << e;
}

// Found by fuzz_gltf: each of 40 nodes lists the next one twice as a child (2^40 visits). glTF
// nodes form disjoint trees, so a node reached twice is an error, at once.
TEST(GltfNodes, ANodeReachedTwiceIsRejected) {
  MeshData mesh;
  const std::string e = LoadGltfMesh(
      std::string(MVRP_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_gltf/regress_node_fanout.gltf",
      &mesh);
  EXPECT_NE(e.find("is reached twice"), std::string::npos) << e;
}

}  // namespace
}  // namespace mvrp
