#!/usr/bin/env python3
"""Generates assets/tanker.glb: a KC-10-like tanker designed around the paper's Table 1 beacons.

Deterministic (no randomness, fixed float formatting through struct), standard library only:
    /usr/bin/python3 assets/make_tanker.py [--out assets/tanker.glb] [--check]

Geometry is built in the tanker frame of the paper (X right, Y forward, Z up, metres, origin at the
centre of mass) and written in glTF's convention (+Y up, +Z forward, +X left), so any glTF viewer
shows it upright: gltf = (-X, Z, Y). render/gltf_loader.cc converts back.

The hull is designed around Table 1 so that a camera below and behind sees all 7 beacons along the
pre-contact -> contact trajectory; each beacon sits 3 cm proud of the skin:
  * fuselage: circular section, radius 2.80 m, axis at Z = +1.00: beacon 1 (0, 15.79, -1.83) is on
    the belly and beacons 2/3 (+-2.69, 6.75, 0.11) are on the lower flanks (2.833 m from the axis);
  * wings: lower surface flat at Z = -2.45 inboard of X = +-6.2 (beacons 5/6 at Z = -2.48, the wing
    centre section forms the belly fairing), then 8.8 deg of dihedral through beacons 4/7
    (+-16.12, -6.98, -0.94); the root leading edge is at Y = +0.5 so that the lines of sight from
    beacons 2/3 down to the receiver pass in front of and below the wing; 27 deg of sweep keeps
    beacons 4/7 behind the leading edge;
  * two wing engines at X = +-8.5, the third engine at the base of the fin, horizontal and vertical
    tail, and the refuelling boom under the tail (30 deg down), all clear of the lines of sight;
  * the boom is its own chain of glTF nodes (boom > boom_telescope > boom_nozzle), pivot at
    (0, -24, 1.3), 15 m outer tube; the telescope and nozzle sit inside it at rest.
"""
import argparse
import json
import math
import struct
import sys

R_FUS = 2.80
Z_FUS = 1.00
FUS_NOSE, FUS_TAIL = 27.5, -27.5
SEG = 40  # segments around a body of revolution


def fuselage_section(y):
    """Radius and axis height of the fuselage at station y."""
    if y > 18.0:
        s = (y - 18.0) / (FUS_NOSE - 18.0)
        return R_FUS * math.sqrt(max(0.0, 1.0 - s * s)), Z_FUS - 0.5 * s * s
    if y < -12.0:
        s = (-12.0 - y) / (-12.0 - FUS_TAIL)
        return R_FUS * (1.0 - 0.8 * s ** 1.3), Z_FUS + 1.4 * s ** 1.5
    return R_FUS, Z_FUS


class Part:
    def __init__(self, name, color):
        self.name, self.color = name, color
        self.node = "tanker"  # the glTF node that holds it
        self.pos, self.nrm, self.tri = [], [], []

    def add_vertex(self, p, n=(0.0, 0.0, 0.0)):
        self.pos.append(tuple(p))
        self.nrm.append(list(n))
        return len(self.pos) - 1

    def quad(self, a, b, c, d):
        self.tri += [(a, b, c), (a, c, d)]

    def smooth_normals(self):
        acc = [[0.0, 0.0, 0.0] for _ in self.pos]
        for a, b, c in self.tri:
            pa, pb, pc = self.pos[a], self.pos[b], self.pos[c]
            u = [pb[i] - pa[i] for i in range(3)]
            v = [pc[i] - pa[i] for i in range(3)]
            n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
            for k in (a, b, c):
                for i in range(3):
                    acc[k][i] += n[i]
        for k, n in enumerate(acc):
            l = math.sqrt(sum(x * x for x in n)) or 1.0
            self.nrm[k] = [x / l for x in n]


def body_of_revolution(part, stations, axis):
    """stations: list of (t, radius, (cx, cy, cz)) along `axis` ('y'); rings of SEG vertices."""
    rings = []
    for _, r, c in stations:
        ring = []
        for k in range(SEG):
            a = 2.0 * math.pi * k / SEG
            ring.append(part.add_vertex((c[0] + r * math.cos(a), c[1], c[2] + r * math.sin(a))))
        rings.append(ring)
    for i in range(len(rings) - 1):
        for k in range(SEG):
            k2 = (k + 1) % SEG
            part.quad(rings[i][k], rings[i][k2], rings[i + 1][k2], rings[i + 1][k])
    # Caps where the radius does not close.
    for ring, (_, r, c) in ((rings[0], stations[0]), (rings[-1], stations[-1])):
        if r > 1e-6:
            centre = part.add_vertex(c)
            for k in range(SEG):
                part.tri.append((centre, ring[(k + 1) % SEG], ring[k]))


