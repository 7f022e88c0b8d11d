// Loads a glTF 2.0 mesh (.glb or .gltf) into CPU mesh data. The only file that includes tinygltf.
//
// Every triangle primitive of every node of the default scene is taken, with node transforms
// applied; positions and normals are converted from glTF's axes (+Y up, +Z forward, +X left) to the
// tanker frame (X right, Y forward, Z up): tanker = (-x, z, y). Missing normals are computed
// (area-weighted); the colour is the material's baseColorFactor (or `default_color`); images are
// never decoded. The file and every buffer it names must be regular files, together at most
// kMaxGltfBytes. Non-finite positions or normals, and positions beyond ±1e5 m after the node
// transforms, are errors naming the mesh, primitive and accessor.
//
// `parts` (optional): the nodes named by its keys (and their descendants, unless named too) go
// into (*parts)[name] instead of `mesh`, each with its node transforms applied, so that the caller
// can move them (the tanker's boom); a name that no node has gives an empty part.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "render/mesh.h"

namespace mvrp {

constexpr std::uintmax_t kMaxGltfBytes = std::uintmax_t{1} << 30;  // 1 GiB

// "" on success, else a one-line error naming the file and what is wrong.
std::string LoadGltfMesh(const std::string& path, MeshData* mesh,
                         const std::array<float, 3>& default_color = {0.62f, 0.64f, 0.66f},
                         std::map<std::string, MeshData>* parts = nullptr);

}  // namespace mvrp
