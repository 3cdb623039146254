#!/usr/bin/env python3
"""CSPM (Shepard value, corrected gradient) in plain Python: an MFVerify external scheme.

The subprocess protocol (docs/external.md): mfverify runs

    python3 cspm.py --particles IN.csv --out OUT.csv --kernel NAME --h H \
        --dimension D --outputs value,d_x[,d_y[,d_z]]

With --h per-particle --h-mode MODE each particle's h is the file's h column and the pair
kernel W_ij is MODE's (gather W(x, h_i), scatter W(x, h_j), mean W(x, (h_i + h_j)/2), average
the mean of both), normalised by H^dim, which no longer cancels.

IN.csv is a particle file (x[,y,z],volume,side[,h],f); OUT.csv must be in the format of
`mfverify eval`: index, the outputs, n_neighbors, n_same_side, cond, status.

    value   f_i ~ sum_j V_j f_j W_ij / sum_j V_j W_ij                    (reproduces constants)
    d_b     solve  sum_a B_ba g_a = sum_j V_j (f_j - f_i) dW_ij/dx_b,       (reproduces linears)
            B_ba = sum_j V_j dW_ij/dx_b (x_j - x_i)_a,  W_ij = W(x_j - x_i, h)

Standard library only. The kernel's normalisation cancels in both formulas, so only the shape
w(q) and its derivative are needed; they follow MFVerify's kernels (docs/mathematics.md,
lib/kernels/include/mfv/kernels/profiles.hpp).
Exit status 2 with a message on stderr for anything it cannot do.
"""
import argparse
import csv
import math
import sys


def profile(kernel, dim):
    """(support, w(q), dw/dq) of the unnormalised kernel shape."""
    if kernel == "cubic":
        def w(q):
            if q < 1: return 2 / 3 - q * q + 0.5 * q ** 3
            return (2 - q) ** 3 / 6 if q < 2 else 0.0
        def dw(q):
            if q < 1: return -2 * q + 1.5 * q * q
            return -0.5 * (2 - q) ** 2 if q < 2 else 0.0
        return 2, w, dw
    if kernel == "quintic":
        def w(q):
            return sum(c * (k - q) ** 5 for k, c in ((3, 1), (2, -6), (1, 15)) if q < k)
        def dw(q):
            return sum(-5 * c * (k - q) ** 4 for k, c in ((3, 1), (2, -6), (1, 15)) if q < k)
        return 3, w, dw
    if kernel == "wendland-c2":  # Dehnen & Aly (2012), s = q / 2
        if dim == 1:
            f, df = (lambda s: (1 - s) ** 3 * (1 + 3 * s)), (lambda s: -12 * s * (1 - s) ** 2)
        else:
            f, df = (lambda s: (1 - s) ** 4 * (1 + 4 * s)), (lambda s: -20 * s * (1 - s) ** 3)
    elif kernel == "wendland-c4":
        if dim == 1:
            f = lambda s: (1 - s) ** 5 * (1 + 5 * s + 8 * s * s)
            df = lambda s: -14 * s * (1 + 4 * s) * (1 - s) ** 4
        else:
            f = lambda s: (1 - s) ** 6 * (1 + 6 * s + 35 / 3 * s * s)
            df = lambda s: -56 / 3 * s * (1 + 5 * s) * (1 - s) ** 5
    else:
        raise ValueError(f"kernel '{kernel}' is not supported (cubic, quintic, wendland-c2, wendland-c4)")
    return 2, (lambda q: f(q / 2) if q < 2 else 0.0), (lambda q: 0.5 * df(q / 2) if q < 2 else 0.0)


def read_particles(path, dim, per_particle_h=False):
    """(x, V, side, f) per particle, and each particle's own h (the h column) when asked."""
    rows, hs = [], []
    with open(path, newline="") as fh:
        lines = [line for line in fh if line.strip() and not line.lstrip().startswith("#")]
    reader = csv.DictReader(lines)
    axes = "xyz"[:dim]
    for row in reader:
        x = [float(row[a]) for a in axes]
        v = float(row["volume"]) if "volume" in row else float(row["mass"]) / float(row["density"])
        rows.append((x, v, int(row.get("side", 0) or 0), float(row["f"])))
        if per_particle_h:
            if "h" not in row:
                raise ValueError(f"{path}: --h per-particle but no column 'h'")
            hs.append(float(row["h"]))
    return rows, hs


def cell_list(parts, radius, dim):
    """near(x): the particles in the 3^dim cells (of the support radius) around x, candidates for
    its neighbours."""
    cells = {}
    for j, (x, _, _, _) in enumerate(parts):
        cells.setdefault(tuple(math.floor(c / radius) for c in x), []).append(j)
    offsets = [()]
    for _ in range(dim):
        offsets = [o + (d,) for o in offsets for d in (-1, 0, 1)]

    def near(x):
        key = tuple(math.floor(c / radius) for c in x)
        for off in offsets:
            yield from cells.get(tuple(k + o for k, o in zip(key, off)), ())
    return near