def lofted_surface(part, loops, close_ends=True):
    """loops: list of closed polylines (same count each); connects consecutive loops."""
    idx = [[part.add_vertex(p) for p in loop] for loop in loops]
    n = len(loops[0])
    for i in range(len(idx) - 1):
        for k in range(n):
            k2 = (k + 1) % n
            part.quad(idx[i][k], idx[i][k2], idx[i + 1][k2], idx[i + 1][k])
    if close_ends:
        for ring in (idx[0], idx[-1]):
            cx = [sum(loops[0 if ring is idx[0] else -1][k][i] for k in range(n)) / n for i in range(3)]
            c = part.add_vertex(cx)
            for k in range(n):
                part.tri.append((c, ring[(k + 1) % n], ring[k]))


def airfoil(chord, thickness, y_le, x, z_lower, n=16):
    """Closed section: flat lower surface at z_lower, cambered upper surface; LE at y_le."""
    pts = []
    for k in range(n):  # upper surface, LE -> TE
        s = k / (n - 1)
        xi = 0.5 * (1.0 - math.cos(math.pi * s))
        h = thickness * 2.6 * math.sqrt(xi) * (1.0 - xi) ** 1.2
        pts.append((xi, h))
    for k in range(n - 2, 0, -1):  # lower surface, TE -> LE (slight curvature near the LE only)
        s = k / (n - 1)
        xi = 0.5 * (1.0 - math.cos(math.pi * s))
        h = -0.06 * thickness * math.sqrt(xi) * max(0.0, 1.0 - xi / 0.15)
        pts.append((xi, h))
    out = []
    for xi, h in pts:
        out.append((x, y_le - xi * chord, z_lower + h))
    return out


def wing_lower_z(x):
    ax = abs(x)
    return -2.45 if ax <= 6.2 else -2.45 + (1.54 / 9.92) * (ax - 6.2)


def wing_le(x):
    ax = abs(x)
    return 0.5 if ax <= 2.8 else 0.5 - (ax - 2.8) * math.tan(math.radians(27.0))


def wing_chord(x):
    ax = abs(x)
    return 10.0 if ax <= 2.8 else 10.0 - 7.0 * (ax - 2.8) / 22.2


