#!/usr/bin/env python3
"""Generates assets/tanker.glb: a KC-10-like tanker designed around the paper's Table 1 beacons.

Deterministic (no randomness but a fixed-seed LCG, fixed float formatting through struct, zlib at a
fixed level), standard library only:
    /usr/bin/python3 assets/make_tanker.py [--out assets/tanker.glb]
    /usr/bin/python3 assets/make_tanker.py --detailed [--out assets/tanker_detailed.glb]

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

--detailed writes the same hull (the same vertex positions and triangles, the same boom chain and
node names) with TEXCOORD_0 and TANGENT on the hull, wing, tail and engine primitives, textures
painted here and embedded as PNG (base colour in sRGB; occlusion/roughness/metallic in R/G/B;
tangent-space normal map, +Y up in the image), one material per part, and small details:
  * fuselage (512x2048, u around the axis, v along it): skin panels of varying shade, roughness
    0.3-0.7 and metallic 0.35-0.55 (paint over aluminium) between grooved panel lines with rivet rows, access panels,
    doors, cabin windows, windshield and cockpit side windows, anti-glare panel, walkway, radome,
    cheat line, "U.S. AIR FORCE" and the national-insignia star on both flanks;
  * wings (1024x512, planar X-Y, both wings on one image), stabilisers (512x256), fin (1024x512,
    planar Y-Z, one half per side so the serial "60-0329" reads right on both): spar and rib
    panel lines, flaps, ailerons, slats, elevators and rudders behind dark gaps (colour, occlusion
    and normal map), wing stars, tail band;
  * engines (512x512): polished intake lips, cowl panels, heat-stained exhausts, dark fan faces;
  * geometry: blade aerials on top (Y = 11, 3, -6) and belly (Y = 19.6, 4, -12.5), two whip
    antennas, pitot probes, and the two director-light housings under the forward fuselage; all
    more than 3 m from every beacon and out of their lines of sight to the receiver (tested).
The director lights themselves are distractor lights for the scene (`render.lights`); recommended,
two rows of five on the housings' lower faces, front to rear red, yellow, green, yellow, red:
    X = -0.80 and +0.80, Y = 12.00, 11.25, 10.50, 9.75, 9.00, Z = -1.84
(printed on stderr by --detailed as `render.lights` entries).
"""
import argparse
import json
import math
import os
import struct
import sys
import zlib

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


# ------------------------------------------------------------------------------------------------
# The detailed asset (--detailed): the same hull, wings, tail, engines and boom chain (the same
# vertex positions and triangles, so the beacons of Table 1 keep their places and sight lines),
# plus texture coordinates, tangents, procedurally painted textures and a few small details.

# Director lights recommended for the scene (`render.lights`): two rows of five under the forward
# fuselage, on the lower faces of the two housings this mode adds (X = -0.80 left row: elevation,
# X = +0.80 right row: telescope), between the nose beacon 1 (Y = 15.79) and the wing root
# (Y = 0.5), front to rear red, yellow, green, yellow, red as the receiver pilot reads them.
DIRECTOR_X, DIRECTOR_Y = 0.80, (12.0, 11.25, 10.5, 9.75, 9.0)
DIRECTOR_HOUSING = (8.55, 12.45, 0.22, 0.10)  # y from, y to, width, depth below the skin (m)
DIRECTOR_COLORS = ((1.0, 0.15, 0.1), (1.0, 0.8, 0.1), (0.2, 1.0, 0.3), (1.0, 0.8, 0.1),
                   (1.0, 0.15, 0.1))


def belly_z(x, y):
    """Height of the fuselage's lower skin at (x, y)."""
    r, zc = fuselage_section(y)
    return zc - math.sqrt(max(0.0, r * r - x * x))


def director_lights():
    """(position, colour) of each recommended director light, tanker frame."""
    y0, y1, wdt, depth = DIRECTOR_HOUSING
    out = []
    for sx in (-1.0, 1.0):
        x = sx * DIRECTOR_X
        z = belly_z(abs(x) - 0.5 * wdt, 0.5 * (y0 + y1)) - depth - 0.03
        for y, c in zip(DIRECTOR_Y, DIRECTOR_COLORS):
            out.append(((x, y, round(z, 3)), c))
    return out


class Lcg:
    """A fixed-seed 32-bit linear congruential generator (Numerical Recipes constants)."""

    def __init__(self, seed):
        self.s = seed & 0xFFFFFFFF

    def uniform(self, lo=0.0, hi=1.0):
        self.s = (1664525 * self.s + 1013904223) & 0xFFFFFFFF
        return lo + (hi - lo) * (self.s >> 8) / float(1 << 24)


def png_bytes(w, h, rgb):
    """An 8-bit RGB PNG (filter 0 on every row, zlib level 9: the same bytes every run)."""
    raw = bytearray()
    stride = 3 * w
    for y in range(h):
        raw.append(0)
        raw.extend(rgb[y * stride:(y + 1) * stride])

    def chunk(tag, data):
        return (struct.pack(">I", len(data)) + tag + data +
                struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b""))


def u8(x):
    return max(0, min(255, int(round(255.0 * x))))


# A 5x7 bitmap font for the markings: rows top to bottom, '#' = ink.
FONT = {
    "0": [".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."],
    "1": ["..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."],
    "2": [".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"],
    "3": ["####.", "....#", "....#", ".###.", "....#", "....#", "####."],
    "4": ["...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."],
    "5": ["#####", "#....", "####.", "....#", "....#", "#...#", ".###."],
    "6": [".###.", "#....", "#....", "####.", "#...#", "#...#", ".###."],
    "7": ["#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."],
    "8": [".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."],
    "9": [".###.", "#...#", "#...#", ".####", "....#", "....#", ".###."],
    "-": [".....", ".....", ".....", "#####", ".....", ".....", "....."],
    ".": [".....", ".....", ".....", ".....", ".....", ".##..", ".##.."],
    " ": [".....", ".....", ".....", ".....", ".....", ".....", "....."],
    "A": [".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"],
    "C": [".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."],
    "E": ["#####", "#....", "#....", "####.", "#....", "#....", "#####"],
    "F": ["#####", "#....", "#....", "####.", "#....", "#....", "#...."],
    "I": [".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."],
    "N": ["#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#", "#...#"],
    "O": [".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."],
    "P": ["####.", "#...#", "#...#", "####.", "#....", "#....", "#...."],
    "R": ["####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"],
    "S": [".####", "#....", "#....", ".###.", "....#", "....#", "####."],
    "T": ["#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."],
    "U": ["#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."],
}


