"""VTK itself reads the .vtu the gdmr program writes: binary, every array zlib-compressed in one raw appended
section (VTK's vtkZLibDataCompressor layout, UInt64 headers, 1 MiB blocks). vtkXMLUnstructuredGridReader must
load it without an error, with as many points and cells as the .node and .ele the same run wrote, every cell a
VTK_TRIANGLE (5), or a VTK_QUADRATIC_TRIANGLE (22) with -o2, the cells' nodes those of the .ele (in VTK's order),
the points at the .node's coordinates, and the `region` cell array equal to the .ele's attribute (-A). The -o2
mesh is big enough that its arrays span several compressed blocks. (meshio's reading of the same files is
tests/test_meshio_roundtrip.cpp.)

Run by ctest (vtk_reads_vtu) with Debian's /usr/bin/python3, for which python3-vtk9 is built:
  test_vtk_vtu.py <gdmr program>
Exits 77 (ctest: skipped) with a message when VTK cannot be imported (apt-get install python3-vtk9)."""

import os
import subprocess
import sys
import tempfile
import unittest

try:
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
except ImportError as e:
    print(f"vtk_reads_vtu: skipped, VTK's Python module (and numpy) cannot be imported ({e}); "
          "apt-get install python3-vtk9")
    sys.exit(77)

GDMR = os.environ.get("GDMR_CLI", "gdmr")

# Two regions (attributes 1 and 7.5, area bounds 2e-4 and 4e-5) split by a slanted interior segment, so the mesh
# is graded and irregular rather than a grid.
POLY = """6 2 0 0
1 0 0
2 1 0
3 2 0
4 2 1
5 1.3 1
6 0 1
7 1
1 1 2 3
2 2 3 3
3 3 4 5
4 4 5 0
5 5 6 0
6 6 1 2
7 2 5 1
0
2
1 0.5 0.5 1 2e-4
2 1.5 0.5 7.5 4e-5
"""


def read_records(path):
    """The non-comment lines of a Triangle file as lists of words."""
    with open(path) as f:
        return [line.split() for line in f if line.strip() and not line.lstrip().startswith("#")]


def read_node(path):
    rec = read_records(path)
    n = int(rec[0][0])
    return np.array([[float(r[1]), float(r[2])] for r in rec[1:n + 1]])


def read_ele(path):
    """Corner (and -o2 midpoint) ids from 0, and the first attribute, of every triangle."""
    rec = read_records(path)
    n, per, attrs = int(rec[0][0]), int(rec[0][1]), int(rec[0][2])
    first = int(rec[1][0])  # the .ele numbers like the .node: from its first triangle's index
    nodes = np.array([[int(v) - first for v in r[1:1 + per]] for r in rec[1:n + 1]])
    attribute = np.array([float(r[1 + per]) for r in rec[1:n + 1]]) if attrs else None
    return nodes, attribute


class VtkReadsVtu(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory(prefix="gdmr_vtk_")
        self.poly = os.path.join(self.dir.name, "two_regions.poly")
        with open(self.poly, "w") as f:
            f.write(POLY)

    def tearDown(self):
        self.dir.cleanup()

    def mesh(self, switches):
        base = os.path.join(self.dir.name, "out")
        vtu = base + ".vtu"
        subprocess.run([GDMR, switches, "--backend", "cpu", "--output", base, "--vtu", vtu, self.poly], check=True,
                       stdout=subprocess.DEVNULL)
        with open(vtu, "rb") as f:
            head = f.read(16384).decode("latin-1")  # the XML part, up to the start of the binary section
        # The layout this test is about: compressed, appended, raw.
        self.assertIn('compressor="vtkZLibDataCompressor"', head)
        self.assertIn('format="appended"', head)
        self.assertIn('<AppendedData encoding="raw">', head)
        points = read_node(base + ".node")
        nodes, attribute = read_ele(base + ".ele")

        reader = vtkXMLUnstructuredGridReader()
        errors = []
        reader.AddObserver(vtkCommand.ErrorEvent, lambda obj, event: errors.append(event))
        reader.SetFileName(vtu)
        reader.Update()
        self.assertEqual(errors, [])
        self.assertEqual(reader.GetErrorCode(), 0)
        return reader.GetOutput(), points, nodes, attribute

    def check(self, grid, points, nodes, attribute, cell_type, vtk_order):
        self.assertEqual(grid.GetNumberOfPoints(), len(points))
        self.assertEqual(grid.GetNumberOfCells(), len(nodes))
        types = vtk_to_numpy(grid.GetCellTypesArray())
        self.assertTrue((types == cell_type).all(), f"cell types {sorted(set(types.tolist()))}, not {cell_type}")
        xyz = vtk_to_numpy(grid.GetPoints().GetData())
        np.testing.assert_array_equal(xyz[:, :2], points)  # the shortest round-trip text and Float64: exact
        self.assertTrue((xyz[:, 2] == 0).all())
        per = nodes.shape[1]
        offsets = vtk_to_numpy(grid.GetCells().GetOffsetsArray())
        connectivity = vtk_to_numpy(grid.GetCells().GetConnectivityArray())
        np.testing.assert_array_equal(np.diff(offsets), per)
        np.testing.assert_array_equal(connectivity.reshape(-1, per), nodes[:, vtk_order])
        region = grid.GetCellData().GetArray("region")
        self.assertIsNotNone(region, "no cell array 'region'")
        np.testing.assert_array_equal(vtk_to_numpy(region), attribute)
        self.assertEqual(set(attribute.tolist()), {1.0, 7.5})

    def test_linear_triangles(self):
        grid, points, nodes, attribute = self.mesh("-pq30aA")
        self.assertGreater(len(nodes), 5000)
        self.check(grid, points, nodes, attribute, 5, [0, 1, 2])

    def test_quadratic_triangles(self):
        grid, points, nodes, attribute = self.mesh("-pq30aAo2a0.00002")
        # VTK's quadratic triangle: corners, then the midpoints of edges 01, 12, 20; Triangle's .ele: corners, then
        # the midpoints opposite corners 0, 1, 2 (edges 12, 20, 01).
        self.check(grid, points, nodes, attribute, 22, [0, 1, 2, 5, 3, 4])
        # Several 1 MiB compressed blocks per large array (points: 24 bytes each).
        self.assertGreater(24 * grid.GetNumberOfPoints(), 2 << 20)


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        GDMR = sys.argv.pop(1)
    unittest.main()