def build():
    hull = (0.62, 0.64, 0.66, 1.0)
    dark = (0.35, 0.36, 0.38, 1.0)
    parts = []

    fus = Part("fuselage", hull)
    ys = [FUS_NOSE - 9.5 * (1 - math.cos(0.5 * math.pi * k / 10)) for k in range(11)]
    ys += [18.0 - k * 3.0 for k in range(1, 11)] + [-12.0 - 15.5 * k / 12 for k in range(1, 13)]
    stations = []
    for y in ys:
        r, zc = fuselage_section(y)
        stations.append((y, max(r, 1e-4), (0.0, y, zc)))
    body_of_revolution(fus, stations, "y")
    fus.smooth_normals()
    parts.append(fus)

    for side in (1.0, -1.0):
        w = Part("wing_right" if side > 0 else "wing_left", hull)
        xs = [0.0, 2.8, 6.2, 9.0, 12.0, 14.0, 16.12, 18.0, 21.0, 25.0]
        loops = []
        for x in xs:
            c = wing_chord(x)
            loops.append(airfoil(c, 0.12 * c if x <= 6.2 else 0.10 * c, wing_le(x), side * x,
                                 wing_lower_z(x)))
        if side < 0:
            loops = [[(p[0], p[1], p[2]) for p in reversed(l)] for l in loops]
        lofted_surface(w, loops)
        w.smooth_normals()
        parts.append(w)

        eng = Part("engine_right" if side > 0 else "engine_left", dark)
        xe = side * 8.5
        zc = wing_lower_z(8.5) - 1.35
        st = [(y, r, (xe, y - 0.5, zc))
              for y, r in [(1.6, 0.9), (1.2, 1.2), (0.0, 1.25), (-3.0, 1.15), (-4.6, 0.7)]]
        body_of_revolution(eng, st, "y")
        # Pylon joining nacelle and wing.
        pyl = [(xe - 0.15, 0.0, zc + 1.0), (xe + 0.15, 0.0, zc + 1.0), (xe + 0.15, -3.0, zc + 1.0),
               (xe - 0.15, -3.0, zc + 1.0)]
        pyl_top = [(p[0], p[1], wing_lower_z(8.5) + 0.3) for p in pyl]
        lofted_surface(eng, [pyl, pyl_top])
        eng.smooth_normals()
        parts.append(eng)

    # Vertical fin with the third engine at its base.
    fin = Part("fin", hull)
    # Symmetric thickness for the fin: X = +-half thickness profile.
    loops = []
    for z, y_le, c in [(2.4, -14.5, 9.0), (6.0, -18.0, 7.0), (9.0, -21.0, 5.5), (12.0, -24.0, 4.0)]:
        t = 0.11 * c
        up, lo = [], []
        n = 16
        for k in range(n):
            s = k / (n - 1)
            xi = 0.5 * (1.0 - math.cos(math.pi * s))
            h = 0.5 * t * 2.6 * math.sqrt(xi) * (1.0 - xi) ** 1.2
            up.append((h, y_le - xi * c, z))
            lo.append((-h, y_le - xi * c, z))
        loops.append(up + list(reversed(lo[1:-1])))
    lofted_surface(fin, loops)
    fin.smooth_normals()
    parts.append(fin)

    eng3 = Part("engine_tail", dark)
    st = [(-13.5, 0.9), (-14.0, 1.3), (-15.0, 1.4), (-19.0, 1.3), (-21.5, 0.9)]
    body_of_revolution(eng3, [(y, r, (0.0, y, 4.3)) for y, r in st], "y")
    eng3.smooth_normals()
    parts.append(eng3)

    for side in (1.0, -1.0):
        ht = Part("stabilizer_right" if side > 0 else "stabilizer_left", hull)
        loops = []
        for x, y_le, c in [(0.0, -20.5, 6.0), (2.0, -21.3, 5.4), (10.0, -25.0, 2.6)]:
            loops.append(airfoil(c, 0.10 * c, y_le, side * x, 1.9 + 0.07 * x))
        if side < 0:
            loops = [list(reversed(l)) for l in loops]
        lofted_surface(ht, loops)
        ht.smooth_normals()
        parts.append(ht)

    boom = Part("boom", dark)
    a = math.radians(30.0)
    y0, z0, length = -24.0, 1.3, 15.0
    st = []
    for s, r in [(0.0, 0.45), (0.1, 0.4), (0.8, 0.28), (1.0, 0.18)]:
        st.append((s, r, (0.0, y0 - s * length * math.cos(a), z0 - s * length * math.sin(a))))
    # Rings perpendicular to the boom axis (0, -cos a, -sin a).
    idx_rings = []
    e1 = (1.0, 0.0, 0.0)
    e2 = (0.0, -math.sin(a), math.cos(a))
    for _, r, c in st:
        ring = []
        for k in range(SEG):
            t = 2.0 * math.pi * k / SEG
            ring.append(boom.add_vertex(tuple(c[i] + r * (math.cos(t) * e1[i] + math.sin(t) * e2[i])
                                              for i in range(3))))
        idx_rings.append(ring)
    for i in range(len(idx_rings) - 1):
        for k in range(SEG):
            k2 = (k + 1) % SEG
            boom.quad(idx_rings[i][k], idx_rings[i][k2], idx_rings[i + 1][k2], idx_rings[i + 1][k])
    for ring, (_, _, c) in ((idx_rings[0], st[0]), (idx_rings[-1], st[-1])):
        cv = boom.add_vertex(c)
        for k in range(SEG):
            boom.tri.append((cv, ring[(k + 1) % SEG], ring[k]))
    boom.smooth_normals()
    boom.node = "boom"
    parts.append(boom)

    # The boom's telescoping tube and its nozzle: at rest (extension 0) both lie inside the outer
    # tube's last 3.75 m (outer radius >= 0.18 m there), so the rest pose looks as the one-piece
    # boom did. The renderer slides them out along the boom axis (sim/boom.h).
    axis = (0.0, -math.cos(a), -math.sin(a))
    def tube(name, color, rings):
        t = Part(name, color)
        rr = []
        for s_m, r in rings:
            c = (0.0, y0 + s_m * axis[1], z0 + s_m * axis[2])
            ring = []
            for k in range(SEG // 2):
                th = 2.0 * math.pi * k / (SEG // 2)
                ring.append(t.add_vertex(tuple(c[i] + r * (math.cos(th) * e1[i] + math.sin(th) * e2[i])
                                               for i in range(3))))
            rr.append((ring, c))
        n = SEG // 2
        for i in range(len(rr) - 1):
            for k in range(n):
                k2 = (k + 1) % n
                t.quad(rr[i][0][k], rr[i][0][k2], rr[i + 1][0][k2], rr[i + 1][0][k])
        for ring, c in (rr[0], rr[-1]):
            cv = t.add_vertex(c)
            for k in range(n):
                t.tri.append((cv, ring[(k + 1) % n], ring[k]))
        t.smooth_normals()
        t.node = name
        return t
    parts.append(tube("boom_telescope", dark, [(11.25, 0.13), (14.9, 0.13)]))
    parts.append(tube("boom_nozzle", (0.25, 0.25, 0.27, 1.0), [(14.3, 0.15), (14.6, 0.16), (14.9, 0.08)]))
    return parts


def to_gltf_axes(v):
    return (-v[0], v[2], v[1])


def write_glb(parts, path):
    bin_chunks = bytearray()
    buffer_views, accessors, meshes_prims, materials = [], [], [], []

    def add_view(data, target):
        while len(bin_chunks) % 4:
            bin_chunks.append(0)
        off = len(bin_chunks)
        bin_chunks.extend(data)
        buffer_views.append({"buffer": 0, "byteOffset": off, "byteLength": len(data), "target": target})
        return len(buffer_views) - 1

    for part in parts:
        pos = [to_gltf_axes(p) for p in part.pos]
        nrm = [to_gltf_axes(n) for n in part.nrm]
        pdata = b"".join(struct.pack("<3f", *p) for p in pos)
        ndata = b"".join(struct.pack("<3f", *n) for n in nrm)
        idata = b"".join(struct.pack("<3I", *t) for t in part.tri)
        pv, nv, iv = add_view(pdata, 34962), add_view(ndata, 34962), add_view(idata, 34963)
        f32 = [struct.unpack("<f", struct.pack("<f", c))[0] for p in pos for c in p]
        mins = [min(f32[i::3]) for i in range(3)]
        maxs = [max(f32[i::3]) for i in range(3)]
        accessors.append({"bufferView": pv, "componentType": 5126, "count": len(pos), "type": "VEC3",
                          "min": mins, "max": maxs})
        accessors.append({"bufferView": nv, "componentType": 5126, "count": len(nrm), "type": "VEC3"})
        accessors.append({"bufferView": iv, "componentType": 5125, "count": 3 * len(part.tri),
                          "type": "SCALAR"})
        materials.append({"name": part.name, "doubleSided": True,
                          "pbrMetallicRoughness": {"baseColorFactor": list(part.color),
                                                   "metallicFactor": 0.1, "roughnessFactor": 0.6}})
        n = len(materials) - 1
        meshes_prims.append((part.node, {"attributes": {"POSITION": 3 * n, "NORMAL": 3 * n + 1},
                                         "indices": 3 * n + 2, "material": n, "mode": 4}))
    while len(bin_chunks) % 4:
        bin_chunks.append(0)
    gltf = {
        "asset": {"version": "2.0", "generator": "mvrp-sim assets/make_tanker.py"},
        # The tanker (one node), and the boom as an articulated chain of named nodes: boom (pitch
        # and roll about its pivot) > boom_telescope (extension along the axis) > boom_nozzle. Node
        # transforms are identity: the vertices are in the tanker frame at the rest pose.
        "scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "tanker", "mesh": 0}, {"name": "boom", "mesh": 1, "children": [2]},
                  {"name": "boom_telescope", "mesh": 2, "children": [3]},
                  {"name": "boom_nozzle", "mesh": 3}],
        "meshes": [{"name": name, "primitives": [p for node, p in meshes_prims if node == key]}
                   for name, key in (("kc10_like_tanker", "tanker"), ("boom", "boom"),
                                     ("boom_telescope", "boom_telescope"),
                                     ("boom_nozzle", "boom_nozzle"))],
        "materials": materials, "accessors": accessors, "bufferViews": buffer_views,
        "buffers": [{"byteLength": len(bin_chunks)}],
    }
    js = json.dumps(gltf, separators=(",", ":"), sort_keys=True).encode()
    while len(js) % 4:
        js += b" "
    total = 12 + 8 + len(js) + 8 + len(bin_chunks)
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, total))
        f.write(struct.pack("<I4s", len(js), b"JSON") + js)
        f.write(struct.pack("<I4s", len(bin_chunks), b"BIN\x00") + bytes(bin_chunks))
    return total


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="assets/tanker.glb")
    args = ap.parse_args()
    parts = build()
    size = write_glb(parts, args.out)
    tris = sum(len(p.tri) for p in parts)
    print(f"wrote {args.out}: {len(parts)} parts, {tris} triangles, {size} bytes", file=sys.stderr)


if __name__ == "__main__":
    main()