def text_ink(text, s, t):
    """Whether (s, t) in text units (s along the line from its start, t up from the baseline; one
    unit = one font pixel, 6 units per character) is inked."""
    if t < 0 or t >= 7 or s < 0:
        return False
    k, c = divmod(int(s), 6)
    if k >= len(text) or c >= 5:
        return False
    return FONT[text[k]][6 - int(t)][c] == "#"


def in_star(x, y, r):
    """A five-pointed star of outer radius r centred at the origin, one point up (+y)."""
    ri = r * 0.382
    a = math.atan2(x, y) % (2 * math.pi / 5) - math.pi / 5
    d = math.hypot(x, y)
    # The star's edge between an outer point (angle -36 deg, radius r) and the inner corner (0, ri).
    px, py = r * math.sin(-math.pi / 5), r * math.cos(-math.pi / 5)
    qx, qy = 0.0, ri
    ex, ey = d * math.sin(-abs(a)), d * math.cos(-abs(a))
    return (qx - px) * (ey - py) - (qy - py) * (ex - px) <= 0.0


class Canvas:
    """Three aligned RGB images: base colour (sRGB), occlusion-roughness-metallic (R occlusion,
    G roughness, B metallic, linear) and a tangent-space normal map (+Y up in the image)."""

    def __init__(self, w, h, color, rough, metal, wrap=False):
        self.w, self.h, self.wrap = w, h, wrap
        self.col = bytearray(bytes(color) * (w * h))
        self.orm = bytearray(bytes((255, u8(rough), u8(metal))) * (w * h))
        self.nrm = bytearray(bytes((128, 128, 255)) * (w * h))

    def spans(self, x0, x1):
        x0, x1 = int(round(x0)), int(round(x1))
        if self.wrap:
            if x1 - x0 >= self.w:
                return [(0, self.w)]
            x0m, x1m = x0 % self.w, x0 % self.w + (x1 - x0)
            if x1m <= self.w:
                return [(x0m, x1m)]
            return [(x0m, self.w), (0, x1m - self.w)]
        return [(max(0, x0), min(self.w, x1))] if x1 > 0 and x0 < self.w else []

    def rect(self, x0, y0, x1, y1, color=None, rough=None, metal=None, occl=255, nrm=None):
        y0, y1 = max(0, int(round(y0))), min(self.h, int(round(y1)))
        for a, b in self.spans(x0, x1):
            n = b - a
            if n <= 0:
                continue
            for y in range(y0, y1):
                o = 3 * (y * self.w + a)
                if color is not None:
                    self.col[o:o + 3 * n] = bytes(color) * n
                if rough is not None:
                    self.orm[o:o + 3 * n] = bytes((occl, u8(rough), u8(metal))) * n
                if nrm is not None:
                    self.nrm[o:o + 3 * n] = bytes(nrm) * n

    def darken(self, x0, y0, x1, y1, k):
        table = bytes(int(v * k) for v in range(256))
        y0, y1 = max(0, int(round(y0))), min(self.h, int(round(y1)))
        for a, b in self.spans(x0, x1):
            for y in range(y0, y1):
                o = 3 * (y * self.w + a)
                self.col[o:o + 3 * (b - a)] = self.col[o:o + 3 * (b - a)].translate(table)

    def groove_h(self, x0, x1, y, k=0.7, width=1, rivets=0):
        """A horizontal panel line at row y: a dark groove in colour, occlusion and normals."""
        y = int(round(y))
        self.darken(x0, y, x1, y + width, k)
        for a, b in self.spans(x0, x1):
            for yy in range(y, y + width):
                if 0 <= yy < self.h:
                    o = 3 * (yy * self.w + a)
                    for i in range(b - a):
                        self.orm[o + 3 * i] = 150
        self.rect(x0, y - 1, x1, y, nrm=NRM_UP_WALL)
        self.rect(x0, y + width, x1, y + width + 1, nrm=NRM_DOWN_WALL)
        if rivets:
            self.dots(x0, x1, y - 3, rivets, horizontal=True)
            self.dots(x0, x1, y + width + 2, rivets, horizontal=True)

    def groove_v(self, x, y0, y1, k=0.7, width=1, rivets=0):
        x = int(round(x))
        self.darken(x, y0, x + width, y1, k)
        y0i, y1i = max(0, int(round(y0))), min(self.h, int(round(y1)))
        for a, b in self.spans(x, x + width):
            for yy in range(y0i, y1i):
                for xx in range(a, b):
                    self.orm[3 * (yy * self.w + xx)] = 150
        self.rect(x - 1, y0, x, y1, nrm=NRM_LEFT_WALL)
        self.rect(x + width, y0, x + width + 1, y1, nrm=NRM_RIGHT_WALL)
        if rivets:
            self.dots(y0, y1, x - 3, rivets, horizontal=False)
            self.dots(y0, y1, x + width + 2, rivets, horizontal=False)

    def dots(self, a0, a1, c, step, horizontal):
        """Rivet-like dots every `step` pixels along a row (horizontal) or a column."""
        a = int(round(a0)) + step // 2
        while a < a1:
            x, y = (a, c) if horizontal else (c, a)
            if self.wrap:
                x %= self.w
            if 0 <= x < self.w and 0 <= y < self.h:
                o = 3 * (y * self.w + x)
                for i in range(3):
                    self.col[o + i] = int(self.col[o + i] * 0.82)
            a += step

    def shape(self, x0, y0, x1, y1, inside, color, rough, metal):
        """Paints the pixels of a box for which inside(px, py) (pixel centres) is true."""
        pat = bytes(color)
        mr = bytes((255, u8(rough), u8(metal)))
        for py in range(max(0, int(y0)), min(self.h, int(y1) + 1)):
            for px in range(int(x0), int(x1) + 1):
                if inside(px + 0.5, py + 0.5):
                    xx = px % self.w if self.wrap else px
                    if 0 <= xx < self.w:
                        o = 3 * (py * self.w + xx)
                        self.col[o:o + 3] = pat
                        self.orm[o:o + 3] = mr

    def pngs(self):
        return (png_bytes(self.w, self.h, self.col), png_bytes(self.w, self.h, self.orm),
                png_bytes(self.w, self.h, self.nrm))


