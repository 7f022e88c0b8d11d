#include "render/gltf_loader.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "util/image_header.h"
#include "util/input_file.h"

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

// Images are decoded by OpenCV (PNG and JPEG, the two glTF allows; 8 or 16 bits, grey, grey +
// alpha, RGB or RGBA) into 8-bit RGBA, at most kMaxTextureSide per side.
constexpr int kMaxTextureSide = 16384;
constexpr std::uint64_t kMaxTexels = std::uint64_t{1} << 26;  // 64 Mtexels: 256 MiB as RGBA8
// What the image loader gets from tinygltf as `user`: the model (to check embedded images'
// views) and the texels still allowed.
struct DecodeContext {
  const tinygltf::Model* model = nullptr;
  std::uint64_t texels_left = kMaxGltfTotalTexels, max_texels = kMaxGltfTotalTexels;
};

// How an image is named in errors: its index, and its uri when short and not a data uri.
std::string ImageName(const tinygltf::Image& image, int index) {
  return "image " + std::to_string(index) +
         (image.uri.empty() || image.uri.size() > 80 || image.uri.rfind("data:", 0) == 0
              ? std::string()
              : " ('" + image.uri + "')");
}

// Whether an embedded image's bytes are its buffer view's, inside its buffer (`user` is the model).
bool ViewInBuffer(const tinygltf::Image& image, const unsigned char* bytes, int size,
                  const void* user) {
  const auto* model = static_cast<const tinygltf::Model*>(user);
  const auto& views = model->bufferViews;
  return image.bufferView < static_cast<int>(views.size()) && views[image.bufferView].buffer >= 0 &&
         views[image.bufferView].buffer < static_cast<int>(model->buffers.size()) && [&] {
           const auto& v = views[image.bufferView];
           const auto& data = model->buffers[v.buffer].data;
           return v.byteOffset <= data.size() && v.byteLength <= data.size() - v.byteOffset &&
                  bytes == data.data() + v.byteOffset && size_t(size) == v.byteLength;
         }();
}

// The size the header declares, *w x *h, within the limits; false and *err otherwise.
bool CheckDeclaredSize(const unsigned char* bytes, int size, const std::string& what,
                       std::string* err, std::uint64_t* w, std::uint64_t* h) {
  if (!bytes || size <= 0 || !DeclaredImageSize(bytes, size_t(size), w, h)) {
    if (err) *err += what + ": expected a PNG or JPEG image";
    return false;
  }
  if (*w == 0 || *h == 0 || *w > kMaxTextureSide || *h > kMaxTextureSide || *w * *h > kMaxTexels) {
    if (err)
      *err += what + ": expected at most " + std::to_string(kMaxTextureSide) +
              " texels per side and " + std::to_string(kMaxTexels) + " in all, got " +
              std::to_string(*w) + "x" + std::to_string(*h);
    return false;
  }
  return true;
}

// Decodes the bytes into *m, 8 bits per channel, of the declared size w x h; false and *err
// otherwise.
bool DecodeTo8Bit(const unsigned char* bytes, int size, std::uint64_t w, std::uint64_t h,
                  const std::string& what, std::string* err, cv::Mat* m) {
  try {
    *m = cv::imdecode(cv::Mat(1, size, CV_8UC1, const_cast<unsigned char*>(bytes)),
                      cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    m->release();
  }
  if (m->empty() || m->dims != 2) {
    if (err) *err += what + ": expected a PNG or JPEG image, which could not be decoded";
    return false;
  }
  if (static_cast<std::uint64_t>(m->cols) != w || static_cast<std::uint64_t>(m->rows) != h) {
    if (err) *err += what + ": the decoded size differs from the one its header declares";
    return false;
  }
  if (m->depth() == CV_16U)
    m->convertTo(*m, CV_8U, 1.0 / 257.0);
  else if (m->depth() != CV_8U) {
    if (err) *err += what + ": expected 8 or 16 bits per channel";
    return false;
  }
  return true;
}

// The 8-bit image m (grey, grey + alpha, BGR or BGRA) as RGBA in *rgba; false and *err otherwise.
bool ToRgba(const cv::Mat& m, const std::string& what, std::string* err, cv::Mat* rgba) {
  switch (m.channels()) {
    case 1:
      cv::cvtColor(m, *rgba, cv::COLOR_GRAY2RGBA);
      break;
    case 2: {  // grey + alpha
      std::vector<cv::Mat> ga;
      cv::split(m, ga);
      cv::merge(std::vector<cv::Mat>{ga[0], ga[0], ga[0], ga[1]}, *rgba);
      break;
    }
    case 3:
      cv::cvtColor(m, *rgba, cv::COLOR_BGR2RGBA);
      break;
    case 4:
      cv::cvtColor(m, *rgba, cv::COLOR_BGRA2RGBA);
      break;
    default:
      if (err) *err += what + ": expected 1 to 4 channels";
      return false;
  }
  return true;
}

// `user` is the model being loaded: tinygltf hands an embedded image's bytes as its buffer view's
// offset and length without checking them against the buffer, so they are checked here.
bool DecodeImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                 const unsigned char* bytes, int size, void* user) {
  const std::string what = ImageName(*image, index);
  auto* ctx = static_cast<DecodeContext*>(user);
  if (image->bufferView >= 0 && !ViewInBuffer(*image, bytes, size, ctx->model)) {
    if (err) *err += what + ": its buffer view lies outside its buffer";
    return false;
  }
  std::uint64_t w = 0, h = 0;
  if (!CheckDeclaredSize(bytes, size, what, err, &w, &h)) return false;
  if (w * h > ctx->texels_left) {
    if (err)
      *err += what + ": " + std::to_string(w) + "x" + std::to_string(h) +
              " texels, more than the file's images may still have (" +
              std::to_string(ctx->max_texels) + " texels for all of them together)";
    return false;
  }
  ctx->texels_left -= w * h;
  cv::Mat m;
  if (!DecodeTo8Bit(bytes, size, w, h, what, err, &m)) return false;
  cv::Mat rgba;
  if (!ToRgba(m, what, err, &rgba)) return false;
  image->width = rgba.cols;
  image->height = rgba.rows;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(rgba.datastart, rgba.dataend);
  return true;
}

