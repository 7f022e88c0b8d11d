#include "render/gltf_loader.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace mvrp {
namespace {

// Reads accessor `index` as floats (VEC3) or indices (SCALAR); false when the layout is
// unsupported.
bool ReadFloat3(const tinygltf::Model& m, int index, std::vector<Eigen::Vector3f>* out) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) return false;
  const auto& a = m.accessors[index];
  if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT ||
      a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size()))
    return false;
  const auto& v = m.bufferViews[a.bufferView];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) return false;
  const auto& b = m.buffers[v.buffer].data;
  const size_t stride = a.ByteStride(v) > 0 ? a.ByteStride(v) : 12;
  const size_t start = v.byteOffset + a.byteOffset;
  // Written so that a huge count cannot wrap the bound around (64-bit overflow).
  if (a.count > 0 && (start > b.size() || b.size() - start < 12 ||
                      (a.count - 1) > (b.size() - start - 12) / stride))
    return false;
  out->resize(a.count);
  for (size_t i = 0; i < a.count; ++i) {
    float f[3];
    std::memcpy(f, b.data() + start + stride * i, 12);
    (*out)[i] = Eigen::Vector3f(f[0], f[1], f[2]);
  }
  return true;
}

bool ReadIndices(const tinygltf::Model& m, int index, std::vector<std::uint32_t>* out) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) return false;
  const auto& a = m.accessors[index];
  if (a.type != TINYGLTF_TYPE_SCALAR || a.bufferView < 0 ||
      a.bufferView >= static_cast<int>(m.bufferViews.size()))
    return false;
  const auto& v = m.bufferViews[a.bufferView];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) return false;
  const auto& b = m.buffers[v.buffer].data;
  const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
  if (size != 1 && size != 2 && size != 4) return false;
  const size_t stride = a.ByteStride(v) > 0 ? a.ByteStride(v) : size;
  const size_t start = v.byteOffset + a.byteOffset;
  if (a.count > 0 && (start > b.size() || b.size() - start < size_t(size) ||
                      (a.count - 1) > (b.size() - start - size) / stride))
    return false;
  out->resize(a.count);
  for (size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = b.data() + start + stride * i;
    std::uint32_t x = 0;
    if (size == 1)
      x = *p;
    else if (size == 2) {
      std::uint16_t s;
      std::memcpy(&s, p, 2);
      x = s;
    } else
      std::memcpy(&x, p, 4);
    (*out)[i] = x;
  }
  return true;
}

Eigen::Matrix4d NodeMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[c * 4 + r];
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3)
    t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    t.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return t.matrix();
}

struct Loader {
  const tinygltf::Model& model;
  const std::string& path;
  std::array<float, 3> default_color;
  MeshData* mesh;
  std::string error;
  int depth = 0;

  void Node(int index, const Eigen::Matrix4d& parent) {
    if (!error.empty()) return;
    if (index < 0 || index >= static_cast<int>(model.nodes.size()) || ++depth > 64) {
      error = path + ": invalid node hierarchy";
      return;
    }
    const auto& n = model.nodes[index];
    const Eigen::Matrix4d world = parent * NodeMatrix(n);
    if (n.mesh >= 0) {
      if (n.mesh >= static_cast<int>(model.meshes.size())) {
        error = path + ": node " + std::to_string(index) + " names a missing mesh";
        return;
      }
      for (const auto& prim : model.meshes[n.mesh].primitives) Primitive(prim, world);
    }
    for (int c : n.children) Node(c, world);
    --depth;
  }