def normal_rgb(nx, ny):
    nz = math.sqrt(max(0.0, 1.0 - nx * nx - ny * ny))
    return tuple(u8(0.5 * (c + 1.0)) for c in (nx, ny, nz))


# The walls of a groove face its centre line: (x right, y up in the image).
GROOVE_TILT = 0.5
NRM_UP_WALL = normal_rgb(0.0, -GROOVE_TILT)     # the row above a horizontal groove
NRM_DOWN_WALL = normal_rgb(0.0, GROOVE_TILT)    # the row below it
NRM_LEFT_WALL = normal_rgb(GROOVE_TILT, 0.0)    # the column left of a vertical groove
NRM_RIGHT_WALL = normal_rgb(-GROOVE_TILT, 0.0)  # the column right of it

SKIN = (152, 157, 163)  # metallic grey, sRGB
GLASS = (16, 20, 28)
PAINT_BLUE = (34, 52, 100)
WHITE = (226, 228, 230)
MARK_BLACK = (30, 31, 33)


def skin_panel(rng):
    """Colour, roughness and metallic of one skin panel: metallic grey, varying from panel to
    panel."""
    d = int(round(rng.uniform(-9.0, 9.0)))
    return (tuple(c + d for c in SKIN), rng.uniform(0.3, 0.7), rng.uniform(0.35, 0.55))


# Texture layouts. Fuselage: u around the axis (0 top, 0.25 right flank, 0.5 belly, 0.75 left
# flank, REPEAT), v along it from the nose (v = 0) to the tail (v = 1).
FUS_TEX = (512, 2048)
FUS_LEN = FUS_NOSE - FUS_TAIL
# Wings (both share one texture, the left one mirrored): planar, u = |X| / 25.6, v = (0.6 - Y) /
# 14.6; stabilisers likewise, u = |X| / 10.24, v = (-20.4 - Y) / 7.3.
WING_TEX, WING_UV = (1024, 512), (25.6, 0.6, 14.6)
STAB_TEX, STAB_UV = (512, 256), (10.24, -20.4, 7.3)
# Fin: planar in Y-Z, the right side in the left half of the image (forward to the right), the
# left side in the right half (forward to the left), so that both read the right way round.
FIN_TEX, FIN_UV = (1024, 512), (-28.2, -14.3, 12.2, 10.0)  # y aft, y fore, z top, height
# Engines: u around the nacelle axis (as the fuselage), v along it in [0, 0.75); the pylons in
# [0.75, 0.95) and the intake and exhaust faces in [0.95, 1].
ENG_TEX = (512, 512)


