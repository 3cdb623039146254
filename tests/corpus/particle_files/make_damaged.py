#!/usr/bin/python3
"""Writes the damaged particle files of the corpus (tests/corpus/cases.txt, particle_files_*) from
the good files of tests/particle_files/data: VTK XML cut short, in an unknown encoding, type or
compressor, not base64, without the volume, with an array too short, a NaN, a String array, four
components; HDF5 that is text, cut short, without the group, with a 2-D, a string, a short or a
NaN dataset.

    tests/corpus/particle_files/make_damaged.py      (writes beside itself; needs numpy and h5py)
"""
import os

import h5py
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
data = os.path.join(here, "..", "..", "particle_files", "data")


def read(name):
    return open(os.path.join(data, name), "rb").read()


def write(name, content):
    open(os.path.join(here, name), "wb").write(content)


raw = read("vtk-2d-appended-raw.vtu")
zlib = read("vtk-2d-binary-zlib.vtu")
ascii_ = read("vtk-2d-ascii.vtu")
write("truncated.vtu", raw[: len(raw) // 2])
points = int(raw[raw.index(b'offset="', raw.index(b"<Points>")) + 8:].split(b'"')[0])
write("cut_block.vtu", raw[: raw.index(b"_", raw.index(b"<AppendedData")) + 1 + points + 40] + b"\n</AppendedData>\n</VTKFile>\n")
write("unknown_format.vtu", zlib.replace(b'format="binary"', b'format="binary64"', 1))
text = zlib.index(b">", zlib.index(b'format="binary"')) + 1
write("not_base64.vtu", zlib[:text] + b"!!" + zlib[text:])
write("lz4.vtu", zlib.replace(b"vtkZLibDataCompressor", b"vtkLZ4DataCompressor"))
write("no_volume.vtu", zlib.replace(b'Name="volume"', b'Name="vol"', 1))
write("short_array.vtu", ascii_.replace(b'NumberOfPoints="20"', b'NumberOfPoints="21"', 1))
start = ascii_.index(b">", ascii_.index(b'Name="f"')) + 1
first = ascii_.index(b" ", start + 12)
write("nan_value.vtu", ascii_[: start] + b"\n nan" + ascii_[first:])
write("string_array.vtu", ascii_.replace(b'type="Float64" Name="f"', b'type="String" Name="f"', 1))
write("four_components.vtu", ascii_.replace(b'Name="u" NumberOfComponents="3"', b'Name="u" NumberOfComponents="4"', 1))
write("image_data.vtu", zlib.replace(b'type="UnstructuredGrid"', b'type="ImageData"', 1))
write("empty.vtu", b"")

write("text.h5", b"x,y,volume\n0,0,1\n1,0,1\n")
good = read("h5py-pysph.h5")
write("truncated.h5", good[: len(good) // 3])
arrays = "/particles/fluid/arrays"
with h5py.File(os.path.join(data, "h5py-pysph.h5")) as src:
    columns = {k: src[arrays][k][:] for k in src[arrays]}


def variant(name, change):
    with h5py.File(os.path.join(here, name), "w") as h:
        g = h.create_group("particles/fluid/arrays")
        cols = dict(columns)
        change(g, cols)
        for k, v in cols.items():
            g[k] = v


variant("rank2.h5", lambda g, c: c.update(f=np.stack([c["f"], c["f"]], axis=1)))
variant("strings.h5", lambda g, c: c.update(f=np.array([b"a"] * len(c["f"]), dtype="S1")))
variant("short.h5", lambda g, c: c.update(volume=c["volume"][:-1]))
variant("nan.h5", lambda g, c: c.update(f=np.where(np.arange(len(c["f"])) == 7, np.nan, c["f"])))
