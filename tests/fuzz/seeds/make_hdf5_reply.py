#!/usr/bin/env python3
"""Writes the seeds of fuzz_hdf5_reply (tests/fuzz/seeds/hdf5_reply/): replies of the HDF5
reader's reading process (mfv/particle_files/hdf5.hpp, encode_hdf5_reply) for the columns of
tests/particle_files/data/particles.csv, for a 1D set of two columns, and an error reply.
Sizes are little-endian 64-bit words, values x87 80-bit extended in 16 bytes (x86-64's long
double), as the reader writes them on the machines it is built on here."""
import math
import pathlib
import struct

here = pathlib.Path(__file__).resolve().parent
root = here.parents[2]


def extended(x: float) -> bytes:
    """The 16 bytes of x (a double) as an x87 80-bit extended long double."""
    if x == 0:
        return bytes(16) if math.copysign(1, x) > 0 else bytes(9) + b"\x80" + bytes(6)
    m, e = math.frexp(abs(x))  # x = m 2^e, 0.5 <= m < 1
    mantissa = int(m * 2**64)  # explicit integer bit at 2^63
    exponent = e - 1 + 16383
    sign = 0x8000 if x < 0 else 0
    return struct.pack("<QH", mantissa, sign | exponent) + bytes(6)


def reply(columns) -> bytes:
    out = b"C" + struct.pack("<Q", len(columns))
    for name, where, integer, values in columns:
        for text in (name, where):
            out += struct.pack("<Q", len(text)) + text.encode()
        out += struct.pack("<QQ", 1 if integer else 0, len(values))
        out += b"".join(extended(v) for v in values)
    return out


def main():
    lines = (root / "tests/particle_files/data/particles.csv").read_text().split("\n")
    header = lines[0].split(",")
    rows = [[float(v) for v in line.split(",")] for line in lines[1:] if line.strip()]
    columns = [(name, f"dataset '/particles/fluid/arrays/{name}'", False, [r[k] for r in rows]) for k, name in enumerate(header)]
    out = here / "hdf5_reply"
    out.mkdir(exist_ok=True)
    (out / "pysph-2d.bin").write_bytes(reply(columns))
    (out / "one-d.bin").write_bytes(reply([("x", "dataset '/x'", False, [0.0, 0.5, 1.0]),
                                           ("volume", "dataset '/volume'", True, [1.0, 1.0, 1.0])]))
    (out / "error.bin").write_bytes(b"Eparticles.h5: no group '/particles/fluid/arrays'")


if __name__ == "__main__":
    main()