def fuselage_canvas():
    w, h = FUS_TEX
    cv = Canvas(w, h, SKIN, 0.45, 0.8, wrap=True)
    rng = Lcg(15)

    def px(theta_deg):  # angle from the top, towards the right flank
        return theta_deg / 360.0 * w

    def py(y):
        return (FUS_NOSE - y) / FUS_LEN * h

    def deg(m, y=0.0):  # arc length in metres -> degrees at station y
        return math.degrees(m / max(0.3, fuselage_section(y)[0]))

    # Skin panels: circumferential joints every 2.4 m, longitudinal ones every 22.5 deg.
    ys = [24.0 - 2.4 * k for k in range(22)]
    thetas = [11.25 + 22.5 * k for k in range(16)]
    for i in range(len(ys) - 1):
        for j in range(16):
            c, r, m = skin_panel(rng)
            cv.rect(px(thetas[j]), py(ys[i]), px(thetas[j] + 22.5), py(ys[i + 1]), c, r, m)
    # Radome and tail cone.
    cv.rect(0, 0, w, py(25.2), (138, 142, 146), 0.55, 0.05)
    cv.rect(0, py(-25.6), w, h, (96, 96, 98), 0.7, 0.5)
    # Access panels on the lower half (a slightly different shade, fastened at the corners).
    for _ in range(70):
        y = rng.uniform(-22.0, 22.0)
        th = rng.uniform(100.0, 260.0)
        ly, lt = rng.uniform(0.3, 0.9), rng.uniform(0.3, 0.7)
        c, r, m = skin_panel(rng)
        c = tuple(v - 10 for v in c)
        x0, x1 = px(th), px(th + deg(lt, y))
        y0, y1 = py(y + ly), py(y)
        cv.rect(x0, y0, x1, y1, c, r, m)
        cv.groove_h(x0, x1, y0, 0.75)
        cv.groove_h(x0, x1, y1, 0.75)
        cv.groove_v(x0, y0, y1, 0.75)
        cv.groove_v(x1, y0, y1, 0.75)
    # Walkway on top, with a border; anti-glare panel in front of the windshield.
    wk = deg(0.35)
    cv.rect(px(-wk), py(17.0), px(wk), py(-11.0), (74, 76, 79), 0.85, 0.1)
    cv.rect(px(-wk), py(17.0), px(-wk) + 2, py(-11.0), (200, 180, 60), 0.6, 0.1)
    cv.rect(px(wk) - 2, py(17.0), px(wk), py(-11.0), (200, 180, 60), 0.6, 0.1)
    cv.rect(px(-55), py(24.6), px(55), py(22.35), MARK_BLACK, 0.9, 0.0)
    # Cheat line below the cabin windows, both sides.
    for th in (82.0, 278.0):
        cv.rect(px(th - 2.5), py(24.2), px(th + 2.5), py(-24.0), PAINT_BLUE, 0.5, 0.15)
    # Panel lines over the paint (rivet rows beside them).
    for y in ys:
        cv.groove_h(0, w, py(y), 0.68, rivets=5)
    for th in thetas:
        cv.groove_v(px(th), py(24.0), py(-26.4), 0.68, rivets=6)
    cv.groove_h(0, w, py(25.2), 0.6)
    # Doors: forward passenger doors (both sides) and the cargo door on the left.
    for th0, th1, y0, y1 in ((48, 92, 19.2, 18.1), (268, 312, 19.2, 18.1), (262, 318, 14.6, 10.4),
                             (50, 86, -16.0, -16.9), (274, 310, -16.0, -16.9)):
        x0, x1, v0, v1 = px(th0), px(th1), py(y0), py(y1)
        for v in (v0, v1):
            cv.groove_h(x0, x1, v, 0.55, width=2)
        for x in (x0, x1):
            cv.groove_v(x, v0, v1, 0.55, width=2)
    # Cabin windows: a row on each side, 20 deg above the horizontal, every 1.07 m.
    for side in (70.0, 290.0):
        y = 17.3
        while y > -12.0:
            if not (18.3 < y < 19.4 or 10.2 < y < 14.8):
                hy, ht = 0.12, deg(0.17, y)
                cy, ct = py(y), px(side)
                ky, kt = h / FUS_LEN, w / 360.0
                cv.shape(ct - ht * kt - 1, cy - hy * ky - 1, ct + ht * kt + 1, cy + hy * ky + 1,
                         lambda x, yy, cy=cy, ct=ct, ry=hy * ky, rt=ht * kt:
                         ((x - ct) / rt) ** 2 + ((yy - cy) / ry) ** 4 <= 1.0,
                         GLASS, 0.08, 0.0)
            y -= 1.07
    # Cockpit: four windshield panes, two side windows each side, with frames between.
    for t0, t1 in ((-54, -31), (-28, -2), (2, 28), (31, 54)):
        cv.rect(px(t0), py(22.3), px(t1), py(21.15), GLASS, 0.06, 0.0)
    for t0, t1, y0, y1 in ((57, 72, 21.05, 20.2), (58, 70, 20.1, 19.35)):
        for a, b in ((t0, t1), (360 - t1, 360 - t0)):
            cv.rect(px(a), py(y0), px(b), py(y1), GLASS, 0.06, 0.0)
    # Markings: national insignia (a white star in a blue disc, with bars) aft on both flanks,
    # and the legend above the windows (it reads from aft to forward on the right flank, forward
    # to aft on the left, upright on both).
    ky, kt = h / FUS_LEN, w / 360.0
    ys_ = -14.3
    for side, sgn in ((90.0, 1.0), (270.0, -1.0)):
        cy, ct = py(ys_), px(side)
        rad = 0.75
        def ins(x, y, cy=cy, ct=ct):
            # Local metres: s along +Y (forward), t up.
            s = (cy - y) / ky
            t = -(x - ct) / kt * math.radians(1.0) * R_FUS * sgn
            return math.hypot(s, t) <= rad or (abs(t) <= 0.22 and abs(s) <= 1.6 * rad)
        cv.shape(ct - deg(1.0) * kt, cy - 1.7 * rad * ky, ct + deg(1.0) * kt, cy + 1.7 * rad * ky,
                 ins, PAINT_BLUE, 0.5, 0.15)
        def star(x, y, cy=cy, ct=ct):
            s = (cy - y) / ky
            t = -(x - ct) / kt * math.radians(1.0) * R_FUS * sgn
            return (math.hypot(s, t) <= rad * 0.95 and in_star(s, t, rad * 0.92)) or (
                abs(t) <= 0.14 and 1.02 * rad <= abs(s) <= 1.55 * rad)
        cv.shape(ct - deg(1.0) * kt, cy - 1.7 * rad * ky, ct + deg(1.0) * kt, cy + 1.7 * rad * ky,
                 star, WHITE, 0.45, 0.1)
    legend, unit = "U.S. AIR FORCE", 0.065
    length = (6 * len(legend) - 1) * unit
    for side, sgn in ((58.0, 1.0), (302.0, -1.0)):
        ct, y_mid = px(side), 5.0
        def ink(x, y, ct=ct, sgn=sgn, y_mid=y_mid):
            yy = FUS_NOSE - y / ky
            s = (sgn * (yy - y_mid) + 0.5 * length) / unit
            t = -(x - ct) / kt * math.radians(1.0) * R_FUS * sgn / unit
            return text_ink(legend, s, t)
        cv.shape(ct - deg(0.6) * kt, py(y_mid + 0.6 * length), ct + deg(0.6) * kt,
                 py(y_mid - 0.6 * length), ink, MARK_BLACK, 0.5, 0.1)
    return cv


def chord_fraction(stations, ax, y):
    """Chord fraction at (|x| or z = ax, y) for a planform given by (ax, y_le, chord) stations."""
    for (a0, l0, c0), (a1, l1, c1) in zip(stations, stations[1:]):
        if ax <= a1 or (a1, l1, c1) == stations[-1]:
            s = (ax - a0) / (a1 - a0)
            le, c = l0 + s * (l1 - l0), c0 + s * (c1 - c0)
            return (le - y) / c, c
    raise AssertionError


def planform_canvas(size, to_ay, stations, spars, ribs, surfaces, paint=None, seed=29):
    """Per-pixel painting of a lifting surface: skin panels between spars and ribs, control
    surfaces and slats behind thin dark gaps, grooves along every line. to_ay(px, py) -> (span
    coordinate a, chordwise y, side); stations: (a, y_le, chord), linear in between; surfaces:
    (a0, a1, f0, f1), the region a0 <= a <= a1, f0 <= f <= f1 (chord fractions); paint(a, y, f,
    side) -> (colour, roughness, metallic) or None for markings."""
    w, h = size
    cv = Canvas(w, h, SKIN, 0.45, 0.8)
    rng = Lcg(seed)
    shades = {}
    col, orm, nrm = cv.col, cv.orm, cv.nrm
    for py in range(h):
        for px in range(w):
            a, y, side = to_ay(px + 0.5, py + 0.5)
            f, c = chord_fraction(stations, a, y)
            if f < -0.02 or f > 1.02:
                continue
            ax, yx, _ = to_ay(px + 1.5, py + 0.5)
            ay, yy, _ = to_ay(px + 0.5, py + 1.5)
            dfda = (chord_fraction(stations, a + 0.01, y)[0] - f) / 0.01
            # Gradients in pixel units (x right, y down the image) of a and of f.
            ga = (ax - a, ay - a)
            gf = (dfda * (ax - a) - (yx - y) / c, dfda * (ay - a) - (yy - y) / c)
            # The nearest line: (pixel distance, gradient, is a gap).
            best = None

            def consider(d, g, gap):
                nonlocal best
                n = math.hypot(g[0], g[1])
                if n > 0.0:
                    dp = d / n
                    if abs(dp) < 2.2 and (best is None or abs(dp) < abs(best[0])):
                        best = (dp, (g[0] / n, g[1] / n), gap)
            region = None
            for s in surfaces:
                a0, a1, f0, f1 = s
                if a0 <= a <= a1 and f0 <= f <= f1:
                    region = s
                if a0 - 0.1 <= a <= a1 + 0.1:
                    if f0 > 0.0:
                        consider(f - f0, gf, True)
                    if f1 < 1.0:
                        consider(f - f1, gf, True)
                if f0 - 0.01 <= f <= f1 + 0.01:
                    consider(a - a0, ga, True)
                    consider(a - a1, ga, True)
            if region is None:
                for f0 in spars:
                    consider(f - f0, gf, False)
                if 0.02 < f < 0.98:
                    for a0 in ribs:
                        consider(a - a0, ga, False)
            if region is not None:
                key = region
            else:
                key = (sum(1 for a0 in ribs if a >= a0), sum(1 for f0 in spars if f >= f0))
            if key not in shades:
                shades[key] = skin_panel(rng)
            cc, rr, mm = shades[key]
            if region is not None:
                cc = tuple(v - 6 for v in cc)
            if paint:
                p = paint(a, y, f, side)
                if p:
                    cc, rr, mm = p
            ao, n = 255, (128, 128, 255)
            if best is not None:
                dp, g, gap = best
                core = 1.0 if gap else 0.5
                if abs(dp) <= core:
                    k = 0.35 if gap else 0.7
                    cc = tuple(int(v * k) for v in cc)
                    ao = 110 if gap else 150
                elif abs(dp) <= core + 1.1:
                    # The wall faces the line: towards decreasing |d|; +y up in the normal map.
                    sg = -GROOVE_TILT if dp > 0 else GROOVE_TILT
                    n = normal_rgb(sg * g[0], -sg * g[1])
            o = 3 * (py * w + px)
            col[o:o + 3] = bytes(cc)
            orm[o:o + 3] = bytes((ao, u8(rr), u8(mm)))
            nrm[o:o + 3] = bytes(n)
    return cv