// Positions beyond this (metres) or non-finite ones are rejected: an aircraft is far smaller, and
// such values make the mesh vanish or the depth range collapse.
constexpr double kMaxCoordinateM = 1e5;

// Reads accessor `index` as `n` floats per element: float components, or (where `normalized_ok`)
// normalised unsigned byte / short as the specification allows for texture coordinates and
// colours. false when the layout is unsupported or the data lies outside its buffer.
// Where accessor a's elements of esize bytes lie: *base is the first (nullptr when a has none)
// and *stride the step between them. false when its view or buffer is missing or the elements
// reach past the buffer (written so that a huge count cannot wrap the bound around).
bool AccessorSpan(const tinygltf::Model& m, const tinygltf::Accessor& a, size_t esize,
                  const unsigned char** base, size_t* stride) {
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size())) return false;
  const auto& v = m.bufferViews[a.bufferView];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) return false;
  const auto& b = m.buffers[v.buffer].data;
  *stride = a.ByteStride(v) > 0 ? a.ByteStride(v) : esize;
  const size_t start = v.byteOffset + a.byteOffset;
  *base = nullptr;
  if (a.count == 0) return true;
  if (start > b.size() || b.size() - start < esize ||
      (a.count - 1) > (b.size() - start - esize) / *stride)
    return false;
  *base = b.data() + start;
  return true;
}

bool ReadFloats(const tinygltf::Model& m, int index, int n, bool normalized_ok,
                std::vector<float>* out) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) return false;
  const auto& a = m.accessors[index];
  if (tinygltf::GetNumComponentsInType(a.type) != n) return false;
  const int ct = a.componentType;
  const bool is_float = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (!is_float && !(normalized_ok && a.normalized &&
                     (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                      ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)))
    return false;
  const size_t csize = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(ct));
  const unsigned char* base = nullptr;
  size_t stride = 0;
  if (!AccessorSpan(m, a, csize * n, &base, &stride)) return false;
  out->resize(a.count * n);
  for (size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = base + stride * i;
    for (int k = 0; k < n; ++k) {
      float f;
      if (is_float) {
        std::memcpy(&f, p + 4 * k, 4);
      } else if (csize == 1) {
        f = p[k] / 255.0f;
      } else {
        std::uint16_t s;
        std::memcpy(&s, p + 2 * k, 2);
        f = s / 65535.0f;
      }
      (*out)[i * n + k] = f;
    }
  }
  return true;
}

