#!/usr/bin/python3
"""Writes the particle files of tests/particle_files/data with other programs' writers: VTK's
(python3-vtk9) in every encoding it has, meshio's (python3-meshio) in its three, h5py (python3-h5py)
in PySPH's and H5Part's layouts; and particles.csv, the same particles as a particle CSV (every
number with the digits that read back to the same double in long double).

    tests/particle_files/make_fixtures.py DIR      (DIR: tests/particle_files/data)

The particles: a perturbed 5 x 4 lattice in 2D with volume, side, h, a field f and a vector u (as
a three-component array, the columns u_x, u_y, u_z), all doubles; particles3d.csv and the 3D VTK
files a perturbed 3 x 3 x 3 lattice. h5part-float32.h5 holds them in float32 (particles-f32.csv
the same float32 values).
"""
import os
import sys

import numpy as np

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
os.makedirs(out, exist_ok=True)


def lattice(shape, seed):
    rng = np.random.default_rng(seed)
    axes = [np.arange(k) / (k - 1) for k in shape]
    g = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, len(shape))
    x = g + rng.uniform(-0.15, 0.15, g.shape) / (max(shape) - 1)
    n = len(x)
    cols = {
        "volume": rng.uniform(0.9, 1.1, n) / (max(shape) - 1) ** len(shape),
        "side": (x[:, 0] > 0.5).astype(np.int32),
        "h": rng.uniform(0.3, 0.4, n),
        "f": np.sin(2 * x[:, 0]) + x[:, -1] ** 2,
    }
    u = np.stack([np.cos(x[:, 0]), x[:, -1], x[:, 0] * x[:, -1]], axis=1)
    return x, cols, u


def digits(v):
    return np.format_float_scientific(np.longdouble(v), unique=True)


def write_csv(path, x, cols, u):
    names = ["x", "y", "z"][: x.shape[1]] + list(cols) + ["u_x", "u_y", "u_z"]
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for i in range(len(x)):
            row = [digits(v) for v in x[i]]
            row += [str(int(c[i])) if c.dtype.kind == "i" else digits(c[i]) for c in cols.values()]
            row += [digits(v) for v in u[i]]
            f.write(",".join(row) + "\n")


def points3(x):
    return np.c_[x, np.zeros((len(x), 3 - x.shape[1]))]


def vtk_files(x, cols, u, stem):
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk
    n = len(x)
    pts = vtk.vtkPoints()
    pts.SetData(numpy_to_vtk(points3(x), deep=True))
    for kind in ("vtu", "vtp"):
        if kind == "vtu":
            grid = vtk.vtkUnstructuredGrid()
            grid.SetPoints(pts)
            for i in range(n):
                grid.InsertNextCell(vtk.VTK_VERTEX, 1, [i])
        else:
            grid = vtk.vtkPolyData()
            grid.SetPoints(pts)
            verts = vtk.vtkCellArray()
            for i in range(n):
                verts.InsertNextCell(1, [i])
            grid.SetVerts(verts)
        for name, c in cols.items():
            a = numpy_to_vtk(c, deep=True)
            a.SetName(name)
            grid.GetPointData().AddArray(a)
        a = numpy_to_vtk(u, deep=True)
        a.SetName("u")
        grid.GetPointData().AddArray(a)
        variants = [("ascii", dict(mode="ascii")), ("binary", dict(mode="binary")), ("binary-zlib", dict(mode="binary", zlib=True)),
                    ("appended-raw", dict(mode="appended", encode=False)), ("appended-raw-zlib", dict(mode="appended", encode=False, zlib=True)),
                    ("appended-base64", dict(mode="appended", encode=True)),
                    ("appended-base64-zlib", dict(mode="appended", encode=True, zlib=True)),
                    ("binary-uint64", dict(mode="binary", header64=True)), ("binary-bigendian", dict(mode="binary", big=True)),
                    ("appended-raw-zlib-uint64-bigendian", dict(mode="appended", encode=False, zlib=True, header64=True, big=True))]
        if kind == "vtp":
            variants = [v for v in variants if v[0] in ("ascii", "appended-raw-zlib", "binary")]
        for label, o in variants:
            w = vtk.vtkXMLUnstructuredGridWriter() if kind == "vtu" else vtk.vtkXMLPolyDataWriter()
            w.SetInputData(grid)
            w.SetFileName(os.path.join(out, f"vtk-{stem}-{label}.{kind}"))
            {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[o["mode"]]()
            w.SetEncodeAppendedData(1 if o.get("encode") else 0)
            if o.get("zlib"):
                w.SetCompressorTypeToZLib()
            else:
                w.SetCompressorTypeToNone()
            if o.get("header64"):
                w.SetHeaderTypeToUInt64()
            else:
                w.SetHeaderTypeToUInt32()
            if o.get("big"):
                w.SetByteOrderToBigEndian()
            else:
                w.SetByteOrderToLittleEndian()
            assert w.Write() == 1, label


def meshio_files(x, cols, u, stem):
    import meshio
    m = meshio.Mesh(points3(x), [("vertex", np.arange(len(x)).reshape(-1, 1))], point_data={**cols, "u": u})
    meshio.write(os.path.join(out, f"meshio-{stem}-ascii.vtu"), m, binary=False)
    meshio.write(os.path.join(out, f"meshio-{stem}-binary.vtu"), m, binary=True, compression=None)
    meshio.write(os.path.join(out, f"meshio-{stem}-zlib.vtu"), m, binary=True, compression="zlib")


def h5_files(x, cols, u):
    import h5py
    with h5py.File(os.path.join(out, "h5py-pysph.h5"), "w") as h:
        g = h.create_group("particles/fluid/arrays")
        for a, name in enumerate("xyz"):
            g[name] = x[:, a] if a < x.shape[1] else np.zeros(len(x))  # PySPH: z = 0 in 2D
        for name, c in cols.items():
            g[name] = c
        for a, name in enumerate(("u_x", "u_y", "u_z")):
            g[name] = u[:, a]
        h.create_group("particles/fluid/constants")  # a subgroup: not a column
        h["particles/fluid"].attrs["name"] = "fluid"
    with h5py.File(os.path.join(out, "h5part-float32.h5"), "w") as h:
        g = h.create_group("Step#0")
        for a, name in enumerate("xy"):
            g[name] = x[:, a].astype(np.float32)
        for name, c in cols.items():
            g[name] = c.astype(np.float32) if c.dtype.kind == "f" else c
        for a, name in enumerate(("u_x", "u_y", "u_z")):
            g[name] = u[:, a].astype(np.float32)
    f32 = lambda v: v.astype(np.float32).astype(np.float64) if v.dtype.kind == "f" else v
    write_csv(os.path.join(out, "particles-f32.csv"), f32(x), {k: f32(c) for k, c in cols.items()}, f32(u))


x2, c2, u2 = lattice((5, 4), 7)
x3, c3, u3 = lattice((3, 3, 3), 8)
write_csv(os.path.join(out, "particles.csv"), x2, c2, u2)
write_csv(os.path.join(out, "particles3d.csv"), x3, c3, u3)
meshio_files(x2, c2, u2, "2d")
h5_files(x2, c2, u2)
try:
    import vtk  # noqa: F401
except ImportError:
    print("make_fixtures: no python3-vtk9: VTK's files not written", file=sys.stderr)
else:
    vtk_files(x2, c2, u2, "2d")
    vtk_files(x3, c3, u3, "3d")
