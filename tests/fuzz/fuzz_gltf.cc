// libFuzzer target: the glTF mesh loader (mvrp::LoadGltfMesh).
//
// Input: a glTF file; written as mesh.glb when it starts with the binary magic "glTF", else as
// mesh.gltf (JSON). Any input must give a mesh or an error message.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "render/gltf_loader.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = mvrp_fuzz::TempDir() + (binary ? "/mesh.glb" : "/mesh.gltf");
  mvrp_fuzz::WriteFile(path, data, size);
  mvrp::MeshData mesh;
  (void)mvrp::LoadGltfMesh(path, &mesh);
  unlink(path.c_str());
  return 0;
}