  void Primitive(const tinygltf::Primitive& p, const Eigen::Matrix4d& world) {
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) return;  // points/lines are skipped
    const auto pos_it = p.attributes.find("POSITION");
    std::vector<Eigen::Vector3f> pos, nrm;
    if (pos_it == p.attributes.end() || !ReadFloat3(model, pos_it->second, &pos)) {
      error = path + ": a primitive has no readable float VEC3 POSITION accessor";
      return;
    }
    const auto n_it = p.attributes.find("NORMAL");
    const bool has_normals = n_it != p.attributes.end() && ReadFloat3(model, n_it->second, &nrm) &&
                             nrm.size() == pos.size();
    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
      if (!ReadIndices(model, p.indices, &idx)) {
        error = path + ": a primitive has an unreadable index accessor";
        return;
      }
    } else {
      idx.resize(pos.size());
      for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
    }
    for (auto i : idx)
      if (i >= pos.size()) {
        error = path + ": an index points past the vertices";
        return;
      }
    std::array<float, 3> color = default_color;
    if (p.material >= 0 && p.material < static_cast<int>(model.materials.size())) {
      const auto& f = model.materials[p.material].pbrMetallicRoughness.baseColorFactor;
      if (f.size() >= 3) color = {float(f[0]), float(f[1]), float(f[2])};
    }
    // glTF axes -> tanker frame.
    Eigen::Matrix4d axes = Eigen::Matrix4d::Zero();
    axes(0, 0) = -1;
    axes(1, 2) = 1;
    axes(2, 1) = 1;
    axes(3, 3) = 1;
    const Eigen::Matrix4d to_tanker = axes * world;
    const Eigen::Matrix3d normal_m = to_tanker.block<3, 3>(0, 0).inverse().transpose();
    const bool flip = to_tanker.block<3, 3>(0, 0).determinant() < 0;
    const auto base = static_cast<std::uint32_t>(mesh->vertex_count());
    std::vector<Eigen::Vector3f> world_pos(pos.size());
    for (size_t i = 0; i < pos.size(); ++i) {
      world_pos[i] = (to_tanker * pos[i].cast<double>().homogeneous()).head<3>().cast<float>();
    }
    if (!has_normals) {
      nrm.assign(pos.size(), Eigen::Vector3f::Zero());
      for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const Eigen::Vector3f n =
            (pos[idx[t + 1]] - pos[idx[t]]).cross(pos[idx[t + 2]] - pos[idx[t]]);
        for (int k = 0; k < 3; ++k) nrm[idx[t + k]] += n;
      }
    }
    for (size_t i = 0; i < pos.size(); ++i) {
      Eigen::Vector3d n = normal_m * nrm[i].cast<double>();
      if (n.norm() > 0) n.normalize();
      for (int k = 0; k < 3; ++k) {
        mesh->positions.push_back(world_pos[i][k]);
        mesh->normals.push_back(static_cast<float>(n[k]));
        mesh->colors.push_back(color[k]);
      }
    }
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
      mesh->indices.push_back(base + idx[t]);
      mesh->indices.push_back(base + idx[t + (flip ? 2 : 1)]);
      mesh->indices.push_back(base + idx[t + (flip ? 1 : 2)]);
    }
  }
};

}  // namespace

std::string LoadGltfMesh(const std::string& path, MeshData* mesh,
                         const std::array<float, 3>& default_color) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::is_regular_file(st))
    return path + ": cannot open glTF file (" +
           (ec                                  ? ec.message()
            : std::filesystem::is_directory(st) ? "it is a directory"
                                                : "no such file") +
           ")";
  tinygltf::TinyGLTF gltf;
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = std::filesystem::path(path).extension() == ".glb";
  const bool ok = binary ? gltf.LoadBinaryFromFile(&model, &err, &warn, path)
                         : gltf.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) {
    std::string e = err.empty() ? "unknown error" : err;
    for (char& c : e)
      if (c == '\n') c = ' ';
    while (!e.empty() && e.back() == ' ') e.pop_back();
    return path + ": not a valid glTF 2.0 file: " + e;
  }
  MeshData out;
  Loader loader{model, path, default_color, &out, "", 0};
  if (!model.scenes.empty()) {
    const int s =
        model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())
            ? model.defaultScene
            : 0;
    for (int n : model.scenes[s].nodes) loader.Node(n, Eigen::Matrix4d::Identity());
  } else {
    for (size_t n = 0; n < model.nodes.size(); ++n)
      loader.Node(static_cast<int>(n), Eigen::Matrix4d::Identity());
  }
  if (!loader.error.empty()) return loader.error;
  if (out.indices.empty()) return path + ": the glTF file has no triangle mesh";
  *mesh = std::move(out);
  return "";
}

}  // namespace mvrp
