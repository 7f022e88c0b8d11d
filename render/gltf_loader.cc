#include "render/gltf_loader.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "render/input_file.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;

// Every file tinygltf reads (the .gltf/.glb and the buffers it names) goes through here: regular
// files only, and all of them together at most kMaxGltfBytes.
struct ReadBudget {
  std::uintmax_t left = kMaxGltfBytes;
};
bool ReadWholeFileBounded(std::vector<unsigned char>* out, std::string* err,
                          const std::string& path, void* user) {
  auto* budget = static_cast<ReadBudget*>(user);
  if (std::string e = CheckInputFile(path, budget->left); !e.empty()) {
    if (err) *err += "'" + path + "' " + e;
    return false;
  }
  if (!tinygltf::ReadWholeFile(out, err, path, nullptr)) return false;
  if (out->size() > budget->left) {
    if (err) *err += "'" + path + "' grew past the size limit while being read";
    out->clear();
    return false;
  }
  budget->left -= out->size();
  return true;
}

// tinygltf's own FileExists opens the file, which blocks on a FIFO; stat does not.
bool FileExistsStat(const std::string& path, void*) {
  std::error_code ec;
  return fs::exists(path, ec);
}

// Images are not used (the colour is the material's factor): they are never decoded.
bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;
}

// Positions beyond this (metres) or non-finite ones are rejected: an aircraft is far smaller, and
// such values make the mesh vanish or the depth range collapse.
constexpr double kMaxCoordinateM = 1e5;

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
  std::map<std::string, MeshData>* parts = nullptr;  // nodes kept apart, by name
  // glTF nodes form disjoint trees (a node has at most one parent, scene roots are roots): a node
  // reached twice is an error, which also bounds the work (a fan-out of repeated children would
  // otherwise visit 2^depth nodes).
  std::vector<bool> visited;

  void Node(int index, const Eigen::Matrix4d& parent) {
    if (!error.empty()) return;
    if (index < 0 || index >= static_cast<int>(model.nodes.size()) || ++depth > 64) {
      error = path + ": invalid node hierarchy";
      return;
    }
    if (visited.empty()) visited.assign(model.nodes.size(), false);
    if (visited[index]) {
      error = path + ": node " + std::to_string(index) +
              " is reached twice (glTF nodes must form disjoint trees)";
      return;
    }
    visited[index] = true;
    const auto& n = model.nodes[index];
    const Eigen::Matrix4d world = parent * NodeMatrix(n);
    MeshData* const outer = mesh;
    if (parts && parts->count(n.name)) mesh = &(*parts)[n.name];
    if (n.mesh >= 0) {
      if (n.mesh >= static_cast<int>(model.meshes.size())) {
        error = path + ": node " + std::to_string(index) + " names a missing mesh";
        return;
      }
      const auto& prims = model.meshes[n.mesh].primitives;
      for (size_t i = 0; i < prims.size() && error.empty(); ++i)
        Primitive(prims[i], world, n.mesh, static_cast<int>(i));
    }
    for (int c : n.children) Node(c, world);
    mesh = outer;
    --depth;
  }

  // "mesh 0 primitive 1 (accessor 3, POSITION)" for messages.
  std::string Name(int mesh_index, int prim, int accessor, const char* what) const {
    return "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(prim) +
           (accessor >= 0 ? " (accessor " + std::to_string(accessor) + ", " + what + ")" : "");
  }

  void Primitive(const tinygltf::Primitive& p, const Eigen::Matrix4d& world, int mesh_index,
                 int prim) {
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) return;  // points/lines are skipped
    const auto pos_it = p.attributes.find("POSITION");
    std::vector<Eigen::Vector3f> pos, nrm;
    if (pos_it == p.attributes.end() || !ReadFloat3(model, pos_it->second, &pos)) {
      error = path + ": " + Name(mesh_index, prim, -1, "") +
              " has no readable float VEC3 POSITION accessor";
      return;
    }
    for (size_t i = 0; i < pos.size(); ++i)
      if (!pos[i].allFinite()) {
        error = path + ": " + Name(mesh_index, prim, pos_it->second, "POSITION") + ": vertex " +
                std::to_string(i) + " is not finite";
        return;
      }
    const auto n_it = p.attributes.find("NORMAL");
    const bool has_normals = n_it != p.attributes.end() && ReadFloat3(model, n_it->second, &nrm) &&
                             nrm.size() == pos.size();
    if (has_normals)
      for (size_t i = 0; i < nrm.size(); ++i)
        if (!nrm[i].allFinite()) {
          error = path + ": " + Name(mesh_index, prim, n_it->second, "NORMAL") + ": normal " +
                  std::to_string(i) + " is not finite";
          return;
        }
    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
      if (!ReadIndices(model, p.indices, &idx)) {
        error = path + ": " + Name(mesh_index, prim, p.indices, "indices") + " is unreadable";
        return;
      }
    } else {
      idx.resize(pos.size());
      for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
    }
    for (auto i : idx)
      if (i >= pos.size()) {
        error = path + ": " + Name(mesh_index, prim, p.indices, "indices") +
                ": an index points past the vertices";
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
      const Eigen::Vector3d w = (to_tanker * pos[i].cast<double>().homogeneous()).head<3>();
      if (!w.allFinite() || w.cwiseAbs().maxCoeff() > kMaxCoordinateM) {
        error = path + ": " + Name(mesh_index, prim, pos_it->second, "POSITION") + ": vertex " +
                std::to_string(i) + " lies at (" + std::to_string(w.x()).substr(0, 16) + ", " +
                std::to_string(w.y()).substr(0, 16) + ", " + std::to_string(w.z()).substr(0, 16) +
                ") m after the node transforms, outside ±" +
                std::to_string(static_cast<long>(kMaxCoordinateM)) + " m";
        return;
      }
      world_pos[i] = w.cast<float>();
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
                         const std::array<float, 3>& default_color,
                         std::map<std::string, MeshData>* parts) {
  if (std::string e = CheckInputFile(path, kMaxGltfBytes); !e.empty())
    return path + ": cannot open glTF file (" + e + ")";
  tinygltf::TinyGLTF gltf;
  ReadBudget budget;
  gltf.SetFsCallbacks({&FileExistsStat, &tinygltf::ExpandFilePath, &ReadWholeFileBounded,
                       &tinygltf::WriteWholeFile, &budget});
  gltf.SetImageLoader(&SkipImage, nullptr);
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
  std::map<std::string, MeshData> part_out;
  if (parts)
    for (const auto& kv : *parts) part_out[kv.first];
  Loader loader{model, path, default_color, &out, "", 0, parts ? &part_out : nullptr, {}};
  if (!model.scenes.empty()) {
    const int s =
        model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())
            ? model.defaultScene
            : 0;
    for (int n : model.scenes[s].nodes) loader.Node(n, Eigen::Matrix4d::Identity());
  } else {
    // No scene: every node that is nobody's child is a root.
    std::vector<bool> child(model.nodes.size(), false);
    for (const auto& node : model.nodes)
      for (int c : node.children)
        if (c >= 0 && c < static_cast<int>(child.size())) child[c] = true;
    for (size_t n = 0; n < model.nodes.size(); ++n)
      if (!child[n]) loader.Node(static_cast<int>(n), Eigen::Matrix4d::Identity());
  }
  if (!loader.error.empty()) return loader.error;
  if (out.indices.empty()) return path + ": the glTF file has no triangle mesh";
  *mesh = std::move(out);
  if (parts) *parts = std::move(part_out);
  return "";
}

}  // namespace mvrp
