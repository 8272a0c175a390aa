#!/usr/bin/env python3
"""Writes models/tools/examples/ring_elevator.stl: the example mesh `sim tools import` ships with.

A flat steel instrument 2.5 mm thick: a finger ring (8 mm hole, 12 mm outer radius) with a
straight 6 mm shaft running 150 mm from the ring's centre. The ring's hole makes it non-convex,
so it needs the convex decomposition a real instrument mesh needs. It is one closed,
outward-oriented surface (every edge shared by exactly two triangles), as a CAD export would be,
so its volume and inertia can be computed from the mesh itself.

The outline is star-shaped about the ring's centre, so the cap between the hole and the outline
is a strip of quads over one shared list of angles. Standard library only; binary STL in mm.
Usage: python3 scripts/make_example_mesh.py [OUT.stl]
"""
import math
import os
import struct
import sys

HOLE_R = 8.0
RING_R = 12.0
SHAFT_HALF_W = 3.0
SHAFT_END = 150.0
THICKNESS = 2.5
N_RING = 96


def outline_radius(theta):
    """Distance from the ring centre to the outline along angle theta (disc union shaft)."""
    r = RING_R
    c, s = math.cos(theta), math.sin(theta)
    if c > 0:
        along_end = SHAFT_END / c
        along_side = SHAFT_HALF_W / abs(s) if s != 0 else math.inf
        r = max(r, min(along_end, along_side))
    return r


def angles():
    corner = math.atan2(SHAFT_HALF_W, SHAFT_END)
    joint = math.asin(SHAFT_HALF_W / RING_R)
    special = [0.0, corner, -corner, joint, -joint]
    uniform = [2 * math.pi * k / N_RING - math.pi for k in range(N_RING)]
    # Angles inside the shaft's wedge other than the corners would only split straight edges.
    keep = [a for a in uniform if abs(a) > joint + 1e-9]
    return sorted(set(keep + special))


def mesh():
    th = angles()
    n = len(th)
    verts = []
    for z in (0.0, THICKNESS):
        for a in th:
            verts.append((HOLE_R * math.cos(a), HOLE_R * math.sin(a), z))
        for a in th:
            r = outline_radius(a)
            verts.append((r * math.cos(a), r * math.sin(a), z))

    def inner(i, top):
        return (n * 2 if top else 0) + i % n

    def outer(i, top):
        return (n * 2 if top else 0) + n + i % n

    tris = []
    for i in range(n):
        j = i + 1
        # Top cap (normal +z), counter-clockwise seen from above.
        tris.append((inner(i, 1), outer(i, 1), outer(j, 1)))
        tris.append((inner(i, 1), outer(j, 1), inner(j, 1)))
        # Bottom cap (normal -z).
        tris.append((inner(i, 0), outer(j, 0), outer(i, 0)))
        tris.append((inner(i, 0), inner(j, 0), outer(j, 0)))
        # Outline wall, facing out.
        tris.append((outer(i, 0), outer(j, 0), outer(j, 1)))
        tris.append((outer(i, 0), outer(j, 1), outer(i, 1)))
        # Hole wall, facing the hole's centre.
        tris.append((inner(i, 0), inner(j, 1), inner(j, 0)))
        tris.append((inner(i, 0), inner(i, 1), inner(j, 1)))
    return verts, tris


def check_closed(tris):
    edges = {}
    for t in tris:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            edges[(a, b)] = edges.get((a, b), 0) + 1
    for (a, b), k in edges.items():
        assert k == 1 and edges.get((b, a)) == 1, f"edge {a}-{b} is not shared by two opposite triangles"


def signed_volume(verts, tris):
    v = 0.0
    for a, b, c in tris:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = verts[a], verts[b], verts[c]
        v += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6.0
    return v


def normal(p, q, r):
    u = [q[k] - p[k] for k in range(3)]
    w = [r[k] - p[k] for k in range(3)]
    nx, ny, nz = u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]
    m = math.sqrt(nx * nx + ny * ny + nz * nz) or 1.0
    return nx / m, ny / m, nz / m


def write_stl(path, verts, tris):
    with open(path, "wb") as f:
        header = b"graspsim example mesh: ring elevator, mm"
        f.write(header.ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            p, q, r = (verts[i] for i in t)
            f.write(struct.pack("<3f", *normal(p, q, r)))
            for v in (p, q, r):
                f.write(struct.pack("<3f", *v))
            f.write(b"\0\0")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "models", "tools", "examples", "ring_elevator.stl")
    verts, tris = mesh()
    check_closed(tris)
    vol = signed_volume(verts, tris)
    assert vol > 0, "triangles face inwards"
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    write_stl(out, verts, tris)
    print(f"wrote {out}: {len(verts)} vertices, {len(tris)} triangles, volume {vol:.1f} mm^3")


if __name__ == "__main__":
    main()
