"""How far a convex decomposition stands off its mesh, measured one way for
any decomposition (egotwin's, CoACD's): the distance from points on the
pieces' hull surfaces to the mesh's solid (0 inside it).

Nothing here is timed. The metric, per decomposition:

- samples: each hull triangle's centroid plus points spread over the hull's
  surface in proportion to area, about 0.75 mm apart, at most 2,000 per
  piece (the spacing and cap egotwin's decomposition samples with,
  twin/convex_decomposition.cc);
- union surface: samples inside another piece's hull (more than 1 um in)
  are dropped, since the union of the pieces has no surface there; the
  figures over all samples are kept too (`*_all_faces`);
- distance to the solid: coal's BVH distance from the point to the mesh's
  triangles (exact), signed by the angle-weighted pseudo-normal of the
  nearest feature (Baerentzen & Aanaes 2005): a point inside the mesh
  counts 0.

Reported in mm: the largest over all samples (Hausdorff-like, from the
pieces to the mesh) and the mean.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

SPACING_M = 0.75e-3      # between samples on a hull face (egotwin's kMinSpacing)
MAX_SAMPLES = 2000       # per piece (egotwin's kMaxSamples)
INSIDE_OTHER_M = 1e-6    # a sample this far inside another hull is off the union's surface
SEED = 20261223
TOLERANCE_MM = 0.2       # egotwin's ConvexDecompositionOptions::tolerance


@dataclass
class Mesh:
    """A triangle mesh with welded vertices (m)."""

    vertices: np.ndarray   # (n, 3)
    triangles: np.ndarray  # (m, 3) int


@dataclass
class Hull:
    """One convex piece: its hull's vertices and outward triangles (m, mesh frame)."""

    vertices: np.ndarray
    triangles: np.ndarray


def read_stl(path: Path) -> Mesh:
    """A binary or ASCII STL file, its vertices welded by exact position and
    degenerate triangles dropped."""
    data = Path(path).read_bytes()
    count = int(np.frombuffer(data[80:84], np.uint32)[0]) if len(data) >= 84 else 0
    if len(data) == 84 + 50 * count:
        record = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
        corners = np.frombuffer(data, record, count, 84)["v"].reshape(-1, 3)
    else:
        words = data.decode("ascii", "replace").split()
        corners = np.array([[float(words[i + 1]), float(words[i + 2]), float(words[i + 3])]
                            for i, w in enumerate(words) if w == "vertex"], np.float32)
    unique, index = np.unique(corners, axis=0, return_inverse=True)
    tri = index.reshape(-1, 3)
    keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    return Mesh(unique.astype(np.float64), tri[keep].astype(np.int64))


def hull_of(points: np.ndarray) -> Hull:
    """The convex hull of points (qhull through scipy), outward triangles."""
    from scipy.spatial import ConvexHull

    h = ConvexHull(points)
    tri = h.simplices.copy()
    centre = points[h.vertices].mean(axis=0)
    for i, t in enumerate(tri):  # orient each face away from the centre
        n = np.cross(points[t[1]] - points[t[0]], points[t[2]] - points[t[0]])
        if np.dot(n, points[t[0]] - centre) < 0:
            tri[i] = t[[0, 2, 1]]
    return Hull(np.asarray(points, np.float64), tri)


