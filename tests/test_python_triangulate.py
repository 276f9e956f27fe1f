"""gdmr.triangulate, the `triangle` package's entry point (src/python/triangulate.cpp): its keys, shapes and
dtypes, Triangle's switches and marker rules, interpolated vertex attributes, -o2, and Ctrl-C. Run by ctest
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
        with self.assertRaisesRegex(gdmr.OptionError, "-r|r:"):
            gdmr.triangulate(domain(), "pr")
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


if __name__ == "__main__":
    unittest.main()