bool ReadFloat3(const tinygltf::Model& m, int index, std::vector<Eigen::Vector3f>* out) {
  std::vector<float> f;
  if (!ReadFloats(m, index, 3, /*normalized_ok=*/false, &f)) return false;
  out->resize(f.size() / 3);
  for (size_t i = 0; i < out->size(); ++i)
    (*out)[i] = Eigen::Vector3f(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
  return true;
}

bool ReadIndices(const tinygltf::Model& m, int index, std::vector<std::uint32_t>* out) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) return false;
  const auto& a = m.accessors[index];
  if (a.type != TINYGLTF_TYPE_SCALAR) return false;
  const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
  if (size != 1 && size != 2 && size != 4) return false;
  const unsigned char* base = nullptr;
  size_t stride = 0;
  if (!AccessorSpan(m, a, size_t(size), &base, &stride)) return false;
  out->resize(a.count);
  for (size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = base + stride * i;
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

// KHR_texture_transform of a texture info as MeshData's 2x3 matrix (offset, rotation, scale:
// uv' = T R S uv), and its texCoord override.
void TextureTransform(const tinygltf::ExtensionMap& ext, TextureSlot* slot) {
  const auto it = ext.find("KHR_texture_transform");
  if (it == ext.end() || !it->second.IsObject()) return;
  const tinygltf::Value& v = it->second;
  const auto pair = [&](const char* key, double d0, double d1) {
    if (!v.Has(key)) return std::array<double, 2>{d0, d1};
    const tinygltf::Value& a = v.Get(key);
    if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
      return std::array<double, 2>{d0, d1};
    return std::array<double, 2>{a.Get(0).GetNumberAsDouble(), a.Get(1).GetNumberAsDouble()};
  };
  const auto offset = pair("offset", 0, 0), scale = pair("scale", 1, 1);
  const double r = v.Has("rotation") && v.Get("rotation").IsNumber()
                       ? v.Get("rotation").GetNumberAsDouble()
                       : 0.0;
  const double c = std::cos(r), s = std::sin(r);
  const double m[6] = {c * scale[0],  s * scale[1], offset[0],
                       -s * scale[0], c * scale[1], offset[1]};
  for (int k = 0; k < 6; ++k) slot->transform[k] = std::isfinite(m[k]) ? float(m[k]) : (k % 4 == 0);
  if (v.Has("texCoord") && v.Get("texCoord").IsInt())
    slot->texcoord = v.Get("texCoord").GetNumberAsInt();
}

// The extensions the renderer implements; any other in extensionsUsed is reported, and one in
// extensionsRequired refuses the file (the specification's rule).
bool Supported(const std::string& ext) {
  return ext == "KHR_texture_transform" || ext == "KHR_materials_emissive_strength";
}

struct Loader {
  const tinygltf::Model& model;
  const std::string& path;
  std::array<float, 3> default_color;
  MeshData* mesh;    // where the current node's geometry goes (the main mesh or a part)
  MeshData* tables;  // the main mesh: materials, textures, images, nodes
  std::string error;
  int depth = 0;
  std::map<std::string, MeshData>* parts = nullptr;  // nodes kept apart, by name
  // glTF nodes form disjoint trees (a node has at most one parent, scene roots are roots): a node
  // reached twice is an error, which also bounds the work (a fan-out of repeated children would
  // otherwise visit 2^depth nodes).
  std::vector<bool> visited;
  std::set<std::string> reported;

  void Unsupported(const std::string& what) {
    if (reported.insert(what).second) tables->unsupported.push_back(what);
  }
  void Warn(const std::string& what) {
    if (reported.insert(what).second) tables->warnings.push_back(what);
  }

  // glTF axes -> tanker frame.
  static Eigen::Matrix4d Axes() {
    Eigen::Matrix4d axes = Eigen::Matrix4d::Zero();
    axes(0, 0) = -1;
    axes(1, 2) = 1;
    axes(2, 1) = 1;
    axes(3, 3) = 1;
    return axes;
  }

  bool Slot(const std::string& material, const char* key, int index, int texcoord,
            const tinygltf::ExtensionMap& ext, double scale, TextureSlot* slot) {
    if (index < 0) return true;
    if (index >= static_cast<int>(model.textures.size())) {
      error = path + ": material '" + material + "' " + key + ": expected a texture index below " +
              std::to_string(model.textures.size()) + ", got " + std::to_string(index);
      return false;
    }
    slot->texture = index;
    slot->texcoord = texcoord;
    slot->scale = std::isfinite(scale) ? float(scale) : 1.0f;
    TextureTransform(ext, slot);
    if (slot->texcoord < 0 || slot->texcoord > 1) {
      Unsupported("TEXCOORD_" + std::to_string(slot->texcoord) + " (material '" + material + "' " +
                  key + "; only sets 0 and 1 are read: set 0 used)");
      slot->texcoord = 0;
    }
    return true;
  }

  // Materials, textures and images into the main mesh's tables.
  bool Tables() {
    Images();
    Textures();
    return Materials();
  }

  // The images, decoded ones with their RGBA texels.
  void Images() {
    for (size_t i = 0; i < model.images.size(); ++i) {
      const auto& im = model.images[i];
      MeshImage out;
      out.name = !im.name.empty() ? im.name : im.uri.rfind("data:", 0) == 0 ? "" : im.uri;
      if (out.name.empty()) out.name = "image " + std::to_string(i);
      if (im.component == 4 && im.bits == 8 && im.width > 0 && im.height > 0 &&
          im.image.size() == size_t(im.width) * im.height * 4) {
        out.width = im.width;
        out.height = im.height;
        out.rgba = im.image;
      }
      tables->images.push_back(std::move(out));
    }
  }

  // The textures, with their images (after Images) and sampler settings.
  void Textures() {
    for (size_t i = 0; i < model.textures.size(); ++i) {
      const auto& t = model.textures[i];
      MeshTexture out;
      if (t.source < 0 || t.source >= static_cast<int>(model.images.size()) ||
          tables->images[t.source].rgba.empty()) {
        const bool has_image = t.source >= 0 && t.source < static_cast<int>(model.images.size());
        std::string why = "without an image";
        if (has_image) {
          const auto& im = model.images[t.source];
          why = "of " + ImageName(im, t.source);
          if (!im.uri.empty() && im.uri.rfind("data:", 0) != 0) {
            std::error_code ec;
            const fs::path file = fs::path(path).parent_path() / im.uri;
            why += fs::exists(file, ec) ? ", which could not be decoded"
                                        : ", whose file " + file.string() + " does not exist";
          } else {
            why += ", which could not be decoded";
          }
        }
        Unsupported("texture " + std::to_string(i) + " " + why + " (drawn as if absent)");
      } else {
        out.image = t.source;
      }
      if (t.sampler >= 0 && t.sampler < static_cast<int>(model.samplers.size())) {
        const auto& sm = model.samplers[t.sampler];
        if (sm.magFilter == 9728 || sm.magFilter == 9729) out.mag_filter = sm.magFilter;
        if (sm.minFilter >= 9728 && sm.minFilter <= 9987 &&
            (sm.minFilter <= 9729 || sm.minFilter >= 9984))
          out.min_filter = sm.minFilter;
        for (auto [in, o] : {std::pair{sm.wrapS, &out.wrap_s}, std::pair{sm.wrapT, &out.wrap_t}})
          if (in == 33071 || in == 33648 || in == 10497) *o = in;
      }
      for (const auto& kv : t.extensions)
        Unsupported("texture extension " + kv.first + " (ignored)");
      tables->textures.push_back(out);
    }
  }

  // The materials; false (with the error set) when one names a missing texture.
  bool Materials() {
    for (size_t i = 0; i < model.materials.size(); ++i) {
      const auto& m = model.materials[i];
      const auto& pbr = m.pbrMetallicRoughness;
      MeshMaterial out;
      out.name = m.name.empty() ? "material " + std::to_string(i) : m.name;
      if (pbr.baseColorFactor.size() == 4 && std::isfinite(pbr.baseColorFactor[3]))
        out.base_alpha = float(std::clamp(pbr.baseColorFactor[3], 0.0, 1.0));
      if (std::isfinite(pbr.metallicFactor))
        out.metallic = float(std::clamp(pbr.metallicFactor, 0.0, 1.0));
      if (std::isfinite(pbr.roughnessFactor))
        out.roughness = float(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
      double strength = 1.0;
      if (const auto it = m.extensions.find("KHR_materials_emissive_strength");
          it != m.extensions.end() && it->second.Has("emissiveStrength") &&
          it->second.Get("emissiveStrength").IsNumber())
        strength = it->second.Get("emissiveStrength").GetNumberAsDouble();
      if (m.emissiveFactor.size() == 3)
        for (int k = 0; k < 3; ++k) {
          const double e = m.emissiveFactor[k] * strength;
          out.emissive[k] = std::isfinite(e) ? float(std::clamp(e, 0.0, 1e4)) : 0.0f;
        }
      if (m.alphaMode == "MASK")
        out.alpha_mode = AlphaMode::kMask;
      else if (m.alphaMode == "BLEND")
        out.alpha_mode = AlphaMode::kBlend;
      if (std::isfinite(m.alphaCutoff)) out.alpha_cutoff = float(m.alphaCutoff);
      out.double_sided = m.doubleSided;
      if (!Slot(out.name, "baseColorTexture", pbr.baseColorTexture.index,
                pbr.baseColorTexture.texCoord, pbr.baseColorTexture.extensions, 1.0,
                &out.base_color) ||
          !Slot(out.name, "metallicRoughnessTexture", pbr.metallicRoughnessTexture.index,
                pbr.metallicRoughnessTexture.texCoord, pbr.metallicRoughnessTexture.extensions, 1.0,
                &out.metallic_roughness) ||
          !Slot(out.name, "normalTexture", m.normalTexture.index, m.normalTexture.texCoord,
                m.normalTexture.extensions, m.normalTexture.scale, &out.normal) ||
          !Slot(out.name, "occlusionTexture", m.occlusionTexture.index, m.occlusionTexture.texCoord,
                m.occlusionTexture.extensions, std::clamp(m.occlusionTexture.strength, 0.0, 1.0),
                &out.occlusion) ||
          !Slot(out.name, "emissiveTexture", m.emissiveTexture.index, m.emissiveTexture.texCoord,
                m.emissiveTexture.extensions, 1.0, &out.emissive_map))
        return false;
      for (const auto& kv : m.extensions)
        if (!Supported(kv.first)) Unsupported("material extension " + kv.first + " (ignored)");
      tables->materials.push_back(std::move(out));
    }
    return true;
  }

  void Node(int index, const Eigen::Matrix4d& parent, int parent_node) {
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
    MeshNode node;
    node.name = n.name;
    node.parent = parent_node;
    const Eigen::Matrix4f tanker_from_node = (Axes() * world).cast<float>();
    std::memcpy(node.tanker_from_node, tanker_from_node.data(), sizeof node.tanker_from_node);
    const int self = static_cast<int>(tables->nodes.size());
    tables->nodes.push_back(std::move(node));
    if (n.skin >= 0) Unsupported("skins (not applied)");
    MeshData* const outer = mesh;
    if (parts && parts->count(n.name)) mesh = &(*parts)[n.name];
    if (n.mesh >= 0) {
      if (n.mesh >= static_cast<int>(model.meshes.size())) {
        error = path + ": node " + std::to_string(index) + " names a missing mesh";
        return;
      }
      const auto& prims = model.meshes[n.mesh].primitives;
      for (size_t i = 0; i < prims.size() && error.empty(); ++i)
        Primitive(prims[i], world, n.mesh, static_cast<int>(i), self);
    }
    for (int c : n.children) Node(c, world, self);
    mesh = outer;
    --depth;
  }

  // "mesh 0 primitive 1 (accessor 3, POSITION)" for messages.
  std::string Name(int mesh_index, int prim, int accessor, const char* what) const {
    return "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(prim) +
           (accessor >= 0 ? " (accessor " + std::to_string(accessor) + ", " + what + ")" : "");
  }

  // An optional attribute of n floats per vertex; empty when absent. false (with the error set)
  // when present but unreadable, of another count, or not finite.
  bool Attribute(const tinygltf::Primitive& p, const char* key, int n, bool normalized_ok,
                 size_t count, int mesh_index, int prim, std::vector<float>* out) {
    out->clear();
    const auto it = p.attributes.find(key);
    if (it == p.attributes.end()) return true;
    if (!ReadFloats(model, it->second, n, normalized_ok, out) || out->size() != count * n) {
      error = path + ": " + Name(mesh_index, prim, it->second, key) + " is unreadable (expected " +
              std::to_string(count) + " elements of " + std::to_string(n) +
              (normalized_ok ? " floats or normalised integers)" : " floats)");
      return false;
    }
    for (size_t i = 0; i < out->size(); ++i)
      if (!std::isfinite((*out)[i])) {
        error = path + ": " + Name(mesh_index, prim, it->second, key) + ": element " +
                std::to_string(i / n) + " is not finite";
        return false;
      }
    return true;
  }

  // A primitive's vertex attributes and triangle indices as read from its accessors.
  struct PrimitiveData {
    int pos_accessor = -1;  // POSITION's accessor, for messages
    std::vector<Eigen::Vector3f> pos, nrm;
    bool has_normals = false;
    std::vector<float> uv0, uv1, tangent, color;
    int color_n = 0;  // COLOR_0's floats per vertex (3 or 4); 0 when absent
    std::vector<std::uint32_t> idx;
  };

  void Primitive(const tinygltf::Primitive& p, const Eigen::Matrix4d& world, int mesh_index,
                 int prim, int node) {
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) {
      Unsupported("points, lines and strips (mesh " + std::to_string(mesh_index) + " primitive " +
                  std::to_string(prim) + ": not drawn; only triangle lists are)");
      return;
    }
    if (!p.targets.empty()) Unsupported("morph targets (not applied)");
    PrimitiveData d;
    if (!PositionsAndNormals(p, mesh_index, prim, &d) ||
        !OtherAttributes(p, mesh_index, prim, &d) || !Indices(p, mesh_index, prim, &d))
      return;
    std::array<float, 3> base = default_color;
    int material = -1;
    if (p.material < -1 || p.material >= static_cast<int>(model.materials.size())) {
      error =
          path + ": " + Name(mesh_index, prim, -1, "") + ": material " +
          std::to_string(p.material) + ": expected " +
          (model.materials.empty() ? std::string("none (the file has no materials)")
                                   : "an index below " + std::to_string(model.materials.size()));
      return;
    }
    if (p.material >= 0) {
      material = p.material;
      const auto& f = model.materials[p.material].pbrMetallicRoughness.baseColorFactor;
      if (f.size() >= 3) base = {float(f[0]), float(f[1]), float(f[2])};
    }
    const Eigen::Matrix4d to_tanker = Axes() * world;
    const bool flip = to_tanker.block<3, 3>(0, 0).determinant() < 0;
    const auto base_vertex = static_cast<std::uint32_t>(mesh->vertex_count());
    std::vector<Eigen::Vector3f> world_pos;
    if (!WorldPositions(d, to_tanker, mesh_index, prim, &world_pos)) return;
    if (!d.has_normals)
      FaceNormals(&d);
    else
      RepairZeroNormals(&d, mesh_index, prim);
    Vertices(d, world_pos, to_tanker, flip, base);
    Triangles(d.idx, base_vertex, flip, material, node);
  }

  // POSITION, all finite, and NORMAL where readable and of as many vertices (then all finite);
  // false (with the error set) otherwise.
  bool PositionsAndNormals(const tinygltf::Primitive& p, int mesh_index, int prim,
                           PrimitiveData* d) {
    const auto pos_it = p.attributes.find("POSITION");
    if (pos_it == p.attributes.end() || !ReadFloat3(model, pos_it->second, &d->pos)) {
      error = path + ": " + Name(mesh_index, prim, -1, "") +
              " has no readable float VEC3 POSITION accessor";
      return false;
    }
    d->pos_accessor = pos_it->second;
    for (size_t i = 0; i < d->pos.size(); ++i)
      if (!d->pos[i].allFinite()) {
        error = path + ": " + Name(mesh_index, prim, pos_it->second, "POSITION") + ": vertex " +
                std::to_string(i) + " is not finite";
        return false;
      }
    const auto n_it = p.attributes.find("NORMAL");
    d->has_normals = n_it != p.attributes.end() && ReadFloat3(model, n_it->second, &d->nrm) &&
                     d->nrm.size() == d->pos.size();
    if (d->has_normals)
      for (size_t i = 0; i < d->nrm.size(); ++i)
        if (!d->nrm[i].allFinite()) {
          error = path + ": " + Name(mesh_index, prim, n_it->second, "NORMAL") + ": normal " +
                  std::to_string(i) + " is not finite";
          return false;
        }
    return true;
  }

  // TEXCOORD_0, TEXCOORD_1, TANGENT and COLOR_0 (VEC4 or VEC3); false (with the error set) when
  // one is present but unreadable.
  bool OtherAttributes(const tinygltf::Primitive& p, int mesh_index, int prim, PrimitiveData* d) {
    const size_t count = d->pos.size();
    if (!Attribute(p, "TEXCOORD_0", 2, true, count, mesh_index, prim, &d->uv0) ||
        !Attribute(p, "TEXCOORD_1", 2, true, count, mesh_index, prim, &d->uv1) ||
        !Attribute(p, "TANGENT", 4, false, count, mesh_index, prim, &d->tangent))
      return false;
    if (const auto it = p.attributes.find("COLOR_0"); it != p.attributes.end()) {
      d->color_n = it->second >= 0 && it->second < static_cast<int>(model.accessors.size()) &&
                           model.accessors[it->second].type == TINYGLTF_TYPE_VEC4
                       ? 4
                       : 3;
      if (!Attribute(p, "COLOR_0", d->color_n, true, count, mesh_index, prim, &d->color))
        return false;
    }
    return true;
  }

  // The triangle indices (0, 1, 2, ... without an indices accessor), all below the vertex count;
  // false (with the error set) otherwise.
  bool Indices(const tinygltf::Primitive& p, int mesh_index, int prim, PrimitiveData* d) {
    if (p.indices >= 0) {
      if (!ReadIndices(model, p.indices, &d->idx)) {
        error = path + ": " + Name(mesh_index, prim, p.indices, "indices") + " is unreadable";
        return false;
      }
    } else {
      d->idx.resize(d->pos.size());
      for (size_t i = 0; i < d->idx.size(); ++i) d->idx[i] = static_cast<std::uint32_t>(i);
    }
    for (auto i : d->idx)
      if (i >= d->pos.size()) {
        error = path + ": " + Name(mesh_index, prim, p.indices, "indices") +
                ": an index points past the vertices";
        return false;
      }
    return true;
  }

  // The positions in the tanker frame, each finite and within kMaxCoordinateM; false (with the
  // error set) otherwise.
  bool WorldPositions(const PrimitiveData& d, const Eigen::Matrix4d& to_tanker, int mesh_index,
                      int prim, std::vector<Eigen::Vector3f>* world_pos) {
    world_pos->resize(d.pos.size());
    for (size_t i = 0; i < d.pos.size(); ++i) {
      const Eigen::Vector3d w = (to_tanker * d.pos[i].cast<double>().homogeneous()).head<3>();
      if (!w.allFinite() || w.cwiseAbs().maxCoeff() > kMaxCoordinateM) {
        error = path + ": " + Name(mesh_index, prim, d.pos_accessor, "POSITION") + ": vertex " +
                std::to_string(i) + " lies at (" + std::to_string(w.x()).substr(0, 16) + ", " +
                std::to_string(w.y()).substr(0, 16) + ", " + std::to_string(w.z()).substr(0, 16) +
                ") m after the node transforms, outside ±" +
                std::to_string(static_cast<long>(kMaxCoordinateM)) + " m";
        return false;
      }
      (*world_pos)[i] = w.cast<float>();
    }
    return true;
  }

  // Vertex normals, in the glTF frame, as the sums of the unnormalised normals of the triangles
  // around each vertex.
  // NORMALs of zero length (which the shader would turn into NaN: a black surface, and black
  // pixels over what lies behind it) get the faces' normals, with a warning.
  void RepairZeroNormals(PrimitiveData* d, int mesh_index, int prim) {
    size_t zero = 0;
    for (const auto& n : d->nrm) zero += n.squaredNorm() == 0.0f;
    if (!zero) return;
    PrimitiveData faces;
    faces.pos = d->pos;
    faces.idx = d->idx;
    FaceNormals(&faces);
    for (size_t i = 0; i < d->nrm.size(); ++i)
      if (d->nrm[i].squaredNorm() == 0.0f) d->nrm[i] = faces.nrm[i];
    Warn(Name(mesh_index, prim, -1, "") + " NORMAL: " + std::to_string(zero) + " of " +
         std::to_string(d->nrm.size()) + " normals have zero length (the faces' normals used)");
  }

  static void FaceNormals(PrimitiveData* d) {
    const auto& pos = d->pos;
    const auto& idx = d->idx;
    d->nrm.assign(pos.size(), Eigen::Vector3f::Zero());
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
      const Eigen::Vector3f n =
          (pos[idx[t + 1]] - pos[idx[t]]).cross(pos[idx[t + 2]] - pos[idx[t]]);
      for (int k = 0; k < 3; ++k) d->nrm[idx[t + k]] += n;
    }
  }

  // Appends the vertices to the current mesh: positions, normals, colours (the base colour
  // factor `base` times COLOR_0), texture coordinates and tangents, in the tanker frame.
  void Vertices(const PrimitiveData& d, const std::vector<Eigen::Vector3f>& world_pos,
                const Eigen::Matrix4d& to_tanker, bool flip, const std::array<float, 3>& base) {
    const Eigen::Matrix3d normal_m = to_tanker.block<3, 3>(0, 0).inverse().transpose();
    const Eigen::Matrix3d linear = to_tanker.block<3, 3>(0, 0);
    const auto& tangent = d.tangent;
    for (size_t i = 0; i < d.pos.size(); ++i) {
      Eigen::Vector3d n = normal_m * d.nrm[i].cast<double>();
      if (n.norm() > 0) n.normalize();
      for (int k = 0; k < 3; ++k) {
        mesh->positions.push_back(world_pos[i][k]);
        mesh->normals.push_back(static_cast<float>(n[k]));
        // The base colour factor times COLOR_0 (the factor itself without vertex colours).
        mesh->colors.push_back(d.color_n ? base[k] * d.color[d.color_n * i + k] : base[k]);
      }
      for (int k = 0; k < 2; ++k) {
        mesh->texcoords0.push_back(d.uv0.empty() ? 0.0f : d.uv0[2 * i + k]);
        mesh->texcoords1.push_back(d.uv1.empty() ? 0.0f : d.uv1[2 * i + k]);
      }
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      float w = 0;
      if (!tangent.empty()) {
        t = linear * Eigen::Vector3d(tangent[4 * i], tangent[4 * i + 1], tangent[4 * i + 2]);
        if (t.norm() > 0) t.normalize();
        w = tangent[4 * i + 3] < 0 ? -1.0f : 1.0f;
        if (flip) w = -w;  // a mirroring transform turns the bitangent
      }
      for (int k = 0; k < 3; ++k) mesh->tangents.push_back(static_cast<float>(t[k]));
      mesh->tangents.push_back(w);
    }
  }

  // Appends the triangles (wound the other way under a mirroring transform) to the current mesh
  // as a submesh of `material` and `node`, or as more of the last one where they continue it.
  void Triangles(const std::vector<std::uint32_t>& idx, std::uint32_t base_vertex, bool flip,
                 int material, int node) {
    Submesh sub;
    sub.first_index = static_cast<std::uint32_t>(mesh->indices.size());
    sub.material = material;
    sub.node = node;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
      mesh->indices.push_back(base_vertex + idx[t]);
      mesh->indices.push_back(base_vertex + idx[t + (flip ? 2 : 1)]);
      mesh->indices.push_back(base_vertex + idx[t + (flip ? 1 : 2)]);
    }
    sub.index_count = static_cast<std::uint32_t>(mesh->indices.size()) - sub.first_index;
    if (sub.index_count == 0) return;
    // Consecutive primitives of one node and material make one run.
    if (!mesh->submeshes.empty() && mesh->submeshes.back().material == sub.material &&
        mesh->submeshes.back().node == sub.node &&
        mesh->submeshes.back().first_index + mesh->submeshes.back().index_count == sub.first_index)
      mesh->submeshes.back().index_count += sub.index_count;
    else
      mesh->submeshes.push_back(sub);
  }
};

}  // namespace