WING_STATIONS = [(0.0, 0.5, 10.0), (2.8, 0.5, 10.0),
                 (25.0, 0.5 - 22.2 * math.tan(math.radians(27.0)), 3.0)]
STAB_STATIONS = [(0.0, -20.5, 6.0), (2.0, -21.3, 5.4), (10.0, -25.0, 2.6)]
FIN_STATIONS = [(2.4, -14.5, 9.0), (6.0, -18.0, 7.0), (9.0, -21.0, 5.5), (12.0, -24.0, 4.0)]
SERIAL = "60-0329"


def wing_canvas():
    w, h = WING_TEX
    span, y0, ylen = WING_UV
    xc, fc = 19.6, 0.42
    lec = WING_STATIONS[1][1] - (xc - 2.8) * math.tan(math.radians(27.0))
    cc = 10.0 - 7.0 * (xc - 2.8) / 22.2
    ystar = lec - fc * cc

    def paint(a, y, f, side):
        s, t = a - xc, y - ystar
        r = math.hypot(s, t)
        if r <= 0.95 and in_star(s, t, 0.88):
            return WHITE, 0.45, 0.1
        if r <= 1.0:
            return PAINT_BLUE, 0.5, 0.15
        if a > 24.75:  # wingtip light fairing
            return (70, 72, 75), 0.5, 0.2
        return None
    return planform_canvas(
        WING_TEX, lambda px, py: (px / w * span, y0 - py / h * ylen, 1), WING_STATIONS,
        spars=[0.12, 0.62], ribs=[3.0 + 1.5 * k for k in range(15)],
        surfaces=[(3.0, 7.8, 0.74, 1.0), (9.2, 15.8, 0.74, 1.0), (16.4, 23.6, 0.76, 1.0),
                  (3.6, 9.0, 0.0, 0.1), (9.0, 16.0, 0.0, 0.1), (16.0, 24.2, 0.0, 0.1)],
        paint=paint, seed=31)


def stab_canvas():
    w, h = STAB_TEX
    span, y0, ylen = STAB_UV
    return planform_canvas(
        STAB_TEX, lambda px, py: (px / w * span, y0 - py / h * ylen, 1), STAB_STATIONS,
        spars=[0.15, 0.6], ribs=[1.0 + k for k in range(9)],
        surfaces=[(1.2, 5.4, 0.7, 1.0), (5.6, 9.6, 0.7, 1.0)], seed=37)


def fin_canvas():
    w, h = FIN_TEX
    y_aft, y_fore, z_top, height = FIN_UV
    half = w // 2

    def to_ay(px, py):
        z = z_top - py / h * height
        if px < half:
            return z, y_aft + px / half * (y_fore - y_aft), 1
        return z, y_fore - (px - half) / half * (y_fore - y_aft), -1
    unit, yc, zc = 0.075, -21.9, 7.9
    length = (6 * len(SERIAL) - 1) * unit

    def paint(z, y, f, side):
        if z > 11.75:
            return (66, 67, 70), 0.6, 0.1  # the antenna fairing on the fin tip
        if 10.25 <= z <= 10.95:
            return PAINT_BLUE, 0.5, 0.15   # tail band
        if text_ink(SERIAL, (side * (y - yc) + 0.5 * length) / unit, (z - zc + 3.5 * unit) / unit):
            return MARK_BLACK, 0.5, 0.1
        return None
    return planform_canvas(
        FIN_TEX, to_ay, FIN_STATIONS, spars=[0.15, 0.6], ribs=[3.0 + 1.2 * k for k in range(8)],
        surfaces=[(3.2, 7.3, 0.68, 1.0), (7.5, 11.6, 0.68, 1.0)], paint=paint, seed=41)


