"""Checks of mesh_deviation.py's metric on a solid whose answer is known: an
L-shaped prism (two 1 cm boxes side by side and one on top of the first),
whose one hull stands off it by 5 mm at most (the middle of the face that
bridges the notch) and whose two boxes stand off it by nothing.

Run with the peers' venv: python -m unittest tests/bench/peers/test_mesh_deviation.py
"""

from __future__ import annotations

import sys
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mesh_deviation as md  # noqa: E402

SIDE = 0.01  # m


def l_prism() -> md.Mesh:
    """The L-shaped prism, outward triangles."""
    poly = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], float) * SIDE
    n = len(poly)
    v = np.vstack([np.c_[poly, np.zeros(n)], np.c_[poly, np.full(n, SIDE)]])
    tri = []
    for a, b, c, d in ([0, 1, 2, 3], [0, 3, 4, 5]):  # the L as two quads, bottom and top
        tri += [[a, c, b], [a, d, c], [a + n, b + n, c + n], [a + n, c + n, d + n]]
    for i in range(n):
        j = (i + 1) % n
        tri += [[i, j, j + n], [i, j + n, i + n]]
    return md.Mesh(v, np.array(tri))


class MeshDeviationTest(unittest.TestCase):
    def setUp(self) -> None:
        self.mesh = l_prism()
        self.distance = md.SolidDistance(self.mesh)

    def test_hull_stands_off_by_half_a_box(self) -> None:
        r = md.deviation([md.hull_of(self.mesh.vertices)], self.mesh, self.distance)
        self.assertAlmostEqual(r["max_deviation_mm"], SIDE / 2 * 1e3, delta=0.1)
        self.assertEqual(r["pieces_over_tolerance"], 1)

    def test_exact_pieces_stand_off_by_nothing(self) -> None:
        v = self.mesh.vertices
        pieces = [md.hull_of(v[[0, 1, 2, 3, 6, 7, 8, 9]]), md.hull_of(v[[0, 3, 4, 5, 6, 9, 10, 11]])]
        r = md.deviation(pieces, self.mesh, self.distance)
        self.assertLess(r["max_deviation_all_faces_mm"], 1e-6)

    def test_points_inside_count_zero_outside_their_distance(self) -> None:
        inside = np.array([[0.5, 0.5, 0.5], [1.5, 0.5, 0.5], [0.5, 1.5, 0.2]]) * SIDE
        outside = np.array([[1.5, 1.5, 0.5], [0.5, 0.5, 1.3]]) * SIDE
        np.testing.assert_allclose(self.distance(inside), 0, atol=1e-12)
        np.testing.assert_allclose(self.distance(outside), [0.5 * SIDE, 0.3 * SIDE], atol=1e-9)


if __name__ == "__main__":
    unittest.main()