std::string LoadGltfMesh(const std::string& path, MeshData* mesh,
                         const std::array<float, 3>& default_color,
                         std::map<std::string, MeshData>* parts, std::uint64_t max_total_texels) {
  if (std::string e = CheckInputFile(path, kMaxGltfBytes); !e.empty())
    return path + ": cannot open glTF file (" + e + ")";
  tinygltf::TinyGLTF gltf;
  ReadBudget budget;
  gltf.SetFsCallbacks({&FileExistsStat, &tinygltf::ExpandFilePath, &ReadWholeFileBounded,
                       &tinygltf::WriteWholeFile, &budget});
  tinygltf::Model model;
  DecodeContext decode;
  decode.model = &model;
  decode.texels_left = decode.max_texels = max_total_texels;
  gltf.SetImageLoader(&DecodeImage, &decode);
  std::string err, warn;
  const bool binary = std::filesystem::path(path).extension() == ".glb";
  bool ok = false;
  try {  // tinygltf indexes buffers with at() in places (an empty buffer with an image view)
    ok = binary ? gltf.LoadBinaryFromFile(&model, &err, &warn, path)
                : gltf.LoadASCIIFromFile(&model, &err, &warn, path);
  } catch (const std::exception& e) {
    ok = false;
    err += std::string("the file's indices point outside its data (") + e.what() + ")";
  }
  if (!ok) {
    std::string e = err.empty() ? "unknown error" : err;
    for (char& c : e)
      if (c == '\n') c = ' ';
    while (!e.empty() && e.back() == ' ') e.pop_back();
    return path + ": not a valid glTF 2.0 file: " + e;
  }
  for (const std::string& ext : model.extensionsRequired)
    if (!Supported(ext))
      return path + ": requires the extension " + ext +
             ", which the renderer does not support (supported: KHR_texture_transform, "
             "KHR_materials_emissive_strength)";
  MeshData out;
  std::map<std::string, MeshData> part_out;
  if (parts)
    for (const auto& kv : *parts) part_out[kv.first];
  Loader loader{model, path, default_color, &out, &out, "", 0, parts ? &part_out : nullptr, {}, {}};
  for (const std::string& ext : model.extensionsUsed)
    if (!Supported(ext)) loader.Unsupported("extension " + ext + " (ignored)");
  if (!model.animations.empty()) loader.Unsupported("animations (not played)");
  if (!loader.Tables()) return loader.error;
  if (!model.scenes.empty()) {
    const int s =
        model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())
            ? model.defaultScene
            : 0;
    for (int n : model.scenes[s].nodes) loader.Node(n, Eigen::Matrix4d::Identity(), -1);
  } else {
    // No scene: every node that is nobody's child is a root.
    std::vector<bool> child(model.nodes.size(), false);
    for (const auto& node : model.nodes)
      for (int c : node.children)
        if (c >= 0 && c < static_cast<int>(child.size())) child[c] = true;
    for (size_t n = 0; n < model.nodes.size(); ++n)
      if (!child[n]) loader.Node(static_cast<int>(n), Eigen::Matrix4d::Identity(), -1);
  }
  if (!loader.error.empty()) return loader.error;
  if (out.indices.empty()) return path + ": the glTF file has no triangle mesh";
  *mesh = std::move(out);
  if (parts) *parts = std::move(part_out);
  return "";
}

}  // namespace mvrp
