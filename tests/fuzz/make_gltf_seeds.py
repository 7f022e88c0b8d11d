#!/usr/bin/python3
"""Writes the glTF seeds of fuzz_gltf (corpus/fuzz_gltf/): tiny valid files, a few hundred bytes.

tri.glb: one triangle (float VEC3 positions, uint16 indices, a material) under a translated node.
quad_normals.glb: two triangles with normals and uint8 indices, a child node with a matrix.
tri_datauri.gltf: JSON with the buffer as a base64 data URI, no indices (implicit), rotated node.
"""
import base64
import json
import os
import struct
import sys

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "fuzz_gltf")


def pad4(b, fill):
    return b + fill * ((4 - len(b) % 4) % 4)


def glb(gltf, binary):
    j = pad4(json.dumps(gltf, separators=(",", ":")).encode(), b" ")
    b = pad4(binary, b"\0")
    body = struct.pack("<II", len(j), 0x4E4F534A) + j + struct.pack("<II", len(b), 0x004E4942) + b
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def floats(*v):
    return struct.pack("<%df" % len(v), *v)


def tri():
    pos = floats(0, 0, 0, 1, 0, 0, 0, 1, 0)
    idx = pad4(struct.pack("<3H", 0, 1, 2), b"\0")
    data = pos + idx
    g = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [1, 2, 3]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.6, 0.7, 1]}}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "buffers": [{"byteLength": len(data)}],
    }
    return glb(g, data)


def quad_normals():
    pos = floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0)
    nrm = floats(0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1)
    idx = pad4(bytes([0, 1, 2, 0, 2, 3]), b"\0")
    data = pos + nrm + idx
    g = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"children": [1], "scale": [2, 2, 2]},
                  {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2,
                                    "mode": 4}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5121, "count": 6, "type": "SCALAR"},
        ],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96},
                        {"buffer": 0, "byteOffset": 96, "byteLength": 6}],
        "buffers": [{"byteLength": len(data)}],
    }
    return glb(g, data)


def tri_datauri():
    data = floats(0, 0, 0, 0, 0, 1, 1, 0, 0)
    g = {
        "asset": {"version": "2.0"},
        "nodes": [{"mesh": 0, "rotation": [0, 0.7071068, 0, 0.7071068]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 0, 1]}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,"
                     + base64.b64encode(data).decode()}],
    }
    return json.dumps(g, indent=1).encode() + b"\n"


def main():
    os.makedirs(out, exist_ok=True)
    for name, blob in [("tri.glb", tri()), ("quad_normals.glb", quad_normals()),
                       ("tri_datauri.gltf", tri_datauri())]:
        with open(os.path.join(out, name), "wb") as f:
            f.write(blob)
        print(name, len(blob), "bytes", file=sys.stderr)


if __name__ == "__main__":
    main()
