#!/usr/bin/env python3
"""A normalised Brookshaw Laplacian in plain Python: an MFVerify external scheme with an operator output.

mfverify runs (docs/external.md)

    python3 laplacian.py --particles IN.csv --out OUT.csv --kernel NAME --h H \
        --dimension D --outputs lap

with the claims given as `--claims lap=0`. It computes

    lap f(x_i) ~ 2 d sum_j c_j (f_j - f_i) / sum_j c_j |r_j|^2,   c_j = V_j (r_j . grad W_ij) / |r_j|^2

(r_j = x_j - x_i): Brookshaw's pair sum divided by its own value on |x - x_i|^2 / (2 d), whose
Laplacian is 1. The kernel's normalisation cancels, so the unnormalised shapes of cspm.py serve.
It is exact for constants on any particles (claim 0) and for quadratics only where the stencil is
symmetric (a uniform lattice's interior). One h for every particle (a case with per-particle h
gets exit status 2, which mfverify reports as a failed call). Standard library only; exit status
2 with a message on stderr for anything it cannot do.
"""
import math
import sys

from cspm import cell_list, profile, protocol_arguments, read_particles


def main():
    args = protocol_arguments(__doc__.splitlines()[0])
    if args.h == "per-particle":
        raise ValueError("this scheme knows one h for every particle (--h per-particle is not supported; cspm.py is)")
    dim, h = int(args.dimension), float(args.h)
    if args.outputs != "lap":
        raise ValueError(f"outputs {args.outputs} requested; this scheme computes lap")
    support, _, dw = profile(args.kernel, dim)
    parts, _ = read_particles(args.particles, dim)
    radius = support * h
    near = cell_list(parts, radius, dim)
    out = ["index,lap,n_neighbors,n_same_side,cond,status"]
    for i, (xi, _, si, fi) in enumerate(parts):
        num = den = amplification = 0.0
        n_nb = n_same = 0
        for j in near(xi):
            xj, vj, sj, fj = parts[j]
            r = [xj[a] - xi[a] for a in range(dim)]
            dist = math.sqrt(sum(c * c for c in r))
            if dist >= radius:
                continue
            n_nb += 1
            n_same += sj == si
            if dist == 0:
                continue
            c = vj * dw(dist / h) / (h * dist)  # r . grad W / |r|^2 = w'(q) / (h |r|)
            num += c * (fj - fi)
            den += c * dist * dist
            amplification += 2 * abs(c)
        if den == 0:
            out.append(f"{i},,{n_nb},{n_same},,singular")
            continue
        cond = max(1.0, amplification * h * h / abs(den) * 2 * dim)  # the pair sum's round-off amplification
        out.append(f"{i},{2 * dim * num / den!r},{n_nb},{n_same},{cond!r},ok")
    with open(args.out, "w") as fh:
        fh.write("\n".join(out) + "\n")


if __name__ == "__main__":
    try:
        main()
    except (ValueError, KeyError, OSError) as e:
        print(f"laplacian.py: {e}", file=sys.stderr)
        sys.exit(2)