class SolidDistance:
    """Distance from points to a mesh's solid: 0 inside, else to its surface."""

    def __init__(self, mesh: Mesh):
        import coal

        self.mesh = mesh
        self.bvh = coal.BVHModelOBBRSS()
        self.bvh.beginModel(len(mesh.triangles), len(mesh.vertices))
        self.bvh.addVertices(mesh.vertices)
        self.bvh.addTriangles(mesh.triangles)
        self.bvh.endModel()
        self._pseudo_normals()

    def _pseudo_normals(self) -> None:
        """Per face, per edge (keyed by its sorted vertex pair) and per vertex:
        the angle-weighted pseudo-normals that sign a distance."""
        v, t = self.mesh.vertices, self.mesh.triangles
        a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
        n = np.cross(b - a, c - a)
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
        self.face_normal = n
        vertex = np.zeros_like(v)
        for k in range(3):
            p, q, r = v[t[:, k]], v[t[:, (k + 1) % 3]], v[t[:, (k + 2) % 3]]
            e1, e2 = q - p, r - p
            cos = np.einsum("ij,ij->i", e1, e2) / np.maximum(
                np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1), 1e-300)
            np.add.at(vertex, t[:, k], np.arccos(np.clip(cos, -1, 1))[:, None] * n)
        self.vertex_normal = vertex
        self.edge_normal: dict[tuple[int, int], np.ndarray] = {}
        for f, tri in enumerate(t):
            for k in range(3):
                key = tuple(sorted((int(tri[k]), int(tri[(k + 1) % 3]))))
                self.edge_normal[key] = self.edge_normal.get(key, 0) + n[f]

    def _sign_normal(self, face: int, q: np.ndarray) -> np.ndarray:
        """The pseudo-normal at q, the nearest point of triangle `face`."""
        tri = self.mesh.triangles[face]
        a, b, c = self.mesh.vertices[tri]
        # Barycentric coordinates of q in the triangle.
        v0, v1, v2 = b - a, c - a, q - a
        d00, d01, d11 = v0 @ v0, v0 @ v1, v1 @ v1
        d20, d21 = v2 @ v0, v2 @ v1
        den = d00 * d11 - d01 * d01
        if den <= 0:
            return self.face_normal[face]
        w1 = (d11 * d20 - d01 * d21) / den
        w2 = (d00 * d21 - d01 * d20) / den
        w = np.array([1 - w1 - w2, w1, w2])
        eps = 1e-7
        on = w > eps
        if on.sum() == 3:
            return self.face_normal[face]
        if on.sum() == 1:
            return self.vertex_normal[tri[int(np.argmax(w))]]
        i, j = [tri[k] for k in range(3) if on[k]]
        return self.edge_normal.get(tuple(sorted((int(i), int(j)))), self.face_normal[face])

    def __call__(self, points: np.ndarray) -> np.ndarray:
        import coal

        point = coal.Sphere(1e-12)
        identity, at = coal.Transform3s(), coal.Transform3s()
        request, result = coal.DistanceRequest(), coal.DistanceResult()
        out = np.zeros(len(points))
        for i, p in enumerate(points):
            at.setTranslation(p)
            result.clear()
            d = coal.distance(self.bvh, identity, point, at, request, result) + 1e-12
            q = result.getNearestPoint1()
            if d <= 0:
                continue
            if np.dot(p - q, self._sign_normal(int(result.b1), q)) < 0:
                continue  # inside the solid
            out[i] = d
        return out


def surface_samples(hull: Hull, rng: np.random.Generator) -> np.ndarray:
    """Each face's centroid and area-proportional points about SPACING_M
    apart, at most MAX_SAMPLES in all (centroids first)."""
    v, t = hull.vertices, hull.triangles
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    centroids = (a + b + c) / 3
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    room = max(0, MAX_SAMPLES - len(centroids))
    want = min(room, int(area.sum() / SPACING_M**2))
    if want == 0 or area.sum() <= 0:
        return centroids[:MAX_SAMPLES]
    face = rng.choice(len(t), size=want, p=area / area.sum())
    r1, r2 = rng.random(want), rng.random(want)
    s = np.sqrt(r1)
    spread = (1 - s)[:, None] * a[face] + (s * (1 - r2))[:, None] * b[face] + (s * r2)[:, None] * c[face]
    return np.vstack([centroids, spread])


def _halfspaces(hull: Hull) -> tuple[np.ndarray, np.ndarray]:
    """Outward unit normals and offsets of the hull's faces: n.x <= d inside."""
    v, t = hull.vertices, hull.triangles
    n = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    norm = np.linalg.norm(n, axis=1)
    keep = norm > 1e-15
    n = n[keep] / norm[keep, None]
    return n, np.einsum("ij,ij->i", n, v[t[keep, 0]])


def deviation(hulls: list[Hull], mesh: Mesh, distance: SolidDistance | None = None) -> dict:
    """The decomposition's stand-off from the mesh's solid (mm): max and mean
    over union-surface samples, the same over all samples, and how many
    pieces stand off by more than egotwin's tolerance."""
    distance = distance or SolidDistance(mesh)
    rng = np.random.default_rng(SEED)
    planes = [_halfspaces(h) for h in hulls]
    union_d, all_d, per_piece = [], [], []
    for i, h in enumerate(hulls):
        pts = surface_samples(h, rng)
        d = distance(pts)
        all_d.append(d)
        inner = np.zeros(len(pts), bool)
        for j, (n, off) in enumerate(planes):
            if j != i and len(n):
                inner |= np.all(pts @ n.T - off <= -INSIDE_OTHER_M, axis=1)
        union_d.append(d[~inner])
        per_piece.append(float(d[~inner].max() * 1e3) if (~inner).any() else 0.0)
    u = np.concatenate(union_d) if union_d else np.zeros(1)
    a = np.concatenate(all_d) if all_d else np.zeros(1)
    return {"max_deviation_mm": float(u.max() * 1e3), "mean_deviation_mm": float(u.mean() * 1e3),
            "max_deviation_all_faces_mm": float(a.max() * 1e3), "mean_deviation_all_faces_mm": float(a.mean() * 1e3),
            "samples": int(len(a)),
            "pieces_over_tolerance": sum(d > TOLERANCE_MM for d in per_piece), "tolerance_mm": TOLERANCE_MM}