def engine_canvas():
    w, h = ENG_TEX
    cv = Canvas(w, h, SKIN, 0.4, 0.8, wrap=True)
    rng = Lcg(43)
    vn = 0.75 * h  # the nacelle's rows
    rings = [0.07, 0.3, 0.55, 0.8]
    for i in range(len(rings) - 1):
        for j in range(4):
            c, r, m = skin_panel(rng)
            cv.rect(w * (0.125 + 0.25 * j), rings[i] * vn, w * (0.375 + 0.25 * j), rings[i + 1] * vn,
                    c, r, m)
    cv.rect(0, 0, w, 0.07 * vn, (205, 207, 210), 0.18, 1.0)          # polished intake lip
    cv.rect(0, 0.8 * vn, w, vn, (96, 93, 88), 0.55, 0.9)              # exhaust, heat-stained
    cv.rect(0, vn, w, 0.95 * h, SKIN, 0.5, 0.75)                      # pylon
    cv.rect(0, 0.95 * h, w, h, (22, 22, 24), 0.8, 0.3)                # fan face, exhaust cone
    for v in rings:
        cv.groove_h(0, w, v * vn, 0.65, rivets=5)
    for j in range(4):
        cv.groove_v(w * (0.125 + 0.25 * j), 0.07 * vn, 0.8 * vn, 0.65)
    for _ in range(10):  # access panels
        x, y = rng.uniform(0, w), rng.uniform(0.1, 0.7) * vn
        x1, y1 = x + rng.uniform(20, 50), y + rng.uniform(15, 40)
        cv.groove_h(x, x1, y, 0.7)
        cv.groove_h(x, x1, y1, 0.7)
        cv.groove_v(x, y, y1, 0.7)
        cv.groove_v(x1, y, y1, 0.7)
    cv.groove_h(0, w, vn + 0.5 * (0.95 * h - vn), 0.65)
    return cv


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _unit(v):
    n = math.sqrt(_dot(v, v))
    return (v[0] / n, v[1] / n, v[2] / n) if n > 0.0 else (0.0, 0.0, 0.0)


def around(x, z, xc, zc):
    """u around an axis along Y: 0 on top, 0.25 on the right (+X), 0.5 below, 0.75 on the left."""
    return ((90.0 - math.degrees(math.atan2(z - zc, x - xc))) / 360.0) % 1.0


def unseam(us):
    """Texture u of a triangle's corners around a seam at u = 0 = 1: the small ones + 1."""
    if max(us) - min(us) > 0.5:
        return [u + 1.0 if u < 0.5 else u for u in us]
    return us


def fuselage_uv(p, n, idx):
    if abs(n[1]) > 0.99:  # the nose and tail caps: the first or the last row
        v = 0.5 / FUS_TEX[1] if p[0][1] > 0 else 1.0 - 0.5 / FUS_TEX[1]
        return [(around(q[0], q[2], 0.0, fuselage_section(q[1])[1]), v) for q in p]
    us = unseam([around(q[0], q[2], 0.0, fuselage_section(q[1])[1]) for q in p])
    return [(u, (FUS_NOSE - q[1]) / FUS_LEN) for u, q in zip(us, p)]


def planar_uv(span, y0, ylen):
    return lambda p, n, idx: [(abs(q[0]) / span, (y0 - q[1]) / ylen) for q in p]


def fin_uv(p, n, idx):
    y_aft, y_fore, z_top, height = FIN_UV
    if n[0] >= 0.0 or abs(n[2]) > 0.9:
        return [(0.5 * (q[1] - y_aft) / (y_fore - y_aft), (z_top - q[2]) / height) for q in p]
    return [(0.5 + 0.5 * (y_fore - q[1]) / (y_fore - y_aft), (z_top - q[2]) / height) for q in p]


def engine_uv(xc, zc, y_front, y_back, pylon_from=None):
    """Around the nacelle axis (xc, Y, zc); the pylon (vertex index >= pylon_from) planar."""
    def uv(p, n, idx):
        if pylon_from is not None and min(idx) >= pylon_from:
            z0, z1 = zc + 1.0, wing_lower_z(8.5) + 0.3
            return [((q[2] - z0) / (z1 - z0) * 0.5 + (abs(q[0]) - abs(xc)) / 0.3 * 0.25 + 0.3,
                     0.75 + 0.2 * (-q[1]) / 3.0) for q in p]
        if abs(n[1]) > 0.99:
            return [(around(q[0], q[2], xc, zc), 0.975) for q in p]
        us = unseam([around(q[0], q[2], xc, zc) for q in p])
        return [(u, 0.75 * (y_front - q[1]) / (y_front - y_back)) for u, q in zip(us, p)]
    return uv


def add_uvs(part, uv_fn):
    """Gives the part texture coordinates and tangents without moving a vertex or changing a
    triangle: a vertex is split where its triangles need different (u, v) or handedness (seams,
    caps, the two sides of the fin, the mirrored lower surfaces). Normals are the hull's."""
    pos, nrm = part.pos, part.nrm
    new_pos, new_nrm, new_uv, tan_acc, new_w, new_tri = [], [], [], [], [], []
    keys = {}
    for tri in part.tri:
        p = [pos[i] for i in tri]
        e1, e2 = _sub(p[1], p[0]), _sub(p[2], p[0])
        nf = _unit(_cross(e1, e2))
        ns = [sum(nrm[i][k] for i in tri) for k in range(3)]
        if _dot(nf, ns) < 0.0:
            nf = (-nf[0], -nf[1], -nf[2])
        uvs = uv_fn(p, nf, tri)
        du1, dv1 = uvs[1][0] - uvs[0][0], uvs[1][1] - uvs[0][1]
        du2, dv2 = uvs[2][0] - uvs[0][0], uvs[2][1] - uvs[0][1]
        det = du1 * dv2 - du2 * dv1
        if abs(det) > 1e-12:
            t = tuple((e1[k] * dv2 - e2[k] * dv1) / det for k in range(3))  # dP/du
            b = tuple((e2[k] * du1 - e1[k] * du2) / det for k in range(3))  # dP/dv
            # glTF: bitangent = cross(normal, tangent) * w, and +Y of the normal map is up in the
            # image, i.e. towards -v.
            w = 1.0 if _dot(_cross(nf, t), b) < 0.0 else -1.0
        else:
            t, w = None, 1.0
        out = []
        for i, (u, v) in zip(tri, uvs):
            key = (i, round(u, 7), round(v, 7), w)
            if key not in keys:
                keys[key] = len(new_pos)
                new_pos.append(pos[i])
                new_nrm.append(nrm[i])
                new_uv.append((u, v))
                tan_acc.append([0.0, 0.0, 0.0])
                new_w.append(w)
            k = keys[key]
            if t is not None:
                for j in range(3):
                    tan_acc[k][j] += t[j]
            out.append(k)
        new_tri.append(tuple(out))
    tangents = []
    for n, t, w in zip(new_nrm, tan_acc, new_w):
        t = _sub(t, tuple(_dot(n, t) * c for c in n))
        if _dot(t, t) < 1e-16:  # a degenerate mapping (cap faces): any direction in the plane
            t = _cross(n, (0.0, 0.0, 1.0)) if abs(n[2]) < 0.9 else _cross(n, (1.0, 0.0, 0.0))
        t = _unit(t)
        tangents.append((t[0], t[1], t[2], w))
    part.pos, part.nrm, part.uv, part.tan, part.tri = new_pos, new_nrm, new_uv, tangents, new_tri


