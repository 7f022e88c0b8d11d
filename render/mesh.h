// CPU-side triangle mesh in the tanker frame (axes as stated in estimator/imaging_model.h,
// metres), separate from its GPU upload (Magnum Trade::MeshData). One colour per vertex (the
// material's base colour).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mvrp {

struct MeshData {
  std::vector<float> positions;        // x, y, z per vertex
  std::vector<float> normals;          // unit normals, x, y, z per vertex
  std::vector<float> colors;           // linear r, g, b per vertex
  std::vector<std::uint32_t> indices;  // triangles

  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

}  // namespace mvrp
