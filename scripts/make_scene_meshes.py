#!/usr/bin/env python3
"""Writes the task scenes' meshes (assets/scenes/meshes/) that primitives
cannot make: a bowl, as a closed surface of revolution. Deterministic; run
from the repository root: python3 scripts/make_scene_meshes.py"""
import math
import os

SEGMENTS = 48


def profile():
    """The bowl's cross-section (r, z) in metres, a closed loop from the
    centre of the foot, out and up the outside, over the rim and down the
    inside to the centre of the floor: 16 cm across, 6 cm tall, 4 mm walls."""
    rim_r, height, wall, foot_r = 0.08, 0.06, 0.004, 0.035
    pts = [(0.0, 0.0), (foot_r, 0.0)]
    # Outside: a quarter ellipse from the foot's edge to the rim.
    for k in range(1, 13):
        a = k / 12 * math.pi / 2
        pts.append((foot_r + (rim_r - foot_r) * math.sin(a), height * (1 - math.cos(a))))
    pts.append((rim_r - wall, height))
    # Inside: the same curve, a wall's thickness in, down to the floor.
    for k in range(11, -1, -1):
        a = k / 12 * math.pi / 2
        pts.append((foot_r - wall + (rim_r - foot_r) * math.sin(a), wall + (height - wall) * (1 - math.cos(a))))
    pts.append((0.0, wall))
    return pts


def revolve(pts):
    """Vertices and counter-clockwise (seen from outside) triangles."""
    verts, index = [], {}
    def vertex(i, s):
        r, z = pts[i]
        key = (i, 0 if r == 0 else s % SEGMENTS)
        if key not in index:
            a = 2 * math.pi * key[1] / SEGMENTS
            index[key] = len(verts)
            verts.append((r * math.cos(a), r * math.sin(a), z))
        return index[key]
    tris = []
    for i in range(len(pts) - 1):
        for s in range(SEGMENTS):
            a, b = vertex(i, s), vertex(i + 1, s)
            c, d = vertex(i + 1, s + 1), vertex(i, s + 1)
            # The loop runs outward along the bottom, so the outward side is
            # to the right of (i -> i+1) seen with the angle increasing.
            for t in ((a, d, c), (a, c, b)):
                if len(set(t)) == 3:
                    tris.append(t)
    return verts, tris


def write_obj(path, verts, tris, comment):
    with open(path, "w") as f:
        f.write("# %s\n" % comment)
        for v in verts:
            f.write("v %.6f %.6f %.6f\n" % v)
        for t in tris:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


if __name__ == "__main__":
    out = os.path.join("assets", "scenes", "meshes")
    os.makedirs(out, exist_ok=True)
    v, t = revolve(profile())
    write_obj(os.path.join(out, "bowl.obj"), v, t,
              "bowl: 16 cm across, 6 cm tall, origin at the centre of its foot, z up "
              "(written by scripts/make_scene_meshes.py)")
    print("bowl.obj: %d vertices, %d triangles" % (len(v), len(t)))
