"""gdmr.triangulate, the `triangle` package's entry point (src/python/triangulate.cpp): its keys, shapes and
dtypes, Triangle's switches and marker rules, interpolated vertex attributes, -o2, refining a mesh (r, with
per-triangle bounds), and Ctrl-C. Run by ctest
(python_triangulate) with PYTHONPATH at the built module; python3 -m unittest test_python_triangulate by hand."""

import os
import signal
import threading
import time
import unittest

import numpy as np

import gdmr

ASSETS = os.environ.get("GDMR_ASSETS_DIR", os.path.join(os.path.dirname(__file__), "..", "assets"))

# The unit square with a square hole; the bottom marked 5, the rest 0; two linear vertex attributes.
V = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]], dtype=float)
S = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]], dtype=np.int32)
SM = np.array([[5], [0], [0], [0], [0], [0], [0], [0]], dtype=np.int32)


def field(xy):
    return np.stack([1 + 2 * xy[:, 0] + 3 * xy[:, 1], 0.5 * xy[:, 0] - xy[:, 1]], axis=1)


def domain():
    return {"vertices": V, "segments": S, "segment_markers": SM, "holes": [[0.5, 0.5]],
            "vertex_markers": np.zeros((8, 1), dtype=np.int32), "vertex_attributes": field(V)}


