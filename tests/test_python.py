"""The gdmr Python module (src/python): meshes from numpy arrays and .poly files, the step-and-observe Mesher, and
errors that carry the CLI's messages. Run by ctest (python_bindings) with PYTHONPATH at the built module and
GDMR_CLI / GDMR_ASSETS_DIR / GDMR_TEST_DATA_DIR set; python3 -m unittest test_python runs it by hand too."""

import os
import subprocess
import tempfile
import unittest

import numpy as np

import gdmr

ASSETS = os.environ.get("GDMR_ASSETS_DIR", os.path.join(os.path.dirname(__file__), "..", "assets"))
BAD = os.path.join(os.environ.get("GDMR_TEST_DATA_DIR", os.path.join(os.path.dirname(__file__), "data")), "bad")
CLI = os.environ.get("GDMR_CLI")

# The unit square with a 0.2 x 0.2 square hole in the middle.
SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]], dtype=float)
SQUARE_SEGMENTS = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]])
SQUARE_MARKERS = np.array([1, 1, 1, 1, 2, 2, 2, 2])
HOLE = [[0.5, 0.5]]


def signed_areas(vertices, triangles):
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def smallest_angles_deg(vertices, triangles):
    p = vertices[triangles]  # (m, 3, 2)
    angles = []
    for i in range(3):
        u = p[:, (i + 1) % 3] - p[:, i]
        v = p[:, (i + 2) % 3] - p[:, i]
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        angles.append(np.degrees(np.arctan2(cross, (u * v).sum(axis=1))))
    return np.min(angles, axis=0)


def cli_error(path, *options):
    """What the gdmr CLI prints for a bad input file, without its 'gdmr: ' prefix."""
    run = subprocess.run([CLI, "-pq30", "-NEP", "--backend", "cpu", *options, path], capture_output=True, text=True)
    assert run.returncode == 1, run
    assert run.stderr.startswith("gdmr: "), run.stderr
    return run.stderr[len("gdmr: "):].rstrip("\n")


