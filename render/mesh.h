// CPU-side triangle mesh in the tanker frame (axes as stated in estimator/imaging_model.h,
// metres), separate from its GPU upload (Magnum Trade::MeshData), with the glTF 2.0 materials of
// its primitives (metallic-roughness PBR, as the specification defines them) and their decoded
// textures, and the node tree it came from.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mvrp {

// A decoded image: 8-bit RGBA, rows top first (the first texel is glTF texture coordinate (0, 0)).
struct MeshImage {
  std::string name;  // the image's name or URI, for messages
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};

// A texture: an image and its sampler (glTF's numeric GL enums; glTF's defaults when the texture
// names no sampler: linear filtering with mipmaps, repeat).
struct MeshTexture {
  int image = -1;
  int mag_filter = 9729;  // LINEAR
  int min_filter = 9987;  // LINEAR_MIPMAP_LINEAR
  int wrap_s = 10497;     // REPEAT
  int wrap_t = 10497;
};

// A material's use of a texture: which one, which TEXCOORD_n set, KHR_texture_transform as the
// 2x3 matrix uv' = M (u, v, 1) (row-major), and the slot's scalar (normalTexture.scale,
// occlusionTexture.strength, else 1).
struct TextureSlot {
  int texture = -1;  // index into MeshData::textures; -1 = none
  int texcoord = 0;  // 0 or 1
  float transform[6] = {1, 0, 0, 0, 1, 0};
  float scale = 1;
};

enum class AlphaMode { kOpaque, kMask, kBlend };

struct MeshMaterial {
  std::string name;
  // The base colour's RGB factor is in the vertex colours (MeshData::colors); its alpha is here.
  float base_alpha = 1;
  float metallic = 1, roughness = 1;  // glTF's defaults
  float emissive[3] = {0, 0, 0};      // times KHR_materials_emissive_strength
  TextureSlot base_color, metallic_roughness, normal, occlusion, emissive_map;
  AlphaMode alpha_mode = AlphaMode::kOpaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
};

// A node of the glTF scene, kept as a tree: its name, its parent (-1 for a root) and its rest
// transform (tanker frame from node frame, column-major 4x4; the geometry below is already in the
// tanker frame at this rest pose).
struct MeshNode {
  std::string name;
  int parent = -1;
  float tanker_from_node[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

// A run of triangles (indices [first_index, first_index + index_count)) with one material (-1 =
// none: the hull colour, no textures) from one node.
struct Submesh {
  std::uint32_t first_index = 0, index_count = 0;
  int material = -1;
  int node = -1;
};

struct MeshData {
  std::vector<float> positions;        // x, y, z per vertex
  std::vector<float> normals;          // unit normals, x, y, z per vertex
  std::vector<float> colors;           // linear r, g, b per vertex: base colour factor x COLOR_0
  std::vector<float> texcoords0;       // u, v per vertex (0 where the primitive has none)
  std::vector<float> texcoords1;       // u, v per vertex
  std::vector<float> tangents;         // x, y, z, w per vertex; all 0 where the file gives none
  std::vector<std::uint32_t> indices;  // triangles
  std::vector<Submesh> submeshes;      // empty = one run of all indices without a material
  std::vector<MeshMaterial> materials;
  std::vector<MeshTexture> textures;
  std::vector<MeshImage> images;
  std::vector<MeshNode> nodes;
  // What the file uses that the renderer does not draw, one line each, named (e.g. "extension
  // KHR_materials_clearcoat (ignored)"); the caller reports them once.
  std::vector<std::string> unsupported;
  // What the loader repaired or could not use, drawn anyway (e.g. "mesh 0 primitive 0 NORMAL: 12
  // normals of zero length (the faces' normals used)"); reported once like the above.
  std::vector<std::string> warnings;

  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
  bool textured() const { return !textures.empty(); }
};

}  // namespace mvrp