def areas(v, t):
    a, b, c = (v[t[:, i]] for i in range(3))
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def min_angle_deg(v, t):
    p = [v[t[:, i]] for i in range(3)]
    worst = np.full(len(t), 180.0)
    for i in range(3):
        a, b = p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]
        cos = (a * b).sum(1) / np.sqrt((a * a).sum(1) * (b * b).sum(1))
        worst = np.minimum(worst, np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return worst.min()


def inside(v, tri, points, eps=1e-9):
    """Which of `points` lie in the triangle with corners v[tri] (its edges included), by barycentric coordinates."""
    a, b, c = v[tri[0]], v[tri[1]], v[tri[2]]
    den = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
    l1 = ((b[1] - c[1]) * (points[:, 0] - c[0]) + (c[0] - b[0]) * (points[:, 1] - c[1])) / den
    l2 = ((c[1] - a[1]) * (points[:, 0] - c[0]) + (a[0] - c[0]) * (points[:, 1] - c[1])) / den
    return (l1 >= -eps) & (l2 >= -eps) & (1 - l1 - l2 >= -eps)


class Triangulate(unittest.TestCase):
    def test_keys_shapes_and_dtypes_are_the_triangle_packages(self):
        r = gdmr.triangulate(domain(), "pq30a0.01")
        n, m = len(r["vertices"]), len(r["triangles"])
        self.assertEqual(r["vertices"].dtype, np.float64)
        self.assertEqual(r["triangles"].dtype, np.int32)
        self.assertEqual(r["triangles"].shape, (m, 3))
        self.assertEqual(r["vertex_markers"].shape, (n, 1))
        self.assertEqual(r["vertex_markers"].dtype, np.int32)
        self.assertEqual(r["segments"].dtype, np.int32)
        self.assertEqual(r["segment_markers"].shape, (len(r["segments"]), 1))
        self.assertEqual(r["vertex_attributes"].shape, (n, 2))
        self.assertNotIn("neighbors", r)
        self.assertNotIn("edges", r)
        self.assertGreater(m, 100)
        self.assertLessEqual(areas(r["vertices"], r["triangles"]).max(), 0.01 * (1 + 1e-12))
        self.assertAlmostEqual(areas(r["vertices"], r["triangles"]).sum(), 1 - 0.04, places=12)

    def test_attributes_are_linear_and_markers_follow_triangles_rules(self):
        r = gdmr.triangulate(domain(), "pq30a0.005")
        np.testing.assert_allclose(r["vertex_attributes"], field(r["vertices"]), rtol=0, atol=1e-12)
        v, vm = r["vertices"], r["vertex_markers"][:, 0]
        bottom = v[:, 1] == 0
        outer = (v[:, 0] == 0) | (v[:, 0] == 1) | (v[:, 1] == 1)
        x, y = v[:, 0], v[:, 1]
        inside = lambda t: (t >= 0.4) & (t <= 0.6)
        hole = (((x == 0.4) | (x == 0.6)) & inside(y)) | (((y == 0.4) | (y == 0.6)) & inside(x))
        self.assertTrue((vm[bottom] == 5).all())  # corners (0,0) and (1,0) included
        self.assertTrue((vm[~bottom & (outer | hole)] == 1).all())  # the hole's boundary too
        self.assertTrue((vm[~bottom & ~outer & ~hole] == 0).all())
        self.assertTrue(set(r["segment_markers"][:, 0]) == {1, 5})

    def test_neighbors_and_edges(self):
        r = gdmr.triangulate(domain(), "pq30a0.01ne")
        n, m = len(r["vertices"]), len(r["triangles"])
        self.assertEqual(r["neighbors"].shape, (m, 3))
        self.assertEqual(r["neighbors"].dtype, np.int32)
        self.assertEqual(len(r["edges"]), n + m - 1 + 1)  # Euler: V - E + T = 1 - holes
        self.assertEqual(r["edge_markers"].shape, (len(r["edges"]), 1))
        boundary = (r["neighbors"] == -1).sum()
        self.assertEqual((r["edge_markers"][:, 0] != 0).sum(), boundary)

    def test_without_p_the_vertices_alone_are_triangulated(self):
        r = gdmr.triangulate(domain(), "")
        self.assertEqual(len(r["vertices"]), 8)
        self.assertAlmostEqual(areas(r["vertices"], r["triangles"]).sum(), 1.0, places=12)
        self.assertNotIn("segments", r)

    def test_second_order_and_no_markers(self):
        r = gdmr.triangulate(domain(), "pq30a0.02o2B")
        t, v = r["triangles"], r["vertices"]
        self.assertEqual(t.shape[1], 6)
        for j in range(3):  # node 3 + j at the midpoint of the edge opposite corner j
            np.testing.assert_array_equal(v[t[:, 3 + j]], 0.5 * (v[t[:, (j + 1) % 3]] + v[t[:, (j + 2) % 3]]))
        np.testing.assert_allclose(r["vertex_attributes"], field(v), rtol=0, atol=1e-12)
        self.assertNotIn("vertex_markers", r)
        self.assertNotIn("segment_markers", r)

    def test_unsupported_switches_and_keys(self):
        with self.assertRaisesRegex(gdmr.OptionError, "not supported"):
            gdmr.triangulate(domain(), "pu")
        with self.assertRaisesRegex(KeyError, "triangles"):
            gdmr.triangulate(domain(), "pr")  # r refines a mesh: the input must have one
        with self.assertRaises(KeyError):
            gdmr.triangulate({"vertices": V, "segmnts": S}, "p")

    def test_refine_and_mesher_carry_vertex_attributes_too(self):
        r = gdmr.refine(V, S, holes=[[0.5, 0.5]], vertex_attributes=field(V), min_angle=30, max_area=0.01)
        self.assertEqual(r.vertex_attributes.shape, (len(r.vertices), 2))
        np.testing.assert_allclose(r.vertex_attributes, field(r.vertices), rtol=0, atol=1e-12)
        m = gdmr.Mesher(V, S, holes=[[0.5, 0.5]], vertex_attributes=field(V), min_angle=30)
        m.step()  # mid-run too
        mid = m.result()
        np.testing.assert_allclose(mid.vertex_attributes, field(mid.vertices), rtol=0, atol=1e-12)

    def test_ctrl_c_raises_keyboard_interrupt_within_an_iteration(self):
        lake = gdmr.read_poly(os.path.join(ASSETS, "lake_superior.poly"))
        tri = {"vertices": lake.vertices, "segments": lake.segments, "holes": lake.holes}
        timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            gdmr.triangulate(tri, "pq30a0.00002")  # tens of seconds of refinement on the cpu backend
        timer.join()
        self.assertLess(time.monotonic() - start, 15)


class RefineMesh(unittest.TestCase):
    """r: a mesh from a first call refined further, as the `triangle` package does (Triangle's -r)."""

    def setUp(self):
        self.first = gdmr.triangulate(domain(), "pq30a0.01")

    def test_per_triangle_bounds_hold_in_the_triangles_they_bound(self):
        v, t = self.first["vertices"], self.first["triangles"]
        m = len(t)
        # Tight, unbounded (<= 0, as in an .area file) and loose, in turn; every input triangle its own attribute,
        # so the output says which input triangle each refined one descends from.
        bounds = np.array([0.0008, 0.0, 0.003])[np.arange(m) % 3]
        bounds[1::6] = -1
        d = dict(self.first, triangle_max_area=bounds, triangle_attributes=np.arange(m, dtype=float))
        r = gdmr.triangulate(d, "pq30ra")
        rv, rt = r["vertices"], r["triangles"]
        origin = r["triangle_attributes"][:, 0].astype(int)
        self.assertGreater(len(rt), 2 * m)
        ra = areas(rv, rt)
        self.assertTrue((ra > 0).all())
        self.assertAlmostEqual(ra.sum(), 1 - 0.04, places=12)  # the same domain, not a triangle more or less
        self.assertGreaterEqual(min_angle_deg(rv, rt), 30 - 1e-9)
        np.testing.assert_array_equal(rv[:len(v)], v)  # the input vertices come first, in order
        np.testing.assert_allclose(r["vertex_attributes"], field(rv), rtol=0, atol=1e-12)
        # Each refined triangle keeps to the bound of the input triangle it descends from.
        bound = bounds[origin]
        self.assertTrue((ra[bound > 0] <= bound[bound > 0] * (1 + 1e-12)).all())
        # Where that input triangle lies: every refined triangle inside a bounded input triangle that descends from
        # it meets the bound. (Flips across the input's unsegmented edges hand triangles on to a neighbour's bound,
        # as they hand on attributes: docs/CLI.md, "Refining an existing mesh".)
        tested = 0
        for i in np.flatnonzero(bounds > 0):
            within = inside(v, t[i], rv[rt[:, 0]]) & inside(v, t[i], rv[rt[:, 1]]) & inside(v, t[i], rv[rt[:, 2]])
            within &= origin == i
            tested += within.sum()
            self.assertLessEqual(ra[within].max(initial=0), bounds[i] * (1 + 1e-12), f"input triangle {i}")
        self.assertGreater(tested, len(rt) // 10)
        # The bounds are each triangle's own, not the tightest for all: elsewhere triangles stay larger.
        self.assertGreater(ra[bound != 0.0008].max(), 1.5 * 0.0008)

    def test_a_global_bound_and_carried_attributes(self):
        m = len(self.first["triangles"])
        marks = (np.arange(m) % 2 + 1).astype(float)
        r = gdmr.triangulate(dict(self.first, triangle_attributes=marks), "pra0.002")
        ra = areas(r["vertices"], r["triangles"])
        self.assertLessEqual(ra.max(), 0.002 * (1 + 1e-12))
        self.assertAlmostEqual(ra.sum(), 1 - 0.04, places=12)
        self.assertEqual(r["triangle_attributes"].shape, (len(r["triangles"]), 1))  # carried on without A
        self.assertEqual(set(r["triangle_attributes"][:, 0]), {1.0, 2.0})
        self.assertIn("segments", r)

    def test_bad_lengths_and_ids_raise_value_error(self):
        m = len(self.first["triangles"])
        with self.assertRaisesRegex(ValueError, f"triangle_max_area has {m - 1} entries for {m} triangles"):
            gdmr.triangulate(dict(self.first, triangle_max_area=np.ones(m - 1)), "pra")
        with self.assertRaisesRegex(ValueError, f"triangle_attributes has {m + 1} entries for {m} triangles"):
            gdmr.triangulate(dict(self.first, triangle_attributes=np.ones(m + 1)), "pr")
        bad = self.first["triangles"].copy()
        bad[3, 2] = len(self.first["vertices"])
        with self.assertRaisesRegex(ValueError, "triangle 3 has vertex .*, which is no vertex id"):
            gdmr.triangulate(dict(self.first, triangles=bad), "pr")
        with self.assertRaisesRegex(ValueError, r"must be an \(m, 3\) array"):
            gdmr.triangulate(dict(self.first, triangles=self.first["triangles"][:, :2]), "pr")
        with self.assertRaisesRegex(ValueError, "triangle_max_area"):
            gdmr.triangulate(dict(self.first), "pra")  # a bare a with r needs the bounds
        with self.assertRaisesRegex(ValueError, "is not an edge of the mesh"):
            gdmr.triangulate(dict(self.first, segments=[[0, 2]], segment_markers=None), "pr")


if __name__ == "__main__":
    unittest.main()