def add_prism(part, bottom, top):
    """A convex six-sided solid from its bottom and top quads (same order), flat-shaded."""
    corners = bottom + top
    c = tuple(sum(q[k] for q in corners) / 8.0 for k in range(3))
    faces = [(0, 1, 2, 3), (4, 5, 6, 7)] + [(k, (k + 1) % 4, 4 + (k + 1) % 4, 4 + k)
                                              for k in range(4)]
    for f in faces:
        q = [corners[i] for i in f]
        n = _unit(_cross(_sub(q[1], q[0]), _sub(q[2], q[0])))
        fc = tuple(sum(v[k] for v in q) / 4.0 for k in range(3))
        if _dot(n, _sub(fc, c)) < 0.0:
            q, n = q[::-1], (-n[0], -n[1], -n[2])
        idx = [part.add_vertex(v, n) for v in q]
        part.quad(*idx)


def blade_aerial(part, y, top, length=0.42, height=0.30):
    """A swept blade aerial on the fuselage's centre line (top or belly), its root sunk 5 cm."""
    r, zc = fuselage_section(y)
    s = 1.0 if top else -1.0
    z0, z1 = zc + s * (r - 0.05), zc + s * (r + height)
    b = [(-0.012, y + 0.5 * length, z0), (0.012, y + 0.5 * length, z0),
         (0.012, y - 0.5 * length, z0), (-0.012, y - 0.5 * length, z0)]
    t = [(-0.006, y - 0.10, z1), (0.006, y - 0.10, z1), (0.006, y - 0.28, z1), (-0.006, y - 0.28, z1)]
    add_prism(part, b, t)


def detail_parts():
    """Small geometry the hull lacks: blade aerials, whip antennas, pitot probes, the director
    lights' housings. All lie away from the beacons (> 3 m) and out of their sight lines."""
    ant = Part("antennas", (0.20, 0.21, 0.22, 1.0))
    for y in (11.0, 3.0, -6.0):          # top: never between a beacon and the receiver
        blade_aerial(ant, y, True)
    for y in (19.6, 4.0, -12.5):         # belly: ahead of beacon 1, or behind it on the centre line
        blade_aerial(ant, y, False, length=0.36, height=0.24)
    for y, h in ((15.0, 0.55), (-1.0, 0.45)):  # whip antennas on top, raked back
        r, zc = fuselage_section(y)
        z0 = zc + r - 0.05
        b = [(-0.015, y + 0.015, z0), (0.015, y + 0.015, z0), (0.015, y - 0.015, z0),
             (-0.015, y - 0.015, z0)]
        t = [(q[0] * 0.5, q[1] - 0.25, z0 + h) for q in b]
        add_prism(ant, b, t)
    for sx in (1.0, -1.0):               # pitot probes on the nose flanks, pointing forward
        y = 22.9
        r, zc = fuselage_section(y)
        a = math.radians(-12.0)
        x0, z0 = sx * (r - 0.04) * math.cos(a), zc + (r - 0.04) * math.sin(a)
        b = [(x0, y + 0.05, z0 - 0.02), (x0, y + 0.05, z0 + 0.02), (x0, y - 0.05, z0 + 0.02),
             (x0, y - 0.05, z0 - 0.02)]
        t = [(x0 + sx * 0.16, q[1] + 0.30, q[2]) for q in b]
        add_prism(ant, b, t)
    lights = Part("director_lights", (0.12, 0.12, 0.13, 1.0))
    y0, y1, wdt, depth = DIRECTOR_HOUSING
    for sx in (-1.0, 1.0):
        xa, xb = sx * (DIRECTOR_X - 0.5 * wdt), sx * (DIRECTOR_X + 0.5 * wdt)
        zin = belly_z(abs(xb), 0.5 * (y0 + y1)) + 0.06
        zlow = belly_z(abs(xa), 0.5 * (y0 + y1)) - depth
        bottom = [(xa, y1, zlow), (xb, y1, zlow), (xb, y0, zlow), (xa, y0, zlow)]
        top = [(xa, y1 - 0.15, zin), (xb, y1 - 0.15, zin), (xb, y0 + 0.15, zin), (xa, y0 + 0.15, zin)]
        add_prism(lights, bottom, top)
    return [ant, lights]


# Texture groups: (name, canvas builder, sampler index) and which parts use them.
TEXTURED = {"fuselage": "fuselage", "wing_right": "wing", "wing_left": "wing", "fin": "fin",
            "stabilizer_right": "stabilizer", "stabilizer_left": "stabilizer",
            "engine_right": "engine", "engine_left": "engine", "engine_tail": "engine"}


def build_detailed():
    parts = build()
    for part in parts:
        if part.name == "fin":
            # The fin's loops run the other way round: turn its normals (and winding) outward,
            # which a tangent-space normal map needs.
            part.tri = [(a, c, b) for a, b, c in part.tri]
            part.nrm = [[-v for v in n] for n in part.nrm]
    for part in parts:
        name = part.name
        if name == "fuselage":
            add_uvs(part, fuselage_uv)
        elif name.startswith("wing"):
            add_uvs(part, planar_uv(*WING_UV))
        elif name.startswith("stabilizer"):
            add_uvs(part, planar_uv(*STAB_UV))
        elif name == "fin":
            add_uvs(part, fin_uv)
        elif name in ("engine_right", "engine_left"):
            xe = 8.5 if name == "engine_right" else -8.5
            # body_of_revolution made 5 rings of SEG vertices and 2 cap centres; the pylon follows.
            add_uvs(part, engine_uv(xe, wing_lower_z(8.5) - 1.35, 1.1, -5.1, 5 * SEG + 2))
        elif name == "engine_tail":
            add_uvs(part, engine_uv(0.0, 4.3, -13.5, -21.5))
    return parts + detail_parts()


