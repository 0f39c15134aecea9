#!/usr/bin/env python3
"""Writes stapler.gltf: a small stapler-like prop made of three boxes, for kdcap-render's glTF
loader and golden test. Everything (buffer and texture) is embedded as base64 data URIs.

The base carries an 8x8 checker texture; the arm is a red box hinged at the back, tilted by a
node rotation; the hinge block is a child node of the arm (exercises the node hierarchy).
Units are metres, Y up, the stapler points along +X. Run: python3 make_stapler.py
"""
import base64
import json
import math
import struct
import zlib


def box(hx, hy, hz):
    """24 vertices (flat normals, per-face UVs) and 36 u16 indices, CCW from outside."""
    positions, normals, uvs, indices = [], [], [], []
    faces = [  # normal, u axis, v axis with u x v = normal
        ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
        ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
        ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
        ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
    ]
    half = (hx, hy, hz)
    for n, u, v in faces:
        base = len(positions)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            p = [(n[i] + u[i] * su + v[i] * sv) * half[i] for i in range(3)]
            positions.append(p)
            normals.append(list(n))
            uvs.append([(su + 1) * 2.0, (1 - sv) * 0.5])
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return positions, normals, uvs, indices


def checker_png(size=8):
    rows = b""
    for y in range(size):
        row = b"\x00"
        for x in range(size):
            light = (x + y) % 2 == 0
            row += bytes((200, 200, 190) if light else (90, 90, 95))
        rows += row

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", size, size, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")


def main():
    meshes_src = [box(0.08, 0.01, 0.025), box(0.075, 0.0125, 0.022), box(0.012, 0.015, 0.024)]
    blob = b""
    views, accessors, meshes = [], [], []
    for material, (positions, normals, uvs, indices) in enumerate(meshes_src):
        attributes = {}
        for name, data, kind in (("POSITION", positions, "VEC3"), ("NORMAL", normals, "VEC3"), ("TEXCOORD_0", uvs, "VEC2")):
            raw = b"".join(struct.pack("<%df" % len(c), *c) for c in data)
            views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(raw), "target": 34962})
            accessor = {"bufferView": len(views) - 1, "componentType": 5126, "count": len(data), "type": kind}
            if name == "POSITION":
                accessor["min"] = [min(p[i] for p in data) for i in range(3)]
                accessor["max"] = [max(p[i] for p in data) for i in range(3)]
            accessors.append(accessor)
            attributes[name] = len(accessors) - 1
            blob += raw
        raw = struct.pack("<%dH" % len(indices), *indices)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(raw), "target": 34963})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5123, "count": len(indices), "type": "SCALAR"})
        blob += raw + b"\x00" * (-len(raw) % 4)
        meshes.append({"primitives": [{"attributes": attributes, "indices": len(accessors) - 1, "material": material}]})

    half_tilt = math.radians(8.0) / 2.0  # 8 degrees about +Z lifts the front (+X) end.
    document = {
        "asset": {"version": "2.0", "generator": "kdcap-render assets/make_stapler.py"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"name": "base", "mesh": 0, "translation": [0.0, 0.01, 0.0]},
            {"name": "arm", "mesh": 1, "translation": [0.0, 0.045, 0.0],
             "rotation": [0.0, 0.0, math.sin(half_tilt), math.cos(half_tilt)], "children": [2]},
            {"name": "hinge", "mesh": 2, "translation": [-0.068, -0.02, 0.0]},
        ],
        "meshes": meshes,
        "materials": [
            {"name": "base", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0],
             "baseColorTexture": {"index": 0}, "metallicFactor": 0.0, "roughnessFactor": 0.8}},
            {"name": "arm", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.05, 0.04, 1.0],
             "metallicFactor": 0.0, "roughnessFactor": 0.4}},
            {"name": "hinge", "pbrMetallicRoughness": {"baseColorFactor": [0.55, 0.56, 0.6, 1.0],
             "metallicFactor": 1.0, "roughnessFactor": 0.3}},
        ],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9728, "minFilter": 9729}],
        "images": [{"uri": "data:image/png;base64," + base64.b64encode(checker_png()).decode(), "mimeType": "image/png"}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
    }
    with open("stapler.gltf", "w") as out:
        json.dump(document, out, indent=1)
        out.write("\n")


if __name__ == "__main__":
    main()
