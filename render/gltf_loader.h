// Loads a glTF 2.0 mesh (.glb or .gltf) into CPU mesh data. The only file that includes tinygltf.
//
// Every triangle primitive of every node of the default scene is taken, with node transforms
// applied; positions, normals and tangents are converted from glTF's axes (+Y up, +Z forward, +X
// left) to the tanker frame (X right, Y forward, Z up): tanker = (-x, z, y). Missing normals are
// computed (area-weighted). The vertex colour is the material's baseColorFactor (or
// `default_color` without a material) times COLOR_0. Materials (metallic-roughness, normal,
// occlusion and emissive textures, alpha modes, KHR_texture_transform,
// KHR_materials_emissive_strength), samplers and images (PNG or JPEG, embedded in a .glb or beside
// a .gltf, decoded to RGBA8 by OpenCV) are read into the mesh's tables, and the node tree is kept
// (MeshData::nodes, each run of triangles names its node). What the file uses and the renderer
// does not draw is listed in MeshData::unsupported, each thing once; an extension the file
// requires and the renderer lacks is an error. The file and every buffer and image it names must
// be regular files, together at most kMaxGltfBytes. Non-finite positions, normals or attributes,
// and positions beyond ±1e5 m after the node transforms, are errors naming the mesh, primitive and
// accessor.
//
// `parts` (optional): the nodes named by its keys (and their descendants, unless named too) go
// into (*parts)[name] instead of `mesh`, each with its node transforms applied, so that the caller
// can move them (the tanker's boom); a name that no node has gives an empty part. Their runs of
// triangles use the materials, textures and nodes of `mesh` (the parts' own tables stay empty).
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