def write_glb_detailed(parts, path):
    """Like write_glb, with TEXCOORD_0, TANGENT, embedded PNG textures and samplers."""
    bin_chunks = bytearray()
    buffer_views, accessors, materials = [], [], []
    prims = []

    def add_view(data, target=None):
        while len(bin_chunks) % 4:
            bin_chunks.append(0)
        off = len(bin_chunks)
        bin_chunks.extend(data)
        v = {"buffer": 0, "byteOffset": off, "byteLength": len(data)}
        if target:
            v["target"] = target
        buffer_views.append(v)
        return len(buffer_views) - 1

    def add_accessor(data, ctype, count, typ, target, **extra):
        accessors.append(dict({"bufferView": add_view(data, target), "componentType": ctype,
                               "count": count, "type": typ}, **extra))
        return len(accessors) - 1

    # Textures: base colour (sRGB), occlusion/roughness/metallic, normal, per group. Their PNGs go
    # at the end of the buffer, after the geometry (whose offsets so do not depend on zlib).
    canvases = [("fuselage", fuselage_canvas, 0), ("wing", wing_canvas, 1),
                ("stabilizer", stab_canvas, 1), ("fin", fin_canvas, 1), ("engine", engine_canvas, 0)]
    images, pngs, textures, tex_of = [], [], [], {}
    for name, make, sampler in canvases:
        idx = []
        for kind, data in zip(("basecolor", "orm", "normal"), make().pngs()):
            images.append({"name": f"{name}_{kind}", "mimeType": "image/png"})
            pngs.append(data)
            textures.append({"sampler": sampler, "source": len(images) - 1})
            idx.append(len(textures) - 1)
        tex_of[name] = idx
    samplers = [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 33071},
                {"magFilter": 9729, "minFilter": 9987, "wrapS": 33071, "wrapT": 33071}]

    for part in parts:
        pos = [to_gltf_axes(p) for p in part.pos]
        nrm = [to_gltf_axes(n) for n in part.nrm]
        f32 = [struct.unpack("<f", struct.pack("<f", c))[0] for p in pos for c in p]
        attrs = {
            "POSITION": add_accessor(b"".join(struct.pack("<3f", *p) for p in pos), 5126, len(pos),
                                     "VEC3", 34962, min=[min(f32[i::3]) for i in range(3)],
                                     max=[max(f32[i::3]) for i in range(3)]),
            "NORMAL": add_accessor(b"".join(struct.pack("<3f", *n) for n in nrm), 5126, len(nrm),
                                   "VEC3", 34962)}
        group = TEXTURED.get(part.name)
        if group:
            attrs["TEXCOORD_0"] = add_accessor(b"".join(struct.pack("<2f", *t) for t in part.uv),
                                               5126, len(part.uv), "VEC2", 34962)
            tan = [to_gltf_axes(t[:3]) + (t[3],) for t in part.tan]
            attrs["TANGENT"] = add_accessor(b"".join(struct.pack("<4f", *t) for t in tan), 5126,
                                            len(tan), "VEC4", 34962)
            b, orm, nm = tex_of[group]
            materials.append({"name": part.name, "doubleSided": True,
                              "pbrMetallicRoughness": {
                                  "baseColorFactor": [1.0, 1.0, 1.0, 1.0],
                                  "baseColorTexture": {"index": b, "texCoord": 0},
                                  "metallicFactor": 1.0, "roughnessFactor": 1.0,
                                  "metallicRoughnessTexture": {"index": orm, "texCoord": 0}},
                              "normalTexture": {"index": nm, "texCoord": 0, "scale": 1.0},
                              "occlusionTexture": {"index": orm, "texCoord": 0, "strength": 1.0}})
        else:
            metal = 0.2 if part.name in ("antennas", "director_lights") else 0.7
            materials.append({"name": part.name, "doubleSided": True,
                              "pbrMetallicRoughness": {"baseColorFactor": list(part.color),
                                                       "metallicFactor": metal,
                                                       "roughnessFactor": 0.5}})
        ind = add_accessor(b"".join(struct.pack("<3I", *t) for t in part.tri), 5125,
                           3 * len(part.tri), "SCALAR", 34963)
        prims.append((part.node, {"attributes": attrs, "indices": ind,
                                  "material": len(materials) - 1, "mode": 4}))
    for im, data in zip(images, pngs):
        im["bufferView"] = add_view(data)
    while len(bin_chunks) % 4:
        bin_chunks.append(0)
    gltf = {
        "asset": {"version": "2.0", "generator": "mvrp-sim assets/make_tanker.py --detailed"},
        "scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "tanker", "mesh": 0}, {"name": "boom", "mesh": 1, "children": [2]},
                  {"name": "boom_telescope", "mesh": 2, "children": [3]},
                  {"name": "boom_nozzle", "mesh": 3}],
        "meshes": [{"name": name, "primitives": [p for node, p in prims if node == key]}
                   for name, key in (("kc10_like_tanker", "tanker"), ("boom", "boom"),
                                     ("boom_telescope", "boom_telescope"),
                                     ("boom_nozzle", "boom_nozzle"))],
        "materials": materials, "accessors": accessors, "bufferViews": buffer_views,
        "buffers": [{"byteLength": len(bin_chunks)}], "images": images, "textures": textures,
        "samplers": samplers,
    }
    js = json.dumps(gltf, separators=(",", ":"), sort_keys=True).encode()
    while len(js) % 4:
        js += b" "
    total = 12 + 8 + len(js) + 8 + len(bin_chunks)
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, total))
        f.write(struct.pack("<I4s", len(js), b"JSON") + js)
        f.write(struct.pack("<I4s", len(bin_chunks), b"BIN\x00") + bytes(bin_chunks))
    os.replace(tmp, path)
    return total


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=None,
                    help="output (default assets/tanker.glb, or assets/tanker_detailed.glb)")
    ap.add_argument("--detailed", action="store_true",
                    help="the textured asset with panel lines, windows, markings and aerials")
    args = ap.parse_args()
    if args.detailed:
        out = args.out or "assets/tanker_detailed.glb"
        parts = build_detailed()
        size = write_glb_detailed(parts, out)
        print("director lights (render.lights, tanker frame):", file=sys.stderr)
        for (x, y, z), c in director_lights():
            print(f"  - {{position: [{x:.2f}, {y:.2f}, {z:.2f}], color: [{c[0]}, {c[1]}, {c[2]}], "
                  f"intensity: 1.0, radius_m: 0.08}}", file=sys.stderr)
    else:
        out = args.out or "assets/tanker.glb"
        parts = build()
        size = write_glb(parts, out)
    tris = sum(len(p.tri) for p in parts)
    print(f"wrote {out}: {len(parts)} parts, {tris} triangles, {size} bytes", file=sys.stderr)


if __name__ == "__main__":
    main()
