#!/usr/bin/env python3
"""assets/make_tanker.py: both assets are deterministic and in sync with the committed files, the
detailed one is a valid, small glb whose textures decode and whose hull is the plain one's.

    /usr/bin/python3 tests/assets/make_tanker_test.py   (from the source directory; ctest TankerAsset)
"""
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "assets", "make_tanker.py")
MAX_BYTES = 4 * 1024 * 1024


def generate(out, *flags):
    subprocess.run([sys.executable, SCRIPT, *flags, "--out", out], check=True, cwd=ROOT,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    with open(out, "rb") as f:
        return f.read()


def parse_glb(data):
    """(json, bin) of a glb, asserting its container layout."""
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2, (magic, version)
    assert length == len(data), (length, len(data))
    jlen, jtype = struct.unpack_from("<I4s", data, 12)
    assert jtype == b"JSON" and jlen % 4 == 0
    gltf = json.loads(data[20:20 + jlen])
    blen, btype = struct.unpack_from("<I4s", data, 20 + jlen)
    assert btype == b"BIN\x00"
    binary = data[28 + jlen:28 + jlen + blen]
    assert len(binary) == blen and 28 + jlen + blen == len(data)
    return gltf, binary


def decode_png(png):
    """(width, height, rows) of an 8-bit RGB PNG, checking signature, CRCs and filter bytes."""
    assert png[:8] == b"\x89PNG\r\n\x1a\n", "PNG signature"
    i, idat, w = 8, b"", None
    while i < len(png):
        n, tag = struct.unpack_from(">I4s", png, i)
        body = png[i + 8:i + 8 + n]
        (crc,) = struct.unpack_from(">I", png, i + 8 + n)
        assert zlib.crc32(tag + body) & 0xFFFFFFFF == crc, f"CRC of {tag}"
        if tag == b"IHDR":
            w, h, depth, ctype = struct.unpack_from(">IIBB", body)
            assert (depth, ctype) == (8, 2), (depth, ctype)
        elif tag == b"IDAT":
            idat += body
        i += 12 + n
    assert w is not None and tag == b"IEND"
    raw = zlib.decompress(idat)
    assert len(raw) == h * (1 + 3 * w), "IDAT size"
    assert all(raw[y * (1 + 3 * w)] <= 4 for y in range(h)), "filter bytes"
    return w, h, raw


def accessor(gltf, binary, index):
    a = gltf["accessors"][index]
    v = gltf["bufferViews"][a["bufferView"]]
    fmt = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[a["type"]]
    code = {5126: "f", 5125: "I"}[a["componentType"]]
    size = 4 * fmt * a["count"]
    assert v["byteOffset"] + size <= len(binary) and size <= v["byteLength"]
    vals = struct.unpack_from(f"<{fmt * a['count']}{code}", binary, v["byteOffset"])
    return [vals[k:k + fmt] for k in range(0, len(vals), fmt)] if fmt > 1 else list(vals)


def triangles(gltf, binary, prim):
    """The primitive's triangles as sorted position triples (winding-independent)."""
    pos = accessor(gltf, binary, prim["attributes"]["POSITION"])
    idx = accessor(gltf, binary, prim["indices"])
    return sorted(tuple(sorted(pos[i] for i in idx[k:k + 3])) for k in range(0, len(idx), 3))


def content(glb):
    """A glb without its PNG streams' bytes: the JSON less the image views' offsets and lengths,
    the buffer before the first image (the geometry), and every image's decoded pixels."""
    gltf, binary = parse_glb(glb)
    views = {im["bufferView"] for im in gltf["images"]}
    first = min(gltf["bufferViews"][v]["byteOffset"] for v in views)
    pixels = []
    for v in sorted(views):
        bv = gltf["bufferViews"][v]
        pixels.append(decode_png(binary[bv["byteOffset"]:bv["byteOffset"] + bv["byteLength"]]))
        gltf["bufferViews"][v] = {"image": True}
    for k, bv in enumerate(gltf["bufferViews"]):
        assert k in views or bv["byteOffset"] + bv["byteLength"] <= first, "geometry after images"
    del gltf["buffers"]
    return json.dumps(gltf, sort_keys=True), binary[:first], pixels


def primitives_by_material(gltf):
    out = {}
    for mesh in gltf["meshes"]:
        for prim in mesh["primitives"]:
            out[gltf["materials"][prim["material"]]["name"]] = prim
    return out


def paper_beacons():
    """Table 1 from scenes/paper.yaml (the `beacons:` list of [x, y, z])."""
    out, inside = [], False
    with open(os.path.join(ROOT, "scenes", "paper.yaml")) as f:
        for line in f:
            if line.startswith("beacons:"):
                inside = True
            elif inside and line.strip().startswith("- ["):
                out.append(tuple(float(v) for v in line.strip()[3:].rstrip("]").split(",")))
            elif inside and line.strip() and not line.startswith(" "):
                break
    return out


class MakeTanker(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.tmp.name
        cls.plain = generate(os.path.join(d, "plain.glb"))
        cls.detailed = generate(os.path.join(d, "detailed_1.glb"), "--detailed")
        cls.detailed_again = generate(os.path.join(d, "detailed_2.glb"), "--detailed")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_deterministic_and_committed(self):
        self.assertEqual(self.detailed, self.detailed_again, "two --detailed runs differ")
        with open(os.path.join(ROOT, "assets", "tanker_detailed.glb"), "rb") as f:
            committed = f.read()
        # Another zlib may compress the same pixels to other bytes: the committed file is in sync
        # when all but the compressed image streams are the same bytes and the pixels are equal.
        self.assertEqual(content(committed), content(self.detailed),
                         "assets/tanker_detailed.glb is stale")
        with open(os.path.join(ROOT, "assets", "tanker.glb"), "rb") as f:
            self.assertEqual(f.read(), self.plain, "assets/tanker.glb is stale")

    def test_small_valid_glb_with_decodable_textures(self):
        self.assertLess(len(self.detailed), MAX_BYTES)
        gltf, binary = parse_glb(self.detailed)
        self.assertEqual(gltf["buffers"][0]["byteLength"], len(binary))
        for v in gltf["bufferViews"]:
            self.assertLessEqual(v["byteOffset"] + v["byteLength"], len(binary))
        self.assertGreaterEqual(len(gltf["images"]), 3)
        for im in gltf["images"]:
            self.assertEqual(im["mimeType"], "image/png")
            v = gltf["bufferViews"][im["bufferView"]]
            w, h, _ = decode_png(binary[v["byteOffset"]:v["byteOffset"] + v["byteLength"]])
            self.assertTrue(w & (w - 1) == 0 and h & (h - 1) == 0, f"{im['name']}: {w}x{h}")
        for t in gltf["textures"]:
            self.assertLess(t["source"], len(gltf["images"]))
            self.assertLess(t["sampler"], len(gltf["samplers"]))
        textured = 0
        for name, prim in primitives_by_material(gltf).items():
            m = gltf["materials"][prim["material"]]
            pbr = m["pbrMetallicRoughness"]
            refs = [pbr.get("baseColorTexture"), pbr.get("metallicRoughnessTexture"),
                    m.get("normalTexture"), m.get("occlusionTexture")]
            refs = [r for r in refs if r is not None]
            for r in refs:
                self.assertLess(r["index"], len(gltf["textures"]), name)
                self.assertEqual(r.get("texCoord", 0), 0, name)
            if not refs:
                continue
            textured += 1
            self.assertEqual(len(refs), 4, name)
            n = gltf["accessors"][prim["attributes"]["POSITION"]]["count"]
            uv = accessor(gltf, binary, prim["attributes"]["TEXCOORD_0"])
            tan = accessor(gltf, binary, prim["attributes"]["TANGENT"])
            self.assertEqual((len(uv), len(tan)), (n, n), name)
            for t in tan:
                self.assertIn(t[3], (1.0, -1.0), name)
                self.assertAlmostEqual(t[0] ** 2 + t[1] ** 2 + t[2] ** 2, 1.0, places=4, msg=name)
        self.assertGreaterEqual(textured, 9)

    def test_same_hull_and_boom_chain_as_the_plain_asset(self):
        plain, pbin = parse_glb(self.plain)
        det, dbin = parse_glb(self.detailed)
        self.assertEqual([(n["name"], n.get("children")) for n in plain["nodes"]],
                         [(n["name"], n.get("children")) for n in det["nodes"]])
        pp, dp = primitives_by_material(plain), primitives_by_material(det)
        for name, prim in pp.items():
            self.assertIn(name, dp)
            self.assertEqual(triangles(plain, pbin, prim), triangles(det, dbin, dp[name]), name)
        self.assertGreater(len(dp), len(pp), "the detailed asset adds parts")

    def test_added_parts_keep_clear_of_the_beacons(self):
        beacons = paper_beacons()
        self.assertEqual(len(beacons), 7)
        plain, _ = parse_glb(self.plain)
        det, dbin = parse_glb(self.detailed)
        old = set(primitives_by_material(plain))
        added = {k: v for k, v in primitives_by_material(det).items() if k not in old}
        self.assertTrue(added)
        for name, prim in added.items():
            for tri in triangles(det, dbin, prim):
                # Points over the triangle, in the tanker frame (glTF (x, y, z) = (-X, Z, Y)).
                for i in range(6):
                    for j in range(6 - i):
                        a, b = i / 5.0, j / 5.0
                        q = [tri[0][k] + a * (tri[1][k] - tri[0][k]) + b * (tri[2][k] - tri[0][k])
                             for k in range(3)]
                        q = (-q[0], q[2], q[1])
                        for n, bc in enumerate(beacons):
                            d = sum((q[k] - bc[k]) ** 2 for k in range(3)) ** 0.5
                            self.assertGreater(d, 0.6, f"{name} near beacon {n + 1}")


if __name__ == "__main__":
    unittest.main()