class SquareWithHole(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.r = gdmr.refine(SQUARE, SQUARE_SEGMENTS, holes=HOLE, segment_markers=SQUARE_MARKERS,
                            min_angle=30, max_area=0.005, backend="cpu", check=True)

    def test_arrays_have_the_documented_shapes_and_types(self):
        r = self.r
        n, m, k = len(r.vertices), len(r.triangles), len(r.segments)
        self.assertGreater(m, 200)
        self.assertEqual(r.vertices.shape, (n, 2))
        self.assertEqual(r.vertices.dtype, np.float64)
        self.assertEqual(r.triangles.shape, (m, 3))
        self.assertEqual(r.triangles.dtype, np.uint32)
        self.assertEqual(r.neighbours.shape, (m, 3))
        self.assertEqual(r.neighbours.dtype, np.int32)
        self.assertEqual(r.segments.shape, (k, 2))
        self.assertEqual(r.segment_markers.shape, (k,))
        self.assertEqual(r.vertex_markers.shape, (n,))
        self.assertEqual(r.triangle_attributes.shape, (m,))
        self.assertEqual(r.num_input_vertices, 8)
        np.testing.assert_array_equal(r.vertices[:8], SQUARE)  # input vertices first, in input order
        self.assertEqual(r.stats["triangles"], m)
        self.assertEqual(r.stats["vertices"], n)

    def test_every_angle_meets_the_bound(self):
        self.assertGreaterEqual(smallest_angles_deg(self.r.vertices, self.r.triangles).min(), 30 - 1e-9)
        self.assertGreaterEqual(self.r.stats["quality"]["min_angle"], 30 - 1e-9)

    def test_triangles_are_counter_clockwise_and_within_the_area_bound(self):
        areas = signed_areas(self.r.vertices, self.r.triangles)
        self.assertTrue((areas > 0).all())
        self.assertLessEqual(areas.max(), 0.005 * (1 + 1e-12))

    def test_the_areas_sum_to_the_square_minus_the_hole(self):
        self.assertAlmostEqual(signed_areas(self.r.vertices, self.r.triangles).sum(), 1 - 0.2 ** 2, places=12)

    def test_no_triangle_covers_the_hole(self):
        centroids = self.r.vertices[self.r.triangles].mean(axis=1)
        inside = (np.abs(centroids - 0.5) < 0.1).all(axis=1)
        self.assertFalse(inside.any())

    def test_neighbours_point_back(self):
        r = self.r
        for t, row in enumerate(r.neighbours):
            for j, u in enumerate(row):
                if u < 0:
                    continue
                self.assertIn(t, r.neighbours[u])
                shared = {int(r.triangles[t][(j + 1) % 3]), int(r.triangles[t][(j + 2) % 3])}
                self.assertTrue(shared <= set(int(v) for v in r.triangles[u]))

    def test_subsegments_carry_their_markers(self):
        r = self.r
        self.assertEqual(len(r.segments), (r.neighbours < 0).sum())  # the boundary is made of subsegments
        self.assertEqual(set(r.segment_markers.tolist()), {1, 2})
        on_hole = r.segments[r.segment_markers == 2]
        self.assertTrue((np.abs(r.vertices[on_hole] - 0.5) <= 0.1 + 1e-15).all())

    def test_stats_and_checker(self):
        s = self.r.stats
        self.assertEqual(s["stop"], "converged")
        self.assertTrue(s["bounds_met"])
        self.assertEqual(s["backend"], "cpu")
        self.assertEqual(s["iterations"], len(s["per_iteration"]))
        self.assertEqual(s["steiner_points"], len(self.r.vertices) - 8)
        self.assertTrue(self.r.check["ok"], self.r.check["errors"])


class StepAndObserve(unittest.TestCase):
    def test_steps_and_the_progress_callback_see_the_same_iterations_as_the_cli(self):
        key = gdmr.read_poly(os.path.join(ASSETS, "key.poly"))
        stepped = gdmr.Mesher(key, min_angle=30, backend="cpu")
        steps = 0
        while stepped.step():
            steps += 1
            self.assertEqual(stepped.last_iteration["iteration"], steps - 1)
        self.assertTrue(stepped.done)
        seen = []
        ran = gdmr.refine(key, min_angle=30, backend="cpu", progress=lambda it: seen.append(it["triangles"]))
        self.assertEqual(len(seen), steps)
        # The last iteration's mesh is the one the coarsening starts from; it ends with the result's.
        coarsen = ran.stats["coarsen"]
        self.assertEqual((seen[-1], coarsen["triangles_after"]), (coarsen["triangles_before"], len(ran.triangles)))
        np.testing.assert_array_equal(stepped.result().triangles, ran.triangles)
        # docs/CLI.md's summary of gdmr -pq30 assets/key.poly: 11 iterations, 99 triangles refined, coarsened to
        # 91 triangles and 76 vertices.
        self.assertEqual((steps, seen[-1], len(ran.triangles), len(ran.vertices)), (11, 99, 91, 76))

    def test_coarsen_keyword(self):
        key = gdmr.read_poly(os.path.join(ASSETS, "key.poly"))
        auto = gdmr.refine(key, min_angle=30, backend="cpu")
        off = gdmr.refine(key, min_angle=30, backend="cpu", coarsen=False)
        self.assertEqual((len(auto.triangles), len(off.triangles)), (91, 99))
        self.assertFalse(off.stats["coarsen"]["ran"])
        # With an area bound 'auto' leaves it off; True runs it, and the bounds still hold.
        self.assertFalse(gdmr.refine(key, min_angle=30, max_area=0.01, backend="cpu").stats["coarsen"]["ran"])
        on = gdmr.Mesher(key, min_angle=30, max_area=0.01, backend="cpu", coarsen=True)
        on.run()
        self.assertTrue(on.stats()["coarsen"]["ran"])
        self.assertTrue(on.check()["ok"])
        with self.assertRaises(TypeError):
            gdmr.refine(key, min_angle=30, backend="cpu", coarsen="sometimes")

    def test_returning_false_stops_the_run(self):
        m = gdmr.Mesher(SQUARE, SQUARE_SEGMENTS, HOLE, min_angle=30, max_area=0.001, backend="cpu")
        m.run(progress=lambda it: it["iteration"] < 1)
        s = m.stats()
        self.assertEqual((s["stop"], s["iterations"], s["bounds_met"]), ("aborted", 2, False))
        self.assertTrue(m.check()["ok"])

    def test_a_switch_string_means_what_the_keywords_mean(self):
        key = gdmr.read_poly(os.path.join(ASSETS, "key.poly"))
        by_switches = gdmr.refine(key, switches="pq30", backend="cpu")
        by_keywords = gdmr.refine(key, min_angle=30, backend="cpu")
        np.testing.assert_array_equal(by_switches.triangles, by_keywords.triangles)
        # Keywords override the string whatever their order.
        overridden = gdmr.refine(key, min_angle=30, switches="q20", backend="cpu")
        np.testing.assert_array_equal(overridden.triangles, by_keywords.triangles)
        with self.assertRaises(gdmr.OptionError) as e:
            gdmr.refine(key, switches="q60")
        self.assertEqual(str(e.exception), "-q60: the minimum angle must be at least 0 and below 60 degrees")

    def test_graded_order_keyword(self):
        airfoil = gdmr.read_poly(os.path.join(ASSETS, "airfoil.poly"))
        graded = gdmr.refine(airfoil, min_angle=34, backend="cpu", check=True)
        worst = gdmr.refine(airfoil, min_angle=34, graded_order=False, backend="cpu", check=True)
        self.assertTrue(graded.check["ok"] and worst.check["ok"])
        self.assertLess(len(graded.triangles), len(worst.triangles))
        self.assertGreaterEqual(graded.stats["quality"]["min_angle"], 34 - 1e-9)

    def test_regions_set_attributes_and_area_bounds(self):
        v = [[0, 0], [1, 0], [2, 0], [2, 1], [1, 1], [0, 1]]
        s = [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [1, 4]]
        r = gdmr.refine(v, s, regions=[[0.5, 0.5, 3, -1], [1.5, 0.5, 7, 0.005]], regional_areas=True,
                        min_angle=25, backend="cpu")
        right = r.triangle_attributes == 7
        self.assertEqual(set(r.triangle_attributes.tolist()), {3.0, 7.0})
        self.assertLessEqual(signed_areas(r.vertices, r.triangles[right]).max(), 0.005 * (1 + 1e-12))
        self.assertGreater(right.sum(), (~right).sum())


class Errors(unittest.TestCase):
    def test_bad_files_raise_input_error_with_the_cli_message(self):
        self.assertIsNotNone(CLI, "GDMR_CLI names the gdmr program")
        for name in ["endpoint_out_of_range.poly", "not_a_number.node"]:
            path = os.path.join(BAD, name)
            with self.assertRaises(gdmr.InputError) as e:
                gdmr.read_poly(path)
            self.assertEqual(str(e.exception), cli_error(path))
        # Validation happens in refine (the reader only parses): crossing segments, refused when strict (by
        # default they are split at the crossing, as Triangle does).
        path = os.path.join(BAD, "crossing.poly")
        with self.assertRaises(gdmr.InputError) as e:
            gdmr.refine(gdmr.read_poly(path), min_angle=30, backend="cpu", strict_segments=True)
        self.assertEqual(str(e.exception), cli_error(path, "--strict-segments"))
        r = gdmr.refine(gdmr.read_poly(path), min_angle=30, backend="cpu")
        self.assertTrue(any("crosses" in w for w in r.stats["warnings"]))

    def test_bad_arrays_raise_input_error_naming_the_item(self):
        with self.assertRaises(ValueError) as e:  # gdmr.InputError is a ValueError
            gdmr.refine(SQUARE, [[0, 1], [1, 9]], min_angle=30)
        self.assertIsInstance(e.exception, gdmr.InputError)
        self.assertEqual(str(e.exception), "<input>: segment 1 has endpoint 9, but there are only 8 vertices")
        with self.assertRaises(gdmr.InputError) as e:
            gdmr.refine([[0, 0], [1, 0], [2, 0]])
        self.assertIn("collinear", str(e.exception))
        with self.assertRaises(gdmr.InputError) as e:
            gdmr.refine(np.zeros((4, 3)))
        self.assertEqual(str(e.exception), "<input>: vertices must be an (n, 2) array of x, y, got shape (4, 3)")
        with self.assertRaises(gdmr.InputError) as e:
            gdmr.refine(SQUARE, SQUARE_SEGMENTS + 0.5)
        self.assertEqual(str(e.exception), "<input>: segments must hold integers, got dtype float64")

    def test_bad_options(self):
        with self.assertRaises(gdmr.OptionError) as e:
            gdmr.refine(SQUARE, SQUARE_SEGMENTS, HOLE, min_angle=61)
        self.assertEqual(str(e.exception), "min_angle 61: the minimum angle must be at least 0 and below 60 degrees")
        with self.assertRaises(gdmr.OptionError) as e:
            gdmr.refine(SQUARE, SQUARE_SEGMENTS, HOLE, backend="gpu")
        self.assertEqual(str(e.exception), "unknown backend 'gpu' (choose cpu, vulkan, cuda or auto)")
        with self.assertRaises(TypeError):
            gdmr.refine(SQUARE, SQUARE_SEGMENTS, HOLE, min_angel=30)
        with self.assertRaises(TypeError):
            gdmr.refine(SQUARE, SQUARE_SEGMENTS, HOLE, min_angle="thirty")

    def test_an_exception_in_the_progress_callback_propagates(self):
        def boom(it):
            raise KeyError("stop here")
        with self.assertRaises(KeyError):
            gdmr.refine(SQUARE, SQUARE_SEGMENTS, HOLE, min_angle=30, max_area=0.01, backend="cpu", progress=boom)


class ReadPoly(unittest.TestCase):
    def test_read_poly_gives_the_files_items_as_arrays(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "tri.poly")
            with open(path, "w") as f:
                f.write("3 2 0 1\n1 0 0 5\n2 4 0 6\n3 0 3 7\n3 1\n1 1 2 9\n2 2 3 9\n3 3 1 8\n0\n1\n1 1 1 2.5 0.1\n")
            p = gdmr.read_poly(path)
            np.testing.assert_array_equal(p.vertices, [[0, 0], [4, 0], [0, 3]])
            np.testing.assert_array_equal(p.vertex_markers, [5, 6, 7])
            np.testing.assert_array_equal(p.segments, [[0, 1], [1, 2], [2, 0]])  # 0-based
            np.testing.assert_array_equal(p.segment_markers, [9, 9, 8])
            np.testing.assert_array_equal(p.regions, [[1, 1, 2.5, 0.1]])
            self.assertEqual(p.holes.shape, (0, 2))
            r = gdmr.refine(p, min_angle=20, regional_areas=True, backend="cpu")
            self.assertAlmostEqual(signed_areas(r.vertices, r.triangles).sum(), 6.0, places=12)
            self.assertTrue((r.triangle_attributes == 2.5).all())


if __name__ == "__main__":
    unittest.main()
