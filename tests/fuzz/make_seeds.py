#!/usr/bin/python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/) and the base
files of the structured HDF5 inputs (tests/fuzz/h5_base/). Run once from the repository root
with Debian's python3 (python3-vtk9, python3-h5py) and a built hsgsim:

    /usr/bin/python3 tests/fuzz/make_seeds.py build/release/pipeline/hsgsim

Files that exist are overwritten; files a campaign added to a corpus are left alone. The
VTK seeds are small meshes like those of tests/pipeline/test_snapshots.cpp, in every encoding
the readers accept (ASCII, base64 binary, appended raw, zlib-compressed); the HDF5 seeds are
the flow.h5 and checkpoint.h5 of short hsgsim runs."""
import math
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile

import vtk

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CORPUS = HERE / "corpus"
SEP = "<!--hsgsim-fuzz-file-->\n"


def out(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def hexes(nx, ny, h, point_data=False):
    """nx x ny x 1 hexahedra of h; alpha.particles, U.particles (a rotation), Theta.particles."""
    g = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    for k in range(2):
        for j in range(ny + 1):
            for i in range(nx + 1):
                p.InsertNextPoint(i * h, j * h, k * h)
    g.SetPoints(p)

    def pid(i, j, k):
        return (k * (ny + 1) + j) * (nx + 1) + i

    a, u, t = vtk.vtkDoubleArray(), vtk.vtkDoubleArray(), vtk.vtkDoubleArray()
    a.SetName("alpha.particles")
    u.SetName("U.particles")
    u.SetNumberOfComponents(3)
    t.SetName("Theta.particles")
    for j in range(ny):
        for i in range(nx):
            ids = [pid(i, j, 0), pid(i + 1, j, 0), pid(i + 1, j + 1, 0), pid(i, j + 1, 0),
                   pid(i, j, 1), pid(i + 1, j, 1), pid(i + 1, j + 1, 1), pid(i, j + 1, 1)]
            g.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, ids)
            x, y = (i + 0.5) * h, (j + 0.5) * h
            a.InsertNextValue(0.2 if x < 0.5 * nx * h else 0.5)
            u.InsertNextTuple3(-(y - 0.25), x - 0.5, 0.0)
            t.InsertNextValue(0.01)
    data = g.GetPointData() if point_data else g.GetCellData()
    if point_data:  # one value per point
        for arr, n in ((a, 1), (u, 3), (t, 1)):
            arr.SetNumberOfTuples(g.GetNumberOfPoints())
            for q in range(g.GetNumberOfPoints()):
                for c in range(n):
                    arr.SetComponent(q, c, 0.3 if n == 1 else 0.1 * c)
    for arr in (a, u, t):
        data.AddArray(arr)
    return g


def quads2d(nx, ny, h):
    """A 2D mesh of quads and triangles in the x-y plane with alpha_s, U_s, Theta (cell data)."""
    g = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    for j in range(ny + 1):
        for i in range(nx + 1):
            p.InsertNextPoint(i * h, j * h, 0.0)
    g.SetPoints(p)
    a, u, t = vtk.vtkDoubleArray(), vtk.vtkDoubleArray(), vtk.vtkDoubleArray()
    a.SetName("alpha_s")
    u.SetName("U_s")
    u.SetNumberOfComponents(3)
    t.SetName("Theta")
    for j in range(ny):
        for i in range(nx):
            q = j * (nx + 1) + i
            if (i + j) % 2 == 0:
                g.InsertNextCell(vtk.VTK_QUAD, 4, [q, q + 1, q + nx + 2, q + nx + 1])
                cells = 1
            else:
                g.InsertNextCell(vtk.VTK_TRIANGLE, 3, [q, q + 1, q + nx + 2])
                g.InsertNextCell(vtk.VTK_TRIANGLE, 3, [q, q + nx + 2, q + nx + 1])
                cells = 2
            for _ in range(cells):
                a.InsertNextValue(0.1 + 0.05 * i)
                u.InsertNextTuple3(0.01 * j, -0.01 * i, 0.0)
                t.InsertNextValue(1e-3 * (1 + j))
    for arr in (a, u, t):
        g.GetCellData().AddArray(arr)
    return g


def mixed3d():
    """One tetrahedron, wedge, pyramid, voxel and polyhedron sharing faces, with alpha_s and Theta."""
    g = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    for xyz in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1),
                (2, 0, 0), (2, 1, 0), (2, 0, 1), (2, 1, 1), (0.5, 0.5, 2), (3, 0.5, 0.5)]:
        p.InsertNextPoint(*xyz)
    g.SetPoints(p)
    g.InsertNextCell(vtk.VTK_VOXEL, 8, [0, 1, 3, 2, 4, 5, 7, 6])
    g.InsertNextCell(vtk.VTK_WEDGE, 6, [1, 8, 5, 2, 9, 6])
    g.InsertNextCell(vtk.VTK_TETRA, 4, [8, 10, 5, 9])
    g.InsertNextCell(vtk.VTK_PYRAMID, 5, [4, 5, 6, 7, 12])
    faces = vtk.vtkIdList()  # a polyhedron: the tetrahedron 9 10 11 13 as a face stream
    faces.InsertNextId(4)
    for f in ([9, 10, 11], [9, 13, 10], [10, 13, 11], [11, 13, 9]):
        faces.InsertNextId(len(f))
        for q in f:
            faces.InsertNextId(q)
    g.InsertNextCell(vtk.VTK_POLYHEDRON, faces)
    add_fields(g)
    return g


def add_fields(obj, alpha=0.3):
    """alpha_s, Theta and U_s (a slow drift along x) as cell data of every cell."""
    a, t, u = vtk.vtkDoubleArray(), vtk.vtkDoubleArray(), vtk.vtkDoubleArray()
    a.SetName("alpha_s")
    t.SetName("Theta")
    u.SetName("U_s")
    u.SetNumberOfComponents(3)
    for c in range(obj.GetNumberOfCells()):
        a.InsertNextValue(alpha * (1 + 0.1 * c))
        t.InsertNextValue(0.02)
        u.InsertNextTuple3(0.01, 0.0, 0.0)
    for arr in (a, t, u):
        obj.GetCellData().AddArray(arr)


def write(writer, obj, path, mode=None, compress=False):
    w = writer()
    w.SetFileName(str(path))
    w.SetInputData(obj)
    if mode == "ascii":
        w.SetDataModeToAscii()
    elif mode == "binary":
        w.SetDataModeToBinary()
    elif mode == "appended":
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
    if hasattr(w, "SetCompressorTypeToNone") and not compress:
        w.SetCompressorTypeToNone()
    if compress:
        w.SetCompressorTypeToZLib()
    assert w.Write() == 1, path
    return pathlib.Path(path).read_bytes()


def legacy(obj, binary=False):
    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "s.vtk"
        w = vtk.vtkDataSetWriter()
        w.SetFileName(str(path))
        w.SetInputData(obj)
        if binary:
            w.SetFileTypeToBinary()
        assert w.Write() == 1
        return path.read_bytes()


def xml(obj, ext, writer, **kw):
    with tempfile.TemporaryDirectory() as d:
        return write(writer, obj, pathlib.Path(d) / ("s" + ext), **kw)


TWO_SCALAR_BLOCKS = """# vtk DataFile Version 3.0
two SCALARS blocks and a VECTORS block of cell data, 2 x 1 hexahedra
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 12 double
0 0 0 1 0 0 2 0 0 0 1 0 1 1 0 2 1 0
0 0 1 1 0 1 2 0 1 0 1 1 1 1 1 2 1 1
CELLS 2 18
8 0 1 4 3 6 7 10 9
8 1 2 5 4 7 8 11 10
CELL_TYPES 2
12
12
CELL_DATA 2
SCALARS alpha_s double 1
LOOKUP_TABLE default
0.3 0.5
SCALARS Theta double 1
LOOKUP_TABLE default
0.01 0.02
VECTORS U_s double
0.1 0 0 0.2 0 0
"""

POINT_FIELD = """# vtk DataFile Version 2.0
point data as a FIELD, 2D quads
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 6 float
0 0 0 1 0 0 2 0 0 0 1 0 1 1 0 2 1 0
CELLS 2 10
4 0 1 4 3
4 1 2 5 4
CELL_TYPES 2
9
9
POINT_DATA 6
FIELD FieldData 3
alpha.particles 1 6 double
0.2 0.3 0.4 0.2 0.3 0.4
Theta.particles 1 6 double
0.01 0.01 0.02 0.02 0.03 0.03
U.particles 3 6 float
0 0.1 0 0 0.1 0 0 0.1 0 0.1 0 0 0.1 0 0 0.1 0 0
"""


def vtk_seeds():
    out("vtk", "hexes_ascii.vtk", legacy(hexes(3, 2, 0.1)))
    out("vtk", "hexes_binary.vtk", legacy(hexes(3, 2, 0.1), binary=True))
    out("vtk", "hexes_point_data.vtk", legacy(hexes(2, 2, 0.1, point_data=True)))
    out("vtk", "quads_triangles_2d.vtk", legacy(quads2d(3, 2, 0.05)))
    out("vtk", "mixed_3d.vtk", legacy(mixed3d()))
    out("vtk", "two_scalar_blocks.vtk", TWO_SCALAR_BLOCKS)
    out("vtk", "point_field_2d.vtk", POINT_FIELD)
    r = vtk.vtkRectilinearGrid()
    r.SetDimensions(4, 3, 2)
    for setc, n, hh in ((r.SetXCoordinates, 4, 0.2), (r.SetYCoordinates, 3, 0.1), (r.SetZCoordinates, 2, 0.05)):
        c = vtk.vtkDoubleArray()
        for i in range(n):
            c.InsertNextValue(hh * i)
        setc(c)
    add_fields(r)
    out("vtk", "rectilinear.vtk", legacy(r))
    poly = vtk.vtkPolyData()
    pp = vtk.vtkPoints()
    for xyz in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (2, 0.5, 0)]:
        pp.InsertNextPoint(*xyz)
    poly.SetPoints(pp)
    polys = vtk.vtkCellArray()
    polys.InsertNextCell(4, [0, 1, 2, 3])
    polys.InsertNextCell(3, [1, 4, 2])
    poly.SetPolys(polys)
    add_fields(poly)
    out("vtk", "polydata_polygons.vtk", legacy(poly))
    return r, poly


def vtu_seeds():
    w = vtk.vtkXMLUnstructuredGridWriter
    out("vtu", "hexes_ascii.vtu", xml(hexes(3, 2, 0.1), ".vtu", w, mode="ascii"))
    out("vtu", "hexes_base64.vtu", xml(hexes(3, 2, 0.1), ".vtu", w, mode="binary"))
    out("vtu", "hexes_appended_raw.vtu", xml(hexes(2, 2, 0.1), ".vtu", w, mode="appended"))
    out("vtu", "hexes_zlib.vtu", xml(hexes(2, 2, 0.1), ".vtu", w, mode="binary", compress=True))
    out("vtu", "hexes_point_data.vtu", xml(hexes(2, 1, 0.1, point_data=True), ".vtu", w, mode="ascii"))
    out("vtu", "quads_triangles_2d.vtu", xml(quads2d(3, 2, 0.05), ".vtu", w, mode="ascii"))
    out("vtu", "mixed_3d.vtu", xml(mixed3d(), ".vtu", w, mode="ascii"))


def vtm_seeds(rect, poly):
    """A .vtm with its blocks after it (the target writes them as b1.vtu, b2.vtp, ...)."""
    def piece(obj, writer, ext):
        return xml(obj, ext, writer, mode="ascii").decode()

    def vtm(blocks):
        rows = []
        for i, (name, f) in enumerate(blocks):
            rows.append(f'    <DataSet index="{i}" name="{name}" file="{f}"/>')
        return ('<?xml version="1.0"?>\n<VTKFile type="vtkMultiBlockDataSet" version="1.0" byte_order="LittleEndian" '
                'header_type="UInt64">\n  <vtkMultiBlockDataSet>\n' + "\n".join(rows) +
                "\n  </vtkMultiBlockDataSet>\n</VTKFile>\n")

    internal = piece(hexes(3, 2, 0.1), vtk.vtkXMLUnstructuredGridWriter, ".vtu")
    wall = piece(poly, vtk.vtkXMLPolyDataWriter, ".vtp")
    # OpenFOAM's foamToVTK: "internal" and a nested "boundary" multiblock of patches
    foam = ('<?xml version="1.0"?>\n<VTKFile type="vtkMultiBlockDataSet" version="1.0" byte_order="LittleEndian" '
            'header_type="UInt64">\n  <vtkMultiBlockDataSet>\n    <DataSet index="0" name="internal" file="b1.vtu"/>\n'
            '    <Block index="1" name="boundary">\n      <DataSet index="0" name="walls" file="b2.vtp"/>\n    </Block>\n'
            "  </vtkMultiBlockDataSet>\n</VTKFile>\n")
    out("vtm", "foam_internal_boundary.vtm", foam + SEP + internal + SEP + wall)
    out("vtm", "first_unstructured.vtm", vtm([("walls", "b1.vtp"), ("mesh", "b2.vtu")]) + SEP + wall + SEP + internal)
    out("vtm", "rectilinear_block.vtm", vtm([("internal", "b1.vtr")]) + SEP + piece(rect, vtk.vtkXMLRectilinearGridWriter, ".vtr"))
    out("vtm", "two_dimensional.vtm", vtm([("internal", "b1.vtu")]) + SEP + piece(quads2d(2, 2, 0.1), vtk.vtkXMLUnstructuredGridWriter, ".vtu"))
    out("vtm", "missing_block_file.vtm", vtm([("internal", "b9.vtu")]))


UNITS = ["1.3 mm", "800 rpm", "1e-4 m3/(kg s)", "3e-6 m2.5/s", "1/(m3 s)", "2 m^3", "10 us", "2 min", "2500 kg/m3",
         "28 deg", "1e-6 kg/m3", "1e-11 Pa s", "0.5 h", "1 L", "5 mL", "3 kPa", "1 N m", "4 J", "2 W", "60 Hz", "1 rad",
         "1", "0.25", "5 µm", "20 nm", "7 g", "2 mg", "3 ug", "1 cm", "kg m2 s-2", "m/s2", "(kg/m3)2", "1.5 s-1",
         "1e300 m", "1e-300 kg", "-3 m", "+2.5e3 mm", "1 m*s", "0x1p3 m", "3 m^-2"]


def unit_seeds():
    for i, u in enumerate(UNITS):
        out("units", f"u{i:02d}.txt", u)


def case_seeds():
    for c in sorted((ROOT / "cases").glob("*.toml")):
        out("case", c.name, c.read_bytes())
    ct = (ROOT / "cases" / "couette_transient.toml").read_text()
    out("case", "couette_transient_set.toml", ct + '#--set\ncfd.transient.end="0.5 s"\ncfd.mesh.cells=8\ncfd.couette.speed=60 rpm\n')
    g3 = (ROOT / "cases" / "granulation_3zone.toml").read_text()
    out("case", "granulation_set.toml", g3 + '#--set\npbm.time.end="2 min"\npbm.aggregation.kernel=eke\n')
    out("case", "only_set.toml", '#--set\ncompartments.method=auto\nmaterial.diameter="1 mm"\n')
    out("case", "compartments_only.toml", '[material]\ndiameter = "1.3 mm"\n[compartments]\nmethod = "threshold"\n'
        'alpha_edges = [0.1, 0.3]\nbeta0_bins = 2\n[compartments.fields]\nalpha_s = "alpha.particles"\n')


def run(hsgsim, case, d, sets):
    cmd = [hsgsim, "cfd", str(ROOT / "cases" / case), "--out", str(d), "-q"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)


def h5_seeds(hsgsim):
    base = HERE / "h5_base"
    base.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as t:
        t = pathlib.Path(t)
        short = ['cfd.transient.end="0.01 s"', 'cfd.transient.sample_interval="2 ms"', 'cfd.transient.snapshot_interval="5 ms"']
        # every dataset of a checkpoint filled: BDF2's previous step, time averages (a steady
        # state detected at once), 24 history rows
        run(hsgsim, "couette_transient.toml", t / "ct", ['cfd.transient.end="0.02 s"', "cfd.mesh.cells=3",
            'cfd.transient.sample_interval="0.5 ms"', 'cfd.transient.snapshot_interval="5 ms"',
            'cfd.transient.steady_window="2 ms"', "cfd.transient.steady_tolerance=0.9",
            'cfd.transient.average_window="4 ms"', "cfd.transient.scheme=bdf2", "cfd.transient.stop=end"])
        run(hsgsim, "disc_impeller_800rpm.toml", t / "di", short + ["cfd.mesh.cells_r=3", "cfd.mesh.cells_z=4"])
        run(hsgsim, "couette_savage_sayed.toml", t / "cs", ["cfd.mesh.cells=4"])
        shutil.copy(t / "ct" / "flow.h5", base / "flow.h5")
        shutil.copy(t / "ct" / "checkpoint.h5", base / "checkpoint.h5")
        out("flow_h5", "couette_transient.h5", (t / "ct" / "flow.h5").read_bytes())
        out("flow_h5", "disc_impeller.h5", (t / "di" / "flow.h5").read_bytes())
        out("flow_h5", "couette_steady_1d.h5", (t / "cs" / "flow.h5").read_bytes())
        out("checkpoint", "couette_transient.h5", (t / "ct" / "checkpoint.h5").read_bytes())
        out("checkpoint", "disc_impeller.h5", (t / "di" / "checkpoint.h5").read_bytes())
    # structured inputs ('S' + edits of the base; h5_edit.hpp): the base as it is, and one
    # edit of each kind on the first nodes
    for target in ("flow_h5", "checkpoint"):
        out(target, "edit_none.bin", b"S")
        for op in range(9):
            out(target, f"edit_op{op}.bin", bytes([ord("S"), op, 3, 0, 5, 1, 0, 7, 2]))


def dict_entry(word):
    """A libFuzzer dictionary entry: quoted; backslash, quote and bytes outside ASCII escaped."""
    body = ""
    for b in word.encode():
        c = chr(b)
        body += "\\\\" if c == "\\" else '\\"' if c == '"' else c if 32 <= b < 127 else f"\\x{b:02X}"
    return '"' + body + '"'


def case_dictionary(hsgsim):
    """dict/case.dict: TOML's tokens, every key of `hsgsim schema` (leaf, dotted path, table
    header) and every allowed string value."""
    schema = subprocess.run([hsgsim, "schema"], check=True, capture_output=True, text=True).stdout
    words = {"=", "[", "]", "[[", "]]", "{", "}", ",", ".", '"', "'", '"""', "#", "\n", "true", "false", "nan", "inf", "-inf",
             "+inf", "1e300", "-1e300", "1e-300", "0", "-1", "9223372036854775807", "-9223372036854775808", "0x7fffffff",
             "1979-05-27T07:32:00Z", "#--set\n", '" s"', '" m"', '" kg"', '" rpm"', '" mm"', '" m3/(kg s)"', '" m2.5/s"'}
    for line in schema.splitlines():
        if not line.startswith("| `"):
            continue
        cols = [c.strip() for c in line.split(" | ")]
        key = cols[0].strip("| `")
        parts = key.split(".")
        words.add(parts[-1])
        words.add(key)
        words.add("[" + ".".join(parts[:-1]) + "]" if len(parts) > 1 else "[" + key + "]")
        if len(cols) > 2 and cols[1] == "string" and len(cols) > 5:
            for v in cols[5].split("\\|"):
                v = v.strip()
                if v and " " not in v:
                    words.add('"' + v + '"')
    words.add("[[pbm.compartments]]")
    d = HERE / "dict"
    d.mkdir(exist_ok=True)
    with open(d / "case.dict", "w") as f:
        f.write("# libFuzzer dictionary of the case target (tests/fuzz/make_seeds.py writes it from hsgsim schema)\n")
        for w in sorted(words):
            f.write(dict_entry(w) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    rect, poly = vtk_seeds()
    vtu_seeds()
    vtm_seeds(rect, poly)
    unit_seeds()
    case_seeds()
    h5_seeds(str(pathlib.Path(sys.argv[1]).resolve()))
    case_dictionary(str(pathlib.Path(sys.argv[1]).resolve()))