def solve(b, rhs):
    """Gaussian elimination with partial pivoting; returns (x, inverse) or None if singular."""
    n = len(b)
    a = [list(b[r]) + [rhs[r]] + [1.0 if c == r else 0.0 for c in range(n)] for r in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        if a[p][c] == 0.0:
            return None
        a[c], a[p] = a[p], a[c]
        for r in range(n):
            if r != c:
                m = a[r][c] / a[c][c]
                a[r] = [x - m * y for x, y in zip(a[r], a[c])]
    x = [a[r][n] / a[r][r] for r in range(n)]
    inv = [[a[r][n + 1 + c] / a[r][r] for c in range(n)] for r in range(n)]
    return x, inv


def norm1(m):
    return max(sum(abs(m[r][c]) for r in range(len(m))) for c in range(len(m)))


def protocol_arguments(description, extra=None):
    """The arguments mfverify appends to the command: --particles, --out, --kernel, --h, --dimension, --outputs
    (and --h-mode); extra(parser) adds a scheme's own options (given in the command itself)."""
    ap = argparse.ArgumentParser(description=description)
    for name in ("--particles", "--out", "--kernel", "--h", "--dimension", "--outputs"):
        ap.add_argument(name, required=True)
    ap.add_argument("--h-mode", default="gather", choices=("gather", "scatter", "mean", "average"))
    if extra:
        extra(ap)
    return ap.parse_args()


def main():
    args = protocol_arguments(__doc__.splitlines()[0])
    per_particle = args.h == "per-particle"
    parts, hs = read_particles(args.particles, int(args.dimension), per_particle)
    out = evaluate(args, parts, hs)
    with open(args.out, "w") as fh:
        fh.write("\n".join(out) + "\n")


def evaluate(args, parts, hs, amplification=None):
    """The output rows (header first) of CSPM at every particle of parts (read_particles);
    amplification(i), when given, multiplies particle i's reported condition number (the
    round-off a caller's own preprocessing of the values adds)."""
    # One h for every pair (the kernel's normalisation then cancels in both formulas), or with
    # --h per-particle each particle's own (the h column), combined into the pair kernel
    # W(x, H) = w(|x| / H) / H^dim by --h-mode (docs/external.md).
    per_particle = args.h == "per-particle"
    dim = int(args.dimension)
    h = None if per_particle else float(args.h)
    expected = ["value"] + ["d_" + a for a in "xyz"[:dim]]
    if args.outputs.split(",") != expected:
        raise ValueError(f"outputs {args.outputs} requested; this scheme computes {','.join(expected)}")
    support, w, dw = profile(args.kernel, dim)
    radius = support * (max(hs) if per_particle else h)

    def pair_kernel(i, j, dist):
        """(W, dW/dr / r) of the pair (i, j) at distance dist > 0 (W alone at 0): one h, or the
        mode's pair kernel of h_i and h_j."""
        def at(H, scale):
            q = dist / H
            return w(q) * scale, (dw(q) / (H * dist) * scale if dist > 0 else 0.0)  # dW/dx_j = w'(q) / H * r / |r|
        if not per_particle:
            return at(h, 1.0)
        if args.h_mode == "average":
            (wa, ga), (wb, gb) = at(hs[i], hs[i] ** -dim), at(hs[j], hs[j] ** -dim)
            return (wa + wb) / 2, (ga + gb) / 2
        H = {"gather": hs[i], "scatter": hs[j], "mean": (hs[i] + hs[j]) / 2}[args.h_mode]
        return at(H, H ** -dim)

    near = cell_list(parts, radius, dim)
    out = [",".join(["index"] + expected + ["n_neighbors", "n_same_side", "cond", "status"])]
    for i, (xi, _, si, fi) in enumerate(parts):
        num = den = 0.0
        b = [[0.0] * dim for _ in range(dim)]
        rhs = [0.0] * dim
        n_nb = n_same = 0
        for j in near(xi):
            xj, vj, sj, fj = parts[j]
            r = [xj[a] - xi[a] for a in range(dim)]
            dist = math.sqrt(sum(c * c for c in r))
            if dist >= radius:
                continue
            wq, g = pair_kernel(i, j, dist)
            if wq == 0 and g == 0:
                continue  # outside the pair kernel's support
            n_nb += 1
            n_same += sj == si
            num += vj * fj * wq
            den += vj * wq
            if dist > 0:
                for bb in range(dim):
                    dwb = g * r[bb]
                    rhs[bb] += vj * (fj - fi) * dwb
                    for a in range(dim):
                        b[bb][a] += vj * dwb * r[a]
        solved = solve(b, rhs) if den > 0 else None
        if solved is None:
            out.append(",".join([str(i)] + [""] * len(expected) + [str(n_nb), str(n_same), "", "singular"]))
            continue
        grad, inv = solved
        cond = norm1(b) * norm1(inv) * (amplification(i) if amplification else 1.0)
        values = [num / den] + grad
        out.append(",".join([str(i)] + [repr(v) for v in values] + [str(n_nb), str(n_same), repr(cond), "ok"]))
    return out


if __name__ == "__main__":
    try:
        main()
    except (ValueError, KeyError, OSError) as e:
        print(f"cspm.py: {e}", file=sys.stderr)
        sys.exit(2)
