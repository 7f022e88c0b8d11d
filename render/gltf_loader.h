// Loads a glTF 2.0 mesh (.glb or .gltf) into CPU mesh data. The only file that includes tinygltf.
//
// Every triangle primitive of every node of the default scene is taken, with node transforms
// applied; positions and normals are converted from glTF's axes (+Y up, +Z forward, +X left) to the
// tanker frame (X right, Y forward, Z up): tanker = (-x, z, y). Missing normals are computed
// (area-weighted); the colour is the material's baseColorFactor (or `default_color`).
#pragma once

#include <array>
#include <string>

#include "render/mesh.h"

namespace mvrp {

// "" on success, else a one-line error naming the file and what is wrong.
std::string LoadGltfMesh(const std::string& path, MeshData* mesh,
                         const std::array<float, 3>& default_color = {0.62f, 0.64f, 0.66f});

}  // namespace mvrp
