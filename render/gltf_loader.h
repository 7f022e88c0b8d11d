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
// be regular files, together at most kMaxGltfBytes; each image at most 16384 texels a side and
// 2^26 in all, and all of them together at most 2^27 texels (checked from their headers before they
// are decoded). Non-finite positions, normals or attributes, positions beyond ±1e5 m after the node
// transforms, and a primitive's material index outside the file's materials, are errors naming
// the mesh, primitive and accessor. NORMALs of zero length get the faces' normals, and a texture
// whose image is missing (its file named) or undecodable is drawn as if absent, each with a
// warning (MeshData::warnings, MeshData::unsupported).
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
// All of a file's images together (decoded RGBA8, then uploaded with mipmaps): 128 Mtexels, 512 MiB
// of texels, about 1.4 GB with the decoder's and GL's copies.
constexpr std::uint64_t kMaxGltfTotalTexels = std::uint64_t{1} << 27;

// "" on success, else a one-line error naming the file and what is wrong. `max_total_texels` bounds
// all images together (the default but for tests).
std::string LoadGltfMesh(const std::string& path, MeshData* mesh,
                         const std::array<float, 3>& default_color = {0.62f, 0.64f, 0.66f},
                         std::map<std::string, MeshData>* parts = nullptr,
                         std::uint64_t max_total_texels = kMaxGltfTotalTexels);

}  // namespace mvrp
